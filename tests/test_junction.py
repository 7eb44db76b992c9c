"""Paper Eq. 1 (state equation) and the tunnelling conductance."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.model.junction import JunctionParams, conductance, state_rate, update_state

P = JunctionParams()


def test_growth_branch_follows_voltage_sign():
    v = np.array([0.03, -0.03])
    np.testing.assert_allclose(state_rate(np.zeros(2), v), [0.02, -0.02])


def test_dead_zone_between_thresholds_holds_state():
    lam = np.array([0.004, -0.002, 0.0])
    v = np.array([0.005, 0.0075, -0.01])
    np.testing.assert_array_equal(state_rate(lam, v), 0.0)


def test_decay_branch_moves_towards_zero_with_boost():
    lam = np.array([0.004, -0.004])
    v = np.array([0.001, 0.001])
    # b (|v| - V_reset) sgn(lambda) = 10 * (0.001 - 0.005) * sgn
    np.testing.assert_allclose(state_rate(lam, v), [-0.04, 0.04])


def test_decay_at_exactly_zero_state_stays_zero():
    assert update_state(np.array([0.0]), np.array([0.0]), 0.05)[0] == 0.0


def test_published_decay_overshoots_zero():
    lam = np.array([1e-4])
    new = update_state(lam, np.zeros(1), 0.05)
    np.testing.assert_allclose(new, 1e-4 - 0.05 * 10 * 0.005)
    assert new[0] < 0


def test_decay_can_stop_at_zero_when_asked():
    p = JunctionParams(decay_stops_at_zero=True)
    assert update_state(np.array([1e-4]), np.zeros(1), 0.05, p)[0] == 0.0
    # a step that does not cross zero is unchanged by the option
    np.testing.assert_allclose(update_state(np.array([0.01]), np.zeros(1), 0.01, p), [0.0095])


def test_state_is_clipped_to_lambda_max():
    new = update_state(np.array([0.0149, -0.0149]), np.array([1.0, -1.0]), 0.05)
    np.testing.assert_array_equal(new, [P.lambda_max, -P.lambda_max])


def test_euler_step_is_state_plus_dt_times_rate():
    rng = np.random.default_rng(0)
    lam = rng.uniform(-0.01, 0.01, 200)
    v = rng.uniform(-0.05, 0.05, 200)
    np.testing.assert_allclose(
        update_state(lam, v, 0.01), np.clip(lam + 0.01 * state_rate(lam, v), -0.015, 0.015)
    )


def test_conductance_spans_three_orders_of_magnitude():
    g_off, g_on = conductance(np.array([0.0, P.lambda_crit]))
    np.testing.assert_allclose(g_off, 1 / P.r_off, rtol=1e-12)
    np.testing.assert_allclose(g_on, 1 / P.r_on + 1 / P.r_off)
    assert 990 < g_on / g_off < 1010


def test_conductance_is_even_and_monotone_in_state_magnitude():
    lam = np.linspace(0, P.lambda_max, 400)
    g = conductance(lam)
    assert np.all(np.diff(g) >= 0)
    np.testing.assert_array_equal(conductance(-lam), g)


def test_tunnelling_formula_at_a_midpoint():
    lam = 0.008
    d = 5 * (0.01 - lam) / 0.01
    r_t = 2 / 0.17 * d**2 / np.sqrt(0.81) * np.exp(10.19 * 0.81**2 * d) / 4.71307e-5
    np.testing.assert_allclose(conductance(np.array([lam]))[0], 1 / (r_t + 12.9e3) + 1 / 12.9e6)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("v_set", -1.0),
        ("v_reset", 0.02),
        ("boost", 0.0),
        ("lambda_max", 0.001),
        ("r_on", 2e7),
        ("eta", float("nan")),
    ],
)
def test_bad_parameters_are_refused_by_name(field, value):
    with pytest.raises(ValueError, match=field):
        JunctionParams(**{field: value})


def test_non_finite_state_is_refused():
    with pytest.raises(ValueError, match="lam"):
        conductance(np.array([np.nan]))


def test_non_positive_dt_is_refused():
    with pytest.raises(ValueError, match="dt"):
        update_state(np.zeros(2), np.zeros(2), 0.0)
