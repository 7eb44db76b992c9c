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
# # VN and non-VN readouts
#
# The network is used as a reservoir for one-step-ahead prediction of the Mackey–Glass
# series {cite}`MackeyGlass1977`, then run *closed loop*: after training, its own
# prediction is fed back as the next input, with no access to the true signal
# {cite}`jaegerHarnessing2004,pathakModelFree2018`. Two readouts are compared
# (model chapter):
#
# - **non-VN**: the voltages of all free nodes after each input value;
# - **VN** (virtual nodes {cite}`appeltant2011information`): each input is held for a
#   period $T$ and the voltages of $N_{r}$ readout nodes are sampled 20 times within it.
#
# Both feed a ridge regression with a skip connection (Eq. 3–4). This chapter runs the
# paper's protocol: hyperparameters tuned with Optuna {cite}`akiba2019optuna` on tuning
# realisations (next chapters), then evaluated on fresh realisations (new network,
# electrodes and input weights) that were never used for tuning.

# %% tags=["remove-cell"]
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.pipeline.protocol import load_evaluation, reproduce
from nwnbook.pipeline.tables import format_pm, table_markdown, table_rows
from nwnbook.report import figures
from nwnbook.report.style import chapter_setup, glue_budget, glue_figure
from nwnbook.task.paper import CASES, PAPER_TABLE1, Case

PROFILE, LAYOUT = chapter_setup()
glue_budget(PROFILE)

# %% [markdown]
# ```{note}
# The numbers on this page come from {glue:text}`profile-budget`.
# ```

# %% [markdown]
# `reproduce` runs (or, when its results exist, reads) the whole protocol of the
# {glue:text}`profile-name` profile: {glue:text}`profile-trials` Optuna trials per case
# on {glue:text}`profile-tuning` tuning realisations, then
# {glue:text}`profile-eval` evaluation realisations with a 500-step closed loop, for the
# study's best trial (`best`) and for the hand-picked defaults (`default`). From a
# shell the same step is `nwnbook reproduce --profile NAME` (`smoke`, `quick` or
# `paper`); `make book` runs it before building.

# %%
reproduce(PROFILE.name, results=LAYOUT.root, progress=False)
evaluations = {
    (case, source): load_evaluation(case, PROFILE.name, source, results=LAYOUT.root)
    for case in CASES
    for source in ("best", "default")
}

# %% tags=["remove-cell"]
glue("profile-name", PROFILE.name, display=False)
glue("profile-trials", PROFILE.trials, display=False)
glue("profile-tuning", PROFILE.n_tuning_seeds, display=False)
glue("profile-eval", PROFILE.n_eval_seeds, display=False)


# %% [markdown]
# ## Training and autonomous prediction (paper Figs. 3–4)

# %% tags=["hide-input"]
for method in ("vn", "nonvn"):
    best = [evaluations[(Case(method, tau), "best")] for tau in (18, 21)]
    runs = [ev.load_run(ev.median_record("accuracy_100"), LAYOUT) for ev in best]
    glue_figure(f"fig-timeseries-{method}", figures.training_and_autonomy(runs))

# %% [markdown]
# ```{glue:figure} fig-timeseries-vn
# :name: fig-timeseries-vn
# VN readout with the tuned hyperparameters: the last 100 teacher-forced steps and the
# first 100 autonomous steps (after the dashed line) at τ = 18 (top) and τ = 21
# (bottom), for the evaluation realisation with the median accuracy.
# ```
#
# ```{glue:figure} fig-timeseries-nonvn
# :name: fig-timeseries-nonvn
# The same for the non-VN readout.
# ```
#
# {numref}`fig-timeseries-vn` and {numref}`fig-timeseries-nonvn` show one realisation
# each, the one with the median autonomous accuracy; the table and the next figure show
# all of them.
#
# ## Table 1 recomputed
#
# Accuracy is $1 - \mathrm{NRMSE}$ ({eq}`eq-nrmse`) over the first $T = 100$ autonomous
# steps, mean ± s.d. over the evaluation
# realisations. A run whose prediction leaves the bounds is stopped, counted as
# *diverged* and scored accuracy −1, so a mean with a diverged run is pulled far down;
# the last column counts them.

# %%
rows = table_rows([evaluations[(c, s)] for c in CASES for s in ("best", "default")])
display(Markdown(table_markdown(rows, "table1")))

# %% tags=["hide-input"]
fig = figures.accuracy_by_case(
    [evaluations[(c, "best")] for c in CASES], [evaluations[(c, "default")] for c in CASES]
)
glue_figure("fig-accuracy", fig)
for c in CASES:
    ours, paper = evaluations[(c, "best")].summary["accuracy_100"], PAPER_TABLE1[c]["accuracy_100"]
    glue(f"acc-{c.method}-{c.tau}", ours.pm(3), display=False)
    glue(f"paper-acc-{c.method}-{c.tau}", format_pm(*paper, 3), display=False)

# %% [markdown]
# ```{glue:figure} fig-accuracy
# :name: fig-accuracy
# Autonomous accuracy of every evaluation realisation (dots; diverged runs at 0 and
# annotated), with the tuned (red) and default (blue) hyperparameters, beside the
# paper's mean ± s.d. (black) and the accuracy of predicting the training mean (dotted).
# ```
#
# With the tuned hyperparameters of this profile, VN reaches
# {glue:text}`acc-vn-18` (τ = 18) and {glue:text}`acc-vn-21` (τ = 21) against the paper's
# {glue:text}`paper-acc-vn-18` and {glue:text}`paper-acc-vn-21`; non-VN reaches
# {glue:text}`acc-nonvn-18` and {glue:text}`acc-nonvn-21` against
# {glue:text}`paper-acc-nonvn-18` and {glue:text}`paper-acc-nonvn-21`
# ({numref}`fig-accuracy`). The {glue:text}`profile-name` profile evaluates
# {glue:text}`profile-eval` realisations; the paper's Table 1 uses 10 (the `paper`
# profile). The floors are the accuracy of two predictions that use no reservoir at all;
# a result near them has learned little. The reproduction notes discuss the gaps.
