"""Optuna studies: the same command gives the same study on any executor, interrupted or not.

Everything runs in the smoke profile (batches of 2 trials, the top 2 re-scored on one
more tuning realisation).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import optuna
import pytest
from optuna.trial import TrialState

from nwnbook.errors import NwnbookError
from nwnbook.pipeline.layout import ResultsLayout
from nwnbook.pipeline.profiles import get_profile
from nwnbook.pipeline.spaces import SPACES, start_params
from nwnbook.pipeline.storage import StudyLock, lock_folder, make_storage
from nwnbook.pipeline.tuning import score_params, study_name, tune
from nwnbook.task import Case

optuna.logging.set_verbosity(optuna.logging.WARNING)
SMOKE = get_profile("smoke")
NONVN = Case("nonvn", 18)
NAME = study_name(NONVN, SMOKE.space, SMOKE)


def _study(root, name: str = NAME):
    store = make_storage(None, ResultsLayout(root, "smoke"))
    return optuna.load_study(study_name=name, storage=store)


def _trials(root, name: str = NAME) -> list[tuple]:
    """What must not depend on how a study was run: number, parameters, value, state."""
    return [(t.number, t.params, t.value, t.state.name) for t in _study(root, name).trials]


def _cli_tune(root, *extra: str) -> list[str]:
    cmd = [sys.executable, "-m", "nwnbook.cli", "tune", "--method", "nonvn", "--tau", "18"]
    return [*cmd, "--profile", "smoke", "--results", str(root), "--quiet", *extra]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """One uninterrupted study of 6 trials (3 batches) in this process, seed 7."""
    root = tmp_path_factory.mktemp("reference")
    summary = tune(NONVN, trials=6, profile="smoke", results=root, seed=7, workers=1)
    return root, summary


def test_a_study_ends_with_exactly_the_requested_finished_trials_in_batches(reference):
    root, summary = reference
    study = _study(root)
    assert summary["finished_trials"] == 6 == len(study.trials)
    assert [t.user_attrs["batch"] for t in study.trials] == [0, 0, 1, 1, 2, 2]
    assert study.trials[0].params == start_params(NONVN, SMOKE, SMOKE.space)


@pytest.mark.parametrize("executor", [{"workers": 2}, {"workers": 2, "dask": "local"}])
def test_the_same_study_comes_out_of_one_worker_two_workers_and_a_dask_cluster(
    tmp_path, reference, executor
):
    root, summary = reference
    other = tune(NONVN, trials=6, profile="smoke", results=tmp_path, seed=7, **executor)
    assert _trials(tmp_path) == _trials(root)
    assert other["best_trial"] == summary["best_trial"]
    assert other["best_params"] == summary["best_params"]
    assert other["slots"] == 2


def test_the_seed_fixes_the_study_and_another_seed_gives_another(tmp_path, reference):
    root, _ = reference
    tune(NONVN, trials=6, profile="smoke", results=tmp_path / "a", seed=7)
    tune(NONVN, trials=6, profile="smoke", results=tmp_path / "b", seed=8)
    assert _trials(tmp_path / "a") == _trials(root)
    same, other = _trials(root), _trials(tmp_path / "b")
    assert other[0] == same[0]  # trial 0 is the defaults, whatever the seed
    assert [t[1] for t in other[1:]] != [t[1] for t in same[1:]]


def test_a_study_continued_to_more_trials_equals_one_run_to_them_at_once(tmp_path, reference):
    root, summary = reference
    first = tune(NONVN, trials=3, profile="smoke", results=tmp_path, seed=7)
    assert first["finished_trials"] == 3  # half a batch: the rest is asked on the rerun
    again = tune(NONVN, trials=6, profile="smoke", results=tmp_path, seed=7)
    assert _trials(tmp_path) == _trials(root)
    assert again["best_trial"] == summary["best_trial"] and again["trials_run_now"] == 3
    assert tune(NONVN, trials=6, profile="smoke", results=tmp_path, seed=7)["trials_run_now"] == 0


def _kill_mid_batch(proc: subprocess.Popen, root: Path, sig: int) -> None:
    """Send ``sig`` once the study holds a finished trial and a running one: a batch
    asked and not yet all told, after at least one trial was."""
    journal = ResultsLayout(root, "smoke").journal
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if journal.exists():
            try:
                states = {t.state.is_finished() for t in _study(root).trials}
            except KeyError:  # not created yet
                states = set()
            if states == {True, False}:
                proc.send_signal(sig)
                return
        time.sleep(0.01)
    pytest.fail("the coordinator never stood in the middle of a batch")


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_a_coordinator_interrupted_mid_batch_resumes_to_the_uninterrupted_study(
    tmp_path, reference, sig
):
    root, summary = reference
    proc = subprocess.Popen(
        _cli_tune(tmp_path, "--trials", "6", "--seed", "7", "--workers", "2"),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    _kill_mid_batch(proc, tmp_path, sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == (-signal.SIGKILL if sig == signal.SIGKILL else 130), err
    interrupted = _study(tmp_path).trials
    again = tune(NONVN, trials=6, profile="smoke", results=tmp_path, seed=7, workers=2)
    assert _trials(tmp_path) == _trials(root)
    assert again["best_trial"] == summary["best_trial"]
    # Nothing told before the interruption was run again.
    finished = sum(t.state.is_finished() for t in interrupted)
    assert again["trials_run_now"] == 6 - finished


def test_a_second_coordinator_is_refused_at_once_naming_the_holder(tmp_path):
    layout = ResultsLayout(tmp_path, "smoke")
    with StudyLock(lock_folder(None, layout), NAME):  # held by this (live) process
        t0 = time.monotonic()
        with pytest.raises(NwnbookError, match=rf"host \S+, pid {os.getpid()}, since 20"):
            tune(NONVN, trials=2, profile="smoke", results=tmp_path)
        assert time.monotonic() - t0 < 10
        proc = subprocess.run(
            _cli_tune(tmp_path, "--trials", "2"), capture_output=True, text=True, timeout=120
        )
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert f"pid {os.getpid()}" in proc.stderr


def test_a_lock_left_by_a_killed_coordinator_is_taken_over(tmp_path):
    folder = lock_folder(None, ResultsLayout(tmp_path, "smoke"))
    hold = (
        "import sys, time\n"
        "from nwnbook.pipeline.storage import StudyLock\n"
        f"StudyLock({str(folder)!r}, {NAME!r}).acquire(); print('held', flush=True)\n"
        "time.sleep(60)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", hold], stdout=subprocess.PIPE)
    assert proc.stdout.readline().strip() == b"held"
    with pytest.raises(NwnbookError, match=f"pid {proc.pid}"):
        tune(NONVN, trials=2, profile="smoke", results=tmp_path)
    proc.kill()
    proc.wait()
    assert tune(NONVN, trials=2, profile="smoke", results=tmp_path)["finished_trials"] == 2


def test_a_study_made_by_the_earlier_unseeded_sampler_is_refused(tmp_path):
    store = make_storage(None, ResultsLayout(tmp_path, "smoke"))
    study = optuna.create_study(study_name=NAME, storage=store, direction="maximize")
    study.optimize(lambda t: t.suggest_float("alpha", 0.1, 2.0), n_trials=1)
    with pytest.raises(NwnbookError, match="earlier nwnbook whose sampler was not reproducible"):
        tune(NONVN, trials=2, profile="smoke", results=tmp_path)


@pytest.mark.parametrize(
    ("other", "field"),
    [({"case": Case("vn", 18)}, "method"), ({"seed": 3}, "seed"), ({"prune": False}, "prune")],
)
def test_a_study_of_another_command_is_refused_naming_what_differs(tmp_path, other, field):
    tune(NONVN, trials=1, profile="smoke", results=tmp_path, name="shared")
    args = {"case": NONVN, "trials": 1, "profile": "smoke", "results": tmp_path, **other}
    with pytest.raises(NwnbookError, match=f"made with {field} = "):
        tune(args.pop("case"), name="shared", **args)


def test_the_best_trial_is_chosen_on_the_tuning_and_the_rescoring_realisations(reference):
    root, summary = reference
    study = _study(root)
    rescore, selection = study.user_attrs["rescore"], study.user_attrs["selection"]
    complete = [t for t in study.trials if t.state == TrialState.COMPLETE]
    top = sorted(complete, key=lambda t: (-t.value, t.number))[: SMOKE.rescore_top]
    assert selection["rescored"] == [t.number for t in top]
    assert set(rescore) == {str(t.number) for t in top}
    means = {}
    for t in top:
        r = rescore[str(t.number)]
        assert r["seeds"] == list(SMOKE.rescore_seeds) == [3]
        assert r["tuning_value"] == t.value  # both scores are kept
        means[t.number] = sum(t.user_attrs["accuracies"] + r["accuracies"]) / 4
    assert selection["best_trial"] == max(means, key=means.get) == summary["best_trial"]
    bias = [t.value - rescore[str(t.number)]["value"] for t in top]
    assert selection["selection_bias"] == pytest.approx(sum(bias) / len(bias))


def test_an_evaluation_of_the_best_trial_takes_the_rescored_choice(reference):
    from nwnbook.pipeline.protocol import resolve_params

    root, summary = reference
    params, base, origin = resolve_params(NONVN, "smoke", "best", results=root)
    assert params == summary["best_params"] and base == "default"
    assert origin["best_trial"] == summary["best_trial"]
    assert origin["rescored"] == _study(root).user_attrs["selection"]["rescored"]


def test_rescoring_realisations_are_tuning_seeds_never_evaluated():
    from nwnbook.pipeline.runs import EVALUATION_SEEDS

    for name in ("smoke", "quick", "paper"):
        p = get_profile(name)
        assert len(p.rescore_seeds) == p.n_rescore_seeds
        assert not set(p.rescore_seeds) & set(p.tuning_seeds)
        assert not set(p.rescore_seeds) & set(EVALUATION_SEEDS)


def test_a_killed_worker_is_reported_and_the_rerun_completes_the_same_study(tmp_path, reference):
    root, summary = reference
    killed: list[int] = []

    def kill_a_worker() -> None:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not killed:
            time.sleep(0.05)
            for stat in Path("/proc").glob("[0-9]*/stat"):
                try:
                    fields = stat.read_text().rsplit(")", 1)[1].split()
                    cmd = (stat.parent / "cmdline").read_bytes()
                except OSError:
                    continue
                if int(fields[1]) == os.getpid() and b"spawn_main" in cmd:
                    os.kill(int(stat.parent.name), signal.SIGKILL)
                    killed.append(int(stat.parent.name))
                    return

    killer = threading.Thread(target=kill_a_worker)
    killer.start()
    with pytest.raises(NwnbookError, match="a worker process died"):
        tune(NONVN, trials=6, profile="smoke", results=tmp_path, seed=7, workers=2)
    killer.join()
    assert killed
    again = tune(NONVN, trials=6, profile="smoke", results=tmp_path, seed=7, workers=2)
    assert _trials(tmp_path) == _trials(root) and again["best_trial"] == summary["best_trial"]


def test_pruning_compares_with_earlier_batches_only_and_is_the_same_on_any_executor(
    tmp_path, monkeypatch
):
    import nwnbook.pipeline.tuning as tuning

    monkeypatch.setattr(tuning, "PRUNE_STARTUP", 1)  # the coordinator decides, in-process
    out = tune(NONVN, trials=8, profile="smoke", results=tmp_path / "a", seed=1)
    tune(NONVN, trials=8, profile="smoke", results=tmp_path / "b", seed=1, workers=2)
    assert _trials(tmp_path / "a") == _trials(tmp_path / "b")
    study = _study(tmp_path / "a")
    states = [t.state for t in study.trials]
    assert out["finished_trials"] == 8 == len(states)
    assert set(states) <= {TrialState.COMPLETE, TrialState.PRUNED}
    assert out["pruned_trials"] == states.count(TrialState.PRUNED) > 0
    for t in study.trials:
        earlier = [e for e in study.trials if e.user_attrs["batch"] < t.user_attrs["batch"]]
        threshold = tuning.prune_thresholds(earlier, SMOKE.n_tuning_seeds - 1, 1)
        steps = sorted(t.intermediate_values)
        if t.state == TrialState.PRUNED:
            assert t.intermediate_values[steps[-1]] < threshold[steps[-1]]
        if threshold is not None:  # every step it passed was at or above its threshold
            passed = steps if t.state == TrialState.COMPLETE else steps[:-1]
            assert all(t.intermediate_values[i] >= threshold[i] for i in passed)


def test_the_best_trial_is_not_read_from_a_study_that_is_not_finished(tmp_path):
    import optuna.distributions as od

    from nwnbook.pipeline.tuning import chosen_trial

    tune(NONVN, trials=2, profile="smoke", results=tmp_path)
    study = _study(tmp_path)
    chosen_trial(study)
    study.add_trial(
        optuna.trial.create_trial(
            state=TrialState.RUNNING,
            params={"alpha": 0.5},
            distributions={"alpha": od.FloatDistribution(0.1, 2.0)},
        )
    )
    with pytest.raises(NwnbookError, match="1 unfinished: it is running, or was interrupted"):
        chosen_trial(study)


def test_a_study_continued_after_its_search_space_changed_is_refused(tmp_path, monkeypatch):
    from nwnbook.pipeline.spaces import Dimension

    tune(NONVN, trials=1, profile="smoke", results=tmp_path)
    dims = list(SPACES["smoke"]["nonvn"])
    dims[1] = Dimension("alpha", 0.1, 3.0)
    monkeypatch.setitem(SPACES["smoke"], "nonvn", tuple(dims))
    with pytest.raises(NwnbookError, match="made with dimensions = "):
        tune(NONVN, trials=2, profile="smoke", results=tmp_path)


def test_a_trial_below_its_threshold_stops_after_its_first_realisation():
    score = score_params(NONVN, {}, SMOKE, thresholds=(2.0, 2.0))
    assert score.pruned and len(score.accuracies) == 1 and len(score.intermediate) == 1
    whole = score_params(NONVN, {}, SMOKE, thresholds=(-2.0, -2.0))
    assert not whole.pruned and len(whole.accuracies) == SMOKE.n_tuning_seeds


@pytest.mark.parametrize(("diverged", "score"), [(False, 0.9), (True, -1.0)])
def test_a_tuning_run_that_diverges_anywhere_in_its_horizon_scores_minus_one(diverged, score):
    from nwnbook.pipeline.tuning import run_score
    from nwnbook.task.experiment import ExperimentConfig, ExperimentResult

    # A divergence after step 100 keeps accuracy_100 but still marks the run diverged
    # (tests/test_experiment.py); the tuning score then ignores accuracy_100.
    metrics = {"diverged": diverged, "diverged_100": False, "accuracy_100": 0.9}
    result = ExperimentResult(ExperimentConfig(), metrics, *[None] * 4)
    assert run_score(result) == score


def test_every_trial_runs_each_tuning_realisation_on_its_own_window_for_the_long_horizon(
    monkeypatch,
):
    from nwnbook.pipeline import tuning

    seen, real = [], tuning.run_ridges

    def fake(config, ridges):
        seen.append(config)
        return real(config, ridges)

    monkeypatch.setattr(tuning, "run_ridges", fake)
    score_params(Case("vn", 18), {}, SMOKE)
    assert [c.network_seed for c in seen] == list(SMOKE.tuning_seeds)
    assert len({c.series_offset for c in seen}) == len(seen)
    assert {c.horizon for c in seen} == {SMOKE.tuning_horizon} == {500}


def test_the_inner_ridge_search_scores_the_best_of_a_plain_loop_over_the_grid():
    from nwnbook.pipeline.spaces import ridge_grid

    params = {"alpha": 0.5, "t_train": 200}
    grid = ridge_grid(NONVN, SMOKE, "smoke")
    score = score_params(NONVN, params, SMOKE, ridges=grid)
    plain = {r: score_params(NONVN, {**params, "ridge": r}, SMOKE).value for r in grid}
    assert score.value == max(plain.values())
    assert plain[score.ridge] == score.value
    assert list(score.ridge_scores) == [plain[r] for r in grid]


def test_a_grid_study_keeps_each_trials_ridge_and_evaluates_it(tmp_path):
    from nwnbook.pipeline.protocol import resolve_params

    case = Case("nonvn", 21)
    out = tune(case, trials=2, profile="smoke", results=tmp_path, ridge_search="grid")
    assert out["study"] == "nonvn-tau21-smoke-ridgegrid-h500-seeded-smoke"
    study = _study(tmp_path, out["study"])
    assert all("ridge" not in t.params and "ridge" in t.user_attrs for t in study.trials)
    params, _, origin = resolve_params(case, "smoke", "best", results=tmp_path, ridge_search="grid")
    best = study.trials[out["best_trial"]]
    assert params["ridge"] == best.user_attrs["ridge"] and origin["ridge_search"] == "grid"


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"method": "lstm"}, "method"),
        ({"space": "huge"}, "space"),
        ({"profile": "fast"}, "profile"),
        ({"ridge_search": "x"}, "ridge_search"),
        ({"trials": 0}, "trials"),
        ({"storage": "postgresql://nobody@127.0.0.1:1/x"}, "cannot be used"),
        ({"storage": "sqlite:///:memory:"}, "in memory"),
        ({"dask": "nowhere"}, "--dask must be a scheduler address"),
    ],
)
def test_bad_configuration_is_refused_clearly(tmp_path, kwargs, message):
    args = {"method": "nonvn", "trials": 1, "profile": "smoke", "results": tmp_path, **kwargs}
    with pytest.raises(ValueError, match=message):
        tune(Case(args.pop("method"), 18), **args)


def test_an_empty_search_space_is_refused(tmp_path, monkeypatch):
    monkeypatch.setitem(SPACES, "empty", {"nonvn": ()})
    with pytest.raises(ValueError, match="empty"):
        tune(NONVN, trials=1, profile="smoke", space="empty", results=tmp_path)


def test_any_mackey_glass_delay_and_any_baseline_can_be_tuned(tmp_path):
    out = tune(Case("nonvn", 17), trials=1, profile="smoke", results=tmp_path)
    assert out["study"] == "nonvn-tau17-smoke-h500-seeded-smoke" and out["finished_trials"] == 1
    out = tune(Case("nvar", 21), trials=2, profile="smoke", results=tmp_path)
    assert {"nvar_delays", "nvar_stride", "ridge"} <= set(out["best_params"])


def _postgres_url() -> str:
    url = os.environ.get("NWNBOOK_TEST_POSTGRES_URL")
    if not url:
        pytest.skip("no PostgreSQL server: set NWNBOOK_TEST_POSTGRES_URL (.ci/run starts one)")
    try:
        import sqlalchemy

        sqlalchemy.create_engine(url).connect().close()
    except Exception as exc:  # driver missing or server unreachable
        pytest.skip(f"PostgreSQL at {url} is not reachable: {exc}")
    return url


def test_a_postgresql_storage_keeps_the_same_study(tmp_path, reference):
    root, _ = reference
    url = _postgres_url()
    name = f"pg-{__import__('uuid').uuid4().hex[:8]}"
    tune(
        NONVN,
        trials=6,
        profile="smoke",
        storage=url,
        name=name,
        seed=7,
        workers=2,
        results=tmp_path,
    )
    study = optuna.load_study(study_name=name, storage=url)
    assert [(t.number, t.params, t.value, t.state.name) for t in study.trials] == _trials(root)
