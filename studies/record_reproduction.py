"""Write the record of a finished ``nwnbook reproduce`` run; optionally prove a second
run of the same command made the same studies and the same Table 1.

Reads ``<results>/<profile>/``: ``reproduce.json`` (its first call, from an empty results
folder), Table 1, every evaluation and the Optuna studies, and writes a JSON record
beside a Markdown summary. With ``--compare OTHER`` (the results root of a second run of
the same command, e.g. on another executor), the record also holds the comparison:
Table 1 Markdown byte for byte, and every study's trials (number, parameters, value,
state), re-scores and chosen trial. ``--choice`` adds what the choice of the best trial
buys (:func:`nwnbook.pipeline.choice.choice_effects`: evaluates ``best-tuning`` where
it is missing). Every path in the record is relative to the repository.

Run (after ``nwnbook reproduce --profile paper --results results``)::

    .venv/bin/python studies/record_reproduction.py --profile paper --results results \\
        --compare results-dask --choice --out studies/results/2026-12-20-paper-profile
"""

from __future__ import annotations

import argparse
import hashlib
import json
from pathlib import Path

from nwnbook.pipeline.choice import choice_effects, rescored_trials, selection_bias
from nwnbook.pipeline.layout import ResultsLayout
from nwnbook.pipeline.profiles import get_profile
from nwnbook.pipeline.protocol import load_evaluation
from nwnbook.pipeline.storage import make_storage
from nwnbook.pipeline.tuning import chosen_trial, study_name, top_trial, trial_params
from nwnbook.task.paper import BASELINE_CASES, CASES

REPO = Path(__file__).resolve().parents[1]


def relative(path: str | Path) -> str:
    """``path`` relative to the repository when it lies inside it, else as it is."""
    path = Path(path).resolve()
    return str(path.relative_to(REPO)) if path.is_relative_to(REPO) else str(path)


def simulated_steps(config) -> int:
    """Simulated steps of one run: teacher-forced inputs and the closed loop, each held
    for ``substeps`` steps (a run stopped by divergence takes fewer)."""
    return (config.teacher_inputs + config.horizon) * config.substeps


def load_study(case, profile, layout: ResultsLayout):
    import optuna

    name = study_name(case, profile.space, profile, profile.ridge_search)
    return optuna.load_study(study_name=name, storage=make_storage(None, layout))


def study_fingerprint(study) -> dict:
    """What must not depend on how a study was run."""
    return {
        "trials": [[t.number, t.params, t.value, t.state.name] for t in study.trials],
        "rescore": {k: {**v, "wall_s": None} for k, v in study.user_attrs["rescore"].items()},
        "selection": study.user_attrs["selection"],
    }


def case_record(case, profile, layout: ResultsLayout) -> dict:
    study = load_study(case, profile, layout)
    states: dict[str, int] = {}
    for t in study.trials:
        states[t.state.name] = states.get(t.state.name, 0) + 1
    wall = [t.user_attrs.get("wall_s", 0.0) for t in study.trials]
    # Each trial ran one run per tuning realisation it reached (a pruned one fewer).
    steps = [
        len(t.user_attrs.get("accuracies", []))
        * simulated_steps(profile.configure(case, trial_params(t), horizon=profile.tuning_horizon))
        for t in study.trials
    ]
    best, selection = chosen_trial(study)
    rescored = rescored_trials(study)
    out = {
        "method": case.method,
        "tau": case.tau,
        "study": study.study_name,
        "trial_states": states,
        "trial_wall_s_total": sum(wall),
        "rescore_wall_s_total": sum(v["wall_s"] for v in study.user_attrs["rescore"].values()),
        "trial_simulated_steps_total": sum(steps),
        "trial_us_per_simulated_step": 1e6 * sum(wall) / max(1, sum(steps)),
        "best_trial": best.number,
        "best_tuning_accuracy": best.value,
        "best_accuracy_all_tuning_realisations": selection["value"],
        "best_params": trial_params(best),
        "top_tuning_trial": top_trial(study).number,
        "rescored": [
            {"trial": r.number, "tuning": r.tuning, "rescore": r.rescore, "chosen": r.chosen}
            for r in rescored
        ],
        "selection_bias": selection_bias(rescored).to_json() if rescored else None,
        "evaluations": {},
    }
    for source in ("best", "default"):
        ev = load_evaluation(case, profile.name, source, results=layout.root)
        run_steps = sum(simulated_steps(r.config) for r in ev.records)
        run_wall = sum(r.wall_s for r in ev.records)
        out["evaluations"][source] = {
            "file": relative(layout.evaluation(ev.name)),
            "eval_seeds": ev.seeds,
            "params": ev.params,
            "summary": {k: v.to_json() for k, v in ev.summary.stats.items()},
            "diverged": ev.summary.diverged,
            "run_wall_s_total": run_wall,
            "simulated_steps_total": run_steps,
            "us_per_simulated_step": 1e6 * run_wall / run_steps,
        }
    return out


def run_record(layout: ResultsLayout, interrupted: list[dict] | None = None) -> dict:
    """The ``reproduce`` calls of a results folder: wall, CPU, executor, occupancy.

    The first call that finished gives command, executor and occupancy; ``wall_s`` and
    ``cpu_s`` add every finished call. A call that was stopped before it finished left no
    entry in ``reproduce.json``: ``interrupted`` adds such sittings, each ``{"wall_s": …,
    "source": …}`` naming where its time was read (e.g. a log's timestamps)."""
    history = [h["provenance"] for h in json.loads(layout.reproduce_log.read_text())["history"]]
    first = history[0]
    keys = ("executor", "slots", "address", "task_s", "tasks", "occupancy")
    sittings = [dict(i) for i in interrupted or []]
    sittings += [
        {
            "wall_s": h["wall_s"],
            "cpu_s": h["cpu_s"],
            "source": "reproduce.json",
            "git_commit": h["git_commit"],
            "date": h["date"],
        }
        for h in history
    ]
    return {
        "results": relative(layout.base),
        "command": first["command"],
        "wall_s": sum(x["wall_s"] for x in sittings),
        "cpu_s": sum(h["cpu_s"] for h in history),
        "cpu_s_covers": "the sittings recorded in reproduce.json",
        "sittings": sittings,
        **{k: first[k] for k in keys if k in first},
        "git_commit": first["git_commit"],
        "date": first["date"],
    }


def compare(profile, a: ResultsLayout, b: ResultsLayout, cases, interrupted=None) -> dict:
    """Table 1 Markdown byte for byte, and every study's fingerprint, of two runs."""
    md = [(x.base / "table1.md").read_bytes() for x in (a, b)]
    studies = {}
    for case in cases:
        prints = [study_fingerprint(load_study(case, profile, x)) for x in (a, b)]
        studies[case.slug] = prints[0] == prints[1]
    return {
        "other": run_record(b, interrupted),
        "table1_md_sha256": [hashlib.sha256(m).hexdigest() for m in md],
        "table1_md_identical": md[0] == md[1],
        "studies_identical": studies,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="paper")
    ap.add_argument("--results", default="results")
    ap.add_argument("--compare", help="results root of a second run of the same command")
    ap.add_argument("--choice", action="store_true", help="also record choice_effects")
    ap.add_argument("--out", required=True, help="output path without suffix")
    ap.add_argument(
        "--interrupted",
        nargs=2,
        action="append",
        metavar=("WALL_S", "SOURCE"),
        help="a sitting of --results stopped before it finished: its wall time and where "
        "that was read (repeatable)",
    )
    ap.add_argument(
        "--other-interrupted",
        nargs=2,
        action="append",
        metavar=("WALL_S", "SOURCE"),
        help="the same for a sitting of --compare",
    )
    args = ap.parse_args()
    interrupted = [{"wall_s": float(w), "source": src} for w, src in args.interrupted or []]
    other_stops = [{"wall_s": float(w), "source": src} for w, src in args.other_interrupted or []]
    profile = get_profile(args.profile)
    layout = ResultsLayout(Path(args.results), profile.name)
    cases = CASES + BASELINE_CASES
    record = {
        "what": f"nwnbook reproduce --profile {profile.name}, from an empty results folder",
        "profile": {
            "name": profile.name,
            "trials": profile.trials,
            "tuning_batch": profile.tuning_batch,
            "tuning_seeds": list(profile.tuning_seeds),
            "rescore_top": profile.rescore_top,
            "rescore_seeds": list(profile.rescore_seeds),
            "n_eval_seeds": profile.n_eval_seeds,
            "n_nodes": profile.n_nodes,
            "space": profile.space,
            "ridge_search": profile.ridge_search,
        },
        "run": run_record(layout, interrupted),
        "table1": relative(layout.base / "table1.md"),
        "cases": [case_record(c, profile, layout) for c in cases],
    }
    # Every task's own wall time, from the studies and evaluations themselves (a
    # sitting stopped before it finished left no occupancy of its own in the log).
    task_s = sum(
        c["trial_wall_s_total"]
        + c["rescore_wall_s_total"]
        + sum(e["run_wall_s_total"] for e in c["evaluations"].values())
        for c in record["cases"]
    )
    record["run"]["task_s_total"] = task_s
    record["run"]["occupancy_all_sittings"] = task_s / (
        record["run"]["wall_s"] * record["run"]["slots"]
    )
    if args.compare:
        other = ResultsLayout(Path(args.compare), profile.name)
        record["comparison"] = compare(profile, layout, other, cases, other_stops)
    if args.choice:
        effects = choice_effects(profile, layout, CASES, progress=True)
        record["choice_effects"] = {
            c.slug: {src: stat.to_json() for src, stat in e.items()} for c, e in effects.items()
        }
    out = Path(args.out)
    out.with_suffix(".json").write_text(json.dumps(record, indent=2) + "\n")
    out.with_suffix(".md").write_text(markdown(record, layout))
    print(f"wrote {out.with_suffix('.json')} and .md")


def _run_line(run: dict) -> str:
    occupancy = (
        f", workers {100 * run['occupancy']:.1f} % busy in the first recorded sitting"
        if "occupancy" in run
        else ""
    )
    sittings = run["sittings"]
    parts = (
        ""
        if len(sittings) == 1
        else " in {} sittings ({})".format(
            len(sittings),
            " + ".join(f"{x['wall_s'] / 60:.1f} min, {x['source']}" for x in sittings),
        )
    )
    if "occupancy_all_sittings" in run:
        occupancy += (
            f"; the tasks' own times sum to {run['task_s_total'] / 60:.1f} min, "
            f"{100 * run['occupancy_all_sittings']:.1f} % of {run.get('slots')} slots over "
            "the whole wall time"
        )
    return (
        f"`{run['command']}`: {run['wall_s'] / 60:.1f} min wall{parts}; "
        f"{run['cpu_s'] / 60:.1f} min CPU ({run['cpu_s_covers']}) on {run.get('slots')} "
        f"slots ({run.get('executor')}){occupancy}; commit {run['git_commit'][:7]}, "
        f"{run['date']}"
    )


def markdown(record: dict, layout: ResultsLayout) -> str:
    """The record as Markdown: the runs, the studies, the choice, Table 1."""
    lines = [f"# {record['what']}", "", f"- {_run_line(record['run'])}"]
    comparison = record.get("comparison")
    if comparison:
        same = comparison["table1_md_identical"]
        studies = comparison["studies_identical"]
        lines += [
            f"- {_run_line(comparison['other'])}",
            "",
            f"Table 1 Markdown of the two runs: {'byte-identical' if same else 'DIFFERENT'} "
            f"(SHA-256 {comparison['table1_md_sha256'][0][:16]}…"
            f"{'' if same else ' vs ' + comparison['table1_md_sha256'][1][:16] + '…'}); "
            f"studies identical (trials, re-scores, choice): {sum(studies.values())} of "
            f"{len(studies)}.",
        ]
    lines += [
        "",
        "JSON record beside this file.",
        "",
        "| case | trials (completed / pruned) | trial time (min) | re-scoring (min) "
        "| chosen trial | tuning | all tuning realisations | top tuning trial "
        "| selection bias (tuning − re-score) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for c in record["cases"]:
        s = c["trial_states"]
        bias = c["selection_bias"]
        bias = "" if bias is None else f"{bias['mean']:.4f} ± {bias['sd']:.4f}"
        lines.append(
            f"| {c['method']} τ = {c['tau']} | {s.get('COMPLETE', 0)} / {s.get('PRUNED', 0)} "
            f"| {c['trial_wall_s_total'] / 60:.1f} | {c['rescore_wall_s_total'] / 60:.1f} "
            f"| {c['best_trial']} | {c['best_tuning_accuracy']:.4f} "
            f"| {c['best_accuracy_all_tuning_realisations']:.4f} | {c['top_tuning_trial']} "
            f"| {bias} |"
        )
    effects = record.get("choice_effects")
    if effects:
        lines += [
            "",
            "Tuned minus defaults, accuracy over T = 100 on the evaluation realisations, "
            "paired run by run (mean ± s.d., standard error):",
            "",
            "| case | best tuning score − defaults | re-scored choice − defaults |",
            "|---|---|---|",
        ]
        for slug, e in effects.items():
            cells = [
                f"{e[src]['mean']:.4f} ± {e[src]['sd']:.4f} "
                f"(s.e. {e[src]['sd'] / e[src]['n'] ** 0.5:.4f})"
                for src in ("best-tuning", "best")
            ]
            lines.append(f"| {slug} | {cells[0]} | {cells[1]} |")
    table = (layout.base / "table1.md").read_text()
    return "\n".join(lines) + "\n\n" + table.replace("# Table 1", "## Table 1", 1)


if __name__ == "__main__":
    main()
