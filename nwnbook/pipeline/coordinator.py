"""One coordinator drives many multi-stage jobs through one executor.

A job (a tuning study, an evaluation) is a *driver*: a generator that yields
:class:`Stage` objects (tasks that may run at once) and receives, when every task of a
stage is done, their values in task order. :func:`drive` keeps the stages of all its
drivers in flight together, so that the workers stay busy while one study waits for the
last trial of its batch: another study's batch, or an evaluation, fills the gap. What a
driver decides depends only on the values it receives, never on which worker ran a task
or when it finished, so a study comes out the same on any executor and worker count.

A stage's ``on_result(index, value, seconds)`` is called in this process as each task
finishes (in any order; ``seconds`` is the task's wall time on its worker), so that a
driver can write finished work at once: a study tells each trial to its storage, an
evaluation saves each run's file. Only the coordinating
process writes results.

Examples
--------
>>> from nwnbook.pipeline.executors import InlineExecutor
>>> def total(n):
...     values = yield Stage([Task(abs, -k, f"abs-{k}") for k in range(n)])
...     return sum(values)
>>> drive({"sum": total(4)}, InlineExecutor()).values["sum"]
6
"""

from __future__ import annotations

import time
from collections.abc import Callable, Generator
from dataclasses import dataclass, field
from typing import Any

from .executors import Executor, WorkerLost

__all__ = ["Driven", "Stage", "Task", "drive"]


@dataclass(frozen=True)
class Task:
    """``fn(arg)``, named by ``key`` (unique within a run of :func:`drive`; see
    :func:`nwnbook.pipeline.executors.task_key`)."""

    fn: Callable
    arg: Any
    key: str


@dataclass
class Stage:
    """Tasks a driver needs done before it can go on, and what to do with each value
    as soon as it arrives (``on_result(index, value, seconds)``, optional)."""

    tasks: list[Task]
    on_result: Callable[[int, Any, float], None] | None = None


@dataclass(frozen=True)
class Driven:
    """What :func:`drive` returns: each driver's return value, the wall time (s), the
    tasks' summed wall time on their workers (s) and the executor's slots;
    ``occupancy`` is the fraction of slot time spent in tasks."""

    values: dict
    wall_s: float
    task_s: float
    slots: int
    tasks: int

    @property
    def occupancy(self) -> float:
        """Task time over slot time, in [0, 1] (how full the workers were)."""
        return self.task_s / (self.wall_s * self.slots) if self.wall_s > 0 else 0.0


@dataclass
class _Active:
    driver: Generator
    stage: Stage
    values: list = field(default_factory=list)
    left: int = 0


def drive(
    drivers: dict[Any, Generator],
    executor: Executor,
    progress: bool = False,
    desc: str = "tasks",
) -> Driven:
    """Run every driver to its end through ``executor``; their return values by name.

    Drivers are served in the order given: of the tasks waiting, those of the earliest
    driver go to the executor first (put the longest chains of work first), and no more
    tasks are handed over than the executor has slots, so that a late, urgent stage
    never queues behind filler. Finished tasks are handed to their drivers in the order
    they were handed over when several finish together. An error in a task stops every
    driver and propagates; a lost worker
    (:class:`~nwnbook.pipeline.executors.WorkerLost`) does too, after the other tasks
    that finished with it were handed over. What the drivers wrote before is kept.
    """
    import heapq

    from tqdm import tqdm

    t0 = time.perf_counter()
    values: dict = {}
    active: dict = {}
    rank = {name: k for k, name in enumerate(drivers)}
    waiting: list = []  # heap of (driver rank, sequence, name, task index, task)
    running: dict = {}  # future -> (name, task index, sequence)
    seq = task_s = 0
    bar = tqdm(total=0, desc=desc, unit="task", disable=not progress)

    def advance(name, sent) -> None:
        nonlocal seq
        gen = active[name].driver if name in active else drivers[name]
        while True:
            try:
                stage = next(gen) if sent is None else gen.send(sent)
            except StopIteration as stop:
                values[name] = stop.value
                active.pop(name, None)
                return
            if stage.tasks:
                break
            sent = []
        active[name] = _Active(gen, stage, [None] * len(stage.tasks), len(stage.tasks))
        for i, task in enumerate(stage.tasks):
            heapq.heappush(waiting, (rank[name], seq, name, i, task))
            seq += 1
        bar.total += len(stage.tasks)
        bar.refresh()

    def hand_over() -> None:
        while waiting and len(running) < executor.slots:
            _, n, name, i, task = heapq.heappop(waiting)
            running[executor.submit(task.fn, task.arg, task.key)] = (name, i, n)

    try:
        for name in drivers:
            advance(name, None)
        hand_over()
        while running:
            done = executor.wait_any(set(running))
            lost = None
            for future in sorted(done, key=lambda f: running[f][2]):
                name, i, _ = running.pop(future)
                try:
                    value, seconds = executor.result(future)
                except WorkerLost as exc:  # hand the others over first, then stop
                    lost = exc
                    continue
                task_s += seconds
                bar.update(1)
                job = active[name]
                if job.stage.on_result is not None:
                    job.stage.on_result(i, value, seconds)
                job.values[i] = value
                job.left -= 1
                if job.left == 0 and lost is None:
                    advance(name, job.values)
            if lost is not None:
                raise lost
            hand_over()
    finally:
        bar.close()
        for job in active.values():
            job.driver.close()
    return Driven(values, time.perf_counter() - t0, task_s, executor.slots, seq)
