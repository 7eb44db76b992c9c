"""Pieces the figure modules share: a run's case, the paper's value of a metric, an
evaluation's metric windows and per-run values, a grid of one panel a case, log ticks.

Examples
--------
>>> from nwnbook.task import Case
>>> paper_value(Case("vn", 18), "accuracy_100")
(0.9045, 0.0386)
>>> paper_value(Case("vn", 17), "accuracy_100") is None
True
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..pipeline.records import Evaluation
from ..task import Case, ExperimentResult, metric_key
from ..task.paper import PAPER_LONG_HORIZON, PAPER_TABLE1

__all__ = [
    "case_grid",
    "draw_floors",
    "log_ticks",
    "metric_values",
    "paper_value",
    "run_case",
    "windows",
]


def run_case(result: ExperimentResult) -> Case:
    """The case (method and series) of a saved run."""
    return Case(result.config.method, result.config.series)


def paper_value(case: Case, key: str) -> tuple[float, float] | None:
    """The paper's (mean, s.d.) of metric ``key`` for ``case``, if it reports one."""
    return {**PAPER_TABLE1.get(case, {}), **PAPER_LONG_HORIZON.get(case, {})}.get(key)


def windows(evaluation: Evaluation) -> tuple[int, int]:
    """The score and long metric windows (steps) of an evaluation's runs."""
    cfg = evaluation.records[0].config
    return cfg.score_window, cfg.long_window


def metric_values(evaluation: Evaluation, key: str) -> np.ndarray:
    """Metric ``key`` of every run of an evaluation, in run order."""
    return np.array([r.metrics[key] for r in evaluation.records])


def case_grid(cases: Sequence[Case], **kw) -> tuple[Figure, np.ndarray, list]:
    """One panel a case: methods down, series across, in order of first appearance."""
    methods = list(dict.fromkeys(c.method for c in cases))
    series = list(dict.fromkeys(c.series for c in cases))
    fig, axes = plt.subplots(len(methods), len(series), squeeze=False, **kw)
    panels = [axes[methods.index(c.method), series.index(c.series)] for c in cases]
    return fig, axes, panels


def log_ticks(ax, ticks: Sequence[int], xlabel: str) -> None:
    """A log x axis labelled at exactly ``ticks``, without minor ticks."""
    ax.set_xscale("log")
    ax.set_xticks(ticks, [str(t) for t in ticks])
    ax.minorticks_off()
    ax.set_xlabel(xlabel)


FLOORS = (
    ("floor_mean_accuracy", ":", "floor: the training mean"),
    ("floor_last_value_accuracy", "-.", "floor: the last value"),
)
"""The two floors of a run (metric, line style, legend label): predicting the training
mean, and holding the last teacher-forced value."""


def draw_floors(
    ax,
    evaluations: Sequence[Evaluation],
    span: tuple[float, float] | None = None,
    label: bool = True,
) -> None:
    """The floors' accuracy at the score window (mean over every run of
    ``evaluations``) as grey lines across the axes, or across ``span`` of the x axis."""
    window = windows(evaluations[0])[0]
    for name, ls, what in FLOORS:
        runs = [metric_values(ev, metric_key(name, window)) for ev in evaluations]
        level = float(np.mean(np.concatenate(runs)))
        style = {"color": "0.5", "ls": ls, "lw": 1, "label": what if label else None}
        if span is None:
            ax.axhline(level, **style)
        else:
            ax.hlines(level, *span, **style)
