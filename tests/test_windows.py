"""Seeded windows of the series: one per realisation and window, the same everywhere."""

from __future__ import annotations

import pytest

from nwnbook.errors import NwnbookError
from nwnbook.pipeline.profiles import TUNING_SEEDS
from nwnbook.pipeline.runs import EVALUATION_SEEDS, EXPLORATION_SEEDS
from nwnbook.task.windows import (
    BLOCK_STRIDE,
    WINDOW_LEAD,
    WINDOW_SPAN,
    window_block,
    window_offsets,
    window_start,
)


def test_a_window_start_is_a_function_of_the_seed_and_the_window_only():
    assert window_start(1000, 1) == window_start(1000, 1)
    assert len({window_start(s, k) for s in range(20) for k in range(3)}) == 60


def test_window_starts_are_uniform_in_their_blocks_span():
    starts = [window_start(s) - WINDOW_LEAD - 2 * BLOCK_STRIDE for s in range(1000, 1500)]
    assert min(starts) >= 0 and max(starts) < WINDOW_SPAN
    fifth = WINDOW_SPAN // 5
    counts = [sum(k * fifth <= o < (k + 1) * fifth for o in starts) for k in range(5)]
    assert min(counts) > 60


def test_tuning_exploration_and_evaluation_windows_never_meet():
    reach = 500 + 3000 + 500  # horizon, calibration offset, calibration window
    ends = {}
    for name, seeds in (("tuning", TUNING_SEEDS), ("exploration", EXPLORATION_SEEDS)):
        assert len({window_block(s) for s in seeds}) == 1
        ends[name] = max(window_start(s, k) for s in seeds for k in range(3)) + reach
    first_eval = min(window_start(s, k) for s in EVALUATION_SEEDS for k in range(3))
    first_exploration = min(window_start(s, k) for s in EXPLORATION_SEEDS for k in range(3))
    assert ends["tuning"] < first_exploration and ends["exploration"] < first_eval


def test_the_window_stays_put_when_the_training_part_changes():
    short, long = (
        window_offsets(7, 2, teacher_inputs=1201),
        window_offsets(7, 2, teacher_inputs=3201),
    )
    assert (
        [o + 1201 for o in short]
        == [o + 3201 for o in long]
        == [window_start(7, k) for k in (0, 1)]
    )


def test_the_fixed_draw_is_the_papers_single_window():
    assert window_offsets(7, 1, "fixed", teacher_inputs=40_201) == [0]


@pytest.mark.parametrize(
    ("args", "kwargs", "message"),
    [
        ((7, 2, "fixed"), {}, "n_windows must be 1 with the fixed"),
        ((7, 1, "random"), {}, "window draw must be one of seeded, fixed"),
        ((7, 0), {}, "n_windows"),
        ((-1, 1), {}, "seed"),
        ((7, 1), {"teacher_inputs": WINDOW_LEAD + 1}, "teacher_inputs"),
    ],
)
def test_bad_window_requests_are_refused_by_name(args, kwargs, message):
    with pytest.raises(NwnbookError, match=message):
        window_offsets(*args, **kwargs)
