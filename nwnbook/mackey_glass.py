"""The discrete Mackey–Glass series (paper Eq. 2) and its largest Lyapunov exponent.

.. math::

    y[n+1] = y[n] - \\gamma\\,y[n] + \\beta\\,\\frac{y[n-\\tau]}{1 + y[n-\\tau]^{p}}

with ``beta = 0.2``, ``gamma = 0.1``, ``p = 10``: the unit-step Euler discretisation of
the Mackey–Glass delay differential equation [Mackey & Glass 1977], the standard
reservoir-computing benchmark [Jaeger & Haas 2004]. The paper initialises it with "a
fixed sequence of 18 values" (``tau = 21`` needs 22); here the history
``y[0..tau]`` is a constant (default 1.2), the first ``washout`` (default 100) values
after it are discarded, and the series is mean-centred.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

__all__ = ["MGSeries", "MackeyGlass", "lyapunov_exponent", "mackey_glass"]


@dataclass(frozen=True)
class MackeyGlass:
    """Parameters of the discrete Mackey–Glass map (paper Eq. 2).

    Parameters
    ----------
    tau : int
        Delay (steps), >= 1. The paper uses 18 and 21.
    beta, gamma : float
        Production and decay rates; defaults 0.2 and 0.1.
    exponent : float
        Hill exponent ``p``; default 10.
    history : float
        Constant initial history ``y[0..tau]``; default 1.2.
    washout : int
        Steps discarded after the history; default 100 (the paper's).
    """

    tau: int = 18
    beta: float = 0.2
    gamma: float = 0.1
    exponent: float = 10.0
    history: float = 1.2
    washout: int = 100

    def __post_init__(self) -> None:
        if (
            isinstance(self.tau, bool)
            or not isinstance(self.tau, (int, np.integer))
            or self.tau < 1
        ):
            raise ValueError(f"MackeyGlass.tau must be an integer >= 1, got {self.tau!r}")
        if (
            isinstance(self.washout, bool)
            or not isinstance(self.washout, (int, np.integer))
            or (self.washout < 0)
        ):
            raise ValueError(f"MackeyGlass.washout must be an integer >= 0, got {self.washout!r}")
        for name in ("beta", "exponent", "history"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"MackeyGlass.{name} must be a finite number > 0, got {value!r}")
        if not (math.isfinite(self.gamma) and 0 < self.gamma < 1):
            raise ValueError(f"MackeyGlass.gamma must lie in (0, 1), got {self.gamma!r}")


@dataclass(frozen=True)
class MGSeries:
    """A generated series.

    Attributes
    ----------
    raw : numpy.ndarray, shape (n,)
        ``y`` after the history and the washout.
    centred : numpy.ndarray, shape (n,)
        ``raw - mean``.
    mean : float
        The mean subtracted (over the whole returned series).
    params : MackeyGlass
    """

    raw: np.ndarray
    centred: np.ndarray
    mean: float
    params: MackeyGlass


@numba.njit(cache=True)
def _iterate(n_total, tau, beta, gamma, p, history):  # pragma: no cover - compiled
    y = np.empty(n_total)
    y[: tau + 1] = history
    for n in range(tau, n_total - 1):
        lag = y[n - tau]
        y[n + 1] = y[n] - gamma * y[n] + beta * lag / (1.0 + lag**p)
    return y


def mackey_glass(n_steps: int, params: MackeyGlass | None = None, **kw) -> MGSeries:
    """``n_steps`` values of the discrete Mackey–Glass map after history and washout.

    Parameters
    ----------
    n_steps : int
        Length of the returned series (>= 2).
    params : MackeyGlass, optional
        Map parameters; keyword arguments (``tau=21`` ...) build one instead.

    Returns
    -------
    MGSeries
        ``raw`` satisfies Eq. 2 to rounding: ``raw[n+1] = (1 - gamma) raw[n] +
        beta raw[n-tau] / (1 + raw[n-tau]^p)`` for ``n >= tau``.
    """
    if params is not None and kw:
        raise ValueError("give either params or keyword arguments, not both")
    p = params or MackeyGlass(**kw)
    if isinstance(n_steps, bool) or not isinstance(n_steps, (int, np.integer)) or n_steps < 2:
        raise ValueError(f"n_steps must be an integer >= 2, got {n_steps!r}")
    start = p.tau + 1 + p.washout
    y = _iterate(start + n_steps, p.tau, p.beta, p.gamma, p.exponent, p.history)[start:]
    mean = float(y.mean())
    return MGSeries(raw=y, centred=y - mean, mean=mean, params=p)


@numba.njit(cache=True)
def _lyapunov(y, tau, beta, gamma, p, renorm):  # pragma: no cover - compiled
    # Tangent dynamics of the (tau + 1)-dimensional delay map along the orbit y:
    # d[n+1] = (1 - gamma) d[n] + beta f'(y[n-tau]) d[n-tau], f(x) = x / (1 + x^p).
    d = np.zeros(y.size)
    d[: tau + 1] = 1.0 / math.sqrt(tau + 1.0)
    total = 0.0
    steps = 0
    for n in range(tau, y.size - 1):
        lag = y[n - tau]
        xp = lag**p
        fprime = (1.0 + xp - p * xp) / (1.0 + xp) ** 2
        d[n + 1] = (1.0 - gamma) * d[n] + beta * fprime * d[n - tau]
        steps += 1
        if steps % renorm == 0:
            norm = 0.0
            for k in range(n + 1 - tau, n + 2):
                norm += d[k] * d[k]
            norm = math.sqrt(norm)
            total += math.log(norm)
            for k in range(n + 1 - tau, n + 2):
                d[k] /= norm
    return total / steps


def lyapunov_exponent(
    params: MackeyGlass | None = None, n_steps: int = 200_000, transient: int = 2_000, **kw
) -> float:
    """Largest Lyapunov exponent (per step) of the discrete map, from its tangent dynamics.

    A tangent vector of the delay state ``(y[n], ..., y[n - tau])`` is carried along a
    long orbit and renormalised every 10 steps; the exponent is the mean log growth.
    Measured: ~0.0088 (tau 18) and ~0.0100 (tau 21) per step, i.e. Lyapunov times of
    ~113 and ~100 steps.
    """
    p = params or MackeyGlass(**kw)
    if n_steps < 1000:
        raise ValueError(f"n_steps must be >= 1000 for a stable estimate, got {n_steps!r}")
    y = mackey_glass(n_steps + transient, p).raw[transient:]
    return float(_lyapunov(y, p.tau, p.beta, p.gamma, p.exponent, 10))
