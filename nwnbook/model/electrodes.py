"""Electrodes: which nodes are driven (inputs), which are grounded, which are free.

Inputs carry their own drive voltages, grounds sit at 0 V, and every other node is
*free*: its voltage follows from Kirchhoff's current law (:mod:`nwnbook.model.pcg`).

Examples
--------
>>> inputs, ground = choose_electrodes(n_nodes=10, n_inputs=3, seed=0)
>>> len(inputs), len(ground), len(free_nodes(10, inputs, ground))
(3, 1, 6)
"""

from __future__ import annotations

import numpy as np

from ..errors import NwnbookError, check_int

__all__ = ["check_electrodes", "choose_electrodes", "free_nodes", "n_free"]


def n_free(n_nodes: int, n_inputs: int, n_ground: int = 1) -> int:
    """Free nodes left by ``n_inputs`` inputs and ``n_ground`` grounds (>= 1 required).

    Raises
    ------
    NwnbookError
        When no free node remains.
    """
    free = n_nodes - n_inputs - n_ground
    if free < 1:
        raise NwnbookError(
            f"n_inputs + n_ground must be < n_nodes={n_nodes} (a free node must remain), "
            f"got {n_inputs} + {n_ground}"
        )
    return free


def choose_electrodes(
    n_nodes: int, n_inputs: int, seed: int, n_ground: int = 1
) -> tuple[np.ndarray, np.ndarray]:
    """Seeded choice of ``n_inputs`` input nodes and ``n_ground`` grounded nodes, disjoint.

    Returns
    -------
    inputs : numpy.ndarray, shape (n_inputs,)
    ground : numpy.ndarray, shape (n_ground,)
    """
    check_int("n_inputs", n_inputs, low=1)
    check_int("n_ground", n_ground, low=1)
    check_int("seed", seed, low=0)
    n_free(n_nodes, n_inputs, n_ground)
    order = np.random.default_rng(seed).permutation(n_nodes)
    return np.sort(order[:n_inputs]), np.sort(order[n_inputs : n_inputs + n_ground])


def check_electrodes(
    n_nodes: int, inputs: np.ndarray | list[int], ground: np.ndarray | list[int]
) -> tuple[np.ndarray, np.ndarray]:
    """Validate electrode indices; return them as int64 arrays.

    Raises
    ------
    NwnbookError
        Naming the parameter: empty sets, indices outside ``[0, n_nodes - 1]``, repeated
        indices, a ground among the inputs, or no free node left.
    """
    result = []
    for name, idx in (("inputs", inputs), ("ground", ground)):
        try:
            arr = np.asarray(idx)
        except ValueError:  # ragged nesting
            arr = np.asarray(None)
        if arr.ndim != 1 or arr.size == 0:
            raise NwnbookError(f"{name} must be a non-empty 1-D list of node indices, got {idx!r}")
        if not np.issubdtype(arr.dtype, np.integer):
            raise NwnbookError(f"{name} must hold integer node indices, got dtype {arr.dtype}")
        if arr.min() < 0 or arr.max() >= n_nodes:
            raise NwnbookError(f"{name} must lie in [0, {n_nodes - 1}], got {arr.tolist()}")
        if np.unique(arr).size != arr.size:
            raise NwnbookError(f"{name} must not repeat a node, got {arr.tolist()}")
        result.append(arr.astype(np.int64))
    overlap = np.intersect1d(result[0], result[1])
    if overlap.size:
        raise NwnbookError(f"ground must not be among the inputs; both hold {overlap.tolist()}")
    if result[0].size + result[1].size >= n_nodes:
        raise NwnbookError("inputs and ground must leave at least one free node")
    return result[0], result[1]


def free_nodes(n_nodes: int, inputs: np.ndarray, ground: np.ndarray) -> np.ndarray:
    """The nodes that are neither inputs nor grounds, sorted, shape (n_f,)."""
    is_free = np.ones(n_nodes, dtype=bool)
    is_free[np.asarray(inputs)] = False
    is_free[np.asarray(ground)] = False
    return np.flatnonzero(is_free)
