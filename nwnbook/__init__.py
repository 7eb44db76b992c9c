"""nwnbook: a simulated neuromorphic nanowire network as a physical reservoir computer.

The package implements the model and pipeline of *Autonomous Chaotic Time Series
Prediction using Physical Neuromorphic Networks*: the wire-drop network
(:mod:`nwnbook.network`), the memristive junction (:mod:`nwnbook.junction`, paper Eq. 1),
the Kirchhoff solve (:mod:`nwnbook.circuit`) and the time loop
(:mod:`nwnbook.simulate`).
"""

from .circuit import choose_electrodes
from .junction import JunctionParams, conductance, update_state
from .network import NanowireNetwork, WireDrop, drop_wires, paper_network
from .simulate import Record, SimulationResult, Simulator, SolverOptions, simulate

__version__ = "0.1.0"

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
