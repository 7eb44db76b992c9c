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
# # Tuning
#
# The paper selects hyperparameters per (method, τ) by Bayesian optimisation with Optuna
# {cite}`akiba2019optuna`. `nwnbook.tuning` runs one seeded TPE study per case. A trial
# scores the mean closed-loop accuracy over T = 100 on the profile's *tuning*
# realisations (seeds 0, 1, 2, …), which are never used for the reported numbers; a
# diverged run scores −1 and the trial still completes. The first trial of every study
# is the hand-picked default, so tuning cannot report worse than the defaults on its own
# realisations; whether that carries over to fresh realisations is what the previous
# chapters measured. After eight trials a median pruner stops a trial after one or two
# of its realisations when its running mean is below the median of the earlier trials
# at that point; a pruned trial counts towards the budget and cannot be the best.

# %% tags=["remove-cell"]
import warnings

from tqdm import TqdmWarning

warnings.filterwarnings("ignore", category=TqdmWarning)  # optuna imports tqdm.auto
import matplotlib.pyplot as plt
import numpy as np
import optuna
from IPython.display import Markdown, display
from myst_nb import glue
from optuna.trial import TrialState

from nwnbook.book import LABEL, chapter_setup
from nwnbook.protocol import CASES, load_evaluation, reproduce
from nwnbook.tuning import SPACES, make_storage, study_name

PROFILE, RESULTS = chapter_setup()

# %%
reproduce(PROFILE.name, results=RESULTS, progress=False)  # reads the results when they exist
storage = make_storage(None, PROFILE, RESULTS)
studies = {
    (m, t): optuna.load_study(
        study_name=study_name(m, t, PROFILE.space, PROFILE.name), storage=storage
    )
    for m, t in CASES
}
for st in studies.values():
    done = st.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    pruned = st.get_trials(deepcopy=False, states=(TrialState.PRUNED,))
    other = len(st.trials) - len(done) - len(pruned)
    print(
        f"{st.study_name:24s} {len(done)} completed and {len(pruned)} pruned trials"
        + (f" ({other} left unfinished by an interrupted worker)" if other else "")
        + f", best {st.best_value:.3f} (trial {st.best_trial.number})"
    )

# %% [markdown]
# ## Search spaces
#
# The profile searches the {glue:text}`space-name` space. The paper's own spaces
# (section 2.5) are `nwnbook.tuning.SPACES["paper"]`; the wide space extends them where
# the paper's reported values or this model's exploration fall outside (the paper's VN α
# of 3.094 lies outside its own [0.005, 2]).

# %%
for method in ("vn", "nonvn"):
    for d in SPACES[PROFILE.space][method]:
        scale = "log" if d.log else "linear"
        kind = "integer" if d.integer else "real"
        print(f"{LABEL[method]:7s} {d.name:10s} [{d.low:g}, {d.high:g}] {scale}, {kind}")

# %% [markdown]
# ## Optimisation history

# %% tags=["hide-input"]
fig, axes = plt.subplots(1, 4, figsize=(12, 3.2), sharey=True, constrained_layout=True)
for ax, (m, t) in zip(axes, CASES, strict=True):
    done = studies[(m, t)].get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    done.sort(key=lambda tr: tr.number)
    values = np.array([tr.value for tr in done])
    order = np.arange(1, values.size + 1)
    ax.scatter(order, np.clip(values, 0, 1), s=14, color="tab:blue", label="trial")
    ax.step(
        order, np.maximum.accumulate(values), where="post", color="tab:red", label="best so far"
    )
    ax.scatter([1], [values[0]], s=40, facecolor="none", edgecolor="k", label="trial 1 = defaults")
    ax.set(title=f"{LABEL[m]}, τ = {t}", xlabel="finished trial")
axes[0].set_ylabel("mean tuning accuracy (T = 100)")
axes[0].legend(fontsize=7, loc="lower right")
glue("fig-history", fig, display=False)
plt.close(fig)
glue("space-name", PROFILE.space, display=False)

# %% [markdown]
# ```{glue:figure} fig-history
# :name: fig-history
# Tuning accuracy of every completed trial (blue; negative values, from diverged runs,
# drawn at 0; pruned trials are not shown) and the best so far (red). The circled first
# trial is the defaults.
# ```
#
# ## Where the good trials lie

# %% tags=["hide-input"]
for method in ("vn", "nonvn"):
    dims = SPACES[PROFILE.space][method]
    fig, axes = plt.subplots(
        2, len(dims), figsize=(2.6 * len(dims), 4.8), sharey=True, constrained_layout=True
    )
    for row, tau in enumerate((18, 21)):
        done = studies[(method, tau)].get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
        values = np.clip([tr.value for tr in done], 0, 1)
        for col, d in enumerate(dims):
            ax = axes[row, col]
            x = [tr.params[d.name] for tr in done]
            ax.scatter(x, values, s=14, c=[tr.number for tr in done], cmap="viridis")
            if d.log:
                ax.set_xscale("log")
            ax.set_xlim(d.low, d.high)
            if row == 1:
                ax.set_xlabel(d.name)
        axes[row, 0].set_ylabel(f"τ = {tau}: accuracy")
    fig.suptitle(
        f"{LABEL[method]}: tuning accuracy against each hyperparameter (colour: trial number)",
        fontsize=10,
    )
    glue(f"fig-slices-{method}", fig, display=False)
    plt.close(fig)

# %% [markdown]
# ```{glue:figure} fig-slices-vn
# :name: fig-slices-vn
# VN trials: tuning accuracy against each searched hyperparameter, τ = 18 (top) and
# τ = 21 (bottom), over the full search range.
# ```
#
# ```{glue:figure} fig-slices-nonvn
# :name: fig-slices-nonvn
# The same for non-VN.
# ```
#
# ## Chosen hyperparameters
#
# The best trial of each study against the defaults, with the tuning accuracy and the
# accuracy on the fresh evaluation realisations (chapter on VN and non-VN readouts).

# %%
lines = [
    "| case | hyperparameters of the best trial | tuning accuracy | evaluation accuracy "
    "(best) | evaluation accuracy (defaults) |",
    "|---|---|---|---|---|",
]
for m, t in CASES:
    st = studies[(m, t)]
    params = ", ".join(
        f"{k} = {v:.3g}" if isinstance(v, float) else f"{k} = {v}"
        for k, v in st.best_trial.params.items()
    )
    ev_best = load_evaluation(m, t, PROFILE.name, "best", results=RESULTS)["summary"]
    ev_def = load_evaluation(m, t, PROFILE.name, "default", results=RESULTS)["summary"]
    lines.append(
        f"| {LABEL[m]}, τ = {t} | {params} | {st.best_value:.3f} "
        f"| {ev_best['accuracy_100']['mean']:.3f} ± {ev_best['accuracy_100']['sd']:.3f} "
        f"| {ev_def['accuracy_100']['mean']:.3f} ± {ev_def['accuracy_100']['sd']:.3f} |"
    )
display(Markdown("\n".join(lines)))

# %% [markdown]
# With {glue:text}`tuning-trials` trials per study and {glue:text}`tuning-seeds`
# tuning realisations the {glue:text}`profile-name` profile is a small search: the TPE
# sampler draws its first ten proposals at random before it models the objective, and a
# mean over three realisations is a noisy objective (in a prototype, settings chosen on
# two realisations lost 0.1–0.15 accuracy on fresh ones). The `paper` profile runs 50
# trials per study.

# %% tags=["remove-cell"]
glue("tuning-trials", PROFILE.trials, display=False)
glue("tuning-seeds", PROFILE.n_tuning_seeds, display=False)
glue("profile-name", PROFILE.name, display=False)
