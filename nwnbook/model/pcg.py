"""Preconditioned conjugate gradients for the Kirchhoff system ``L_ff V_f = -L_fe V_e``.

The simulator's solver (:eq:`eq-kirchhoff`): compiled with numba, warm-started from
the previous step's voltages, preconditioned by one of
:mod:`nwnbook.model.preconditioners`. It stops when the estimated error ``max |M^-1 r|``
(V) falls below ``tol``: an error-based stop, because with a good warm start a
residual-based stop ends too early. The reference it is checked against is the dense
solve of :mod:`nwnbook.model.mna`.

Return codes of :func:`pcg_solve`:

========  =========================================================================
value     meaning
========  =========================================================================
``>= 0``  converged after that many iterations (0: the warm start already was)
``-1``    not converged in ``max_iter`` iterations, a NaN, or a preconditioner
          that is not positive definite
========  =========================================================================

Examples
--------
>>> import numpy as np
>>> from nwnbook.model import preconditioners
>>> from nwnbook.model.laplacian import wiring
>>> edges = np.array([[0, 1], [1, 2]])
>>> w = wiring(edges, 3, inputs=np.array([0]), ground=np.array([2]))
>>> g = np.ones(2)
>>> pc = preconditioners.build("jacobi", g, edges, 3, w.free)
>>> v = np.array([1.0, 0.0, 0.0])
>>> pcg_solve(v, g, w, pc, 1e-12, 100, np.zeros((6, 1)))
1
>>> v
array([1. , 0.5, 0. ])
"""

from __future__ import annotations

import numba

from .laplacian import lff_matvec
from .preconditioners import apply as apply_preconditioner

__all__ = ["pcg_solve"]


@numba.njit(cache=True)
def pcg_solve(v, g, w, pc, tol, max_iter, work):  # pragma: no cover - compiled
    """Solve KCL for the free entries of ``v`` in place by preconditioned CG.

    Parameters
    ----------
    v : (N,) float64
        Node voltages (V): electrode entries fixed, free entries the initial guess.
    g : (E,) float64
        Conductances (S).
    w : Wiring
        Edge ends, their free positions and the free nodes
        (:func:`nwnbook.model.laplacian.wiring`).
    pc : preconditioner state
        Made by :func:`nwnbook.model.preconditioners.build`.
    tol : float
        Stop when the estimated error ``max |z|`` (V) is at most ``tol``.
    max_iter : int
    work : (6, n_f) float64 scratch; ``work[5]`` receives the diagonal of ``L_ff``.

    Returns
    -------
    int
        Iterations used, or -1 (see the module's table of return codes).
    """
    ea, eb, fa, fb, free_idx = w.ea, w.eb, w.fa, w.fb, w.free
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
    apply_preconditioner(pc, diag, r, z)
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
        lff_matvec(g, fa, fb, p, ap)
        pap = 0.0
        for i in range(n_f):
            pap += p[i] * ap[i]
        if not (pap > 0.0):
            break
        alpha = rz / pap
        for i in range(n_f):
            v[free_idx[i]] += alpha * p[i]
            r[i] -= alpha * ap[i]
        apply_preconditioner(pc, diag, r, z)
        rz_new = 0.0
        for i in range(n_f):
            rz_new += r[i] * z[i]
        beta = rz_new / rz
        rz = rz_new
        for i in range(n_f):
            p[i] = z[i] + beta * p[i]
    return -1
