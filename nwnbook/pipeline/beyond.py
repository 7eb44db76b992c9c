"""Studies beyond the paper, through the same results cache as the protocol.

The paper's open questions (network size, readout selection for non-VN, other chaotic
benchmarks), each a set of evaluations on the profile's fresh evaluation realisations
(:func:`nwnbook.pipeline.protocol.run_cached`); a rebuild of the book reads them back.

- :func:`tuned_sizes`: non-VN at each network size of :func:`study_sizes` (the paper's
  wire density, 25 inputs), each size tuned on its own;
- :func:`readout_selection`: non-VN from ``k`` free nodes chosen by each criterion of
  :data:`nwnbook.task.selection.SELECTIONS`, against all free nodes;
- :func:`other_systems`: VN, non-VN and the baselines on other chaotic series
  (:func:`study_systems`) with their defaults (the evaluations ``reproduce --series``
  makes for its ``default`` source), and :func:`tuned_systems`, the same tuned on
  :func:`tuned_study_systems`.

The tuned studies share one budget, :func:`study_profile`: the profile's tuning and
evaluation realisations, :data:`STUDY_TRIALS` finished trials per study, the ``lean``
search space (the ``wide`` ranges at the default training length; ``smoke`` in the smoke
profile), and the ridge ``lambda`` searched exactly inside each trial except for VN
(:func:`study_ridge_search`). Its studies and evaluations live under
``<results>/<profile>-study`` (``-study-n<nodes>`` for a network size).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import NwnbookError
from ..task import Case, metric_key
from ..task.flows import HyperRossler, Lorenz63, Rossler
from ..task.mackey_glass import MackeyGlass
from ..task.selection import SELECTIONS
from ..task.series import SeriesSource
from .layout import ResultsLayout
from .profiles import Profile
from .protocol import METHOD_COST, evaluation_plan, run_cached, run_jobs
from .provenance import provenance
from .records import Evaluation
from .runs import EVALUATION_SEEDS
from .sweeps import sweep_plans
from .tables import write_table
from .tuning import StudyRequest

__all__ = [
    "NONVN_18",
    "STUDIES",
    "STUDY_TRIALS",
    "SYSTEM_METHODS",
    "Tuned",
    "other_systems",
    "readout_selection",
    "run_study",
    "study_profile",
    "study_ridge_search",
    "study_rows",
    "study_sizes",
    "study_systems",
    "tuned_sizes",
    "tuned_study_systems",
    "tuned_systems",
]

SYSTEM_METHODS = ("vn", "nonvn", "esn", "nvar")
"""The methods of :func:`other_systems` and :func:`tuned_systems`."""

NONVN_18 = Case("nonvn", 18)
"""The case the size and readout studies use (the paper's non-VN at tau = 18)."""

STUDY_TRIALS = {"smoke": 3, "quick": 4, "paper": 12}
"""Finished trials per study of :func:`study_profile`, by built-in profile."""


def study_sizes(profile: Profile) -> dict[str, tuple]:
    """The network sizes and readout-subset sizes (None: all free nodes) of a profile."""
    if profile.base_name == "smoke":
        return {"nodes": (30, 40, 60), "readout": (5, 10, None)}
    nodes = (250, 500, 1000, 2000) + ((5000,) if profile.base_name == "paper" else ())
    return {"nodes": nodes, "readout": (25, 50, 100, 200, None)}


def study_profile(profile: Profile, n_nodes: int | None = None) -> Profile:
    """The budget of the tuned studies (module docstring), at ``n_nodes`` if given.

    Examples
    --------
    >>> from nwnbook.pipeline.profiles import get_profile
    >>> p = study_profile(get_profile("quick"), 2000)
    >>> p.name, p.trials, p.space, p.n_nodes, p.n_eval_seeds
    ('quick-study-n2000', 4, 'lean', 2000, 3)
    """
    space = "smoke" if profile.base_name == "smoke" else "lean"
    name = f"{profile.name}-study" + ("" if n_nodes is None else f"-n{n_nodes}")
    return replace(
        profile,
        name=name,
        trials=STUDY_TRIALS.get(profile.base_name, profile.trials),
        space=space,
        n_nodes=n_nodes or profile.n_nodes,
    )


def study_ridge_search(method: str) -> str:
    """``tpe`` for VN (each ``lambda`` of a grid would cost a closed loop of
    ``n_virtual`` sub-steps per input), ``grid`` for every other method."""
    return "tpe" if method == "vn" else "grid"


@dataclass(frozen=True)
class Tuned:
    """A tuned evaluation: the ``evaluation`` of the study's best trial and the study's
    summary (:func:`nwnbook.pipeline.tuning.tune`: trials, best value and parameters,
    ``trial_wall_s_total``)."""

    evaluation: Evaluation
    study: dict


def _tuned(cases: dict, results, workers, progress, dask=None, seed=0) -> dict:
    """Tune every ``{key: (case, study profile)}`` and evaluate every best trial, all at
    once through one executor (:func:`nwnbook.pipeline.protocol.run_jobs`)."""
    requests = {
        key: StudyRequest.of(
            case, prof, ridge_search=study_ridge_search(case.method), seed=seed, results=results
        )
        for key, (case, prof) in cases.items()
    }
    order = sorted(requests, key=lambda k: METHOD_COST.get(requests[k].case.method, 2))
    jobs = run_jobs([requests[k] for k in order], [], workers, dask, progress, "studies")
    best = [evaluations[0] for evaluations in jobs.tuned]
    found = dict(zip(order, zip(best, jobs.studies, strict=True), strict=True))
    return {key: Tuned(*found[key]) for key in cases}


def tuned_sizes(
    profile: Profile,
    results: str | Path,
    case: Case = NONVN_18,
    workers: int | None = None,
    progress: bool = False,
    dask: str | None = None,
    seed: int = 0,
) -> dict[int, Tuned]:
    """``case`` tuned and evaluated on its own at each network size of
    :func:`study_sizes` (:func:`study_profile` at that size); ``{nodes: Tuned}``."""
    sizes = study_sizes(profile)["nodes"]
    cases = {n: (case, study_profile(profile, n)) for n in sizes}
    return _tuned(cases, results, workers, progress, dask, seed)


def readout_selection(
    profile: Profile,
    layout: ResultsLayout,
    case: Case = NONVN_18,
    workers: int | None = None,
    progress: bool = False,
    dask: str | None = None,
) -> dict[tuple[str, int | None], Evaluation]:
    """``case`` (defaults) read from ``k`` free nodes chosen by every criterion of
    :data:`~nwnbook.task.selection.SELECTIONS`, for each subset size ``k`` of
    :func:`study_sizes`, all in one pool of workers.

    Returns
    -------
    dict
        ``{(criterion, k): Evaluation}``; ``("random", None)`` is every free node (the
        paper's non-VN). The random subsets keep their names of the earlier study
        (``beyond-<case>-nonvn_nodes-<k>``), the others are ``beyond-<criterion>-...``.
    """
    seeds = EVALUATION_SEEDS[: profile.n_eval_seeds]
    sizes = study_sizes(profile)["readout"]
    plans = {}
    for criterion in SELECTIONS:
        random = criterion == "random"
        values = sizes if random else [k for k in sizes if k is not None]
        prefix = "beyond" if random else f"beyond-{criterion}"
        # (a subset size in ``base`` too: the criterion needs one in every configuration)
        base = None if random else {"nonvn_select": criterion, "nonvn_nodes": values[0]}
        chosen = sweep_plans(profile, case, "nonvn_nodes", values, seeds, prefix, base=base)
        plans.update({(criterion, k): plan for k, plan in chosen.items()})
    evaluations = run_cached(list(plans.values()), layout, workers, progress, dask=dask)
    return dict(zip(plans, evaluations, strict=True))


def study_systems(profile: Profile) -> tuple[SeriesSource, ...]:
    """The series of :func:`other_systems`: Mackey–Glass at tau = 17 and 30 (the latter
    with a higher-dimensional attractor, though a smaller largest exponent per step), and
    the three flows of :mod:`nwnbook.task.flows` at their default steps (coordinate x);
    two of them in the smoke profile."""
    if profile.base_name == "smoke":
        return (MackeyGlass(tau=17), Rossler())
    return (MackeyGlass(tau=17), MackeyGlass(tau=30), Lorenz63(), Rossler(), HyperRossler())


def other_systems(
    profile: Profile,
    layout: ResultsLayout,
    methods: tuple[str, ...] = SYSTEM_METHODS,
    workers: int | None = None,
    progress: bool = False,
    dask: str | None = None,
) -> dict[tuple[str, str], Evaluation]:
    """Evaluations of every method's defaults on every series of :func:`study_systems`.

    Returns
    -------
    dict
        ``{(series slug, method): Evaluation}``, series in study order. An NVAR is left
        out with the fixed window draw (all its realisations would be one run).
    """
    plans = [
        evaluation_plan(Case(m, series), profile, "default", results=layout.root)
        for series in study_systems(profile)
        for m in methods
        if profile.window_draw == "seeded" or "nvar" not in m
    ]
    evaluations = run_cached(plans, layout, workers, progress, dask=dask)
    return {
        (p.case.series.slug, p.case.method): ev for p, ev in zip(plans, evaluations, strict=True)
    }


def tuned_study_systems(profile: Profile) -> tuple[SeriesSource, ...]:
    """The series of :func:`tuned_systems`: every series of :func:`study_systems` in the
    paper profile; Mackey–Glass at tau = 30 and the Lorenz flow in the quick profile
    (VN's study of a series took 4-8 minutes of trial time there); the smoke profile's two."""
    if profile.base_name in ("smoke", "paper"):
        return study_systems(profile)
    return (MackeyGlass(tau=30), Lorenz63())


def tuned_systems(
    profile: Profile,
    results: str | Path,
    methods: tuple[str, ...] = SYSTEM_METHODS,
    workers: int | None = None,
    progress: bool = False,
    dask: str | None = None,
    seed: int = 0,
) -> dict[tuple[str, str], Tuned]:
    """Every method tuned (:func:`study_profile`) and evaluated on every series of
    :func:`tuned_study_systems`; ``{(series slug, method): Tuned}``, series in order (an
    NVAR is left out with the fixed window draw, as in :func:`other_systems`)."""
    prof = study_profile(profile)
    cases = {
        (series.slug, m): (Case(m, series), prof)
        for series in tuned_study_systems(profile)
        for m in methods
        if profile.window_draw == "seeded" or "nvar" not in m
    }
    return _tuned(cases, results, workers, progress, dask, seed)


STUDIES = {
    "sizes": ("nodes",),
    "readout": ("criterion", "readout_nodes"),
    "systems": ("series", "method"),
}
"""The studies of :func:`run_study` (``nwnbook beyond``) and the key fields of their rows."""


def run_study(
    name: str,
    profile: Profile,
    results: str | Path,
    workers: int | None = None,
    progress: bool = False,
    dask: str | None = None,
    seed: int = 0,
) -> tuple[dict, Path]:
    """Run (or read back) study ``name`` of :data:`STUDIES` and write its rows
    (:func:`study_rows`) as ``<results>/<profile>/beyond-<name>.{csv,json}`` with
    provenance; the study's results and the path of the JSON file. ``dask`` runs it on
    a Dask cluster; ``seed`` seeds the tuned studies."""
    if name not in STUDIES:
        raise NwnbookError(f"study must be one of {', '.join(STUDIES)}; got {name!r}")
    layout = ResultsLayout(results, profile.name)
    run = {"workers": workers, "progress": progress, "dask": dask}
    if name == "sizes":
        found = tuned_sizes(profile, results, **run, seed=seed)
    elif name == "readout":
        found = readout_selection(profile, layout, **run)
    else:
        found = tuned_systems(profile, results, **run, seed=seed)
    rows = study_rows(found, STUDIES[name])
    meta = {"study": name, "profile": profile.name, "budget": _budget(profile, name)}
    if name != "readout":
        meta["seed"] = seed
    stem = layout.base / f"beyond-{name}"
    write_table(rows, stem, provenance=provenance(meta))
    return found, stem.with_name(stem.name + ".json")


def _budget(profile: Profile, name: str) -> dict:
    """What a study's numbers rest on (tuned studies: :func:`study_profile`)."""
    windows = 1 if name == "readout" else profile.n_windows  # a sweep: one window each
    out = {"evaluation_realisations": profile.n_eval_seeds, "windows": windows}
    if name != "readout":
        p = study_profile(profile)
        out.update(trials=p.trials, tuning_realisations=p.n_tuning_seeds, space=p.space)
    return out


def study_rows(results: Mapping, keys: tuple[str, ...]) -> list[dict]:
    """One flat row per result of a study: its key fields (``keys``), the evaluation's
    runs, divergences, features, accuracy at the score window, NRMSE at the long
    window, valid steps and Lyapunov times (mean and s.d.), wall time per run (s) and
    hyperparameters (JSON); for a :class:`Tuned` result also the study's finished
    trials, best tuning accuracy and ``tuning_s``, the wall time of its trials summed
    (s; each trial runs on one core)."""
    out = []
    for key, value in results.items():
        tuned = isinstance(value, Tuned)
        ev = value.evaluation if tuned else value
        cfg, summary = ev.records[0].config, ev.summary
        row = dict(zip(keys, key if isinstance(key, tuple) else (key,), strict=True))
        row.update(runs=summary.n, diverged=summary.diverged, features=cfg.n_features)
        metrics = {
            "accuracy": metric_key("accuracy", cfg.score_window),
            "nrmse": metric_key("nrmse", cfg.long_window),
            "valid_steps": "valid_steps",
            "valid_lyapunov_times": "valid_lyapunov_times",
        }
        for label, metric in metrics.items():
            row[f"{label}_mean"], row[f"{label}_sd"] = summary[metric].mean, summary[metric].sd
        row["wall_s_per_run"] = float(np.mean([r.wall_s for r in ev.records]))
        row["params"] = json.dumps(ev.params, sort_keys=True)
        if tuned:
            row.update(
                trials=value.study["finished_trials"],
                best_tuning_accuracy=value.study["best_value"],
                tuning_s=value.study["trial_wall_s_total"],
            )
        out.append(row)
    return out
