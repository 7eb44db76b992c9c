"""Executors and the coordinator: the same values whatever runs the tasks."""

from __future__ import annotations

import os
import signal

import pytest

from nwnbook.errors import NwnbookError
from nwnbook.pipeline.coordinator import Stage, Task, drive
from nwnbook.pipeline.executors import (
    InlineExecutor,
    ProcessExecutor,
    WorkerLost,
    make_executor,
    task_key,
)


def _square(x: int) -> int:
    return x * x


def _die(_) -> None:
    os.kill(os.getpid(), signal.SIGKILL)


def _fail(x: int) -> None:
    raise RuntimeError(f"task {x} failed")


def _chain(n: int, log: list, tag: str = "sq"):
    """Two stages: squares, then the squares of their sum; logs each value on arrival."""

    def seen(i, value, seconds):
        log.append((i, value))

    first = yield Stage([Task(_square, k, f"{tag}-{k}") for k in range(n)], on_result=seen)
    second = yield Stage([Task(_square, sum(first), f"{tag}-sum")])
    return first, second


@pytest.mark.parametrize("make", [InlineExecutor, lambda: ProcessExecutor(2)])
def test_drivers_receive_their_values_in_task_order_on_any_executor(make):
    logs: dict = {"a": [], "b": []}
    with make() as ex:
        driven = drive({k: _chain(4, logs[k]) for k in logs}, ex)
    assert driven.values["a"] == driven.values["b"] == ([0, 1, 4, 9], [196])
    assert sorted(logs["a"]) == [(0, 0), (1, 1), (2, 4), (3, 9)]
    assert driven.tasks == 10 and 0 <= driven.occupancy <= 1.0 + 1e-9


def test_a_dask_cluster_gives_the_same_values():
    with make_executor(2, dask="local") as ex:
        assert ex.slots == 2
        driven = drive({"a": _chain(3, [])}, ex)
    assert driven.values["a"] == ([0, 1, 4], [25])


def test_the_earliest_driver_is_served_first_and_no_more_than_the_slots_are_handed_over():
    order: list = []
    done: list = []

    class Recording(InlineExecutor):
        def submit(self, fn, arg, key):
            order.append(key)
            assert len(order) - len(done) <= self.slots
            return super().submit(fn, arg, key)

        def wait_any(self, futures):
            out = super().wait_any(futures)
            done.extend(out)
            return out

    drive({"first": _chain(2, [], "a"), "second": _chain(2, [], "b")}, Recording())
    # the first driver's later stage goes before the second driver's first one
    assert order == ["a-0", "a-1", "a-sum", "b-0", "b-1", "b-sum"]


def _one(fn):
    yield Stage([Task(fn, 3, "t")])


def test_a_worker_that_dies_is_reported_as_lost():
    with pytest.raises(WorkerLost, match="a worker process died"), ProcessExecutor(2) as ex:
        drive({"a": _one(_die)}, ex)


def test_an_error_in_a_task_propagates_unchanged():
    with pytest.raises(RuntimeError, match="task 3 failed"), make_executor(1) as ex:
        drive({"a": _one(_fail)}, ex)


def test_task_keys_name_the_function_and_the_content():
    assert task_key(_square, 2) == task_key(_square, 2) != task_key(_square, 3)
    assert "test_executors._square-" in task_key(_square, 2)


def test_an_unreachable_dask_scheduler_is_refused_in_one_line():
    with pytest.raises(NwnbookError, match="no Dask scheduler answers there"):
        make_executor(dask="tcp://127.0.0.1:1")
