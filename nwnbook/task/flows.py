"""Series sources from ordinary differential equations sampled at a fixed step.

A flow ``dx/dt = f(x)`` is integrated from a fixed initial state with SciPy's DOP853
(relative tolerance 1e-10), a transient is discarded, and one coordinate is sampled
every ``dt`` time units: one sample per input step of the reservoir. The largest
Lyapunov exponent per step is the flow's exponent per unit time times ``dt``.

:class:`Lorenz63` is the first such source; others follow the same pattern (a frozen
dataclass with ``kind``, ``rhs`` and ``lyapunov_per_time``) and are registered in
:data:`nwnbook.task.series.SOURCES`.

References
----------
.. [1] E. N. Lorenz, "Deterministic nonperiodic flow", J. Atmos. Sci. 20, 130-141
   (1963).
.. [2] J. C. Sprott, *Chaos and Time-Series Analysis* (Oxford University Press, 2003),
   table of Lyapunov exponents: 0.9056 per unit time for the Lorenz system [1]_.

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
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import NwnbookError, check_int, check_real

__all__ = ["Lorenz63"]


@dataclass(frozen=True)
class Lorenz63:
    """The Lorenz system sampled every ``dt`` time units, one coordinate predicted.

    Parameters
    ----------
    dt : float
        Sampling step (time units) between input values; default 0.02.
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

    kind = "lorenz63"
    lyapunov_per_time = 0.9056
    """Largest Lyapunov exponent (per unit time) at the default parameters [2]_."""

    def __post_init__(self) -> None:
        check_real("Lorenz63.dt", self.dt, 0, 1, low_open=True)
        check_int("Lorenz63.coordinate", self.coordinate, 0, 2)
        for name in ("sigma", "rho", "beta"):
            check_real(f"Lorenz63.{name}", getattr(self, name), low=0, low_open=True)
        check_real("Lorenz63.transient", self.transient, low=0)

    def rhs(self, _t: float, x: np.ndarray) -> np.ndarray:
        """The vector field ``f(x)``."""
        return np.array(
            [
                self.sigma * (x[1] - x[0]),
                x[0] * (self.rho - x[2]) - x[1],
                x[0] * x[1] - self.beta * x[2],
            ]
        )

    @property
    def slug(self) -> str:
        """``lorenz63-<coordinate>-dt<dt>``."""
        return f"{self.kind}-{'xyz'[self.coordinate]}-dt{self.dt:g}"

    @property
    def label(self) -> str:
        """Name for figures and tables."""
        return f"Lorenz {'xyz'[self.coordinate]}, Δt = {self.dt:g}"

    def generate(self, n_steps: int) -> np.ndarray:
        """``n_steps`` samples of the chosen coordinate after the transient, shape (n_steps,)."""
        check_int("n_steps", n_steps, low=2)
        times = self.transient + self.dt * np.arange(n_steps)
        sol = solve_ivp(
            self.rhs,
            (0.0, times[-1]),
            np.array([1.0, 1.0, 1.0]),
            method="DOP853",
            t_eval=times,
            rtol=1e-10,
            atol=1e-10,
        )
        if not sol.success:
            raise NwnbookError(f"integrating {self.slug} failed: {sol.message}")
        return sol.y[self.coordinate]

    def lyapunov_exponent(self) -> float:
        """Largest Lyapunov exponent per sampling step."""
        return self.lyapunov_per_time * self.dt

    def to_dict(self) -> dict:
        """JSON-ready parameters with the source's ``kind``."""
        return {"kind": self.kind, **asdict(self)}
