"""How a scalar input u(t) becomes electrode voltages.

The paper says the ``N_i = 25`` input nodes are "used to send the same MG input
signal", scaled by an amplitude ``alpha``. Two readings are implemented:

``uniform``
    The literal one: every input electrode at ``alpha * u(t)`` (V).
``weighted``
    The group's reference code: electrode ``j`` at ``W_j u(t) + b_j`` with
    ``W_j ~ U(-alpha, alpha)`` and ``b_j = s_j U(2.5 alpha, 5 alpha)``, ``s_j = +-1``
    with equal probability, all seeded; the drain (ground) at 0 V.

**Default: weighted.** With identical voltages on all inputs and one ground, every
node voltage is ``alpha u(t)`` times a factor set by the conductances alone; the
reservoir is then nearly linear in u and, in a prototype on the paper's network, closed-
loop accuracy never rose above the predict-the-mean floor (0.66-0.74, DESIGN 6.1),
while the weighted scheme reached the paper's level. The issue asks to measure both;
the book reports both.

The normalisation of u is explicit: ``centred`` (the MG series minus its mean, the
paper's "mean-centred") or ``standardised`` (also divided by its standard deviation,
~0.25 for tau 18), which changes what ``alpha`` means by ~4x. Its statistics come from
the teacher-forced part of the series only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import NwnbookError, check_int, check_real

__all__ = ["InputMap", "InputScheme", "Normaliser", "make_input_map"]

SCHEMES = ("weighted", "uniform")
NORMALISATIONS = ("centred", "standardised")


@dataclass(frozen=True)
class InputScheme:
    """How u(t) is scaled and distributed over the input electrodes.

    Parameters
    ----------
    kind : {"weighted", "uniform"}
    alpha : float
        Input amplitude ``alpha`` (V per unit of normalised u), > 0.
    normalisation : {"centred", "standardised"}
    """

    kind: str = "weighted"
    alpha: float = 0.5
    normalisation: str = "centred"

    def __post_init__(self) -> None:
        if self.kind not in SCHEMES:
            raise NwnbookError(
                f"input scheme (InputScheme.kind) must be one of {SCHEMES}, got {self.kind!r}"
            )
        if self.normalisation not in NORMALISATIONS:
            raise NwnbookError(
                f"InputScheme.normalisation must be one of {NORMALISATIONS}, "
                f"got {self.normalisation!r}"
            )
        check_real("InputScheme.alpha", self.alpha, 0, 100, low_open=True, unit="V")


@dataclass(frozen=True)
class Normaliser:
    """``u = (y - mean) / scale`` with statistics of the teacher-forced signal."""

    mean: float
    scale: float

    @classmethod
    def fit(cls, y: np.ndarray, normalisation: str) -> Normaliser:
        """Statistics of ``y`` (the training signal) for ``normalisation``."""
        y = np.asarray(y, dtype=np.float64)
        scale = float(y.std()) if normalisation == "standardised" else 1.0
        if not scale > 0:
            raise NwnbookError("the training signal is constant; cannot standardise it")
        return cls(mean=float(y.mean()), scale=scale)

    def forward(self, y: np.ndarray | float) -> np.ndarray:
        """Signal -> normalised input u."""
        return (np.asarray(y, dtype=np.float64) - self.mean) / self.scale

    def inverse(self, u: np.ndarray | float) -> np.ndarray:
        """Normalised input u -> signal."""
        return np.asarray(u, dtype=np.float64) * self.scale + self.mean


@dataclass(frozen=True)
class InputMap:
    """Electrode voltages ``V_j(t) = weights_j u(t) + bias_j`` (V).

    Attributes
    ----------
    weights, bias : numpy.ndarray, shape (K,)
    scheme : InputScheme
    seed : int
    """

    weights: np.ndarray
    bias: np.ndarray
    scheme: InputScheme
    seed: int

    def voltages(self, u: np.ndarray | float) -> np.ndarray:
        """Electrode voltages for normalised inputs ``u`` (S,) -> (S, K), or scalar -> (K,)."""
        u = np.asarray(u, dtype=np.float64)
        return u[..., None] * self.weights + self.bias


def make_input_map(scheme: InputScheme, n_inputs: int, seed: int) -> InputMap:
    """Seeded input weights and biases of ``scheme`` for ``n_inputs`` electrodes.

    Examples
    --------
    >>> imap = make_input_map(InputScheme("weighted", alpha=1.0), n_inputs=3, seed=0)
    >>> imap.voltages(0.5).shape, bool(((abs(imap.bias) >= 2.5) & (abs(imap.bias) <= 5)).all())
    ((3,), True)
    >>> make_input_map(InputScheme("uniform", alpha=0.2), 3, seed=0).voltages(1.0)
    array([0.2, 0.2, 0.2])
    """
    check_int("n_inputs", n_inputs, low=1)
    a = float(scheme.alpha)
    if scheme.kind == "uniform":
        return InputMap(np.full(n_inputs, a), np.zeros(n_inputs), scheme, seed)
    rng = np.random.default_rng(seed)
    weights = rng.uniform(-a, a, n_inputs)
    bias = rng.choice([-1.0, 1.0], n_inputs) * rng.uniform(2.5 * a, 5.0 * a, n_inputs)
    return InputMap(weights, bias, scheme, seed)
