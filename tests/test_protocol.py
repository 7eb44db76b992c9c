"""The evaluation protocol: evaluate, tables, reproduce (smoke profile)."""

from __future__ import annotations

import json
from dataclasses import replace

import optuna
import pytest

from nwnbook.cli import main
from nwnbook.errors import NwnbookError
from nwnbook.pipeline.layout import ResultsLayout
from nwnbook.pipeline.profiles import get_profile
from nwnbook.pipeline.protocol import evaluate, load_evaluation, reproduce, resolve_params
from nwnbook.pipeline.runs import EVALUATION_SEEDS
from nwnbook.pipeline.spaces import SPACES, start_params
from nwnbook.pipeline.tables import table_markdown, table_rows
from nwnbook.task import BASELINE_CASES, CASES, Case
from nwnbook.task.paper import PAPER_TABLE1
from nwnbook.task.windows import window_start

optuna.logging.set_verbosity(optuna.logging.WARNING)


@pytest.fixture(scope="module")
def smoke_results(tmp_path_factory):
    """One full smoke reproduction (tuning, both sources, tables) shared by the tests."""
    root = tmp_path_factory.mktemp("results")
    reproduce("smoke", workers=2, results=root, progress=False)
    return root


def test_evaluation_uses_fresh_seeds_and_never_the_tuning_ones(tmp_path):
    ev = evaluate(
        Case("nonvn", 18), "smoke", "default", workers=1, results=tmp_path, progress=False
    )
    prof = get_profile("smoke")
    assert ev.seeds == list(EVALUATION_SEEDS[: prof.n_eval_seeds])
    assert not set(ev.seeds) & set(prof.tuning_seeds)
    assert [c.network_seed for c in ev.configs] == ev.seeds
    assert all(c.horizon == 500 for c in ev.configs)


def test_each_evaluation_realisation_predicts_its_own_seeded_window(tmp_path):
    ev = evaluate(
        Case("nonvn", 18), "smoke", "default", workers=1, results=tmp_path, progress=False
    )
    starts = [c.series_offset + c.teacher_inputs for c in ev.configs]
    assert starts == [window_start(s) for s in ev.seeds] and len(set(starts)) == len(starts)
    floors = [r.metrics["floor_mean_accuracy_100"] for r in ev.records]
    assert len(set(floors)) == len(floors)  # the floors now have a spread


def test_several_windows_per_realisation_are_runs_of_their_own(tmp_path):
    prof = replace(get_profile("smoke"), n_windows=2)
    ev = evaluate(Case("vn", 18), prof, "default", workers=1, results=tmp_path, progress=False)
    assert ev.seeds == list(EVALUATION_SEEDS[: prof.n_eval_seeds])
    assert [c.network_seed for c in ev.configs] == [s for s in ev.seeds for _ in range(2)]
    assert len({r.file for r in ev.records}) == ev.summary.n == 2 * len(ev.seeds)
    (row,) = table_rows([ev])
    assert row["windows_per_realisation"] == 2
    assert row["accuracy_100_worst"] == min(r.score for r in ev.records)


def test_the_papers_literal_protocol_is_one_window_for_every_realisation(tmp_path):
    prof = replace(get_profile("smoke"), window_draw="fixed", tuning_horizon=100)
    ev = evaluate(Case("vn", 18), prof, "default", workers=1, results=tmp_path, progress=False)
    assert {c.series_offset for c in ev.configs} == {0}
    assert prof.objective_tag == "h100-fixed"


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"window_draw": "random"}, "window_draw"),
        ({"window_draw": "fixed", "n_windows": 3}, "n_windows"),
        ({"tuning_horizon": 50}, "tuning_horizon"),
    ],
)
def test_bad_protocol_settings_are_refused_by_name(changes, message):
    with pytest.raises(NwnbookError, match=message):
        replace(get_profile("smoke"), **changes)


def test_an_evaluation_is_reused_when_its_configurations_are_unchanged(tmp_path):
    case = Case("vn", 21)
    first = evaluate(case, "smoke", "default", workers=1, results=tmp_path, progress=False)
    again = evaluate(case, "smoke", "default", workers=1, results=tmp_path, progress=False)
    assert not first.reused and again.reused
    assert again == first  # every record, summary and provenance read back as written
    assert load_evaluation(case, "smoke", "default", results=tmp_path).seeds == first.seeds


def test_an_evaluation_records_provenance_and_saves_trajectories(tmp_path):
    ev = evaluate(
        Case("nonvn", 21), "smoke", "default", workers=1, results=tmp_path, progress=False
    )
    info = ev.provenance
    assert {"command", "git_commit", "versions", "date", "wall_s", "cpu_s"} <= set(info)
    assert info["cpu_s"] > 0
    runs = ResultsLayout(tmp_path, "smoke").runs(ev.name)
    assert sorted(p.name for p in runs.iterdir()) == sorted(r.file for r in ev.records)
    run = ev.load_run(ev.records[0], ResultsLayout(tmp_path, "smoke"))
    assert run.config == ev.records[0].config and run.metrics == ev.records[0].metrics


def test_best_params_without_a_study_are_refused_clearly(tmp_path):
    with pytest.raises(ValueError, match="no study"):
        resolve_params(Case("vn", 18), "smoke", "best", results=tmp_path)


def test_an_unknown_source_is_refused(tmp_path):
    with pytest.raises(ValueError, match="source"):
        resolve_params(Case("vn", 18), "smoke", "tuned", results=tmp_path)


def test_a_missing_evaluation_names_the_command_that_makes_it(tmp_path):
    with pytest.raises(ValueError, match="nwnbook evaluate"):
        load_evaluation(Case("vn", 18), "smoke", results=tmp_path)


def test_a_damaged_evaluation_file_is_named_in_the_error(tmp_path):
    path = ResultsLayout(tmp_path, "smoke").evaluation("vn-tau18-best")
    path.parent.mkdir(parents=True)
    path.write_text('{"format": 3, "name": ')
    with pytest.raises(ValueError, match=r"vn-tau18-best\.json"):
        load_evaluation(Case("vn", 18), "smoke", results=tmp_path)


@pytest.mark.parametrize("space", ["paper", "wide", "smoke"])
@pytest.mark.parametrize("case", CASES)
def test_the_first_trial_lies_inside_its_search_space(space, case):
    params = start_params(case, get_profile("quick"), space)
    for d in SPACES[space][case.method]:
        assert d.low <= params[d.name] <= d.high


def test_reproduce_writes_table1_for_every_case_and_source(smoke_results):
    root = smoke_results
    rows = json.loads((root / "smoke" / "table1.json").read_text())["rows"]
    assert {(r["method"], r["tau"], r["source"]) for r in rows} == {
        (c.method, c.tau, s) for c in CASES + BASELINE_CASES for s in ("best", "default")
    }
    text = (root / "smoke" / "table1.md").read_text()
    assert "0.9045 ± 0.0386" in text  # the paper's VN tau 18 value sits beside ours
    assert text.rstrip().endswith("table1.json")  # where the provenance is
    info = json.loads((root / "smoke" / "table1.json").read_text())["provenance"]
    assert info["git_commit"] and info["slots"] == 2 and info["executor"] == "processes"
    assert (root / "smoke" / "table1.csv").read_text().count("\n") == len(rows) + 1


def test_reproduce_writes_the_same_table_bytes_on_one_worker_as_on_two(smoke_results, tmp_path):
    reproduce("smoke", workers=1, results=tmp_path, progress=False)
    for name in ("table1.md", "table1.csv"):
        one, two = (root / "smoke" / name for root in (tmp_path, smoke_results))
        assert one.read_bytes() == two.read_bytes()


def test_reproduce_again_reuses_everything(smoke_results):
    root = smoke_results
    again = reproduce("smoke", workers=2, results=root, progress=False)
    tuned = [s for s in again["steps"] if s["step"].startswith("tune")]
    evaluated = [s for s in again["steps"] if s["step"].startswith("evaluate")]
    assert all(s["trials_run"] == 0 and s["finished_trials"] == 4 for s in tuned)
    assert all(s["reused"] for s in evaluated)
    log = json.loads((root / "smoke" / "reproduce.json").read_text())
    assert len(log["history"]) >= 2


def test_the_best_source_evaluates_the_study_best_trial(smoke_results):
    root = smoke_results
    ev = load_evaluation(Case("vn", 18), "smoke", "best", results=root)
    assert ev.origin["finished_trials"] == 4
    for key, value in ev.params.items():
        assert all(getattr(c, key) == value for c in ev.configs)


def test_table_rows_carry_mean_sd_and_the_paper_values(smoke_results):
    root = smoke_results
    case = Case("nonvn", 21)
    ev = load_evaluation(case, "smoke", "best", results=root)
    (row,) = table_rows([ev])
    acc = [r.score for r in ev.records]
    assert row["accuracy_100_mean"] == pytest.approx(sum(acc) / len(acc))
    assert row["paper_accuracy_100_mean"] == PAPER_TABLE1[case]["accuracy_100"][0]
    assert table_markdown([row]).count("| 21 | non-VN | best |") == 2


def test_cli_evaluate_prints_the_table_and_refuses_a_missing_study(tmp_path, capsys):
    base = ["evaluate", "--method", "vn", "--tau", "18", "--profile", "smoke", "--quiet"]
    assert main([*base, "--results", str(tmp_path), "--params", "default", "--workers", "1"]) == 0
    assert "| 18 | VN | default |" in capsys.readouterr().out
    assert (tmp_path / "smoke" / "table-vn-tau18-default.md").exists()
    assert main([*base, "--results", str(tmp_path / "none")]) == 2
    assert "no study" in capsys.readouterr().err


def test_cli_reproduce_writes_the_tables_and_refuses_an_unknown_profile(tmp_path, capsys):
    args = ["reproduce", "--results", str(tmp_path), "--quiet", "--params", "default"]
    assert main([*args, "--profile", "smoke", "--workers", "1"]) == 0
    assert "| 21 | non-VN | default |" in capsys.readouterr().out
    assert (tmp_path / "smoke" / "table1.md").exists()
    assert main([*args, "--profile", "huge"]) == 2
    assert "profile must be one of" in capsys.readouterr().err


def test_the_median_run_is_the_middle_record_with_its_trajectories(smoke_results):
    ev = load_evaluation(Case("vn", 21), "smoke", "best", results=smoke_results)
    rec = ev.median_record("accuracy_100")
    run = ev.load_run(rec, ResultsLayout(smoke_results, "smoke"))
    accs = sorted(r.score for r in ev.records)
    assert rec.score == accs[(len(accs) - 1) // 2]
    assert run.y_pred.shape == (500,)
