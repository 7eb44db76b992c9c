"""Choosing a non-VN readout subset: each criterion picks what it says, from training rows only."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from nwnbook.errors import NwnbookError
from nwnbook.model.electrodes import choose_electrodes, free_nodes
from nwnbook.model.network import NanowireNetwork
from nwnbook.pipeline.beyond import run_study, study_profile, study_ridge_search
from nwnbook.pipeline.profiles import get_profile
from nwnbook.task.experiment import ExperimentConfig, run_experiment
from nwnbook.task.readout import select_readout_nodes
from nwnbook.task.reservoirs import NanowireReservoir
from nwnbook.task.selection import SELECTIONS, input_hops, select_columns

SMALL = {"n_nodes": 60, "n_inputs": 5, "t_train": 300, "washout": 50, "horizon": 500}
RNG = np.random.default_rng(7)
X = RNG.normal(size=(300, 12))


def test_random_choice_is_the_seeded_readout_node_choice():
    candidates = np.arange(100, 112)
    chosen = select_columns("random", 5, X, seed=4)
    np.testing.assert_array_equal(candidates[chosen], select_readout_nodes(candidates, 5, 4))


def test_far_picks_the_most_hops_with_ties_in_a_seeded_order():
    hops = np.array([1, 3, 2, 3, 1, 3, 2, 1, 1, 1, 1, 1])
    chosen = select_columns("far", 4, X, hops=hops, seed=0)
    assert set(chosen) >= {1, 3, 5} and hops[chosen].tolist().count(2) == 1
    np.testing.assert_array_equal(chosen, select_columns("far", 4, X, hops=hops, seed=0))


def test_variance_picks_the_most_active_columns():
    x = X * np.arange(1, 13)
    np.testing.assert_array_equal(select_columns("variance", 3, x), [9, 10, 11])


def test_decorrelated_never_takes_a_copy_before_a_new_direction():
    x = np.column_stack([X[:, 0], X[:, 0] * 2.0 + 1.0, X[:, 1], X[:, 2]])
    chosen = select_columns("decorrelated", 3, x)
    assert {2, 3} <= set(chosen) and len(set(chosen) & {0, 1}) == 1


def test_greedy_finds_the_regressors_of_the_target_and_skips_collinear_copies():
    x = np.column_stack([X, X[:, 4] * 3.0])  # column 12 is column 4 again
    r = 2.0 * X[:, 4] - X[:, 1] + 0.5 * X[:, 9]
    chosen = select_columns("greedy", 3, x, r)
    np.testing.assert_array_equal(chosen, [1, 9, 12] if 12 in chosen else [1, 4, 9])


def test_greedy_fills_up_when_fewer_columns_are_independent():
    x = np.column_stack([X[:, 0]] * 4)
    chosen = select_columns("greedy", 3, x, X[:, 0])
    assert chosen.size == len(set(chosen)) == 3


@pytest.mark.parametrize(
    "args, message",
    [
        (("best", 2, X), "nonvn_select must be one of"),
        (("random", 0, X), "1 to 12"),
        (("random", 13, X), "1 to 12"),
        (("greedy", 2, X), "needs the 300 training targets"),
        (("far", 2, X), "needs the hops of the 12"),
        (("variance", 2, X[0]), r"shape \(N, F\)"),
    ],
)
def test_bad_selection_arguments_are_refused(args, message):
    with pytest.raises(NwnbookError, match=message):
        select_columns(*args)


def test_input_hops_count_junctions_to_the_nearest_input():
    path = NanowireNetwork.from_edges(np.array([[0, 1], [1, 2], [2, 3], [3, 4]]), 5)
    np.testing.assert_array_equal(input_hops(path, np.array([0, 4])), [0, 1, 2, 1, 0])


@pytest.mark.parametrize(
    "fields, message",
    [
        ({"nonvn_select": "greedy"}, "and nonvn_nodes"),
        ({"nonvn_select": "best", "nonvn_nodes": 5}, "nonvn_select must be one of"),
        ({"method": "vn", "nonvn_select": "far", "nonvn_nodes": 5}, "method='nonvn'"),
    ],
)
def test_bad_selection_configurations_are_refused(fields, message):
    with pytest.raises(NwnbookError, match=message):
        ExperimentConfig(**{"method": "nonvn", "series": 18, **SMALL, **fields})


def test_random_subset_reads_the_seeded_choice_of_free_nodes():
    cfg = ExperimentConfig("nonvn", 18, nonvn_nodes=7, electrode_seed=3, **SMALL)
    res = NanowireReservoir(cfg)
    res.choose_features(RNG.normal(size=(300, res.nodes.size)), X[:, 0])
    inputs, ground = choose_electrodes(60, 5, 3, 1)
    expected = select_readout_nodes(free_nodes(60, inputs, ground), 7, seed=3)
    np.testing.assert_array_equal(res.nodes, expected)


@pytest.mark.parametrize("criterion", SELECTIONS)
def test_a_chosen_subset_is_what_the_closed_loop_reads(criterion):
    cfg = ExperimentConfig("nonvn", 18, nonvn_nodes=8, nonvn_select=criterion, **SMALL)
    res = NanowireReservoir(cfg)
    columns = res.choose_features(RNG.normal(size=(300, res.nodes.size)), X[:, 0])
    assert res.record.nodes == tuple(res.nodes) and len(res.nodes) == len(columns) == 8
    run = run_experiment(cfg)
    assert run.info["readout_nodes"] == run.info["n_features"] == 8
    assert len(set(run.info["readout_node_ids"])) == 8 and run.info["readout_mean_hops"] >= 1.0


def test_greedy_subset_sees_the_training_rows_only():
    """Another series after the teacher-forced part leaves the choice alone."""
    cfg = ExperimentConfig("nonvn", 18, nonvn_nodes=8, nonvn_select="greedy", **SMALL)
    train_end = cfg.teacher_inputs - 1  # the last teacher-forced input starts the loop
    series = cfg.series.generate(cfg.teacher_inputs + 10_000)

    class Altered(type(cfg.series)):
        def generate(self, n):
            y = series[:n].copy()
            y[train_end + 1 :] = y[train_end + 1 :][::-1]
            return y

    altered = run_experiment(replace(cfg, series=Altered(tau=18)))
    plain = run_experiment(cfg)
    assert altered.info["readout_node_ids"] == plain.info["readout_node_ids"]
    assert not np.array_equal(altered.y_true, plain.y_true)


def test_study_profile_is_a_named_budget_of_its_own():
    p = study_profile(get_profile("paper"), 5000)
    assert (p.name, p.trials, p.space, p.n_nodes, p.n_eval_seeds) == (
        "paper-study-n5000",
        12,
        "lean",
        5000,
        10,
    )
    assert study_profile(get_profile("smoke")).space == "smoke"
    assert [study_ridge_search(m) for m in ("vn", "nonvn", "esn")] == ["tpe", "grid", "grid"]


def test_readout_study_writes_rows_with_provenance(tmp_path):
    found, path = run_study("readout", get_profile("smoke"), tmp_path, workers=1)
    record = json.loads(path.read_text())
    keys = {(r["criterion"], r["readout_nodes"]) for r in record["rows"]}
    assert keys == set(found) and ("random", None) in keys and ("greedy", 5) in keys
    assert record["provenance"]["parameters"]["study"] == "readout"
    assert path.with_suffix(".csv").exists()
    again, _ = run_study("readout", get_profile("smoke"), tmp_path, workers=1)
    assert all(ev.reused for ev in again.values())  # a rerun reads the evaluations back
