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
import numpy as np
from myst_nb import glue

from nwnbook import JunctionParams, Record, Simulator, choose_electrodes, paper_network
from nwnbook.model.network import PAPER_DEGREE_SD, PAPER_EDGES, PAPER_NODES
from nwnbook.report import figures
from nwnbook.report.style import chapter_setup, glue_figure
from nwnbook.task.memory import mackey_glass_drive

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
glue_figure("fig-wire-drop", figures.wire_drop(net))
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
drive = np.vstack(
    [mackey_glass_drive(steps_on, len(inputs), seed=1), np.zeros((steps_off, len(inputs)))]
)
sim = Simulator(net, inputs, ground, dt)
run = sim.run(drive, record=Record(nodes=None, conductance=True), progress=False)
g = run.conductance  # (S, E) junction conductances (S)

# %% tags=["hide-input"]
threshold = 10 * JunctionParams().g_off  # visualisation threshold (S)
snapshots = {
    "2 s before the drop": steps_on - round(2.0 / dt),
    "0.05 s after": steps_on + round(0.05 / dt),
    "0.2 s after": steps_on + round(0.2 / dt),
}
fig = figures.conductance_snapshots(net, g, snapshots, inputs, ground, threshold)
glue_figure("fig-network-graph", fig)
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
glue_figure("fig-degrees", figures.degree_histograms(nets))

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
