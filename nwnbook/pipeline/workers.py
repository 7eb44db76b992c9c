"""Local worker processes: how many, how they start, and that they die with their parent.

Every parallel step of the pipeline (tuning workers, evaluation runs) starts its
processes here:

- :func:`worker_count` caps a request at the number of tasks and of CPUs, so that
  ``--workers 1000`` on two runs starts two processes;
- :func:`spawn_context` is the ``spawn`` start method (no state inherited from the
  parent; numba and BLAS start clean in each worker);
- :func:`die_with_parent`, called first in every worker, asks Linux to kill the worker
  when its parent exits, whatever signal ends the parent (``prctl(PR_SET_PDEATHSIG)``);
  elsewhere it does nothing and the parent's own cleanup must suffice;
- :func:`worker_identity` names a process (host and pid): the holder a study lock
  names.

Examples
--------
>>> worker_count(1000, tasks=2, cpus=8)
2
>>> worker_count(None, tasks=10, cpus=2)
2
"""

from __future__ import annotations

import ctypes
import ctypes.util
import multiprocessing as mp
import os
import signal
import socket
import sys

from ..errors import check_int

__all__ = ["die_with_parent", "spawn_context", "worker_count", "worker_identity"]

_PR_SET_PDEATHSIG = 1


def worker_count(requested: int | None, tasks: int, cpus: int | None = None) -> int:
    """Processes to start for ``tasks`` independent tasks: ``requested`` (default: all
    CPUs), at most ``tasks`` and the CPU count, at least 1.

    Raises
    ------
    NwnbookError
        When ``requested`` is not a positive integer.
    """
    cpus = cpus or os.cpu_count() or 1
    n = cpus if requested is None else check_int("workers", requested, low=1)
    return max(1, min(n, tasks, cpus))


def spawn_context():
    """The multiprocessing context of every worker (``spawn``)."""
    return mp.get_context("spawn")


def die_with_parent() -> None:
    """Have this process killed (SIGKILL) when its parent exits (Linux; elsewhere a no-op).

    If the parent is already gone when this is called, exit at once.
    """
    if not sys.platform.startswith("linux"):
        return
    libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
    libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() == 1:
        os._exit(1)


def worker_identity() -> dict:
    """``{"host": ..., "pid": ...}`` of this process (the holder a study lock names)."""
    return {"host": socket.gethostname(), "pid": os.getpid()}
