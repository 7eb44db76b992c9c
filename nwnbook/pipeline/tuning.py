"""Hyperparameter tuning with Optuna (paper section 2.5): the same command, the same study.

One seeded TPE study per case (method and series), searched over a space of
:mod:`nwnbook.pipeline.spaces`. A study is a pure function of its command: the case,
the profile, the space, the ridge search, ``seed`` and the profile's batch size; never
of the worker count, the executor, the host, a process id or the clock.

**Batches.** One coordinator (the process that runs :func:`tune`) asks the trials in
batches of ``profile.tuning_batch``: batch ``b`` holds trial numbers ``bB ... bB + B -
1``. Its proposals come from a TPE sampler (constant liar) seeded by (``seed``, ``b``)
that sees exactly the finished trials of the earlier batches (:func:`propose`); trial 0
is the project defaults clipped into the space
(:func:`~nwnbook.pipeline.spaces.start_params`). The batch's trials are written to the
storage as ``RUNNING`` before any runs, evaluated in parallel by any executor
(:mod:`nwnbook.pipeline.executors`), and each is told as soon as it finishes; the next
batch is asked only when all of them are told.

**Objective** (:func:`score_params`). The mean closed-loop accuracy over the score
window (T = 100) on the profile's tuning realisations (seeds 0, 1, 2, each on its own
window of the series), the same realisations for every trial (common random numbers,
so that trials differ by their hyperparameters only); a run that diverges within the
profile's ``tuning_horizon`` (500 closed-loop steps) scores accuracy -1
(:func:`run_score`).

**Pruning** (:func:`prune_thresholds`). After each realisation but the last, a trial
stops (``PRUNED``) when its running mean is below the median of the running means, at
that realisation, of the completed trials of *earlier batches*, once there are
:data:`PRUNE_STARTUP` of them; never against trials of its own batch, whose order of
completion is a matter of timing.

**Choice of the best trial** (:func:`rescore_choice`). After the last batch, the
profile's ``rescore_top`` best completed trials are re-scored on ``n_rescore_seeds``
further tuning realisations (never evaluation seeds), and the best trial is the one
with the best mean over all its realisations. The study keeps both scores of every
re-scored trial (study user attribute ``rescore``), so the selection bias (tuning
score minus re-score) is a published number.

**Interruptions.** The coordinator holds the study's lock
(:class:`~nwnbook.pipeline.storage.StudyLock`). Killed at any point (SIGINT, SIGKILL),
the same command again finds the study's finished trials, re-runs the ``RUNNING`` ones
with their stored parameters, asks what is missing of the batch again (checking that
the proposals it already holds come out the same), and ends with exactly the trials of
an uninterrupted run. A study made by an earlier nwnbook (whose sampler mixed the host
and the process id into its seed) has no record of how it was made and is refused, as
is a study made by another command (another case, profile, seed, ...).

Storage: the profile's journal file by default, or any Optuna database URL as the
record of the study (:func:`~nwnbook.pipeline.storage.make_storage`). Only the
coordinator writes to it; workers, local or on a Dask cluster, only compute.
"""

from __future__ import annotations

import contextlib
import json
import time
import warnings
from collections.abc import Generator, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import NwnbookError, check_int
from ..task import Case, metric_key
from ..task.experiment import NRMSE_DIVERGED, ExperimentResult, run_ridges
from .coordinator import Stage, Task, drive
from .executors import make_executor, task_key
from .layout import ResultsLayout
from .profiles import Profile, get_profile
from .provenance import cpu_clock
from .spaces import check_ridge_search, ridge_grid, searched, space_dimensions, start_params
from .storage import StudyLock, lock_folder, make_storage

__all__ = [
    "FINISHED",
    "PRUNE_STARTUP",
    "STUDY_FORMAT",
    "StudyRequest",
    "TrialScore",
    "TrialTask",
    "chosen_trial",
    "coordinate",
    "propose",
    "prune_thresholds",
    "rescore_choice",
    "run_score",
    "run_trial",
    "sampler_seed",
    "score_params",
    "study_driver",
    "study_name",
    "top_trial",
    "trial_params",
    "tune",
]

STUDY_FORMAT = 2
"""Version of the record a study keeps of how it was made (its user attribute
``nwnbook``: the case, profile, objective, space and its ranges, first trial, seed,
batch size, pruning, re-scoring); 2: batched, seeded by (seed, batch), re-scored top
trials. A study without it was made by the earlier, unreproducible sampler and is
refused."""
PRUNE_STARTUP = 8
"""Completed trials of earlier batches before a trial can be pruned."""
FINISHED = ("COMPLETE", "PRUNED")
"""Trial states that count towards a study's trial budget."""


def study_name(case: Case, space: str, profile: Profile, ridge_search: str = "tpe") -> str:
    """Default study name, e.g. ``vn-tau18-wide-h500-seeded-quick``: case, space,
    ``-ridgegrid`` when the ridge is searched inside each trial, the profile's
    :attr:`~nwnbook.pipeline.profiles.Profile.objective_tag` and its name."""
    inner = "-ridgegrid" if check_ridge_search(ridge_search) == "grid" else ""
    return f"{case.slug}-{space}{inner}-{profile.objective_tag}-{profile.name}"


def run_score(result: ExperimentResult) -> float:
    """A tuning run's score: accuracy over the score window, or ``1 - NRMSE_DIVERGED``
    (-1) when the run diverged anywhere in its horizon (the profile's ``tuning_horizon``),
    even after the score window, or its accuracy is not finite."""
    accuracy = float(result.metrics[metric_key("accuracy", result.config.score_window)])
    if result.metrics["diverged"] or not np.isfinite(accuracy):
        return 1.0 - NRMSE_DIVERGED
    return accuracy


@dataclass(frozen=True)
class TrialScore:
    """What a trial's runs gave.

    Attributes
    ----------
    value : float
        Mean :func:`run_score` over the realisations run (for a ``grid`` trial, at the
        best ``lambda``).
    pruned : bool
        Stopped early by :func:`prune_thresholds`.
    intermediate : tuple of float
        The running mean after each realisation but the last (the pruning's steps).
    accuracies : tuple of float
        One score per realisation run.
    diverged : int
        Realisations that diverged.
    ridge : float or None
        The ``lambda`` a ``grid`` trial chose.
    ridge_scores : tuple of float or None
        A ``grid`` trial's mean score for every ``lambda`` of the grid.
    """

    value: float
    pruned: bool
    intermediate: tuple[float, ...]
    accuracies: tuple[float, ...]
    diverged: int
    ridge: float | None = None
    ridge_scores: tuple[float, ...] | None = None

    def user_attrs(self) -> dict:
        """The trial's user attributes in the study."""
        out = {"accuracies": list(self.accuracies), "diverged": self.diverged}
        if self.ridge is not None:
            out["ridge"] = self.ridge
            out["ridge_scores"] = list(self.ridge_scores)
        return out


def score_params(
    case: Case,
    params: dict,
    profile: Profile,
    seeds: Sequence[int] | None = None,
    ridges: Sequence[float] | None = None,
    thresholds: Sequence[float] | None = None,
) -> TrialScore:
    """Score ``params`` on realisations ``seeds`` (default the profile's tuning seeds),
    one after another.

    With ``ridges``, each realisation is simulated once and scored for every ``lambda``
    (:func:`nwnbook.task.experiment.run_ridges`); the value is the best mean over the
    ``lambda`` values. With ``thresholds`` (one per realisation but the last; see
    :func:`prune_thresholds`), the trial stops after realisation ``i`` when its
    running mean is below ``thresholds[i]``.
    """
    seeds = profile.tuning_seeds if seeds is None else tuple(seeds)
    runs = profile.realisations(case, seeds, params, profile.tuning_horizon)
    grid = list(ridges) if ridges is not None else [runs[0].ridge]
    accs: list[list[float]] = []  # [realisation][ridge]
    diverged: list[list[bool]] = []
    intermediate: list[float] = []

    def best() -> tuple[int, float]:
        means = np.mean(accs, axis=0)
        k = int(np.argmax(means))
        return k, float(means[k])

    def score(pruned: bool) -> TrialScore:
        k, value = best()
        return TrialScore(
            value=value,
            pruned=pruned,
            intermediate=tuple(intermediate),
            accuracies=tuple(a[k] for a in accs),
            diverged=int(sum(d[k] for d in diverged)),
            ridge=grid[k] if ridges is not None else None,
            ridge_scores=(
                tuple(float(v) for v in np.mean(accs, axis=0)) if ridges is not None else None
            ),
        )

    for i, config in enumerate(runs):
        results = run_ridges(config, grid)
        accs.append([run_score(r) for r in results])
        diverged.append([bool(r.metrics["diverged"]) for r in results])
        if i < len(runs) - 1:
            intermediate.append(best()[1])
            if thresholds is not None and intermediate[-1] < thresholds[i]:
                return score(pruned=True)
    return score(pruned=False)


def prune_thresholds(history, n_steps: int, startup: int | None = None) -> tuple | None:
    """The pruning thresholds of a batch from the trials of the earlier batches.

    Threshold ``i`` is the median of the intermediate values at step ``i`` of the
    completed trials in ``history``; None (no pruning) while fewer than ``startup``
    (default :data:`PRUNE_STARTUP`) completed trials exist.

    Examples
    --------
    >>> from types import SimpleNamespace as T
    >>> done = [T(state=T(name="COMPLETE"), intermediate_values={0: v, 1: v}) for v in
    ...         (0.1, 0.5, 0.9)]
    >>> prune_thresholds(done, 2, startup=3)
    (0.5, 0.5)
    >>> prune_thresholds(done, 2, startup=4) is None
    True
    """
    startup = PRUNE_STARTUP if startup is None else startup
    done = [t for t in history if t.state.name == "COMPLETE"]
    if len(done) < startup or n_steps == 0:
        return None
    return tuple(
        float(np.median([t.intermediate_values[i] for t in done if i in t.intermediate_values]))
        for i in range(n_steps)
    )


@dataclass(frozen=True)
class TrialTask:
    """One trial's work for a worker: score ``params`` of ``case`` in ``profile`` on
    ``seeds`` (:func:`score_params`)."""

    case: Case
    profile: Profile
    params: dict
    seeds: tuple[int, ...]
    ridges: tuple[float, ...] | None = None
    thresholds: tuple[float, ...] | None = None


def run_trial(task: TrialTask) -> TrialScore:
    """A worker's task: :func:`score_params` of a :class:`TrialTask`."""
    return score_params(
        task.case, task.params, task.profile, task.seeds, task.ridges, task.thresholds
    )


def sampler_seed(seed: int, batch: int) -> int:
    """The TPE seed of batch ``batch`` of a study seeded ``seed``
    (``numpy.random.SeedSequence([seed, batch])``).

    Examples
    --------
    >>> sampler_seed(0, 1) == sampler_seed(0, 1) != sampler_seed(0, 2)
    True
    """
    return int(np.random.SeedSequence([seed, batch]).generate_state(1)[0])


def propose(history, dims, batch: int, size: int, seed: int, start: dict) -> list[dict]:
    """The parameters of the ``size`` trials of batch ``batch``.

    A TPE sampler (constant liar) seeded by :func:`sampler_seed` asks them one after
    another in an in-memory copy of ``history`` (the finished trials of the earlier
    batches), each seeing the ones asked before it as running; batch 0's first trial is
    ``start``. A pure function of its arguments.
    """
    import optuna

    verbosity = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.WARNING)  # no line per in-memory copy
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            seeded = sampler_seed(seed, batch)
            sampler = optuna.samplers.TPESampler(seed=seeded, constant_liar=True)
            mem = optuna.create_study(direction="maximize", sampler=sampler)
            mem.add_trials(history)
            if batch == 0:
                mem.enqueue_trial(start)
            out = []
            for _ in range(size):
                trial = mem.ask()
                out.append({d.name: d.suggest(trial) for d in dims})
    finally:
        optuna.logging.set_verbosity(verbosity)
    return out


def trial_params(trial) -> dict:
    """A trial's hyperparameters: TPE's proposals plus the ``lambda`` a ``grid`` trial chose."""
    params = dict(trial.params)
    if "ridge" not in params and "ridge" in trial.user_attrs:
        params["ridge"] = trial.user_attrs["ridge"]
    return params


def rescore_choice(candidates: list[dict]) -> dict:
    """The re-scored trial with the best mean over all its realisations (ties: the lower
    trial number).

    Each candidate is ``{"number", "tuning": [scores], "rescore": [scores]}``; returns
    the chosen one with ``value``, the mean over ``tuning + rescore``.

    Examples
    --------
    >>> rescore_choice([{"number": 3, "tuning": [0.9], "rescore": [0.5]},
    ...                 {"number": 1, "tuning": [0.8], "rescore": [0.8]}])["number"]
    1
    """
    scored = [{**c, "value": float(np.mean([*c["tuning"], *c["rescore"]]))} for c in candidates]
    return max(scored, key=lambda c: (c["value"], -c["number"]))


@dataclass(frozen=True)
class StudyRequest:
    """One study to run: what makes it (case, profile, space, ridge search, seed,
    pruning) and where it lives (name, storage, results root), and the finished trials
    wanted (default the profile's)."""

    case: Case
    profile: Profile
    space: str
    ridge_search: str
    seed: int = 0
    prune: bool = True
    trials: int | None = None
    name: str | None = None
    storage: str | None = None
    results: str = "results"

    @classmethod
    def of(
        cls,
        case: Case,
        profile: str | Profile = "quick",
        space: str | None = None,
        ridge_search: str | None = None,
        **kw,
    ) -> StudyRequest:
        """A request with the profile's defaults filled in and everything checked."""
        prof = get_profile(profile)
        space = space or prof.space
        ridge_search = check_ridge_search(ridge_search or prof.ridge_search)
        space_dimensions(space, case.method)  # validate before any storage is touched
        if kw.get("trials") is not None:
            check_int("trials", kw["trials"], low=1)
        check_int("seed", kw.get("seed", 0), low=0)
        kw["results"] = str(kw.get("results", "results"))
        return cls(case, prof, space, ridge_search, **kw)

    @property
    def study(self) -> str:
        """The study's name (:func:`study_name` unless given)."""
        return self.name or study_name(self.case, self.space, self.profile, self.ridge_search)

    @property
    def layout(self) -> ResultsLayout:
        return ResultsLayout(self.results, self.profile.name)

    @property
    def wanted(self) -> int:
        return self.profile.trials if self.trials is None else self.trials

    def record(self) -> dict:
        """What the study keeps of how it was made (its user attribute ``nwnbook``)."""
        p = self.profile
        return {
            "format": STUDY_FORMAT,
            "method": self.case.method,
            "series": self.case.series.to_dict(),
            "profile": p.name,
            "n_nodes": p.n_nodes,
            "n_inputs": p.n_inputs,
            "objective": p.objective_tag,
            "tuning_seeds": list(p.tuning_seeds),
            "space": self.space,
            "ridge_search": self.ridge_search,
            "seed": self.seed,
            "batch_size": p.tuning_batch,
            "prune": self.prune,
            "rescore_top": p.rescore_top,
            "rescore_seeds": list(p.rescore_seeds),
            "dimensions": [
                [d.name, d.low, d.high, d.log, d.integer]
                for d in searched(self.space, self.case.method, self.ridge_search)
            ],
            "start": start_params(self.case, p, self.space, self.ridge_search),
        }


def _open_study(req: StudyRequest, storage):
    """The request's study, created with its record, or an existing one whose record
    matches (else a clear error)."""
    import optuna

    study = optuna.create_study(
        study_name=req.study,
        storage=storage,
        direction="maximize",
        load_if_exists=True,
        sampler=optuna.samplers.RandomSampler(seed=0),  # never asked: tell only
    )
    want = json.loads(json.dumps(req.record()))  # as the storage gives it back
    have = study.user_attrs.get("nwnbook")
    if have is None:
        if study.get_trials(deepcopy=False):
            raise NwnbookError(
                f"study {req.study} in {req.storage or req.layout.journal} was made by an "
                "earlier nwnbook whose sampler was not reproducible (it mixed the host and "
                "the process id into its seed); move the journal aside (or use another "
                "--study name) to compute it again"
            )
        study.set_user_attr("nwnbook", want)
        return study
    for key, value in want.items():
        if have.get(key) != value:
            raise NwnbookError(
                f"study {req.study} was made with {key} = {have.get(key)!r}, not "
                f"{value!r}: it belongs to another command; use another --study name"
            )
    return study


def _tell(study, number: int, score: TrialScore, wall_s: float) -> None:
    """Write a finished trial: its user attributes and intermediate values, then (last,
    so that a trial cut off in between stays ``RUNNING`` and is run again) its state."""
    from optuna.trial import TrialState

    storage = study._storage
    tid = storage.get_trial_id_from_study_id_trial_number(study._study_id, number)
    for key, value in {**score.user_attrs(), "wall_s": wall_s}.items():
        storage.set_trial_user_attr(tid, key, value)
    for step, value in enumerate(score.intermediate):
        storage.set_trial_intermediate_value(tid, step, value)
    if score.pruned:
        study.tell(number, state=TrialState.PRUNED)
    else:
        study.tell(number, score.value)


def _add_running(study, params: dict, dims, batch: int, number: int) -> None:
    import optuna
    from optuna.trial import TrialState

    distributions = {d.name: _distribution(d) for d in dims}
    study.add_trial(
        optuna.trial.create_trial(
            state=TrialState.RUNNING,
            params=params,
            distributions=distributions,
            user_attrs={"batch": batch},
        )
    )
    made = len(study.get_trials(deepcopy=False))
    if made != number + 1:
        raise NwnbookError(
            f"study {study.study_name}: trial {number} came out as number {made - 1}; "
            "another process is writing this study"
        )


def _distribution(d):
    from optuna.distributions import FloatDistribution, IntDistribution

    if d.integer:
        return IntDistribution(int(d.low), int(d.high), log=d.log)
    return FloatDistribution(d.low, d.high, log=d.log)


def _same(held: dict, proposed: dict) -> bool:
    return held.keys() == proposed.keys() and all(held[k] == proposed[k] for k in held)


def top_trial(study):
    """The completed trial with the best tuning score (ties: the lower number): the
    choice of a study without re-scoring."""
    from optuna.trial import TrialState

    complete = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    if not complete:
        raise NwnbookError(f"study {study.study_name!r} has no completed trial yet")
    return max(complete, key=lambda t: (t.value, -t.number))


def chosen_trial(study):
    """The study's best trial after re-scoring (:func:`rescore_choice`) and its record
    ``selection``; the best tuning score when the study has no re-scoring.

    Raises
    ------
    NwnbookError
        When the study has no completed trial or its choice has not been made yet.
    """
    from optuna.trial import TrialState

    complete = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    if not complete:
        raise NwnbookError(f"study {study.study_name!r} has no completed trial yet")
    selection = study.user_attrs.get("selection")
    finished = study.get_trials(deepcopy=False, states=_states())
    unfinished = len(study.get_trials(deepcopy=False)) - len(finished)
    if selection is None or unfinished or selection["finished_trials"] != len(finished):
        raise NwnbookError(
            f"study {study.study_name!r} has not chosen its best trial among its "
            f"{len(finished)} finished trials ({unfinished} unfinished: it is running, or "
            "was interrupted before re-scoring): rerun the same tune or reproduce command"
        )
    (trial,) = [t for t in complete if t.number == selection["best_trial"]]
    return trial, selection


def study_driver(req: StudyRequest, storage) -> Generator[Stage, list, dict]:
    """The coordinator's side of one study (a driver of
    :func:`nwnbook.pipeline.coordinator.drive`): batches until the study holds
    ``req.wanted`` finished trials, then the re-scoring; returns the study's summary."""
    prof, case = req.profile, req.case
    study = _open_study(req, storage)
    dims = searched(req.space, case.method, req.ridge_search)
    ridges = ridge_grid(case, prof, req.space) if req.ridge_search == "grid" else None
    start = start_params(case, prof, req.space, req.ridge_search)
    B = prof.tuning_batch
    n_steps = prof.n_tuning_seeds - 1
    held = study.get_trials(deepcopy=False)
    target = max(req.wanted, len(held))
    ran = 0
    for b in range(-(-target // B)):
        lo, hi = b * B, min((b + 1) * B, target)
        trials = study.get_trials(deepcopy=False)
        mine = {t.number: t for t in trials if lo <= t.number < hi}
        if len(mine) == hi - lo and all(t.state.is_finished() for t in mine.values()):
            continue
        history = [t for t in trials if t.number < lo]
        if any(not t.state.is_finished() for t in history):
            raise NwnbookError(
                f"study {req.study}: a trial before batch {b} is unfinished; the study was "
                "written by something other than this coordinator"
            )
        proposals = propose(history, dims, b, B, req.seed, start)
        for j, number in enumerate(range(lo, hi)):
            if number in mine:
                if not _same(mine[number].params, proposals[j]):
                    raise NwnbookError(
                        f"study {req.study}: trial {number} holds {mine[number].params}, but "
                        f"this code proposes {proposals[j]}: the study was made by other "
                        "code or package versions; use those, or another --study name"
                    )
            else:
                _add_running(study, proposals[j], dims, b, number)
        thresholds = prune_thresholds(history, n_steps) if req.prune else None
        todo = [n for n in range(lo, hi) if n not in mine or not mine[n].state.is_finished()]
        tasks = [
            TrialTask(case, prof, proposals[n - lo], prof.tuning_seeds, ridges, thresholds)
            for n in todo
        ]

        def tell(i: int, score: TrialScore, seconds: float, todo=todo) -> None:
            _tell(study, todo[i], score, seconds)

        yield Stage([Task(run_trial, t, task_key(run_trial, t)) for t in tasks], on_result=tell)
        ran += len(tasks)
    yield from _rescore(req, study)
    return _summary(req, study, ran)


def _rescore(req: StudyRequest, study) -> Generator[Stage, list, None]:
    """Re-score the top trials (those not yet re-scored) and record the choice."""
    from optuna.trial import TrialState

    prof = req.profile
    complete = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    top = sorted(complete, key=lambda t: (-t.value, t.number))[: prof.rescore_top]
    done = dict(study.user_attrs.get("rescore", {}))
    todo = [t for t in top if str(t.number) not in done]
    tasks = [TrialTask(req.case, prof, trial_params(t), prof.rescore_seeds) for t in todo]

    def keep(i: int, score: TrialScore, seconds: float) -> None:
        done[str(todo[i].number)] = {
            "seeds": list(prof.rescore_seeds),
            "accuracies": list(score.accuracies),
            "diverged": score.diverged,
            "value": score.value,
            "tuning_value": todo[i].value,
            "wall_s": seconds,
        }
        study.set_user_attr("rescore", done)

    if tasks:
        yield Stage([Task(run_trial, t, task_key(run_trial, t)) for t in tasks], on_result=keep)
    if top and prof.rescore_top:
        chosen = rescore_choice(
            [
                {
                    "number": t.number,
                    "tuning": t.user_attrs["accuracies"],
                    "rescore": done[str(t.number)]["accuracies"],
                }
                for t in top
            ]
        )
    else:  # no re-scoring: the best tuning score
        best = top_trial(study)
        chosen = {"number": best.number, "value": best.value}
    bias = [
        done[str(t.number)]["tuning_value"] - done[str(t.number)]["value"]
        for t in top
        if str(t.number) in done
    ]
    # Only the trials of this choice (an extended study's earlier top may have left it).
    study.set_user_attr(
        "rescore", {str(t.number): done[str(t.number)] for t in top if str(t.number) in done}
    )
    study.set_user_attr(
        "selection",
        {
            "finished_trials": len(study.get_trials(deepcopy=False, states=_states())),
            "rescored": [t.number for t in top] if prof.rescore_top else [],
            "best_trial": chosen["number"],
            "value": chosen["value"],
            "selection_bias": float(np.mean(bias)) if bias else None,
        },
    )


def _states():
    from optuna.trial import TrialState

    return tuple(TrialState[s] for s in FINISHED)


def _summary(req: StudyRequest, study, ran: int) -> dict:
    from optuna.trial import TrialState

    finished = study.get_trials(deepcopy=False, states=_states())
    complete = [t for t in finished if t.state == TrialState.COMPLETE]
    best, selection = chosen_trial(study)
    return {
        "study": req.study,
        "storage": req.storage or str(req.layout.journal),
        "space": req.space,
        "ridge_search": req.ridge_search,
        "profile": req.profile.name,
        "seed": req.seed,
        "batch_size": req.profile.tuning_batch,
        "finished_trials": len(finished),
        "pruned_trials": len(finished) - len(complete),
        "best_trial": best.number,
        "best_value": selection["value"],
        "best_tuning_value": best.value,
        "best_params": trial_params(best),
        "selection_bias": selection["selection_bias"],
        "trials_run_now": ran,
        "trial_wall_s_total": float(sum(t.user_attrs.get("wall_s", 0.0) for t in finished)),
    }


@contextlib.contextmanager
def coordinate(requests: Sequence[StudyRequest]) -> Iterator[list]:
    """Take the lock of every requested study
    (:class:`~nwnbook.pipeline.storage.StudyLock`) and open its storage; the storages,
    in order. The locks are released on leaving, however it is left (a lock left by a
    killed process is taken over by the next coordinator of this host)."""
    with contextlib.ExitStack() as locks:
        storages = []
        for req in requests:
            storages.append(make_storage(req.storage, req.layout))
            locks.enter_context(StudyLock(lock_folder(req.storage, req.layout), req.study))
        yield storages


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
    dask: str | None = None,
) -> dict:
    """Run (or continue) a study until it holds ``trials`` finished trials, then choose
    its best trial (module docstring).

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
        Optuna database URL or journal file; default the profile's journal
        (:attr:`~nwnbook.pipeline.layout.ResultsLayout.journal`).
    name : str, optional
        Study name; default :func:`study_name`.
    space : str, optional
        Search space (:data:`nwnbook.pipeline.spaces.SPACES`); default the profile's.
    workers : int
        Local processes (one BLAS thread each), at most the CPUs; 1 runs the trials in
        this process. The trials do not depend on it.
    seed : int
        The study's seed: batch ``b`` is proposed by TPE seeded by (``seed``, ``b``).
    results : path
        Results root holding the default journal (``<results>/<profile>/optuna.journal``).
    progress : bool
        A progress bar over the trials.
    prune : bool
        Pruning against the earlier batches (:func:`prune_thresholds`); part of the
        study's record.
    ridge_search : {"tpe", "grid"}, optional
        How the ridge is searched (:data:`~nwnbook.pipeline.spaces.RIDGE_SEARCHES`);
        default the profile's.
    dask : str, optional
        Run the trials on a Dask cluster instead: a scheduler address
        (``tcp://host:8786``) or ``"local"``
        (:class:`~nwnbook.pipeline.executors.DaskExecutor`).

    Returns
    -------
    dict
        Study name, storage, finished and pruned trials, the chosen best trial (number,
        value over all its realisations, tuning value, parameters), the mean selection
        bias of the re-scored trials, the executor and the costs.
    """
    wall0, cpu0 = time.perf_counter(), cpu_clock()
    req = StudyRequest.of(
        case,
        profile,
        space,
        ridge_search,
        seed=seed,
        prune=prune,
        trials=trials,
        name=name,
        storage=storage,
        results=results,
    )
    check_int("workers", workers, low=1)
    # The lock first: a second coordinator is refused before any worker starts.
    with coordinate([req]) as (storage,), make_executor(workers, dask) as executor:
        driven = drive({"study": study_driver(req, storage)}, executor, progress, "trials")
    summary = driven.values["study"]
    return {
        **summary,
        **executor.describe(),
        "occupancy": driven.occupancy,
        "wall_s": time.perf_counter() - wall0,
        "cpu_s": cpu_clock() - cpu0,
    }
