"""Figures of the Optuna studies (chapter 5): the optimisation history and the tuning
accuracy against each searched hyperparameter, from the studies' completed trials.

=============================  ======================================  =======
function                       draws                                   chapter
=============================  ======================================  =======
:func:`optimisation_history`   tuning accuracy of every trial          5
:func:`hyperparameter_slices`  tuning accuracy against each parameter  5
:func:`rescore_scatter`        re-score against tuning score           5
=============================  ======================================  =======
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..pipeline.tuning import trial_params
from ..task import Case
from .style import LABEL, case_label

__all__ = ["hyperparameter_slices", "optimisation_history", "rescore_scatter"]


def optimisation_history(completed: Mapping[Case, Sequence]) -> Figure:
    """Tuning accuracy of every finished trial and the best so far, one panel a study.

    Parameters
    ----------
    completed : mapping of Case to sequence of optuna.trial.FrozenTrial
        The completed trials of each case's study (values below 0, from diverged runs,
        are drawn at 0; the first trial, the defaults, is circled).

    Returns
    -------
    Figure
        One axes a case, sharing the accuracy axis.
    """
    fig, axes = plt.subplots(
        1,
        len(completed),
        figsize=(3 * len(completed), 3.2),
        sharey=True,
        squeeze=False,
        constrained_layout=True,
    )
    axes = axes[0]
    for ax, (case, trials) in zip(axes, completed.items(), strict=True):
        done = sorted(trials, key=lambda tr: tr.number)
        values = np.array([tr.value for tr in done])
        order = np.arange(1, values.size + 1)
        ax.scatter(order, np.clip(values, 0, 1), s=14, color="tab:blue", label="trial")
        ax.step(
            order, np.maximum.accumulate(values), where="post", color="tab:red", label="best so far"
        )
        ax.scatter(
            [1], [values[0]], s=40, facecolor="none", edgecolor="k", label="trial 1 = defaults"
        )
        ax.set(title=case_label(case), xlabel="finished trial")
    axes[0].set_ylabel("mean tuning accuracy (T = 100)")
    axes[0].legend(fontsize=7, loc="lower right")
    return fig


def hyperparameter_slices(completed: Mapping[Case, Sequence], dims: Sequence) -> Figure:
    """Tuning accuracy against each searched hyperparameter, one row a study of one method.

    Parameters
    ----------
    completed : mapping of Case to sequence of optuna.trial.FrozenTrial
        The completed trials of each case's study, all of one method.
    dims : sequence of nwnbook.pipeline.spaces.Dimension
        The method's search space (one column each, over its full range).

    Returns
    -------
    Figure
        ``len(completed) x len(dims)`` axes, coloured by trial number.
    """
    method = next(iter(completed)).method
    fig, axes = plt.subplots(
        len(completed),
        len(dims),
        figsize=(2.6 * len(dims), 2.4 * len(completed)),
        sharey=True,
        squeeze=False,
        constrained_layout=True,
    )
    for row, (case, done) in enumerate(completed.items()):
        values = np.clip([tr.value for tr in done], 0, 1)
        for col, d in enumerate(dims):
            ax = axes[row, col]
            x = [trial_params(tr)[d.name] for tr in done]
            ax.scatter(x, values, s=14, c=[tr.number for tr in done], cmap="viridis")
            if d.log:
                ax.set_xscale("log")
            ax.set_xlim(d.low, d.high)
            if row == len(completed) - 1:
                ax.set_xlabel(d.name)
        axes[row, 0].set_ylabel(f"τ = {case.tau}: accuracy")
    fig.suptitle(
        f"{LABEL[method]}: tuning accuracy against each hyperparameter (colour: trial number)",
        fontsize=10,
    )
    return fig


def rescore_scatter(rescored: Mapping[Case, Sequence]) -> Figure:
    """Each re-scored trial's re-score against its tuning score, one colour a study.

    Parameters
    ----------
    rescored : mapping of Case to sequence of nwnbook.pipeline.choice.Rescored
        The re-scored trials of each case's study.

    Returns
    -------
    Figure
        One axes: the diagonal (re-score = tuning score; points below it were
        flattered by their tuning realisations), the chosen trial of each study ringed.
    """
    fig, ax = plt.subplots(figsize=(4.6, 4.2), constrained_layout=True)
    values = [v for trials in rescored.values() for r in trials for v in (r.tuning, r.rescore)]
    low, high = (min(values), max(values)) if values else (0.0, 1.0)
    pad = 0.05 * (high - low or 1.0)
    ax.plot([low - pad, high + pad], [low - pad, high + pad], color="0.6", lw=1)
    for k, (case, trials) in enumerate(rescored.items()):
        colour = f"C{k}"
        ax.scatter(
            [r.tuning for r in trials],
            [r.rescore for r in trials],
            s=18,
            color=colour,
            label=case_label(case),
        )
        chosen = [r for r in trials if r.chosen]
        ax.scatter(
            [r.tuning for r in chosen],
            [r.rescore for r in chosen],
            s=90,
            facecolor="none",
            edgecolor=colour,
        )
    ax.set(
        xlabel="tuning score (objective's realisations)",
        ylabel="re-score (further tuning realisations)",
    )
    ax.legend(fontsize=7, loc="upper left")
    return fig
