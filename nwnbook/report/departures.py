"""Figures of the departures from the paper (chapter 8): the windows of the series, the
factor studies' effects, and the long-horizon error against the time a run tracks.

===============================  ==========================================  =======
function                         draws                                       chapter
===============================  ==========================================  =======
:func:`window_ranges`            score-window range over many windows        8
:func:`factor_effects`           paired effect of every factor level         8
:func:`long_horizon_error`       NRMSE T=500 against valid time, per run     8
:func:`bounded_odds`             chance that n runs all stay bounded         8
===============================  ==========================================  =======
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..pipeline.rates import all_bounded
from ..pipeline.records import Evaluation
from ..task import Case
from .style import case_label

__all__ = ["bounded_odds", "factor_effects", "long_horizon_error", "window_ranges"]


def window_ranges(ratios: Mapping[str, np.ndarray], fixed: Mapping[str, float]) -> Figure:
    """Histogram of the score window's range over the training range, per series.

    Parameters
    ----------
    ratios : mapping of str to numpy.ndarray, shape (n,)
        Label to the ratios of many seeded windows
        (:func:`nwnbook.task.windows.window_range_ratios`).
    fixed : mapping of str to float
        Label to the ratio of the paper's single window (offset 0), drawn as a line.
    """
    fig, ax = plt.subplots(figsize=(6.5, 3.2), constrained_layout=True)
    for (label, r), colour in zip(ratios.items(), ("tab:blue", "tab:orange"), strict=False):
        ax.hist(r, bins=30, range=(0, 1.2), alpha=0.5, color=colour, label=f"{label}: windows")
        ax.axvline(fixed[label], color=colour, lw=2, ls="--", label=f"{label}: the fixed window")
    ax.set(xlabel="range of the score window / range of the training part", ylabel="windows")
    ax.legend(fontsize=8)
    return fig


def factor_effects(rows: Sequence[dict], metric: str = "accuracy_100") -> Figure:
    """Paired effect (mean ± 2 standard errors) of every non-reference factor level.

    Parameters
    ----------
    rows : sequence of dict
        :func:`nwnbook.pipeline.departures.effect_rows` of one or more factors.
    metric : str
        The metric whose effect is drawn.
    """
    effects = [r for r in rows if f"{metric}_effect" in r]
    fig, ax = plt.subplots(figsize=(7, 0.35 * len(effects) + 1.2), constrained_layout=True)
    y = np.arange(len(effects))[::-1]
    mean = np.array([r[f"{metric}_effect"] for r in effects])
    err = 2 * np.array([r[f"{metric}_effect_se"] for r in effects])
    ax.errorbar(mean, y, xerr=err, fmt="o", color="tab:red", capsize=3)
    ax.axvline(0, color="0.5", lw=1)
    ax.set_yticks(y, [f"{r['case']}: {r['factor']} = {r['label']}" for r in effects], fontsize=8)
    ax.set_xlabel(f"effect on {metric} (paired, ± 2 s.e.)")
    return fig


def long_horizon_error(
    evaluations: Mapping[Case, Sequence[Evaluation]],
    curve_steps: np.ndarray,
    curve: np.ndarray,
    mean_predictor: float,
    paper: Mapping[Case, float],
    window: int = 500,
) -> Figure:
    """NRMSE over the long window against the valid prediction time of every run.

    Parameters
    ----------
    evaluations : mapping of Case to sequence of Evaluation
        The runs to draw, by case (every evaluation of a case in one colour).
    curve_steps, curve : numpy.ndarray, shape (k,)
        Valid steps and the NRMSE of a prediction that tracks that long and then
        decorrelates (:func:`nwnbook.task.metrics.decorrelated_nrmse`), drawn as a line.
    mean_predictor : float
        NRMSE of predicting the window's mean (dotted).
    paper : mapping of Case to float
        The paper's mean NRMSE at T = ``window`` (ticks on the right edge).
    window : int
        The long window (steps).
    """
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    colours = dict(
        zip(evaluations, plt.rcParams["axes.prop_cycle"].by_key()["color"], strict=False)
    )
    for case, evs in evaluations.items():
        runs = [r for ev in evs for r in ev.records if not r.metrics[f"diverged_{window}"]]
        ax.scatter(
            [r.metrics["valid_steps"] for r in runs],
            [r.metrics[f"nrmse_{window}"] for r in runs],
            s=16,
            color=colours[case],
            label=case_label(case),
        )
        if case in paper:
            ax.plot([window], [paper[case]], "<", color=colours[case], ms=9, clip_on=False)
    ax.plot(curve_steps, curve, "k-", lw=1.2, label="tracks v steps, then decorrelates")
    ax.axhline(mean_predictor, color="0.3", ls=":", lw=1.2, label="predicting the mean")
    ax.set(
        xlabel="valid prediction time v (steps)",
        ylabel=f"NRMSE over T = {window}",
        xlim=(0, window),
        ylim=(0, None),
    )
    ax.legend(fontsize=8, loc="lower left")
    return fig


def bounded_odds(
    runs: Mapping[str, int], measured: tuple[float, float, float], p_max: float = 0.4
) -> Figure:
    """Chance that every one of ``n`` runs stays bounded, :math:`(1 - p)^n`, against the
    per-run divergence rate ``p``, with a measured rate and its interval shaded.

    Parameters
    ----------
    runs : mapping of str to int
        Label to a number of runs (a tuning trial's, an evaluation's, ...).
    measured : tuple of float
        ``(rate, low, high)`` (:func:`nwnbook.pipeline.rates.rate_interval`).
    p_max : float
        Right end of the rate axis (widened to show the whole interval).
    """
    p_max = min(1.0, max(p_max, 1.1 * measured[2]))
    p = np.linspace(0, p_max, 401)
    fig, ax = plt.subplots(figsize=(6.5, 3.4), constrained_layout=True)
    for label, n in runs.items():
        ax.plot(p, all_bounded(p, n), lw=1.6, label=f"{label} ({n} runs)")
    rate, low, high = measured
    ax.axvspan(low, min(high, p_max), color="0.85", label="measured rate, 95 % interval")
    ax.axvline(rate, color="0.3", ls="--", lw=1.2, label=f"measured rate {rate:.3f}")
    ax.set(
        xlabel="per-run divergence rate p",
        ylabel="P(all runs bounded)",
        xlim=(0, p_max),
        ylim=(0, 1.02),
    )
    ax.legend(fontsize=8)
    return fig
