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
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.book import LABEL, chapter_setup
from nwnbook.protocol import (
    CASES,
    PAPER_TABLE1,
    load_evaluation,
    median_run,
    reproduce,
    table_markdown,
    table_rows,
)

PROFILE, RESULTS = chapter_setup()

# %% [markdown]
# `reproduce` runs (or, when its results exist, reads) the whole protocol of the
# {glue:text}`profile-name` profile: {glue:text}`profile-trials` Optuna trials per case
# on {glue:text}`profile-tuning` tuning realisations, then
# {glue:text}`profile-eval` evaluation realisations with a 500-step closed loop, for the
# study's best trial (`best`) and for the hand-picked defaults (`default`). From a
# shell the same step is `nwnbook reproduce --profile NAME` (`smoke`, `quick` or
# `paper`); `make book` runs it before building.

# %%
record = reproduce(PROFILE.name, results=RESULTS, progress=False)
evaluations = {
    (m, t, s): load_evaluation(m, t, PROFILE.name, s, results=RESULTS)
    for m, t in CASES
    for s in ("best", "default")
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
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.2), constrained_layout=True)
    for ax, tau in zip(axes, (18, 21), strict=True):
        rec, run = median_run(evaluations[(method, tau, "best")], "accuracy_100", RESULTS)
        n_show = 100
        t_train = np.arange(-n_show, 0)
        t_auto = np.arange(100)
        ax.plot(t_train, run["y_train_true"][-n_show:], color="0.2", lw=1.2, label="true")
        ax.plot(
            t_train,
            run["y_train_pred"][-n_show:],
            color="tab:blue",
            lw=1,
            ls="-",
            label="teacher-forced prediction",
        )
        ax.plot(t_auto, run["y_true"][:100], color="0.2", lw=1.2)
        ax.plot(t_auto, run["y_pred"][:100], color="tab:red", lw=1.2, label="autonomous prediction")
        ax.axvline(-0.5, color="k", ls="--", lw=1)
        m = rec["metrics"]
        ax.set(
            title=f"{LABEL[method]}, τ = {tau}: realisation {rec['config']['network_seed']}, "
            f"accuracy {m['accuracy_100']:.3f} (T = 100)",
            ylabel="y",
        )
    axes[-1].set_xlabel("step relative to the switch to autonomy")
    axes[0].legend(loc="lower left", fontsize=8, ncol=3)
    glue(f"fig-timeseries-{method}", fig, display=False)
    plt.close(fig)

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
# Accuracy is $1 - \mathrm{NRMSE}$ over the first $T = 100$ autonomous steps (NRMSE
# divides by the range of the true window), mean ± s.d. over the evaluation
# realisations. A run whose prediction leaves the bounds is stopped, counted as
# *diverged* and scored accuracy −1, so a mean with a diverged run is pulled far down;
# the last column counts them.

# %%
rows = table_rows([evaluations[(m, t, s)] for m, t in CASES for s in ("best", "default")])
display(Markdown(table_markdown(rows, "table1")))

# %% tags=["hide-input"]
fig, ax = plt.subplots(figsize=(8.5, 3.8))
for i, (method, tau) in enumerate(CASES):
    for j, (source, color) in enumerate((("best", "tab:red"), ("default", "tab:blue"))):
        ev = evaluations[(method, tau, source)]
        acc = np.array([r["metrics"]["accuracy_100"] for r in ev["records"]])
        x = i + (j - 0.5) * 0.22
        ax.scatter(
            np.full(acc.size, x),
            np.clip(acc, 0, 1),
            color=color,
            s=18,
            zorder=3,
            label=source if i == 0 else None,
        )
        n_div = int(np.sum(acc < 0))
        if n_div:
            ax.annotate(
                f"{n_div} diverged", (x, 0.0), fontsize=7, ha="center", va="bottom", rotation=90
            )
    mean, sd = PAPER_TABLE1[(method, tau)]["accuracy_100"]
    ax.errorbar(
        i + 0.33,
        mean,
        sd,
        fmt="s",
        color="k",
        ms=5,
        capsize=3,
        label="paper (mean ± s.d.)" if i == 0 else None,
    )
    floor = evaluations[(method, tau, "best")]["summary"]["floor_mean_accuracy_100"]["mean"]
    ax.hlines(
        floor,
        i - 0.4,
        i + 0.4,
        color="0.5",
        ls=":",
        label="floor: predict the training mean" if i == 0 else None,
    )
ax.set_xticks(range(len(CASES)), [f"{LABEL[m]}, τ = {t}" for m, t in CASES])
ax.set(ylabel="autonomous accuracy (T = 100)", ylim=(0, 1.02))
ax.legend(fontsize=8, loc="lower right")
glue("fig-accuracy", fig, display=False)
plt.close(fig)

best = {(m, t): evaluations[(m, t, "best")]["summary"]["accuracy_100"] for m, t in CASES}
for (m, t), s in best.items():
    glue(f"acc-{m}-{t}", f"{s['mean']:.3f} ± {s['sd']:.3f}", display=False)
    glue(
        f"paper-acc-{m}-{t}",
        "{:.3f} ± {:.3f}".format(*PAPER_TABLE1[(m, t)]["accuracy_100"]),
        display=False,
    )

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
