"""The issue-3 report: presets and defaults over evaluation realisations.

For both methods, both tau and both input schemes, runs the paper's representative
hyperparameters (``paper``) and this project's defaults (``default``) on evaluation
seeds (never used to choose anything) and writes mean +- s.d. of the autonomous
accuracy at T = 100 beside the floors of the same windows, and NRMSE / JS at T = 500,
to ``results/pipeline/report.{json,csv,md}`` with provenance.

Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python studies/pipeline_report.py [--seeds 5]``
"""

from __future__ import annotations

import argparse
import itertools
import json
import time
from dataclasses import replace
from pathlib import Path

from nwnbook.pipeline.provenance import provenance
from nwnbook.pipeline.records import Summary
from nwnbook.pipeline.runs import EVALUATION_SEEDS, run_many
from nwnbook.pipeline.tables import write_table
from nwnbook.task import preset
from nwnbook.task.metrics import summary_keys

HEADLINE_METRICS = summary_keys(100, 500)


def _fmt(s: Summary, key: str) -> str:
    if key == "accuracy_100_non_diverged":
        return s.score_non_diverged.pm() if s.score_non_diverged else "–"
    return s[key].pm() if key in s else "–"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--out", type=Path, default=Path("results/pipeline"))
    args = parser.parse_args()
    seeds = EVALUATION_SEEDS[: args.seeds]
    cells = list(
        itertools.product(["paper", "default"], ["vn", "nonvn"], [18, 21], ["weighted", "uniform"])
    )
    configs = [
        replace(preset(m, tau, which), scheme=scheme).with_seed(seed)
        for which, m, tau, scheme in cells
        for seed in seeds
    ]
    t0, c0 = time.perf_counter(), time.process_time()
    records = run_many(configs)
    rows = []
    for k, (which, m, tau, scheme) in enumerate(cells):
        s = Summary.of(records[k * len(seeds) : (k + 1) * len(seeds)])
        cfg = preset(m, tau, which)
        rows.append(
            {
                "hyperparameters": which,
                "method": m,
                "tau": tau,
                "scheme": scheme,
                "alpha": cfg.alpha,
                "ridge": cfg.ridge,
                "t_train": cfg.t_train,
                "n": s.n,
                "diverged": s.diverged,
                **{
                    f"{key}_{stat}": getattr(s[key], stat)
                    for key in HEADLINE_METRICS
                    if key in s
                    for stat in ("mean", "sd")
                },
                "summary": s,
            }
        )
    args.out.mkdir(parents=True, exist_ok=True)
    write_table([{k: v for k, v in r.items() if k != "summary"} for r in rows], args.out / "report")
    info = provenance(
        {"seeds": list(seeds), "cells": len(cells)},
        wall_s=time.perf_counter() - t0,
        cpu_s_main=time.process_time() - c0,
    )
    (args.out / "records.json").write_text(
        json.dumps({"provenance": info, "records": [r.to_json() for r in records]}, indent=1)
    )
    lines = [
        f"Evaluation seeds {seeds[0]}-{seeds[-1]}; git {info['git_commit']}; "
        f"wall {info['wall_s'] / 60:.1f} min.",
        "",
        "| hyper-parameters | method | tau | scheme | accuracy T=100 | same, non-diverged | "
        "floor: mean | "
        "floor: last value | train accuracy | NRMSE T=500 | JS T=500 | JS calibration | "
        "diverged |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        s = r["summary"]
        lines.append(
            f"| {r['hyperparameters']} | {r['method']} | {r['tau']} | {r['scheme']} | "
            f"{_fmt(s, 'accuracy_100')} | {_fmt(s, 'accuracy_100_non_diverged')} | "
            f"{_fmt(s, 'floor_mean_accuracy_100')} | "
            f"{_fmt(s, 'floor_last_value_accuracy_100')} | {_fmt(s, 'train_accuracy')} | "
            f"{_fmt(s, 'nrmse_500')} | {_fmt(s, 'js_500')} | {_fmt(s, 'js_calibration_500')} | "
            f"{r['diverged']}/{r['n']} |"
        )
    (args.out / "report.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
