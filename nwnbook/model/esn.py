"""An echo state network: the software reservoir the nanowire network is compared with.

A leaky-integrator ESN (Jaeger 2001; Lukoševičius 2012, Eq. 2-3) of ``N`` tanh units
driven by a scalar input ``u``:

.. math::

    x_m = (1 - a)\\, x_{m-1} + a \\tanh\\!\\left(W x_{m-1} + w_\\mathrm{in} u_m + b\\right)

with leak rate ``a``, a sparse random recurrent matrix ``W`` rescaled to spectral
radius ``rho``, input weights ``w_in`` uniform in ``[-s_in, s_in]`` and biases ``b``
uniform in ``[-s_b, s_b]``. The state ``x_m`` includes the input ``u_m`` (the same
convention as ReservoirPy's ``Reservoir`` node, which a test checks it against) and is
the feature vector the readout sees for input ``m``, as the node voltages are for the
nanowire network.

Examples
--------
>>> esn = make_esn(units=50, spectral_radius=0.9, seed=0)
>>> states = esn.run(np.sin(np.arange(20) / 3))
>>> states.shape, bool(np.all(np.abs(states) < 1))
((20, 50), True)

References
----------
H. Jaeger, "The 'echo state' approach to analysing and training recurrent neural
networks", GMD Report 148 (2001). M. Lukoševičius, "A practical guide to applying echo
state networks", in *Neural Networks: Tricks of the Trade* (2012).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..errors import NwnbookError, check_int, check_real

__all__ = ["EchoStateNetwork", "make_esn"]


@dataclass(frozen=True, eq=False)
class EchoStateNetwork:
    """A fixed ESN (weights drawn by :func:`make_esn`).

    Attributes
    ----------
    w : scipy.sparse.csr_array, shape (N, N)
        Recurrent weights.
    w_in : numpy.ndarray, shape (N,)
        Input weights (per unit of the normalised input).
    bias : numpy.ndarray, shape (N,)
    leak : float
        Leak rate ``a`` in (0, 1] (1: no leak).
    """

    w: sp.csr_array
    w_in: np.ndarray
    bias: np.ndarray
    leak: float

    @property
    def units(self) -> int:
        """Reservoir units ``N``."""
        return int(self.w_in.size)

    def step(self, x: np.ndarray, u: float) -> np.ndarray:
        """The state after input ``u`` from state ``x`` (shape (N,)), the equation above."""
        pre = self.w @ x + self.w_in * u + self.bias
        return (1.0 - self.leak) * x + self.leak * np.tanh(pre)

    def run(self, u: np.ndarray, x0: np.ndarray | None = None) -> np.ndarray:
        """States after each input of ``u`` (shape (M,)), from ``x0`` (zeros by
        default); shape (M, N)."""
        x = np.zeros(self.units) if x0 is None else np.asarray(x0, dtype=float)
        out = np.empty((len(u), self.units))
        for m, value in enumerate(np.asarray(u, dtype=float)):
            x = self.step(x, value)
            out[m] = x
        return out


def make_esn(
    units: int = 500,
    spectral_radius: float = 0.9,
    density: float = 0.02,
    input_scaling: float = 1.0,
    bias_scaling: float = 0.2,
    leak: float = 1.0,
    seed: int = 0,
    input_seed: int | None = None,
) -> EchoStateNetwork:
    """Draw an ESN.

    Parameters
    ----------
    units : int
        Reservoir units ``N`` (2 to 5,000: the spectral radius is found densely).
    spectral_radius : float
        Largest absolute eigenvalue ``rho`` of ``W`` after rescaling, in (0, 3].
    density : float
        Fraction of non-zero recurrent weights, in (0, 1] (drawn standard normal before
        rescaling; at least one per row).
    input_scaling, bias_scaling : float
        Half-widths ``s_in`` and ``s_b`` of the uniform input weights and biases (>= 0).
    leak : float
        Leak rate ``a`` in (0, 1].
    seed : int
        Seed of ``W``.
    input_seed : int, optional
        Seed of ``w_in`` and ``b`` (default: ``seed``).
    """
    units = check_int("units", units, low=2, high=5000)
    rho = check_real("spectral_radius", spectral_radius, 0, 3, low_open=True)
    density = check_real("density", density, 0, 1, low_open=True)
    s_in = check_real("input_scaling", input_scaling, 0, 1e3)
    s_b = check_real("bias_scaling", bias_scaling, 0, 1e3)
    leak = check_real("leak", leak, 0, 1, low_open=True)
    check_int("seed", seed, low=0)
    if input_seed is not None:
        check_int("input_seed", input_seed, low=0)
    rng = np.random.default_rng([seed, 0])
    per_row = max(1, round(density * units))
    rows = np.repeat(np.arange(units), per_row)
    cols = np.concatenate([rng.choice(units, per_row, replace=False) for _ in range(units)])
    w = sp.csr_array((rng.standard_normal(rows.size), (rows, cols)), shape=(units, units))
    radius = float(np.max(np.abs(np.linalg.eigvals(w.toarray()))))
    if radius == 0:
        raise NwnbookError(f"the drawn recurrent matrix is nilpotent (seed {seed}); use another")
    w = (w * (rho / radius)).tocsr()
    irng = np.random.default_rng([seed if input_seed is None else input_seed, 1])
    w_in = irng.uniform(-s_in, s_in, units)
    bias = irng.uniform(-s_b, s_b, units)
    return EchoStateNetwork(w, w_in, bias, leak)
