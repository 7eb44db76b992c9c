"""Input schemes and normalisation."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.task.inputs import InputScheme, Normaliser, make_input_map


def test_uniform_scheme_puts_the_same_voltage_on_every_input():
    m = make_input_map(InputScheme("uniform", 0.3), 25, seed=0)
    v = m.voltages(np.array([0.5, -1.0]))
    np.testing.assert_allclose(v, [[0.15] * 25, [-0.3] * 25])


def test_weighted_scheme_draws_weights_and_biases_in_their_ranges():
    m = make_input_map(InputScheme("weighted", 0.4), 500, seed=1)
    assert np.all(np.abs(m.weights) <= 0.4)
    assert np.all((np.abs(m.bias) >= 1.0) & (np.abs(m.bias) <= 2.0))
    assert 0.35 < np.mean(m.bias > 0) < 0.65
    np.testing.assert_allclose(m.voltages(0.0), m.bias)


def test_weighted_scheme_is_seeded():
    a = make_input_map(InputScheme(), 25, seed=3)
    b = make_input_map(InputScheme(), 25, seed=3)
    c = make_input_map(InputScheme(), 25, seed=4)
    np.testing.assert_array_equal(a.weights, b.weights)
    assert not np.array_equal(a.weights, c.weights)


def test_normalisations_round_trip_and_scale():
    y = np.random.default_rng(0).normal(2.0, 0.5, 1000)
    for kind in ("centred", "standardised"):
        n = Normaliser.fit(y, kind)
        np.testing.assert_allclose(n.inverse(n.forward(y)), y)
        assert abs(n.forward(y).mean()) < 1e-12
    assert Normaliser.fit(y, "standardised").forward(y).std() == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"kind": "random"}, "kind"),
        ({"alpha": 0.0}, "alpha"),
        ({"alpha": float("inf")}, "alpha"),
        ({"normalisation": "minmax"}, "normalisation"),
    ],
)
def test_bad_schemes_are_refused_by_name(kwargs, name):
    with pytest.raises(ValueError, match=name):
        InputScheme(**kwargs)
