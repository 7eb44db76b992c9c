"""Figures of predictions (chapters 3, 4 and 6): training and autonomy, the accuracy of
every realisation, attractors, spectra, the error against the horizon, and the headline
metrics beside the paper's. They read evaluations (:mod:`nwnbook.pipeline.records`) and
saved runs; the delay embedding, spectra and NRMSE come from :mod:`nwnbook.task.metrics`.

=============================  ========================================  =======
function                       draws                                     chapter
=============================  ========================================  =======
:func:`training_and_autonomy`  teacher-forced and autonomous prediction  3
:func:`accuracy_by_case`       accuracy of every realisation per case    3
:func:`phase_portraits`        true and predicted delay attractors       4
:func:`spectra`                normalised PSDs of every realisation      4
:func:`error_against_horizon`  NRMSE over the first T steps against T    4
:func:`paper_comparison`       headline metrics beside the paper's       6
=============================  ========================================  =======
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..pipeline.layout import ResultsLayout
from ..pipeline.records import Evaluation
from ..task import ExperimentResult, metric_key
from ..task.metrics import delay_embed, normalised_psd, nrmse
from .panels import case_grid, metric_values, paper_value, run_case, windows
from .style import case_label

__all__ = [
    "accuracy_by_case",
    "error_against_horizon",
    "paper_comparison",
    "phase_portraits",
    "spectra",
    "training_and_autonomy",
]


def training_and_autonomy(runs: Sequence[ExperimentResult], n_show: int = 100) -> Figure:
    """The end of teacher-forced training and the start of autonomy, one panel a run.

    Parameters
    ----------
    runs : sequence of ExperimentResult
        Saved runs (:meth:`~nwnbook.pipeline.records.Evaluation.load_run`); the title
        names the case, the realisation and the autonomous accuracy over the score window.
    n_show : int
        Teacher-forced steps shown before the switch to autonomy.

    Returns
    -------
    Figure
        One axes a run, stacked; the score window after the dashed line.
    """
    fig, axes = plt.subplots(
        len(runs), 1, figsize=(9, 2.6 * len(runs)), squeeze=False, constrained_layout=True
    )
    axes = axes[:, 0]
    for ax, run in zip(axes, runs, strict=True):
        window = run.config.score_window
        t_train = np.arange(-n_show, 0)
        t_auto = np.arange(window)
        ax.plot(t_train, run.y_train_true[-n_show:], color="0.2", lw=1.2, label="true")
        ax.plot(
            t_train,
            run.y_train_pred[-n_show:],
            color="tab:blue",
            lw=1,
            ls="-",
            label="teacher-forced prediction",
        )
        ax.plot(t_auto, run.y_true[:window], color="0.2", lw=1.2)
        ax.plot(t_auto, run.y_pred[:window], color="tab:red", lw=1.2, label="autonomous prediction")
        ax.axvline(-0.5, color="k", ls="--", lw=1)
        accuracy = run.metrics[metric_key("accuracy", window)]
        ax.set(
            title=f"{case_label(run_case(run))}: realisation {run.config.network_seed}, "
            f"accuracy {accuracy:.3f} (T = {window})",
            ylabel="y",
        )
    axes[-1].set_xlabel("step relative to the switch to autonomy")
    axes[0].legend(loc="lower left", fontsize=8, ncol=3)
    return fig


def accuracy_by_case(tuned: Sequence[Evaluation], defaults: Sequence[Evaluation]) -> Figure:
    """Autonomous accuracy of every realisation, two hyperparameter sources per case.

    Dots are clipped to [0, 1] (diverged runs at 0, annotated); beside them the paper's
    mean ± s.d. and, dotted, the accuracy of predicting the training mean.

    Parameters
    ----------
    tuned, defaults : sequence of Evaluation
        One evaluation a case, in the same case order (red and blue; the legend names
        their sources). The floor is the tuned evaluations'.

    Returns
    -------
    Figure
        One axes, one group of dots a case.
    """
    fig, ax = plt.subplots(figsize=(8.5, 3.8))
    window = windows(tuned[0])[0]
    key = metric_key("accuracy", window)
    for i, (best, default) in enumerate(zip(tuned, defaults, strict=True)):
        for j, (ev, color) in enumerate(((best, "tab:red"), (default, "tab:blue"))):
            acc = metric_values(ev, key)
            x = i + (j - 0.5) * 0.22
            ax.scatter(
                np.full(acc.size, x),
                np.clip(acc, 0, 1),
                color=color,
                s=18,
                zorder=3,
                label=ev.source if i == 0 else None,
            )
            n_div = int(np.sum(acc < 0))
            if n_div:
                ax.annotate(
                    f"{n_div} diverged", (x, 0.0), fontsize=7, ha="center", va="bottom", rotation=90
                )
        paper = paper_value(best.case, key)
        if paper:
            ax.errorbar(
                i + 0.33,
                *paper,
                fmt="s",
                color="k",
                ms=5,
                capsize=3,
                label="paper (mean ± s.d.)" if i == 0 else None,
            )
        ax.hlines(
            best.summary[metric_key("floor_mean_accuracy", window)].mean,
            i - 0.4,
            i + 0.4,
            color="0.5",
            ls=":",
            label="floor: predict the training mean" if i == 0 else None,
        )
    ax.set_xticks(range(len(tuned)), [case_label(ev.case) for ev in tuned])
    ax.set(ylabel=f"autonomous accuracy (T = {window})", ylim=(0, 1.02))
    ax.legend(fontsize=8, loc="lower right")
    return fig


def phase_portraits(runs: Sequence[ExperimentResult]) -> Figure:
    """True and predicted attractors in delay coordinates ``(y_n, y_{n-tau})``, a panel a run.

    Parameters
    ----------
    runs : sequence of ExperimentResult
        Saved runs of Mackey–Glass cases; the lag is each series' delay, the whole
        autonomous window is drawn, and the title gives the NRMSE over the long window.

    Returns
    -------
    Figure
        One axes a run, side by side.
    """
    fig, axes = plt.subplots(
        1, len(runs), figsize=(4.5 * len(runs), 4.2), squeeze=False, constrained_layout=True
    )
    axes = axes[0]
    for ax, run in zip(axes, runs, strict=True):
        tau = run.config.series.tau
        true, pred = delay_embed(run.y_true, lag=tau), delay_embed(run.y_pred, lag=tau)
        ax.plot(*true.T, color="0.6", lw=0.8, label="true")
        ax.plot(*pred.T, color="tab:red", lw=0.8, label="predicted")
        error = run.metrics[metric_key("nrmse", run.config.long_window)]
        ax.set(
            title=f"{case_label(run_case(run))} (realisation {run.config.network_seed}, "
            f"NRMSE {error:.3f})",
            xlabel="$y_n$",
            ylabel=f"$y_{{n-{tau}}}$",
            aspect="equal",
        )
        ax.title.set_fontsize(9)
    axes[0].legend(fontsize=8, loc="lower right")
    return fig


def spectra(evaluations: Sequence[Evaluation], layout: ResultsLayout) -> Figure:
    """Normalised PSDs of every realisation's prediction and of the true window, per case.

    Parameters
    ----------
    evaluations : sequence of Evaluation
        One a case (panels: methods down, series across).
    layout : ResultsLayout
        Where the runs' trajectories are saved.

    Returns
    -------
    Figure
        One axes a case.
    """
    fig, axes, panels = case_grid(
        [ev.case for ev in evaluations], figsize=(9.5, 6), sharex=True, constrained_layout=True
    )
    for ax, ev in zip(panels, evaluations, strict=True):
        for k, rec in enumerate(ev.records):
            run = ev.load_run(rec, layout)
            f, p = normalised_psd(run.y_pred)
            ax.semilogy(
                f,
                p,
                color="tab:red",
                lw=0.8,
                alpha=0.6,
                label="predicted (each realisation)" if k == 0 else None,
            )
        f, p = normalised_psd(run.y_true)
        ax.semilogy(f, p, color="k", lw=1.4, label="true")
        ax.set(title=case_label(ev.case), ylabel="normalised PSD")
        ax.set_ylim(1e-7, 1)
    for ax in axes[-1]:
        ax.set_xlabel("frequency (cycles per step)")
    axes[0, 0].legend(fontsize=8)
    return fig


def error_against_horizon(
    evaluations: Sequence[Evaluation], layout: ResultsLayout, shortest: int = 10
) -> Figure:
    """NRMSE over the first T autonomous steps against T, one line a realisation, per case.

    A diverged run's line ends at the step it was stopped (a cross). The paper's values
    at the two windows (squares), the NRMSE of predicting the training mean over the
    long window (dotted) and a Lyapunov-time axis on top complete each panel.

    Parameters
    ----------
    evaluations : sequence of Evaluation
        One a case, laid out as in :func:`spectra`.
    layout : ResultsLayout
        The results the saved runs are read from.
    shortest : int
        The first horizon drawn (steps).

    Returns
    -------
    Figure
        One axes a case, sharing both axes.
    """
    fig, axes, panels = case_grid(
        [ev.case for ev in evaluations],
        figsize=(9.5, 6),
        sharex=True,
        sharey=True,
        constrained_layout=True,
    )
    for ax, ev in zip(panels, evaluations, strict=True):
        score, long = windows(ev)
        horizons = np.arange(shortest, long + 1)
        for rec in ev.records:
            run = ev.load_run(rec, layout)
            stop = long if rec.metrics["diverged_at"] is None else rec.metrics["diverged_at"]
            ts = horizons[horizons <= stop]
            err = [nrmse(run.y_true[:T], run.y_pred[:T]) for T in ts]
            ax.plot(ts, err, color="tab:red", lw=0.9, alpha=0.7)
            if stop < long:
                ax.plot(ts[-1:], err[-1:], "x", color="k", ms=6)
        paper = {w: paper_value(ev.case, metric_key("nrmse", w)) for w in (score, long)}
        paper = {w: v for w, v in paper.items() if v}
        if paper:
            ax.errorbar(
                list(paper),
                [v[0] for v in paper.values()],
                [v[1] for v in paper.values()],
                fmt="s",
                color="k",
                capsize=3,
                label="paper",
            )
        first = ev.records[0].metrics
        floor = 1 - first[metric_key("floor_mean_accuracy", long)]
        ax.axhline(
            floor, color="0.5", ls=":", lw=1, label=f"predict the training mean (T = {long})"
        )
        lyap = first["lyapunov_exponent"]
        top = ax.secondary_xaxis(
            "top", functions=(lambda t, k=lyap: t * k, lambda x, k=lyap: x / k)
        )
        top.set_xlabel("Lyapunov times", fontsize=8)
        ax.set(title=case_label(ev.case), ylim=(0, 0.6))
        ax.title.set_fontsize(10)
    for ax in axes[-1]:
        ax.set_xlabel("horizon T (steps)")
    for ax in axes[:, 0]:
        ax.set_ylabel("NRMSE over the first T steps")
    axes[0, 0].legend(fontsize=8, loc="upper left")
    return fig


def paper_comparison(evaluations: Sequence[Evaluation]) -> Figure:
    """Accuracy (score window), NRMSE and JS distance (long window) beside the paper's.

    Parameters
    ----------
    evaluations : sequence of Evaluation
        One a case, mean ± s.d. in red (the legend names their profile); the JS panel
        adds the distance between two unrelated true windows (grey).

    Returns
    -------
    Figure
        Three axes, one a metric.
    """
    score, long = windows(evaluations[0])
    panels = (
        (metric_key("accuracy", score), f"autonomous accuracy, T = {score}"),
        (metric_key("nrmse", long), f"NRMSE, T = {long}"),
        (metric_key("js", long), f"JS distance, T = {long}"),
    )
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.3), constrained_layout=True)
    x = np.arange(len(evaluations))
    for ax, (key, title) in zip(axes, panels, strict=True):
        ref = [paper_value(ev.case, key) or (np.nan, np.nan) for ev in evaluations]
        ours = [ev.summary[key] for ev in evaluations]
        ax.errorbar(
            x - 0.1,
            [r[0] for r in ref],
            [r[1] for r in ref],
            fmt="s",
            color="k",
            capsize=3,
            label="paper",
        )
        ax.errorbar(
            x + 0.1,
            [o.mean for o in ours],
            [o.sd for o in ours],
            fmt="o",
            color="tab:red",
            capsize=3,
            label=f"nwnbook ({evaluations[0].profile})",
        )
        if key == metric_key("js", long):
            cal = [ev.summary[metric_key("js_calibration", long)].mean for ev in evaluations]
            ax.scatter(x, cal, marker="_", s=200, color="0.5", label="two true windows")
        ax.set_xticks(x, [case_label(ev.case, sep="\n") for ev in evaluations], fontsize=8)
        ax.set_title(title, fontsize=10)
    axes[0].legend(fontsize=8)
    axes[2].legend(fontsize=8)
    return fig
