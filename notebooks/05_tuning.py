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
# used for the reported numbers; every trial is scored on the same realisations, so that
# two trials differ by their hyperparameters only. Each tuning run lasts 500 closed-loop
# steps, and a run that diverges anywhere in them scores −1, so that a trial cannot win
# on the first 100 steps and then leave the attractor (chapter 8); the trial still
# completes. The first trial of every study is the hand-picked default, so tuning cannot
# report worse than the defaults on its own realisations; whether that carries over to
# fresh realisations is what the previous chapters measured.
#
# ## The same command, the same study
#
# A study is asked in batches of a size fixed by the profile
# ({glue:text}`tuning-batch` here), never by the number of workers. The proposals of
# batch *b* come from a TPE sampler seeded by (the command's `--seed`, *b*) that sees
# exactly the finished trials of the earlier batches; the batch is evaluated in
# parallel, on local processes or a Dask cluster, and all of it is told before the next
# batch is asked. A median pruner stops a trial after one or two of its realisations
# when its running mean is below the median of the completed trials of *earlier
# batches* at that point, once {glue:text}`prune-startup` of them exist; a pruned trial counts
# towards the budget and cannot be the best. Killed at any point, the same command
# again re-runs the trials left running with their stored parameters and ends with
# the trials an uninterrupted run has.
#
# So the same command on the same commit gives the same trials (parameters, values,
# states), the same best trial and the same tables, bit for bit, on one worker, on two,
# and on a Dask cluster; the test suite checks it in the smoke profile
# (`tests/test_tuning.py`, `tests/test_protocol.py`). That holds for the same package
# versions (`constraints.txt`), the same CPU type and one BLAS thread per process: a
# different BLAS build or instruction set may change the last bits of a run, and TPE,
# which ranks trials by their scores, may then propose differently from there on. What
# is not reproduced: the wall times, the dates and the order in which the workers
# finished.

# %% tags=["remove-cell"]
import json
import warnings
from pathlib import Path

from tqdm import TqdmWarning

warnings.filterwarnings("ignore", category=TqdmWarning)  # optuna imports tqdm.auto
import optuna
from IPython.display import Markdown, display
from myst_nb import glue
from optuna.trial import TrialState

from nwnbook.pipeline.choice import (
    choice_effects,
    recorded_effects,
    rescored_trials,
    selection_bias,
)
from nwnbook.pipeline.profiles import get_profile
from nwnbook.pipeline.protocol import load_evaluation, reproduce
from nwnbook.pipeline.spaces import SPACES
from nwnbook.pipeline.storage import make_storage
from nwnbook.pipeline.tuning import (
    PRUNE_STARTUP,
    chosen_trial,
    study_name,
    top_trial,
    trial_params,
)
from nwnbook.report import figures
from nwnbook.report.style import (
    LABEL,
    case_label,
    chapter_setup,
    glue_budget,
    glue_figure,
    tuning_text,
)
from nwnbook.report.tables import markdown_table
from nwnbook.task.paper import CASES

PROFILE, LAYOUT = chapter_setup()
glue_budget(PROFILE)
glue("tuning-batch", PROFILE.tuning_batch, display=False)
glue("prune-startup", PRUNE_STARTUP, display=False)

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
    best, selection = chosen_trial(st)
    print(
        f"{st.study_name:28s} {len(done)} completed and {len(pruned)} pruned trials, "
        f"best trial {best.number}: {selection['value']:.3f} on all its tuning realisations"
    )

# %% [markdown]
# ## Search spaces
#
# The profile searches the {glue:text}`space-name` space. The paper's own spaces
# (section 2.5) are `nwnbook.pipeline.spaces.SPACES["paper"]`; the wide space extends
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
# ## Choosing the best trial on fresh data
#
# The best of many noisy scores is biased upwards: the trial that wins on three tuning
# realisations is partly the one those realisations happened to flatter. So after its
# last batch each study re-scores its {glue:text}`rescore-top` best completed trials on
# {glue:text}`rescore-seeds` further tuning realisations (never evaluation seeds) and
# chooses the trial with the best mean over all its realisations. Both scores of every
# re-scored trial are kept in the study (its `rescore` attribute).

# %% tags=["hide-input"]
rescored = {c: rescored_trials(st) for c, st in studies.items()}
glue_figure("fig-rescore", figures.rescore_scatter(rescored))
bias = selection_bias([r for trials in rescored.values() for r in trials])
glue("selection-bias", bias.pm(3), display=False)
glue("selection-bias-n", bias.n, display=False)
changed = [
    case_label(c) for c, st in studies.items() if top_trial(st).number != chosen_trial(st)[0].number
]
glue(
    "rescore-changed",
    f"changed the choice for {', '.join(changed)}" if changed else "changed no choice",
    display=False,
)
glue("rescore-top", PROFILE.rescore_top, display=False)
glue("rescore-seeds", PROFILE.n_rescore_seeds, display=False)

# %% [markdown]
# ```{glue:figure} fig-rescore
# :name: fig-rescore
# Each re-scored trial's mean accuracy on the re-scoring realisations against its
# tuning score; the chosen trial of each study is ringed. Points below the diagonal
# were flattered by their tuning realisations.
# ```
#
# Over the {glue:text}`selection-bias-n` re-scored trials, the tuning score exceeds the
# re-score by {glue:text}`selection-bias` (mean ± s.d.): that is the selection bias of
# a study of this budget. Re-scoring {glue:text}`rescore-changed`. What the choice buys
# on the fresh evaluation realisations, run by run against the defaults on the same
# networks and windows, for the re-scored choice and for the best tuning score alone:

# %% tags=["hide-input"]
effects = choice_effects(PROFILE, LAYOUT, CASES)
rows = [
    [case_label(c), e["best-tuning"].pm(3), e["best"].pm(3), f"{e['best'].se:.3f}"]
    for c, e in effects.items()
]
header = ["case", "best tuning score − defaults", "re-scored choice − defaults", "s.e."]
display(Markdown(markdown_table(header, rows)))

# %% [markdown]
# Paired differences in accuracy over T = 100 (mean ± s.d. over the evaluation runs;
# s.e.: standard error of the re-scored choice's mean). A positive value: tuning beat
# the hand-picked defaults on realisations it never saw.
#
# At the paper's budget the same comparison is read from two committed records of a
# whole `nwnbook reproduce --profile paper`: before these studies were deterministic
# and re-scored (`studies/results/2026-12-16-paper-profile-3.json`, the best tuning
# score of a study whose trials depended on the host and on which worker finished
# first) and after (`studies/results/2026-12-20-paper-profile-determinism.json`):

# %% tags=["hide-input"]
RECORDS = Path("..") / "studies" / "results"
before, after = (
    recorded_effects(json.loads((RECORDS / f"{name}.json").read_text()))
    for name in ("2026-12-16-paper-profile-3", "2026-12-20-paper-profile-determinism")
)


def mean_se(value: tuple) -> str:
    mean, se = value
    return f"{mean:+.3f}" + ("" if se is None else f" (s.e. {se:.3f})")


rows = [
    [
        case_label(c),
        mean_se(before[c.slug]["best"]),
        mean_se(after[c.slug]["best-tuning"]),
        mean_se(after[c.slug]["best"]),
    ]
    for c in CASES
]
header = ["case", "before: best tuning score", "after: best tuning score"]
header += ["after: re-scored choice"]
display(Markdown(markdown_table(header, rows)))
beaten = [case_label(c) for c in CASES if after[c.slug]["best"][0] > 2 * after[c.slug]["best"][1]]
glue("paper-eval-runs", get_profile("paper").n_eval_seeds, display=False)
glue(
    "paper-tuning-verdict",
    (
        f"beats the defaults by more than two standard errors only for {', '.join(beaten)}"
        if beaten
        else "beats the defaults by more than two standard errors in no case"
    ),
    display=False,
)

# %% [markdown]
# Tuned minus defaults, accuracy over T = 100, {glue:text}`paper-eval-runs` evaluation
# runs per case (the earlier record keeps only the means). At the paper's budget the
# re-scored choice {glue:text}`paper-tuning-verdict`; the two records' evaluation runs
# are not the same (the defaults' own accuracy moved between them), so a difference
# between the columns is a difference of protocols, not of the same runs.
#
# ## Chosen hyperparameters
#
# The chosen trial of each study against the defaults, with its tuning accuracy and
# the accuracy on the fresh evaluation realisations (chapter on VN and non-VN readouts).

# %%
rows = []
for c, st in studies.items():
    best, selection = chosen_trial(st)
    params = ", ".join(
        f"{k} = {v:.3g}" if isinstance(v, float) else f"{k} = {v}"
        for k, v in trial_params(best).items()
    )
    tuned, default = (
        load_evaluation(c, PROFILE.name, source, results=LAYOUT.root).summary["accuracy_100"]
        for source in ("best", "default")
    )
    rows.append(
        [
            case_label(c),
            params,
            f"{best.value:.3f}",
            f"{selection['value']:.3f}",
            tuned.pm(3),
            default.pm(3),
        ]
    )
header = ["case", "hyperparameters of the chosen trial", "tuning accuracy"]
header += ["all tuning realisations", "evaluation (tuned)", "evaluation (defaults)"]
display(Markdown(markdown_table(header, rows)))

# %% [markdown]
# With {glue:text}`tuning-trials` trials per study and {glue:text}`tuning-seeds`
# tuning realisations ({glue:text}`tuning-how`) the {glue:text}`profile-name` profile
# is a small search: the TPE sampler draws its first ten proposals at random before it
# models the objective, and a mean over three realisations is a noisy objective (the
# selection bias above). The `paper` profile runs 50 trials per study.

# %% tags=["remove-cell"]
glue("tuning-trials", PROFILE.trials, display=False)
glue("tuning-seeds", PROFILE.n_tuning_seeds, display=False)
glue("tuning-how", tuning_text(PROFILE), display=False)
glue("profile-name", PROFILE.name, display=False)
