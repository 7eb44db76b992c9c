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
# # Tuning
#
# The paper selects hyperparameters per (method, τ) by Bayesian optimisation with Optuna
# {cite}`akiba2019optuna`. `nwnbook.pipeline.tuning` runs one seeded TPE study per case.
# A trial scores the mean closed-loop accuracy over T = 100 on the profile's *tuning*
# realisations (seeds 0, 1, 2, …, each on its own window of the series), which are never
# used for the reported numbers. Each tuning run lasts 500 closed-loop steps, and a run
# that diverges anywhere in them scores −1, so that a trial cannot win on the first 100
# steps and then leave the attractor (chapter 8); the trial still completes. The first
# trial of every study is the hand-picked default, so tuning cannot report worse than
# the defaults on its own realisations; whether that carries over to fresh realisations
# is what the previous chapters measured. After eight trials a median pruner stops a
# trial after one or two of its realisations when its running mean is below the median
# of the earlier trials at that point; a pruned trial counts towards the budget and
# cannot be the best.

# %% tags=["remove-cell"]
import warnings

from tqdm import TqdmWarning

warnings.filterwarnings("ignore", category=TqdmWarning)  # optuna imports tqdm.auto
import optuna
from IPython.display import Markdown, display
from myst_nb import glue
from optuna.trial import TrialState

from nwnbook.pipeline.protocol import load_evaluation, reproduce
from nwnbook.pipeline.spaces import SPACES
from nwnbook.pipeline.storage import make_storage
from nwnbook.pipeline.tuning import chosen_trial, study_name, trial_params
from nwnbook.report import figures
from nwnbook.report.style import LABEL, case_label, chapter_setup, glue_budget, glue_figure
from nwnbook.report.tables import markdown_table
from nwnbook.task.paper import CASES

PROFILE, LAYOUT = chapter_setup()
glue_budget(PROFILE)

# %% [markdown]
# ```{note}
# The numbers on this page come from {glue:text}`profile-budget`.
# ```

# %%
reproduce(PROFILE.name, results=LAYOUT.root, progress=False)  # reads the results when they exist
storage = make_storage(None, LAYOUT)
studies = {
    c: optuna.load_study(
        study_name=study_name(c, PROFILE.space, PROFILE, PROFILE.ridge_search), storage=storage
    )
    for c in CASES
}
completed = {
    c: st.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)) for c, st in studies.items()
}
for st in studies.values():
    done = st.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    pruned = st.get_trials(deepcopy=False, states=(TrialState.PRUNED,))
    other = len(st.trials) - len(done) - len(pruned)
    print(
        f"{st.study_name:24s} {len(done)} completed and {len(pruned)} pruned trials"
        + (f" ({other} left unfinished by an interrupted worker)" if other else "")
        + f", best {chosen_trial(st)[0].value:.3f} (trial {chosen_trial(st)[0].number})"
    )

# %% [markdown]
# ## Search spaces
#
# The profile searches the {glue:text}`space-name` space. The paper's own spaces
# (section 2.5) are `nwnbook.pipeline.tuning.SPACES["paper"]`; the wide space extends
# them where the paper's reported values or this model's exploration fall outside (the
# paper's VN α of 3.094 lies outside its own [0.005, 2]).

# %%
for method in ("vn", "nonvn"):
    for d in SPACES[PROFILE.space][method]:
        scale = "log" if d.log else "linear"
        kind = "integer" if d.integer else "real"
        print(f"{LABEL[method]:7s} {d.name:10s} [{d.low:g}, {d.high:g}] {scale}, {kind}")

# %% [markdown]
# ## Optimisation history

# %% tags=["hide-input"]
glue_figure("fig-history", figures.optimisation_history(completed))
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
    trials = {c: done for c, done in completed.items() if c.method == method}
    fig = figures.hyperparameter_slices(trials, SPACES[PROFILE.space][method])
    glue_figure(f"fig-slices-{method}", fig)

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
rows = []
for c, st in studies.items():
    params = ", ".join(
        f"{k} = {v:.3g}" if isinstance(v, float) else f"{k} = {v}"
        for k, v in trial_params(chosen_trial(st)[0]).items()
    )
    best, default = (
        load_evaluation(c, PROFILE.name, source, results=LAYOUT.root).summary["accuracy_100"]
        for source in ("best", "default")
    )
    tuning = chosen_trial(st)[0].value
    rows.append([case_label(c), params, f"{tuning:.3f}", best.pm(3), default.pm(3)])
header = ["case", "hyperparameters of the best trial", "tuning accuracy"]
header += ["evaluation accuracy (best)", "evaluation accuracy (defaults)"]
display(Markdown(markdown_table(header, rows)))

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
