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
# # Beyond the paper: network size and readout selection
#
# The paper names open questions; two of them are cheap to start on with the package.
#
# ## Network size
#
# The paper fixes the network at 500 nodes. A larger
# network gives the non-VN readout more features and the reservoir more internal
# paths, at a higher simulation cost. This chapter runs the non-VN readout at τ = 18,
# with its default hyperparameters (not re-tuned per size), on networks of several
# sizes drawn at the paper's wire density, keeping 25 input electrodes. The networks
# are fresh evaluation realisations; nothing here was used to choose anything.

# %% tags=["remove-cell"]
from dataclasses import replace

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.book import chapter_setup
from nwnbook.evaluate import EVALUATION_SEEDS, run_many, summarise

PROFILE, _ = chapter_setup()

# %%
sizes = (30, 40, 60) if PROFILE.name == "smoke" else (250, 500, 1000)
base = PROFILE.configure("nonvn", 18, horizon=500)
configs = [
    replace(base, n_nodes=n).with_seed(seed)
    for n in sizes
    for seed in EVALUATION_SEEDS[: PROFILE.n_eval_seeds]
]
records = run_many(configs, progress=False)
by_size = {n: [r for r in records if r["config"]["n_nodes"] == n] for n in sizes}

# %% tags=["hide-input"]
lines = [
    "| nodes | realisations | features | autonomous accuracy T=100 | NRMSE T=500 | valid steps "
    "| diverged | wall per run (s) |",
    "|---|---|---|---|---|---|---|---|",
]
for n, recs in by_size.items():
    s = summarise(recs)
    lines.append(
        f"| {n} | {s['n']} | {n - base.n_inputs - 1} "
        f"| {s['accuracy_100']['mean']:.3f} ± {s['accuracy_100']['sd']:.3f} "
        f"| {s['nrmse_500']['mean']:.3f} ± {s['nrmse_500']['sd']:.3f} "
        f"| {s['valid_steps']['mean']:.0f} | {s['diverged']}/{s['n']} "
        f"| {np.mean([r['wall_s'] for r in recs]):.1f} |"
    )
display(Markdown("\n".join(lines)))

# %% tags=["hide-input"]
fig, axes = plt.subplots(1, 2, figsize=(9, 3.4), constrained_layout=True)
for n, recs in by_size.items():
    acc = np.array([r["metrics"]["accuracy_100"] for r in recs])
    vpt = np.array([r["metrics"]["valid_steps"] for r in recs])
    axes[0].scatter(np.full(acc.size, n), np.clip(acc, 0, 1), color="tab:red", s=18)
    axes[1].scatter(np.full(vpt.size, n), vpt, color="tab:blue", s=18)
for ax in axes:
    ax.set_xscale("log")
    ax.set_xticks(sizes, [str(n) for n in sizes])
    ax.minorticks_off()
    ax.set_xlabel("network nodes")
axes[0].set(ylabel="autonomous accuracy (T = 100)", ylim=(None, 1.0))
axes[1].set(ylabel="valid prediction time (steps)")
glue("fig-size", fig, display=False)
plt.close(fig)

# %% [markdown]
# ```{glue:figure} fig-size
# :name: fig-size
# Non-VN readout at τ = 18 with the default hyperparameters on networks of different
# sizes: autonomous accuracy (left; diverged runs at 0) and valid prediction time
# (right, steps until the error exceeds 20 % of the range), one dot per realisation.
# ```
#
# {numref}`fig-size` is a first look, not an answer: the hyperparameters were chosen
# for 500 nodes, the number of realisations is the profile's, and the ridge penalty
# that suits 224 features need not suit 974. A fair comparison tunes each
# size (`nwnbook tune` with `n_nodes` changed in a profile). The simulation cost per
# run grows faster than the node count (the last column; `nwnbook bench` measures the
# solver alone).

# %% [markdown]
# ## Readout selection for non-VN
#
# The non-VN readout uses every free node (474 at 500 nodes). The paper asks whether a
# selection of readout nodes would do as well. `ExperimentConfig.nonvn_nodes` draws a
# seeded random subset of the free nodes (the same rule as the VN readout nodes); here
# the same non-VN τ = 18 defaults run with subsets of several sizes on the paper-size
# network of the profile.

# %%
free = base.n_nodes - base.n_inputs - 1
counts = (5, 10, None) if PROFILE.name == "smoke" else (25, 50, 100, 200, None)
configs = [
    replace(base, nonvn_nodes=k).with_seed(seed)
    for k in counts
    for seed in EVALUATION_SEEDS[: PROFILE.n_eval_seeds]
]
subset_records = run_many(configs, progress=False)
by_count = {k: [r for r in subset_records if r["config"]["nonvn_nodes"] == k] for k in counts}

# %% tags=["hide-input"]
fig, ax = plt.subplots(figsize=(5.5, 3.4), constrained_layout=True)
for k, recs in by_count.items():
    n = free if k is None else k
    acc = np.array([r["metrics"]["accuracy_100"] for r in recs])
    ax.scatter(np.full(acc.size, n), np.clip(acc, 0, 1), color="tab:red", s=18)
    ax.scatter([n], [np.mean(np.clip(acc, 0, 1))], marker="_", s=300, color="k")
ax.set_xscale("log")
ticks = [free if k is None else k for k in counts]
ax.set_xticks(ticks, [str(t) for t in ticks])
ax.minorticks_off()
ax.set(
    xlabel="readout nodes (all free nodes on the right)",
    ylabel="autonomous accuracy (T = 100)",
    ylim=(None, 1.0),
)
glue("fig-readout-selection", fig, display=False)
plt.close(fig)
glue("free-nodes", free, display=False)

# %% [markdown]
# ```{glue:figure} fig-readout-selection
# :name: fig-readout-selection
# Non-VN readout at τ = 18 (defaults) from random subsets of the free nodes: one dot
# per realisation, the bar is the mean (diverged runs drawn at 0).
# ```
#
# {numref}`fig-readout-selection` uses random subsets; a selection by a criterion
# (nodes far from the inputs, nodes with the most varied voltages, greedy forward
# selection on training data) is the natural next step, and the ridge penalty was not
# re-tuned for the smaller feature sets. With all {glue:text}`free-nodes` free nodes the
# readout is the paper's non-VN.
