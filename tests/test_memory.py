"""Short-term memory (Figs. 1-2): the drive, its removal and the relaxation."""

from __future__ import annotations

import numpy as np
import pytest

from nwnbook.model import Record, Simulator, choose_electrodes, paper_network
from nwnbook.task.memory import decay_after_drive, mackey_glass_drive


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
