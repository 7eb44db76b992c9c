"""The book's figures, one function a figure, from typed records and arrays to a Figure.

Every function draws what it is given and returns a :class:`matplotlib.figure.Figure`;
the chapters glue it (:func:`nwnbook.report.style.glue_figure`). Nothing simulates:
trajectories are read from saved runs
(:meth:`~nwnbook.pipeline.records.Evaluation.load_run`) and small derived quantities
(delay embedding, spectra, NRMSE) come from :mod:`nwnbook.task.metrics`. The functions
live in modules named for what they draw and are collected here for the chapters (each
module lists its own):

- :mod:`nwnbook.report.network`: the network itself (chapters 1 and 2);
- :mod:`nwnbook.report.prediction`: predictions and their metrics (chapters 3, 4, 6);
- :mod:`nwnbook.report.tuning`: the Optuna studies (chapter 5);
- :mod:`nwnbook.report.sizes`: the studies beyond the paper (chapter 7);
- :mod:`nwnbook.report.departures`: the departures from the paper (chapter 8);
- :mod:`nwnbook.report.baselines`: the software baselines (chapter 9);
- :mod:`nwnbook.report.speed`: the simulator's cost against the network size (chapter 10);
- :mod:`nwnbook.report.systems`: the methods on other chaotic systems (chapter 11).
"""

from __future__ import annotations

from .baselines import error_by_method
from .departures import bounded_odds, factor_effects, long_horizon_error, window_ranges
from .network import (
    conductance_decay,
    conductance_snapshots,
    decay_readings,
    degree_histograms,
    wire_drop,
)
from .prediction import (
    accuracy_by_case,
    error_against_horizon,
    paper_comparison,
    phase_portraits,
    spectra,
    training_and_autonomy,
)
from .sizes import accuracy_against_readout, accuracy_against_size
from .speed import speed_against_size
from .systems import accuracy_by_system
from .tuning import hyperparameter_slices, optimisation_history, rescore_scatter

__all__ = [
    "accuracy_against_readout",
    "accuracy_against_size",
    "accuracy_by_case",
    "accuracy_by_system",
    "bounded_odds",
    "conductance_decay",
    "conductance_snapshots",
    "decay_readings",
    "degree_histograms",
    "error_against_horizon",
    "error_by_method",
    "factor_effects",
    "hyperparameter_slices",
    "long_horizon_error",
    "optimisation_history",
    "paper_comparison",
    "phase_portraits",
    "rescore_scatter",
    "spectra",
    "speed_against_size",
    "training_and_autonomy",
    "window_ranges",
    "wire_drop",
]
