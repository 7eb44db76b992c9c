"""Where on the attractor each run lies: seeded window offsets.

The paper's series has one fixed history, so a literal reproduction runs every
realisation on the same stretch of the series: the same training data, the same
autonomous window, the same floors and the same calibration window. One window's quirks
then enter every reported number, and the spread over realisations says nothing about
the spread over windows.

Here each realisation ``seed`` draws its own offset into the series (``series_offset``
of :class:`~nwnbook.task.experiment.ExperimentConfig`), and window ``k`` of
a realisation another: the offset is uniform in ``[0, span)`` from the seed sequence
``(seed, k)``, so it is the same on every machine and independent of the network drawn
from the same seed. Offsets, not other histories, because the whole run (washout,
training, autonomous and calibration windows) then stays on one long trajectory of the
map after its transient, which is the attractor the paper's figures show; a different
constant history would only reach it again after the transient.

:data:`WINDOW_DRAWS`: ``seeded`` (the default of every profile) or ``fixed`` (offset 0
for every run: the paper's literal protocol).

Examples
--------
>>> window_offset(1000) == window_offset(1000, 0)
True
>>> window_offset(1000) != window_offset(1001)
True
>>> 0 <= window_offset(3, window=2, span=50) < 50
True
"""

from __future__ import annotations

import numpy as np

from ..errors import NwnbookError, check_int

__all__ = [
    "WINDOW_DRAWS",
    "WINDOW_SPAN",
    "window_offset",
    "window_offsets",
    "window_range_ratios",
]

WINDOW_SPAN = 20_000
"""Offsets are drawn in ``[0, WINDOW_SPAN)`` input steps: 40 times the long window
(T = 500), about 390 oscillations of the Mackey–Glass map at tau = 18 (mean peak
spacing 52 steps) and 480 at tau = 21 (42 steps)."""
WINDOW_DRAWS = ("seeded", "fixed")
"""How runs are placed on the series: a seeded offset per realisation and window, or
offset 0 for all (the paper's single window)."""

_STREAM = 0x57494E  # keeps the window draw apart from every other use of the seed


def window_offset(seed: int, window: int = 0, span: int = WINDOW_SPAN) -> int:
    """The series offset (input steps) of window ``window`` of realisation ``seed``.

    Parameters
    ----------
    seed : int
        The realisation (>= 0).
    window : int
        Which of the realisation's windows (>= 0).
    span : int
        Offsets are uniform in ``[0, span)`` (>= 1).
    """
    check_int("seed", seed, low=0)
    check_int("window", window, low=0)
    check_int("span", span, low=1)
    rng = np.random.default_rng(np.random.SeedSequence([seed, window, _STREAM]))
    return int(rng.integers(0, span))


def window_offsets(seed: int, n_windows: int, draw: str = "seeded") -> list[int]:
    """The offsets of a realisation's ``n_windows`` windows (all 0 when ``draw="fixed"``).

    Raises
    ------
    NwnbookError
        For an unknown ``draw``, or several windows with the ``fixed`` draw (they would
        all be the same run).
    """
    if draw not in WINDOW_DRAWS:
        raise NwnbookError(f"window draw must be one of {', '.join(WINDOW_DRAWS)}; got {draw!r}")
    check_int("n_windows", n_windows, low=1)
    if draw == "fixed":
        if n_windows > 1:
            raise NwnbookError(
                f"n_windows must be 1 with the fixed window draw (got {n_windows}): every "
                "window would be the same run; use the seeded draw for several windows"
            )
        return [0]
    return [window_offset(seed, k) for k in range(n_windows)]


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
