"""Many runs at once: configurations over realisations, in parallel, as typed records.

Realisations are seeds of the network, the electrodes and the input weights together
(:meth:`~nwnbook.task.experiment.ExperimentConfig.with_seed`). Seeds are split by purpose
so that nothing is reported on the seeds it was chosen on:

- :data:`nwnbook.pipeline.profiles.TUNING_SEEDS` (0-99) for the Optuna objective,
- :data:`EXPLORATION_SEEDS` (100-199) for choosing defaults by hand,
- :data:`EVALUATION_SEEDS` (1000 and up) for reported numbers.

Workers are separate processes with one BLAS thread each (two-thread OpenBLAS is slower
for these solves).
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from pathlib import Path

from ..errors import NwnbookError
from ..task import ExperimentConfig, run_experiment
from .layout import run_file
from .provenance import provenance
from .records import RunRecord, file_digest
from .workers import die_with_parent, spawn_context, worker_count

__all__ = ["EVALUATION_SEEDS", "EXPLORATION_SEEDS", "iter_runs", "run_many"]

EXPLORATION_SEEDS = tuple(range(100, 200))
"""Realisations for choosing defaults by hand (never reported)."""
EVALUATION_SEEDS = tuple(range(1000, 1100))
"""Realisations of every reported number (never used to choose anything)."""


def _worker(job: tuple[ExperimentConfig, str | None]) -> RunRecord:
    from threadpoolctl import threadpool_limits

    config, save_dir = job
    cpu0 = time.process_time()
    with threadpool_limits(1):
        result = run_experiment(config)
    cpu = time.process_time() - cpu0
    if save_dir is None:
        return RunRecord.of(result, cpu_s=cpu)
    name = run_file(config)
    path = result.save(Path(save_dir) / name, provenance=provenance(config.to_dict()))
    return RunRecord.of(result, cpu_s=cpu, file=name, file_sha256=file_digest(path))


def iter_runs(
    configs: Sequence[ExperimentConfig],
    workers: int | None = None,
    progress: bool = True,
    save_dir: str | Path | Sequence[str | Path | None] | None = None,
) -> Iterator[RunRecord]:
    """Run every configuration and yield one :class:`RunRecord` each, in order, as soon
    as it and every run before it are done (so a caller can keep what is finished when
    a long batch is interrupted).

    Parameters
    ----------
    configs : sequence of ExperimentConfig
    workers : int, optional
        Processes (default: the number of CPUs), at most ``len(configs)`` and the CPUs
        (:func:`~nwnbook.pipeline.workers.worker_count`); 1 runs inline. Workers die
        with this process. Runs are handed out one at a time, so runs of different
        lengths share the workers evenly.
    progress : bool
        tqdm bar over the runs.
    save_dir : path or sequence of paths, optional
        Also save each run's trajectories and record there
        (:func:`~nwnbook.pipeline.layout.run_file`, ``.npz``): one folder for every run,
        or one per configuration (``None`` for a run not to save).
    """
    from tqdm import tqdm

    configs = list(configs)
    if not configs:
        return
    if save_dir is None or isinstance(save_dir, str | Path):
        dirs = [save_dir] * len(configs)
    else:
        dirs = list(save_dir)
        if len(dirs) != len(configs):
            raise NwnbookError(
                f"save_dir must be one folder or one per configuration ({len(configs)}); "
                f"got {len(dirs)}"
            )
    for d in set(dirs) - {None}:
        Path(d).mkdir(parents=True, exist_ok=True)
    jobs = [(c, None if d is None else str(d)) for c, d in zip(configs, dirs, strict=True)]
    n = worker_count(workers, len(configs))
    with tqdm(total=len(configs), disable=not progress, desc="runs", unit="run") as bar:
        if n == 1:
            for job in jobs:
                yield _worker(job)
                bar.update(1)
            return
        pool = spawn_context().Pool(n, initializer=die_with_parent)
        try:
            for rec in pool.imap(_worker, jobs):
                bar.update(1)
                yield rec
            pool.close()
        except BaseException:
            pool.terminate()
            raise
        finally:
            pool.join()


def run_many(
    configs: Sequence[ExperimentConfig],
    workers: int | None = None,
    progress: bool = True,
    save_dir: str | Path | Sequence[str | Path | None] | None = None,
) -> list[RunRecord]:
    """Every run of :func:`iter_runs` (same parameters), as a list in order."""
    return list(iter_runs(configs, workers, progress, save_dir))
