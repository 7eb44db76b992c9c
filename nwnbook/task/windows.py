"""Where on the attractor each run lies: seeded windows of the series.

The paper's series has one fixed history, so a literal reproduction runs every
realisation on the same stretch of the series: the same training data, the same
autonomous window, the same floors and the same calibration window. One window's quirks
then enter every reported number, and the spread over realisations says nothing about
the spread over windows.

Here window ``k`` of realisation ``seed`` is a point of one long trajectory of the
series, drawn from the seed sequence ``(seed, k)`` (the same on every machine, and
independent of the network drawn from the same seed): the run's **first autonomous
value** lies at series index :func:`window_start`, and its teacher-forced part ends
just before it (``series_offset`` of :class:`~nwnbook.task.experiment.ExperimentConfig`
is that start minus the run's teacher-forced inputs, :func:`window_offsets`). Anchoring
the autonomous window, not the start of the run, keeps two runs of one realisation that
differ only in their training length or washout on the same window, so they can be
compared run by run.

Window starts are ``WINDOW_LEAD + block * BLOCK_STRIDE + draw`` with ``draw`` uniform in
``[0, WINDOW_SPAN)``. The block follows the seed conventions of
:mod:`nwnbook.pipeline.runs`: tuning seeds (0-99) in block 0, exploration seeds
(100-999) in block 1, evaluation seeds (1000 and up) in block 2. Blocks are further apart
than a run reaches past its window start, so no evaluation window is ever part of a
tuning or exploration run, not even of its training data.

Offsets, not other histories, because the whole run then stays on one long trajectory
of the map after its transient, which is the attractor the paper's figures show.

:data:`WINDOW_DRAWS`: ``seeded`` (the default of every profile) or ``fixed`` (offset 0
for every run: the paper's literal protocol).

Examples
--------
>>> window_start(1000) == window_start(1000, 0)
True
>>> window_start(1000) != window_start(1001)
True
>>> window_offsets(1000, 1, teacher_inputs=3201) == [window_start(1000) - 3201]
True
"""

from __future__ import annotations

import numpy as np

from ..errors import NwnbookError, check_int

__all__ = [
    "BLOCK_STRIDE",
    "WINDOW_DRAWS",
    "WINDOW_LEAD",
    "WINDOW_SPAN",
    "window_block",
    "window_offsets",
    "window_range_ratios",
    "window_start",
]

WINDOW_SPAN = 20_000
"""Window starts of one block are drawn in a span of ``WINDOW_SPAN`` input steps: 40
times the long window (T = 500), about 390 oscillations of the Mackey–Glass map at
tau = 18 (mean peak spacing 52 steps) and 480 at tau = 21 (42 steps)."""
WINDOW_LEAD = 41_000
"""Input steps of the series before the earliest window start: room for the longest
teacher-forced part of any search space (t_train 40,000 + washout + 1)."""
BLOCK_STRIDE = 25_000
"""Distance between the blocks of window starts: the span plus more than a run reaches
past its window start (horizon 500 + calibration offset 3,000 + 500)."""
WINDOW_DRAWS = ("seeded", "fixed")
"""How runs are placed on the series: a seeded window per realisation and window index,
or offset 0 for all (the paper's single window)."""

_STREAM = 0x57494E  # keeps the window draw apart from every other use of the seed


def window_block(seed: int) -> int:
    """The block of a seed's windows: 0 tuning (< 100), 1 exploration (< 1000), 2 evaluation."""
    check_int("seed", seed, low=0)
    return 0 if seed < 100 else 1 if seed < 1000 else 2


def window_start(seed: int, window: int = 0) -> int:
    """Series index of the first autonomous value of window ``window`` of realisation ``seed``.

    Parameters
    ----------
    seed : int
        The realisation (>= 0).
    window : int
        Which of the realisation's windows (>= 0).
    """
    block = window_block(seed)
    check_int("window", window, low=0)
    rng = np.random.default_rng(np.random.SeedSequence([seed, window, _STREAM]))
    return WINDOW_LEAD + block * BLOCK_STRIDE + int(rng.integers(0, WINDOW_SPAN))


def window_offsets(
    seed: int, n_windows: int, draw: str = "seeded", teacher_inputs: int = 0
) -> list[int]:
    """Series offsets of a realisation's ``n_windows`` runs (all 0 when ``draw="fixed"``).

    Parameters
    ----------
    seed, n_windows
        The realisation and how many windows it gets (>= 1).
    draw : {"seeded", "fixed"}
    teacher_inputs : int
        Teacher-forced inputs of the runs (at most :data:`WINDOW_LEAD`): each offset is
        its window's :func:`window_start` minus these.

    Raises
    ------
    NwnbookError
        For an unknown ``draw``, several windows with the ``fixed`` draw (they would
        all be the same run), or a teacher-forced part longer than the lead.
    """
    if draw not in WINDOW_DRAWS:
        raise NwnbookError(f"window draw must be one of {', '.join(WINDOW_DRAWS)}; got {draw!r}")
    check_int("n_windows", n_windows, low=1)
    check_int(
        f"teacher_inputs (<= WINDOW_LEAD = {WINDOW_LEAD:,} for seeded windows; shorten "
        "t_train or use the fixed window draw)",
        teacher_inputs,
        low=0,
        high=WINDOW_LEAD if draw == "seeded" else None,
    )
    if draw == "fixed":
        if n_windows > 1:
            raise NwnbookError(
                f"n_windows must be 1 with the fixed window draw (got {n_windows}): every "
                "window would be the same run; use the seeded draw for several windows"
            )
        return [0]
    return [window_start(seed, k) - teacher_inputs for k in range(n_windows)]


def window_range_ratios(
    series: np.ndarray, offsets, teacher_inputs: int, score_window: int
) -> np.ndarray:
    """Range of each run's score window over the range of its teacher-forced part.

    The NRMSE of Eq. 5 divides by the score window's range, so a narrow window makes
    the same error count for more; this is how narrow the windows at ``offsets`` are.

    Parameters
    ----------
    series : numpy.ndarray, shape (n,)
        The raw series, long enough for the last offset's run.
    offsets : sequence of int
        Series offsets of the runs.
    teacher_inputs, score_window : int
        Teacher-forced inputs ``M`` of a run and its score window (steps).

    Returns
    -------
    numpy.ndarray, shape (len(offsets),)
    """
    y = np.asarray(series, dtype=np.float64)
    out = []
    for o in offsets:
        end = o + teacher_inputs + score_window
        if end > y.size:
            raise NwnbookError(f"series has {y.size} values; offset {o} needs {end}")
        train, window = y[o : o + teacher_inputs], y[o + teacher_inputs : end]
        out.append(np.ptp(window) / np.ptp(train))
    return np.array(out)
