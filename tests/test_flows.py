"""The ODE series sources: the compiled Runge–Kutta integration, the attractors they
sample and the tabulated Lyapunov exponents the horizons are measured in."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from nwnbook.errors import NwnbookError
from nwnbook.task.flows import FLOWS, HyperRossler, Lorenz63, Rossler, _integrate
from nwnbook.task.series import series_from_dict


def _advance(src, x, time, coordinate=0):
    """The state after ``time`` time units from ``x``, at the source's own step."""
    n_sub = math.ceil(src.dt / src.max_step - 1e-9)
    steps = round(time / src.dt) * n_sub
    _, state = _integrate(
        src.system, src._params(), np.array(x, float), src.dt / n_sub, n_sub, steps, 1, coordinate
    )
    return state


def test_the_vector_fields_are_the_published_equations():
    x, y, z, w = 1.3, -0.7, 2.1, 0.4
    np.testing.assert_allclose(
        Lorenz63().rhs(0, [x, y, z]), [10 * (y - x), x * (28 - z) - y, x * y - 8 / 3 * z]
    )
    np.testing.assert_allclose(
        Rossler().rhs(0, [x, y, z]), [-y - z, x + 0.2 * y, 0.2 + z * (x - 5.7)]
    )
    np.testing.assert_allclose(
        HyperRossler().rhs(0, [x, y, z, w]),
        [-y - z, x + 0.25 * y + w, 3 + x * z, -0.5 * z + 0.05 * w],
    )


@pytest.mark.parametrize("cls", FLOWS)
def test_a_few_samples_agree_with_a_high_order_adaptive_solver(cls):
    src = cls()
    x0 = np.array(src.x0, float)
    ref = solve_ivp(src.rhs, (0, 5 * src.dt), x0, method="DOP853", rtol=1e-13, atol=1e-13)
    got = _advance(src, x0, 5 * src.dt)
    np.testing.assert_allclose(got, ref.y[:, -1], rtol=0, atol=1e-7 * np.abs(x0).max())


@pytest.mark.parametrize("cls", FLOWS)
def test_samples_are_dt_apart_after_the_transient(cls):
    src = cls()
    y = src.generate(50)
    longer = src.generate(80)
    np.testing.assert_array_equal(y, longer[:50])  # the same trajectory, deterministic
    short = cls(transient=0.5)  # short enough to compare with an adaptive solver
    times = 0.5 + src.dt * np.arange(3)
    ref = solve_ivp(
        src.rhs,
        (0, times[-1]),
        np.array(src.x0, float),
        method="DOP853",
        t_eval=times,
        rtol=1e-12,
        atol=1e-12,
    )
    np.testing.assert_allclose(short.generate(3), ref.y[0], rtol=0, atol=1e-6)
    later = cls(transient=src.transient + 10 * src.dt).generate(40)
    np.testing.assert_allclose(later, longer[10:50], rtol=0, atol=1e-9 * np.abs(y).max())


@pytest.mark.parametrize(
    ("src", "low", "high"),
    [(Lorenz63(), -25, 25), (Rossler(), -15, 15), (HyperRossler(), -200, 60)],
)
def test_the_series_stays_on_a_bounded_attractor_and_keeps_moving(src, low, high):
    y = src.generate(20_000)
    assert low < y.min() < y.max() < high
    assert np.std(y[-2000:]) > 0.1 * np.std(y)  # no fixed point, no blow-up


@pytest.mark.slow
@pytest.mark.parametrize(
    ("src", "horizon"), [(Lorenz63(), 400.0), (Rossler(), 2000.0), (HyperRossler(), 1500.0)]
)
def test_the_largest_lyapunov_exponent_matches_the_tabulated_one(src, horizon):
    # Benettin's method: a neighbour renormalised to 1e-8 every time unit.
    x = _advance(src, src.x0, src.transient)
    y = x + 1e-8 / np.sqrt(x.size)
    growth = 0.0
    interval = round(1.0 / src.dt) * src.dt  # what _advance runs for "1 time unit"
    for _ in range(int(horizon)):
        x, y = _advance(src, x, 1.0), _advance(src, y, 1.0)
        d = np.linalg.norm(y - x)
        growth += np.log(d / 1e-8)
        y = x + (y - x) * 1e-8 / d
    assert growth / (horizon * interval) == pytest.approx(src.lyapunov_per_time, rel=0.1)


@pytest.mark.parametrize("cls", FLOWS)
def test_every_flow_round_trips_through_json(cls):
    src = cls(dt=0.05, coordinate=1)
    assert series_from_dict(src.to_dict()) == src
    assert src.lyapunov_exponent() == pytest.approx(src.lyapunov_per_time * 0.05)


def test_bad_parameters_name_the_field_and_its_range():
    with pytest.raises(NwnbookError, match=r"Rossler\.coordinate"):
        Rossler(coordinate=3)
    with pytest.raises(NwnbookError, match=r"HyperRossler\.dt"):
        HyperRossler(dt=0.0)
    with pytest.raises(NwnbookError, match=r"Lorenz63\.sigma"):
        Lorenz63(sigma=-1.0)
    with pytest.raises(NwnbookError, match="diverged"):
        Rossler(c=-40.0, transient=200.0).generate(100)
    assert Lorenz63(dt=1e-12, transient=0.0).generate(3).shape == (3,)  # one RK4 step a sample
