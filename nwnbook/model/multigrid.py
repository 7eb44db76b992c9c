"""Algebraic multigrid (classical Ruge–Stüben) V-cycle as a CG preconditioner of ``L_ff``.

For networks too large for a dense factor (above ~750 free nodes) the Jacobi
preconditioner's iteration count grows with the network (106 per step at 5,000 nodes,
406 at 100,000). A multigrid V-cycle keeps it nearly flat. The hierarchy is built by
pyamg's classical Ruge–Stüben setup (Ruge & Stüben 1987; pyamg's
``ruge_stuben_solver``), which suits ``L_ff``: a symmetric M-matrix whose entries span
the junctions' three decades of conductance. It is built at a recent set of
conductances ``g0`` and refreshed by the time loop's rent-or-buy rule, like the dense
factors; unlike them, the finest level always uses the **current** conductances: its
off-diagonal entries are copied from ``g`` before every solve (:func:`prepare_amg`) and
its diagonal is the one the CG solve computes. A junction that switches then
changes only the coarse levels' accuracy, not the smoother's, and a stale hierarchy
costs a few iterations instead of hundreds.

One application ``z = M^-1 r`` is a V-cycle started from zero: on every level but the
coarsest, one forward Gauss–Seidel sweep on ``A_l x = b_l``, the residual restricted
by ``P_l^T``; on the coarsest level a dense Cholesky solve; back up, the coarse
correction interpolated by ``P_l`` and one backward Gauss–Seidel sweep. With the
restriction the transpose of the interpolation and the post-sweep the adjoint of the
pre-sweep, ``M^-1`` is symmetric positive definite, as CG needs:

.. math::

    A_{l+1} = P_l^T A_l P_l, \\qquad
    x_l \\leftarrow x_l + P_l\\, A_{l+1}^{-1} P_l^T (b_l - A_l x_l)
    \\ \\text{(recursively)}.

The state record :class:`AmgState` holds every level's CSR arrays concatenated, so the
compiled kernels take one record.

Examples
--------
>>> import numpy as np
>>> edges = np.array([[0, 1], [1, 2], [2, 3], [0, 3]])
>>> state = build_amg(np.ones(4), edges, 4, free=np.array([1, 2]))
>>> int(state.n_levels)   # two free nodes: the coarsest level is the whole problem
1
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np
import scipy.linalg
import scipy.sparse as sp

from ..errors import NwnbookError
from .blas import factor_solve

__all__ = ["AmgState", "apply_amg", "build_amg", "prepare_amg"]

MAX_COARSE = 300
"""Unknowns of the coarsest level, solved by a dense Cholesky factor."""


class AmgState(NamedTuple):
    """``amg``: a Ruge–Stüben hierarchy, flattened.

    Level ``l`` has ``n_l = vec_off[l + 1] - vec_off[l]`` unknowns; its matrix ``A_l``
    is a CSR matrix of the off-diagonal entries (``op_*``, row pointers from
    ``op_ptr[ptr_off[l]]``, entries from ``nz_off[l]``) plus the diagonal ``diag``;
    ``P_l`` (n_l, n_{l+1}) is stored alike in ``p_*``.
    """

    n_levels: int
    vec_off: np.ndarray
    """(L + 1,) offsets of each level in the concatenated vectors."""
    ptr_off: np.ndarray
    """(L,) offset of each level's row pointers in ``op_ptr``."""
    nz_off: np.ndarray
    """(L + 1,) offsets of each level's entries in ``op_col`` / ``op_val``."""
    op_ptr: np.ndarray
    op_col: np.ndarray
    op_val: np.ndarray
    """Off-diagonal entries; level 0's are ``-g`` of the current step (:func:`prepare_amg`)."""
    fine_edge: np.ndarray
    """(nnz_0,) junction of each level-0 entry."""
    diag: np.ndarray
    """(sum n_l,) diagonals; level 0's is copied from the CG solve's at each apply."""
    p_ptr_off: np.ndarray
    p_nz_off: np.ndarray
    p_ptr: np.ndarray
    p_col: np.ndarray
    p_val: np.ndarray
    coarse: np.ndarray
    """(m, m) Cholesky factor of the coarsest matrix, as
    :func:`nwnbook.model.blas.factor_solve` reads it."""
    blas_args: np.ndarray
    x: np.ndarray
    """(sum n_l,) work: solutions."""
    b: np.ndarray
    """(sum n_l,) work: right-hand sides."""
    res: np.ndarray
    """(sum n_l,) work: residuals."""
    kind = "amg"


def _fine_pattern(fa: np.ndarray, fb: np.ndarray, n_f: int):
    """CSR pattern (pointers, columns) of the off-diagonal entries of ``L_ff`` and the
    junction of each entry, from the junctions' free end positions ``fa``, ``fb`` (E,)."""
    both = np.flatnonzero((fa >= 0) & (fb >= 0))
    rows = np.concatenate([fa[both], fb[both]])
    cols = np.concatenate([fb[both], fa[both]])
    # junction + 1 (exact in float64 below 2**53): no entry is an explicit zero
    junction = np.concatenate([both, both]).astype(np.float64) + 1.0
    m = sp.coo_matrix((junction, (rows, cols)), shape=(n_f, n_f)).tocsr()
    if m.nnz != rows.size:
        raise NwnbookError("the network joins some pair of free nodes by more than one junction")
    m.sort_indices()
    return m.indptr.astype(np.int64), m.indices.astype(np.int64), m.data.astype(np.int64) - 1


def build_amg(
    g: np.ndarray,
    edges: np.ndarray,
    n_nodes: int,
    free: np.ndarray,
    max_coarse: int = MAX_COARSE,
) -> AmgState:
    """The :class:`AmgState` of ``L_ff(g)``.

    Parameters
    ----------
    g : numpy.ndarray, shape (E,)
        Conductances ``g0`` (S) the hierarchy is built at.
    edges, n_nodes, free
        The network's edges (E, 2), its size and the free nodes (n_f,).
    max_coarse : int
        Unknowns of the coarsest level (solved by a dense Cholesky factor). With
        ``n_f <= max_coarse`` the V-cycle is that factor of ``L_ff(g0)`` alone, exact
        at ``g0`` and, like ``chol``, stale between refreshes (the current
        conductances of the finest level then go unused).
    """
    import pyamg

    n_f = free.size
    pos = -np.ones(n_nodes, dtype=np.int64)
    pos[free] = np.arange(n_f)
    fa, fb = pos[edges[:, 0]], pos[edges[:, 1]]
    ptr0, col0, edge0 = _fine_pattern(fa, fb, n_f)
    diag0 = np.bincount(fa[fa >= 0], g[fa >= 0], minlength=n_f) + np.bincount(
        fb[fb >= 0], g[fb >= 0], minlength=n_f
    )
    a0 = sp.csr_matrix((-g[edge0], col0, ptr0), shape=(n_f, n_f)) + sp.diags(diag0)
    if n_f > max_coarse:
        levels = pyamg.ruge_stuben_solver(
            a0.tocsr(), interpolation="direct", max_coarse=max_coarse, keep=False
        ).levels
        mats = [lv.A.tocsr() for lv in levels]
        interps = [lv.P.tocsr() for lv in levels[:-1]]
    else:
        mats, interps = [a0.tocsr()], []
    sizes = np.array([m.shape[0] for m in mats], dtype=np.int64)
    vec_off = np.concatenate([[0], np.cumsum(sizes)])
    ptrs, cols, vals, diags = [ptr0], [col0], [-g[edge0]], [diag0]
    for m in mats[1:]:
        off = m - sp.diags(m.diagonal())
        off.eliminate_zeros()
        off.sort_indices()
        ptrs.append(off.indptr.astype(np.int64))
        cols.append(off.indices.astype(np.int64))
        vals.append(off.data.astype(np.float64))
        diags.append(m.diagonal().astype(np.float64))
    factor, info = scipy.linalg.lapack.dpotrf(
        mats[-1].toarray().T, lower=True, overwrite_a=True, clean=False
    )
    if info != 0:
        raise np.linalg.LinAlgError(f"coarsest AMG level is not positive definite ({info})")
    m_c = int(sizes[-1])
    p_ptrs = [p.indptr.astype(np.int64) for p in interps]
    total = int(vec_off[-1])
    none = np.zeros(0, dtype=np.int64)
    return AmgState(
        n_levels=len(mats),
        vec_off=vec_off,
        ptr_off=np.concatenate([[0], np.cumsum([p.size for p in ptrs])[:-1]]).astype(np.int64),
        nz_off=np.concatenate([[0], np.cumsum([c.size for c in cols])]).astype(np.int64),
        op_ptr=np.concatenate(ptrs),
        op_col=np.concatenate(cols),
        op_val=np.concatenate(vals),
        fine_edge=edge0,
        diag=np.concatenate(diags),
        p_ptr_off=np.concatenate([[0], np.cumsum([p.size for p in p_ptrs])]).astype(np.int64),
        p_nz_off=np.concatenate([[0], np.cumsum([p.nnz for p in interps])]).astype(np.int64),
        p_ptr=np.concatenate([*p_ptrs, none]),
        p_col=np.concatenate([*(p.indices.astype(np.int64) for p in interps), none]),
        p_val=np.concatenate([*(p.data.astype(np.float64) for p in interps), np.zeros(0)]),
        coarse=factor.T,
        blas_args=np.array([m_c, 1, ord("L"), ord("T"), ord("N")], dtype=np.int32),
        x=np.zeros(total),
        b=np.zeros(total),
        res=np.zeros(total),
    )


@numba.njit(cache=True)
def prepare_amg(state, g, fa, fb):  # pragma: no cover - compiled
    """Level 0's off-diagonal entries ``-g`` at this step's conductances; returns 0."""
    val, edge = state.op_val, state.fine_edge
    for k in range(edge.size):
        val[k] = -g[edge[k]]
    return 0


@numba.njit(cache=True, inline="always")
def _minus_row(ptr, col, val, x, i, s):  # pragma: no cover - compiled
    """``s`` minus row ``i`` of the CSR off-diagonal part times ``x``."""
    for q in range(ptr[i], ptr[i + 1]):
        s -= val[q] * x[col[q]]
    return s


@numba.njit(cache=True, inline="always")
def _sweep(ptr, col, val, diag, b, x, forward):  # pragma: no cover - compiled
    """One Gauss–Seidel sweep on ``(D + O) x = b`` (``O`` the CSR off-diagonal part)."""
    n = diag.size
    for t in range(n):
        i = t if forward else n - 1 - t
        x[i] = _minus_row(ptr, col, val, x, i, b[i]) / diag[i]


@numba.njit(cache=True, inline="always")
def _operator(st, lv):  # pragma: no cover - compiled
    """Level ``lv``'s off-diagonal CSR arrays (pointers, columns, values)."""
    n = st.vec_off[lv + 1] - st.vec_off[lv]
    ptr = st.op_ptr[st.ptr_off[lv] : st.ptr_off[lv] + n + 1]
    return (
        ptr,
        st.op_col[st.nz_off[lv] : st.nz_off[lv + 1]],
        st.op_val[st.nz_off[lv] : st.nz_off[lv + 1]],
    )


@numba.njit(cache=True, inline="always")
def _interpolation(st, lv):  # pragma: no cover - compiled
    """``P_lv``'s CSR arrays (pointers, columns, values)."""
    lo, hi = st.p_nz_off[lv], st.p_nz_off[lv + 1]
    ptr = st.p_ptr[st.p_ptr_off[lv] : st.p_ptr_off[lv + 1]]
    return ptr, st.p_col[lo:hi], st.p_val[lo:hi]


@numba.njit(cache=True)
def apply_amg(state, diag, r, z):  # pragma: no cover - compiled
    """``z = M^-1 r``: one V-cycle from zero (module docstring); ``diag`` is ``L_ff``'s."""
    st = state
    off, L = st.vec_off, st.n_levels
    x_all, b_all, res_all, d_all = st.x, st.b, st.res, st.diag
    n_f = r.size
    for i in range(n_f):
        b_all[i] = r[i]
        d_all[i] = diag[i]
    for lv in range(L - 1):
        lo, hi, hi2 = off[lv], off[lv + 1], off[lv + 2]
        ptr, col, val = _operator(st, lv)
        d, b, x, res = d_all[lo:hi], b_all[lo:hi], x_all[lo:hi], res_all[lo:hi]
        x[:] = 0.0
        _sweep(ptr, col, val, d, b, x, True)
        for i in range(hi - lo):
            res[i] = _minus_row(ptr, col, val, x, i, b[i] - d[i] * x[i])
        pp, pc, pv = _interpolation(st, lv)
        bc = b_all[hi:hi2]
        bc[:] = 0.0
        for i in range(hi - lo):
            for q in range(pp[i], pp[i + 1]):
                bc[pc[q]] += pv[q] * res[i]
    xc = x_all[off[L - 1] : off[L]]
    xc[:] = b_all[off[L - 1] : off[L]]
    factor_solve(st.coarse, st.blas_args, xc)
    for lv in range(L - 2, -1, -1):
        lo, hi, hi2 = off[lv], off[lv + 1], off[lv + 2]
        ptr, col, val = _operator(st, lv)
        pp, pc, pv = _interpolation(st, lv)
        x, xn = x_all[lo:hi], x_all[hi:hi2]
        for i in range(hi - lo):
            s = 0.0
            for q in range(pp[i], pp[i + 1]):
                s += pv[q] * xn[pc[q]]
            x[i] += s
        _sweep(ptr, col, val, d_all[lo:hi], b_all[lo:hi], x, False)
    for i in range(n_f):
        z[i] = x_all[i]
