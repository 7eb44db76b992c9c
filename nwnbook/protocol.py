"""The paper's evaluation protocol: tune, evaluate on fresh realisations, tabulate.

One (method, tau) *case* goes through

1. :func:`nwnbook.tuning.tune` on the profile's tuning realisations (seeds 0-99),
2. :func:`evaluate`: the chosen hyperparameters on ``profile.n_eval_seeds`` fresh
   realisations (seeds 1000 and up: new network, electrodes and input weights), with
   the long horizon (T = 500) in the same runs,
3. :func:`table_rows` / :func:`table_markdown`: Table 1 in the paper's format
   (train and autonomous accuracy and NRMSE at T = 100, mean +- s.d.) and the long-
   horizon metrics (NRMSE and JS distance at T = 500, the JS of two unrelated true
   windows, the floors, the valid prediction time) beside the paper's values.

:func:`reproduce` does all four cases into ``<results>/<profile>/``. Every step is
idempotent: a study holding its trials is not rerun, and an evaluation whose file holds
the same run configurations is read back instead of recomputed.

Hyperparameter sources (:data:`SOURCES`): ``best`` (the study's best trial), ``default``
(:data:`nwnbook.experiment.DEFAULTS`, chosen by hand on exploration seeds) and
``paper`` (:data:`nwnbook.experiment.PAPER_PRESETS`, section 2.5).
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

from .evaluate import EVALUATION_SEEDS, SUMMARY_KEYS, run_many, summarise, write_table
from .profiles import get_profile
from .provenance import cpu_clock, provenance

__all__ = [
    "CASES",
    "PAPER_LONG_HORIZON",
    "PAPER_TABLE1",
    "SOURCES",
    "evaluate",
    "load_evaluation",
    "load_run",
    "median_run",
    "reproduce",
    "resolve_params",
    "table_markdown",
    "table_rows",
    "write_tables",
]

CASES = (("vn", 18), ("nonvn", 18), ("vn", 21), ("nonvn", 21))
"""The four (method, tau) cases, in the order of the paper's Table 1."""
SOURCES = ("best", "default", "paper")
EVALUATION_FORMAT = 2
"""Version of the evaluation files and their metrics; a file of another version is
recomputed (2: a divergence after step 100 no longer voids the T = 100 metrics)."""

PAPER_TABLE1 = {
    ("vn", 18): {
        "train_accuracy": (0.9948, 0.0031),
        "accuracy_100": (0.9045, 0.0386),
        "train_nrmse": (0.0052, 0.0031),
        "nrmse_100": (0.0955, 0.0386),
    },
    ("nonvn", 18): {
        "train_accuracy": (0.9655, 0.0012),
        "accuracy_100": (0.8153, 0.0592),
        "train_nrmse": (0.0345, 0.0012),
        "nrmse_100": (0.1847, 0.0592),
    },
    ("vn", 21): {
        "train_accuracy": (0.9943, 0.0025),
        "accuracy_100": (0.8975, 0.0332),
        "train_nrmse": (0.0057, 0.0025),
        "nrmse_100": (0.1025, 0.0332),
    },
    ("nonvn", 21): {
        "train_accuracy": (0.9530, 0.0043),
        "accuracy_100": (0.7619, 0.0686),
        "train_nrmse": (0.0470, 0.0043),
        "nrmse_100": (0.2381, 0.0686),
    },
}
"""The paper's Table 1 (mean, s.d. over 10 realisations, T = 100)."""

PAPER_LONG_HORIZON = {
    ("vn", 18): {"nrmse_500": (0.172, 0.092), "js_500": (0.226, 0.100)},
    ("nonvn", 18): {"nrmse_500": (0.174, 0.032), "js_500": (0.172, 0.056)},
    ("vn", 21): {"nrmse_500": (0.206, 0.036), "js_500": (0.254, 0.110)},
    ("nonvn", 21): {"nrmse_500": (0.226, 0.022), "js_500": (0.271, 0.104)},
}
"""The paper's T = 500 NRMSE and JS distance (section 3.3 text; mean, s.d.)."""


def _cases_checked(method: str, tau: int) -> None:
    if (method, tau) not in CASES:
        raise ValueError(
            f"(method, tau) must be one of {', '.join(f'{m}/{t}' for m, t in CASES)}; "
            f"got {method}/{tau}"
        )


def resolve_params(
    method: str,
    tau: int,
    profile: str,
    source: str = "best",
    storage: str | None = None,
    study: str | None = None,
    space: str | None = None,
    results: str | Path = "results",
) -> tuple[dict, str, dict]:
    """The hyperparameters to evaluate, the preset they override, and where they came from.

    Returns
    -------
    params : dict
        Overrides of the base preset (empty for ``default`` and ``paper``).
    base : str
        ``"default"`` or ``"paper"`` (:func:`nwnbook.experiment.preset`).
    origin : dict
        ``source`` and, for ``best``, the study, storage, trial count and best value.
    """
    _cases_checked(method, tau)
    if source == "default":
        return {}, "default", {"source": "default"}
    if source == "paper":
        return {}, "paper", {"source": "paper"}
    if source != "best":
        raise ValueError(f"source must be one of {', '.join(SOURCES)}; got {source!r}")
    import optuna
    from optuna.trial import TrialState

    from .tuning import journal_path, make_storage, study_name

    prof = get_profile(profile)
    name = study or study_name(method, tau, space or prof.space, prof.name)
    storage = storage or str(journal_path(prof, results))
    try:
        st = optuna.load_study(study_name=name, storage=make_storage(storage, prof))
    except KeyError:
        raise ValueError(
            f"no study {name!r} in {storage}: run `nwnbook tune --method {method} --tau {tau} "
            f"--profile {prof.name}` first, or evaluate --params default"
        ) from None
    complete = st.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    if not complete:
        raise ValueError(f"study {name!r} in {storage} has no finished trial yet")
    best = st.best_trial
    origin = {
        "source": "best",
        "study": name,
        "storage": storage,
        "finished_trials": len(complete),
        "best_trial": best.number,
        "best_tuning_accuracy": best.value,
    }
    return dict(best.params), "default", origin


def evaluate(
    method: str,
    tau: int,
    profile: str = "quick",
    source: str = "best",
    storage: str | None = None,
    study: str | None = None,
    space: str | None = None,
    workers: int | None = None,
    results: str | Path = "results",
    progress: bool = True,
    force: bool = False,
) -> dict:
    """Evaluate one case on the profile's fresh evaluation realisations (T = 500 runs).

    Writes ``<results>/<profile>/evaluation/<method>-tau<tau>-<source>.json`` (records,
    summary, provenance with wall and CPU time) and each run's trajectories under
    ``runs/<source>/``. An existing file with the same run configurations and
    :data:`EVALUATION_FORMAT` is returned as it is unless ``force``.

    Returns
    -------
    dict
        ``method``, ``tau``, ``source``, ``origin``, ``params``, ``seeds``, ``configs``,
        ``records``, ``summary``, ``provenance``.
    """
    prof = get_profile(profile)
    params, base, origin = resolve_params(
        method, tau, profile, source, storage, study, space, results
    )
    seeds = list(EVALUATION_SEEDS[: prof.n_eval_seeds])
    configs = [
        prof.configure(method, tau, params, horizon=500, base=base).with_seed(s) for s in seeds
    ]
    path = _evaluation_path(method, tau, prof.name, source, results)
    out_dir = path.parent
    if path.exists() and not force:
        cached = json.loads(path.read_text())
        if cached.get("format") == EVALUATION_FORMAT and cached.get("configs") == [
            c.to_dict() for c in configs
        ]:
            return {**cached, "reused": True}
    wall0, cpu0 = time.perf_counter(), cpu_clock()
    records = run_many(
        configs, workers=workers, progress=progress, save_dir=out_dir / "runs" / source
    )
    wall, cpu = time.perf_counter() - wall0, cpu_clock() - cpu0
    result = {
        "format": EVALUATION_FORMAT,
        "method": method,
        "tau": tau,
        "source": source,
        "origin": origin,
        "params": params,
        "base_preset": base,
        "profile": prof.name,
        "seeds": seeds,
        "configs": [c.to_dict() for c in configs],
        "records": records,
        "summary": summarise(records),
        "provenance": provenance(
            {"method": method, "tau": tau, "source": source, "profile": prof.name},
            wall_s=wall,
            cpu_s=cpu,
            run_cpu_s_total=float(sum(r["cpu_s"] for r in records)),
        ),
    }
    out_dir.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(result, indent=2))
    return {**result, "reused": False}


def _evaluation_path(method: str, tau: int, profile: str, source: str, results) -> Path:
    name = get_profile(profile).name
    return Path(results) / name / "evaluation" / f"{method}-tau{tau}-{source}.json"


def load_evaluation(
    method: str, tau: int, profile: str, source: str = "best", results: str | Path = "results"
) -> dict:
    """Read an evaluation written by :func:`evaluate` (a clear error when it is missing)."""
    path = _evaluation_path(method, tau, profile, source, results)
    if not path.exists():
        raise ValueError(
            f"no evaluation at {path}: run `nwnbook evaluate --method {method} --tau {tau} "
            f"--profile {profile} --params {source}` (or `nwnbook reproduce`) first"
        )
    return json.loads(path.read_text())


def load_run(evaluation: dict, record: dict, results: str | Path = "results"):
    """The saved trajectories (``y_true``, ``y_pred``, ``y_train_true``, ``y_train_pred``)
    of one record of an evaluation, as a :class:`numpy.lib.npyio.NpzFile`."""
    import numpy as np

    path = _evaluation_path(
        evaluation["method"],
        evaluation["tau"],
        evaluation["profile"],
        evaluation["source"],
        results,
    )
    return np.load(path.parent / "runs" / evaluation["source"] / record["file"])


def median_run(evaluation: dict, metric: str, results: str | Path = "results"):
    """The record with the median ``metric`` (the lower middle for an even count) and its
    saved trajectories (:func:`load_run`): the realisation a figure shows."""
    recs = sorted(evaluation["records"], key=lambda r: r["metrics"][metric])
    rec = recs[(len(recs) - 1) // 2]
    return rec, load_run(evaluation, rec, results)


def table_rows(evaluations: list[dict]) -> list[dict]:
    """One flat row per evaluation: mean and s.d. of each metric, the paper's values."""
    rows = []
    for ev in evaluations:
        key = (ev["method"], ev["tau"])
        s = ev["summary"]
        row: dict = {
            "tau": ev["tau"],
            "method": ev["method"],
            "source": ev["source"],
            "n": s["n"],
            "diverged": s["diverged"],
        }
        for col in SUMMARY_KEYS:
            if col in s:
                row[f"{col}_mean"] = s[col]["mean"]
                row[f"{col}_sd"] = s[col]["sd"]
        kept = s.get("accuracy_100_non_diverged")
        row["accuracy_100_non_diverged_mean"] = kept["mean"] if kept else math.nan
        paper = {**PAPER_TABLE1.get(key, {}), **PAPER_LONG_HORIZON.get(key, {})}
        for col, (mean, sd) in paper.items():
            row[f"paper_{col}_mean"] = mean
            row[f"paper_{col}_sd"] = sd
        row["params"] = json.dumps(ev["params"], sort_keys=True)
        rows.append(row)
    return rows


def _pm(row: dict, col: str, digits: int = 4) -> str:
    if f"{col}_mean" not in row or not math.isfinite(row[f"{col}_mean"]):
        return "–"
    return f"{row[f'{col}_mean']:.{digits}f} ± {row[f'{col}_sd']:.{digits}f}"


_LABEL = {"vn": "VN", "nonvn": "Non-VN"}


def table_markdown(rows: list[dict], which: str = "both") -> str:
    """Table 1 (paper format, with the paper's autonomous accuracy beside ours) and/or the
    long-horizon table, as Markdown; ``which`` is ``"table1"``, ``"long"`` or ``"both"``."""
    if which not in ("table1", "long", "both"):
        raise ValueError(f"which must be 'table1', 'long' or 'both', got {which!r}")
    head = (
        "| τ | method | params | train accuracy | autonomous accuracy | train NRMSE "
        "| autonomous NRMSE | paper autonomous accuracy | diverged |\n"
        "|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = [
        f"| {r['tau']} | {_LABEL[r['method']]} | {r['source']} | {_pm(r, 'train_accuracy')} "
        f"| {_pm(r, 'accuracy_100')} | {_pm(r, 'train_nrmse')} | {_pm(r, 'nrmse_100')} "
        f"| {_pm(r, 'paper_accuracy_100')} | {r['diverged']}/{r['n']} |"
        for r in rows
    ]
    head2 = (
        "| τ | method | params | NRMSE T=500 | paper | JS T=500 | paper | JS of two true "
        "windows | floor accuracy T=100: mean | floor: last value | valid steps "
        "| Lyapunov times |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n"
    )
    lines2 = [
        f"| {r['tau']} | {_LABEL[r['method']]} | {r['source']} | {_pm(r, 'nrmse_500', 3)} "
        f"| {_pm(r, 'paper_nrmse_500', 3)} | {_pm(r, 'js_500', 3)} | {_pm(r, 'paper_js_500', 3)} "
        f"| {_pm(r, 'js_500_calibration', 3)} | {_pm(r, 'floor_mean_accuracy_100', 3)} "
        f"| {_pm(r, 'floor_last_value_accuracy_100', 3)} | {_pm(r, 'valid_steps', 1)} "
        f"| {_pm(r, 'valid_lyapunov_times', 2)} |"
        for r in rows
    ]
    table1 = head + "\n".join(lines) + "\n"
    long = head2 + "\n".join(lines2) + "\n"
    return {"table1": table1, "long": long, "both": table1 + "\n" + long}[which]


def write_tables(evaluations: list[dict], stem: str | Path, meta: dict | None = None) -> Path:
    """Write ``stem.md`` (Markdown with provenance), ``stem.csv`` and ``stem.json``."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    rows = table_rows(evaluations)
    info = provenance(meta or {})
    write_table(rows, stem, provenance=info)
    seeds = sorted({s for ev in evaluations for s in ev["seeds"]})
    text = (
        "# Table 1 recomputed (mean ± s.d. over realisations)\n\n"
        f"Accuracy = 1 − NRMSE over T = 100 closed-loop steps; evaluation seeds {seeds}; "
        "a diverged run scores NRMSE 2 (accuracy −1) and JS √ln2.\n\n"
        + table_markdown(rows)
        + "\n"
        + "Provenance: "
        + json.dumps({k: info[k] for k in ("command", "date", "git_commit", "versions")})
        + "\n"
    )
    if meta:
        text += "\nRun: " + json.dumps(meta) + "\n"
    stem.with_suffix(".md").write_text(text)
    return stem.with_suffix(".md")


def reproduce(
    profile: str = "quick",
    workers: int | None = None,
    storage: str | None = None,
    results: str | Path = "results",
    sources: tuple[str, ...] = ("best", "default"),
    progress: bool = True,
) -> dict:
    """Tune, evaluate and tabulate all four cases into ``<results>/<profile>/``.

    Idempotent: finished studies and evaluations are reused. Writes ``table1.{md,csv,json}``
    and ``reproduce.json`` (per-step wall and CPU time with provenance, and the history
    of every call, so the cost of the run that computed the results is kept when a
    later call only reuses them).

    Parameters
    ----------
    profile : str
        ``smoke``, ``quick`` or ``paper`` (:mod:`nwnbook.profiles`).
    workers : int, optional
        Local processes for tuning and evaluation (default: all CPUs).
    storage : str, optional
        Optuna storage URL shared by the four studies (default the profile's journal).
    sources : tuple of str
        Hyperparameters to evaluate (:data:`SOURCES`); ``best`` comes from the studies.
    """
    import os

    from .tuning import tune

    prof = get_profile(profile)
    for s in sources:
        if s not in SOURCES:
            raise ValueError(f"sources must be among {', '.join(SOURCES)}; got {s!r}")
    n = workers or os.cpu_count() or 1
    wall0, cpu0 = time.perf_counter(), cpu_clock()
    steps: list[dict] = []
    evaluations: list[dict] = []
    for method, tau in CASES:
        if "best" in sources:
            t0, c0 = time.perf_counter(), cpu_clock()
            summary = tune(
                method,
                tau,
                profile=prof.name,
                storage=storage,
                workers=n,
                results=results,
                progress=progress,
            )
            steps.append(
                {
                    "step": f"tune {method} tau {tau}",
                    "wall_s": time.perf_counter() - t0,
                    "cpu_s": cpu_clock() - c0,
                    "trials_run": summary["trials_run_now"],
                    "finished_trials": summary["finished_trials"],
                    "trial_wall_s_total": summary["trial_wall_s_total"],
                    "best_tuning_accuracy": summary["best_value"],
                }
            )
        for source in sources:
            t0, c0 = time.perf_counter(), cpu_clock()
            ev = evaluate(
                method,
                tau,
                prof.name,
                source,
                storage=storage,
                workers=n,
                results=results,
                progress=progress,
            )
            evaluations.append(ev)
            steps.append(
                {
                    "step": f"evaluate {method} tau {tau} {source}",
                    "wall_s": time.perf_counter() - t0,
                    "cpu_s": cpu_clock() - c0,
                    "reused": ev["reused"],
                    "computed_wall_s": ev["provenance"]["wall_s"],
                }
            )
    root = Path(results) / prof.name
    meta = {"profile": prof.name, "workers": n, "sources": list(sources)}
    table = write_tables(evaluations, root / "table1", meta)
    record = {
        "profile": prof.name,
        "table": str(table),
        "steps": steps,
        "provenance": provenance(
            meta, wall_s=time.perf_counter() - wall0, cpu_s=cpu_clock() - cpu0
        ),
    }
    log = root / "reproduce.json"
    history = json.loads(log.read_text()).get("history", []) if log.exists() else []
    log.write_text(json.dumps({**record, "history": [*history, record]}, indent=2))
    return record
