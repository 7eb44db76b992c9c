"""Batch runs and their summaries."""

from __future__ import annotations

import json

import numpy as np
import pytest

from nwnbook.pipeline.runs import EVALUATION_SEEDS, EXPLORATION_SEEDS, run_many, summarise, write_table
from nwnbook.task.experiment import ExperimentConfig


def test_exploration_and_evaluation_seeds_never_overlap():
    assert not set(EXPLORATION_SEEDS) & set(EVALUATION_SEEDS)


def test_summary_reports_mean_sd_and_divergence_count():
    recs = [
        {"metrics": {"accuracy_100": a, "diverged": d}}
        for a, d in [(0.8, False), (0.9, False), (-1.0, True)]
    ]
    s = summarise(recs)
    assert s["n"] == 3 and s["diverged"] == 1
    assert s["accuracy_100"]["mean"] == pytest.approx(np.mean([0.8, 0.9, -1.0]))
    assert s["accuracy_100"]["sd"] == pytest.approx(np.std([0.8, 0.9, -1.0], ddof=1))
    assert s["accuracy_100_non_diverged"]["mean"] == pytest.approx(0.85)
    assert s["accuracy_100_non_diverged"]["n"] == 2


def test_run_many_inline_matches_the_configurations():
    base = ExperimentConfig(
        "nonvn", 18, n_nodes=40, n_inputs=4, t_train=100, washout=20, horizon=120
    )
    recs = run_many([base.with_seed(1), base.with_seed(2)], workers=1, progress=False)
    assert [r["config"]["network_seed"] for r in recs] == [1, 2]
    assert all("accuracy_100" in r["metrics"] for r in recs)


def test_tables_are_written_as_csv_and_json(tmp_path):
    write_table([{"method": "vn", "accuracy": 0.9}], tmp_path / "t")
    assert json.loads((tmp_path / "t.json").read_text())[0]["method"] == "vn"
    assert (tmp_path / "t.csv").read_text().splitlines()[0] == "method,accuracy"
