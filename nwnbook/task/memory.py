"""Short-term memory (paper Figs. 1-2): drive the network, remove the drive, watch it relax.

The paper drives the network with the Mackey–Glass signal on every input electrode and
then drops the drive "below V_reset"; the network conductance falls back to its off
value as the junction states decay (the last case of Eq. 1, :eq:`eq-junction-state`).
:func:`mackey_glass_drive` builds that drive; :func:`decay_after_drive` runs it, then
holds every electrode at 0 V with a finer step from the states at the drop, once per
set of junction constants, and records the network conductance; the decay times come
from :func:`nwnbook.task.metrics.decay_time`.

Examples
--------
>>> from nwnbook.model import choose_electrodes, paper_network
>>> net = paper_network(seed=0, n_nodes=40)
>>> inputs, ground = choose_electrodes(net.n_nodes, 4, seed=0)
>>> drive = mackey_glass_drive(400, len(inputs), seed=0)
>>> run = decay_after_drive(net, inputs, ground, drive, dt=0.05, shown=100, off_s=1.0)
>>> run.before.shape, sorted(run.after), run.after["published decay"].shape
((100,), ['published decay', 'stop at zero'], (200,))
>>> bool(run.after["published decay"][-1] < run.before[-1])   # the network relaxes
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import check_int, check_real
from ..model import JunctionParams, NanowireNetwork, Record, Simulator
from .inputs import InputScheme, Normaliser, make_input_map
from .mackey_glass import MackeyGlass
from .metrics import decay_time

__all__ = ["DecayRun", "decay_after_drive", "mackey_glass_drive"]

VARIANTS = {
    "published decay": JunctionParams(),
    "stop at zero": JunctionParams(decay_stops_at_zero=True),
}
"""The two decay branches compared by default: the published one and the stop at zero."""


def mackey_glass_drive(
    n_steps: int, n_inputs: int, seed: int, alpha: float = 1.0, tau: int = 18
) -> np.ndarray:
    """The same mean-centred Mackey–Glass signal on every input, ``alpha`` V per unit.

    The paper's "same MG input signal" on the inputs (the ``uniform`` input scheme).

    Returns
    -------
    numpy.ndarray, shape (n_steps, n_inputs)
        Electrode voltages (V).
    """
    y = MackeyGlass(tau=tau).generate(n_steps)
    u = Normaliser.fit(y, "centred").forward(y)
    return make_input_map(InputScheme("uniform", alpha=alpha), n_inputs, seed=seed).voltages(u)


@dataclass(frozen=True)
class DecayRun:
    """The network conductance before and after the drive is removed.

    Attributes
    ----------
    drive : numpy.ndarray, shape (shown, K)
        The last ``shown`` drive values (V) before the drop.
    before : numpy.ndarray, shape (shown,)
        Network conductance (S) during them, every ``dt``.
    after : dict of str to numpy.ndarray, shape (off_steps,)
        Network conductance (S) at 0 V every ``fine_dt``, for each set of junction
        constants, from the states at the drop.
    dt, fine_dt : float
        The driven and the relaxation time steps (s).
    lambda_at_drop : numpy.ndarray, shape (E,)
        Junction states (V s) at the drop.
    """

    drive: np.ndarray
    before: np.ndarray
    after: dict[str, np.ndarray]
    dt: float
    fine_dt: float
    lambda_at_drop: np.ndarray

    def decay_times(self, name: str, fractions=(0.5, 0.9, 0.99)) -> list[float]:
        """Seconds after the drop to cover each fraction of the fall (variant ``name``)."""
        g = np.concatenate([self.before[-1:], self.after[name]])
        return [decay_time(g, self.fine_dt, 0, f) for f in fractions]


def decay_after_drive(
    network: NanowireNetwork,
    inputs: np.ndarray,
    ground: np.ndarray,
    drive: np.ndarray,
    dt: float,
    shown: int = 300,
    off_s: float = 10.0,
    fine_factor: int = 10,
    variants: dict[str, JunctionParams] | None = None,
) -> DecayRun:
    """Run ``drive`` (recording its last ``shown`` steps), then ``off_s`` seconds at 0 V.

    Parameters
    ----------
    network, inputs, ground
        The network and its electrodes.
    drive : numpy.ndarray, shape (S, K)
        Electrode voltages (V), one row every ``dt`` seconds.
    dt : float
        Driven time step (s).
    shown : int
        Driven steps recorded before the drop (``1 <= shown <= S``).
    off_s : float
        Seconds at 0 V after the drop, simulated every ``dt / fine_factor``.
    fine_factor : int
        How much finer the relaxation step is.
    variants : dict of str to JunctionParams, optional
        Junction constants of the relaxation runs; default :data:`VARIANTS`. The
        driven part uses the published constants.
    """
    shown = check_int("shown", shown, 1, len(drive))
    check_real("off_s", off_s, low=0, low_open=True, unit="s")
    fine_factor = check_int("fine_factor", fine_factor, low=1)
    sim = Simulator(network, inputs, ground, dt)
    sim.run(drive[:-shown], record=Record(nodes=None))
    last = sim.run(drive[-shown:], record=Record(nodes=None, network_conductance=True))
    lambda_at_drop = sim.lam.copy()
    fine_dt = dt / fine_factor
    off = np.zeros((round(off_s / fine_dt), len(inputs)))
    after = {}
    for name, params in (variants or VARIANTS).items():
        relax = Simulator(network, inputs, ground, fine_dt, params=params, lambda0=lambda_at_drop)
        after[name] = relax.run(
            off, record=Record(nodes=None, network_conductance=True)
        ).network_conductance
    return DecayRun(drive[-shown:], last.network_conductance, after, dt, fine_dt, lambda_at_drop)
