"""Choosing a non-VN readout subset: which ``k`` free nodes the readout reads.

The paper's non-VN readout reads every free node and names a selection of readout
nodes as an open question. :func:`select_columns` picks ``k`` of the ``F`` candidate
columns by one of :data:`SELECTIONS`; the data-driven criteria see only the
teacher-forced training rows (features ``X``, shape (N, F), and the readout's residual
targets ``r = u(t + 1) - u(t)`` of Eq. 3, shape (N,)), never the autonomous window.

================  ============================================================================
criterion         picks
================  ============================================================================
``random``        a seeded uniform choice (the same nodes as
                  :func:`nwnbook.task.readout.select_readout_nodes` with that seed)
``far``           the nodes farthest, in junction hops, from the nearest input electrode
                  (ties in a seeded order): the voltages the drive reaches last
``variance``      the largest training variance ``Var(X_j)``: the most active nodes
``decorrelated``  column-pivoted QR of the standardised training features: each next
                  column has the largest part not spanned by those already chosen
``greedy``        forward selection by orthogonal least squares on the training rows: each
                  next column most reduces the residual sum of squares of ``r``
================  ============================================================================

Orthogonal least squares (Chen, Billings and Luo 1989): with ``q_j`` the part of the
centred column ``X_j`` orthogonal to the columns chosen so far and ``e`` the part of the
centred target orthogonal to them, the next column maximises the error reduction

.. math::

    \\Delta_j = \\frac{(q_j^\\top e)^2}{q_j^\\top q_j},

after which ``q`` of the chosen column is projected out of every candidate and out of
``e``. A candidate whose remaining squared norm is below ``1e-10`` of its own is
collinear with the chosen ones and is not taken.

Examples
--------
>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> X = rng.normal(size=(200, 6))
>>> r = 2.0 * X[:, 4] - X[:, 1]
>>> select_columns("greedy", 2, X, r, seed=0)
array([1, 4])
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
import scipy.sparse.csgraph

from ..errors import NwnbookError
from .readout import select_readout_nodes

if TYPE_CHECKING:
    from ..model.network import NanowireNetwork

__all__ = ["SELECTIONS", "input_hops", "select_columns"]

SELECTIONS = ("random", "far", "variance", "decorrelated", "greedy")
"""The criteria of :func:`select_columns` (``ExperimentConfig.nonvn_select``)."""

_COLLINEAR = 1e-10


def select_columns(
    criterion: str,
    k: int,
    features: np.ndarray,
    residual: np.ndarray | None = None,
    hops: np.ndarray | None = None,
    seed: int = 0,
) -> np.ndarray:
    """The ``k`` columns of ``features`` that ``criterion`` picks, sorted.

    Parameters
    ----------
    criterion : str
        One of :data:`SELECTIONS`.
    k : int
        Columns to keep, ``1 <= k <= F``.
    features : numpy.ndarray, shape (N, F)
        Training rows of the candidate features (node voltages, V).
    residual : numpy.ndarray, shape (N,), optional
        The readout's training targets (``greedy`` only).
    hops : numpy.ndarray, shape (F,), optional
        Junction hops from each candidate node to the nearest input (``far`` only).
    seed : int
        Seed of ``random`` and of the order of ties for ``far``.

    Returns
    -------
    numpy.ndarray of int, shape (k,)
    """
    if criterion not in SELECTIONS:
        choices = ", ".join(SELECTIONS)
        raise NwnbookError(f"nonvn_select must be one of {choices}; got {criterion!r}")
    x = np.asarray(features, dtype=float)
    if x.ndim != 2:
        raise NwnbookError(f"features must have shape (N, F), got {x.shape}")
    n, f = x.shape
    if not (1 <= k <= f):
        raise NwnbookError(f"the readout subset must hold 1 to {f} nodes (the candidates), got {k}")
    if criterion == "random":
        chosen = select_readout_nodes(np.arange(f), k, seed)
    elif criterion == "far":
        if hops is None or np.shape(hops) != (f,):
            raise NwnbookError(f"criterion 'far' needs the hops of the {f} candidates")
        order = np.random.default_rng(seed).permutation(f)  # ties in a seeded order
        chosen = order[np.argsort(-np.asarray(hops)[order], kind="stable")[:k]]
    elif criterion == "variance":
        chosen = np.argsort(-x.var(axis=0), kind="stable")[:k]
    elif criterion == "decorrelated":
        chosen = _pivoted_qr(x, k)
    else:
        if residual is None or np.shape(residual) != (n,):
            raise NwnbookError(f"criterion 'greedy' needs the {n} training targets")
        chosen = _forward_ols(x, np.asarray(residual, dtype=float), k)
    return np.sort(np.asarray(chosen, dtype=np.int64))


def input_hops(network: NanowireNetwork, inputs: np.ndarray) -> np.ndarray:
    """Junction hops from every node to the nearest input electrode, shape (n_nodes,)
    (``inf`` for a node no path reaches)."""
    adjacency = network.adjacency_sparse(network.edges, network.n_nodes)
    hops = scipy.sparse.csgraph.shortest_path(
        adjacency, unweighted=True, indices=np.asarray(inputs, dtype=np.int64)
    )
    return hops.min(axis=0)


def _standardised(x: np.ndarray) -> np.ndarray:
    """Centred columns of unit norm (a constant column stays zero)."""
    c = x - x.mean(axis=0)
    norms = np.linalg.norm(c, axis=0)
    return c / np.where(norms > 0, norms, 1.0)


def _pivoted_qr(x: np.ndarray, k: int) -> np.ndarray:
    """The first ``k`` pivots of the column-pivoted QR of the standardised features."""
    _, pivots = scipy.linalg.qr(_standardised(x), mode="r", pivoting=True)
    return pivots[:k]


def _forward_ols(x: np.ndarray, r: np.ndarray, k: int) -> np.ndarray:
    """Forward selection by orthogonal least squares (module docstring); when fewer
    than ``k`` columns are independent, the rest are filled by the largest variance."""
    q = _standardised(x)  # candidates, made orthogonal to the chosen ones as they are taken
    e = r - r.mean()
    own = np.einsum("ij,ij->j", q, q)  # squared norms before any projection (1 or 0)
    chosen: list[int] = []
    free = np.ones(x.shape[1], dtype=bool)
    for _ in range(k):
        norms = np.einsum("ij,ij->j", q, q)
        ok = free & (norms > _COLLINEAR * np.maximum(own, 1e-300))
        if not ok.any():
            break
        score = np.where(ok, (q.T @ e) ** 2 / np.where(ok, norms, 1.0), -np.inf)
        j = int(np.argmax(score))
        v = q[:, j] / np.sqrt(norms[j])
        q -= np.outer(v, v @ q)
        e -= v * (v @ e)
        chosen.append(j)
        free[j] = False
    if len(chosen) < k:  # collinear leftovers: the most active of the rest
        rest = np.flatnonzero(free)
        chosen += list(rest[np.argsort(-x[:, rest].var(axis=0), kind="stable")[: k - len(chosen)]])
    return np.array(chosen)
