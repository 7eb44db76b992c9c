"""Ridge readout with a skip connection (paper Eq. 3-4) and the VN feature layout."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.task.readout import fit_ridge, select_readout_nodes, vn_features


def _synthetic(n=400, d=12, seed=0):
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(n, d))
    w = rng.normal(size=d)
    skip = rng.normal(size=n)
    return x, w, skip, x @ w + skip


def test_skip_connection_ridge_recovers_a_known_linear_map():
    x, w, skip, target = _synthetic()
    readout = fit_ridge(x, target, skip, ridge=1e-10)
    np.testing.assert_allclose(readout.weights, w, atol=1e-8)
    np.testing.assert_allclose(readout.predict(x, skip), target, atol=1e-8)


def test_the_readout_learns_the_residual_not_the_signal():
    x, _, skip, _ = _synthetic()
    readout = fit_ridge(x, skip, skip, ridge=1e-6)  # target equal to the skip input
    np.testing.assert_allclose(readout.weights, 0.0, atol=1e-12)


def test_dual_form_equals_the_primal_solution():
    rng = np.random.default_rng(1)
    x, y, skip = rng.normal(size=(30, 80)), rng.normal(size=30), rng.normal(size=30)
    dual = fit_ridge(x, y, skip, ridge=0.3)
    lam = 0.3
    primal = np.linalg.solve(x.T @ x + lam * np.eye(80), x.T @ (y - skip))
    assert dual.solver == "cholesky-dual"
    np.testing.assert_allclose(dual.weights, primal, atol=1e-10)


def test_ridge_matches_eq4_on_the_primal_side():
    x, _, skip, target = _synthetic(seed=2)
    r = x.T  # d x N as in the paper
    w_paper = (target - skip) @ r.T @ np.linalg.inv(r @ r.T + 0.5 * np.eye(r.shape[0]))
    np.testing.assert_allclose(fit_ridge(x, target, skip, ridge=0.5).weights, w_paper, atol=1e-10)


def test_unpenalised_bias_is_recovered():
    x, _, skip, target = _synthetic(seed=3)
    readout = fit_ridge(x, target + 4.0, skip, ridge=1e-9, bias=True)
    assert readout.bias == pytest.approx(4.0, abs=1e-8)


def test_vn_features_group_the_sub_steps_of_each_input():
    v = np.arange(2 * 3 * 4).reshape(6, 4)  # 2 inputs x 3 sub-steps, 4 nodes
    f = vn_features(v, 3)
    assert f.shape == (2, 12)
    np.testing.assert_array_equal(f[1], v[3:6].ravel())


def test_readout_node_choice_is_seeded_and_within_candidates():
    cand = np.arange(10, 60)
    a = select_readout_nodes(cand, 20, seed=5)
    np.testing.assert_array_equal(a, select_readout_nodes(cand, 20, seed=5))
    assert set(a) <= set(cand) and len(set(a)) == 20


@pytest.mark.parametrize(("ridge", "message"), [(-1.0, "ridge"), (float("nan"), "ridge")])
def test_bad_ridge_is_refused(ridge, message):
    x, _, skip, target = _synthetic()
    with pytest.raises(ValueError, match=message):
        fit_ridge(x, target, skip, ridge=ridge)


def test_non_finite_features_are_refused():
    x, _, skip, target = _synthetic()
    x[0, 0] = np.nan
    with pytest.raises(ValueError, match="finite"):
        fit_ridge(x, target, skip, ridge=1.0)


def test_too_many_readout_nodes_are_refused():
    with pytest.raises(ValueError, match=r"n_readout must lie in \[1, 5\]"):
        select_readout_nodes(np.arange(5), 6, seed=0)
