"""Memristive junction model: the state equation (paper Eq. 1) and tunnelling conductance.

Each nanowire-nanowire junction carries a filament state ``lambda`` (V s, the time
integral of the over-threshold voltage, called "flux" in the group's code). The state
grows when the junction voltage exceeds ``v_set``, holds between the two thresholds,
and decays towards zero below ``v_reset`` (paper Eq. 1, :eq:`eq-junction-state` in the
book's model page), integrated with an explicit Euler step of ``dt`` seconds and
clipped to ``[-lambda_max, lambda_max]``. The conductance is Simmons' low-voltage
tunnelling formula through a gap ``d`` (nm) in series with the filament resistance
``r_on``, in parallel with the residual ``r_off`` (:eq:`eq-conductance`)
[Hochstetter et al. 2021]. The constants are those of the group's public simulator
(Xu et al. 2025; Zhu et al.); ``g`` spans 7.75e-8 S (``lambda = 0``) to 7.76e-5 S
(``|lambda| >= lambda_crit``).

The scalar kernels below are compiled with numba and are the single implementation
used both by the vectorised NumPy functions of this module and by the simulator's
fused time loop (:mod:`nwnbook.model.simulate`). They take the constants as a
:class:`JunctionConstants` record (:meth:`JunctionParams.constants`).

Examples
--------
>>> import numpy as np
>>> p = JunctionParams()
>>> g = conductance(np.array([0.0, 0.02]), p)
>>> bool(g[1] / g[0] > 900)   # about three orders of magnitude
True
>>> update_state(np.array([0.0]), np.array([0.02]), dt=0.05, params=p)  # eta (|v| - V_set) dt
array([0.0005])
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import NamedTuple

import numba
import numpy as np

from ..errors import NwnbookError, check_real

__all__ = [
    "JunctionConstants",
    "JunctionParams",
    "conductance",
    "state_rate",
    "update_state",
]


class JunctionConstants(NamedTuple):
    """The junction constants as the compiled kernels read them (derived from
    :class:`JunctionParams` by :meth:`JunctionParams.constants`)."""

    v_set: float
    """Growth threshold (V)."""
    v_reset: float
    """Decay threshold (V)."""
    boost: float
    """Decay-rate factor b."""
    eta: float
    """Rate prefactor (dimensionless: lambda in V s grows at eta x volts)."""
    lambda_crit: float
    """State at which the gap closes (V s)."""
    lambda_max: float
    """Bound on ``|lambda|`` (V s)."""
    r_on: float
    """Filament resistance (Ohm)."""
    g_residual: float
    """Residual conductance 1/R_off (S)."""
    gap_max: float
    """Gap at lambda = 0 (nm)."""
    gap_exponent: float
    """C_0 phi^2: the exponent per nm of gap."""
    tunnel_prefactor: float
    """2 / (A sqrt(phi) J_1): R_t = prefactor d^2 exp(gap_exponent d)."""
    decay_stops_at_zero: bool
    """Clamp a decay step that would cross zero."""


@dataclass(frozen=True)
class JunctionParams:
    """Constants of the memristive junction model (paper Eq. 1 and the tunnelling conductance).

    Parameters
    ----------
    v_set : float
        Growth threshold ``V_set`` (V). Default 0.01 V.
    v_reset : float
        Decay threshold ``V_reset`` (V). Default 0.005 V.
    boost : float
        Decay-rate factor ``b`` (dimensionless). Default 10.
    eta : float
        Rate prefactor (dimensionless: d lambda/dt in V = eta x volts); multiplies both
        branches of Eq. 1. Default 1.
    lambda_crit : float
        State at which the tunnelling gap closes, ``lambda_crit`` (V s). Default 0.01.
    lambda_max : float
        Bound on ``|lambda|`` (V s). Default 0.015.
    r_on : float
        Filament (on) resistance ``R_on`` (Ohm). Default 12.9 kOhm (~1/G_0).
    r_off : float
        Residual (off) resistance ``R_off`` (Ohm). Default 12.9 MOhm.
    gap_max : float
        Tunnelling gap ``d`` at ``lambda = 0`` (nm). Default 5.
    phi : float
        Barrier height ``phi`` (V). Default 0.81.
    c0 : float
        Simmons exponent constant ``C_0`` (1/(nm V^0.5) in the group's units). Default 10.19.
    j1 : float
        Simmons current-density constant ``J_1``. Default 4.71307e-5.
    area : float
        Filament tip area constant ``A``. Default 0.17.
    decay_stops_at_zero : bool
        ``False`` (default) reproduces the published decay branch: ``sgn(lambda)`` is
        evaluated before the step, so a decaying state overshoots zero and chatters
        around it with amplitude up to ``eta * b * v_reset * dt``. ``True`` clamps a
        decay step that would cross zero to exactly zero (a documented departure).
    """

    v_set: float = 0.01
    v_reset: float = 0.005
    boost: float = 10.0
    eta: float = 1.0
    lambda_crit: float = 0.01
    lambda_max: float = 0.015
    r_on: float = 12.9e3
    r_off: float = 12.9e6
    gap_max: float = 5.0
    phi: float = 0.81
    c0: float = 10.19
    j1: float = 4.71307e-5
    area: float = 0.17
    decay_stops_at_zero: bool = False

    def __post_init__(self) -> None:
        positive = (
            "v_set",
            "boost",
            "eta",
            "lambda_crit",
            "lambda_max",
            "r_on",
            "r_off",
            "gap_max",
            "phi",
            "c0",
            "j1",
            "area",
        )
        for name in positive:
            check_real(f"JunctionParams.{name}", getattr(self, name), low=0, low_open=True)
        check_real("JunctionParams.v_reset (<= v_set)", self.v_reset, 0, self.v_set, unit="V")
        if self.lambda_max < self.lambda_crit:
            raise NwnbookError(
                f"JunctionParams.lambda_max must be >= lambda_crit={self.lambda_crit}, "
                f"got {self.lambda_max!r}"
            )
        if self.r_on >= self.r_off:
            raise NwnbookError(
                f"JunctionParams.r_on must be < r_off={self.r_off}, got {self.r_on!r}"
            )

    def constants(self) -> JunctionConstants:
        """The record the compiled kernels take."""
        return JunctionConstants(
            v_set=float(self.v_set),
            v_reset=float(self.v_reset),
            boost=float(self.boost),
            eta=float(self.eta),
            lambda_crit=float(self.lambda_crit),
            lambda_max=float(self.lambda_max),
            r_on=float(self.r_on),
            g_residual=1.0 / self.r_off,
            gap_max=float(self.gap_max),
            gap_exponent=float(self.c0 * self.phi**2),
            tunnel_prefactor=2.0 / self.area / math.sqrt(self.phi) / self.j1,
            decay_stops_at_zero=bool(self.decay_stops_at_zero),
        )

    @property
    def g_off(self) -> float:
        """Conductance at ``lambda = 0`` (S)."""
        return float(conductance(np.zeros(1), self)[0])

    @property
    def g_on(self) -> float:
        """Conductance at ``|lambda| >= lambda_crit`` (S): ``1/R_on + 1/R_off``."""
        return 1.0 / self.r_on + 1.0 / self.r_off

    def to_dict(self) -> dict[str, float | bool]:
        """Plain dictionary (for JSON provenance)."""
        return asdict(self)


@numba.njit(cache=True, inline="always")
def g_scalar(lam: float, c: JunctionConstants) -> float:  # pragma: no cover - compiled
    """Tunnelling conductance g(lambda) (S) of one junction (:eq:`eq-conductance`)."""
    d = c.gap_max * (c.lambda_crit - abs(lam)) / c.lambda_crit
    if d <= 0.0:
        return 1.0 / c.r_on + c.g_residual
    r_t = c.tunnel_prefactor * d * d * math.exp(c.gap_exponent * d)
    return 1.0 / (r_t + c.r_on) + c.g_residual


@numba.njit(cache=True, inline="always")
def rate_scalar(lam: float, v: float, c: JunctionConstants) -> float:  # pragma: no cover
    """Right-hand side of Eq. 1, d(lambda)/dt (V), for junction voltage ``v`` (V).

    Written with selects rather than branches: the decay branch's sign flips from step
    to step for junctions chattering around zero, so a branch would be mispredicted
    about half the time (the time loop calls this for every junction every step).
    """
    av = abs(v)
    grow = c.eta * (av - c.v_set) * (1.0 if v > 0.0 else -1.0)
    sgn = (1.0 if lam > 0.0 else 0.0) - (1.0 if lam < 0.0 else 0.0)
    decay = c.eta * c.boost * (av - c.v_reset) * sgn
    return grow if av > c.v_set else (decay if av < c.v_reset else 0.0)


@numba.njit(cache=True, inline="always")
def step_scalar(lam: float, v: float, dt: float, c: JunctionConstants) -> float:  # pragma: no cover
    """One Euler step of Eq. 1 with clipping to +-lambda_max; optional stop at zero."""
    new = lam + dt * rate_scalar(lam, v, c)
    crossed = c.decay_stops_at_zero and abs(v) < c.v_reset and new * lam < 0.0
    new = 0.0 if crossed else new
    return min(max(new, -c.lambda_max), c.lambda_max)


@numba.njit(cache=True)
def _conductance_array(lam: np.ndarray, c: JunctionConstants) -> np.ndarray:  # pragma: no cover
    out = np.empty_like(lam)
    for i in range(lam.size):
        out[i] = g_scalar(lam[i], c)
    return out


@numba.njit(cache=True)
def _rate_array(
    lam: np.ndarray, v: np.ndarray, c: JunctionConstants
) -> np.ndarray:  # pragma: no cover
    out = np.empty_like(lam)
    for i in range(lam.size):
        out[i] = rate_scalar(lam[i], v[i], c)
    return out


@numba.njit(cache=True)
def _step_array(
    lam: np.ndarray, v: np.ndarray, dt: float, c: JunctionConstants
) -> np.ndarray:  # pragma: no cover
    out = np.empty_like(lam)
    for i in range(lam.size):
        out[i] = step_scalar(lam[i], v[i], dt, c)
    return out


def _as_float_array(name: str, x: np.ndarray | float) -> np.ndarray:
    arr = np.ascontiguousarray(np.asarray(x, dtype=np.float64)).ravel()
    if not np.all(np.isfinite(arr)):
        raise NwnbookError(f"{name} must be finite (no NaN or inf)")
    return arr


def conductance(lam: np.ndarray | float, params: JunctionParams | None = None) -> np.ndarray:
    """Junction conductance g(lambda) (S), the tunnelling formula above.

    Parameters
    ----------
    lam : array_like, shape (E,)
        Junction states (V s).
    params : JunctionParams, optional
        Model constants; defaults to :class:`JunctionParams()`.

    Returns
    -------
    numpy.ndarray, shape (E,)
        Conductances (S), between ``1/(R_t(d_max)+R_on) + 1/R_off`` and ``1/R_on + 1/R_off``.
    """
    p = params or JunctionParams()
    arr = _as_float_array("lam", lam)
    return _conductance_array(arr, p.constants()).reshape(np.shape(lam))


def state_rate(
    lam: np.ndarray | float, v: np.ndarray | float, params: JunctionParams | None = None
) -> np.ndarray:
    """Right-hand side of paper Eq. 1, d(lambda)/dt (V) for junction voltages ``v`` (V).

    Parameters
    ----------
    lam, v : array_like, shape (E,)
        Junction states (V s) and junction voltages (V).
    params : JunctionParams, optional
    """
    p = params or JunctionParams()
    lam_arr, v_arr = _as_float_array("lam", lam), _as_float_array("v", v)
    if lam_arr.shape != v_arr.shape:
        raise NwnbookError(
            f"lam and v must have the same shape, got {lam_arr.shape} and {v_arr.shape}"
        )
    return _rate_array(lam_arr, v_arr, p.constants()).reshape(np.shape(lam))


def update_state(
    lam: np.ndarray | float,
    v: np.ndarray | float,
    dt: float,
    params: JunctionParams | None = None,
) -> np.ndarray:
    """One explicit Euler step of paper Eq. 1, clipped to ``[-lambda_max, lambda_max]``.

    ``lambda(t + dt) = clip(lambda(t) + dt * rate(lambda(t), v(t)))``, with the optional
    stop at zero of ``JunctionParams(decay_stops_at_zero=True)``.

    Parameters
    ----------
    lam, v : array_like, shape (E,)
        Junction states (V s) and junction voltages (V) during the step.
    dt : float
        Time step (s), > 0.
    params : JunctionParams, optional

    Returns
    -------
    numpy.ndarray, shape (E,)
        The new states (V s).
    """
    p = params or JunctionParams()
    check_real("dt", dt, low=0, low_open=True, unit="s")
    lam_arr, v_arr = _as_float_array("lam", lam), _as_float_array("v", v)
    if lam_arr.shape != v_arr.shape:
        raise NwnbookError(
            f"lam and v must have the same shape, got {lam_arr.shape} and {v_arr.shape}"
        )
    return _step_array(lam_arr, v_arr, float(dt), p.constants()).reshape(np.shape(lam))
