"""Batch runs as typed records, and their summaries."""

from __future__ import annotations

import json

import numpy as np
import pytest

from nwnbook.errors import NwnbookError
from nwnbook.pipeline.layout import ResultsLayout
from nwnbook.pipeline.protocol import EvaluationPlan, run_cached
from nwnbook.pipeline.records import RunRecord, Stat, Summary
from nwnbook.pipeline.runs import EVALUATION_SEEDS, EXPLORATION_SEEDS, run_many
from nwnbook.pipeline.tables import write_table
from nwnbook.task import Case
from nwnbook.task.experiment import ExperimentConfig

CFG = ExperimentConfig("nonvn", 18, n_nodes=40, n_inputs=4, t_train=100, washout=20, horizon=120)


def _record(metrics: dict) -> RunRecord:
    return RunRecord(CFG, metrics, wall_s=1.0, cpu_s=1.0, solver="chol32", on_fraction_end=0.5)


def test_exploration_and_evaluation_seeds_never_overlap():
    assert not set(EXPLORATION_SEEDS) & set(EVALUATION_SEEDS)


def test_summary_reports_mean_sd_and_divergence_count():
    recs = [
        _record({"accuracy_100": a, "diverged": d, "diverged_100": d})
        for a, d in [(0.8, False), (0.9, False), (-1.0, True)]
    ]
    s = Summary.of(recs)
    assert s.n == 3 and s.diverged == 1
    assert s["accuracy_100"].mean == pytest.approx(np.mean([0.8, 0.9, -1.0]))
    assert s.score.sd == pytest.approx(np.std([0.8, 0.9, -1.0], ddof=1))
    assert s.score_non_diverged.mean == pytest.approx(0.85)
    assert s.score_non_diverged.n == 2


def test_a_late_divergence_keeps_its_run_in_the_non_diverged_score():
    recs = [_record({"accuracy_100": 0.9, "diverged": True, "diverged_100": False})]
    assert Summary.of(recs).score_non_diverged.n == 1


def test_summaries_and_records_round_trip_through_json():
    recs = [_record({"accuracy_100": a, "diverged": False}) for a in (0.7, 0.8)]
    s = Summary.of(recs)
    assert Summary.from_json(json.loads(json.dumps(s.to_json()))) == s
    assert RunRecord.from_json(json.loads(json.dumps(recs[0].to_json()))) == recs[0]


def test_a_statistic_of_one_value_has_zero_spread():
    assert Stat.of([0.5]).sd == 0.0


def test_run_many_inline_matches_the_configurations():
    recs = run_many([CFG.with_seed(1), CFG.with_seed(2)], workers=1, progress=False)
    assert [r.config.network_seed for r in recs] == [1, 2]
    assert all(np.isfinite(r.score) for r in recs)


def test_runs_give_the_same_metrics_in_this_process_and_in_a_pool_of_workers():
    configs = [CFG.with_seed(1), CFG.with_seed(2), CFG.with_seed(3)]
    inline = run_many(configs, workers=1, progress=False)
    pooled = run_many(configs, workers=2, progress=False)
    assert [r.metrics for r in pooled] == [r.metrics for r in inline]


def _plan(name: str, seeds: tuple[int, ...]) -> EvaluationPlan:
    return EvaluationPlan(name, Case("nonvn", 18), tuple(CFG.with_seed(s) for s in seeds), "t")


def test_evaluations_in_one_pool_hold_the_runs_each_would_have_alone(tmp_path):
    pooled = run_cached(
        [_plan("a", (1, 2)), _plan("b", (3,))], ResultsLayout(tmp_path, "p"), 2, False
    )
    alone = run_cached([_plan("b", (3,))], ResultsLayout(tmp_path, "q"), 1, False)[0]
    a, b = pooled
    assert [r.config.network_seed for r in a.records] == [1, 2]
    assert b.records[0].metrics == alone.records[0].metrics
    assert b.provenance["pooled_with"] == ["a"] and alone.provenance["pooled_with"] == []
    layout = ResultsLayout(tmp_path, "p")
    assert layout.runs("a").is_dir() and layout.runs("b").is_dir()


def test_an_evaluation_asked_for_twice_in_one_call_runs_once(tmp_path):
    twice = run_cached([_plan("a", (1,)), _plan("a", (1,))], ResultsLayout(tmp_path, "p"), 1, False)
    assert twice[0] is twice[1]
    again = run_cached([_plan("a", (1,))], ResultsLayout(tmp_path, "p"), 1, False)[0]
    assert again.reused and again.records == twice[0].records


def test_two_evaluations_of_one_name_with_different_runs_are_refused(tmp_path):
    with pytest.raises(NwnbookError, match="two evaluations named 'a' hold different runs"):
        run_cached([_plan("a", (1,)), _plan("a", (2,))], ResultsLayout(tmp_path, "p"), 1, False)


def test_tables_are_written_as_csv_and_json(tmp_path):
    write_table([{"method": "vn", "accuracy": 0.9}], tmp_path / "t")
    assert json.loads((tmp_path / "t.json").read_text())[0]["method"] == "vn"
    assert (tmp_path / "t.csv").read_text().splitlines()[0] == "method,accuracy"


def test_a_run_another_evaluation_holds_is_copied_not_run_again(tmp_path):
    layout = ResultsLayout(tmp_path, "p")
    first = run_cached([_plan("a", (1, 2))], layout, 1, False)[0]
    wider = run_cached([_plan("b", (2, 3))], layout, 1, False)[0]
    assert wider.provenance["runs_reused"] == 1
    assert wider.records[0] == first.records[1]
    assert not wider.damaged_runs(layout)  # the copied file sits in b's own folder


def test_running_no_configuration_returns_no_record():
    assert run_many([], workers=2) == []


def test_a_run_asked_for_by_two_new_evaluations_is_computed_once(tmp_path):
    layout = ResultsLayout(tmp_path, "p")
    a, b = run_cached([_plan("a", (1, 2)), _plan("b", (2,))], layout, 1, False)
    assert b.records[0] == a.records[1] and b.provenance["runs_reused"] == 1
    assert b.provenance["cpu_s"] == 0.0 and not b.damaged_runs(layout)


def test_an_evaluation_plan_holds_its_runs_as_a_tuple():
    configs = [CFG.with_seed(1)]
    plan = EvaluationPlan("a", Case("nonvn", 18), configs, "t")
    assert plan == EvaluationPlan("a", Case("nonvn", 18), tuple(configs), "t")


def test_evaluations_that_swap_runs_copy_each_from_the_others_old_file(tmp_path):
    from dataclasses import replace

    layout = ResultsLayout(tmp_path, "p")
    slow, fast = replace(CFG, alpha=0.3), replace(CFG, alpha=0.5)

    def plan(name, cfg):
        return EvaluationPlan(name, Case("nonvn", 18), (cfg,), "t")

    run_cached([plan("a", slow), plan("b", fast)], layout, 1, False)
    # Same run file names, swapped configurations: each copy's source is the other's file.
    a, b = run_cached([plan("a", fast), plan("b", slow)], layout, 1, False)
    assert a.provenance["runs_reused"] == b.provenance["runs_reused"] == 1
    assert not a.damaged_runs(layout) and not b.damaged_runs(layout)
    assert a.load_run(a.records[0], layout).config.alpha == 0.5
