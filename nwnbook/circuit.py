"""Kirchhoff solve of a resistor network with voltage electrodes.

Given junction conductances ``g`` (S) on the edges and fixed voltages on the electrode
nodes (inputs at their own voltages, grounds at 0 V), the free node voltages satisfy
Kirchhoff's current law at every free node:

.. math::

    \\sum_j g_{ij}\\,(V_i - V_j) = 0 \\quad (i \\text{ free})
    \\;\\Longleftrightarrow\\;
    L_{ff}\\,V_f = -L_{fe}\\,V_e,

with ``L = B diag(g) B^T`` the weighted graph Laplacian split into free (f) and
electrode (e) blocks. Two solvers live here:

- :func:`solve_mna_dense`: the published simulators' way, the full modified nodal
  analysis system of size ``(N + K)`` with one Lagrange row per electrode, solved by
  ``numpy.linalg.solve`` every step. It is the reference.
- :func:`pcg_solve`: preconditioned conjugate gradients on the reduced system
  ``L_ff``, compiled with numba, used by the time loop, with the preconditioners of
  :mod:`nwnbook.preconditioners`. It stops when the estimated error ``max |M^-1 r|``
  (V) falls below ``tol`` (an error-based stop: with a good warm start a
  residual-based stop ends too early).
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = [
    "check_electrodes",
    "choose_electrodes",
    "kcl_residual",
    "pcg_solve",
    "reduced_laplacian",
    "solve_mna_dense",
]


def choose_electrodes(
    n_nodes: int, n_inputs: int, seed: int, n_ground: int = 1
) -> tuple[np.ndarray, np.ndarray]:
    """Seeded choice of ``n_inputs`` input nodes and ``n_ground`` grounded nodes, disjoint.

    Returns
    -------
    inputs : numpy.ndarray, shape (n_inputs,)
    ground : numpy.ndarray, shape (n_ground,)
    """
    for name, value, low in (
        ("n_inputs", n_inputs, 1),
        ("n_ground", n_ground, 1),
        ("seed", seed, 0),
    ):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
            raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    if n_inputs + n_ground >= n_nodes:
        raise ValueError(
            f"n_inputs + n_ground must be < n_nodes={n_nodes} (a free node must remain), "
            f"got {n_inputs} + {n_ground}"
        )
    order = np.random.default_rng(seed).permutation(n_nodes)
    return np.sort(order[:n_inputs]), np.sort(order[n_inputs : n_inputs + n_ground])


def check_electrodes(
    n_nodes: int, inputs: np.ndarray | list[int], ground: np.ndarray | list[int]
) -> tuple[np.ndarray, np.ndarray]:
    """Validate electrode indices; return them as int64 arrays.

    Raises
    ------
    ValueError
        Naming the parameter: empty sets, indices outside ``[0, n_nodes - 1]``, repeated
        indices, a ground among the inputs, or no free node left.
    """
    result = []
    for name, idx in (("inputs", inputs), ("ground", ground)):
        arr = np.asarray(idx)
        if arr.ndim != 1 or arr.size == 0:
            raise ValueError(f"{name} must be a non-empty 1-D list of node indices, got {idx!r}")
        if not np.issubdtype(arr.dtype, np.integer):
            raise ValueError(f"{name} must hold integer node indices, got dtype {arr.dtype}")
        if arr.min() < 0 or arr.max() >= n_nodes:
            raise ValueError(f"{name} must lie in [0, {n_nodes - 1}], got {arr.tolist()}")
        if np.unique(arr).size != arr.size:
            raise ValueError(f"{name} must not repeat a node, got {arr.tolist()}")
        result.append(arr.astype(np.int64))
    overlap = np.intersect1d(result[0], result[1])
    if overlap.size:
        raise ValueError(f"ground must not be among the inputs; both hold {overlap.tolist()}")
    if result[0].size + result[1].size >= n_nodes:
        raise ValueError("inputs and ground must leave at least one free node")
    return result[0], result[1]


def solve_mna_dense(
    g: np.ndarray,
    edges: np.ndarray,
    n_nodes: int,
    electrodes: np.ndarray,
    electrode_voltages: np.ndarray,
) -> np.ndarray:
    """Reference solve: the full ``(N + K) x (N + K)`` MNA system with ``numpy.linalg.solve``.

    ``[[L, C], [C^T, 0]] [V; I] = [0; V_e]`` where ``C`` puts a unit entry at each
    electrode node, ``L`` is the weighted Laplacian and ``I`` the electrode currents.

    Parameters
    ----------
    g : numpy.ndarray, shape (E,)
        Junction conductances (S).
    edges : numpy.ndarray, shape (E, 2)
    n_nodes : int
    electrodes : numpy.ndarray, shape (K,)
        Electrode nodes (inputs and grounds).
    electrode_voltages : numpy.ndarray, shape (K,)
        Their voltages (V); 0 for grounds.

    Returns
    -------
    numpy.ndarray, shape (N,)
        Node voltages (V).
    """
    n, k = n_nodes, len(electrodes)
    a = np.zeros((n + k, n + k))
    a[edges[:, 0], edges[:, 1]] = -g
    a[edges[:, 1], edges[:, 0]] = -g
    a[np.arange(n), np.arange(n)] = -a[:n, :n].sum(axis=0)
    a[n + np.arange(k), electrodes] = 1.0
    a[electrodes, n + np.arange(k)] = 1.0
    rhs = np.zeros(n + k)
    rhs[n:] = electrode_voltages
    return np.linalg.solve(a, rhs)[:n]


def reduced_laplacian(
    g: np.ndarray, edges: np.ndarray, n_nodes: int, free: np.ndarray
) -> np.ndarray:
    """Dense ``L_ff``, the weighted Laplacian restricted to the free nodes ``free`` (n_f,)."""
    pos = -np.ones(n_nodes, dtype=np.int64)
    pos[free] = np.arange(free.size)
    return _assemble_reduced(g, edges[:, 0], edges[:, 1], pos, free.size)


@numba.njit(cache=True)
def _assemble_reduced(g, ea, eb, pos, n_free):  # pragma: no cover - compiled
    out = np.zeros((n_free, n_free))
    for k in range(g.size):
        i, j = pos[ea[k]], pos[eb[k]]
        if i >= 0:
            out[i, i] += g[k]
        if j >= 0:
            out[j, j] += g[k]
        if i >= 0 and j >= 0:
            out[i, j] -= g[k]
            out[j, i] -= g[k]
    return out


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
def _lff_matvec(g, fa, fb, x, y):  # pragma: no cover - compiled
    """y = L_ff x on free coordinates; ``fa``/``fb`` are free positions (-1 = electrode)."""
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


@numba.njit(cache=True)
def pcg_solve(v, g, ea, eb, fa, fb, free_idx, pc, tol, max_iter, work):  # pragma: no cover
    """Solve KCL for the free entries of ``v`` in place by preconditioned CG.

    Parameters
    ----------
    v : (N,) float64
        Node voltages (V): electrode entries fixed, free entries the initial guess.
    g : (E,) float64
        Conductances (S).
    ea, eb : (E,) int64
        Edge end nodes. ``fa``, ``fb``: their free positions (-1 for electrodes).
    free_idx : (n_f,) int64
        Free nodes.
    pc : tuple
        A preconditioner state (:func:`nwnbook.preconditioners.build`), applied with
        :func:`nwnbook.preconditioners.apply`.
    tol : float
        Stop when the estimated error ``max |z|`` (V) is at most ``tol``.
    max_iter : int
    work : (6, n_f) float64 scratch; ``work[5]`` receives the diagonal of ``L_ff``.

    Returns
    -------
    int
        Iterations used, or -1 if ``max_iter`` was reached without convergence.
    """
    n_f = free_idx.size
    r, z, p, ap, diag = work[0], work[1], work[2], work[3], work[5]
    # r = -(current leaving each free node); diag = sum of incident conductances.
    r[:] = 0.0
    diag[:] = 0.0
    for k in range(g.size):
        cur = g[k] * (v[ea[k]] - v[eb[k]])
        i, j = fa[k], fb[k]
        if i >= 0:
            r[i] -= cur
            diag[i] += g[k]
        if j >= 0:
            r[j] += cur
            diag[j] += g[k]
    _apply_pc(pc, diag, r, z)
    rz = 0.0
    for i in range(n_f):
        rz += r[i] * z[i]
        p[i] = z[i]
    for it in range(max_iter + 1):
        err = 0.0
        for i in range(n_f):
            if abs(z[i]) > err:
                err = abs(z[i])
        if not (rz >= 0.0) or err != err:
            return -1  # NaN, or a preconditioner that is not positive definite
        if err <= tol or rz == 0.0:
            return it  # converged (rz == 0: the residual vanished, e.g. zero drive)
        if it == max_iter:
            break
        _lff_matvec(g, fa, fb, p, ap)
        pap = 0.0
        for i in range(n_f):
            pap += p[i] * ap[i]
        if not (pap > 0.0):
            break
        alpha = rz / pap
        for i in range(n_f):
            v[free_idx[i]] += alpha * p[i]
            r[i] -= alpha * ap[i]
        _apply_pc(pc, diag, r, z)
        rz_new = 0.0
        for i in range(n_f):
            rz_new += r[i] * z[i]
        beta = rz_new / rz
        rz = rz_new
        for i in range(n_f):
            p[i] = z[i] + beta * p[i]
    return -1


# Imported last: the preconditioners use reduced_laplacian from this module.
from .preconditioners import apply as _apply_pc  # noqa: E402
