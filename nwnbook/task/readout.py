"""Readout features (non-VN and virtual nodes) and the ridge readout with a skip connection.

Paper Eq. 3 (:eq:`eq-readout`): the prediction adds a skip connection to a linear
readout of the features, so the readout learns the residual ``y(t) - u(t)``; paper
Eq. 4 (:eq:`eq-ridge`) gives ``W_out`` by ridge regression for features ``R`` (d x N)
and residual targets ``Y`` (1 x N). It is solved from the
normal equations by a Cholesky factorisation (``d <= N``) or in its dual form
``Y (R^T R + lambda I)^{-1} R^T`` (``d > N``, e.g. 20 virtual nodes x 452 readout
nodes from 1,000 samples); never with an explicit inverse. When the system is not
numerically positive definite (tiny ``lambda``), the equivalent augmented least-squares
problem is solved instead.

Features:

- **non-VN**: the voltages (V) of the readout nodes at the single simulated step of
  each input value;
- **VN**: each input value is held for ``n_virtual`` sub-steps of ``dt = T / n_virtual``;
  the features are the voltages of the ``N_r,VN`` readout nodes at every sub-step,
  ``20 N_r,VN`` values per input.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..errors import NwnbookError

__all__ = ["RidgeProblem", "RidgeReadout", "fit_ridge", "select_readout_nodes", "vn_features"]


def select_readout_nodes(candidates: np.ndarray, n_readout: int, seed: int) -> np.ndarray:
    """A seeded, sorted choice of ``n_readout`` nodes among ``candidates``."""
    candidates = np.asarray(candidates)
    if not (1 <= n_readout <= candidates.size):
        raise NwnbookError(
            f"n_readout must lie in [1, {candidates.size}] (the free nodes), got {n_readout!r}"
        )
    rng = np.random.default_rng(seed)
    return np.sort(rng.choice(candidates, size=n_readout, replace=False))


def vn_features(voltages: np.ndarray, n_virtual: int) -> np.ndarray:
    """Group the sub-step voltages of each input value into one feature row.

    Parameters
    ----------
    voltages : numpy.ndarray, shape (S * n_virtual, R)
    n_virtual : int

    Returns
    -------
    numpy.ndarray, shape (S, n_virtual * R)
        Row ``m`` holds sub-steps ``0..n_virtual-1`` of input ``m``, node-major within
        each sub-step.

    Examples
    --------
    >>> import numpy as np
    >>> v = np.arange(12.0).reshape(6, 2)   # 3 inputs x 2 sub-steps, 2 readout nodes
    >>> vn_features(v, n_virtual=2)
    array([[ 0.,  1.,  2.,  3.],
           [ 4.,  5.,  6.,  7.],
           [ 8.,  9., 10., 11.]])
    """
    v = np.asarray(voltages)
    if v.ndim != 2 or v.shape[0] % n_virtual:
        raise NwnbookError(f"voltages must have shape (S * {n_virtual}, R), got {v.shape}")
    return v.reshape(v.shape[0] // n_virtual, n_virtual * v.shape[1])


@dataclass(frozen=True)
class RidgeReadout:
    """A fitted linear readout: ``y_hat = features @ weights + bias + skip``.

    Attributes
    ----------
    weights : numpy.ndarray, shape (d,)
    bias : float
        0 unless fitted with ``bias=True`` (unpenalised intercept).
    ridge : float
        The regularisation ``lambda``.
    solver : str
        ``"cholesky-primal"``, ``"cholesky-dual"`` or ``"lstsq"``.
    """

    weights: np.ndarray
    bias: float
    ridge: float
    solver: str

    def predict(self, features: np.ndarray, skip: np.ndarray | float) -> np.ndarray:
        """Eq. 3: ``features @ W_out + bias + skip``; features (N, d) or (d,)."""
        return np.asarray(features) @ self.weights + self.bias + skip


class RidgeProblem:
    """One set of features and targets, solved for any number of ridge values.

    The Gram matrix (primal ``X^T X`` when ``d <= N``, dual ``X X^T`` otherwise) and the
    right-hand side are computed once; each :meth:`solve` adds ``lambda`` to a copy of
    the diagonal and factors it (Cholesky), so a solve gives exactly what
    :func:`fit_ridge` gives for that ``lambda``, at a fraction of the cost when the Gram
    product dominates (virtual nodes: 9,000 features from 3,000 samples).

    Parameters
    ----------
    features : numpy.ndarray, shape (N, d)
    targets : numpy.ndarray, shape (N,)
        The values to predict, ``y(t)``.
    skip : numpy.ndarray, shape (N,)
        The skip-connection input ``u(t)``.
    bias : bool
        Fit an unpenalised intercept (by centring).

    Examples
    --------
    >>> import numpy as np
    >>> x = np.random.default_rng(0).standard_normal((50, 4))
    >>> y = x @ np.ones(4)
    >>> problem = RidgeProblem(x, y, skip=np.zeros(50))
    >>> [round(float(problem.solve(r).weights.sum()), 3) for r in (1e-6, 50.0)]
    [4.0, 2.03]
    """

    def __init__(
        self, features: np.ndarray, targets: np.ndarray, skip: np.ndarray, bias: bool = False
    ) -> None:
        x = np.asarray(features, dtype=np.float64)
        y = np.asarray(targets, dtype=np.float64) - np.asarray(skip, dtype=np.float64)
        if x.ndim != 2 or y.shape != (x.shape[0],):
            raise NwnbookError(
                f"features (N, d) and targets (N,) must agree, got {x.shape}, {y.shape}"
            )
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            raise NwnbookError("features and targets must be finite")
        self.x_mean = x.mean(axis=0) if bias else np.zeros(x.shape[1])
        self.y_mean = float(y.mean()) if bias else 0.0
        self.xc, self.yc = x - self.x_mean, y - self.y_mean
        n, d = self.xc.shape
        self.primal = d <= n
        if self.primal:
            self.gram = self.xc.T @ self.xc
            self.rhs = self.xc.T @ self.yc
        else:
            self.gram = self.xc @ self.xc.T

    def solve(self, ridge: float) -> RidgeReadout:
        """The readout for ``ridge`` (``lambda`` >= 0; 0 only if the system is well posed)."""
        if not (np.isfinite(ridge) and ridge >= 0):
            raise NwnbookError(f"ridge (lambda) must be a finite number >= 0, got {ridge!r}")
        xc, yc = self.xc, self.yc
        gram = self.gram.copy()
        gram[np.diag_indices(gram.shape[0])] += ridge
        try:
            if self.primal:
                w = scipy.linalg.cho_solve(scipy.linalg.cho_factor(gram), self.rhs)
                solver = "cholesky-primal"
            else:
                w = xc.T @ scipy.linalg.cho_solve(scipy.linalg.cho_factor(gram), yc)
                solver = "cholesky-dual"
        except np.linalg.LinAlgError:
            d = xc.shape[1]
            aug = np.vstack([xc, np.sqrt(ridge) * np.eye(d)])
            w = scipy.linalg.lstsq(aug, np.concatenate([yc, np.zeros(d)]))[0]
            solver = "lstsq"
        return RidgeReadout(
            weights=w,
            bias=self.y_mean - float(self.x_mean @ w),
            ridge=float(ridge),
            solver=solver,
        )


def fit_ridge(
    features: np.ndarray, targets: np.ndarray, skip: np.ndarray, ridge: float, bias: bool = False
) -> RidgeReadout:
    """Fit Eq. 4 on the residual ``targets - skip``.

    Parameters
    ----------
    features : numpy.ndarray, shape (N, d)
    targets : numpy.ndarray, shape (N,)
        The values to predict, ``y(t)``.
    skip : numpy.ndarray, shape (N,)
        The skip-connection input ``u(t)``.
    ridge : float
        ``lambda`` >= 0 (0 only if the system is well posed).
    bias : bool
        Fit an unpenalised intercept (by centring).

    Notes
    -----
    Paper Eq. 4 (:eq:`eq-ridge`) on the residual ``targets - skip``: the prediction of
    Eq. 3 (:eq:`eq-readout`) is then ``features @ W_out + skip``.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.random.default_rng(0).standard_normal((200, 3))
    >>> u = np.zeros(200)
    >>> y = x @ np.array([1.0, -2.0, 0.5]) + u
    >>> fit = fit_ridge(x, y, skip=u, ridge=1e-9)
    >>> fit.weights.round(6), fit.solver
    (array([ 1. , -2. ,  0.5]), 'cholesky-primal')
    """
    return RidgeProblem(features, targets, skip, bias=bias).solve(ridge)
