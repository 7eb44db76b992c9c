# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Network construction
#
# A neuromorphic nanowire network is modelled as a graph: every nanowire is a node and
# every crossing of two wires is a memristive junction, an edge
# {cite}`kuncicNeuromorphic2021,hochstetterAvalanches2021`. This chapter drops wires the
# way the group's simulator does, shows the junction conductances of a driven network in
# the style of the paper's Fig. 1, and compares the generated degree distribution with the
# paper's 500-node network.

# %% tags=["remove-cell"]
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import LogNorm
from myst_nb import glue

from nwnbook import JunctionParams, Record, Simulator, choose_electrodes, paper_network
from nwnbook.book import chapter_setup
from nwnbook.inputs import InputScheme, Normaliser, make_input_map
from nwnbook.mackey_glass import MackeyGlass, mackey_glass
from nwnbook.network import PAPER_DEGREE_SD, PAPER_EDGES, PAPER_NODES

PROFILE, _ = chapter_setup()

# %% [markdown]
# ## The wire drop
#
# Wires of length $\sim\Gamma$ (mean 100 µm, s.d. 20 µm) and uniform orientation are
# dropped with generalised-normal centres in a square box; the largest connected
# component is kept. `paper_network(seed, n_nodes)` grows the drop until that component
# has exactly `n_nodes` wires, at the paper's wire density for every size.

# %%
net = paper_network(seed=1, n_nodes=100)
net.summary()

# %% tags=["hide-input"]
fig, ax = plt.subplots(figsize=(5.2, 5.2))
ax.add_collection(LineCollection(net.wire_ends, colors="0.35", linewidths=0.8))
ax.scatter(*net.junction_xy.T, s=4, color="tab:orange", zorder=3, label="junctions")
ax.set(xlim=(0, net.box_um), ylim=(0, net.box_um), xlabel="x (µm)", ylabel="y (µm)", aspect="equal")
ax.legend(loc="upper right", fontsize=8)
glue("fig-wire-drop", fig, display=False)
plt.close(fig)
glue("n100-edges", net.n_edges, display=False)

# %% [markdown]
# ```{glue:figure} fig-wire-drop
# :name: fig-wire-drop
# A 100-wire network (seed 1): wires in grey, junctions in orange.
# ```
#
# {numref}`fig-wire-drop` shows the drop behind a 100-node network with
# {glue:text}`n100-edges` junctions.
#
# ## A driven network (paper Fig. 1)
#
# The paper's Fig. 1 shows a 100-node network 2 s before and 0.2 s after the input drops
# below $V_\mathrm{reset}$. We drive this network with the Mackey–Glass series
# ($\tau = 18$) for 1000 s on 5 input electrodes (the paper's 25 of 500 scaled to 100
# nodes), the same signal on every input (the paper's description, `uniform` with
# $\alpha = 1$ V), then set every input to 0 V. The default weighted input map, with
# its electrode offsets of 2.5α–5α, switches almost every junction of a network this
# small on, which shows no structure.

# %%
dt = 0.05  # s per input value (non-VN)
steps_on, steps_off = 20_000, 200  # 1000 s of drive, then 10 s at 0 V
inputs, ground = choose_electrodes(net.n_nodes, 5, seed=1)
y = mackey_glass(steps_on, MackeyGlass(tau=18)).raw
u = Normaliser.fit(y, "centred").forward(y)
imap = make_input_map(InputScheme("uniform", alpha=1.0), len(inputs), seed=1)
drive = np.vstack([imap.voltages(u), np.zeros((steps_off, len(inputs)))])
sim = Simulator(net, inputs, ground, dt)
run = sim.run(drive, record=Record(nodes=None, conductance=True), progress=False)
g = run.conductance  # (S, E) junction conductances (S)

# %% tags=["hide-input"]
params = JunctionParams()
g_off, g_on = params.g_off, params.g_on
threshold = 10 * g_off
snapshots = {
    "2 s before the drop": steps_on - round(2.0 / dt),
    "0.05 s after": steps_on + round(0.05 / dt),
    "0.2 s after": steps_on + round(0.2 / dt),
}
xy = net.wire_centres
segments = xy[net.edges]
norm = LogNorm(vmin=g_off, vmax=g_on)
fig, axes = plt.subplots(1, 3, figsize=(13, 4.4), constrained_layout=True)
for ax, (title, k) in zip(axes, snapshots.items(), strict=True):
    gk = g[k]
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
glue("fig-network-graph", fig, display=False)
plt.close(fig)
glue("graph-threshold", f"{threshold:.1e}", display=False)

# %% [markdown]
# ```{glue:figure} fig-network-graph
# :name: fig-network-graph
# The driven 100-node network at the wire centres, 2 s before (left), 0.05 s after
# (middle) and 0.2 s after (right) the input drops to 0 V (the paper shows the left and
# right snapshots). Colour: junction conductance; dashed grey: junctions
# below the visualisation threshold (10 × the off conductance). Red: inputs; green:
# ground.
# ```
#
# In {numref}`fig-network-graph` the junctions above {glue:text}`graph-threshold` S form
# conducting paths between the inputs and the ground while the drive is on; 0.2 s after
# the drop they have all relaxed below it, already before the paper's 0.4 s: the next
# chapter measures how fast.
#
# ## Degree distribution against the paper's network
#
# The paper's network has {glue:text}`paper-nodes` nodes and {glue:text}`paper-edges`
# junctions, degree mean {glue:text}`paper-degree-mean` and s.d.
# {glue:text}`paper-degree-sd`. Generated networks are conditioned on the edge count
# (9,905 ± 3 %); their degree spread is a check of the generator, not a fitted quantity.

# %%
n_networks = 5 if PROFILE.name == "smoke" else 20
nets = [paper_network(seed) for seed in range(n_networks)]
stats = np.array(
    [[n.n_edges, n.degrees.mean(), n.degrees.std(), n.degrees.min(), n.degrees.max()] for n in nets]
)
for name, col in zip(
    ("edges", "degree mean", "degree s.d.", "degree min", "degree max"), stats.T, strict=True
):
    print(
        f"{name:12s} {col.mean():8.1f} ± {col.std(ddof=1):5.1f}  [{col.min():.0f}, {col.max():.0f}]"
    )

# %% tags=["hide-input"]
glue("paper-nodes", f"{PAPER_NODES}", display=False)
glue("paper-edges", f"{PAPER_EDGES:,}", display=False)
glue("paper-degree-mean", f"{2 * PAPER_EDGES / PAPER_NODES:.1f}", display=False)
glue("paper-degree-sd", f"{PAPER_DEGREE_SD:.1f}", display=False)
glue("gen-degree-sd", f"{stats[:, 2].mean():.1f}", display=False)
glue("n-networks", n_networks, display=False)
fig, ax = plt.subplots(figsize=(6.5, 3.4))
bins = np.arange(0, 101, 4)
for n in nets:
    ax.hist(n.degrees, bins=bins, histtype="step", color="tab:blue", alpha=0.35)
ax.axvline(2 * PAPER_EDGES / PAPER_NODES, color="k", ls="--", label="paper mean degree")
ax.set(xlabel="degree (junctions per wire)", ylabel="wires")
ax.legend()
glue("fig-degrees", fig, display=False)
plt.close(fig)

# %% [markdown]
# ```{glue:figure} fig-degrees
# :name: fig-degrees
# Degree histograms of the generated 500-node networks (one line per seed), with the
# paper network's mean degree.
# ```
#
# Over {glue:text}`n-networks` seeds the generated degree s.d. averages
# {glue:text}`gen-degree-sd` against the paper network's {glue:text}`paper-degree-sd`
# ({numref}`fig-degrees`). The chapters that follow use one such network per
# realisation, drawn from the realisation's seed.
