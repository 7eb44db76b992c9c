"""nwnbook: a simulated neuromorphic nanowire network as a physical reservoir computer.

The package implements the model and pipeline of *Autonomous Chaotic Time Series
Prediction using Physical Neuromorphic Networks* in four layers whose imports run one
way:

- :mod:`nwnbook.model`: the physics (wire drop, junctions, Kirchhoff solve, time loop);
- :mod:`nwnbook.task`: the prediction task (series, inputs, readout, metrics, one run);
- :mod:`nwnbook.pipeline`: budgets, results layout, many runs, tuning, the protocol;
- :mod:`nwnbook.report`: the book's figure style and figure functions;

and :mod:`nwnbook.cli`, which parses the command line and calls them. Importing
``nwnbook`` loads the model and the task, not Optuna or matplotlib, and first points
numba's cache at a folder keyed by the package's source (:mod:`nwnbook.compiled`).
"""

from .compiled import configure_cache

configure_cache()

from .errors import NwnbookError  # noqa: E402 (after the cache is configured)
from .model import (  # noqa: E402
    JunctionParams,
    NanowireNetwork,
    Record,
    SimulationResult,
    Simulator,
    SolverOptions,
    WireDrop,
    choose_electrodes,
    conductance,
    drop_wires,
    paper_network,
    simulate,
    update_state,
)
from .task import ExperimentConfig, ExperimentResult, MackeyGlass, run_experiment  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    "ExperimentConfig",
    "ExperimentResult",
    "JunctionParams",
    "MackeyGlass",
    "NanowireNetwork",
    "NwnbookError",
    "Record",
    "SimulationResult",
    "Simulator",
    "SolverOptions",
    "WireDrop",
    "choose_electrodes",
    "conductance",
    "drop_wires",
    "paper_network",
    "run_experiment",
    "simulate",
    "update_state",
]
