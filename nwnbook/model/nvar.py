"""A next-generation reservoir computer (NVAR): delayed inputs and their monomials.

The NG-RC of Gauthier et al. (2021, Eq. 5-7) has no reservoir: its feature vector for
input ``m`` is a constant, the linear part of ``k`` delayed inputs with stride ``s``

.. math::

    \\mathbb{O}_{\\mathrm{lin},m} = (u_m, u_{m-s}, \\ldots, u_{m-(k-1)s}),

and the unique monomials of degree ``p`` of that linear part
(:math:`\\binom{k + p - 1}{p}` of them; ``p = 2`` is the paper's linear + quadratic
NG-RC, ``p = 3`` linear + cubic):

.. math::

    \\mathbb{O}_m = 1 \\oplus \\mathbb{O}_{\\mathrm{lin},m} \\oplus
    \\lceil \\mathbb{O}_{\\mathrm{lin},m}^{\\otimes p} \\rceil .

The linear part is ordered most recent first and the monomials as
``itertools.combinations_with_replacement`` of its indices, the same order as
ReservoirPy's ``NVAR`` node (a test checks the two agree; ReservoirPy has no constant,
which its readout adds instead).

Examples
--------
>>> nvar = Nvar(delays=2, stride=1, order=2)
>>> nvar.features(np.array([1.0, 2.0, 3.0]))[1:]  # needs (k-1)s = 1 earlier input
array([[1., 3., 2., 9., 6., 4.]])
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ..errors import NwnbookError, check_int

__all__ = ["Nvar"]


@dataclass(frozen=True)
class Nvar:
    """The NG-RC feature map.

    Parameters
    ----------
    delays : int
        Delayed inputs ``k`` in the linear part (1-50).
    stride : int
        Steps ``s`` between them (1-100).
    order : int
        Degree ``p`` of the monomials (2 or 3).
    """

    delays: int = 2
    stride: int = 1
    order: int = 2

    def __post_init__(self) -> None:
        check_int("delays", self.delays, low=1, high=50)
        check_int("stride", self.stride, low=1, high=100)
        check_int("order (2 or 3)", self.order, low=2, high=3)

    @property
    def history(self) -> int:
        """Earlier inputs the first feature vector needs, ``(k - 1) s``."""
        return (self.delays - 1) * self.stride

    @property
    def n_features(self) -> int:
        """Length of the feature vector: ``1 + k + C(k + p - 1, p)``."""
        return 1 + self.delays + len(self._monomials)

    @property
    def _monomials(self) -> tuple[tuple[int, ...], ...]:
        return tuple(itertools.combinations_with_replacement(range(self.delays), self.order))

    def features(self, u: np.ndarray) -> np.ndarray:
        """Feature vectors of every input of ``u`` (shape (M,)) that has its full history:
        rows for inputs ``history .. M-1``, shape (M - history, n_features); a shorter
        ``u`` is refused."""
        u = np.asarray(u, dtype=float)
        if u.ndim != 1 or u.size <= self.history:
            raise NwnbookError(
                f"an NVAR with delays={self.delays} and stride={self.stride} needs more than "
                f"{self.history} inputs; got shape {u.shape}"
            )
        n = u.size - self.history
        lin = np.stack(
            [u[self.history - j * self.stride :][:n] for j in range(self.delays)], axis=1
        )
        return self._assemble(lin)

    def step(self, window: np.ndarray) -> np.ndarray:
        """The feature vector of the last input of ``window``, the ``history + 1`` most
        recent inputs (oldest first), shape (n_features,)."""
        return self.features(np.asarray(window, dtype=float)[-(self.history + 1) :])[0]

    def _assemble(self, lin: np.ndarray) -> np.ndarray:
        mono = np.stack([np.prod(lin[:, list(idx)], axis=1) for idx in self._monomials], axis=1)
        return np.concatenate([np.ones((lin.shape[0], 1)), lin, mono], axis=1)
