"""The ``nwnbook`` command line."""

from __future__ import annotations

import json

import numpy as np
import pytest

from nwnbook.cli import main
from nwnbook.model.laplacian import kcl_residual
from nwnbook.task.flows import Rossler


def test_network_prints_json_statistics(capsys, tmp_path):
    assert (
        main(
            ["network", "--nodes", "60", "--seed", "1", "--json", "--out", str(tmp_path / "n.npz")]
        )
        == 0
    )
    info = json.loads(capsys.readouterr().out)
    assert info["nodes"] == 60 and info["seed"] == 1
    assert {"edges", "degree_mean", "degree_sd", "degree_min", "degree_max"} <= set(info)
    assert (tmp_path / "n.npz").exists()


def test_simulate_writes_a_file_that_rechecks_kirchhoff(tmp_path, capsys):
    out = tmp_path / "run.npz"
    assert (
        main(
            [
                "simulate",
                "--nodes",
                "60",
                "--seed",
                "1",
                "--steps",
                "30",
                "--inputs",
                "5",
                "--out",
                str(out),
                "--quiet",
            ]
        )
        == 0
    )
    capsys.readouterr()
    with np.load(out) as f:
        assert f["node_voltages"].shape == (30, 60)
        assert f["conductance"].shape == (30, f["edges"].shape[0])
        assert f["electrode_voltages"].shape == (30, 5)
        free = np.setdiff1d(np.arange(60), f["electrodes"])
        residual = kcl_residual(f["node_voltages"], f["conductance"], f["edges"], free)
        assert np.abs(residual).max() < 1e-12
        params = json.loads(str(f["params_json"]))
        assert params["parameters"]["dt_s"] == 0.05 and "git_commit" in params


def test_bad_arguments_exit_with_a_clear_message(capsys):
    assert main(["simulate", "--nodes", "60", "--inputs", "70", "--quiet"]) == 2
    assert "n_inputs + n_ground must be < n_nodes=60" in capsys.readouterr().err


def test_predict_prints_metrics_configuration_and_provenance(tmp_path, capsys):
    out = tmp_path / "pred.npz"
    args = [
        "predict",
        "--method",
        "nonvn",
        "--tau",
        "18",
        "--seed",
        "2",
        "--n-nodes",
        "60",
        "--t-train",
        "200",
        "--washout",
        "30",
        "--horizon",
        "500",
        "--json",
        "--quiet",
        "--out",
        str(out),
    ]
    assert main(args) == 0
    rec = json.loads(capsys.readouterr().out)
    assert {
        "accuracy_100",
        "nrmse_500",
        "js_500",
        "train_accuracy",
        "valid_steps",
        "diverged",
    } <= set(rec["metrics"])
    assert rec["config"]["network_seed"] == 2 and rec["config"]["t_train"] == 200
    assert rec["info"]["wall_s"] > 0 and "git_commit" in rec["provenance"]
    with np.load(out) as f:
        assert f["y_true"].shape == f["y_pred"].shape == (500,)


def test_predict_refuses_bad_overrides(capsys):
    assert main(["predict", "--alpha", "-2", "--quiet"]) == 2
    assert "alpha" in capsys.readouterr().err


def test_tune_runs_a_resumable_study_from_the_command_line(tmp_path, capsys):
    store = str(tmp_path / "study.journal")
    base = ["tune", "--method", "nonvn", "--tau", "18", "--profile", "smoke", "--storage", store]
    assert main([*base, "--trials", "2"]) == 0
    assert json.loads(capsys.readouterr().out)["finished_trials"] == 2
    assert main([*base, "--trials", "3"]) == 0
    assert json.loads(capsys.readouterr().out)["finished_trials"] == 3


def test_evaluate_takes_the_literal_protocol_and_several_windows(tmp_path, capsys):
    base = ["evaluate", "--method", "vn", "--profile", "smoke", "--params", "default"]
    base += ["--results", str(tmp_path), "--workers", "1", "--quiet", "--json"]
    assert main([*base, "--literal"]) == 0
    literal = json.loads(capsys.readouterr().out)
    assert main([*base, "--windows", "2"]) == 0
    windows = json.loads(capsys.readouterr().out)
    assert windows["summary"]["n"] == 2 * literal["summary"]["n"]
    assert (tmp_path / "smoke-literal" / "evaluation" / "vn-tau18-default.json").exists()
    assert (tmp_path / "smoke" / "evaluation" / "vn-tau18-default-w2.json").exists()
    assert main([*base, "--literal", "--windows", "2"]) == 2
    assert "n_windows must be 1 with the fixed window draw" in capsys.readouterr().err


def test_predict_accepts_any_mackey_glass_delay(capsys):
    args = ["predict", "--tau", "17", "--n-nodes", "40", "--t-train", "100", "--washout", "20"]
    assert main([*args, "--horizon", "100", "--json", "--quiet"]) == 0
    rec = json.loads(capsys.readouterr().out)
    assert rec["config"]["series"]["tau"] == 17 and "accuracy_100" in rec["metrics"]


def test_predict_runs_on_a_flow_with_the_same_record(capsys):
    args = ["predict", "--series", "rossler", "--n-nodes", "40", "--t-train", "200"]
    assert main([*args, "--washout", "20", "--horizon", "100", "--json", "--quiet"]) == 0
    rec = json.loads(capsys.readouterr().out)
    assert rec["config"]["series"] == {**Rossler().to_dict()}
    assert "accuracy_100" in rec["metrics"] and "valid_lyapunov_times" in rec["metrics"]


def test_tau_with_a_flow_is_refused_with_the_reason(capsys):
    assert main(["predict", "--series", "lorenz63", "--tau", "17", "--quiet"]) == 2
    assert "--tau is the Mackey-Glass delay; --series lorenz63 has none" in capsys.readouterr().err


def test_reproduce_on_another_series_tabulates_every_method_on_it(tmp_path, capsys):
    args = ["reproduce", "--series", "rossler", "--results", str(tmp_path), "--quiet"]
    assert main([*args, "--params", "default", "--profile", "smoke", "--workers", "1"]) == 0
    rows = json.loads((tmp_path / "smoke" / f"table-{Rossler().slug}.json").read_text())["rows"]
    assert {r["method"] for r in rows} == {"vn", "nonvn", "esn", "nvar", "nvar3"}
    assert all(r["series"] == Rossler().slug and r["tau"] is None for r in rows)
    assert not (tmp_path / "smoke" / "table1.json").exists()
    assert (tmp_path / "smoke" / f"reproduce-{Rossler().slug}.json").exists()
    assert not (tmp_path / "smoke" / "reproduce.json").exists()  # the paper's log untouched
    assert main([*args, "--params", "paper", "--profile", "smoke"]) == 2
    assert "--params paper exists for the paper's four cases only" in capsys.readouterr().err


@pytest.mark.parametrize("method", ["esn", "nvar", "nvar3"])
def test_predict_runs_a_baseline_with_the_same_record(method, tmp_path, capsys):
    out = tmp_path / f"{method}.npz"
    args = ["predict", "--method", method, "--tau", "18", "--seed", "0", "--json", "--quiet"]
    assert main([*args, "--out", str(out)]) == 0
    rec = json.loads(capsys.readouterr().out)
    assert rec["config"]["method"] == method and "accuracy_100" in rec["metrics"]
    assert {"git_commit", "versions"} <= set(rec["provenance"]) and out.exists()


def test_a_simulation_file_loads_back_as_a_result(tmp_path, capsys):
    from nwnbook.model import SimulationResult

    out = tmp_path / "run.npz"
    args = ["simulate", "--nodes", "40", "--steps", "5", "--inputs", "4", "--quiet"]
    assert main([*args, "--out", str(out)]) == 0
    capsys.readouterr()
    run, info = SimulationResult.load(out)
    assert run.node_voltages.shape == (5, 40) and info["parameters"]["dt_s"] == 0.05


def test_a_bug_is_not_disguised_as_bad_input(monkeypatch):
    import pytest

    import nwnbook.cli as cli

    def broken(args):
        raise ValueError("an internal inconsistency")

    monkeypatch.setattr(cli, "_cmd_network", broken)
    with pytest.raises(ValueError, match="internal"):
        cli.main(["network", "--nodes", "40"])
