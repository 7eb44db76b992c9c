"""The paper's evaluation protocol: tune, evaluate on fresh realisations, tabulate.

One case (method and series) goes through

1. :func:`nwnbook.pipeline.tuning.tune` on the profile's tuning realisations (seeds 0-99),
2. :func:`evaluate`: the chosen hyperparameters on ``profile.n_eval_seeds`` fresh
   realisations (seeds 1000 and up: new network, electrodes and input weights), with
   the long horizon (T = 500) in the same runs,
3. :mod:`nwnbook.pipeline.tables`: Table 1 in the paper's format and the long-horizon
   metrics beside the paper's values.

:func:`reproduce` does the paper's four cases and the software baselines
(:data:`~nwnbook.task.paper.BASELINE_CASES`: ESN and NVAR, tuned with the same budget)
into ``<results>/<profile>/``
(:class:`~nwnbook.pipeline.layout.ResultsLayout`). Every step is idempotent: a study
holding its trials is not rerun, and an evaluation whose file holds the same run
configurations is read back instead of recomputed (:func:`run_cached`).

Hyperparameter sources (:data:`SOURCES`): ``best`` (the study's best trial after
re-scoring), ``best-tuning`` (the best tuning score alone), ``default``
(:data:`nwnbook.task.paper.DEFAULTS`, chosen by hand on exploration seeds) and
``paper`` (:data:`nwnbook.task.paper.PAPER_PRESETS`, section 2.5).
"""

from __future__ import annotations

import json
import shutil
import time
from collections.abc import Generator, Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import NwnbookError
from ..files import with_extension
from ..task import BASELINE_CASES, CASES, Case, ExperimentConfig
from ..task.experiment import BASELINES
from ..task.series import SOURCES as SOURCES_BY_KIND
from ..task.series import SeriesSource
from .coordinator import Driven, Stage, drive
from .executors import Executor, make_executor
from .layout import ResultsLayout, evaluation_name
from .profiles import Profile, get_profile
from .provenance import cpu_clock, provenance
from .records import Evaluation, RunRecord, Summary
from .runs import EVALUATION_SEEDS, run_task, save_run
from .tables import write_tables
from .tuning import StudyRequest, coordinate, study_driver

__all__ = [
    "SOURCES",
    "EvaluationPlan",
    "evaluate",
    "evaluation_plan",
    "load_evaluation",
    "reproduce",
    "resolve_params",
    "run_cached",
]

SOURCES = ("best", "best-tuning", "default", "paper")
"""Where evaluated hyperparameters come from: the study's best trial (chosen after
re-scoring), the trial with the best tuning score alone (the choice without
re-scoring), the defaults, the paper."""
TUNED_SOURCES = ("best", "best-tuning")
"""The sources that need a study."""


def resolve_params(
    case: Case,
    profile: str | Profile,
    source: str = "best",
    storage: str | None = None,
    study: str | None = None,
    space: str | None = None,
    results: str | Path = "results",
    ridge_search: str | None = None,
) -> tuple[dict, str, dict]:
    """The hyperparameters to evaluate, the preset they override, and where they came from.

    Returns
    -------
    params : dict
        Overrides of the base preset (empty for ``default`` and ``paper``).
    base : str
        ``"default"`` or ``"paper"`` (:func:`nwnbook.task.paper.preset`).
    origin : dict
        ``source`` and, for a tuned source, the study, storage, trial count, the trial
        and its scores.
    """
    if source in ("default", "paper"):
        return {}, source, {"source": source}
    if source not in TUNED_SOURCES:
        raise NwnbookError(f"source must be one of {', '.join(SOURCES)}; got {source!r}")
    import optuna

    from .storage import make_storage
    from .tuning import chosen_trial, study_name, top_trial, trial_params

    prof = get_profile(profile)
    layout = ResultsLayout(results, prof.name)
    ridge_search = ridge_search or prof.ridge_search
    name = study or study_name(case, space or prof.space, prof, ridge_search)
    storage = storage or str(layout.journal)
    try:
        st = optuna.load_study(study_name=name, storage=make_storage(storage, layout))
    except KeyError:
        raise NwnbookError(
            f"no study {name!r} in {storage}: run `nwnbook tune {_cli_case(case)} "
            f"--profile {prof.name}` first, or evaluate --params default"
        ) from None
    best, selection = chosen_trial(st)
    if source == "best-tuning":
        best = top_trial(st)
    params = trial_params(best)
    origin = {
        "source": source,
        "ridge_search": ridge_search,
        "study": name,
        "storage": storage,
        "finished_trials": selection["finished_trials"],
        "best_trial": best.number,
        "best_tuning_accuracy": best.value,
        "best_accuracy_all_tuning_realisations": selection["value"],
        "rescored": selection["rescored"],
    }
    return params, "default", origin


@dataclass(frozen=True)
class EvaluationPlan:
    """What an evaluation will run, before it runs: its ``name``, ``case``, run
    ``configs``, and what its record says about them (``source``, ``origin``, the
    ``params`` that override the ``base`` preset)."""

    name: str
    case: Case
    configs: tuple[ExperimentConfig, ...]
    source: str
    origin: dict | None = None
    params: dict | None = None
    base: str = "default"

    def __post_init__(self) -> None:
        object.__setattr__(self, "configs", tuple(self.configs))


def _reusable(plan: EvaluationPlan, layout: ResultsLayout) -> Evaluation | None:
    path = layout.evaluation(plan.name)
    if not path.exists():
        return None
    try:
        cached = Evaluation.load(path)  # another format, damaged or edited: recompute
    except NwnbookError:
        return None
    if cached.configs != list(plan.configs) or cached.damaged_runs(layout):
        return None
    return cached


def _saved_runs(layout: ResultsLayout) -> dict[ExperimentConfig, tuple[RunRecord, Path]]:
    """Every intact saved run of the profile's evaluations, by configuration."""
    out: dict[ExperimentConfig, tuple[RunRecord, Path]] = {}
    for path in sorted(layout.evaluations.glob("*.json")):
        try:
            ev = Evaluation.load(path)
        except NwnbookError:  # damaged, or not an evaluation at all
            continue
        if ev.damaged_runs(layout):
            continue
        for r in ev.records:
            if r.file is not None:
                out.setdefault(r.config, (r, layout.runs(ev.name) / r.file))
    return out


def _stage_copy(source: Path, folder: Path) -> list[tuple[Path, Path]]:
    """Copy a run file next to its destination in ``folder`` under a temporary name;
    ``[(temporary, destination)]`` (nothing when it is already there)."""
    if source.parent == folder:  # a run of the evaluation being redone stays where it is
        return []
    folder.mkdir(parents=True, exist_ok=True)
    dest = folder / source.name
    incoming = dest.with_name(dest.name + ".incoming")
    shutil.copyfile(source, incoming)
    return [(incoming, dest)]


def _copy_run(saved: tuple[RunRecord, Path], folder: Path) -> RunRecord:
    record, path = saved
    for incoming, dest in _stage_copy(path, folder):
        incoming.replace(dest)
    return record


def evaluation_driver(
    plans: Sequence[EvaluationPlan], layout: ResultsLayout, force: bool = False
) -> Generator[Stage, list, list[Evaluation]]:
    """Run each plan and save it as evaluation ``plan.name``, or read it back; one
    :class:`Evaluation` per plan, in order (a driver of
    :func:`nwnbook.pipeline.coordinator.drive`; :func:`run_cached` runs it alone).

    An existing file is reused when it has this
    :data:`~nwnbook.pipeline.records.EVALUATION_FORMAT`, still matches its digest,
    holds exactly the plan's run configurations and every run file it names is present
    and unchanged (unless ``force``); anything else is recomputed. The runs of all the
    plans still to do are one stage (no worker idles at the end of one evaluation
    while the next waits); each run's file is saved by this process as soon as the run
    is done, and each evaluation as soon as its last run is. Trajectories are saved
    under ``layout.runs(name)``, one folder per evaluation, so that no two evaluations
    share a run file. Plans of the same name must hold the same runs (a sweep's shared
    defaults); they are run once. A run that another evaluation of the profile already
    holds, with the same configuration and an intact file, is copied rather than run
    again (``runs_reused`` counts them): a second window per realisation adds only the
    new windows' runs.

    An evaluation's ``wall_s`` is the wall time from the start of the driver to its own
    save, ``cpu_s`` the CPU time of the runs it computed itself (``runs_reused`` were
    copied or computed for another plan of the call), and ``pooled_with`` names the
    evaluations that shared the stage.
    """
    unique: dict[str, EvaluationPlan] = {}
    for plan in plans:
        seen = unique.setdefault(plan.name, plan)
        if seen.configs != plan.configs:
            raise NwnbookError(
                f"two evaluations named {plan.name!r} hold different runs; name them apart"
            )
    done = {} if force else {n: _reusable(p, layout) for n, p in unique.items()}
    todo = [p for n, p in unique.items() if done.get(n) is None]
    known = {} if force or not todo else _saved_runs(layout)
    # Every source is read before any destination is written (run files are named by
    # method, series, seed and window only, so one copy could replace another's source),
    # and before any new run starts.
    copied, staged = {}, []
    for p in todo:
        for c in p.configs:
            if c in known:
                record, source = known[c]
                staged += _stage_copy(source, layout.runs(p.name))
                copied[(p.name, c)] = record
    for incoming, dest in staged:
        incoming.replace(dest)
    first: dict[ExperimentConfig, str] = {}  # each new configuration runs once
    for p in todo:
        for c in p.configs:
            if c not in known:
                first.setdefault(c, p.name)
    configs = list(first)
    fresh: dict[ExperimentConfig, RunRecord] = {}
    names = [p.name for p in todo]
    waiting = list(todo)
    t0 = time.perf_counter()

    def save_ready() -> None:
        for plan in list(waiting):
            if not all((plan.name, c) in copied or c in fresh for c in plan.configs):
                continue
            records = []
            for c in plan.configs:
                if (plan.name, c) in copied:
                    records.append(copied[(plan.name, c)])
                elif first[c] != plan.name:  # the same run asked for twice: copy the file
                    src = layout.runs(first[c]) / fresh[c].file
                    records.append(_copy_run((fresh[c], src), layout.runs(plan.name)))
                else:
                    records.append(fresh[c])
            computed = [
                r for c, r in zip(plan.configs, records, strict=True) if first.get(c) == plan.name
            ]
            done[plan.name] = _save(
                plan,
                records,
                layout,
                wall_s=time.perf_counter() - t0,
                cpu_s=float(sum(r.cpu_s for r in computed)),
                pooled_with=[n for n in names if n != plan.name],
                runs_reused=len(records) - len(computed),
            )
            waiting.remove(plan)

    def on_result(i: int, value, seconds: float) -> None:
        result, cpu = value
        c = configs[i]
        fresh[c] = save_run(result, cpu, layout.runs(first[c]))
        save_ready()

    save_ready()  # the plans whose runs were all copied
    if configs:
        yield Stage([run_task(c) for c in configs], on_result=on_result)
    return [done[p.name] for p in plans]


def run_cached(
    plans: Sequence[EvaluationPlan],
    layout: ResultsLayout,
    workers: int | None = None,
    progress: bool = True,
    force: bool = False,
    executor: Executor | None = None,
    dask: str | None = None,
) -> list[Evaluation]:
    """:func:`evaluation_driver` alone on ``executor`` (default: ``workers`` local
    processes, at most the runs to do and the CPUs, or the Dask cluster ``dask``)."""
    if executor is None:
        n = sum(len(p.configs) for p in plans)
        with make_executor(workers, dask, tasks=max(n, 1)) as ex:
            return run_cached(plans, layout, progress=progress, force=force, executor=ex)
    driver = evaluation_driver(plans, layout, force)
    return drive({"evaluations": driver}, executor, progress, desc="runs").values["evaluations"]


def _save(plan: EvaluationPlan, records: list, layout: ResultsLayout, **cost) -> Evaluation:
    ev = Evaluation(
        name=plan.name,
        case=plan.case,
        source=plan.source,
        origin=plan.origin or {"source": plan.source},
        params=plan.params or {},
        base_preset=plan.base,
        profile=layout.profile,
        seeds=list(dict.fromkeys(c.network_seed for c in plan.configs)),
        records=records,
        summary=Summary.of(records),
        provenance=provenance(
            {"evaluation": plan.name, "source": plan.source, "profile": layout.profile},
            **cost,
        ),
        reused=False,
    )
    ev.save(layout.evaluation(plan.name))
    return ev


def evaluation_plan(
    case: Case,
    profile: str | Profile = "quick",
    source: str = "best",
    storage: str | None = None,
    study: str | None = None,
    space: str | None = None,
    results: str | Path = "results",
    ridge_search: str | None = None,
) -> EvaluationPlan:
    """The runs of one case's evaluation: the hyperparameters from ``source``
    (:func:`resolve_params`) on the profile's fresh evaluation realisations (T = 500
    runs), each on ``n_windows`` seeded windows of the series (the profile's
    ``window_draw``), named ``<case>-<source>`` (``-w<n>`` with ``n_windows`` = n > 1)."""
    prof = get_profile(profile)
    params, base, origin = resolve_params(
        case, profile, source, storage, study, space, results, ridge_search
    )
    seeds = EVALUATION_SEEDS[: prof.n_eval_seeds]
    configs = prof.realisations(case, seeds, params, 500, base, n_windows=prof.n_windows)
    return EvaluationPlan(
        evaluation_name(case, source, prof.n_windows),
        case,
        tuple(configs),
        source,
        origin=origin,
        params=params,
        base=base,
    )


def evaluate(
    case: Case,
    profile: str | Profile = "quick",
    source: str = "best",
    storage: str | None = None,
    study: str | None = None,
    space: str | None = None,
    workers: int | None = None,
    results: str | Path = "results",
    progress: bool = True,
    force: bool = False,
    ridge_search: str | None = None,
    dask: str | None = None,
) -> Evaluation:
    """Run (or read back) the evaluation of :func:`evaluation_plan`.

    Writes ``evaluation/<name>.json`` under the profile's results and each run's
    trajectories under ``runs/<name>/`` (:class:`ResultsLayout`); a file with the same
    run configurations is read back unless ``force``. The runs go to ``workers`` local
    processes, or to a Dask cluster (``dask``: an address or ``"local"``).
    """
    plan = evaluation_plan(case, profile, source, storage, study, space, results, ridge_search)
    layout = ResultsLayout(results, get_profile(profile).name)
    return run_cached([plan], layout, workers, progress, force, dask=dask)[0]


def tuned_driver(
    req: StudyRequest, storage, sources: Sequence[str] = ("best",)
) -> Generator[Stage, list, tuple[dict, list[Evaluation]]]:
    """A study (:func:`nwnbook.pipeline.tuning.study_driver`), then the evaluations of
    its trials named by ``sources`` (:data:`TUNED_SOURCES`); the study's summary and the
    evaluations, in the order of ``sources``."""
    summary = yield from study_driver(req, storage)
    plans = [
        evaluation_plan(
            req.case,
            req.profile,
            src,
            req.storage,
            req.name,
            req.space,
            req.results,
            req.ridge_search,
        )
        for src in sources
    ]
    evaluations = yield from evaluation_driver(plans, req.layout)
    return summary, evaluations


@dataclass(frozen=True)
class Jobs:
    """What :func:`run_jobs` did: each study's summary and the evaluations of its trials
    (in the order of the requests), each group's evaluations, the
    :class:`~nwnbook.pipeline.coordinator.Driven` record (wall time, occupancy) and what
    ran the tasks (:meth:`~nwnbook.pipeline.executors.Executor.describe`)."""

    studies: list[dict]
    tuned: list[list[Evaluation]]
    groups: list[list[Evaluation]]
    driven: Driven
    executor: dict


def run_jobs(
    requests: Sequence[StudyRequest],
    groups: Sequence[tuple[ResultsLayout, Sequence[EvaluationPlan]]],
    workers: int | None = None,
    dask: str | None = None,
    progress: bool = False,
    desc: str = "tasks",
    sources: Sequence[Sequence[str]] | None = None,
) -> Jobs:
    """Studies, each followed by the evaluations of its trials named by its
    ``sources`` (default ``best`` only), and groups of evaluations that need no study,
    all at once on one executor (``workers`` local processes, or the Dask cluster
    ``dask``), started once every study's lock is held.

    The studies' chains go first (their stages wait on each other), the evaluation
    groups fill the workers in between (:func:`nwnbook.pipeline.coordinator.drive`).
    """
    sources = sources or [("best",)] * len(requests)
    with coordinate(requests) as storages, make_executor(workers, dask) as executor:
        drivers: dict = {
            ("study", k): tuned_driver(req, st, src)
            for k, (req, st, src) in enumerate(zip(requests, storages, sources, strict=True))
        }
        for k, (layout, plans) in enumerate(groups):
            drivers[("group", k)] = evaluation_driver(plans, layout)
        driven = drive(drivers, executor, progress=progress, desc=desc)
    tuned = [driven.values[("study", k)] for k in range(len(requests))]
    return Jobs(
        studies=[t[0] for t in tuned],
        tuned=[t[1] for t in tuned],
        groups=[driven.values[("group", k)] for k in range(len(groups))],
        driven=driven,
        executor=executor.describe(),
    )


def load_evaluation(
    case: Case, profile: str | Profile, source: str = "best", results: str | Path = "results"
) -> Evaluation:
    """Read an evaluation written by :func:`evaluate` (a clear error when it is missing)."""
    prof = get_profile(profile)
    path = ResultsLayout(results, prof.name).evaluation(
        evaluation_name(case, source, prof.n_windows)
    )
    if not path.exists():
        again = "reproduce" if case.tau is not None else f"reproduce {_cli_series(case)}"
        raise NwnbookError(
            f"no evaluation at {path}: run `nwnbook evaluate {_cli_case(case)} "
            f"--profile {profile} --params {source}` (or `nwnbook {again.strip()}`) first"
        )
    return Evaluation.load(path)


METHOD_COST = {"vn": 0, "nonvn": 1}
"""The order in which a run of many studies serves them (the longest chains first:
VN, then non-VN, then the software baselines)."""


def reproduce(
    profile: str | Profile = "quick",
    workers: int | None = None,
    storage: str | None = None,
    results: str | Path = "results",
    sources: tuple[str, ...] = ("best", "default"),
    progress: bool = True,
    ridge_search: str | None = None,
    series: SeriesSource | int | None = None,
    seed: int = 0,
    dask: str | None = None,
) -> dict:
    """Tune, evaluate and tabulate the paper's four cases and the baselines into
    ``<results>/<profile>/``; or, with ``series``, every method on that series.

    Every study, the evaluation of its best trial and the evaluations of the other
    sources run at once through one executor (:func:`run_jobs`), so the workers stay
    busy; the numbers do not depend on the executor or the worker count. Idempotent:
    finished studies and evaluations are reused. Writes ``table1.{md,csv,json}`` (the
    Markdown a pure function of the results; provenance in the JSON) and
    ``reproduce.json`` (per-study and per-evaluation costs, the wall time and how full
    the workers were, with provenance, and the history of every call, so the cost of
    the run that computed the results is kept when a later call only reuses them).

    Parameters
    ----------
    profile : str or Profile
        ``smoke``, ``quick`` or ``paper`` (:mod:`nwnbook.pipeline.profiles`), or a
        :class:`~nwnbook.pipeline.profiles.Profile` of one's own under a name of its own
        (e.g. ``get_profile("quick").literal()``, the paper's protocol read literally,
        which lives in ``<results>/quick-literal/``). With ``n_windows`` > 1 the table is
        ``table1-w<n>``.
    workers : int, optional
        Local processes for tuning and evaluation (default: all CPUs).
    storage : str, optional
        Optuna storage (database URL or journal file) of the studies (default the
        profile's journal).
    sources : tuple of str
        Hyperparameters to evaluate (:data:`SOURCES`); the tuned ones come from the
        studies.
    ridge_search : {"tpe", "grid"}, optional
        How the studies search the ridge (:data:`nwnbook.pipeline.spaces.RIDGE_SEARCHES`);
        default the profile's.
    series : SeriesSource or int, optional
        Another series (:mod:`nwnbook.task.series`; an integer is a Mackey–Glass delay):
        VN, non-VN and the baselines on it, tabulated in ``table-<series slug>``
        (``paper`` hyperparameters exist for the paper's cases only).
    seed : int
        The studies' seed (:func:`nwnbook.pipeline.tuning.tune`).
    dask : str, optional
        Run on a Dask cluster: a scheduler address or ``"local"``.
    """
    prof = get_profile(profile)
    layout = ResultsLayout(results, prof.name)
    for s in sources:
        if s not in SOURCES:
            raise NwnbookError(f"sources must be among {', '.join(SOURCES)}; got {s!r}")
    log = layout.reproduce_log
    if series is not None:  # its own log: the paper's compute record stays the paper's
        log = with_extension(layout.base / f"reproduce-{Case('vn', series).series.slug}", ".json")
    history = _history(log)  # a damaged log is refused before any work
    wall0, cpu0 = time.perf_counter(), cpu_clock()
    if series is None:
        cases = CASES + BASELINE_CASES
    else:
        cases = tuple(Case(m, series) for m in ("vn", "nonvn", *BASELINES))
    # An NVAR has no random part: on one fixed window all its realisations are one run.
    cases = tuple(c for c in cases if prof.window_draw == "seeded" or "nvar" not in c.method)
    own = {c: [s for s in sources if s != "paper" or c in CASES] for c in cases}
    if any(not v for v in own.values()):
        raise NwnbookError(
            "--params paper exists for the paper's four cases only; "
            f"{cases[0].series.label} has best and default"
        )
    tuned = sorted(
        (c for c in cases if set(own[c]) & set(TUNED_SOURCES)),
        key=lambda c: METHOD_COST.get(c.method, 2),
    )
    requests = [
        StudyRequest.of(
            c, prof, ridge_search=ridge_search, seed=seed, storage=storage, results=results
        )
        for c in tuned
    ]
    fixed = [
        evaluation_plan(c, prof, src, storage, results=results, ridge_search=ridge_search)
        for c in cases
        for src in own[c]
        if src not in TUNED_SOURCES
    ]
    asked = [[src for src in own[c] if src in TUNED_SOURCES] for c in tuned]
    jobs = run_jobs(requests, [(layout, fixed)], workers, dask, progress, "reproduce", asked)
    executor = jobs.executor
    found = {
        (r.case, src): ev
        for r, srcs, evs in zip(requests, asked, jobs.tuned, strict=True)
        for src, ev in zip(srcs, evs, strict=True)
    }
    found.update({(p.case, p.source): ev for p, ev in zip(fixed, jobs.groups[0], strict=True)})
    studies = {r.case: st for r, st in zip(requests, jobs.studies, strict=True)}
    evaluations: list[Evaluation] = []
    steps: list[dict] = []
    for case in cases:
        if case in studies:
            st = studies[case]
            steps.append(
                {
                    "step": f"tune {case.slug}",
                    "trials_run": st["trials_run_now"],
                    "finished_trials": st["finished_trials"],
                    "trial_wall_s_total": st["trial_wall_s_total"],
                    "best_trial": st["best_trial"],
                    "best_tuning_accuracy": st["best_tuning_value"],
                    "best_accuracy_all_tuning_realisations": st["best_value"],
                    "selection_bias": st["selection_bias"],
                }
            )
        mine = [found[(case, src)] for src in own[case]]
        evaluations += mine
        steps.append(
            {
                "step": f"evaluate {case.slug} {' + '.join(own[case])}",
                "reused": all(ev.reused for ev in mine),
                "computed_cpu_s": sum(ev.provenance["cpu_s"] for ev in mine if not ev.reused),
            }
        )
    meta = {
        "profile": prof.name,
        "protocol": {
            "window_draw": prof.window_draw,
            "n_windows": prof.n_windows,
            "tuning_horizon": prof.tuning_horizon,
        },
        "sources": list(sources),
        "ridge_search": ridge_search or prof.ridge_search,
        "seed": seed,
        "tuning": {
            "trials": prof.trials,
            "batch": prof.tuning_batch,
            "rescore_top": prof.rescore_top,
            "rescore_seeds": list(prof.rescore_seeds),
        },
        "series": None if series is None else cases[0].series.to_dict(),
    }
    stem = layout.table1 if series is None else layout.series_table(cases[0].series)
    if prof.n_windows > 1:  # never overwrites the one-window table
        stem = stem.with_name(f"{stem.name}-w{prof.n_windows}")
    table = write_tables(evaluations, stem, meta, **executor)
    record = {
        "profile": prof.name,
        "table": table.name,
        "steps": steps,
        "provenance": provenance(
            meta,
            wall_s=time.perf_counter() - wall0,
            cpu_s=cpu_clock() - cpu0,
            **executor,
            task_s=jobs.driven.task_s,
            tasks=jobs.driven.tasks,
            occupancy=jobs.driven.occupancy,
        ),
    }
    tmp = log.with_name(log.name + ".tmp")
    tmp.write_text(json.dumps({**record, "history": [*history, record]}, indent=2))
    tmp.replace(log)
    return record


def _cli_series(case: Case) -> str:
    """The command-line options that name ``case``'s series (empty for Mackey–Glass 18)."""
    if case.tau is not None:
        return f"--tau {case.tau}"
    kind = case.series.kind
    if case.series == SOURCES_BY_KIND[kind]():
        return f"--series {kind}"
    return f"--series {kind} (with non-default parameters: use the Python API)"


def _cli_case(case: Case) -> str:
    """``--method ... --tau|--series ...`` for ``case`` in a command hint."""
    return f"--method {case.method} {_cli_series(case)}"


def _history(log: Path) -> list[dict]:
    """The earlier records of ``reproduce.json`` (none when it does not exist)."""
    if not log.exists():
        return []
    try:
        history = json.loads(log.read_text()).get("history", [])
    except (json.JSONDecodeError, UnicodeDecodeError, AttributeError) as exc:
        raise NwnbookError(
            f"{log} is damaged ({exc}); move it aside (it only logs earlier runs) and rerun"
        ) from None
    if not isinstance(history, list):
        raise NwnbookError(f"{log} is damaged: its history is not a list; move it aside")
    return history
