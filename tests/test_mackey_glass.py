"""Paper Eq. 2 and the map's Lyapunov exponent."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.task.mackey_glass import MackeyGlass, lyapunov_exponent, mackey_glass


@pytest.mark.parametrize("tau", [18, 21])
def test_raw_series_satisfies_eq2(tau):
    y = mackey_glass(3000, tau=tau).raw
    lag = y[: -tau - 1]
    rhs = y[tau:-1] - 0.1 * y[tau:-1] + 0.2 * lag / (1 + lag**10)
    np.testing.assert_allclose(y[tau + 1 :], rhs, rtol=0, atol=1e-12)


def test_history_and_washout_are_discarded():
    full = mackey_glass(500, tau=18, washout=0).raw
    washed = mackey_glass(400, tau=18, washout=100).raw
    np.testing.assert_array_equal(washed, full[100:])
    assert full[0] != 1.2  # the constant history itself is not returned


def test_centred_series_has_zero_mean():
    s = mackey_glass(2000, tau=18)
    assert abs(s.centred.mean()) < 1e-12
    np.testing.assert_allclose(s.raw - s.mean, s.centred)


@pytest.mark.parametrize(("tau", "expected"), [(18, 0.0088), (21, 0.0100)])
def test_largest_lyapunov_exponent_matches_known_values(tau, expected):
    assert lyapunov_exponent(tau=tau, n_steps=100_000) == pytest.approx(expected, rel=0.08)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"tau": 0}, "tau"),
        ({"gamma": 1.5}, "gamma"),
        ({"beta": -1.0}, "beta"),
        ({"washout": -1}, "washout"),
        ({"history": float("nan")}, "history"),
    ],
)
def test_bad_parameters_are_refused_by_name(kwargs, name):
    with pytest.raises(ValueError, match=name):
        MackeyGlass(**kwargs)


def test_too_short_series_is_refused():
    with pytest.raises(ValueError, match="n_steps"):
        mackey_glass(1)


def test_every_registered_series_source_round_trips_through_json():
    from nwnbook.task.series import SOURCES, SeriesSource, series_from_dict

    for kind, cls in SOURCES.items():
        src = cls()
        assert isinstance(src, SeriesSource) and src.kind == kind
        assert series_from_dict(src.to_dict()) == src


def test_an_unknown_series_kind_is_refused_by_name():
    import pytest

    from nwnbook.task.series import series_from_dict

    with pytest.raises(ValueError, match="series kind must be one of"):
        series_from_dict({"kind": "henon"})
