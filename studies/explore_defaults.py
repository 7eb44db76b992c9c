"""Hand exploration behind the defaults of ``nwnbook predict`` (issue 3; baselines issue 12).

Runs a small grid per (method, tau) on exploration seeds (never the reported ones), each
run on its seed's window of the series (:func:`nwnbook.task.windows.window_offsets`,
anchored on the first autonomous step; the nanowire defaults were chosen in issue 3 on
the fixed window, before windows were seeded), and prints the settings ranked by mean
autonomous accuracy over T = 100, with the predict-the-mean floor. Writes
``results/explore/<method>_tau<tau>.json``.

Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python studies/explore_defaults.py [--seeds 3]
[--methods esn nvar nvar3] [--workers 1]``
"""

from __future__ import annotations

import argparse
import itertools
import json
from dataclasses import replace
from pathlib import Path

from nwnbook.pipeline.records import Summary
from nwnbook.pipeline.runs import EXPLORATION_SEEDS, run_many
from nwnbook.task import preset, window_offsets

GRIDS = {
    "nonvn": {"alpha": [0.2, 0.5, 1.0], "ridge": [1e-7, 1e-5, 1e-3]},
    "vn": {"period": [0.05, 0.1], "alpha": [0.3, 1.0], "ridge": [1e-5, 1e-3, 1e-1]},
    "esn": {
        "alpha": [0.1, 0.5, 1.0],
        "esn_radius": [0.5, 0.9, 1.2],
        "esn_leak": [0.3, 1.0],
        "ridge": [1e-8, 1e-6],
    },
    "nvar": {"nvar_delays": [2, 4, 6, 8], "nvar_stride": [1, 3, 6, 9], "ridge": [1e-8, 1e-6, 1e-4]},
    "nvar3": {"nvar_delays": [2, 4, 6], "nvar_stride": [1, 3, 6, 9], "ridge": [1e-8, 1e-6, 1e-4]},
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--methods", nargs="+", default=["nonvn", "vn"])
    parser.add_argument("--taus", nargs="+", type=int, default=[18, 21])
    parser.add_argument("--out", type=Path, default=Path("results/explore"))
    parser.add_argument(
        "--grid",
        type=json.loads,
        default=None,
        help="JSON grid replacing the built-in one, e.g. '{\"alpha\": [1, 2]}'",
    )
    parser.add_argument("--tag", default="", help="suffix of the output file names")
    parser.add_argument("--workers", type=int, default=None, help="processes (default: CPUs)")
    args = parser.parse_args()
    seeds = EXPLORATION_SEEDS[: args.seeds]
    args.out.mkdir(parents=True, exist_ok=True)
    for method, tau in itertools.product(args.methods, args.taus):
        grid = args.grid or GRIDS[method]
        settings = [
            dict(zip(grid, values, strict=True)) for values in itertools.product(*grid.values())
        ]
        base = preset(method, tau)
        configs = []
        for s in settings:
            cfg = replace(base, **s)
            for seed in seeds:
                (offset,) = window_offsets(seed, 1, teacher_inputs=cfg.teacher_inputs)
                configs.append(replace(cfg.with_seed(seed), series_offset=offset))
        records = run_many(configs, workers=args.workers)
        rows = []
        for k, s in enumerate(settings):
            rows.append((s, Summary.of(records[k * len(seeds) : (k + 1) * len(seeds)])))
        rows.sort(key=lambda r: -r[1].score.mean)
        name = f"{method}_tau{tau}{args.tag}.json"
        body = [{"setting": s, "summary": summary.to_json()} for s, summary in rows]
        (args.out / name).write_text(json.dumps(body, indent=2))
        print(f"\n{method} tau={tau} (seeds {seeds[0]}-{seeds[-1]})")
        for setting, summary in rows:
            print(
                f"  {setting}  acc {summary.score.pm()}  "
                f"floor {summary['floor_mean_accuracy_100'].mean:.3f}  "
                f"diverged {summary.diverged}  js {summary['js_500'].mean:.3f}"
            )


if __name__ == "__main__":
    main()
