"""Short-term memory (paper Figs. 1-2): drive the network, remove the drive, watch it relax.

The paper drives the network with the Mackey–Glass signal on every input electrode and
then drops the drive "below V_reset"; the network conductance falls back to its off
value as the junction states decay (the last case of Eq. 1, :eq:`eq-junction-state`).
:func:`mackey_glass_drive` builds that drive; :func:`decay_after_drive` runs it, then
holds every electrode at 0 V with a finer step from the states at the drop, once per
set of junction constants, and records the network conductance; the decay times come
from :func:`nwnbook.task.metrics.decay_time`.

With every electrode at 0 V every node is at 0 V (Kirchhoff's laws have no other
solution), so every junction voltage is 0 and Eq. 1 decays every state at the same
rate ``eta b V_reset``, whatever the network, the electrodes or the drive before:
:func:`state_decay_times` gives when the last junction leaves the on state and when it
reaches zero, and :func:`conductance_decay_bound` the network conductance that no run
can exceed after the drop. For a drop to 0 V those bounds, not the network, set the
decay time of this model (0.1 s and 0.3 s with the published constants); a drop to a
level between 0 and V_reset decays more slowly and is not covered by them.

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

from dataclasses import dataclass, field

import numpy as np

from ..errors import check_int, check_real
from ..model import JunctionParams, NanowireNetwork, Record, Simulator
from ..model.junction import conductance
from .inputs import InputScheme, Normaliser, make_input_map
from .mackey_glass import MackeyGlass
from .metrics import decay_time

__all__ = [
    "VARIANTS",
    "DecayRun",
    "Relaxation",
    "all_on_conductance",
    "conductance_decay_bound",
    "decay_after_drive",
    "mackey_glass_drive",
    "state_decay_times",
]


@dataclass(frozen=True)
class Relaxation:
    """How the network relaxes after the drop: junction constants and the input level.

    Parameters
    ----------
    params : JunctionParams
        Junction constants after the drop (the drive before it uses the published ones).
    off_level : float
        Voltage (V, >= 0) on every input after the drop. The paper drops the input
        "below V_reset", which 0 V (the default) satisfies and so does any level under
        ``params.v_reset``.
    """

    params: JunctionParams = field(default_factory=JunctionParams)
    off_level: float = 0.0

    def __post_init__(self) -> None:
        v_reset = self.params.v_reset
        check_real(
            f"off_level (below v_reset = {v_reset} V)",
            self.off_level,
            0,
            v_reset,
            high_open=True,
            unit="V",
        )


VARIANTS = {
    "published decay": Relaxation(),
    "stop at zero": Relaxation(JunctionParams(decay_stops_at_zero=True)),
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
    variants: dict[str, Relaxation] | None = None,
) -> DecayRun:
    """Run ``drive`` (recording its last ``shown`` steps), then ``off_s`` seconds after the
    drop once per relaxation, each from the states at the drop.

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
        Seconds after the drop, simulated every ``dt / fine_factor``.
    fine_factor : int
        How much finer the relaxation step is.
    variants : dict of str to Relaxation, optional
        The relaxations after the drop (junction constants and input level); default
        :data:`VARIANTS`.
    """
    shown = check_int("shown", shown, 1, len(drive))
    check_real("off_s", off_s, low=0, low_open=True, unit="s")
    fine_factor = check_int("fine_factor", fine_factor, low=1)
    sim = Simulator(network, inputs, ground, dt)
    sim.run(drive[:-shown], record=Record(nodes=None))
    last = sim.run(drive[-shown:], record=Record(nodes=None, network_conductance=True))
    lambda_at_drop = sim.lam.copy()
    fine_dt = dt / fine_factor
    n_off = round(off_s / fine_dt)
    after = {}
    for name, relax in (variants or VARIANTS).items():
        off = np.full((n_off, len(inputs)), relax.off_level)
        sim_off = Simulator(
            network, inputs, ground, fine_dt, params=relax.params, lambda0=lambda_at_drop
        )
        after[name] = sim_off.run(
            off, record=Record(nodes=None, network_conductance=True)
        ).network_conductance
    return DecayRun(drive[-shown:], last.network_conductance, after, dt, fine_dt, lambda_at_drop)


def state_decay_times(params: JunctionParams | None = None) -> dict[str, float]:
    """When the junction states are back, with every junction voltage at 0.

    With ``|V| = 0 < V_reset``, Eq. 1 gives ``d|lambda|/dt = -eta b V_reset`` for every
    junction, so a state starting at most at ``lambda_max`` is below ``lambda_crit``
    (off: the tunnelling gap is open) after ``t_off`` and at zero after ``t_zero``:

    .. math::

        t_\\mathrm{off} = \\frac{\\lambda_\\max - \\lambda_\\mathrm{crit}}
        {\\eta b V_\\mathrm{reset}}, \\qquad
        t_\\mathrm{zero} = \\frac{\\lambda_\\max}{\\eta b V_\\mathrm{reset}}

    Returns
    -------
    dict
        ``rate`` (V s per s), ``off`` and ``zero`` (s): 0.05, 0.1 and 0.3 with the
        published constants.
    """
    p = params or JunctionParams()
    rate = p.eta * p.boost * p.v_reset
    return {
        "rate": rate,
        "off": (p.lambda_max - p.lambda_crit) / rate,
        "zero": p.lambda_max / rate,
    }


def all_on_conductance(
    network: NanowireNetwork,
    inputs: np.ndarray,
    ground: np.ndarray,
    params: JunctionParams | None = None,
) -> float:
    """Network conductance (S) with every junction on (``lambda = lambda_max``): the
    ``all_on`` of :func:`conductance_decay_bound`."""
    p = params or JunctionParams()
    lam = np.full(network.n_edges, p.lambda_max)
    sim = Simulator(network, inputs, ground, 1.0, params=p, lambda0=lam)
    record = Record(nodes=None, network_conductance=True)
    return float(sim.run(np.zeros((1, len(inputs))), record=record).network_conductance[0])


def conductance_decay_bound(
    t: np.ndarray, all_on: float, params: JunctionParams | None = None, dt: float = 0.0
) -> np.ndarray:
    """The largest network conductance (S) possible ``t`` seconds after a drop to 0 V.

    Every junction state is at most ``lambda_max - rate t`` (:func:`state_decay_times`),
    so every junction conductance is at most ``g(lambda_max - rate t)``, and by
    Rayleigh's monotonicity the network conductance is at most that of the same network
    with every junction at that conductance: ``all_on g(lambda_max - rate t) / g_on``.

    Parameters
    ----------
    t : numpy.ndarray, shape (T,)
        Seconds after the drop (>= 0).
    all_on : float
        Network conductance (S) with every junction on (``lambda = lambda_max``).
    params : JunctionParams, optional
    dt : float
        Time step (s) of the simulation compared: the published decay branch leaves a
        state chattering within ``rate dt`` of zero, so the bound's state never goes
        below that.
    """
    p = params or JunctionParams()
    t = np.asarray(t, dtype=float)
    rate = state_decay_times(p)["rate"]
    lam = np.clip(p.lambda_max - rate * t, rate * dt, p.lambda_max)
    g = conductance(lam, p)
    g_on = conductance(np.array([p.lambda_max]), p)[0]
    return all_on * g / g_on
