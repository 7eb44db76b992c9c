"""Figures of the studies beyond the paper (chapter 7): accuracy against the network size
and against the size of the non-VN readout subset, one dot a realisation
(:mod:`nwnbook.pipeline.beyond`).

================================  ========================================  =======
function                          draws                                     chapter
================================  ========================================  =======
:func:`accuracy_against_size`     accuracy and valid time per network size  7
:func:`accuracy_against_readout`  accuracy per readout-subset size          7
================================  ========================================  =======
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..pipeline.records import Evaluation
from ..task import metric_key
from .panels import log_ticks, metric_values, windows

__all__ = ["accuracy_against_readout", "accuracy_against_size"]


def accuracy_against_size(by_size: Mapping[int, Evaluation]) -> Figure:
    """Autonomous accuracy and valid prediction time of every realisation per network size.

    Parameters
    ----------
    by_size : mapping of int to Evaluation
        Network nodes to the evaluation at that size
        (:func:`nwnbook.pipeline.beyond.network_size`).

    Returns
    -------
    Figure
        Two axes on a log node axis: accuracy (diverged runs at 0) and valid steps.
    """
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4), constrained_layout=True)
    window = windows(next(iter(by_size.values())))[0]
    for n, ev in by_size.items():
        acc = metric_values(ev, metric_key("accuracy", window))
        vpt = metric_values(ev, "valid_steps")
        axes[0].scatter(np.full(acc.size, n), np.clip(acc, 0, 1), color="tab:red", s=18)
        axes[1].scatter(np.full(vpt.size, n), vpt, color="tab:blue", s=18)
    for ax in axes:
        log_ticks(ax, list(by_size), "network nodes")
    axes[0].set(ylabel=f"autonomous accuracy (T = {window})", ylim=(None, 1.0))
    axes[1].set(ylabel="valid prediction time (steps)")
    return fig


def accuracy_against_readout(by_count: Mapping[int | None, Evaluation]) -> Figure:
    """Autonomous accuracy of every realisation (dots) and its mean (bar) per readout size.

    Parameters
    ----------
    by_count : mapping of int or None to Evaluation
        Readout-subset size (None: every free node, drawn at the free-node count) to
        its evaluation (:func:`nwnbook.pipeline.beyond.readout_subsets`).

    Returns
    -------
    Figure
        One axes on a log readout-size axis; diverged runs at 0.
    """
    fig, ax = plt.subplots(figsize=(5.5, 3.4), constrained_layout=True)
    ticks = []
    for k, ev in by_count.items():
        n = ev.records[0].config.n_free if k is None else k
        window = windows(ev)[0]
        acc = np.clip(metric_values(ev, metric_key("accuracy", window)), 0, 1)
        ax.scatter(np.full(acc.size, n), acc, color="tab:red", s=18)
        ax.scatter([n], [np.mean(acc)], marker="_", s=300, color="k")
        ticks.append(n)
    log_ticks(ax, ticks, "readout nodes (all free nodes on the right)")
    ax.set(ylabel=f"autonomous accuracy (T = {window})", ylim=(None, 1.0))
    return fig
