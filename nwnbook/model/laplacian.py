"""The weighted graph Laplacian of the network, restricted to the free nodes.

With junction conductances ``g`` (S) on the edges, ``L = B diag(g) B^T`` (``B`` the
node-edge incidence matrix) and Kirchhoff's current law at the free nodes reads
``L_ff V_f = -L_fe V_e`` (:eq:`eq-kirchhoff`), ``f`` the free nodes and ``e`` the
electrodes. This module assembles ``L_ff``, applies it without assembling it, and
measures how far a solution is from the law (:func:`kcl_residual`).

:class:`Wiring` is the network and its electrodes as the compiled kernels index them.

Examples
--------
>>> import numpy as np
>>> edges = np.array([[0, 1], [1, 2]])
>>> reduced_laplacian(np.array([1.0, 2.0]), edges, 3, free=np.array([1]))
array([[3.]])
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from .electrodes import free_nodes

__all__ = ["Wiring", "kcl_residual", "reduced_laplacian", "wiring"]


class Wiring(NamedTuple):
    """Edges and electrodes in the index form the compiled kernels use (int64 arrays)."""

    ea: np.ndarray
    """(E,) first end node of each junction (junction voltage ``V[ea] - V[eb]``)."""
    eb: np.ndarray
    """(E,) second end node."""
    fa: np.ndarray
    """(E,) position of ``ea`` among the free nodes, -1 for an electrode."""
    fb: np.ndarray
    """(E,) position of ``eb`` among the free nodes, -1 for an electrode."""
    free: np.ndarray
    """(n_f,) the free nodes."""
    inputs: np.ndarray
    """(K,) input electrodes."""
    ground: np.ndarray
    """Grounded nodes."""


def wiring(edges: np.ndarray, n_nodes: int, inputs: np.ndarray, ground: np.ndarray) -> Wiring:
    """The :class:`Wiring` of a network with the given (validated) electrodes."""
    free = free_nodes(n_nodes, inputs, ground)
    pos = -np.ones(n_nodes, dtype=np.int64)
    pos[free] = np.arange(free.size)
    ea = np.ascontiguousarray(edges[:, 0], dtype=np.int64)
    eb = np.ascontiguousarray(edges[:, 1], dtype=np.int64)
    return Wiring(
        ea, eb, pos[ea], pos[eb], free, np.asarray(inputs, np.int64), np.asarray(ground, np.int64)
    )


def reduced_laplacian(
    g: np.ndarray,
    edges: np.ndarray,
    n_nodes: int,
    free: np.ndarray,
    dtype: type = np.float64,
) -> np.ndarray:
    """Dense ``L_ff`` (n_f, n_f), the weighted Laplacian restricted to the free nodes ``free``.

    Parameters
    ----------
    g : numpy.ndarray, shape (E,)
        Junction conductances (S).
    edges : numpy.ndarray, shape (E, 2)
    n_nodes : int
    free : numpy.ndarray, shape (n_f,)
    dtype : numpy.float64 or numpy.float32
        Precision of the result; each entry is summed in float64 and rounded once
        (no node pair repeats, as :class:`~nwnbook.model.network.NanowireNetwork`
        checks).
    """
    pos = -np.ones(n_nodes, dtype=np.int64)
    pos[free] = np.arange(free.size)
    out = np.zeros((free.size, free.size), dtype=dtype)
    _assemble_reduced(g, edges[:, 0], edges[:, 1], pos, out)
    return out


@numba.njit(cache=True)
def _assemble_reduced(g, ea, eb, pos, out):  # pragma: no cover - compiled
    diag = np.zeros(out.shape[0])
    for k in range(g.size):
        i, j = pos[ea[k]], pos[eb[k]]
        if i >= 0:
            diag[i] += g[k]
        if j >= 0:
            diag[j] += g[k]
        if i >= 0 and j >= 0:
            out[i, j] -= g[k]
            out[j, i] -= g[k]
    for i in range(diag.size):
        out[i, i] = diag[i]


def kcl_residual(
    node_voltages: np.ndarray, g: np.ndarray, edges: np.ndarray, free: np.ndarray
) -> np.ndarray:
    """Net current (A) leaving each free node: zero when Kirchhoff's current law holds.

    Parameters
    ----------
    node_voltages : numpy.ndarray, shape (N,) or (S, N)
    g : numpy.ndarray, shape (E,) or (S, E)
    edges : numpy.ndarray, shape (E, 2)
    free : numpy.ndarray, shape (n_f,)

    Returns
    -------
    numpy.ndarray, shape (n_f,) or (S, n_f)
    """
    v = np.atleast_2d(node_voltages)
    gg = np.atleast_2d(g)
    current = gg * (v[:, edges[:, 0]] - v[:, edges[:, 1]])
    out = np.zeros_like(v)
    np.add.at(out, (slice(None), edges[:, 0]), current)
    np.add.at(out, (slice(None), edges[:, 1]), -current)
    res = out[:, free]
    return res[0] if np.ndim(node_voltages) == 1 else res


@numba.njit(cache=True, inline="always")
def lff_matvec(g, fa, fb, x, y):  # pragma: no cover - compiled
    """``y = L_ff x`` on free coordinates; ``fa``/``fb`` are free positions (-1 = electrode)."""
    y[:] = 0.0
    for k in range(g.size):
        i, j = fa[k], fb[k]
        if i >= 0 and j >= 0:
            f = g[k] * (x[i] - x[j])
            y[i] += f
            y[j] -= f
        elif i >= 0:
            y[i] += g[k] * x[i]
        elif j >= 0:
            y[j] += g[k] * x[j]
