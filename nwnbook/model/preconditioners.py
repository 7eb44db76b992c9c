"""Preconditioners for the conjugate-gradient Kirchhoff solve of :mod:`nwnbook.model.pcg`.

Consecutive steps of the time loop change few conductances much: at a typical
operating point ~30 of ~9,900 junctions change by more than 1e-9 (relative) per step
and ~60 within 20 steps. Every preconditioner here is therefore built from the reduced
Laplacian ``A0 = L_ff(g0)`` at a recent set of conductances ``g0`` and refreshed by the
time loop when it pays (:class:`nwnbook.model.simulate.SolverOptions`):

``chol``
    Cholesky factor ``A0 = L L^T`` (LAPACK ``potrf``, lower); applied by two BLAS ``trsv``.
``chol32``
    The same factor computed and applied in float32 (``spotrf``, ``strsv``): half the
    memory traffic; CG and its error estimate stay in float64.
``dense``
    Explicit inverse ``P = A0^-1`` (``potrf`` + ``potri``); applied by one ``gemv``.
``dense32``
    The same inverse stored in float32 (half the memory traffic).
``lowrank``
    ``P`` plus an exact Woodbury correction for the junctions whose conductance moved
    by more than ``tol`` (relative) since ``g0``, up to ``lowrank_max`` of them (the
    first to move; once full, further changes are left to the CG iterations, whose
    count then triggers a refresh): with ``U`` their incidence vectors on the free
    nodes and ``D = diag(g - g0)``,

    .. math::

        (A_0 + U D U^T)^{-1} r = y - P U (I + D\\,U^T P U)^{-1} D\\,U^T y,\\qquad y = P r,

    where ``U^T P U`` needs only entries of ``P`` and the small ``m x m`` system is
    factored once per step (LAPACK ``getrf``). The other junctions' changes are below
    ``tol`` and are left to the CG iterations, which then converge in one or two steps.
``amg``
    A classical algebraic multigrid V-cycle (:mod:`nwnbook.model.multigrid`) whose
    finest level follows the current conductances (for networks too large for a dense
    factor).
``jacobi``
    The diagonal of ``L_ff``.

Every kind has its own state record (a NamedTuple class: :class:`CholState`,
:class:`Chol32State`, :class:`LowRankState`, :class:`DenseState`,
:class:`Dense32State`, :class:`~nwnbook.model.multigrid.AmgState`,
:class:`JacobiState`), made by :func:`build` and used through
two compiled entry points that pick the kind's kernels from the record's class at
compile time: ``prepare(state, g, fa, fb) -> status`` (once per solve step: the
low-rank correction, the multigrid's finest level; nonzero asks for a refresh) and
``apply(state, diag, r, z)`` (``z = M^-1 r``).

Examples
--------
>>> import numpy as np
>>> edges = np.array([[0, 1], [1, 2], [0, 2]])
>>> state = build("chol", np.ones(3), edges, 3, free=np.array([1]))
>>> type(state).kind
'chol'
>>> z = np.zeros(1)
>>> apply(state, np.ones(1), np.array([2.0]), z)   # L_ff = [[2]]
>>> z
array([1.])
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np
import scipy.linalg
from numba.extending import overload

from ..errors import NwnbookError
from .blas import dgetrf, dgetrs, factor_solve
from .laplacian import reduced_laplacian
from .multigrid import AmgState, apply_amg, build_amg, prepare_amg

__all__ = [
    "KINDS",
    "AmgState",
    "Chol32State",
    "CholState",
    "Dense32State",
    "DenseState",
    "JacobiState",
    "LowRankState",
    "apply",
    "build",
    "prepare",
]


class CholState(NamedTuple):
    """``chol``: the Cholesky factor ``L`` of ``A0 = L L^T`` (float64)."""

    factor: np.ndarray
    """(n_f, n_f) C-contiguous view whose memory is ``L`` in Fortran order (as trsv reads);
    the other triangle still holds entries of ``A0`` (trsv never reads them), so as a
    NumPy matrix it is not ``L^T``."""
    blas_args: np.ndarray
    """int32 scalars for BLAS: n, 1, 'L', 'T', 'N'."""
    kind = "chol"


class Chol32State(NamedTuple):
    """``chol32``: the same factor in float32, with a float32 work vector."""

    factor: np.ndarray
    blas_args: np.ndarray
    work32: np.ndarray
    kind = "chol32"


class DenseState(NamedTuple):
    """``dense``: the explicit inverse ``P = A0^-1`` (float64)."""

    inverse: np.ndarray
    kind = "dense"


class Dense32State(NamedTuple):
    """``dense32``: the inverse in float32, with a float32 work vector."""

    inverse: np.ndarray
    work32: np.ndarray
    kind = "dense32"


class JacobiState(NamedTuple):
    """``jacobi``: nothing to store (the diagonal of ``L_ff`` comes with every solve)."""

    n_free: int
    kind = "jacobi"


class LowRankState(NamedTuple):
    """``lowrank``: ``P = A0^-1`` plus the Woodbury correction of the junctions that moved."""

    inverse: np.ndarray
    """(n_f, n_f) ``P``."""
    g0: np.ndarray
    """(E,) conductances of ``A0`` (S)."""
    slot: np.ndarray
    """(E,) slot of each junction in the correction, -1 if none."""
    members: np.ndarray
    """(m,) junction of each slot."""
    end_a: np.ndarray
    """(m,) free position of its first end (-1: electrode)."""
    end_b: np.ndarray
    """(m,) ... of its second end."""
    gram: np.ndarray
    """(m, m) ``U^T P U``."""
    lu: np.ndarray
    """(m, m) LU factors of ``I + D U^T P U``."""
    pivots: np.ndarray
    """(m,) int32 pivots of ``lu``."""
    delta: np.ndarray
    """(m,) ``D = g - g0`` of the slots."""
    small: np.ndarray
    """(m,) right-hand side / solution of the small system."""
    meta: np.ndarray
    """int64 [slots in use, capacity]."""
    tol: np.ndarray
    """[relative change that enters a junction]."""
    lapack_args: np.ndarray
    """int32 LAPACK scalars: info, 1, lda, 'T'."""
    kind = "lowrank"


_STATES = (CholState, Chol32State, LowRankState, DenseState, Dense32State, AmgState, JacobiState)
KINDS = tuple(cls.kind for cls in _STATES)
"""Names of the preconditioners."""


def _inverse(lff: np.ndarray) -> np.ndarray:
    c, info = scipy.linalg.lapack.dpotrf(lff, lower=False, overwrite_a=True)
    if info != 0:
        raise np.linalg.LinAlgError(f"L_ff is not positive definite (potrf info {info})")
    inv, info = scipy.linalg.lapack.dpotri(c, lower=False, overwrite_c=True)
    if info != 0:
        raise np.linalg.LinAlgError(f"inverting L_ff failed (potri info {info})")
    return _symmetrise_upper(inv)


@numba.njit(cache=True)
def _symmetrise_upper(a):  # pragma: no cover - compiled
    """C-ordered symmetric matrix from the upper triangle (Fortran sense) of ``a``."""
    n = a.shape[0]
    out = np.empty((n, n))
    for i in range(n):
        for j in range(i, n):
            out[i, j] = a[i, j]
            out[j, i] = a[i, j]
    return out


def build(
    kind: str,
    g: np.ndarray,
    edges: np.ndarray,
    n_nodes: int,
    free: np.ndarray,
    lowrank_max: int = 64,
    lowrank_tol: float = 1e-9,
) -> NamedTuple:
    """The state record of preconditioner ``kind`` at conductances ``g`` (E,).

    Parameters
    ----------
    kind : str
        One of :data:`KINDS`.
    g : numpy.ndarray, shape (E,)
        Conductances ``g0`` (S) of the reference matrix.
    edges, n_nodes, free
        The network's edges (E, 2), its size and the free nodes (n_f,).
    lowrank_max : int
        ``lowrank``: junctions the correction holds before a refresh is asked for.
    lowrank_tol : float
        ``lowrank``: relative conductance change that puts a junction in the correction.
    """
    n_f = free.size
    if kind not in KINDS:
        raise NwnbookError(f"preconditioner must be one of {', '.join(KINDS)}; got {kind!r}")
    if kind == "jacobi":
        return JacobiState(n_free=int(n_f))
    if kind == "amg":
        return build_amg(g, edges, n_nodes, free)
    if kind in ("chol", "chol32"):
        precision = np.float64 if kind == "chol" else np.float32
        potrf = scipy.linalg.lapack.dpotrf if kind == "chol" else scipy.linalg.lapack.spotrf
        # L_ff is symmetric, so the transpose of its C-ordered matrix is the F-ordered
        # matrix LAPACK reads, with no copy. The lower factor: OpenBLAS's lower potrf is
        # ~25 % faster than its upper one at 474 free nodes (0.82 vs 1.06-1.26 ms, float32).
        a = reduced_laplacian(g, edges, n_nodes, free, dtype=precision).T
        c, info = potrf(a, lower=True, overwrite_a=True, clean=False)
        if info != 0:
            raise np.linalg.LinAlgError(f"L_ff is not positive definite (potrf info {info})")
        # c.T is C-contiguous and its memory is L in Fortran order, as trsv reads it.
        args = np.array([n_f, 1, ord("L"), ord("T"), ord("N")], dtype=np.int32)
        if kind == "chol":
            return CholState(c.T, args)
        return Chol32State(c.T, args, np.zeros(n_f, dtype=np.float32))
    lff = reduced_laplacian(g, edges, n_nodes, free)
    inv = _inverse(lff)
    if kind == "dense":
        return DenseState(inv)
    if kind == "dense32":
        return Dense32State(inv.astype(np.float32), np.zeros(n_f, dtype=np.float32))
    m = int(lowrank_max)
    return LowRankState(
        inverse=inv,
        g0=g.copy(),
        slot=-np.ones(g.size, dtype=np.int64),
        members=np.zeros(m, dtype=np.int64),
        end_a=np.zeros(m, dtype=np.int64),
        end_b=np.zeros(m, dtype=np.int64),
        gram=np.zeros((m, m)),
        lu=np.zeros((m, m)),
        pivots=np.zeros(m, dtype=np.int32),
        delta=np.zeros(m),
        small=np.zeros(m),
        meta=np.array([0, m], dtype=np.int64),
        tol=np.array([lowrank_tol]),
        lapack_args=np.array([0, 1, m, ord("T")], dtype=np.int32),
    )


@numba.njit(cache=True)
def _prepare_none(state, g, fa, fb):  # pragma: no cover - compiled
    return 0


@numba.njit(cache=True)
def _apply_dense(state, diag, r, z):  # pragma: no cover - compiled
    z[:] = np.dot(state.inverse, r)


@numba.njit(cache=True)
def _apply_dense32(state, diag, r, z):  # pragma: no cover - compiled
    r32 = state.work32
    for i in range(r.size):
        r32[i] = r[i]
    z[:] = np.dot(state.inverse, r32)


@numba.njit(cache=True)
def _apply_chol(state, diag, r, z):  # pragma: no cover - compiled
    z[:] = r
    factor_solve(state.factor, state.blas_args, z)


@numba.njit(cache=True)
def _apply_chol32(state, diag, r, z):  # pragma: no cover - compiled
    w = state.work32
    for i in range(r.size):
        w[i] = r[i]
    factor_solve(state.factor, state.blas_args, w)
    for i in range(r.size):
        z[i] = w[i]


@numba.njit(cache=True)
def _apply_jacobi(state, diag, r, z):  # pragma: no cover - compiled
    for i in range(r.size):
        z[i] = r[i] / diag[i]


@numba.njit(cache=True, inline="always")
def _upu(p, a, b, c, e):  # pragma: no cover - compiled
    """(e_a - e_b)^T P (e_c - e_e) with -1 marking an electrode end (no entry)."""
    out = 0.0
    if a >= 0 and c >= 0:
        out += p[a, c]
    if a >= 0 and e >= 0:
        out -= p[a, e]
    if b >= 0 and c >= 0:
        out -= p[b, c]
    if b >= 0 and e >= 0:
        out += p[b, e]
    return out


@numba.njit(cache=True)
def _prepare_lowrank(state, g, fa, fb):  # pragma: no cover - compiled
    p, g0, slot, members = state.inverse, state.g0, state.slot, state.members
    ua, ub, gram, lu, piv = state.end_a, state.end_b, state.gram, state.lu, state.pivots
    d, meta, tol, iarg = state.delta, state.meta, state.tol, state.lapack_args
    m, cap = meta[0], meta[1]
    tau = tol[0]
    for k in range(g.size):
        if m < cap and slot[k] < 0 and abs(g[k] - g0[k]) > tau * g0[k]:
            slot[k] = m
            members[m] = k
            ua[m], ub[m] = fa[k], fb[k]
            for j in range(m + 1):
                val = _upu(p, ua[m], ub[m], ua[j], ub[j])
                gram[m, j] = val
                gram[j, m] = val
            m += 1
    meta[0] = m
    if m == 0:
        return 0
    for i in range(m):
        d[i] = g[members[i]] - g0[members[i]]
    for i in range(m):
        for j in range(m):
            lu[i, j] = d[i] * gram[i, j]
        lu[i, i] += 1.0
    mm = np.array([m], dtype=np.int32)
    dgetrf(mm.ctypes, mm.ctypes, lu.ctypes, iarg[2:].ctypes, piv.ctypes, iarg[0:].ctypes)
    return 1 if iarg[0] != 0 else 0


@numba.njit(cache=True)
def _apply_lowrank(state, diag, r, z):  # pragma: no cover - compiled
    p, ua, ub, lu, piv = state.inverse, state.end_a, state.end_b, state.lu, state.pivots
    d, t, meta, iarg = state.delta, state.small, state.meta, state.lapack_args
    z[:] = np.dot(p, r)
    m = meta[0]
    if m == 0:
        return
    for i in range(m):
        ya = z[ua[i]] if ua[i] >= 0 else 0.0
        yb = z[ub[i]] if ub[i] >= 0 else 0.0
        t[i] = d[i] * (ya - yb)
    mm = np.array([m], dtype=np.int32)
    # lu holds the factors of (I + D G)^T in Fortran terms: solve with its transpose.
    dgetrs(
        iarg[3:].ctypes,
        mm.ctypes,
        iarg[1:].ctypes,
        lu.ctypes,
        iarg[2:].ctypes,
        piv.ctypes,
        t.ctypes,
        iarg[2:].ctypes,
        iarg[0:].ctypes,
    )
    n_f = z.size
    for i in range(m):
        c = t[i]
        if ua[i] >= 0:
            row = p[ua[i]]
            for j in range(n_f):
                z[j] -= c * row[j]
        if ub[i] >= 0:
            row = p[ub[i]]
            for j in range(n_f):
                z[j] += c * row[j]


_APPLY = {
    CholState: _apply_chol,
    Chol32State: _apply_chol32,
    LowRankState: _apply_lowrank,
    DenseState: _apply_dense,
    Dense32State: _apply_dense32,
    AmgState: apply_amg,
    JacobiState: _apply_jacobi,
}
_PREPARE = {LowRankState: _prepare_lowrank, AmgState: prepare_amg}


def _state_class(state) -> type:
    """The state record class of a numba NamedTuple type (at compile time)."""
    cls = getattr(state, "instance_class", None)
    if cls not in _APPLY:
        raise TypeError(f"not a preconditioner state: {state}")
    return cls


def _apply_stub(state, diag, r, z):  # pragma: no cover - resolved at compile time
    raise NotImplementedError("compiled code only")


def _prepare_stub(state, g, fa, fb):  # pragma: no cover - resolved at compile time
    raise NotImplementedError("compiled code only")


@overload(_apply_stub)
def _overload_apply(state, diag, r, z):  # pragma: no cover - compiled
    kernel = _APPLY[_state_class(state)]

    def impl(state, diag, r, z):
        kernel(state, diag, r, z)

    return impl


@overload(_prepare_stub)
def _overload_prepare(state, g, fa, fb):  # pragma: no cover - compiled
    kernel = _PREPARE.get(_state_class(state), _prepare_none)

    def impl(state, g, fa, fb):
        return kernel(state, g, fa, fb)

    return impl


@numba.njit(cache=True)
def apply(state, diag, r, z):  # pragma: no cover - compiled
    """``z = M^-1 r`` for any preconditioner state made by :func:`build`.

    The kernel is chosen at compile time from the state's record class, so compiled
    callers take no function arguments (numba's cache cannot store those across
    processes).
    """
    _apply_stub(state, diag, r, z)


@numba.njit(cache=True)
def prepare(state, g, fa, fb):  # pragma: no cover - compiled
    """Per-step preparation (low-rank correction, finest multigrid level); nonzero: refresh."""
    return _prepare_stub(state, g, fa, fb)
