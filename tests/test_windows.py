"""Seeded windows of the series: one per realisation and window, the same everywhere."""

from __future__ import annotations

import pytest

from nwnbook.errors import NwnbookError
from nwnbook.task.windows import WINDOW_SPAN, window_offset, window_offsets


def test_a_window_offset_is_a_function_of_the_seed_and_the_window_only():
    assert window_offset(1000, 1) == window_offset(1000, 1)
    assert len({window_offset(s, k) for s in range(20) for k in range(3)}) == 60


def test_window_offsets_lie_in_the_span():
    offsets = [window_offset(s) for s in range(500)]
    assert min(offsets) >= 0 and max(offsets) < WINDOW_SPAN
    # Uniform over the span: every fifth of it holds about a fifth of the draws.
    counts = [
        sum(k * WINDOW_SPAN // 5 <= o < (k + 1) * WINDOW_SPAN // 5 for o in offsets)
        for k in range(5)
    ]
    assert min(counts) > 60


def test_a_realisations_first_window_is_its_own_window_offset():
    assert window_offsets(7, 3) == [window_offset(7, k) for k in range(3)]


def test_the_fixed_draw_is_the_papers_single_window():
    assert window_offsets(7, 1, "fixed") == [0]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((7, 2, "fixed"), "n_windows must be 1 with the fixed"),
        ((7, 1, "random"), "window draw must be one of seeded, fixed"),
        ((7, 0), "n_windows"),
        ((-1, 1), "seed"),
    ],
)
def test_bad_window_requests_are_refused_by_name(args, message):
    with pytest.raises(NwnbookError, match=message):
        window_offsets(*args)
