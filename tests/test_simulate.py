"""The time loop: invariants, switching under drive, decay, determinism, closed loop, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.model import preconditioners
from nwnbook.model.electrodes import choose_electrodes
from nwnbook.model.junction import JunctionParams, conductance, update_state
from nwnbook.model.laplacian import kcl_residual
from nwnbook.model.mna import solve_mna_dense
from nwnbook.model.simulate import Record, Simulator, SolverOptions, default_drive, simulate

DT = 0.05


def _sim(net, seed=0, n_inputs=5, **kw):
    inputs, ground = choose_electrodes(net.n_nodes, n_inputs, seed)
    return Simulator(net, inputs, ground, DT, **kw)


def _free(sim):
    return sim.free


@pytest.mark.parametrize("mode", preconditioners.KINDS)
def test_every_step_satisfies_kirchhoff_and_stays_in_range(small_network, mode):
    sim = _sim(small_network, solver=SolverOptions(preconditioner=mode))
    drive = default_drive(150, 5, DT, seed=1, amplitude=0.5)
    res = sim.run(drive, record=Record(conductance=True))
    residual = kcl_residual(res.node_voltages, res.conductance, small_network.edges, sim.free)
    currents = kcl_residual(res.node_voltages, res.conductance, small_network.edges, sim.inputs)
    assert np.all(np.abs(residual).max(axis=1) <= 1e-9 * np.abs(currents).sum(axis=1))
    slack = 10 * sim.solver.tolerance(sim.free.size) * np.abs(drive).max()
    low = np.minimum(drive.min(axis=1), 0.0)[:, None] - slack
    high = np.maximum(drive.max(axis=1), 0.0)[:, None] + slack
    assert np.all((res.node_voltages >= low) & (res.node_voltages <= high))


def test_one_step_matches_the_reference_loop(paper_size_network):
    net = paper_size_network
    sim = _sim(net, n_inputs=25)
    drive = default_drive(60, 25, DT, seed=2, amplitude=0.3)
    sim.run(drive[:50], record=Record(nodes=None))
    lam = sim.lam.copy()
    res = sim.run(drive[50:51])
    electrodes = np.concatenate([sim.inputs, sim.ground])
    ref = solve_mna_dense(
        conductance(lam), net.edges, net.n_nodes, electrodes, np.concatenate([drive[50], [0.0]])
    )
    assert np.max(np.abs(res.node_voltages[0] - ref)) <= 1e-9 * np.max(np.abs(ref))
    expected_lam = update_state(lam, ref[net.edges[:, 0]] - ref[net.edges[:, 1]], DT)
    np.testing.assert_allclose(sim.lam, expected_lam, atol=1e-12)


def test_conductance_recorded_at_step_s_is_the_one_used_to_solve_it(small_network):
    sim = _sim(small_network)
    res = sim.run(
        default_drive(20, 5, DT, seed=3), record=Record(conductance=True, junction_state=True)
    )
    np.testing.assert_allclose(res.conductance[0], conductance(np.zeros(small_network.n_edges)))
    np.testing.assert_allclose(res.conductance[1:], conductance(res.junction_state[:-1]))


def test_dc_drive_switches_junctions_on_and_conductance_rises(small_network):
    sim = _sim(small_network, n_inputs=1)
    res = sim.run(np.full((200, 1), 1.0), record=Record(nodes=None, network_conductance=True))
    g_net = res.network_conductance
    assert g_net[-1] > 100 * g_net[0]
    assert np.all(np.diff(g_net) >= -10 * sim.solver.tolerance(sim.free.size) * g_net[1:])


def test_conductance_decays_to_the_off_value_after_the_drive_stops(small_network):
    sim = _sim(small_network, n_inputs=1)
    sim.run(np.full((200, 1), 1.0), record=Record(nodes=None))
    on_g = sim.g.copy()
    res = sim.run(np.full((200, 1), 1e-3), record=Record(nodes=None, network_conductance=True))
    g_off = JunctionParams().g_off
    assert on_g.max() > 100 * g_off
    np.testing.assert_allclose(sim.g, g_off, rtol=1e-6)
    assert res.network_conductance[-1] < res.network_conductance[0] / 100


def test_network_conductance_equals_current_over_voltage_for_identical_inputs(small_network):
    sim = _sim(small_network)
    res = sim.run(np.full((30, 5), 0.4), record=Record(conductance=True, network_conductance=True))
    currents = kcl_residual(res.node_voltages, res.conductance, small_network.edges, sim.inputs)
    np.testing.assert_allclose(res.network_conductance, currents.sum(axis=1) / 0.4, rtol=1e-8)


def test_same_seed_gives_the_same_run(small_network):
    drive = default_drive(80, 5, DT, seed=4)
    a = _sim(small_network).run(drive).node_voltages
    b = _sim(small_network).run(drive).node_voltages
    np.testing.assert_array_equal(a, b)


def test_chunking_does_not_change_the_run(small_network):
    drive = default_drive(80, 5, DT, seed=5)
    a = _sim(small_network).run(drive, chunk=7).node_voltages
    b = _sim(small_network).run(drive, chunk=80).node_voltages
    np.testing.assert_array_equal(a, b)


def test_substeps_hold_each_input_value(small_network):
    drive = default_drive(10, 5, DT, seed=6)
    held = _sim(small_network).run(drive, substeps=4)
    expanded = _sim(small_network).run(np.repeat(drive, 4, axis=0))
    np.testing.assert_array_equal(held.node_voltages, expanded.node_voltages)
    assert held.node_voltages.shape == (40, small_network.n_nodes)


def test_recording_only_chosen_nodes(small_network):
    res = _sim(small_network).run(default_drive(10, 5, DT), record=Record(nodes=(3, 7)))
    full = _sim(small_network).run(default_drive(10, 5, DT))
    np.testing.assert_array_equal(res.node_voltages, full.node_voltages[:, [3, 7]])
    assert res.conductance.shape[0] == 0 and res.junction_state.shape[0] == 0


def test_closed_loop_sees_only_the_readout_and_matches_the_same_open_loop_drive(small_network):
    seen = []

    def feedback(k, readout):
        seen.append(readout.copy())
        return np.full(5, 0.2 + 0.5 * np.tanh(readout[-1, 0]))

    closed = _sim(small_network).run_closed_loop(
        np.full(5, 0.3), 12, feedback, substeps=2, record=Record(nodes=(0, 1))
    )
    assert len(seen) == 11 and seen[0].shape == (2, 2)
    open_loop = _sim(small_network).run(
        closed.electrode_voltages[::2], substeps=2, record=Record(nodes=(0, 1))
    )
    np.testing.assert_array_equal(closed.node_voltages, open_loop.node_voltages)


def test_simulate_wrapper_equals_simulator(small_network):
    inputs, ground = choose_electrodes(small_network.n_nodes, 5, 0)
    drive = default_drive(10, 5, DT)
    a = simulate(small_network, drive, inputs, ground, DT).node_voltages
    np.testing.assert_array_equal(a, _sim(small_network).run(drive).node_voltages)


@pytest.mark.parametrize(
    ("drive", "message"),
    [
        (np.full((5, 4), 0.1), r"drive must have shape \(steps, 5\)"),
        (np.array([[0.1, np.nan, 0, 0, 0]]), "drive must be finite"),
        (np.full((5, 5), np.inf), "drive must be finite"),
        (np.zeros((0, 5)), "drive must have shape"),
    ],
)
def test_bad_drives_are_refused(small_network, drive, message):
    with pytest.raises(ValueError, match=message):
        _sim(small_network).run(drive)


@pytest.mark.parametrize("dt", [0.0, -0.1, float("nan"), float("inf")])
def test_bad_time_steps_are_refused(small_network, dt):
    inputs, ground = choose_electrodes(small_network.n_nodes, 5, 0)
    with pytest.raises(ValueError, match="dt must be"):
        Simulator(small_network, inputs, ground, dt)


def test_bad_substeps_and_solver_options_are_refused(small_network):
    with pytest.raises(ValueError, match="substeps"):
        _sim(small_network).run(default_drive(3, 5, DT), substeps=0)
    with pytest.raises(ValueError, match="preconditioner"):
        SolverOptions(preconditioner="lu")
    with pytest.raises(ValueError, match="vtol"):
        SolverOptions(vtol=0.0)


def test_the_default_tolerance_is_tighter_for_jacobi_whose_error_estimate_falls_short():
    assert SolverOptions().tolerance(474) == 1e-10  # chol32: the estimate is close
    assert SolverOptions().tolerance(5000) == 1e-12  # jacobi
    assert SolverOptions(vtol=1e-8).tolerance(5000) == 1e-8


def test_bad_initial_state_is_refused(small_network):
    inputs, ground = choose_electrodes(small_network.n_nodes, 5, 0)
    with pytest.raises(ValueError, match="lambda0"):
        Simulator(small_network, inputs, ground, DT, lambda0=np.zeros(3))


@pytest.mark.parametrize("bad", [np.full(4, 0.1), np.array([0.1, np.nan, 0, 0, 0])])
def test_closed_loop_refuses_a_bad_feedback_value(small_network, bad):
    with pytest.raises(ValueError, match="feedback must return 5 finite voltages"):
        _sim(small_network).run_closed_loop(np.full(5, 0.3), 3, lambda k, r: bad)


def test_zero_drive_after_switching_converges_to_zero_volts(small_network):
    sim = _sim(small_network)
    sim.run(np.full((50, 5), 0.8), record=Record(nodes=None))
    res = sim.run(np.zeros((5, 5)))
    np.testing.assert_allclose(res.node_voltages[-1], 0.0, atol=1e-14)


def test_a_drive_that_switches_many_junctions_at_once_refreshes_before_the_solves(
    paper_size_network,
):
    net = paper_size_network
    inputs, ground = choose_electrodes(net.n_nodes, 25, seed=0)
    t = np.arange(400)
    drive = np.repeat((0.6 * np.sin(2 * np.pi * t / 40))[:, None], 25, axis=1)
    default = Simulator(net, inputs, ground, 0.05).run(drive)
    rent_only = Simulator(net, inputs, ground, 0.05, solver=SolverOptions(refactor_cost=1e9)).run(
        drive
    )
    assert default.refactors > 10
    assert default.iterations.mean() < 6  # never far behind a fresh factor (1-2 iterations)
    assert rent_only.iterations.mean() > 10 * default.iterations.mean()


@pytest.mark.parametrize("mode", preconditioners.KINDS)
def test_a_run_from_a_restored_snapshot_is_the_uninterrupted_run_bit_for_bit(small_network, mode):
    drive = default_drive(120, 5, DT, seed=4, amplitude=0.6)
    straight = _sim(small_network, solver=SolverOptions(preconditioner=mode))
    straight.run(drive[:60])
    expected = straight.run(drive[60:], record=Record(conductance=True))
    sim = _sim(small_network, solver=SolverOptions(preconditioner=mode))
    sim.run(drive[:60])
    state = sim.snapshot()
    sim.run(drive[60:] * -2.0)  # wander off
    for _ in range(2):  # a snapshot can be restored more than once
        sim.restore(state)
        again = sim.run(drive[60:], record=Record(conductance=True))
        np.testing.assert_array_equal(again.node_voltages, expected.node_voltages)
        np.testing.assert_array_equal(again.conductance, expected.conductance)
        np.testing.assert_array_equal(sim.lam, straight.lam)


def test_a_snapshot_of_another_network_is_refused(small_network, paper_size_network):
    small = _sim(small_network)
    with pytest.raises(ValueError, match="cannot be restored"):
        _sim(paper_size_network).restore(small.snapshot())
