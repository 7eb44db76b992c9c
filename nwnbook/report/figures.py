"""The book's figures, one function a figure, from typed records and arrays to a Figure.

Every function draws what it is given and returns a :class:`matplotlib.figure.Figure`;
the chapters glue it (:func:`nwnbook.report.style.glue_figure`). Nothing simulates:
trajectories are read from saved runs (:meth:`~nwnbook.pipeline.records.Evaluation.load_run`)
and small derived quantities (delay embedding, spectra, NRMSE) come from
:mod:`nwnbook.task.metrics`. The functions live in modules named for what they draw
and are collected here for the chapters:

================================  ==========================================  ===  ==========
function                          draws                                       ch.  module
================================  ==========================================  ===  ==========
:func:`wire_drop`                 wires and junctions of a network            1    network
:func:`conductance_snapshots`     junction conductances at chosen steps       1    network
:func:`degree_histograms`         degree histograms of several networks       1    network
:func:`conductance_decay`         drive and network conductance at a drop     2    network
:func:`training_and_autonomy`     teacher-forced and autonomous prediction    3    prediction
:func:`accuracy_by_case`          accuracy of every realisation per case      3    prediction
:func:`phase_portraits`           true and predicted delay attractors         4    prediction
:func:`spectra`                   normalised PSDs of every realisation        4    prediction
:func:`error_against_horizon`     NRMSE over the first T steps against T      4    prediction
:func:`optimisation_history`      tuning accuracy of every trial              5    tuning
:func:`hyperparameter_slices`     tuning accuracy against each parameter      5    tuning
:func:`paper_comparison`          headline metrics beside the paper's         6    prediction
:func:`accuracy_against_size`     accuracy and valid time per network size    7    sizes
:func:`accuracy_against_readout`  accuracy per readout-subset size            7    sizes
================================  ==========================================  ===  ==========
"""

from __future__ import annotations

from .network import conductance_decay, conductance_snapshots, degree_histograms, wire_drop
from .prediction import (
    accuracy_by_case,
    error_against_horizon,
    paper_comparison,
    phase_portraits,
    spectra,
    training_and_autonomy,
)
from .sizes import accuracy_against_readout, accuracy_against_size
from .tuning import hyperparameter_slices, optimisation_history

__all__ = [
    "accuracy_against_readout",
    "accuracy_against_size",
    "accuracy_by_case",
    "conductance_decay",
    "conductance_snapshots",
    "degree_histograms",
    "error_against_horizon",
    "hyperparameter_slices",
    "optimisation_history",
    "paper_comparison",
    "phase_portraits",
    "spectra",
    "training_and_autonomy",
    "wire_drop",
]
