"""Many runs at once: a configuration over realisations, in parallel, summarised.

Realisations are seeds of the network, the electrodes and the input weights together
(:meth:`ExperimentConfig.with_seed`). Seeds are split by purpose so that nothing is
reported on the seeds it was chosen on:

- :data:`EXPLORATION_SEEDS` (100-199) for choosing defaults by hand,
- :data:`EVALUATION_SEEDS` (1000 and up) for reported numbers.

Workers are separate processes with one BLAS thread each (two-thread OpenBLAS is slower
for these solves).
"""

from __future__ import annotations

import csv
import json
import math
import multiprocessing as mp
import os
import time
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from .experiment import ExperimentConfig, ExperimentResult, run_experiment
from .provenance import provenance

__all__ = [
    "EVALUATION_SEEDS",
    "EXPLORATION_SEEDS",
    "run_file",
    "run_many",
    "summarise",
    "write_table",
]

EXPLORATION_SEEDS = tuple(range(100, 200))
EVALUATION_SEEDS = tuple(range(1000, 1100))

SUMMARY_KEYS = (
    "accuracy_100",
    "nrmse_100",
    "train_accuracy",
    "train_nrmse",
    "nrmse_500",
    "js_500",
    "js_500_calibration",
    "floor_mean_accuracy_100",
    "floor_last_value_accuracy_100",
    "valid_steps",
    "valid_lyapunov_times",
)


def run_file(config: ExperimentConfig) -> str:
    """File name of a saved run: ``<method>-tau<tau>-seed<network_seed>.npz``."""
    return f"{config.method}-tau{config.tau}-seed{config.network_seed}.npz"


def _worker(job: tuple[ExperimentConfig, str | None]) -> dict:
    from threadpoolctl import threadpool_limits

    config, save_dir = job
    cpu0 = time.process_time()
    with threadpool_limits(1):
        result = run_experiment(config)
    record = _record(result)
    record["cpu_s"] = time.process_time() - cpu0
    if save_dir is not None:
        path = Path(save_dir) / run_file(config)
        result.save(path, provenance=provenance(config.to_dict()))
        record["file"] = path.name
    return record


def _record(result: ExperimentResult) -> dict:
    return {
        "config": result.config.to_dict(),
        "metrics": result.metrics,
        "wall_s": result.info["wall_s"],
        "solver": result.info["solver"],
        "on_fraction_end": result.info["on_fraction_end"],
    }


def run_many(
    configs: Sequence[ExperimentConfig],
    workers: int | None = None,
    progress: bool = True,
    save_dir: str | Path | None = None,
) -> list[dict]:
    """Run every configuration; returns one record (config, metrics, wall and CPU time) each.

    Parameters
    ----------
    configs : sequence of ExperimentConfig
    workers : int, optional
        Processes (default: the number of CPUs, at most ``len(configs)``); 1 runs inline.
    progress : bool
        tqdm bar over the runs.
    save_dir : path, optional
        Also save each run's trajectories and record there (:func:`run_file`, ``.npz``).
    """
    from tqdm import tqdm

    configs = list(configs)
    n = workers or min(len(configs), os.cpu_count() or 1)
    if n < 1:
        raise ValueError(f"workers must be >= 1, got {workers!r}")
    if save_dir is not None:
        Path(save_dir).mkdir(parents=True, exist_ok=True)
    jobs = [(c, None if save_dir is None else str(save_dir)) for c in configs]
    bar = tqdm(total=len(configs), disable=not progress, desc="runs", unit="run")
    out: list[dict] = []
    if n == 1:
        for job in jobs:
            out.append(_worker(job))
            bar.update(1)
    else:
        pool = mp.get_context("spawn").Pool(n)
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


def summarise(records: Iterable[dict]) -> dict:
    """Mean, s.d. (ddof 1 when n > 1), min, max and median of each metric, the divergence
    count (within the horizon), and the T = 100 accuracy over the runs that did not
    diverge within those 100 steps (diverged runs score -1)."""
    recs = list(records)
    out: dict = {"n": len(recs), "diverged": int(sum(r["metrics"]["diverged"] for r in recs))}
    for key in SUMMARY_KEYS:
        values = np.array([r["metrics"][key] for r in recs if key in r["metrics"]], float)
        if values.size == 0:
            continue
        sd = float(values.std(ddof=1)) if values.size > 1 else 0.0
        out[key] = {
            "mean": float(values.mean()),
            "sd": sd,
            "min": float(values.min()),
            "max": float(values.max()),
            "median": float(np.median(values)),
        }
    kept = [
        r["metrics"]["accuracy_100"]
        for r in recs
        if "accuracy_100" in r["metrics"]
        and not r["metrics"].get("diverged_100", r["metrics"]["diverged"])
    ]
    if kept:
        out["accuracy_100_non_diverged"] = {
            "mean": float(np.mean(kept)),
            "sd": float(np.std(kept, ddof=1)) if len(kept) > 1 else 0.0,
            "n": len(kept),
        }
    return out


def write_table(rows: list[dict], path: str | Path, provenance: dict | None = None) -> None:
    """Write summary rows (flat dicts) as CSV and JSON next to each other.

    The JSON holds the list of rows, or ``{"rows": ..., "provenance": ...}`` when a
    provenance record is given.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    body = rows if provenance is None else {"rows": rows, "provenance": provenance}
    path.with_suffix(".json").write_text(json.dumps(body, indent=2))
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with path.with_suffix(".csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=keys)
        writer.writeheader()
        for r in rows:
            writer.writerow(
                {
                    k: (f"{v:.6g}" if isinstance(v, float) and math.isfinite(v) else v)
                    for k, v in r.items()
                }
            )
