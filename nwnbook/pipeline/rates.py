"""How often a rare event (a closed-loop run leaving the attractor) happens, from counts.

A setting that diverges in a fraction ``p`` of its runs, independently from run to run,
leaves all of ``n`` runs bounded with probability :math:`(1 - p)^n`. So a tuning
objective that scores a few runs per trial cannot tell a setting that never diverges
from one that diverges now and then, and the rate has to be measured on many runs.

Examples
--------
>>> round(all_bounded(0.05, 3), 3), round(all_bounded(0.05, 40), 3)
(0.857, 0.129)
>>> runs_to_bound(0.025)  # bounded runs needed to claim p < 2.5 % at 95 %
119
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import NwnbookError, check_int, check_real

__all__ = ["all_bounded", "rate_interval", "runs_to_bound"]


def all_bounded(rate: float | np.ndarray, n: int) -> float | np.ndarray:
    """Probability that ``n`` independent runs all stay bounded, :math:`(1 - p)^n`.

    Parameters
    ----------
    rate : float or numpy.ndarray
        Per-run divergence probability ``p``, in [0, 1].
    n : int
        Runs (>= 0).
    """
    check_int("n", n, low=0)
    try:
        p = np.asarray(rate, dtype=float)
    except (TypeError, ValueError):
        raise NwnbookError(f"rate must be a number or an array of numbers; got {rate!r}") from None
    if not np.all((p >= 0) & (p <= 1)):  # NaN fails too
        raise NwnbookError(f"rate must be in [0, 1]; got {rate!r}")
    out = (1.0 - p) ** n
    return float(out) if out.ndim == 0 else out


def rate_interval(k: int, n: int, confidence: float = 0.95) -> tuple[float, float, float]:
    """The observed rate ``k / n`` and its exact (Clopper–Pearson) two-sided interval.

    Parameters
    ----------
    k : int
        Runs that diverged (0 <= k <= n).
    n : int
        Runs (>= 1).
    confidence : float
        Coverage of the interval, in (0, 1).

    Returns
    -------
    tuple of float
        ``(k / n, low, high)``.
    """
    from scipy.stats import beta

    check_int("n", n, low=1)
    check_int("k (0 <= k <= n)", k, low=0, high=n)
    check_real("confidence", confidence, 0, 1, low_open=True, high_open=True)
    a = (1 - confidence) / 2
    low = 0.0 if k == 0 else float(beta.ppf(a, k, n - k + 1))
    high = 1.0 if k == n else float(beta.ppf(1 - a, k + 1, n - k))
    return k / n, low, high


def runs_to_bound(rate: float, confidence: float = 0.95) -> int:
    """Bounded runs in a row that show, at ``confidence``, a divergence rate below ``rate``:
    the smallest ``n`` with :math:`(1 - p)^n \\le 1 - c` (one-sided; about 3/p at 95 %,
    the rule of three)."""
    check_real("rate (> 1e-12)", rate, 1e-12, 1, high_open=True)
    check_real("confidence", confidence, 0, 1, low_open=True, high_open=True)
    return math.ceil(math.log1p(-confidence) / math.log1p(-rate))
