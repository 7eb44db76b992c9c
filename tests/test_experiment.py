"""One experiment end to end on a small network: autonomy, divergence, determinism, I/O."""

from __future__ import annotations

import json
from dataclasses import dataclass, replace

import numpy as np
import pytest

from nwnbook.errors import NwnbookError
from nwnbook.task.experiment import NRMSE_DIVERGED, ExperimentConfig, run_experiment
from nwnbook.task.mackey_glass import MackeyGlass
from nwnbook.task.metrics import JS_MAX
from nwnbook.task.paper import preset

SMALL = {"n_nodes": 60, "n_inputs": 5, "t_train": 300, "washout": 50, "horizon": 500}


@pytest.fixture(scope="module")
def nonvn_run():
    return run_experiment(ExperimentConfig("nonvn", 18, alpha=0.5, ridge=1e-6, **SMALL))


def test_result_has_every_metric_and_aligned_trajectories(nonvn_run):
    m = nonvn_run.metrics
    for key in (
        "accuracy_100",
        "nrmse_100",
        "nrmse_500",
        "js_500",
        "js_calibration_500",
        "train_accuracy",
        "floor_mean_accuracy_100",
        "floor_last_value_accuracy_100",
        "valid_steps",
        "valid_lyapunov_times",
        "diverged",
    ):
        assert key in m
    assert nonvn_run.y_true.shape == nonvn_run.y_pred.shape == (500,)
    assert nonvn_run.y_train_true.shape == nonvn_run.y_train_pred.shape == (300,)
    assert all(np.isfinite(v) for v in m.values() if isinstance(v, float))


def test_teacher_forced_training_fits_well(nonvn_run):
    assert nonvn_run.metrics["train_accuracy"] > 0.9


@dataclass(frozen=True)
class _GarbageAfter(MackeyGlass):
    """Mackey–Glass up to ``keep`` values, random numbers after them."""

    keep: int = 0

    def generate(self, n_steps):
        raw = super().generate(n_steps).copy()
        raw[self.keep :] = np.random.default_rng(9).uniform(5.0, 9.0, n_steps - self.keep)
        return raw


def test_closed_loop_never_reads_the_true_signal(nonvn_run):
    m_total = SMALL["washout"] + SMALL["t_train"] + 1
    source = _GarbageAfter(tau=18, keep=m_total)  # everything after training is replaced
    again = run_experiment(replace(nonvn_run.config, series=source))
    np.testing.assert_array_equal(again.y_pred, nonvn_run.y_pred)


def test_same_configuration_gives_the_same_run(nonvn_run):
    again = run_experiment(nonvn_run.config)
    np.testing.assert_array_equal(again.y_pred, nonvn_run.y_pred)


def test_a_diverging_run_is_flagged_and_scored_worst():
    cfg = ExperimentConfig("nonvn", 18, alpha=0.5, ridge=1e-6, divergence_bound=1e-3, **SMALL)
    r = run_experiment(cfg)
    assert r.metrics["diverged"] and r.metrics["diverged_at"] == 0
    assert r.metrics["nrmse_100"] == NRMSE_DIVERGED and r.metrics["js_500"] == JS_MAX
    assert np.all(np.isfinite(r.y_pred))


def test_a_divergence_after_step_100_keeps_the_t100_score():
    from nwnbook.task.experiment import _metrics
    from nwnbook.task.mackey_glass import mackey_glass

    y = mackey_glass(1200).raw
    cfg = ExperimentConfig("nonvn", 18, **SMALL)
    true, pred, other = y[:500], y[:500] + 0.01, y[600:1100]
    m = _metrics(cfg, true, pred, other, true, pred, 0.9, 1.0, np.ptp(y), diverged_at=150)
    assert m["diverged"] and not m["diverged_100"] and m["diverged_500"]
    assert m["nrmse_100"] < 0.1 and m["nrmse_500"] == NRMSE_DIVERGED
    assert m["nrmse_series_100"] < 0.1 and m["nrmse_series_500"] == NRMSE_DIVERGED
    assert m["js_500"] == JS_MAX


def test_the_series_range_reading_divides_the_same_error_by_the_whole_series_range(
    nonvn_run,
):
    m = nonvn_run.metrics
    window = np.ptp(nonvn_run.y_true[:100])
    # Same RMSE, two ranges: the ratio of the two NRMSEs is the ratio of the ranges.
    series = window * m["nrmse_100"] / m["nrmse_series_100"]
    assert series >= window
    assert m["accuracy_series_100"] == 1.0 - m["nrmse_series_100"]


def test_a_series_offset_moves_the_whole_run_along_the_series(nonvn_run):
    offset = 1234
    moved = run_experiment(replace(nonvn_run.config, series_offset=offset))
    c = nonvn_run.config
    m_total = c.washout + c.t_train + 1
    y = c.series.generate(offset + m_total + c.horizon)
    np.testing.assert_array_equal(moved.y_true, y[offset + m_total :])
    np.testing.assert_array_equal(moved.y_train_true, y[offset + c.washout + 1 : offset + m_total])
    assert not np.array_equal(moved.y_true, nonvn_run.y_true)


def test_a_washout_inside_t_train_shortens_the_fit_not_the_drive(nonvn_run):
    c = replace(nonvn_run.config, washout_in_train=True)
    inside = run_experiment(c)
    assert inside.y_train_true.size == c.t_train - c.washout
    # The teacher-forced drive ends washout inputs earlier on the series.
    y = c.series.generate(c.t_train + 1 + c.horizon)
    np.testing.assert_array_equal(inside.y_true, y[c.t_train + 1 :])
    np.testing.assert_array_equal(inside.y_train_true, y[c.washout + 1 : c.t_train + 1])


def test_a_nonvn_readout_can_use_a_seeded_subset_of_the_free_nodes():
    cfg = ExperimentConfig("nonvn", 18, nonvn_nodes=12, **SMALL)
    r = run_experiment(cfg)
    assert r.info["readout_nodes"] == 12 and r.info["n_features"] == 12
    assert run_experiment(cfg).metrics["accuracy_100"] == r.metrics["accuracy_100"]


def test_vn_features_are_virtual_nodes_times_readout_nodes():
    cfg = ExperimentConfig(
        "vn", 18, alpha=0.5, ridge=1e-3, period=0.05, n_readout=12, **{**SMALL, "horizon": 120}
    )
    r = run_experiment(cfg)
    assert r.info["n_features"] == 20 * 12
    assert r.info["simulated_steps"] == 20 * (SMALL["washout"] + SMALL["t_train"] + 1 + 120)
    assert "js_500" not in r.metrics  # horizon shorter than the long window


def test_saved_file_recomputes_the_metrics(tmp_path, nonvn_run):
    path = nonvn_run.save(tmp_path / "run.npz", provenance={"command": "test"})
    with np.load(path) as f:
        rec = json.loads(str(f["result_json"]))
        err = f["y_pred"][:100] - f["y_true"][:100]
        span = np.ptp(f["y_true"][:100])
    assert np.sqrt(np.mean(err**2)) / span == pytest.approx(rec["metrics"]["nrmse_100"])


def test_paper_presets_carry_the_papers_hyperparameters():
    assert preset("nonvn", 18, "paper").t_train == 32616
    assert preset("vn", 21, "paper").alpha == 1.794
    assert preset("vn", 18, "paper").sim_dt == pytest.approx(2.875e-3)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"method": "lstm"}, "method"),
        ({"t_train": 5}, "t_train"),
        ({"dt": 0.0}, "dt"),
        ({"method": "vn", "n_readout": 480}, "n_readout"),
        ({"series": 0}, "tau"),
        ({"series": "lorenz"}, "series"),
        ({"score_window": 600}, "long_window"),
        ({"horizon": 50}, "horizon"),
        ({"alpha": -1}, "alpha"),
        ({"ridge": float("nan")}, "ridge"),
        ({"nonvn_nodes": 0}, "nonvn_nodes"),
        ({"nonvn_nodes": 475}, "nonvn_nodes"),
        ({"series_offset": -1}, "series_offset"),
        ({"washout_in_train": True, "t_train": 205}, "t_train"),
        ({"method": "esn", "esn_radius": 0.0}, "esn_radius"),
        ({"method": "esn", "esn_units": 1}, "esn_units"),
        ({"method": "nvar", "nvar_stride": 0}, "nvar_stride"),
    ],
)
def test_bad_configurations_are_refused_by_name(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ExperimentConfig(**kwargs)


def test_bad_configurations_raise_the_packages_error():
    with pytest.raises(NwnbookError):
        ExperimentConfig(t_train=5)


def test_a_delay_the_paper_did_not_use_takes_the_nearest_papers_defaults():
    cfg = preset("vn", 20)
    assert cfg.series == MackeyGlass(tau=20)
    assert replace(cfg, series=MackeyGlass(tau=21)) == preset("vn", 21)
    assert replace(preset("nonvn", 19), series=MackeyGlass(tau=18)) == preset("nonvn", 18)


def test_the_paper_preset_exists_only_for_the_papers_cases():
    with pytest.raises(NwnbookError, match="tau17"):
        preset("nonvn", 17, "paper")


def test_a_configuration_round_trips_through_json():
    cfg = ExperimentConfig("vn", 17, alpha=0.7, score_window=50, long_window=300)
    again = ExperimentConfig.from_dict(json.loads(json.dumps(cfg.to_dict())))
    assert again == cfg


def test_the_metric_windows_are_parameters():
    cfg = ExperimentConfig("nonvn", 18, score_window=50, long_window=300, **SMALL)
    m = run_experiment(cfg).metrics
    assert {"accuracy_50", "nrmse_300", "js_300", "js_calibration_300"} <= set(m)
    assert "accuracy_100" not in m


def test_any_integer_delay_runs():
    r = run_experiment(ExperimentConfig("nonvn", 30, **{**SMALL, "horizon": 100}))
    assert r.config.series.tau == 30 and np.isfinite(r.metrics["accuracy_100"])


def test_an_ode_sampled_at_a_fixed_step_is_a_series_source_too():
    from nwnbook.task.flows import Lorenz63

    cfg = replace(preset("nonvn", Lorenz63(dt=0.02)), **{**SMALL, "horizon": 100})
    r = run_experiment(cfg)
    assert np.isfinite(r.metrics["accuracy_100"])
    assert r.metrics["lyapunov_exponent"] == pytest.approx(0.9056 * 0.02)
    assert ExperimentConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg


def test_several_ridges_from_one_simulation_equal_separate_runs_bit_for_bit():
    from nwnbook.task.experiment import run_ridges

    cfg = ExperimentConfig("vn", 18, alpha=0.5, period=0.05, n_readout=10, **SMALL)
    ridges = [1e-6, 1e-3, 1e-1]
    together = run_ridges(cfg, ridges)
    for ridge, result in zip(ridges, together, strict=True):
        alone = run_experiment(replace(cfg, ridge=ridge))
        assert result.config == alone.config
        np.testing.assert_array_equal(result.y_pred, alone.y_pred)
        np.testing.assert_array_equal(result.y_train_pred, alone.y_train_pred)
        assert result.metrics == alone.metrics
    assert len({r.metrics["accuracy_100"] for r in together}) > 1  # the readouts differ


def test_the_best_of_several_ridges_is_the_best_of_a_plain_loop():
    from nwnbook.task.experiment import run_ridges

    cfg = ExperimentConfig("nonvn", 18, **SMALL)
    ridges = [1e-9, 1e-6, 1e-3, 1.0]
    inner = max(run_ridges(cfg, ridges), key=lambda r: r.metrics["accuracy_100"]).config.ridge
    loop = max(ridges, key=lambda r: run_experiment(replace(cfg, ridge=r)).metrics["accuracy_100"])
    assert inner == loop


def test_ridges_need_at_least_one_valid_value():
    from nwnbook.task.experiment import run_ridges

    with pytest.raises(ValueError, match="ridge"):
        run_ridges(ExperimentConfig(**SMALL), [])
    with pytest.raises(ValueError, match="ridge"):
        run_ridges(ExperimentConfig(**SMALL), [-1.0])
