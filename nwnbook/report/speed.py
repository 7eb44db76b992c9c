"""Figures of the simulator's cost against the network size (chapter 10), from the
scaling lines of a ``nwnbook bench`` record (:func:`nwnbook.pipeline.bench.run_benchmark`).

===============================  ==============================================  =======
function                         draws                                           chapter
===============================  ==============================================  =======
:func:`speed_against_size`       steps/s and PCG iterations per step by solver   10
===============================  ==============================================  =======
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from .panels import log_ticks

__all__ = ["speed_against_size"]

_COLOURS = {"chol32": "tab:green", "jacobi": "tab:blue", "amg": "tab:orange"}


def speed_against_size(lines: Sequence[dict], target: tuple[int, float] | None = None) -> Figure:
    """Simulated steps per second and PCG iterations per step against the network size.

    Parameters
    ----------
    lines : sequence of dict
        The ``sizes`` records of a bench result: ``nodes``, ``edges``,
        ``preconditioner``, ``steps_per_s``, ``mean_iterations`` and, where the dense
        reference ran, ``reference_steps_per_s``.
    target : (int, float), optional
        A target (nodes, steps/s) drawn as a star.

    Returns
    -------
    Figure
        Two log-log axes: steps/s (left, with the dense reference and a line of
        cost proportional to the junction count through the first Jacobi line) and
        iterations per step (right), one line per solver (the default's ``chol32`` at
        the paper size is a line of its own).
    """
    fig, axes = plt.subplots(1, 2, figsize=(9.5, 3.6), constrained_layout=True)
    nodes = sorted({r["nodes"] for r in lines})
    for kind in dict.fromkeys(r["preconditioner"] for r in lines):
        rows = sorted((r for r in lines if r["preconditioner"] == kind), key=lambda r: r["nodes"])
        x = [r["nodes"] for r in rows]
        style = {"color": _COLOURS.get(kind), "marker": "o", "label": kind}
        axes[0].plot(x, [r["steps_per_s"] for r in rows], **style)
        axes[1].plot(x, [r["mean_iterations"] for r in rows], **style)
    ref = [r for r in lines if r.get("reference_steps_per_s")]
    if ref:
        axes[0].scatter(
            [r["nodes"] for r in ref],
            [r["reference_steps_per_s"] for r in ref],
            marker="s",
            color="k",
            label="dense MNA reference",
            zorder=3,
        )
    jac = sorted((r for r in lines if r["preconditioner"] == "jacobi"), key=lambda r: r["nodes"])
    if jac:
        base = jac[0]
        edges = {r["nodes"]: r["edges"] for r in lines}
        x = [n for n in nodes if n >= base["nodes"]]
        axes[0].plot(
            x,
            base["steps_per_s"] * base["edges"] / np.array([edges[n] for n in x]),
            ls=":",
            color="0.4",
            label="cost ∝ junctions",
        )
    if target is not None:
        axes[0].scatter(*target, marker="*", s=160, color="tab:red", label="target", zorder=3)
    for ax in axes:
        ax.set_yscale("log")
        log_ticks(ax, nodes, "network nodes")
    axes[0].set(ylabel="simulated steps per second (one core)")
    axes[1].set(ylabel="PCG iterations per step")
    axes[0].legend(fontsize=8)
    return fig
