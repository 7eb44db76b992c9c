"""Series sources from ordinary differential equations sampled at a fixed step.

A flow ``dx/dt = f(x)`` is integrated from a fixed initial state by the classical
fourth-order Runge–Kutta method at a fixed step ``h = dt / n`` (``n`` the smallest
integer with ``h`` at most the system's ``max_step``), compiled, so that the ~110,000
samples an evaluation window needs take milliseconds. A transient of at least
``transient`` time units is discarded, and one coordinate is sampled every ``dt`` time
units: one sample per input step of the reservoir. The largest Lyapunov exponent per
step is the flow's exponent per unit time times ``dt``. The fixed step makes the series
the same on every machine; like any numerical trajectory of a chaotic flow it departs
from the exact one after some Lyapunov times while staying on the attractor.

=====================  ===========================================  ==================
source                 system                                       exponent (1/time)
=====================  ===========================================  ==================
:class:`Lorenz63`      Lorenz (1963) [1]_                           0.9056 [4]_
:class:`Rossler`       Rössler (1976) [2]_                          0.0714 [4]_
:class:`HyperRossler`  Rössler's hyperchaos (1979) [3]_, 4-D        0.112 (and 0.019) [4]_
=====================  ===========================================  ==================

Each is a frozen dataclass with ``kind``, its parameters, the initial state ``x0``,
``max_step`` and ``lyapunov_per_time``, registered in :data:`nwnbook.task.series.SOURCES`;
the vector fields live in one compiled function (``_field``) and the integration and
sampling are shared (:class:`FlowSource`).

References
----------
.. [1] E. N. Lorenz, "Deterministic nonperiodic flow", J. Atmos. Sci. 20, 130-141
   (1963).
.. [2] O. E. Rössler, "An equation for continuous chaos", Phys. Lett. A 57, 397-398
   (1976).
.. [3] O. E. Rössler, "An equation for hyperchaos", Phys. Lett. A 71, 155-157 (1979).
.. [4] J. C. Sprott, *Chaos and Time-Series Analysis* (Oxford University Press, 2003),
   appendix A: Lyapunov exponents of the systems at these parameters.

Examples
--------
>>> src = Lorenz63(dt=0.02)
>>> y = src.generate(1000)
>>> y.shape, bool(-25 < y.min() < 0 < y.max() < 25)   # x swings between the two wings
((1000,), True)
>>> round(src.lyapunov_exponent(), 5)   # per step of 0.02 time units
0.01811
>>> src.slug
'lorenz63-x-dt0.02'
>>> Rossler().slug, HyperRossler().label
('rossler-x-dt0.15', 'hyperchaotic Rössler x, Δt = 0.1')
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numba
import numpy as np

from ..errors import NwnbookError, check_int, check_real

__all__ = ["FLOWS", "FlowSource", "HyperRossler", "Lorenz63", "Rossler"]


@dataclass(frozen=True)
class FlowSource:
    """What every flow source shares: sampling, the exponent per step, names, JSON.

    Subclasses define ``kind``, ``system`` (its branch of ``_field``),
    ``parameters`` (the names of its parameter fields, in ``_field``'s order),
    ``title`` (for labels), ``names`` (the coordinates), ``x0`` (the initial state),
    ``max_step`` (the largest Runge–Kutta step, time units), ``lyapunov_per_time`` (at
    the default parameters: with others the horizons in Lyapunov times are those of the
    defaults) and optionally ``positive`` (parameters that must be > 0), and the fields
    ``dt``, ``coordinate`` and ``transient``.
    """

    positive = ()  # parameters that must be > 0 (a class attribute, not a field)

    def _check(self) -> None:
        name = type(self).__name__
        check_real(f"{name}.dt", self.dt, 0, 1, low_open=True)
        check_int(f"{name}.coordinate", self.coordinate, 0, len(self.names) - 1)
        check_real(f"{name}.transient", self.transient, low=0)
        for p in self.parameters:
            if p in self.positive:
                check_real(f"{name}.{p}", getattr(self, p), low=0, low_open=True)
            else:
                check_real(f"{name}.{p}", getattr(self, p))

    @property
    def slug(self) -> str:
        """``<kind>-<coordinate>-dt<dt>``."""
        return f"{self.kind}-{self.names[self.coordinate]}-dt{self.dt:g}"

    @property
    def label(self) -> str:
        """Name for figures and tables."""
        return f"{self.title} {self.names[self.coordinate]}, Δt = {self.dt:g}"

    def generate(self, n_steps: int) -> np.ndarray:
        """``n_steps`` samples of the chosen coordinate after the transient, shape (n_steps,)."""
        check_int("n_steps", n_steps, low=2)
        n_sub = max(1, math.ceil(self.dt / self.max_step - 1e-9))
        h = self.dt / n_sub
        out, _ = _integrate(
            self.system,
            self._params(),
            np.array(self.x0, dtype=float),
            h,
            n_sub,
            math.ceil(self.transient / h - 1e-9),
            n_steps,
            self.coordinate,
        )
        if not np.all(np.isfinite(out)):
            raise NwnbookError(f"integrating {self.slug} diverged; check its parameters")
        return out

    def rhs(self, _t: float, x: np.ndarray) -> np.ndarray:
        """The vector field ``f(x)`` (``_field``)."""
        out = np.empty(len(self.x0))
        _field(self.system, self._params(), np.asarray(x, dtype=float), out)
        return out

    def _params(self) -> np.ndarray:
        return np.array([getattr(self, p) for p in self.parameters], dtype=float)

    def lyapunov_exponent(self) -> float:
        """Largest Lyapunov exponent per sampling step."""
        return self.lyapunov_per_time * self.dt

    def to_dict(self) -> dict:
        """JSON-ready parameters with the source's ``kind``."""
        return {"kind": self.kind, **asdict(self)}


@dataclass(frozen=True)
class Lorenz63(FlowSource):
    """The Lorenz system sampled every ``dt`` time units, one coordinate predicted.

    .. math:: \\dot x = \\sigma (y - x), \\quad \\dot y = x (\\rho - z) - y,
              \\quad \\dot z = x y - \\beta z

    Parameters
    ----------
    dt : float
        Sampling step (time units) between input values; default 0.02 (55 steps a
        Lyapunov time).
    coordinate : int
        0, 1 or 2 for x, y, z; default 0 (x, which visits both wings of the attractor,
        so its values carry the switching that makes the task hard).
    sigma, rho, beta : float
        The system's parameters; defaults 10, 28, 8/3 (the chaotic regime).
    transient : float
        Time units discarded before sampling; default 50.
    """

    dt: float = 0.02
    coordinate: int = 0
    sigma: float = 10.0
    rho: float = 28.0
    beta: float = 8.0 / 3.0
    transient: float = 50.0

    system = 0
    parameters = ("sigma", "rho", "beta")
    positive = ("sigma", "rho", "beta")
    max_step = 0.002
    kind = "lorenz63"
    title = "Lorenz"
    names = "xyz"
    x0 = (1.0, 1.0, 1.0)
    lyapunov_per_time = 0.9056
    """Largest Lyapunov exponent (per unit time) at the default parameters [4]_."""

    def __post_init__(self) -> None:
        self._check()


@dataclass(frozen=True)
class Rossler(FlowSource):
    """The Rössler system sampled every ``dt`` time units, one coordinate predicted.

    .. math:: \\dot x = -y - z, \\quad \\dot y = x + a y, \\quad \\dot z = b + z (x - c)

    Parameters
    ----------
    dt : float
        Sampling step (time units); default 0.15, about 40 samples per turn of the
        spiral (period ~6) and 93 steps a Lyapunov time.
    coordinate : int
        0, 1 or 2 for x, y, z; default 0 (x: the smooth spiral; z is a train of spikes).
    a, b, c : float
        Defaults 0.2, 0.2, 5.7 (the standard chaotic regime).
    transient : float
        Time units discarded; default 100.
    """

    dt: float = 0.15
    coordinate: int = 0
    a: float = 0.2
    b: float = 0.2
    c: float = 5.7
    transient: float = 100.0

    system = 1
    parameters = ("a", "b", "c")
    max_step = 0.01
    kind = "rossler"
    title = "Rössler"
    names = "xyz"
    x0 = (1.0, 1.0, 0.0)
    lyapunov_per_time = 0.0714
    """Largest Lyapunov exponent (per unit time) at the default parameters [4]_."""

    def __post_init__(self) -> None:
        self._check()


@dataclass(frozen=True)
class HyperRossler(FlowSource):
    """Rössler's four-dimensional hyperchaotic system (two positive exponents).

    .. math:: \\dot x = -y - z, \\quad \\dot y = x + a y + w, \\quad \\dot z = b + x z,
              \\quad \\dot w = -c z + d w

    Parameters
    ----------
    dt : float
        Sampling step (time units); default 0.1 (89 steps a Lyapunov time of the
        largest exponent).
    coordinate : int
        0-3 for x, y, z, w; default 0.
    a, b, c, d : float
        Defaults 0.25, 3, 0.5, 0.05 (Rössler's hyperchaotic regime).
    transient : float
        Time units discarded; default 100.
    """

    dt: float = 0.1
    coordinate: int = 0
    a: float = 0.25
    b: float = 3.0
    c: float = 0.5
    d: float = 0.05
    transient: float = 100.0

    system = 2
    parameters = ("a", "b", "c", "d")
    max_step = 0.005
    kind = "hyper-rossler"
    title = "hyperchaotic Rössler"
    names = "xyzw"
    x0 = (-10.0, -6.0, 0.0, 10.0)
    lyapunov_per_time = 0.112
    """Largest Lyapunov exponent (per unit time) at the default parameters [4]_; the
    second is 0.019."""

    def __post_init__(self) -> None:
        self._check()


FLOWS = (Lorenz63, Rossler, HyperRossler)
"""The flow sources."""


@numba.njit(cache=True)
def _field(system, p, x, out):  # pragma: no cover - compiled
    """``out = f(x)`` of flow ``system`` (0 Lorenz, 1 Rössler, 2 hyperchaotic Rössler)
    with parameters ``p`` in the order of the class's ``parameters``."""
    if system == 0:
        out[0] = p[0] * (x[1] - x[0])
        out[1] = x[0] * (p[1] - x[2]) - x[1]
        out[2] = x[0] * x[1] - p[2] * x[2]
    elif system == 1:
        out[0] = -x[1] - x[2]
        out[1] = x[0] + p[0] * x[1]
        out[2] = p[1] + x[2] * (x[0] - p[2])
    else:
        out[0] = -x[1] - x[2]
        out[1] = x[0] + p[0] * x[1] + x[3]
        out[2] = p[1] + x[0] * x[2]
        out[3] = -p[2] * x[2] + p[3] * x[3]


@numba.njit(cache=True)
def _integrate(system, p, x0, h, n_sub, skip, n_out, coordinate):  # pragma: no cover
    """Classical RK4 at step ``h``: ``skip`` steps, then ``n_out`` samples of
    ``x[coordinate]`` every ``n_sub`` steps (the first at once); returns the samples
    and the state at the last one."""
    x = x0.copy()
    work = np.empty((5, x.size))
    k1, k2, k3, k4, y = work[0], work[1], work[2], work[3], work[4]
    out = np.empty(n_out)
    total = skip + (n_out - 1) * n_sub
    j = 0
    for step in range(total + 1):
        if step >= skip and (step - skip) % n_sub == 0:
            out[j] = x[coordinate]
            j += 1
            if j == n_out:
                return out, x
        _field(system, p, x, k1)
        for i in range(x.size):
            y[i] = x[i] + 0.5 * h * k1[i]
        _field(system, p, y, k2)
        for i in range(x.size):
            y[i] = x[i] + 0.5 * h * k2[i]
        _field(system, p, y, k3)
        for i in range(x.size):
            y[i] = x[i] + h * k3[i]
        _field(system, p, y, k4)
        for i in range(x.size):
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return out, x
