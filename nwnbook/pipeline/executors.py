"""Where tasks run: in this process, in a local pool of processes, or on a Dask cluster.

Every parallel step of the pipeline (tuning trials, evaluation runs) hands its tasks to
one :class:`Executor` and collects the results in the coordinating process, which alone
writes the results (studies, run files, records). A task is a picklable top-level
function and one argument; it runs with one BLAS thread. What a task returns depends
only on its argument, never on the executor, so the choice of executor changes the
wall time and nothing else.

===================  ================================================================
executor             use
===================  ================================================================
``InlineExecutor``   one worker: each task runs in this process, when it is waited for
``ProcessExecutor``  local processes (``spawn``), killed with this process; a process
                     that dies raises :class:`WorkerLost`
``DaskExecutor``     a ``dask.distributed`` cluster: a scheduler address
                     (``tcp://host:8786``) or ``"local"`` (a ``LocalCluster`` of
                     one-thread worker processes on this machine); a task whose worker
                     dies is retried by Dask on another one, and raises
                     :class:`WorkerLost` after Dask's allowed failures
===================  ================================================================

:func:`make_executor` picks one from the command line's ``--workers`` and ``--dask``.

Examples
--------
>>> with make_executor(workers=1) as ex:
...     f = ex.submit(abs, -3, key="abs-3")
...     [g.result()[0] for g in ex.wait_any({f})]
[3]
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import pickle
import time
from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any

from ..errors import NwnbookError, check_int
from .workers import die_with_parent, spawn_context, worker_count

__all__ = [
    "DaskExecutor",
    "Executor",
    "InlineExecutor",
    "ProcessExecutor",
    "WorkerLost",
    "make_executor",
    "task_key",
]


class WorkerLost(NwnbookError):
    """A worker process died (killed, out of memory) while it held a task."""


def task_key(fn: Callable, arg: Any) -> str:
    """A key naming a task by its content: the function and a digest of its pickled
    argument (Dask runs a key once, so a task submitted twice is computed once)."""
    digest = hashlib.sha256(pickle.dumps(arg, protocol=4)).hexdigest()[:20]
    return f"{fn.__module__}.{fn.__qualname__}-{digest}"


def _limited(fn: Callable, arg: Any) -> tuple[Any, float]:
    """Run ``fn(arg)`` with one BLAS thread (every task runs through here); its value
    and its wall time (s)."""
    from threadpoolctl import threadpool_limits

    t0 = time.perf_counter()
    with threadpool_limits(1):
        value = fn(arg)
    return value, time.perf_counter() - t0


class Executor(ABC):
    """Runs tasks and hands back their futures as they finish.

    ``slots`` is how many tasks run at once. Use it as a context manager: leaving the
    block (normally, by an error or by Ctrl-C) cancels what is still queued and stops
    the workers this executor started.
    """

    slots: int
    name: str

    @abstractmethod
    def submit(self, fn: Callable, arg: Any, key: str) -> Any:
        """Queue ``fn(arg)``; a future whose ``.result()`` is ``(fn(arg), wall_s)``,
        the value and the task's own wall time (s) on its worker."""

    @abstractmethod
    def wait_any(self, futures: set) -> set:
        """Block until at least one of ``futures`` is done; the done ones."""

    def result(self, future) -> tuple[Any, float]:
        """A done future's ``(value, wall_s)``; an error of the task is raised as it is.

        Raises
        ------
        WorkerLost
            When the future's worker died.
        """
        return future.result()

    @abstractmethod
    def close(self, abort: bool = False) -> None:
        """Stop the workers this executor started: when their work is done, or at once
        (``abort``: queued tasks are dropped, running ones end with their processes)."""

    def describe(self) -> dict:
        """What ran the tasks, for provenance: ``{"executor": name, "slots": n}``."""
        return {"executor": self.name, "slots": self.slots}

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, kind, value, trace) -> None:
        self.close(abort=kind is not None)


class _Deferred:
    """A task of :class:`InlineExecutor`, run when it is first waited for."""

    def __init__(self, fn: Callable, arg: Any):
        self._call, self._done, self._value, self._error = (fn, arg), False, None, None

    def run(self) -> None:
        if self._done:
            return
        fn, arg = self._call
        try:
            self._value = _limited(fn, arg)
        except Exception as exc:  # re-raised by result(), as a pool's future would
            self._error = exc
        self._done = True

    def done(self) -> bool:
        return self._done

    def result(self) -> Any:
        self.run()
        if self._error is not None:
            raise self._error
        return self._value


class InlineExecutor(Executor):
    """One slot: each task runs in this process when ``wait_any`` reaches it, in the
    order the tasks were submitted."""

    name = "inline"
    slots = 1

    def __init__(self) -> None:
        self._order: list[_Deferred] = []

    def close(self, abort: bool = False) -> None:
        self._order.clear()

    def submit(self, fn: Callable, arg: Any, key: str):
        task = _Deferred(fn, arg)
        self._order.append(task)
        return task

    def wait_any(self, futures: set) -> set:
        done = {f for f in futures if f.done()}
        if done:
            return done
        first = next(f for f in self._order if f in futures)
        self._order.remove(first)
        first.run()
        return {first}


def _start_worker() -> None:
    die_with_parent()


class ProcessExecutor(Executor):
    """``slots`` local processes (``spawn``, one BLAS thread each) that die with this
    one (:func:`~nwnbook.pipeline.workers.die_with_parent`)."""

    name = "processes"

    def __init__(self, slots: int):
        self.slots = check_int("workers", slots, low=1)
        self._pool = cf.ProcessPoolExecutor(
            max_workers=self.slots, mp_context=spawn_context(), initializer=_start_worker
        )
        self._lost = False

    def submit(self, fn: Callable, arg: Any, key: str) -> cf.Future:
        try:
            return self._pool.submit(_limited, fn, arg)
        except cf.process.BrokenProcessPool:
            raise self._worker_lost() from None

    def wait_any(self, futures: set) -> set:
        done, _ = cf.wait(futures, return_when=cf.FIRST_COMPLETED)
        return done

    def result(self, future) -> tuple[Any, float]:
        if isinstance(future.exception(), cf.process.BrokenProcessPool):
            raise self._worker_lost()
        return future.result()

    def _worker_lost(self) -> WorkerLost:
        self._lost = True
        return WorkerLost(
            "a worker process died (killed, or out of memory) while it ran a task; "
            "what finished before is kept: rerun the same command to continue"
        )

    def close(self, abort: bool = False) -> None:
        if not abort and not self._lost:
            self._pool.shutdown(wait=True)
            return
        procs = list((getattr(self._pool, "_processes", None) or {}).values())
        self._pool.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            if p.is_alive():
                p.kill()
        for p in procs:
            p.join(timeout=10)


class DaskExecutor(Executor):
    """Tasks on a ``dask.distributed`` cluster.

    Parameters
    ----------
    address : str
        A scheduler (``tcp://host:8786``), or ``"local"`` for a ``LocalCluster`` of
        ``workers`` one-thread processes on this machine (stopped by :meth:`close`).
    workers : int, optional
        Processes of the local cluster (default: the CPUs).
    """

    name = "dask"

    def __init__(self, address: str, workers: int | None = None):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise NwnbookError(
                "--dask needs dask.distributed: pip install 'nwnbook[cluster]' "
                "(or pip install distributed)"
            ) from None
        self._cluster = None
        self._submitted: set = set()
        if address == "local":
            n = worker_count(workers, tasks=1 << 30)
            self._cluster = LocalCluster(
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=40,  # logging.ERROR: no worker chatter in the book
            )
            self._client = Client(self._cluster, set_as_default=False)
            self.address = "local"
        else:
            if "://" not in address:
                raise NwnbookError(
                    f"--dask must be a scheduler address such as tcp://host:8786 or 'local'; "
                    f"got {address!r}"
                )
            try:
                self._client = Client(address, timeout=10, set_as_default=False)
            except OSError as exc:
                raise NwnbookError(
                    f"--dask {address}: no Dask scheduler answers there ({exc})"
                ) from None
            self.address = address
        self._client.register_plugin(_die_with_parent_plugin(), name="nwnbook-die-with-parent")
        threads = self._client.nthreads()
        if not threads:
            self.close()
            raise NwnbookError(f"--dask {address}: the scheduler has no workers")
        self.slots = int(sum(threads.values()))

    def submit(self, fn: Callable, arg: Any, key: str):
        future = self._client.submit(_limited, fn, arg, key=key, pure=False)
        self._submitted.add(future)
        return future

    def wait_any(self, futures: set) -> set:
        from distributed import as_completed

        next(as_completed(list(futures), loop=self._client.loop, raise_errors=False))
        done = {f for f in futures if f.done()}
        self._submitted -= done
        return done

    def result(self, future) -> tuple[Any, float]:
        if future.status == "error":
            exc = future.exception()
            if type(exc).__name__ == "KilledWorker":
                raise WorkerLost(
                    f"Dask lost the workers of task {future.key} ({exc}); what finished "
                    "before is kept: rerun the same command to continue"
                )
        return future.result()

    def describe(self) -> dict:
        return {**super().describe(), "address": self.address}

    def close(self, abort: bool = False) -> None:
        if abort and self._submitted:  # drop what is queued or running
            self._client.cancel(list(self._submitted), force=True)
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


def _die_with_parent_plugin():
    """A Dask worker plugin: a worker process with a parent (its nanny, or this process
    for a local cluster) dies with it, like the local pool's."""
    from distributed.diagnostics.plugin import WorkerPlugin

    class DieWithParent(WorkerPlugin):
        def setup(self, worker) -> None:
            import multiprocessing

            if multiprocessing.parent_process() is not None:
                die_with_parent()

    return DieWithParent()


def make_executor(workers: int | None = None, dask: str | None = None, tasks: int = 1 << 30):
    """The executor of a command: Dask when ``dask`` is given (an address or
    ``"local"``), else ``workers`` local processes (at most ``tasks`` and the CPUs;
    one runs inline)."""
    if dask is not None:
        return DaskExecutor(dask, workers)
    n = worker_count(workers, tasks)
    return InlineExecutor() if n == 1 else ProcessExecutor(n)
