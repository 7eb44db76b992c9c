"""Rates of rare divergences from counts: the interval, the odds, the runs a bound needs."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.errors import NwnbookError
from nwnbook.pipeline.rates import all_bounded, rate_interval, runs_to_bound


def test_the_interval_holds_the_observed_rate():
    rate, low, high = rate_interval(5, 80)
    assert rate == 5 / 80 and low < rate < high


def test_no_divergence_gives_a_zero_lower_end_and_the_exact_upper_end():
    rate, low, high = rate_interval(0, 40)
    assert rate == low == 0.0
    assert (1 - high) ** 40 == pytest.approx(0.025)  # one-sided 2.5 % at k = 0


def test_the_interval_covers_the_true_rate_at_least_as_often_as_stated():
    rng = np.random.default_rng(0)
    p, n = 0.06, 40
    hits = [
        rate_interval(int(k), n)[1] <= p <= rate_interval(int(k), n)[2]
        for k in rng.binomial(n, p, size=400)
    ]
    assert np.mean(hits) >= 0.95


def test_all_bounded_is_one_minus_the_rate_to_the_power_of_the_runs():
    assert all_bounded(0.1, 3) == pytest.approx(0.729)
    assert np.allclose(all_bounded(np.array([0.0, 1.0]), 5), [1.0, 0.0])


def test_runs_to_bound_follows_the_rule_of_three():
    assert runs_to_bound(0.01) == 299
    assert all_bounded(0.01, runs_to_bound(0.01)) <= 0.05 < all_bounded(0.01, 298)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: rate_interval(3, 2), "k (0 <= k <= n)"),
        (lambda: rate_interval(0, 0), "n"),
        (lambda: rate_interval(1, 2, confidence=1.0), "confidence"),
        (lambda: all_bounded(1.5, 3), "rate"),
        (lambda: all_bounded(float("nan"), 3), "rate"),
        (lambda: runs_to_bound(0.0), "rate"),
    ],
)
def test_bad_counts_and_rates_are_refused_by_name(call, name):
    with pytest.raises(NwnbookError, match=name.replace("(", r"\(").replace(")", r"\)")):
        call()
