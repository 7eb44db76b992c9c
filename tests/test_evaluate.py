"""Batch runs as typed records, and their summaries."""

from __future__ import annotations

import json

import numpy as np
import pytest

from nwnbook.pipeline.records import RunRecord, Stat, Summary
from nwnbook.pipeline.runs import EVALUATION_SEEDS, EXPLORATION_SEEDS, run_many
from nwnbook.pipeline.tables import write_table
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


def test_tables_are_written_as_csv_and_json(tmp_path):
    write_table([{"method": "vn", "accuracy": 0.9}], tmp_path / "t")
    assert json.loads((tmp_path / "t.json").read_text())[0]["method"] == "vn"
    assert (tmp_path / "t.csv").read_text().splitlines()[0] == "method,accuracy"
