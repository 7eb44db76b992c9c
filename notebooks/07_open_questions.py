# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     notebook_metadata_filter: kernelspec,jupytext
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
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
import numpy as np
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.pipeline.beyond import network_size, readout_subsets
from nwnbook.report import figures
from nwnbook.report.style import chapter_setup, glue_budget, glue_figure
from nwnbook.report.tables import markdown_table

PROFILE, LAYOUT = chapter_setup()
glue_budget(PROFILE, tuned=False)

# %% [markdown]
# ```{note}
# The numbers on this page come from {glue:text}`profile-budget`.
# ```

# %% [markdown]
# `network_size` evaluates the defaults on the profile's evaluation realisations at each
# size and keeps the runs under `results/<profile>/`, like the protocol's evaluations; a
# rebuild reads them back.

# %%
by_size = network_size(PROFILE, LAYOUT)  # {nodes: Evaluation}

# %% tags=["hide-input"]
rows = []
for n, ev in by_size.items():
    s = ev.summary
    rows.append(
        [
            n,
            s.n,
            ev.records[0].config.n_free,
            s["accuracy_100"].pm(3),
            s["nrmse_500"].pm(3),
            f"{s['valid_steps'].mean:.0f}",
            f"{s.diverged}/{s.n}",
            f"{np.mean([r.wall_s for r in ev.records]):.1f}",
        ]
    )
header = ["nodes", "realisations", "features", "autonomous accuracy T=100", "NRMSE T=500"]
header += ["valid steps", "diverged", "wall per run (s)"]
display(Markdown(markdown_table(header, rows)))

# %% tags=["hide-input"]
glue_figure("fig-size", figures.accuracy_against_size(by_size))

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
by_count = readout_subsets(PROFILE, LAYOUT)  # {readout nodes (None: all free): Evaluation}

# %% tags=["hide-input"]
glue_figure("fig-readout-selection", figures.accuracy_against_readout(by_count))
glue("free-nodes", by_count[None].records[0].config.n_free, display=False)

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
