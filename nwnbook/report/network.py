"""Figures of the network itself (chapters 1 and 2): the wire drop, junction
conductances at chosen steps, degree histograms, and the conductance decay after the
drive is removed. They take model objects and simulated arrays; nothing is simulated here.

=============================  ==========================================  =======
function                       draws                                       chapter
=============================  ==========================================  =======
:func:`wire_drop`              the wires and junctions of a network        1
:func:`conductance_snapshots`  junction conductances at chosen steps       1
:func:`degree_histograms`      degree histograms of several networks       1
:func:`conductance_decay`      drive and network conductance at a drop     2
:func:`decay_readings`         the fall after a drop under each reading    2
=============================  ==========================================  =======
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from ..model import JunctionParams, NanowireNetwork
from ..model.network import PAPER_EDGES, PAPER_NODES

__all__ = [
    "conductance_decay",
    "conductance_snapshots",
    "decay_readings",
    "degree_histograms",
    "wire_drop",
]


def wire_drop(network: NanowireNetwork) -> Figure:
    """The wires (grey) and junctions (orange) of a generated network.

    Parameters
    ----------
    network : NanowireNetwork
        A wire drop with geometry (``wire_ends``, ``junction_xy``, ``box_um``).

    Returns
    -------
    Figure
        One axes in µm.
    """
    fig, ax = plt.subplots(figsize=(5.2, 5.2))
    ax.add_collection(LineCollection(network.wire_ends, colors="0.35", linewidths=0.8))
    ax.scatter(*network.junction_xy.T, s=4, color="tab:orange", zorder=3, label="junctions")
    box = network.box_um
    ax.set(xlim=(0, box), ylim=(0, box), xlabel="x (µm)", ylabel="y (µm)", aspect="equal")
    ax.legend(loc="upper right", fontsize=8)
    return fig


def conductance_snapshots(
    network: NanowireNetwork,
    conductance: np.ndarray,
    snapshots: Mapping[str, int],
    inputs: np.ndarray,
    ground: np.ndarray,
    threshold: float,
    params: JunctionParams | None = None,
) -> Figure:
    """Junction conductances of a driven network at a few steps (paper Fig. 1).

    Parameters
    ----------
    network : NanowireNetwork
        With wire centres (the junctions are drawn between them).
    conductance : numpy.ndarray, shape (S, E)
        Junction conductances (S) at every recorded step.
    snapshots : mapping of str to int
        Panel title to the step it shows, one panel each.
    inputs, ground : numpy.ndarray
        Electrode nodes (red and green).
    threshold : float
        Conductance (S) below which a junction is drawn dashed grey.
    params : JunctionParams, optional
        Their off and on conductances bound the colour scale (default constants).

    Returns
    -------
    Figure
        One axes a snapshot and a colour bar.
    """
    params = params or JunctionParams()
    xy = network.wire_centres
    segments = xy[network.edges]
    norm = LogNorm(vmin=params.g_off, vmax=params.g_on)
    fig, axes = plt.subplots(
        1, len(snapshots), figsize=(13, 4.4), squeeze=False, constrained_layout=True
    )
    axes = axes[0]
    for ax, (title, k) in zip(axes, snapshots.items(), strict=True):
        gk = conductance[k]
        low = gk < threshold
        ax.add_collection(
            LineCollection(segments[low], colors="0.75", linewidths=0.5, linestyles="dashed")
        )
        lc = LineCollection(segments[~low], cmap="viridis", norm=norm, linewidths=1.6)
        lc.set_array(gk[~low])
        ax.add_collection(lc)
        ax.scatter(*xy.T, s=10, color="0.2", zorder=3)
        ax.scatter(*xy[inputs].T, s=40, color="red", zorder=4, label="inputs")
        ax.scatter(*xy[ground].T, s=40, color="green", zorder=4, label="ground")
        ax.set(
            title=f"{title}: {np.sum(~low)} above threshold",
            aspect="equal",
            xticks=[],
            yticks=[],
        )
        ax.autoscale()
    axes[0].legend(loc="lower left", fontsize=8)
    fig.colorbar(lc, ax=axes, label="junction conductance (S)", shrink=0.85)
    return fig


def degree_histograms(
    networks: Sequence[NanowireNetwork], reference: float = 2 * PAPER_EDGES / PAPER_NODES
) -> Figure:
    """Degree histograms of several networks, one line each, with a reference mean degree.

    Parameters
    ----------
    networks : sequence of NanowireNetwork
    reference : float
        Mean degree drawn dashed (default: the paper network's).

    Returns
    -------
    Figure
        One axes.
    """
    fig, ax = plt.subplots(figsize=(6.5, 3.4))
    bins = np.arange(0, 101, 4)
    for net in networks:
        ax.hist(net.degrees, bins=bins, histtype="step", color="tab:blue", alpha=0.35)
    ax.axvline(reference, color="k", ls="--", label="paper mean degree")
    ax.set(xlabel="degree (junctions per wire)", ylabel="wires")
    ax.legend()
    return fig


def conductance_decay(
    voltage: np.ndarray,
    conductance: np.ndarray,
    dt: float,
    published: np.ndarray,
    stop_at_zero: np.ndarray,
    fine_dt: float,
    zoom_s: float = 0.5,
    paper_s: float = 0.4,
) -> Figure:
    """Input voltage and network conductance before and after the drive drops to 0 V.

    Parameters
    ----------
    voltage, conductance : numpy.ndarray, shape (n,)
        One input's voltage (V) and the network conductance (S) over the last ``n``
        driven steps, every ``dt`` seconds.
    dt : float
        Driven step (s).
    published, stop_at_zero : numpy.ndarray, shape (m,)
        Network conductance (S) every ``fine_dt`` seconds after the drop, with the
        published decay branch and with the stop-at-zero option.
    fine_dt : float
        Step after the drop (s).
    zoom_s : float
        Length (s) of the log-scale inset after the drop.
    paper_s : float
        The paper's decay time (s), dotted in the inset.

    Returns
    -------
    Figure
        The voltage axes with a twin conductance axes and an inset.
    """
    t_on = (np.arange(-voltage.size, 0) + 1) * dt  # s; 0 = the end of the last driven step
    t_off = (np.arange(published.size) + 1) * fine_dt
    fig, ax = plt.subplots(figsize=(8, 3.8))
    ax.plot(t_on, voltage, color="tab:blue", lw=0.8)
    ax.plot([0, 0, published.size * fine_dt], [voltage[-1], 0, 0], color="tab:blue", lw=0.8)
    ax.set(xlabel="time relative to the drop (s)", ylabel="input voltage (V)")
    ax.yaxis.label.set_color("tab:blue")
    ax2 = ax.twinx()
    ax2.plot(t_on, conductance, color="tab:orange", lw=1.2)
    ax2.plot(t_off, published, color="tab:orange", lw=1.2)
    ax2.set_ylabel("network conductance (S)", color="tab:orange")
    inset = ax.inset_axes([0.64, 0.52, 0.33, 0.4])
    zoom = t_off <= zoom_s
    inset.semilogy(t_off[zoom], published[zoom], color="tab:orange", label="published")
    inset.semilogy(t_off[zoom], stop_at_zero[zoom], "--", color="tab:red", lw=1, label="stop at 0")
    inset.axvline(paper_s, color="0.4", ls=":", lw=1)
    inset.set_title(f"first {zoom_s:g} s (paper: ~{paper_s:g} s)", fontsize=8)
    inset.tick_params(labelsize=7)
    inset.legend(fontsize=6, loc="upper right")
    return fig


def decay_readings(
    before: float,
    curves: Mapping[str, np.ndarray],
    fine_dt: float,
    bound: np.ndarray | None = None,
    paper_s: float = 0.4,
    window_s: float = 1.0,
) -> Figure:
    """The fraction of the conductance fall still to come after a drop, per reading.

    Parameters
    ----------
    before : float
        Network conductance (S) in the last driven step.
    curves : mapping of str to numpy.ndarray, shape (m,)
        Network conductance (S) every ``fine_dt`` seconds after the drop, by label.
    fine_dt : float
        Step after the drop (s).
    bound : numpy.ndarray, shape (m,), optional
        The largest conductance (S) any network can have at those times after a drop
        to 0 V with the published constants
        (:func:`nwnbook.task.memory.conductance_decay_bound`);
        drawn on the same scale, against the first curve's settled value.
    paper_s : float
        The paper's decay time (s), dotted.
    window_s : float
        Seconds shown.

    Returns
    -------
    Figure
        One axes: remaining fraction ``(G(t) - G_end) / (G_before - G_end)`` against time.
    """
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for label, g in curves.items():
        t = np.arange(g.size) * fine_dt
        keep = t <= window_s
        ax.plot(t[keep], (g[keep] - g[-1]) / (before - g[-1]), lw=1.4, label=label)
    if bound is not None:
        g0 = next(iter(curves.values()))
        t = np.arange(bound.size) * fine_dt
        keep = t <= window_s
        frac = np.minimum((bound[keep] - g0[-1]) / (before - g0[-1]), 1.0)
        ax.plot(t[keep], frac, "k--", lw=1, label="bound: drop to 0 V, published constants")
    ax.axvline(paper_s, color="0.4", ls=":", lw=1)
    ax.text(paper_s, 1.02, f" paper ≈ {paper_s:g} s", fontsize=8, color="0.3")
    ax.set(
        xlabel="time after the drop (s)",
        ylabel="fall still to come",
        ylim=(-0.02, 1.08),
        xlim=(0, window_s),
    )
    ax.legend(fontsize=8, loc="upper right")
    return fig
