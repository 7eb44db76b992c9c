"""Short-term memory (Figs. 1-2): the drive, its removal and the relaxation."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.model import JunctionParams, Record, Simulator, choose_electrodes, paper_network
from nwnbook.task.memory import (
    Relaxation,
    all_on_conductance,
    conductance_decay_bound,
    decay_after_drive,
    mackey_glass_drive,
    state_decay_times,
)


@pytest.fixture(scope="module")
def decay():
    net = paper_network(seed=2, n_nodes=40)
    inputs, ground = choose_electrodes(net.n_nodes, 4, seed=2)
    drive = mackey_glass_drive(600, len(inputs), seed=2, alpha=1.0)
    return net, inputs, ground, decay_after_drive(net, inputs, ground, drive, 0.05, off_s=2.0)


def test_the_drive_is_the_same_signal_on_every_input():
    drive = mackey_glass_drive(50, 3, seed=0, alpha=0.7)
    assert drive.shape == (50, 3)
    np.testing.assert_array_equal(drive[:, 0], drive[:, 2])
    assert abs(drive[:, 0].mean()) < 0.7  # mean-centred over its own length


def test_with_the_stop_at_zero_option_the_network_relaxes_to_its_all_off_conductance(decay):
    net, inputs, ground, run = decay
    all_off = Simulator(net, inputs, ground, run.fine_dt).run(
        np.zeros((1, len(inputs))), record=Record(nodes=None, network_conductance=True)
    )
    assert run.after["stop at zero"][-1] == pytest.approx(all_off.network_conductance[0], rel=1e-9)


def test_the_conductance_falls_after_the_drop(decay):
    *_, run = decay
    for name in run.after:
        assert run.after[name][-1] < run.before[-1]


def test_decay_times_grow_with_the_fraction_of_the_fall(decay):
    *_, run = decay
    times = run.decay_times("published decay", (0.5, 0.9, 0.99))
    assert 0 <= times[0] <= times[1] <= times[2] <= 2.0


def test_a_bad_relaxation_length_is_refused_by_name(decay):
    net, inputs, ground, _ = decay
    with pytest.raises(ValueError, match="off_s"):
        decay_after_drive(net, inputs, ground, np.zeros((10, 4)), 0.05, shown=5, off_s=0.0)


def test_the_published_constants_bring_every_state_back_within_0_1_and_0_3_s():
    times = state_decay_times()
    assert times["rate"] == pytest.approx(0.05)
    assert times["off"] == pytest.approx(0.1) and times["zero"] == pytest.approx(0.3)


def test_at_0_v_every_junction_state_falls_at_eta_b_v_reset(decay):
    net, inputs, ground, run = decay
    sim = Simulator(net, inputs, ground, run.fine_dt, lambda0=run.lambda_at_drop)
    steps = 20
    res = sim.run(np.zeros((steps, len(inputs))), record=Record(junction_state=True))
    assert np.abs(res.node_voltages).max() == 0.0  # no junction voltage at all
    rate, lam0 = state_decay_times()["rate"], np.abs(run.lambda_at_drop)
    far = lam0 > (steps + 1) * rate * run.fine_dt  # states that cannot reach zero yet
    expected = lam0[far] - rate * run.fine_dt * np.arange(1, steps + 1)[:, None]
    np.testing.assert_allclose(np.abs(res.junction_state[:, far]), expected, atol=1e-15)


def test_no_run_exceeds_the_conductance_bound_after_the_drop(decay):
    net, inputs, ground, run = decay
    g = run.after["published decay"]
    t = np.arange(g.size) * run.fine_dt
    bound = conductance_decay_bound(t, all_on_conductance(net, inputs, ground), dt=run.fine_dt)
    assert np.all(g <= bound * (1 + 1e-9))
    # No junction stays on after t_off, so the 99 % fall ends before the bound allows more.
    assert run.decay_times("published decay", (0.99,))[0] <= state_decay_times()["zero"]


def test_a_slower_decay_constant_keeps_the_network_conducting_longer(decay):

    slow = JunctionParams(boost=2.5)
    assert state_decay_times(slow)["off"] == pytest.approx(0.4)
    net, inputs, ground, _ = decay
    drive = mackey_glass_drive(600, len(inputs), seed=2, alpha=1.0)
    variants = {"b=10": Relaxation(), "b=2.5": Relaxation(slow)}
    both = decay_after_drive(net, inputs, ground, drive, 0.05, off_s=1.0, variants=variants)
    fast_g, slow_g = both.after["b=10"], both.after["b=2.5"]
    # 0.2 s after the drop: past the fast decay's t_off (0.1 s), before the slow one's.
    assert slow_g[40] > 100 * fast_g[40]
    # At 0 V the states fall linearly at a rate proportional to b: the same fall, 4x slower.
    np.testing.assert_allclose(slow_g[: 4 * 50 : 4], fast_g[:50], rtol=1e-6)


def test_a_drop_to_a_level_below_v_reset_is_accepted_and_a_negative_one_refused(decay):
    net, inputs, ground, _ = decay
    drive = mackey_glass_drive(40, len(inputs), seed=2)
    low = {"low": Relaxation(off_level=3.5e-3)}
    run = decay_after_drive(net, inputs, ground, drive, 0.05, shown=5, off_s=0.2, variants=low)
    assert run.after["low"].shape == (40,)
    for level in (-1.0, JunctionParams().v_reset):
        with pytest.raises(ValueError, match="off_level"):
            Relaxation(off_level=level)
