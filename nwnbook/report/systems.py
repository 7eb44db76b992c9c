"""Figures of the methods on other chaotic systems (chapter 11), from the evaluations of
:func:`nwnbook.pipeline.beyond.other_systems`.

===============================  ==============================================  =======
function                         draws                                           chapter
===============================  ==============================================  =======
:func:`accuracy_by_system`       accuracy and valid time per series and method   11
===============================  ==============================================  =======
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..pipeline.records import Evaluation
from ..task import metric_key
from .panels import draw_floors, metric_values, windows
from .style import LABEL

__all__ = ["accuracy_by_system"]

_COLOURS = {"vn": "tab:red", "nonvn": "tab:orange", "esn": "tab:blue", "nvar": "tab:green"}


def accuracy_by_system(evaluations: Mapping[tuple[str, str], Evaluation]) -> Figure:
    """Autonomous accuracy and valid time of every run, by series and method.

    Parameters
    ----------
    evaluations : mapping of (str, str) to Evaluation
        ``(series slug, method)`` to its evaluation, series in the order to draw.

    Returns
    -------
    Figure
        Two axes with a group of dots per series, one colour per method, the mean as a
        bar: accuracy at the score window (diverged runs at 0; left, with the series'
        two floors: predicting the training mean and holding the last value) and
        valid prediction time in Lyapunov times of the series (right).
    """
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
    slugs = list(dict.fromkeys(slug for slug, _ in evaluations))
    methods = list(dict.fromkeys(m for _, m in evaluations))
    width = 0.8 / len(methods)
    labels = {}
    for (slug, method), ev in evaluations.items():
        x = slugs.index(slug) + (methods.index(method) - (len(methods) - 1) / 2) * width
        labels[slug] = ev.case.series.label
        acc = np.clip(metric_values(ev, metric_key("accuracy", windows(ev)[0])), 0, 1)
        vlt = metric_values(ev, "valid_lyapunov_times")
        colour = _COLOURS.get(method)
        first = slugs.index(slug) == 0
        for ax, y in ((axes[0], acc), (axes[1], vlt)):
            ax.scatter(
                np.full(y.size, x),
                y,
                s=14,
                color=colour,
                label=LABEL[method] if first and ax is axes[0] else None,
            )
            ax.scatter([x], [np.mean(y)], marker="_", s=160, color="k")
    window = windows(next(iter(evaluations.values())))[0]
    for i, slug in enumerate(slugs):  # the floors of each series, across its group
        evs = [ev for (s, _), ev in evaluations.items() if s == slug]
        draw_floors(axes[0], evs, span=(i - 0.45, i + 0.45), label=i == 0)
    for ax in axes:
        ax.set_xticks(range(len(slugs)), [labels[s] for s in slugs], rotation=20, ha="right")
    axes[0].set(ylabel=f"autonomous accuracy (T = {window})", ylim=(0, 1.02))
    axes[1].set(ylabel="valid prediction time (Lyapunov times)")
    axes[0].legend(fontsize=8, loc="lower left")
    return fig
