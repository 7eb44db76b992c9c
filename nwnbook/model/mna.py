"""The reference Kirchhoff solve: the published simulators' dense modified nodal analysis.

``[[L, C], [C^T, 0]] [V; I] = [0; V_e]`` where ``L`` is the weighted Laplacian, ``C``
puts a unit entry at each electrode node and ``I`` holds the electrode currents: an
``(N + K) x (N + K)`` system solved by ``numpy.linalg.solve`` every step, as in the
group's code. The simulator's solver (:mod:`nwnbook.model.pcg`) is checked and timed
against it (:mod:`nwnbook.pipeline.bench`).

Examples
--------
>>> import numpy as np
>>> edges = np.array([[0, 1], [1, 2]])   # 0 -- 1 -- 2, equal conductances
>>> v = solve_mna_dense(np.ones(2), edges, 3, np.array([0, 2]), np.array([1.0, 0.0]))
>>> v.round(12)
array([1. , 0.5, 0. ])
"""

from __future__ import annotations

import numpy as np

__all__ = ["solve_mna_dense"]


def solve_mna_dense(
    g: np.ndarray,
    edges: np.ndarray,
    n_nodes: int,
    electrodes: np.ndarray,
    electrode_voltages: np.ndarray,
) -> np.ndarray:
    """Node voltages (V), shape (N,), from the full ``(N + K)`` MNA system.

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
