"""BLAS and LAPACK routines from SciPy, callable from compiled (numba) code.

They are bound by symbol name, so that the compiled kernels stay cacheable (the
addresses are registered afresh in every process).
"""

from __future__ import annotations

import llvmlite.binding as llvm
import numba
from numba import types
from numba.extending import get_cython_function_address

__all__ = ["dgetrf", "dgetrs", "dtrsv", "factor_solve", "strsv"]

for _lib, _name in (
    ("blas", "dtrsv"),
    ("blas", "strsv"),
    ("lapack", "dgetrf"),
    ("lapack", "dgetrs"),
):
    llvm.add_symbol(
        f"nwnbook_{_name}", get_cython_function_address(f"scipy.linalg.cython_{_lib}", _name)
    )
_VP = types.voidptr
dtrsv = types.ExternalFunction("nwnbook_dtrsv", types.void(*[_VP] * 8))
strsv = types.ExternalFunction("nwnbook_strsv", types.void(*[_VP] * 8))
dgetrf = types.ExternalFunction("nwnbook_dgetrf", types.void(*[_VP] * 6))
dgetrs = types.ExternalFunction("nwnbook_dgetrs", types.void(*[_VP] * 9))


@numba.njit(cache=True, inline="always")
def factor_solve(factor, arg, x):  # pragma: no cover - compiled
    """x <- (L L^T)^-1 x by two BLAS triangular solves (single or double by ``factor``)."""
    n, inc, lo, tr, no = (
        arg[0:].ctypes,
        arg[1:].ctypes,
        arg[2:].ctypes,
        arg[3:].ctypes,
        arg[4:].ctypes,
    )
    if factor.itemsize == 4:
        strsv(lo, no, no, n, factor.ctypes, n, x.ctypes, inc)  # L w = x
        strsv(lo, tr, no, n, factor.ctypes, n, x.ctypes, inc)  # L^T x = w
    else:
        dtrsv(lo, no, no, n, factor.ctypes, n, x.ctypes, inc)
        dtrsv(lo, tr, no, n, factor.ctypes, n, x.ctypes, inc)
