"""Figures of the studies beyond the paper (chapter 7): non-VN tuned at each network size,
and non-VN read from readout subsets chosen by each criterion, one dot a realisation
(:mod:`nwnbook.pipeline.beyond`), beside the floors.

================================  ========================================  =======
function                          draws                                     chapter
================================  ========================================  =======
:func:`accuracy_against_size`     accuracy, valid time and cost per size    7
:func:`accuracy_against_readout`  accuracy and valid time per subset size   7
================================  ========================================  =======
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..pipeline.beyond import Tuned
from ..pipeline.records import Evaluation
from ..task import metric_key
from ..task.selection import SELECTIONS
from .panels import draw_floors, log_ticks, metric_values, windows
from .style import LABEL

__all__ = ["accuracy_against_readout", "accuracy_against_size"]

_REFERENCE_STYLE = {"vn": "tab:red", "esn": "tab:blue", "nvar": "tab:green"}
_CRITERIA = dict(
    zip(
        SELECTIONS,
        zip(("0.35", "tab:purple", "tab:olive", "tab:cyan", "tab:brown"), "ovsD^", strict=True),
        strict=True,
    )
)
"""Colour and marker of each readout-selection criterion, in the order of SELECTIONS."""


def _accuracy(ev: Evaluation) -> np.ndarray:
    """Accuracy at the score window of every run, diverged runs drawn at 0."""
    return np.clip(metric_values(ev, metric_key("accuracy", windows(ev)[0])), 0, 1)


def accuracy_against_size(
    by_size: Mapping[int, Tuned], references: Mapping[str, Evaluation] | None = None
) -> Figure:
    """Tuned accuracy, valid time and cost per network size, beside references and floors.

    Parameters
    ----------
    by_size : mapping of int to Tuned
        Network nodes to the tuned evaluation at that size
        (:func:`nwnbook.pipeline.beyond.tuned_sizes`).
    references : mapping of str to Evaluation, optional
        Method (``vn``, ``esn``, ``nvar``) to an evaluation drawn as a horizontal line at
        its mean (the protocol's tuned evaluations at the paper's size).

    Returns
    -------
    Figure
        Three axes on a log node axis: accuracy (diverged runs at 0) and valid time in
        Lyapunov times, one dot a realisation and the mean of the dots joined; the wall
        time of an evaluation run and of the tuning study's trials summed (s).
    """
    references = dict(references or {})
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), constrained_layout=True)
    sizes = list(by_size)
    evs = [t.evaluation for t in by_size.values()]
    window = windows(evs[0])[0]
    for panel, values in ((0, _accuracy), (1, lambda e: metric_values(e, "valid_lyapunov_times"))):
        ax = axes[panel]
        for n, ev in zip(sizes, evs, strict=True):
            y = values(ev)
            ax.scatter(np.full(y.size, n), y, color="tab:orange", s=16, alpha=0.7)
        means = [np.mean(values(ev)) for ev in evs]
        ax.plot(sizes, means, color="tab:orange", marker="_", ms=14, label="non-VN, tuned per size")
        for method, ev in references.items():
            ax.axhline(
                np.mean(values(ev)),
                color=_REFERENCE_STYLE.get(method, "k"),
                ls="--",
                lw=1,
                label=f"{LABEL[method]} ({ev.records[0].config.n_nodes} nodes, tuned)",
            )
        log_ticks(ax, sizes, "network nodes")
    draw_floors(axes[0], evs)
    axes[0].set(ylabel=f"autonomous accuracy (T = {window})", ylim=(None, 1.0))
    axes[1].set(ylabel="valid prediction time (Lyapunov times)")
    axes[0].legend(fontsize=7, loc="lower left")
    run_s = [np.mean([r.wall_s for r in ev.records]) for ev in evs]
    tune_s = [t.study["trial_wall_s_total"] for t in by_size.values()]
    axes[2].plot(sizes, run_s, "o-", color="k", label="one evaluation run")
    axes[2].plot(sizes, tune_s, "s--", color="0.4", label="the tuning study (trials summed)")
    axes[2].set_yscale("log")
    log_ticks(axes[2], sizes, "network nodes")
    axes[2].set(ylabel="wall time (s, one core each)")
    axes[2].legend(fontsize=7)
    return fig


def accuracy_against_readout(by_key: Mapping[tuple[str, int | None], Evaluation]) -> Figure:
    """Accuracy and valid time per readout-subset size and selection criterion.

    Parameters
    ----------
    by_key : mapping of (str, int or None) to Evaluation
        ``(criterion, k)`` to its evaluation (:func:`nwnbook.pipeline.beyond.readout_selection`);
        ``k = None`` (every free node) is drawn as a star at the free-node count.

    Returns
    -------
    Figure
        Two axes on a log subset-size axis: accuracy (diverged runs at 0) and valid
        time in Lyapunov times, the mean per criterion joined, the floors beside.
    """
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), constrained_layout=True)
    evs = list(by_key.values())
    window = windows(evs[0])[0]
    ticks = set()
    for panel, values in ((0, _accuracy), (1, lambda e: metric_values(e, "valid_lyapunov_times"))):
        ax = axes[panel]
        for criterion, (colour, marker) in _CRITERIA.items():
            points = sorted(
                (k, ev) for (c, k), ev in by_key.items() if c == criterion and k is not None
            )
            if not points:
                continue
            ks = [k for k, _ in points]
            ticks.update(ks)
            means = [np.mean(values(ev)) for _, ev in points]
            ax.plot(ks, means, marker=marker, color=colour, label=criterion, lw=1.2)
            for k, ev in points:
                y = values(ev)
                ax.scatter(np.full(y.size, k), y, color=colour, marker=marker, s=10, alpha=0.35)
        for (_, k), ev in by_key.items():
            if k is None:
                n = ev.records[0].config.n_free
                ticks.add(n)
                y = values(ev)
                ax.scatter([n], [np.mean(y)], marker="*", s=140, color="k", label="all free nodes")
                ax.scatter(np.full(y.size, n), y, color="k", s=10, alpha=0.35)
        log_ticks(ax, sorted(ticks), "readout nodes")
    draw_floors(axes[0], evs)
    axes[0].set(ylabel=f"autonomous accuracy (T = {window})", ylim=(None, 1.0))
    axes[1].set(ylabel="valid prediction time (Lyapunov times)")
    axes[0].legend(fontsize=7, loc="lower right", ncol=2)
    return fig
