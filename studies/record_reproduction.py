"""Write the record of a finished ``nwnbook reproduce`` run (issue 10's reproduction record).

Reads ``<results>/<profile>/``: ``reproduce.json`` (the first call, from an empty results
folder), both Table 1 files, every evaluation and the Optuna studies, and writes a JSON
record beside a Markdown copy of the tables. Every path in the record is relative to the
repository.

Run (after ``nwnbook reproduce --profile paper --results results``)::

    .venv/bin/python studies/record_reproduction.py --profile paper \\
        --out studies/results/2026-12-16-paper-profile
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from nwnbook.pipeline.layout import ResultsLayout
from nwnbook.pipeline.profiles import get_profile
from nwnbook.pipeline.protocol import load_evaluation
from nwnbook.pipeline.storage import make_storage
from nwnbook.pipeline.tuning import chosen_trial, study_name, trial_params
from nwnbook.task.paper import BASELINE_CASES, CASES

REPO = Path(__file__).resolve().parents[1]


def relative(path: str | Path) -> str:
    """``path`` relative to the repository (it must lie inside it)."""
    return str(Path(path).resolve().relative_to(REPO))


def simulated_steps(config) -> int:
    """Simulated steps of one run: teacher-forced inputs and the closed loop, each held
    for ``substeps`` steps (a run stopped by divergence takes fewer)."""
    return (config.teacher_inputs + config.horizon) * config.substeps


def case_record(case, profile, layout: ResultsLayout, storage) -> dict:
    import optuna

    study = optuna.load_study(
        study_name=study_name(case, profile.space, profile, profile.ridge_search),
        storage=storage,
    )
    states: dict[str, int] = {}
    for t in study.trials:
        states[t.state.name] = states.get(t.state.name, 0) + 1
    done = [t for t in study.trials if t.datetime_complete and t.datetime_start]
    trial_wall = [(t.datetime_complete - t.datetime_start).total_seconds() for t in done]
    # Each trial ran one run per tuning realisation it reached (a pruned one fewer).
    trial_steps = [
        len(t.user_attrs.get("accuracies", []))
        * simulated_steps(profile.configure(case, trial_params(t), horizon=profile.tuning_horizon))
        for t in done
    ]
    out = {
        "method": case.method,
        "tau": case.tau,
        "study": study.study_name,
        "finished_trials": states.get("COMPLETE", 0) + states.get("PRUNED", 0),
        "trial_states": states,
        "trial_wall_s_total": sum(trial_wall),
        "trial_simulated_steps_total": sum(trial_steps),
        "trial_us_per_simulated_step": 1e6 * sum(trial_wall) / max(1, sum(trial_steps)),
        "best_trial": chosen_trial(study)[0].number,
        "best_tuning_accuracy": chosen_trial(study)[0].value,
        "best_params": trial_params(chosen_trial(study)[0]),
        "evaluations": {},
    }
    for source in ("best", "default"):
        ev = load_evaluation(case, profile.name, source, results=layout.root)
        steps = sum(simulated_steps(r.config) for r in ev.records)
        wall = sum(r.wall_s for r in ev.records)
        out["evaluations"][source] = {
            "file": relative(layout.evaluation(ev.name)),
            "eval_seeds": ev.seeds,
            "params": ev.params,
            "summary": {k: v.to_json() for k, v in ev.summary.stats.items()},
            "diverged": ev.summary.diverged,
            "run_wall_s_total": wall,
            "simulated_steps_total": steps,
            "us_per_simulated_step": 1e6 * wall / steps,
        }
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="paper")
    ap.add_argument("--results", default="results")
    ap.add_argument("--out", required=True, help="output path without suffix")
    args = ap.parse_args()
    profile = get_profile(args.profile)
    layout = ResultsLayout(Path(args.results), profile.name)
    log = json.loads(layout.reproduce_log.read_text())
    first = log["history"][0]
    storage = make_storage(None, layout)
    record = {
        "what": f"nwnbook reproduce --profile {profile.name}, from an empty results folder",
        "profile": {
            "name": profile.name,
            "trials": profile.trials,
            "tuning_seeds": list(profile.tuning_seeds),
            "n_eval_seeds": profile.n_eval_seeds,
            "n_nodes": profile.n_nodes,
            "space": profile.space,
            "ridge_search": first["provenance"]["parameters"].get("ridge_search"),
        },
        "total_wall_s": first["provenance"]["wall_s"],
        "total_cpu_s": first["provenance"]["cpu_s"],
        "workers": first["provenance"]["parameters"].get("workers"),
        "steps": first["steps"],
        "provenance": {k: v for k, v in first["provenance"].items() if k != "command"},
        "command": f"nwnbook reproduce --profile {profile.name} --results results",
        "table1": {
            "markdown": relative(layout.table1.with_suffix(".md")),
            "json": relative(layout.table1.with_suffix(".json")),
        },
        "cases": [case_record(c, profile, layout, storage) for c in CASES + BASELINE_CASES],
    }
    out = Path(args.out)
    text = json.dumps(record, indent=2).replace(str(REPO) + "/", "")
    out.with_suffix(".json").write_text(text + "\n")
    out.with_suffix(".md").write_text(markdown(record, layout))
    print(f"wrote {out.with_suffix('.json')} and .md")


def markdown(record: dict, layout: ResultsLayout) -> str:
    """The record as Markdown: total time, time per step of the protocol, both tables."""
    lines = [
        f"# {record['what']}",
        "",
        f"Total wall {record['total_wall_s'] / 60:.1f} min, CPU {record['total_cpu_s'] / 60:.1f}"
        f" min, {record['workers']} workers (commit {record['provenance']['git_commit'][:7]},"
        f" {record['provenance']['date']}). JSON record beside this file.",
        "",
        "| step | wall (min) | finished trials | best tuning accuracy |",
        "|---|---|---|---|",
    ]
    for s in record["steps"]:
        trials = s.get("finished_trials", "")
        best = s.get("best_tuning_accuracy")
        lines.append(
            f"| {s['step']} | {s['wall_s'] / 60:.1f} | {trials} | "
            f"{'' if best is None else f'{best:.4f}'} |"
        )
    lines += [
        "",
        "| case | simulated steps in the study's trials | µs per step (trials) "
        "| µs per step (evaluation runs, best) | best parameters |",
        "|---|---|---|---|---|",
    ]
    for c in record["cases"]:
        ev = c["evaluations"]["best"]
        params = ", ".join(f"{k} = {v:.4g}" for k, v in c["best_params"].items())
        lines.append(
            f"| {c['method']} τ = {c['tau']} | {c['trial_simulated_steps_total']:,} "
            f"| {c['trial_us_per_simulated_step']:.0f} | {ev['us_per_simulated_step']:.0f} "
            f"| {params} |"
        )
    table = (layout.base / "table1.md").read_text().replace(str(REPO) + "/", "")
    return "\n".join(lines) + "\n\n" + table.replace("# Table 1", "## Table 1", 1)


if __name__ == "__main__":
    main()
