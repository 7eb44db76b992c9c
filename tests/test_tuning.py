"""Optuna studies: exact trial counts, resumption, parallel workers, bad configuration."""

from __future__ import annotations

import optuna
import pytest
from optuna.trial import TrialState

from nwnbook.errors import NwnbookError
from nwnbook.pipeline.layout import ResultsLayout
from nwnbook.pipeline.profiles import get_profile
from nwnbook.pipeline.tuning import SPACES, Dimension, make_storage, tune
from nwnbook.task import Case

optuna.logging.set_verbosity(optuna.logging.WARNING)
LAYOUT = ResultsLayout("results", "smoke")


def _complete(path, name):
    study = optuna.load_study(study_name=name, storage=make_storage(str(path), LAYOUT))
    return study.get_trials(states=(TrialState.COMPLETE,))


def test_a_study_ends_with_exactly_the_requested_finished_trials(tmp_path):
    out = tune(Case("nonvn", 18), trials=3, profile="smoke", storage=str(tmp_path / "s.journal"))
    assert out["finished_trials"] == 3
    assert len(_complete(tmp_path / "s.journal", out["study"])) == 3


def test_rerunning_continues_the_study_and_keeps_finished_trials(tmp_path):
    store = str(tmp_path / "s.journal")
    first = tune(Case("nonvn", 21), trials=2, profile="smoke", storage=store)
    before = {t.number: t.params for t in _complete(tmp_path / "s.journal", first["study"])}
    again = tune(Case("nonvn", 21), trials=4, profile="smoke", storage=store)
    after = {t.number: t.params for t in _complete(tmp_path / "s.journal", again["study"])}
    assert again["finished_trials"] == 4
    assert all(after[n] == p for n, p in before.items())
    assert tune(Case("nonvn", 21), trials=4, profile="smoke", storage=store)["finished_trials"] == 4


def test_two_workers_share_one_study_without_duplicates(tmp_path):
    store = str(tmp_path / "s.journal")
    out = tune(Case("vn", 18), trials=4, profile="smoke", storage=store, workers=2)
    trials = _complete(tmp_path / "s.journal", out["study"])
    assert out["finished_trials"] == 4
    assert len({t.number for t in trials}) == 4
    assert all(
        "accuracies" in t.user_attrs and len(t.user_attrs["accuracies"]) == 3 for t in trials
    )


def test_workers_log_at_the_verbosity_of_the_process_that_started_them(tmp_path, capfd):
    import optuna

    store = str(tmp_path / "s.journal")
    before = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        tune(Case("nonvn", 18), trials=2, profile="smoke", storage=store, workers=2)
    finally:
        optuna.logging.set_verbosity(before)
    assert "Trial" not in capfd.readouterr().err  # no per-trial line from either worker


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"method": "lstm"}, "method"),
        ({"space": "huge"}, "space"),
        ({"profile": "fast"}, "profile"),
        ({"storage": "postgresql://nobody@127.0.0.1:1/x"}, "cannot be used"),
    ],
)
def test_bad_configuration_is_refused_clearly(tmp_path, kwargs, message):
    args = {
        "method": "nonvn",
        "tau": 18,
        "trials": 1,
        "profile": "smoke",
        "storage": str(tmp_path / "s.journal"),
        **kwargs,
    }
    with pytest.raises(ValueError, match=message):
        tune(Case(args.pop("method"), args.pop("tau")), **args)


def test_any_mackey_glass_delay_can_be_tuned(tmp_path):
    out = tune(Case("nonvn", 17), trials=1, profile="smoke", storage=str(tmp_path / "s.j"))
    assert out["study"] == "nonvn-tau17-smoke-h500-seeded-smoke" and out["finished_trials"] == 1


def test_an_empty_search_space_is_refused(tmp_path, monkeypatch):
    monkeypatch.setitem(SPACES, "empty", {"nonvn": ()})
    with pytest.raises(ValueError, match="empty"):
        tune(
            Case("nonvn", 18),
            trials=1,
            profile="smoke",
            space="empty",
            storage=str(tmp_path / "s.journal"),
        )


def test_a_dimension_needs_a_valid_range():
    with pytest.raises(ValueError, match="alpha"):
        Dimension("alpha", 1.0, 0.5)
    with pytest.raises(ValueError, match="ridge"):
        Dimension("ridge", 0.0, 1.0, log=True)


def test_search_spaces_follow_the_paper():
    vn = {d.name: d for d in SPACES["paper"]["vn"]}
    nonvn = {d.name: d for d in SPACES["paper"]["nonvn"]}
    assert (vn["ridge"].low, vn["ridge"].high, vn["ridge"].log) == (1e-6, 1.0, True)
    assert (vn["alpha"].low, vn["alpha"].high) == (0.005, 2.0)
    assert (vn["period"].low, vn["period"].high) == (0.05, 1.0)
    assert (nonvn["t_train"].low, nonvn["t_train"].high) == (20_000, 40_000)
    assert (nonvn["alpha"].low, nonvn["alpha"].high) == (0.04, 0.7)


def test_a_killed_worker_loses_no_finished_trial_and_a_rerun_reaches_the_count(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    store = tmp_path / "s.journal"
    cmd = [
        sys.executable,
        "-m",
        "nwnbook.cli",
        "tune",
        "--method",
        "nonvn",
        "--tau",
        "18",
        "--profile",
        "smoke",
        "--trials",
        "8",
        "--storage",
        str(store),
        "--study",
        "k",
    ]
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env={**os.environ, "OPENBLAS_NUM_THREADS": "1"},
    )
    deadline = time.time() + 120
    finished: list = []
    while time.time() < deadline and len(finished) < 2:
        time.sleep(0.1)
        if store.exists():
            finished = _complete(store, "k")
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the worker ended before it was killed"
    assert 2 <= len(finished) < 12
    before = {t.number: t.params for t in _complete(store, "k")}
    out = tune(Case("nonvn", 18), trials=12, profile="smoke", storage=str(store), name="k")
    after = {t.number: t.params for t in _complete(store, "k")}
    assert out["finished_trials"] == 12
    assert all(after[n] == p for n, p in before.items())


def _postgres_url() -> str:
    import os

    url = os.environ.get("NWNBOOK_TEST_POSTGRES_URL")
    if not url:
        pytest.skip("no PostgreSQL server: set NWNBOOK_TEST_POSTGRES_URL (.ci/run starts one)")
    try:
        import sqlalchemy

        sqlalchemy.create_engine(url).connect().close()
    except Exception as exc:  # driver missing or server unreachable
        pytest.skip(f"PostgreSQL at {url} is not reachable: {exc}")
    return url


def test_two_workers_share_a_postgresql_study():
    url = _postgres_url()
    name = f"pg-{__import__('uuid').uuid4().hex[:8]}"
    out = tune(Case("nonvn", 18), trials=4, profile="smoke", storage=url, name=name, workers=2)
    study = optuna.load_study(study_name=name, storage=url)
    numbers = [t.number for t in study.get_trials(states=(TrialState.COMPLETE,))]
    assert out["finished_trials"] == 4 and sorted(numbers) == list(range(4))


class _PruningTrial:
    """A stand-in for an Optuna trial whose pruner always says stop."""

    def __init__(self):
        self.reported, self.user_attrs = [], {}

    def report(self, value, step):
        self.reported.append((step, value))

    def should_prune(self):
        return True

    def set_user_attr(self, key, value):
        self.user_attrs[key] = value


def test_a_pruned_trial_stops_after_its_first_realisation_and_keeps_its_result():
    from nwnbook.pipeline.tuning import objective

    trial = _PruningTrial()
    with pytest.raises(optuna.TrialPruned):
        objective(Case("nonvn", 18), {}, get_profile("smoke"), trial=trial)
    assert [step for step, _ in trial.reported] == [0]
    assert len(trial.user_attrs["accuracies"]) == 1


@pytest.mark.parametrize(("diverged", "score"), [(False, 0.9), (True, -1.0)])
def test_a_tuning_run_that_diverges_anywhere_in_its_horizon_scores_minus_one(diverged, score):
    from nwnbook.pipeline.tuning import run_score
    from nwnbook.task.experiment import ExperimentConfig, ExperimentResult

    # A divergence after step 100 keeps accuracy_100 but still marks the run diverged
    # (tests/test_experiment.py); the tuning score then ignores accuracy_100.
    metrics = {"diverged": diverged, "diverged_100": False, "accuracy_100": 0.9}
    result = ExperimentResult(ExperimentConfig(), metrics, *[None] * 4)
    assert run_score(result) == score


def test_the_objective_runs_each_tuning_realisation_on_its_own_window_for_the_long_horizon(
    monkeypatch,
):
    from nwnbook.pipeline import tuning

    seen, real = [], tuning.run_ridges

    def fake(config, ridges):
        seen.append(config)
        return real(config, ridges)

    monkeypatch.setattr(tuning, "run_ridges", fake)
    prof = get_profile("smoke")
    tuning.objective(Case("vn", 18), {}, prof)
    assert [c.network_seed for c in seen] == list(prof.tuning_seeds)
    assert len({c.series_offset for c in seen}) == len(seen)
    assert {c.horizon for c in seen} == {prof.tuning_horizon} == {500}


def test_pruned_trials_count_towards_the_budget(tmp_path, monkeypatch):
    import nwnbook.pipeline.tuning as tuning

    monkeypatch.setattr(tuning, "PRUNE_STARTUP", 1)
    store = str(tmp_path / "s.journal")
    out = tune(Case("nonvn", 18), trials=6, profile="smoke", storage=store, name="p")
    study = optuna.load_study(study_name="p", storage=make_storage(store, LAYOUT))
    states = [t.state for t in study.trials]
    assert out["finished_trials"] == 6 == len(states)
    assert set(states) <= {TrialState.COMPLETE, TrialState.PRUNED}
    assert out["pruned_trials"] == states.count(TrialState.PRUNED)


def test_the_ridge_grid_spans_the_space_and_holds_the_defaults_ridge():
    from nwnbook.pipeline.tuning import ridge_grid

    case, prof = Case("vn", 18), get_profile("quick")
    grid = ridge_grid(case, prof, "wide")
    (dim,) = [d for d in SPACES["wide"]["vn"] if d.name == "ridge"]
    assert grid[0] == pytest.approx(dim.low) and grid[-1] == pytest.approx(dim.high)
    assert prof.configure(case).ridge in grid and grid == sorted(grid)


def test_the_inner_ridge_search_scores_the_best_of_a_plain_loop_over_the_grid():
    from nwnbook.pipeline.tuning import objective, ridge_grid

    case, prof = Case("nonvn", 18), get_profile("smoke")
    params = {"alpha": 0.5, "t_train": 200}
    grid = ridge_grid(case, prof, "smoke")
    value, info = objective(case, params, prof, ridges=grid)
    plain = {r: objective(case, {**params, "ridge": r}, prof)[0] for r in grid}
    assert value == max(plain.values())
    assert plain[info["ridge"]] == value
    assert info["ridge_scores"] == [plain[r] for r in grid]


def test_a_grid_study_keeps_each_trials_ridge_and_evaluates_it(tmp_path):
    from nwnbook.pipeline.protocol import resolve_params

    out = tune(Case("nonvn", 21), trials=2, profile="smoke", results=tmp_path, ridge_search="grid")
    assert (
        out["study"] == "nonvn-tau21-smoke-ridgegrid-h500-seeded-smoke"
        and out["ridge_search"] == "grid"
    )
    study = optuna.load_study(
        study_name=out["study"], storage=make_storage(None, ResultsLayout(tmp_path, "smoke"))
    )
    assert all("ridge" not in t.params and "ridge" in t.user_attrs for t in study.trials)
    params, _, origin = resolve_params(
        Case("nonvn", 21), "smoke", "best", results=tmp_path, ridge_search="grid"
    )
    assert params["ridge"] == study.best_trial.user_attrs["ridge"]
    assert origin["ridge_search"] == "grid"


def test_an_unknown_ridge_search_is_refused(tmp_path):
    with pytest.raises(ValueError, match="ridge_search"):
        tune(Case("nonvn", 18), trials=1, profile="smoke", results=tmp_path, ridge_search="x")


def _dead_identity() -> dict:
    """A worker identity of this host whose process has exited."""
    import subprocess
    import sys

    from nwnbook.pipeline.workers import worker_identity

    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return {**worker_identity(), "pid": proc.pid}


def _interrupted_first_trial(store: str, case: Case) -> str:
    """A study whose first trial (the defaults) was left RUNNING by a dead process."""
    from nwnbook.pipeline.tuning import _searched, start_params, study_name

    prof = get_profile("smoke")
    name = study_name(case, prof.space, prof)
    study = optuna.create_study(
        study_name=name, storage=make_storage(store, LAYOUT), direction="maximize"
    )
    study.enqueue_trial(start_params(case, prof, prof.space))
    trial = study.ask()
    for d in _searched(prof.space, case.method, "tpe"):
        d.suggest(trial)
    trial.set_user_attr("worker", _dead_identity())
    return name


def test_a_first_trial_killed_while_running_is_run_again(tmp_path):
    from nwnbook.pipeline.tuning import start_params

    store = str(tmp_path / "s.journal")
    case = Case("nonvn", 18)
    name = _interrupted_first_trial(store, case)
    out = tune(case, trials=2, profile="smoke", storage=store)
    study = optuna.load_study(study_name=name, storage=make_storage(store, LAYOUT))
    assert out["recovered"]["failed"] == [0]
    assert study.trials[0].state == TrialState.FAIL
    start = start_params(case, get_profile("smoke"), "smoke")
    retried = [t for t in _complete(tmp_path / "s.journal", name) if t.params == start]
    assert len(retried) == 1 and retried[0].user_attrs["retry_of"] == 0
    assert out["best_value"] >= retried[0].value


def test_a_failed_first_trial_has_the_defaults_queued_again(tmp_path):
    from nwnbook.pipeline.tuning import start_params

    store = str(tmp_path / "s.journal")
    case = Case("nonvn", 21)
    name = _interrupted_first_trial(store, case)
    study = optuna.load_study(study_name=name, storage=make_storage(store, LAYOUT))
    study.tell(0, state=TrialState.FAIL)  # what Ctrl-C leaves
    tune(case, trials=2, profile="smoke", storage=store)
    start = start_params(case, get_profile("smoke"), "smoke")
    assert [t.params for t in _complete(tmp_path / "s.journal", name)].count(start) == 1


def test_a_killed_worker_is_reported_and_the_rerun_completes(tmp_path):
    import os
    import signal
    import threading
    import time

    from nwnbook.errors import NwnbookError

    store = str(tmp_path / "s.journal")
    case = Case("vn", 18)
    killed = []

    def kill_first_running_worker():
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not killed:
            time.sleep(0.2)
            try:
                study = optuna.load_study(
                    study_name="vn-tau18-smoke-h500-seeded-smoke",
                    storage=make_storage(store, LAYOUT),
                )
            except KeyError:
                continue
            for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
                if "worker" in t.user_attrs:
                    os.kill(t.user_attrs["worker"]["pid"], signal.SIGKILL)
                    killed.append(t.number)
                    return

    killer = threading.Thread(target=kill_first_running_worker)
    killer.start()
    with pytest.raises(NwnbookError, match=r"holds \d of 6 finished trials \(worker \d exited"):
        tune(case, trials=6, profile="smoke", storage=store, workers=2)
    killer.join()
    out = tune(case, trials=6, profile="smoke", storage=store, workers=2)
    assert out["finished_trials"] == 6 and out["recovered"]["failed"] == killed


def test_two_processes_on_one_study_never_repeat_a_parameter_set(tmp_path):
    import subprocess
    import sys

    from nwnbook.pipeline.tuning import start_params

    cmd = [sys.executable, "-m", "nwnbook.cli", "tune", "--method", "nonvn", "--tau", "18"]
    cmd += ["--profile", "smoke", "--trials", "12", "--workers", "1", "--results", str(tmp_path)]
    procs = [subprocess.Popen(cmd, stdout=subprocess.DEVNULL) for _ in range(2)]
    assert [p.wait(timeout=600) for p in procs] == [0, 0]
    store = tmp_path / "smoke" / "optuna.journal"
    study = optuna.load_study(
        study_name="nonvn-tau18-smoke-h500-seeded-smoke", storage=make_storage(str(store), LAYOUT)
    )
    finished = study.get_trials(states=(TrialState.COMPLETE, TrialState.PRUNED))
    params = [tuple(sorted(t.params.items())) for t in finished]
    assert 12 <= len(finished) <= 13  # each extra process may overshoot by one
    assert len(set(params)) == len(params)
    assert finished[0].number == 0 and finished[0].user_attrs.get("retry_of") is None
    start = start_params(Case("nonvn", 18), get_profile("smoke"), "smoke")
    assert finished[0].params == start


def test_database_storages_fail_and_retry_trials_whose_process_died(tmp_path):
    from nwnbook.pipeline.tuning import HEARTBEAT_S

    store = make_storage(f"sqlite:///{tmp_path / 's.db'}", LAYOUT)
    assert store.get_heartbeat_interval() == HEARTBEAT_S
    assert store.get_heartbeat_stale_trial_callback() is not None


def test_a_baseline_is_tuned_through_the_same_objective(tmp_path):
    out = tune(Case("nvar", 21), trials=2, profile="smoke", storage=str(tmp_path / "s.j"))
    assert out["study"] == "nvar-tau21-smoke-h500-seeded-smoke" and out["finished_trials"] == 2
    assert {"nvar_delays", "nvar_stride", "ridge"} <= set(out["best_params"])


def test_the_paper_space_has_no_baselines(tmp_path):
    with pytest.raises(NwnbookError, match="empty for method 'esn'"):
        tune(Case("esn", 18), trials=1, profile="smoke", space="paper", storage=str(tmp_path / "s"))
