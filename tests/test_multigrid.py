"""The multigrid preconditioner: a symmetric positive definite V-cycle whose finest level
follows the current conductances, and what it buys over Jacobi."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.errors import NwnbookError
from nwnbook.model import preconditioners
from nwnbook.model.electrodes import choose_electrodes
from nwnbook.model.junction import conductance
from nwnbook.model.laplacian import kcl_residual, reduced_laplacian, wiring
from nwnbook.model.mna import solve_mna_dense
from nwnbook.model.multigrid import apply_amg, build_amg, prepare_amg
from nwnbook.model.network import paper_network
from nwnbook.model.pcg import pcg_solve
from nwnbook.model.simulate import Record, Simulator, SolverOptions


@pytest.fixture(scope="module")
def network():
    return paper_network(5, n_nodes=400)


def _problem(net, seed=0):
    rng = np.random.default_rng(seed)
    inputs, ground = choose_electrodes(net.n_nodes, 8, seed)
    w = wiring(net.edges, net.n_nodes, inputs, ground)
    g = conductance(rng.uniform(-0.015, 0.015, net.n_edges))  # mixed on/off junctions
    return inputs, ground, w, g, rng.uniform(-1, 1, inputs.size)


def _operator(state, diag):
    """The V-cycle as a dense matrix (its action on the unit vectors)."""
    n = diag.size
    out = np.zeros((n, n))
    z = np.zeros(n)
    for i in range(n):
        e = np.zeros(n)
        e[i] = 1.0
        apply_amg(state, diag, e, z)
        out[:, i] = z
    return out


def test_the_vcycle_is_a_symmetric_positive_definite_operator(network):
    # on a finest level that has moved on from the conductances of the coarse levels
    _inputs, _ground, w, g, _ = _problem(network)
    g_new = conductance(np.random.default_rng(9).uniform(-0.015, 0.015, network.n_edges))
    state = build_amg(g, network.edges, network.n_nodes, w.free, max_coarse=20)
    assert state.n_levels >= 3
    prepare_amg(state, g_new, w.fa, w.fb)
    lff = reduced_laplacian(g_new, network.edges, network.n_nodes, w.free)
    m = _operator(state, np.diag(lff).copy())
    np.testing.assert_allclose(m, m.T, rtol=0, atol=1e-9 * np.abs(m).max())
    assert np.linalg.eigvalsh((m + m.T) / 2).min() > 0


def test_the_finest_level_takes_the_current_conductances(network):
    _inputs, _ground, w, g, _ = _problem(network)
    g_new = conductance(np.random.default_rng(9).uniform(-0.015, 0.015, network.n_edges))
    state = build_amg(g, network.edges, network.n_nodes, w.free, max_coarse=20)
    assert prepare_amg(state, g_new, w.fa, w.fb) == 0
    n0 = int(state.vec_off[1])
    ptr, col = state.op_ptr[: n0 + 1], state.op_col[: state.nz_off[1]]
    dense = np.zeros((n0, n0))
    for i in range(n0):
        dense[i, col[ptr[i] : ptr[i + 1]]] = state.op_val[ptr[i] : ptr[i + 1]]
    lff = reduced_laplacian(g_new, network.edges, network.n_nodes, w.free)
    np.testing.assert_array_equal(dense, lff - np.diag(np.diag(lff)))


def test_pcg_with_a_stale_hierarchy_matches_the_dense_reference(network):
    inputs, ground, w, g, volts = _problem(network)
    stale = conductance(np.random.default_rng(7).uniform(-0.015, 0.015, network.n_edges))
    pc = preconditioners.build("amg", stale, network.edges, network.n_nodes, w.free)
    preconditioners.prepare(pc, g, w.fa, w.fb)
    v = np.zeros(network.n_nodes)
    v[inputs] = volts
    its = pcg_solve(v, g, w, pc, 1e-13, 500, np.zeros((6, w.free.size)))
    ref = solve_mna_dense(
        g,
        network.edges,
        network.n_nodes,
        np.concatenate([inputs, ground]),
        np.concatenate([volts, np.zeros(ground.size)]),
    )
    assert its > 1  # stale: not an exact solve
    assert np.max(np.abs(v - ref)) <= 1e-10


def test_multigrid_needs_a_fraction_of_jacobis_iterations():
    net = paper_network(1, n_nodes=2000)
    inputs, _ground, w, g, volts = _problem(net, seed=1)
    counts = {}
    for kind in ("amg", "jacobi"):
        pc = preconditioners.build(kind, g, net.edges, net.n_nodes, w.free)
        preconditioners.prepare(pc, g, w.fa, w.fb)
        v = np.zeros(net.n_nodes)
        v[inputs] = volts
        counts[kind] = pcg_solve(v, g, w, pc, 1e-10, 2000, np.zeros((6, w.free.size)))
    assert 0 < counts["amg"] < counts["jacobi"] / 3


def test_the_multigrid_simulator_keeps_kirchhoff_and_refreshes_by_its_own_baseline(network):
    inputs, ground = choose_electrodes(network.n_nodes, 8, 0)
    rng = np.random.default_rng(2)
    drive = 0.05 * rng.uniform(0.5, 1.0, (1, inputs.size)) * np.linspace(1, 3, 40)[:, None]
    runs = {}
    for kind in ("amg", "chol"):
        sim = Simulator(network, inputs, ground, 0.05, solver=SolverOptions(preconditioner=kind))
        runs[kind] = sim.run(drive, record=Record(nodes="all", conductance=True))
        if kind == "amg":
            assert sim.refactors >= 2
    amg = runs["amg"]
    residual = kcl_residual(amg.node_voltages, amg.conductance, network.edges, sim.free)
    injected = np.abs(kcl_residual(amg.node_voltages, amg.conductance, network.edges, inputs))
    assert np.all(np.abs(residual).max(axis=1) <= 1e-9 * injected.sum(axis=1))
    # The switching cascade this ramp sets off amplifies round-off differences after a
    # few steps (Jacobi departs from the factor as fast), so only the start is compared.
    np.testing.assert_allclose(
        amg.node_voltages[:4], runs["chol"].node_voltages[:4], rtol=0, atol=1e-10
    )


@pytest.mark.parametrize(("kind", "baseline"), [("amg", None), ("chol", 2.0)])
def test_the_refresh_baseline_is_the_first_solve_for_multigrid_and_two_otherwise(
    network, kind, baseline
):
    inputs, ground = choose_electrodes(network.n_nodes, 8, 0)
    sim = Simulator(network, inputs, ground, 0.05, solver=SolverOptions(preconditioner=kind))
    first = sim.run(np.full((1, inputs.size), 0.2), record=Record(nodes=None)).iterations[0]
    assert first > 2 or kind == "chol"
    assert sim._excess[1] == (max(first, 1) if baseline is None else baseline)


def test_a_multilevel_snapshot_continues_bit_for_bit(network):
    inputs, ground = choose_electrodes(network.n_nodes, 8, 0)
    sim = Simulator(network, inputs, ground, 0.05, solver=SolverOptions(preconditioner="amg"))
    drive = 0.1 * np.random.default_rng(4).uniform(0.5, 1.0, (30, inputs.size))
    sim.run(drive[:10], record=Record(nodes=None))
    assert sim._pc.n_levels >= 2
    state = sim.snapshot()
    first = sim.run(drive[10:], record=Record(nodes="all")).node_voltages
    sim.restore(state)
    again = sim.run(drive[10:], record=Record(nodes="all")).node_voltages
    np.testing.assert_array_equal(first, again)


def test_duplicate_junctions_between_two_free_nodes_are_refused():
    edges = np.array([[0, 1], [1, 2], [1, 2], [2, 3]])
    with pytest.raises(NwnbookError, match="more than one junction"):
        build_amg(np.ones(4), edges, 4, free=np.array([1, 2]))
