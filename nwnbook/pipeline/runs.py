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
from collections.abc import Sequence
from pathlib import Path

from ..task import ExperimentConfig, run_experiment
from .layout import run_file
from .provenance import provenance
from .records import RunRecord, file_digest
from .workers import die_with_parent, spawn_context, worker_count

__all__ = ["EVALUATION_SEEDS", "EXPLORATION_SEEDS", "run_many"]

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


def run_many(
    configs: Sequence[ExperimentConfig],
    workers: int | None = None,
    progress: bool = True,
    save_dir: str | Path | None = None,
) -> list[RunRecord]:
    """Run every configuration; one :class:`RunRecord` each, in order.

    Parameters
    ----------
    configs : sequence of ExperimentConfig
    workers : int, optional
        Processes (default: the number of CPUs), at most ``len(configs)`` and the CPUs
        (:func:`~nwnbook.pipeline.workers.worker_count`); 1 runs inline. Workers die
        with this process.
    progress : bool
        tqdm bar over the runs.
    save_dir : path, optional
        Also save each run's trajectories and record there
        (:func:`~nwnbook.pipeline.layout.run_file`, ``.npz``).
    """
    from tqdm import tqdm

    configs = list(configs)
    n = worker_count(workers, len(configs))
    if save_dir is not None:
        Path(save_dir).mkdir(parents=True, exist_ok=True)
    jobs = [(c, None if save_dir is None else str(save_dir)) for c in configs]
    bar = tqdm(total=len(configs), disable=not progress, desc="runs", unit="run")
    out: list[RunRecord] = []
    if n == 1:
        for job in jobs:
            out.append(_worker(job))
            bar.update(1)
    else:
        pool = spawn_context().Pool(n, initializer=die_with_parent)
        try:
            for rec in pool.imap(_worker, jobs):
                out.append(rec)
                bar.update(1)
            pool.close()
        except BaseException:
            pool.terminate()
            raise
        finally:
            pool.join()
    bar.close()
    return out
