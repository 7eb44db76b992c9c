"""The software baselines: an echo state network and the NG-RC (NVAR), against their
equations and against ReservoirPy's nodes, and through the paper's protocol."""

from __future__ import annotations

from dataclasses import replace
from math import comb

import numpy as np
import pytest

from nwnbook.errors import NwnbookError
from nwnbook.model.esn import make_esn
from nwnbook.model.nvar import Nvar
from nwnbook.task import ExperimentConfig, run_experiment
from nwnbook.task.experiment import run_ridges

U = np.sin(np.arange(200) / 7.0) + 0.3 * np.cos(np.arange(200) / 3.0)


def test_the_esn_update_is_the_leaky_tanh_equation():
    esn = make_esn(units=30, spectral_radius=0.8, leak=0.3, seed=1)
    x = np.linspace(-0.5, 0.5, 30)
    want = 0.7 * x + 0.3 * np.tanh(esn.w @ x + esn.w_in * 0.25 + esn.bias)
    assert np.allclose(esn.step(x, 0.25), want, rtol=0, atol=1e-15)


def test_the_esn_recurrent_matrix_has_the_asked_spectral_radius_and_density():
    esn = make_esn(units=200, spectral_radius=1.1, density=0.05, seed=2)
    assert np.max(np.abs(np.linalg.eigvals(esn.w.toarray()))) == pytest.approx(1.1)
    assert esn.w.nnz == 200 * 10


def test_an_esn_is_a_function_of_its_seeds():
    a, b = make_esn(units=20, seed=3), make_esn(units=20, seed=3)
    assert (a.w != b.w).nnz == 0 and np.array_equal(a.w_in, b.w_in)
    assert not np.array_equal(make_esn(units=20, seed=3, input_seed=4).w_in, a.w_in)


def test_esn_parameters_out_of_range_are_refused_by_name():
    with pytest.raises(NwnbookError, match="spectral_radius"):
        make_esn(units=10, spectral_radius=0.0)
    with pytest.raises(NwnbookError, match="leak"):
        make_esn(units=10, leak=1.5)


def test_nvar_features_are_a_constant_the_delayed_inputs_and_their_monomials():
    f = Nvar(delays=3, stride=2, order=2).features(np.arange(1.0, 8.0))
    lin = np.array([7.0, 5.0, 3.0])  # the last input and two more, two steps apart
    quad = [lin[i] * lin[j] for i in range(3) for j in range(i, 3)]
    assert np.array_equal(f[-1], np.concatenate([[1.0], lin, quad]))


@pytest.mark.parametrize(("delays", "order"), [(2, 2), (4, 2), (3, 3), (5, 3)])
def test_nvar_feature_count(delays, order):
    nvar = Nvar(delays=delays, stride=1, order=order)
    assert nvar.n_features == 1 + delays + comb(delays + order - 1, order)
    assert nvar.features(U).shape == (U.size - nvar.history, nvar.n_features)


def test_an_nvar_step_equals_the_last_row_of_its_features():
    nvar = Nvar(delays=4, stride=3, order=3)
    assert np.array_equal(nvar.step(U[:50]), nvar.features(U[:50])[-1])


def test_an_nvar_refuses_a_series_shorter_than_its_history():
    with pytest.raises(NwnbookError, match="needs more than 6 inputs"):
        Nvar(delays=3, stride=3).features(np.zeros(6))


def test_nvar_order_other_than_two_or_three_is_refused():
    with pytest.raises(NwnbookError, match="order"):
        Nvar(order=4)


def test_the_esn_agrees_with_reservoirpy_on_the_same_matrices():
    from reservoirpy.nodes import Reservoir

    esn = make_esn(units=40, spectral_radius=0.95, leak=0.4, seed=5)
    node = Reservoir(W=esn.w, Win=esn.w_in[:, None], bias=esn.bias, lr=esn.leak)
    theirs = node.run(U[:, None])
    assert np.allclose(esn.run(U), theirs, rtol=0, atol=1e-12)


@pytest.mark.parametrize(("delays", "stride", "order"), [(2, 1, 2), (4, 3, 2), (3, 2, 3)])
def test_nvar_features_agree_with_reservoirpy(delays, stride, order):
    from reservoirpy.nodes import NVAR

    nvar = Nvar(delays, stride, order)
    theirs = NVAR(delay=delays, order=order, strides=stride).run(U[:, None])
    # ReservoirPy fills the missing history with zeros and has no constant.
    assert np.allclose(nvar.features(U)[:, 1:], theirs[nvar.history :], rtol=0, atol=1e-12)


BASE = dict(t_train=400, washout=40, horizon=120, series_offset=5000)


@pytest.mark.parametrize(
    "config",
    [
        ExperimentConfig("esn", 18, esn_units=60, ridge=1e-6, **BASE),
        ExperimentConfig("nvar", 18, nvar_delays=4, nvar_stride=5, ridge=1e-6, **BASE),
        ExperimentConfig("nvar3", 21, nvar_delays=3, nvar_stride=6, ridge=1e-6, **BASE),
    ],
    ids=["esn", "nvar", "nvar3"],
)
def test_a_baseline_run_goes_through_the_whole_protocol(config):
    r = run_experiment(config)
    assert r.y_pred.shape == (config.horizon,) and np.all(np.isfinite(r.y_pred))
    assert r.info["n_features"] == config.n_features
    # Teacher-forced, the skip-connection readout beats persistence on its own data.
    persistence = np.sqrt(np.mean(np.diff(r.y_train_true) ** 2)) / np.ptp(r.y_train_true)
    assert r.metrics["train_nrmse"] < persistence
    again = run_experiment(config)
    assert np.array_equal(again.y_pred, r.y_pred)


def test_baseline_ridges_from_one_teacher_run_equal_separate_runs():
    cfg = ExperimentConfig("esn", 21, esn_units=40, **BASE)
    shared = run_ridges(cfg, [1e-8, 1e-3])
    alone = run_experiment(replace(cfg, ridge=1e-3))
    assert np.array_equal(shared[1].y_pred, alone.y_pred)
    assert shared[1].metrics == alone.metrics


def test_an_nvar_history_longer_than_the_washout_is_refused_by_name():
    with pytest.raises(NwnbookError, match="washout"):
        ExperimentConfig("nvar", 18, nvar_delays=5, nvar_stride=20, washout=50)


@pytest.mark.parametrize(
    "config",
    [
        ExperimentConfig("esn", 18, esn_units=30, esn_leak=0.5, **BASE),
        ExperimentConfig("nvar", 18, nvar_delays=4, nvar_stride=5, **BASE),
        ExperimentConfig("nvar3", 18, nvar_delays=1, **BASE),
    ],
    ids=["esn", "nvar", "nvar3-k1"],
)
def test_the_closed_loop_sees_the_features_teacher_forcing_would(config):
    from nwnbook.task.reservoirs import make_reservoir

    u = np.sin(np.arange(300) / 5.0)
    m, h = 200, 50
    whole = make_reservoir(config).teacher(u[: m + h])
    looped = make_reservoir(config)
    looped.teacher(u[:m])
    seen = []

    def feed_the_truth(features):  # the closed loop fed the true series back
        seen.append(features)
        return u[m + len(seen)]

    looped.closed_loop(u[m], h, feed_the_truth)
    assert np.allclose(np.array(seen), whole[m : m + h - 1], rtol=0, atol=1e-12)


def test_a_restored_snapshot_repeats_the_closed_loop():
    from nwnbook.task.reservoirs import make_reservoir

    for config in (
        ExperimentConfig("esn", 18, esn_units=30, **BASE),
        ExperimentConfig("nvar", 18, nvar_delays=3, nvar_stride=2, **BASE),
    ):
        res = make_reservoir(config)
        res.teacher(U[:100])
        snap = res.snapshot()
        first, again = [], []
        res.closed_loop(0.1, 20, lambda f, out=first: out.append(f) or 0.05 * len(out))
        res.restore(snap)
        res.closed_loop(0.1, 20, lambda f, out=again: out.append(f) or 0.05 * len(out))
        assert np.array_equal(np.array(first), np.array(again))
