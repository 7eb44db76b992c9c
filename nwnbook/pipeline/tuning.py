"""Hyperparameter tuning with Optuna (paper section 2.5), resumable and parallel.

One seeded TPE study per case (method and series). The objective of a trial is the mean
closed-loop accuracy over the score window (T = 100) on the profile's *tuning*
realisations (:data:`nwnbook.pipeline.profiles.TUNING_SEEDS`, never evaluated on), each
on its own window of the series (the profile's ``window_draw``); a run that diverges
within the profile's ``tuning_horizon`` (500 closed-loop steps: it must stay bounded
over the long horizon too; 100 reads the paper literally) counts as accuracy -1, so the
trial still completes (:func:`run_score`). The first trial of a new study is the
project defaults clipped into the space (:func:`start_params`); TPE takes over after
it. A median pruner (after :data:`PRUNE_STARTUP` trials) stops a trial after one or two
realisations when its running mean is below the median of earlier trials at that point;
pruned trials count towards the budget, and only completed trials can be the best.
Search spaces are data (:data:`SPACES`):

``paper``
    The paper's: VN lambda in [1e-6, 1] (log), alpha in [0.005, 2], N_r,VN in [10, 474]
    (the paper's 497 exceeds the free nodes), T in [0.05, 1] s, t_train fixed at 1,000;
    non-VN lambda in [1e-6, 1e-1] (log), alpha in [0.04, 0.7], t_train in
    [20,000, 40,000].
``wide``
    Widened where the paper's own values or this model's exploration lie outside:
    alpha up to 4 (the paper's VN alpha is 3.094), lambda down to 1e-9, VN t_train up
    to 5,000, non-VN t_train from 2,000.
``lean``
    ``wide`` without the training length (held at the defaults): for the studies that
    tune many cases or large networks (:mod:`nwnbook.pipeline.beyond`).
``smoke``
    Tiny ranges for tests.

Storage: the profile's journal file
(:attr:`~nwnbook.pipeline.layout.ResultsLayout.journal`) by default, or any Optuna storage
URL (``sqlite:///...``, ``postgresql://user@host/db``) so that workers on
several machines join one study. A study runs until it holds the requested number of
*finished* trials; rerunning the same command continues it, and trials that finished
before an interruption are kept. Local workers (``workers``) split the remaining trials
between them, so the count is exact. Interruptions are repaired before more trials run
(:func:`recover_study`): a trial left ``RUNNING`` by a dead process of this host is
marked ``FAIL`` and run again, and the defaults are queued again if no trial holds them.
A worker that dies makes :func:`tune` raise (naming its exit code) instead of
returning a study short of its budget. Workers on other machines stop when the study
holds enough finished trials (Optuna's ``MaxTrialsCallback``), so they can overshoot by
at most one trial each.
"""

from __future__ import annotations

import json
import time
import warnings
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import NwnbookError, check_int
from ..task import Case, metric_key
from ..task.experiment import METHODS, NRMSE_DIVERGED, ExperimentResult, run_ridges
from .layout import ResultsLayout
from .profiles import Profile, get_profile
from .provenance import cpu_clock
from .workers import die_with_parent, is_alive, spawn_context, worker_count, worker_identity

__all__ = [
    "RIDGE_SEARCHES",
    "SPACES",
    "Dimension",
    "make_storage",
    "objective",
    "recover_study",
    "run_score",
    "sampler_seed",
    "start_params",
    "start_sampler",
    "study_name",
    "trial_params",
    "tune",
]


@dataclass(frozen=True)
class Dimension:
    """One searched hyperparameter (a field of :class:`ExperimentConfig`)."""

    name: str
    low: float
    high: float
    log: bool = False
    integer: bool = False

    def __post_init__(self) -> None:
        if not (self.low < self.high) or (self.log and self.low <= 0):
            raise NwnbookError(
                f"search dimension {self.name!r} must have low < high (and low > 0 when "
                f"log), got [{self.low}, {self.high}]"
            )

    def suggest(self, trial):
        """Draw the value of this dimension for an Optuna trial."""
        if self.integer:
            return trial.suggest_int(self.name, int(self.low), int(self.high), log=self.log)
        return trial.suggest_float(self.name, self.low, self.high, log=self.log)


D = Dimension
SPACES: dict[str, dict[str, tuple[Dimension, ...]]] = {
    "paper": {
        "vn": (
            D("ridge", 1e-6, 1.0, log=True),
            D("alpha", 0.005, 2.0),
            D("n_readout", 10, 474, integer=True),
            D("period", 0.05, 1.0),
        ),
        "nonvn": (
            D("ridge", 1e-6, 1e-1, log=True),
            D("alpha", 0.04, 0.7),
            D("t_train", 20_000, 40_000, integer=True),
        ),
    },
    "wide": {
        "vn": (
            D("ridge", 1e-9, 1.0, log=True),
            D("alpha", 0.05, 4.0, log=True),
            D("n_readout", 10, 474, integer=True),
            D("period", 0.05, 1.0, log=True),
            D("t_train", 1000, 5000, integer=True),
        ),
        "nonvn": (
            D("ridge", 1e-9, 1e-1, log=True),
            D("alpha", 0.04, 2.0, log=True),
            D("t_train", 2000, 40_000, integer=True),
        ),
        "esn": (
            D("ridge", 1e-10, 1e-2, log=True),
            D("alpha", 0.05, 2.0, log=True),
            D("esn_radius", 0.1, 1.5),
            D("esn_leak", 0.05, 1.0, log=True),
            D("t_train", 1000, 10_000, integer=True),
        ),
        **{
            nvar: (
                D("ridge", 1e-10, 1e-2, log=True),
                D("nvar_delays", 1, 10, integer=True),
                D("nvar_stride", 1, 12, integer=True),
                D("t_train", 1000, 10_000, integer=True),
            )
            for nvar in ("nvar", "nvar3")
        },
    },
    "smoke": {
        "vn": (
            D("ridge", 1e-6, 1.0, log=True),
            D("alpha", 0.1, 2.0),
            D("n_readout", 5, 30, integer=True),
            D("period", 0.05, 0.2),
        ),
        "nonvn": (
            D("ridge", 1e-8, 1e-2, log=True),
            D("alpha", 0.1, 2.0),
            D("t_train", 100, 300, integer=True),
        ),
        "esn": (
            D("ridge", 1e-8, 1e-2, log=True),
            D("alpha", 0.1, 2.0),
            D("esn_radius", 0.3, 1.2),
        ),
        **{
            nvar: (
                D("ridge", 1e-8, 1e-2, log=True),
                D("nvar_delays", 1, 4, integer=True),
                D("nvar_stride", 1, 5, integer=True),
            )
            for nvar in ("nvar", "nvar3")
        },
    },
}
"""Search spaces by name and method (``paper``: the paper's ranges, nanowire methods only;
``wide``: wider ranges and the baselines; ``lean``: ``wide`` at the default training
length; ``smoke``: tests)."""
SPACES["lean"] = {
    method: tuple(d for d in dims if d.name != "t_train") for method, dims in SPACES["wide"].items()
}


def _space(space: str, method: str) -> tuple[Dimension, ...]:
    if method not in METHODS:
        raise NwnbookError(f"method must be one of {METHODS}, got {method!r}")
    if space not in SPACES:
        raise NwnbookError(f"space must be one of {', '.join(SPACES)}; got {space!r}")
    dims = SPACES[space].get(method, ())
    if not dims:
        raise NwnbookError(f"search space {space!r} is empty for method {method!r}")
    return dims


RIDGE_SEARCHES = ("tpe", "grid")
"""How a study searches the ridge ``lambda``: ``tpe`` (a dimension of the TPE search, like
every other hyperparameter) or ``grid`` (inside each trial, exactly, over
:func:`ridge_grid`: the trial simulates each realisation once and fits and runs one
readout per ``lambda`` from it, :func:`nwnbook.task.experiment.run_ridges`; TPE searches
only the hyperparameters that change the simulation)."""


def _check_ridge_search(ridge_search: str) -> str:
    if ridge_search not in RIDGE_SEARCHES:
        raise NwnbookError(
            f"ridge_search must be one of {', '.join(RIDGE_SEARCHES)}; got {ridge_search!r}"
        )
    return ridge_search


def ridge_grid(case: Case, profile: Profile, space: str) -> list[float]:
    """The ``lambda`` values a ``grid`` trial tries: one per decade of the space's ridge
    range, both ends included, plus the defaults' ``lambda`` (so the first trial, the
    defaults, is scored with its own readout too)."""
    (dim,) = [d for d in _space(space, case.method) if d.name == "ridge"]
    decades = round(np.log10(dim.high / dim.low))
    grid = {float(v) for v in np.geomspace(dim.low, dim.high, decades + 1)}
    default = profile.configure(case).ridge
    if dim.low <= default <= dim.high:
        grid.add(float(default))
    return sorted(grid)


def study_name(case: Case, space: str, profile: Profile, ridge_search: str = "tpe") -> str:
    """Default study name, e.g. ``vn-tau18-wide-h500-seeded-quick``: case, space,
    ``-ridgegrid`` when the ridge is searched inside each trial, the profile's
    :attr:`~nwnbook.pipeline.profiles.Profile.objective_tag` and its name."""
    inner = "-ridgegrid" if _check_ridge_search(ridge_search) == "grid" else ""
    return f"{case.slug}-{space}{inner}-{profile.objective_tag}-{profile.name}"


def make_storage(storage: str | None, layout: ResultsLayout):
    """An Optuna storage: the layout's journal file, or the given URL / journal file path.

    A journal is read at once; a damaged one is refused, naming the file.
    """
    import optuna

    if storage is None:
        path = layout.journal
    elif "://" in storage:
        if storage.rstrip("/") == "sqlite:" or storage.endswith(":memory:"):
            raise NwnbookError(
                f"storage {storage!r} is in memory: it would vanish with this process and "
                "cannot be shared by workers; use a file (sqlite:///studies.db) or a server"
            )
        try:
            # Heartbeats let any worker fail, and queue again, a trial whose process died
            # on any machine (Optuna checks them before each trial it starts).
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
                retry = optuna.storages.RetryHeartbeatStaleTrialCallback(max_retry=3)
                return optuna.storages.RDBStorage(
                    storage,
                    heartbeat_interval=HEARTBEAT_S,
                    grace_period=4 * HEARTBEAT_S,
                    heartbeat_stale_trial_callback=retry,
                )
        except Exception as exc:  # sqlalchemy errors of every kind: bad URL, no server
            raise NwnbookError(f"storage {storage!r} cannot be used: {exc}") from exc
    else:
        path = Path(storage)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        backend = optuna.storages.journal.JournalFileBackend(str(path))
        store = optuna.storages.JournalStorage(backend)
        store.get_all_studies()  # reads the whole journal now, so damage is found here
    except (json.JSONDecodeError, UnicodeDecodeError, KeyError) as exc:
        raise NwnbookError(
            f"{path}: the Optuna journal is damaged ({exc}); move it aside to start the "
            "studies again (its finished trials cannot be read)"
        ) from None
    return store


def objective(
    case: Case,
    params: dict,
    profile: Profile,
    trial=None,
    ridges: list[float] | None = None,
) -> tuple[float, dict]:
    """Mean :func:`run_score` of ``params`` on the profile's tuning realisations.

    With ``ridges``, each realisation is simulated once and scored for every ``lambda``
    (:func:`nwnbook.task.experiment.run_ridges`); the value is the best mean over the
    ``lambda`` values, and ``info["ridge"]`` the ``lambda`` that gives it. With an Optuna
    ``trial``, the running (best) mean is reported after each realisation but the last,
    and the trial is pruned (``optuna.TrialPruned``, after its partial results are
    stored as user attributes) when the study's pruner says so.
    """
    import optuna

    runs = profile.realisations(case, profile.tuning_seeds, params, profile.tuning_horizon)
    grid = ridges if ridges is not None else [runs[0].ridge]
    accs: list[list[float]] = []  # [realisation][ridge]
    diverged: list[list[bool]] = []

    def best() -> tuple[int, float]:
        means = np.mean(accs, axis=0)
        k = int(np.argmax(means))
        return k, float(means[k])

    def info(k: int) -> dict:
        out = {
            "accuracies": [a[k] for a in accs],
            "diverged": int(sum(d[k] for d in diverged)),
        }
        if ridges is not None:
            out["ridge"] = grid[k]
            out["ridge_scores"] = [float(v) for v in np.mean(accs, axis=0)]
        return out

    for i, config in enumerate(runs):
        results = run_ridges(config, grid)
        accs.append([run_score(r) for r in results])
        diverged.append([bool(r.metrics["diverged"]) for r in results])
        if trial is not None and i < len(runs) - 1:
            k, value = best()
            trial.report(value, step=i)
            if trial.should_prune():
                for name, v in info(k).items():
                    trial.set_user_attr(name, v)
                raise optuna.TrialPruned(f"pruned after {i + 1} of {len(runs)} realisations")
    k, value = best()
    return value, info(k)


def run_score(result: ExperimentResult) -> float:
    """A tuning run's score: accuracy over the score window, or ``1 - NRMSE_DIVERGED``
    (-1) when the run diverged anywhere in its horizon (the profile's ``tuning_horizon``),
    even after the score window."""
    if result.metrics["diverged"]:
        return 1.0 - NRMSE_DIVERGED
    return float(result.metrics[metric_key("accuracy", result.config.score_window)])


HEARTBEAT_S = 30
"""Heartbeat interval (s) of trials in database storages; a trial silent for four
intervals is failed and queued again (at most three times)."""
PRUNE_STARTUP = 8
"""Trials that finish unpruned before the median pruner starts (per study)."""
FINISHED = ("COMPLETE", "PRUNED")
"""Trial states that count towards a study's trial budget."""


def start_params(case: Case, profile: Profile, space: str, ridge_search: str = "tpe") -> dict:
    """The first trial of a new study: the profile's configuration of the project
    defaults (:data:`nwnbook.task.paper.DEFAULTS`), clipped into the search space, so that
    a study never reports worse than the defaults on its own tuning realisations."""
    base = profile.configure(case)
    out = {}
    for d in _searched(space, case.method, ridge_search):
        value = min(max(getattr(base, d.name), d.low), d.high)
        out[d.name] = round(value) if d.integer else float(value)
    return out


def trial_params(trial) -> dict:
    """A trial's hyperparameters: TPE's proposals plus the ``lambda`` a ``grid`` trial chose."""
    params = dict(trial.params)
    if "ridge" not in params and "ridge" in trial.user_attrs:
        params["ridge"] = trial.user_attrs["ridge"]
    return params


def _searched(space: str, method: str, ridge_search: str) -> tuple[Dimension, ...]:
    """The dimensions TPE searches: all, or all but the ridge when it is searched inside."""
    dims = _space(space, method)
    if _check_ridge_search(ridge_search) == "grid":
        dims = tuple(d for d in dims if d.name != "ridge")
    return dims


def _states():
    from optuna.trial import TrialState

    return tuple(TrialState[s] for s in FINISHED)


@dataclass(frozen=True)
class _StudyWork:
    """One local worker's share of a study (picklable for spawned processes)."""

    case: Case
    trials: int
    quota: int
    profile: Profile
    storage: str
    name: str
    space: str
    sampler_seed: int
    start: dict
    progress: bool
    prune: bool
    results: str
    ridge_search: str
    verbosity: int


def start_sampler(start: dict, seed: int):
    """TPE (seeded, constant liar for concurrent workers) whose trial number 0 takes the
    ``start`` parameters.

    Trial numbers are handed out by the storage, so however many processes start on an
    empty study at once, exactly one of them evaluates the defaults first; queueing them
    instead would let every process queue its own copy.
    """
    import optuna

    tpe = optuna.samplers.TPESampler(seed=seed, constant_liar=True)

    class StartThenTPE(optuna.samplers.BaseSampler):
        def infer_relative_search_space(self, study, trial):
            return {} if trial.number == 0 else tpe.infer_relative_search_space(study, trial)

        def sample_relative(self, study, trial, search_space):
            return tpe.sample_relative(study, trial, search_space)

        def sample_independent(self, study, trial, param_name, param_distribution):
            if trial.number == 0 and param_name in start:
                return start[param_name]
            return tpe.sample_independent(study, trial, param_name, param_distribution)

        def before_trial(self, study, trial):
            tpe.before_trial(study, trial)

        def after_trial(self, study, trial, state, values):
            tpe.after_trial(study, trial, state, values)

        def reseed_rng(self):
            tpe.reseed_rng()

    return StartThenTPE()


def _optimise(work: _StudyWork) -> None:
    import optuna
    from threadpoolctl import threadpool_limits

    profile = get_profile(work.profile)
    dims = _searched(work.space, work.case.method, work.ridge_search)
    ridges = ridge_grid(work.case, profile, work.space) if work.ridge_search == "grid" else None
    pruner = (
        optuna.pruners.MedianPruner(n_startup_trials=PRUNE_STARTUP)
        if work.prune
        else optuna.pruners.NopPruner()
    )
    study = optuna.load_study(
        study_name=work.name,
        storage=make_storage(work.storage, ResultsLayout(work.results, profile.name)),
        sampler=start_sampler(work.start, work.sampler_seed),
        pruner=pruner,
    )

    def run(trial) -> float:
        trial.set_user_attr("worker", worker_identity())
        params = {d.name: d.suggest(trial) for d in dims}
        t0 = time.perf_counter()
        try:
            value, info = objective(work.case, params, profile, trial=trial, ridges=ridges)
        finally:
            trial.set_user_attr("wall_s", time.perf_counter() - t0)
        for name, v in info.items():
            trial.set_user_attr(name, v)
        return value

    stop = optuna.study.MaxTrialsCallback(work.trials, states=_states())
    with threadpool_limits(1):
        study.optimize(run, n_trials=work.quota, callbacks=[stop], show_progress_bar=work.progress)


def sampler_seed(seed: int, done: int, worker: int) -> int:
    """The TPE seed of local worker ``worker`` of a process that found ``done`` finished
    trials: ``seed`` mixed (``numpy.random.SeedSequence``) with ``done``, ``worker``, this
    host and this process id."""
    ident = worker_identity()
    host = zlib.crc32(ident["host"].encode())
    mixed = np.random.SeedSequence([seed, done, worker, host, ident["pid"]])
    return int(mixed.generate_state(1)[0])


def _optimise_in_child(work: _StudyWork) -> None:
    """A spawned worker: dies with the ``tune`` that started it, logs at the verbosity
    of Optuna in that process (a book chapter or ``nwnbook beyond`` silences the
    per-trial lines there, and so in every worker), then optimises."""
    import optuna

    die_with_parent()
    optuna.logging.set_verbosity(work.verbosity)
    _optimise(work)


def _params_of(trial) -> dict:
    """The parameters a trial has or was enqueued with."""
    return dict(trial.params) or dict(trial.system_attrs.get("fixed_params", {}))


def _same_params(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(
        a[k] == b[k] or (isinstance(a[k], float) and abs(a[k] - b[k]) <= 1e-12 * abs(b[k]))
        for k in a
    )


def recover_study(study, start: dict) -> dict:
    """Make an interrupted study whole before more trials run.

    A trial left ``RUNNING`` by a process of this host that no longer exists (killed,
    or its machine restarted) is marked ``FAIL`` and its parameters are queued again.
    Then, if the study has trials but none finished, queued or running holds the start
    parameters (:func:`start_params`), they are queued, so that a study always evaluates
    the defaults, however its first trial ended (a new study's trial 0 takes them from
    :func:`start_sampler`). Trials of other hosts are left alone.

    Returns
    -------
    dict
        ``{"failed": [trial numbers], "requeued_start": bool}``.
    """
    from optuna.trial import TrialState

    failed = []
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        if is_alive(t.user_attrs.get("worker")) is False:
            study.tell(t.number, state=TrialState.FAIL)
            study.enqueue_trial(t.params, user_attrs={"retry_of": t.number})
            failed.append(t.number)
    keep = (TrialState.COMPLETE, TrialState.PRUNED, TrialState.WAITING, TrialState.RUNNING)
    # Trial 0 takes the start parameters (start_sampler), even before it has suggested
    # them, so it holds them unless it failed.
    held = any(
        t.number == 0 or _same_params(_params_of(t), start)
        for t in study.get_trials(deepcopy=False, states=keep)
    )
    # An empty study needs nothing: its trial number 0 takes the start (start_sampler).
    requeue = not held and bool(study.get_trials(deepcopy=False))
    if requeue:
        study.enqueue_trial(start)
    return {"failed": failed, "requeued_start": requeue}


def tune(
    case: Case,
    trials: int | None = None,
    profile: str | Profile = "quick",
    storage: str | None = None,
    name: str | None = None,
    space: str | None = None,
    workers: int = 1,
    seed: int = 0,
    results: str | Path = "results",
    progress: bool = False,
    prune: bool = True,
    ridge_search: str | None = None,
) -> dict:
    """Run (or continue) a study until it holds ``trials`` finished trials.

    Parameters
    ----------
    case : Case
        Method and series.
    trials : int, optional
        Finished trials wanted; default the profile's.
    profile : str or Profile
        ``smoke``, ``quick`` or ``paper`` (:mod:`nwnbook.pipeline.profiles`), or a
        :class:`~nwnbook.pipeline.profiles.Profile` of one's own.
    storage : str, optional
        Optuna storage URL or journal file; default the profile's journal
        (:attr:`~nwnbook.pipeline.layout.ResultsLayout.journal`).
    name : str, optional
        Study name; default :func:`study_name`.
    space : str, optional
        Search space; default the profile's.
    workers : int
        Local processes on the same study (one BLAS thread each), at most the remaining
        trials and the CPUs (:func:`~nwnbook.pipeline.workers.worker_count`); they die
        with this process.
    results : path
        Results root holding the default journal (``<results>/<profile>/optuna.journal``).
    progress : bool
        Optuna's progress bar (of the first local worker's share).
    prune : bool
        Median pruning after each tuning realisation once :data:`PRUNE_STARTUP` trials
        have finished; a pruned trial counts towards ``trials`` (:data:`FINISHED`).
    ridge_search : {"tpe", "grid"}, optional
        How the ridge is searched (:data:`RIDGE_SEARCHES`); default the profile's.
    seed : int
        Sampler seed, mixed with the finished trials found, the worker's index and its
        process identity (:func:`sampler_seed`), so that processes working on one study
        at the same time (several machines running the same command) never replay each
        other's proposals; TPE's proposals are therefore not reproducible run to run.

    Returns
    -------
    dict
        Study name, storage, finished trials, best value and parameters.
    """
    import optuna
    from optuna.trial import TrialState

    wall0, cpu0 = time.perf_counter(), cpu_clock()
    prof = get_profile(profile)
    layout = ResultsLayout(results, prof.name)
    space = space or prof.space
    ridge_search = _check_ridge_search(ridge_search or prof.ridge_search)
    _space(space, case.method)  # validate before any storage is touched
    trials = check_int("trials", prof.trials if trials is None else trials, low=1)
    check_int("workers", workers, low=1)
    name = name or study_name(case, space, prof, ridge_search)
    if storage is None:  # workers get the concrete journal path, whatever their cwd
        storage = str(layout.journal)
    store = make_storage(storage, layout)
    study = optuna.create_study(
        study_name=name, storage=store, direction="maximize", load_if_exists=True
    )
    start = start_params(case, prof, space, ridge_search)
    recovered = recover_study(study, start)
    done = len(study.get_trials(deepcopy=False, states=_states()))
    remaining = max(0, trials - done)
    workers = worker_count(workers, max(remaining, 1))
    # Each local worker gets its share of the remaining trials, so the study ends with
    # exactly `trials` finished trials; a worker that dies leaves its share to a rerun.
    # The sampler seed is offset by the trials already done, so that a resumed study
    # does not replay the same proposals.
    quotas = [remaining // workers + (k < remaining % workers) for k in range(workers)]
    shares = [
        _StudyWork(
            case=case,
            trials=trials,
            quota=q,
            profile=prof,
            storage=storage,
            name=name,
            space=space,
            sampler_seed=sampler_seed(seed, done, k),
            start=start,
            progress=progress and k == 0,
            prune=prune,
            results=str(results),
            ridge_search=ridge_search,
            verbosity=optuna.logging.get_verbosity(),
        )
        for k, q in enumerate(quotas)
        if q > 0
    ]
    exits: list[int] = []
    if len(shares) == 1:
        _optimise(shares[0])
    elif shares:
        ctx = spawn_context()
        procs = [ctx.Process(target=_optimise_in_child, args=(w,)) for w in shares]
        try:
            for p in procs:
                p.start()
            for p in procs:
                p.join()
        finally:
            for p in procs:
                if p.is_alive():
                    p.kill()
                    p.join()
        exits = [p.exitcode for p in procs]
    study = optuna.load_study(study_name=name, storage=store)
    finished = study.get_trials(deepcopy=False, states=_states())
    if len(finished) < trials:
        dead = [f"worker {k} exited with code {code}" for k, code in enumerate(exits) if code]
        raise NwnbookError(
            f"study {name} holds {len(finished)} of {trials} finished trials"
            + (f" ({'; '.join(dead)})" if dead else "")
            + ": rerun the same command to continue (finished trials are kept)"
        )
    complete = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    best = study.best_trial if complete else None
    return {
        "study": name,
        "storage": storage,
        "space": space,
        "ridge_search": ridge_search,
        "profile": prof.name,
        "finished_trials": len(finished),
        "pruned_trials": len(finished) - len(complete),
        "best_value": best.value if best else None,
        "best_params": best.params if best else None,
        "trials_run_now": remaining,
        "recovered": recovered,
        "wall_s": time.perf_counter() - wall0,
        "cpu_s": cpu_clock() - cpu0,
        "trial_wall_s_total": float(sum(t.user_attrs.get("wall_s", 0.0) for t in finished)),
    }
