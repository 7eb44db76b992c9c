"""The discrete Mackey–Glass series (paper Eq. 2) and its largest Lyapunov exponent.

Paper Eq. 2 (:eq:`eq-mackey-glass` in the book's model page) with ``beta = 0.2``,
``gamma = 0.1``, ``p = 10``: the unit-step Euler discretisation of
the Mackey–Glass delay differential equation [1]_, the standard reservoir-computing
benchmark [2]_. The paper initialises it with "a
fixed sequence of 18 values" (``tau = 21`` needs 22); here the history
``y[0..tau]`` is a constant (default 1.2), the first ``washout`` (default 100) values
after it are discarded. :class:`MackeyGlass` is a series source
(:mod:`nwnbook.task.series`) for any integer delay ``tau >= 1``.

References
----------
.. [1] M. C. Mackey and L. Glass, "Oscillation and chaos in physiological control
   systems", Science 197, 287-289 (1977).
.. [2] H. Jaeger and H. Haas, "Harnessing nonlinearity: predicting chaotic systems and
   saving energy in wireless communication", Science 304, 78-80 (2004).

Examples
--------
>>> s = mackey_glass(500, MackeyGlass(tau=17))
>>> s.raw.shape
(500,)
>>> y, p = s.raw, s.params   # Eq. 2 holds along the series
>>> lag = y[100 - p.tau]
>>> bool(abs(y[101] - (y[100] - p.gamma * y[100] + p.beta * lag / (1 + lag**p.exponent))) < 1e-12)
True
>>> MackeyGlass(tau=18).slug
'tau18'
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from functools import lru_cache

import numba
import numpy as np

from ..errors import NwnbookError, check_int, check_real

__all__ = ["MGSeries", "MackeyGlass", "lyapunov_exponent", "mackey_glass"]


@dataclass(frozen=True)
class MackeyGlass:
    """Parameters of the discrete Mackey–Glass map (paper Eq. 2).

    Parameters
    ----------
    tau : int
        Delay (steps), any integer >= 1. The paper uses 18 and 21.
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

    kind = "mackey-glass"

    def __post_init__(self) -> None:
        check_int("MackeyGlass.tau", self.tau, low=1)
        check_int("MackeyGlass.washout", self.washout, low=0)
        for name in ("beta", "exponent", "history"):
            check_real(f"MackeyGlass.{name}", getattr(self, name), low=0, low_open=True)
        check_real("MackeyGlass.gamma", self.gamma, 0, 1, low_open=True, high_open=True)

    # ------------------------------------------------------------ series source
    @property
    def slug(self) -> str:
        """Short name for files and studies: ``tau<tau>`` (plus the changed fields)."""
        changed = [
            f"{f.name}{getattr(self, f.name):g}"
            for f in fields(self)
            if f.name != "tau" and getattr(self, f.name) != f.default
        ]
        return "-".join([f"tau{self.tau}", *changed])

    @property
    def label(self) -> str:
        """Name for figures and tables."""
        return f"Mackey–Glass τ = {self.tau}"

    def generate(self, n_steps: int) -> np.ndarray:
        """The raw series, shape (n_steps,) (:func:`mackey_glass`)."""
        return mackey_glass(n_steps, self).raw

    def lyapunov_exponent(self) -> float:
        """Largest Lyapunov exponent per step (:func:`lyapunov_exponent`, cached)."""
        return _cached_lyapunov(self)

    def to_dict(self) -> dict:
        """JSON-ready parameters with the source's ``kind``."""
        return {"kind": self.kind, **asdict(self)}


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
        raise NwnbookError("give either params or keyword arguments, not both")
    p = params or MackeyGlass(**kw)
    check_int("n_steps", n_steps, low=2)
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

    Examples
    --------
    >>> round(lyapunov_exponent(MackeyGlass(tau=18)), 4)
    0.0088
    """
    p = params or MackeyGlass(**kw)
    check_int("n_steps (for a stable estimate)", n_steps, low=1000)
    y = mackey_glass(n_steps + transient, p).raw[transient:]
    return float(_lyapunov(y, p.tau, p.beta, p.gamma, p.exponent, 10))


@lru_cache(maxsize=64)
def _cached_lyapunov(params: MackeyGlass) -> float:
    return lyapunov_exponent(params)
