"""Many runs at once: configurations over realisations, on any executor, as typed records.

Realisations are seeds of the network, the electrodes and the input weights together
(:meth:`~nwnbook.task.experiment.ExperimentConfig.with_seed`). Seeds are split by purpose
so that nothing is reported on the seeds it was chosen on:

- :data:`nwnbook.pipeline.profiles.TUNING_SEEDS` (0-99) for the Optuna objective and
  the re-scoring of a study's top trials,
- :data:`EXPLORATION_SEEDS` (100-199) for choosing defaults by hand,
- :data:`EVALUATION_SEEDS` (1000 and up) for reported numbers.

A run is a task of :mod:`nwnbook.pipeline.executors` (:func:`run_config`): a worker
returns the result, and the coordinating process saves it (:func:`save_run`), so a
worker on another machine needs no access to the results folder.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path

from ..task import ExperimentConfig, ExperimentResult, run_experiment
from .coordinator import Stage, Task, drive
from .executors import Executor, make_executor, task_key
from .layout import run_file
from .provenance import provenance
from .records import RunRecord, file_digest

__all__ = ["EVALUATION_SEEDS", "EXPLORATION_SEEDS", "run_config", "run_many", "save_run"]

EXPLORATION_SEEDS = tuple(range(100, 200))
"""Realisations for choosing defaults by hand (never reported)."""
EVALUATION_SEEDS = tuple(range(1000, 1100))
"""Realisations of every reported number (never used to choose anything)."""


def run_config(config: ExperimentConfig) -> tuple[ExperimentResult, float]:
    """A worker's task: one run of ``config``; the result and its CPU time (s)."""
    cpu0 = time.process_time()
    result = run_experiment(config)
    return result, time.process_time() - cpu0


def run_task(config: ExperimentConfig) -> Task:
    """The :class:`~nwnbook.pipeline.coordinator.Task` of one run."""
    return Task(run_config, config, task_key(run_config, config))


def save_run(result: ExperimentResult, cpu_s: float, folder: str | Path | None) -> RunRecord:
    """The record of a finished run; its trajectories saved in ``folder`` first
    (:func:`~nwnbook.pipeline.layout.run_file`, with provenance) unless it is None."""
    if folder is None:
        return RunRecord.of(result, cpu_s=cpu_s)
    name = run_file(result.config)
    Path(folder).mkdir(parents=True, exist_ok=True)
    path = result.save(Path(folder) / name, provenance=provenance(result.config.to_dict()))
    return RunRecord.of(result, cpu_s=cpu_s, file=name, file_sha256=file_digest(path))


def _runs_driver(configs: list[ExperimentConfig]):
    values = yield Stage([run_task(c) for c in configs])
    return [save_run(result, cpu, None) for result, cpu in values]


def run_many(
    configs: Sequence[ExperimentConfig],
    workers: int | None = None,
    progress: bool = True,
    executor: Executor | None = None,
) -> list[RunRecord]:
    """Every configuration run once, their records in order.

    Parameters
    ----------
    configs : sequence of ExperimentConfig
    workers : int, optional
        Local processes (default: the CPUs), at most ``len(configs)``; 1 runs inline.
        Ignored when ``executor`` is given.
    progress : bool
        A progress bar over the runs.
    executor : Executor, optional
        Where the runs go (:mod:`nwnbook.pipeline.executors`); default a local one.
    """
    configs = list(configs)
    if not configs:
        return []
    if executor is None:
        with make_executor(workers, tasks=len(configs)) as ex:
            return run_many(configs, progress=progress, executor=ex)
    return drive({"runs": _runs_driver(configs)}, executor, progress, desc="runs").values["runs"]
