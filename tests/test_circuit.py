"""Kirchhoff solve: the compiled PCG against the dense MNA reference, and KCL itself."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.model import preconditioners
from nwnbook.model.electrodes import check_electrodes, choose_electrodes
from nwnbook.model.junction import conductance
from nwnbook.model.laplacian import kcl_residual, reduced_laplacian, wiring
from nwnbook.model.mna import solve_mna_dense
from nwnbook.model.pcg import pcg_solve


def _setup(net, seed=0):
    rng = np.random.default_rng(seed)
    inputs, ground = choose_electrodes(net.n_nodes, 5, seed)
    g = conductance(rng.uniform(-0.015, 0.015, net.n_edges))
    volts = rng.uniform(-1, 1, inputs.size)
    free = np.setdiff1d(np.arange(net.n_nodes), np.concatenate([inputs, ground]))
    return inputs, ground, g, volts, free


def _pcg(net, inputs, ground, g, volts, free, mode, precond_g=None):
    n = net.n_nodes
    w = wiring(net.edges, n, inputs, ground)
    np.testing.assert_array_equal(w.free, free)
    v = np.zeros(n)
    v[inputs] = volts
    pc = preconditioners.build(mode, g if precond_g is None else precond_g, net.edges, n, free)
    assert preconditioners.prepare(pc, g, w.fa, w.fb) == 0
    work = np.zeros((6, free.size))
    its = pcg_solve(v, g, w, pc, 1e-13, 5000, work)
    return v, its


@pytest.mark.parametrize("mode", preconditioners.KINDS)
def test_pcg_matches_dense_mna_reference(small_network, mode):
    inputs, ground, g, volts, free = _setup(small_network)
    v, its = _pcg(small_network, inputs, ground, g, volts, free, mode)
    ref = solve_mna_dense(
        g,
        small_network.edges,
        small_network.n_nodes,
        np.concatenate([inputs, ground]),
        np.concatenate([volts, [0.0]]),
    )
    assert its >= 0
    assert np.max(np.abs(v - ref)) <= 1e-10 * np.max(np.abs(volts))


@pytest.mark.parametrize("mode", [k for k in preconditioners.KINDS if k != "jacobi"])
def test_a_fresh_factor_or_inverse_converges_within_two_iterations(small_network, mode):
    # An exact preconditioner leaves only round-off to CG: 1 iteration in float64, 2 in
    # float32 (a factor applied wrongly, e.g. its two triangular solves swapped, needs
    # dozens and would still converge, so only the count shows it).
    inputs, ground, g, volts, free = _setup(small_network)
    _, its = _pcg(small_network, inputs, ground, g, volts, free, mode)
    assert 1 <= its <= 2


@pytest.mark.parametrize("mode", ["chol", "dense", "lowrank"])
def test_pcg_with_a_stale_preconditioner_still_converges(small_network, mode):
    inputs, ground, g, volts, free = _setup(small_network)
    stale = conductance(np.random.default_rng(7).uniform(-0.015, 0.015, small_network.n_edges))
    v, its = _pcg(small_network, inputs, ground, g, volts, free, mode, precond_g=stale)
    ref = solve_mna_dense(
        g,
        small_network.edges,
        small_network.n_nodes,
        np.concatenate([inputs, ground]),
        np.concatenate([volts, [0.0]]),
    )
    assert its >= 1
    assert np.max(np.abs(v - ref)) <= 1e-10


def test_kirchhoff_current_law_holds_at_free_nodes(paper_size_network):
    net = paper_size_network
    inputs, ground, g, volts, free = _setup(net, seed=1)
    v, _ = _pcg(net, inputs, ground, g, volts, free, "dense")
    residual = kcl_residual(v, g, net.edges, free)
    input_current = np.abs(kcl_residual(v, g, net.edges, inputs)).sum()
    assert np.max(np.abs(residual)) <= 1e-9 * input_current


def test_free_voltages_lie_within_the_electrode_range(small_network):
    inputs, ground, g, volts, free = _setup(small_network, seed=2)
    v, _ = _pcg(small_network, inputs, ground, g, volts, free, "dense")
    low, high = min(volts.min(), 0.0), max(volts.max(), 0.0)
    assert np.all(v[free] >= low - 1e-12) and np.all(v[free] <= high + 1e-12)


def test_electrode_currents_sum_to_zero(small_network):
    inputs, ground, g, volts, free = _setup(small_network, seed=3)
    v, _ = _pcg(small_network, inputs, ground, g, volts, free, "dense")
    electrodes = np.concatenate([inputs, ground])
    currents = kcl_residual(v, g, small_network.edges, electrodes)
    assert abs(currents.sum()) <= 1e-12 * np.abs(currents).sum()


def test_choose_electrodes_is_seeded_and_disjoint():
    a = choose_electrodes(100, 25, 4)
    b = choose_electrodes(100, 25, 4)
    np.testing.assert_array_equal(a[0], b[0])
    assert not set(a[0]) & set(a[1])


@pytest.mark.parametrize(
    ("inputs", "ground", "message"),
    [
        ([0, 1], [1], "ground must not be among the inputs"),
        ([0, 0], [2], "inputs must not repeat"),
        ([0, 99], [2], r"inputs must lie in \[0, 9\]"),
        ([], [2], "inputs must be a non-empty"),
        ([0, 1], [-1], "ground must lie"),
        (list(range(9)), [9], "free node"),
    ],
)
def test_bad_electrodes_are_refused_by_name(inputs, ground, message):
    with pytest.raises(ValueError, match=message):
        check_electrodes(10, inputs, ground)


def test_lowrank_correction_inverts_the_changed_matrix_exactly(small_network):
    net = small_network
    _, _, g0, _, free = _setup(net, seed=4)
    pos = -np.ones(net.n_nodes, dtype=np.int64)
    pos[free] = np.arange(free.size)
    fa, fb = pos[net.edges[:, 0]], pos[net.edges[:, 1]]
    g = g0.copy()
    changed = np.random.default_rng(5).choice(net.n_edges, 6, replace=False)
    g[changed] *= np.array([1e3, 1e-3, 50.0, 0.2, 7.0, 1e2])
    pc = preconditioners.build("lowrank", g0, net.edges, net.n_nodes, free)
    assert preconditioners.prepare(pc, g, fa, fb) == 0
    r = np.random.default_rng(6).standard_normal(free.size)
    z = np.zeros(free.size)
    preconditioners.apply(pc, np.ones(free.size), r, z)
    exact = np.linalg.solve(reduced_laplacian(g, net.edges, net.n_nodes, free), r)
    np.testing.assert_allclose(z, exact, rtol=1e-8, atol=1e-8 * np.abs(exact).max())


def test_float32_reduced_laplacian_is_the_float64_one_rounded_once(small_network):
    *_, g, _, free = _setup(small_network)
    exact = reduced_laplacian(g, small_network.edges, small_network.n_nodes, free)
    single = reduced_laplacian(g, small_network.edges, small_network.n_nodes, free, np.float32)
    assert single.dtype == np.float32
    np.testing.assert_array_equal(single, exact.astype(np.float32))
