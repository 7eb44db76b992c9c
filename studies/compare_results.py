"""Compare two results roots run by different code: every per-run metric and Table 1 cell.

Used to show that a change moved no number (issue 9: the package's new layout). Runs are
matched by (method, tau, hyperparameter source, realisation seed); each metric must be
equal to the last bit. Metric keys renamed between the two versions are mapped first
(:data:`RENAMED`). The Table 1 files are compared cell by cell.

Run: ``.venv/bin/python studies/compare_results.py OLD_ROOT NEW_ROOT PROFILE``
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

RENAMED = {"js_500_calibration": "js_calibration_500"}
"""Old key -> new key (the calibration JS took the window last, like every windowed metric)."""


def _key(name: str) -> str:
    for suffix in ("_mean", "_sd"):
        if name.endswith(suffix):
            return RENAMED.get(name[: -len(suffix)], name[: -len(suffix)]) + suffix
    return RENAMED.get(name, name)


def runs(root: Path, profile: str) -> dict[tuple, dict]:
    """Per-run metrics of every evaluation file under ``root/profile``."""
    out = {}
    for path in sorted((root / profile / "evaluation").glob("*.json")):
        data = json.loads(path.read_text())
        for rec in data["records"]:
            cfg = rec["config"]
            tau = cfg["series"]["tau"] if isinstance(cfg.get("series"), dict) else cfg["tau"]
            key = (cfg["method"], tau, data["source"], cfg["network_seed"])
            out[key] = {_key(k): v for k, v in rec["metrics"].items()}
    return out


def table(root: Path, profile: str) -> dict[tuple, dict]:
    """The numeric cells of ``table1.json``."""
    rows = json.loads((root / profile / "table1.json").read_text())["rows"]
    return {
        (r["method"], r["tau"], r["source"]): {
            _key(k): v for k, v in r.items() if k.endswith(("_mean", "_sd"))
        }
        for r in rows
    }


def _same(a, b) -> bool:
    both_nan = isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)
    return a == b or both_nan


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("profile")
    args = parser.parse_args()
    old, new = runs(args.old, args.profile), runs(args.new, args.profile)
    if old.keys() != new.keys():
        print(f"different runs: {sorted(old.keys() ^ new.keys())}")
        return 1
    differences = [
        (k, m, v, new[k].get(m))
        for k in sorted(old)
        for m, v in old[k].items()
        if not _same(v, new[k].get(m))
    ]
    t_old, t_new = table(args.old, args.profile), table(args.new, args.profile)
    differences += [
        (k, m, v, t_new.get(k, {}).get(m))
        for k in sorted(t_old)
        for m, v in t_old[k].items()
        if not _same(v, t_new.get(k, {}).get(m))
    ]
    for d in differences:
        print("differs:", *d)
    n_metrics = sum(len(v) for v in old.values())
    n_cells = sum(len(v) for v in t_old.values())
    print(
        f"{len(old)} runs, {n_metrics} per-run metrics, {n_cells} Table 1 cells compared: "
        f"{len(differences)} differences"
    )
    return 1 if differences else 0


if __name__ == "__main__":
    raise SystemExit(main())
