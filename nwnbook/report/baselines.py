"""Figures of the baselines chapter: every method's error against the horizon, on the
same windows.

===============================  ==========================================  =======
function                         draws                                       chapter
===============================  ==========================================  =======
:func:`error_by_method`          median NRMSE(T) per method, one panel a     9
                                 series, with the mean-predictor floor
===============================  ==========================================  =======
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..pipeline.layout import ResultsLayout
from ..pipeline.records import Evaluation
from ..task import Case
from ..task.experiment import NRMSE_DIVERGED
from ..task.metrics import nrmse_by_horizon
from .style import LABEL

__all__ = ["error_by_method", "error_curves"]


def error_curves(ev: Evaluation, layout: ResultsLayout) -> tuple[np.ndarray, np.ndarray]:
    """NRMSE over the first T steps, for every horizon T, of every run of an evaluation
    and of predicting the mean of the run's training targets.

    A diverged run scores :data:`~nwnbook.task.experiment.NRMSE_DIVERGED` from the step it
    was stopped on, as in the tables.

    Returns
    -------
    tuple of numpy.ndarray, each shape (runs, horizon)
        The runs' curves and the mean predictor's.
    """
    runs, floors = [], []
    for rec in ev.records:
        run = ev.load_run(rec, layout)
        err = nrmse_by_horizon(run.y_true, run.y_pred)
        stop = rec.metrics["diverged_at"]
        if stop is not None:
            err[stop:] = NRMSE_DIVERGED
        runs.append(err)
        floors.append(
            nrmse_by_horizon(run.y_true, np.full(run.y_true.size, run.y_train_true.mean()))
        )
    return np.array(runs), np.array(floors)


def error_by_method(
    evaluations: Mapping[Case, Evaluation], layout: ResultsLayout, shortest: int = 10
) -> Figure:
    """Median NRMSE over the first ``T`` autonomous steps against ``T`` for every method,
    with the band between the quartiles of the runs, one panel a series (every method's
    runs on the same realisations' windows), the mean predictor (dotted) and a
    Lyapunov-time axis on top.

    Parameters
    ----------
    evaluations : mapping of Case to Evaluation
        The evaluations to draw; cases of one series share a panel.
    layout : ResultsLayout
        The results the saved runs are read from.
    shortest : int
        The first horizon drawn (steps).
    """
    series = list(dict.fromkeys(c.series for c in evaluations))
    fig, axes = plt.subplots(
        1, len(series), figsize=(5.2 * len(series), 4), sharey=True, constrained_layout=True
    )
    axes = np.atleast_1d(axes)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    methods = list(dict.fromkeys(c.method for c in evaluations))
    for ax, s in zip(axes, series, strict=True):
        floor = None
        for case, ev in evaluations.items():
            if case.series != s:
                continue
            runs, floors = error_curves(ev, layout)
            t = np.arange(1, runs.shape[1] + 1)[shortest - 1 :]
            q1, med, q3 = np.nanpercentile(runs[:, shortest - 1 :], [25, 50, 75], axis=0)
            colour = colours[methods.index(case.method) % len(colours)]
            ax.plot(t, med, color=colour, lw=1.6, label=LABEL.get(case.method, case.method))
            ax.fill_between(t, q1, q3, color=colour, alpha=0.15, lw=0)
            floor = (t, np.nanmedian(floors[:, shortest - 1 :], axis=0))
        if floor is not None:
            ax.plot(*floor, color="0.4", ls=":", lw=1.2, label="predicting the training mean")
        lyap = s.lyapunov_exponent()
        top = ax.secondary_xaxis(
            "top", functions=(lambda x, k=lyap: x * k, lambda x, k=lyap: x / k)
        )
        top.set_xlabel("Lyapunov times", fontsize=8)
        ax.set(xlabel="horizon T (steps)", title=s.label, xscale="log", yscale="log")
        ax.set_ylim(top=3)
    axes[0].set_ylabel("NRMSE over the first T steps (median, quartiles)")
    axes[-1].legend(fontsize=8, loc="lower right")
    return fig
