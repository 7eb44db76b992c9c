"""Metrics against hand-computed values."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.errors import NwnbookError
from nwnbook.task.metrics import (
    JS_MAX,
    accuracy,
    delay_embed,
    floors,
    js_distance,
    normalised_psd,
    nrmse,
    nrmse_by_horizon,
    valid_prediction_time,
)


def test_nrmse_divides_rmse_by_the_true_range():
    y = np.array([0.0, 1.0, 2.0, 3.0])
    p = np.array([0.0, 1.0, 2.0, 5.0])
    assert nrmse(y, p) == pytest.approx(np.sqrt(4 / 4) / 3)
    assert accuracy(y, p) == pytest.approx(1 - 1 / 3)


def test_nrmse_of_a_constant_truth_is_refused():
    with pytest.raises(ValueError, match="constant"):
        nrmse(np.ones(5), np.zeros(5))


def test_identical_spectra_have_zero_js_distance():
    y = np.sin(np.arange(500) * 0.2) + 0.1 * np.cos(np.arange(500) * 0.05)
    assert js_distance(y, y) == pytest.approx(0.0, abs=1e-7)


def test_constant_prediction_gets_the_largest_distance():
    y = np.sin(np.arange(500) * 0.2)
    assert js_distance(y, np.full(500, 0.3)) == JS_MAX
    assert JS_MAX == pytest.approx(np.sqrt(np.log(2)))


def test_js_distance_is_bounded_and_symmetric():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=500), np.sin(np.arange(500) * 0.3)
    d = js_distance(a, b)
    assert 0 < d <= JS_MAX
    assert d == pytest.approx(js_distance(b, a))


def test_normalised_psd_sums_to_one():
    f, p = normalised_psd(np.sin(np.arange(600) * 0.4))
    assert p.sum() == pytest.approx(1.0)
    assert f[np.argmax(p)] == pytest.approx(0.4 / (2 * np.pi), abs=1 / 256)


def test_valid_prediction_time_counts_steps_before_the_threshold():
    y = np.linspace(0, 1, 10)
    p = y.copy()
    p[6:] += 0.5
    assert valid_prediction_time(y, p, threshold=0.2) == 6
    assert valid_prediction_time(y, y) == 10


def test_delay_embedding_pairs_lagged_values():
    e = delay_embed(np.arange(10.0), lag=3, dim=2)
    assert e.shape == (7, 2)
    np.testing.assert_array_equal(e[0], [3.0, 0.0])


def test_floors_are_the_trivial_predictors():
    y = np.array([0.0, 2.0, 4.0])
    fl = floors(y, train_mean=2.0, last_value=0.0)
    assert fl["mean"] == pytest.approx(1 - np.sqrt(8 / 3) / 4)
    assert fl["last_value"] == pytest.approx(1 - np.sqrt(20 / 3) / 4)


def test_mismatched_windows_are_refused():
    with pytest.raises(ValueError, match="same length"):
        nrmse(np.zeros(3), np.zeros(4))


def test_decay_time_of_an_exponential_is_its_log_time():
    from nwnbook.task.metrics import decay_time

    dt, tau_s = 0.01, 0.2
    x = np.concatenate([[1.0] * 5, np.exp(-np.arange(1, 400) * dt / tau_s)])
    assert decay_time(x, dt, start=4, fraction=0.9) == pytest.approx(tau_s * np.log(10), abs=dt)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"fraction": 1.0}, "fraction"), ({"start": 99}, "start"), ({"dt": 0.0}, "dt")],
)
def test_decay_time_refuses_bad_arguments(kwargs, message):
    from nwnbook.task.metrics import decay_time

    args = {"x": np.linspace(1, 0, 100), "dt": 0.1, "start": 0, **kwargs}
    with pytest.raises(ValueError, match=message):
        decay_time(**args)


def test_nrmse_divides_by_a_given_range_instead_of_the_window_range():
    t, p = np.array([0.0, 1.0, 0.0, 1.0]), np.array([0.1, 0.9, 0.1, 0.9])
    assert nrmse(t, p) == pytest.approx(0.1)
    assert nrmse(t, p, span=2.0) == pytest.approx(0.05)


@pytest.mark.parametrize("span", [0.0, -1.0, float("nan")])
def test_nrmse_refuses_a_range_that_is_not_positive(span):
    with pytest.raises(NwnbookError, match="span"):
        nrmse(np.array([0.0, 1.0]), np.array([0.0, 1.0]), span=span)


def test_a_decorrelated_prediction_scores_root_two_times_the_window_mean_predictor():
    from nwnbook.task.mackey_glass import MackeyGlass
    from nwnbook.task.metrics import decorrelated_nrmse

    y = MackeyGlass(tau=18).generate(30_000)
    t = y[:500]
    mean_predictor = nrmse(t, np.full(t.size, t.mean()))
    assert decorrelated_nrmse(t, 0) == pytest.approx(np.sqrt(2) * mean_predictor)
    assert decorrelated_nrmse(t, 500) == 0.0
    assert decorrelated_nrmse(t, 250) == pytest.approx(mean_predictor)  # v = T / 2
    # An unrelated stretch of the same series scores what the formula expects, on average.
    rng = np.random.default_rng(0)
    starts = rng.integers(0, 29_000, size=(200, 2))
    measured = np.mean([nrmse(y[a : a + 500], y[b : b + 500]) for a, b in starts])
    expected = np.mean([decorrelated_nrmse(y[a : a + 500], 0) for a, _ in starts])
    assert measured == pytest.approx(expected, rel=0.05)


def test_nrmse_by_horizon_is_the_nrmse_of_every_prefix():
    rng = np.random.default_rng(3)
    t, p = rng.standard_normal(60), rng.standard_normal(60)
    curve = nrmse_by_horizon(t, p)
    assert np.isnan(curve[0])
    assert np.allclose(curve[1:], [nrmse(t[:n], p[:n]) for n in range(2, 61)], rtol=1e-12)
