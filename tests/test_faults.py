"""Bad input and faults at the edges of the command line: each is refused before the
work starts, in one line naming the parameter or file (exit code 2), or handled."""

from __future__ import annotations

import os

import numpy as np
import pytest

from nwnbook.cli import main
from nwnbook.errors import NwnbookError, check_memory, physical_memory
from nwnbook.model import Simulator, choose_electrodes, paper_network
from nwnbook.model.network import NanowireNetwork
from nwnbook.task import ExperimentConfig, run_experiment


def _error(capsys) -> str:
    return capsys.readouterr().err


@pytest.mark.parametrize("command", [["network"], ["predict", "--n-nodes", "40"], ["bench"]])
def test_out_into_a_missing_directory_is_refused_before_the_work(tmp_path, capsys, command):
    out = tmp_path / "nowhere" / "file.npz"
    with pytest.raises(SystemExit) as exit_:
        main([*command, "--out", str(out)])
    assert exit_.value.code == 2
    assert f"directory {out.parent} does not exist" in _error(capsys)


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere")
def test_out_into_a_read_only_directory_is_refused(tmp_path, capsys):
    tmp_path.chmod(0o500)
    try:
        with pytest.raises(SystemExit):
            main(["network", "--out", str(tmp_path / "n.npz")])
    finally:
        tmp_path.chmod(0o700)
    assert "cannot be written" in _error(capsys)


@pytest.mark.parametrize("command", ["network", "simulate"])
def test_the_printed_file_is_the_file_written(tmp_path, capsys, command):
    extra = ["--steps", "5", "--inputs", "4", "--quiet"] if command == "simulate" else ["--json"]
    assert main([command, "--nodes", "40", *extra, "--out", str(tmp_path / "x")]) == 0
    assert f'"file": "{tmp_path / "x.npz"}"' in capsys.readouterr().out
    assert (tmp_path / "x.npz").exists()


def test_a_corrupt_network_file_is_refused_by_name(tmp_path, capsys):
    path = paper_network(0, n_nodes=40).save(tmp_path / "n.npz")
    path.write_bytes(path.read_bytes()[:300])
    assert main(["network", "--network", str(path)]) == 2
    assert f"{path} cannot be read as a network file" in _error(capsys)


def test_a_corrupt_run_file_is_refused_by_name(tmp_path):
    from nwnbook.task import ExperimentResult

    path = tmp_path / "r.npz"
    path.write_bytes(b"PK\x03\x04 not a zip")
    with pytest.raises(NwnbookError, match="cannot be read as a run file"):
        ExperimentResult.load(path)


def test_an_in_memory_storage_is_refused(capsys):
    args = ["tune", "--method", "nonvn", "--profile", "smoke", "--trials", "1"]
    args += ["--storage", "sqlite://"]
    assert main(args) == 2
    assert "is in memory" in _error(capsys)


def test_ctrl_c_ends_with_one_line_and_code_130(monkeypatch, capsys):
    import nwnbook.cli as cli

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "_cmd_network", interrupted)
    assert main(["network"]) == 130
    assert _error(capsys).strip() == "nwnbook network: interrupted"


def test_an_absurd_drive_voltage_is_refused_by_name():
    net = paper_network(0, n_nodes=40)
    inputs, ground = choose_electrodes(net.n_nodes, 4, 0)
    with pytest.raises(NwnbookError, match=r"drive voltages must lie in \[-1e\+06, 1e\+06\] V"):
        Simulator(net, inputs, ground, dt=0.05).run(np.full((3, 4), 1e300))


def test_a_series_that_settles_to_a_constant_is_refused_before_simulating(monkeypatch):
    import nwnbook.task.experiment as experiment

    def no_reservoir(*args, **kwargs):
        raise AssertionError("built a reservoir")

    cfg = ExperimentConfig("nonvn", 1, n_nodes=40, n_inputs=4, t_train=200, washout=20)
    monkeypatch.setattr(experiment, "make_reservoir", no_reservoir)
    with pytest.raises(NwnbookError, match=r"Mackey.Glass.*1.*constant over the"):
        run_experiment(cfg)


@pytest.mark.skipif(physical_memory() == 0, reason="the system does not report its memory")
@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: paper_network(0, n_nodes=10**11), "a network of 100,000,000,000 nodes needs"),
        (
            lambda: ExperimentConfig("nonvn", 18, n_nodes=40, n_inputs=4, horizon=10**11),
            "simulated steps",
        ),
        (lambda: ExperimentConfig("vn", 18, t_train=10**7), "t_train=10,000,000"),
        (
            lambda: Simulator(
                NanowireNetwork.from_adjacency(np.ones((3, 3)) - np.eye(3)), [0], [2], dt=0.1
            ).run(np.zeros((2, 1)), substeps=10**11),
            "recording 200,000,000,000 steps needs",
        ),
    ],
)
def test_work_too_large_for_memory_is_refused_with_the_estimate(make, message):
    with pytest.raises(NwnbookError, match=message):
        make()


def test_check_memory_lets_small_work_through():
    check_memory("a little", 1024)


def test_a_results_root_that_cannot_be_created_is_refused_before_the_work(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    with pytest.raises(SystemExit) as exit_:
        main(["reproduce", "--profile", "smoke", "--results", str(blocker / "results")])
    assert exit_.value.code == 2
    assert f"cannot create {blocker / 'results'}" in _error(capsys)
