"""The reservoirs: a nanowire network of memristive junctions solved by Kirchhoff's laws
(the paper's physical model), and two software reservoirs it is compared with.

Data flows one way through the modules: the wire drop builds a graph
(:mod:`~nwnbook.model.network`); electrodes split its nodes into inputs, grounds and
free nodes (:mod:`~nwnbook.model.electrodes`); junction states set conductances
(:mod:`~nwnbook.model.junction`, paper Eq. 1); the weighted Laplacian
(:mod:`~nwnbook.model.laplacian`) and preconditioned conjugate gradients
(:mod:`~nwnbook.model.pcg`, :mod:`~nwnbook.model.preconditioners`) give the node
voltages, checked against the dense reference (:mod:`~nwnbook.model.mna`); the time loop
(:mod:`~nwnbook.model.simulate`) advances the states and records what is asked. The
baselines are an echo state network (:mod:`~nwnbook.model.esn`) and the NG-RC feature
map (:mod:`~nwnbook.model.nvar`).

Nothing here imports Optuna or matplotlib.
"""

from .electrodes import choose_electrodes
from .junction import JunctionParams, conductance, update_state
from .network import NanowireNetwork, WireDrop, drop_wires, paper_network
from .simulate import Record, SimulationResult, Simulator, SolverOptions, simulate

__all__ = [
    "JunctionParams",
    "NanowireNetwork",
    "Record",
    "SimulationResult",
    "Simulator",
    "SolverOptions",
    "WireDrop",
    "choose_electrodes",
    "conductance",
    "drop_wires",
    "paper_network",
    "simulate",
    "update_state",
]
