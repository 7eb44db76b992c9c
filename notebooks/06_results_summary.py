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
# # Results summary
#
# The paper's headline numbers beside the ones this build computed. Everything below is
# read from `results/<profile>/` as written by `nwnbook reproduce`; the profile, the
# commit and the compute time are part of the table's provenance.

# %% tags=["remove-cell"]
import json

from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.pipeline.protocol import load_evaluation, reproduce
from nwnbook.pipeline.tables import format_pm
from nwnbook.report import figures
from nwnbook.report.style import case_label, chapter_setup, glue_budget, glue_figure
from nwnbook.report.tables import markdown_table
from nwnbook.task.paper import BASELINE_CASES, CASES, PAPER_LONG_HORIZON, PAPER_TABLE1

PROFILE, LAYOUT = chapter_setup()
glue_budget(PROFILE)

# %% [markdown]
# ```{note}
# The numbers on this page come from {glue:text}`profile-budget`.
# ```

# %% tags=["hide-input"]
reproduce(PROFILE.name, results=LAYOUT.root, progress=False)  # reads the results when they exist
log = json.loads(LAYOUT.reproduce_log.read_text())
history = log["history"]
wall = sum(h["provenance"]["wall_s"] for h in history) / 60
cpu = sum(h["provenance"]["cpu_s"] for h in history) / 60
first = history[0]["provenance"]
info = log["provenance"]
print(
    f"profile      {PROFILE.name}: {PROFILE.trials} trials per study, "
    f"{PROFILE.n_tuning_seeds} tuning and {PROFILE.n_eval_seeds} evaluation realisations, "
    f"{PROFILE.n_nodes}-node networks"
)
print(f"first run    {first['date']} at commit {first['git_commit']}")
print(f"compute      {wall:.1f} min wall, {cpu:.1f} min CPU over {len(history)} reproduce calls")
print(f"this build   {info['date']} at commit {info['git_commit']}")


# %% tags=["hide-input"]
def paper(case, key: str) -> str:
    values = {**PAPER_TABLE1.get(case, {}), **PAPER_LONG_HORIZON.get(case, {})}
    return format_pm(*values[key], 3) if key in values else "–"


evaluations = {
    (c, src): load_evaluation(c, PROFILE.name, src, results=LAYOUT.root)
    for c in CASES + BASELINE_CASES
    for src in ("best", "default")
}
short, long = [], []
for c in CASES + BASELINE_CASES:
    best, default = evaluations[(c, "best")].summary, evaluations[(c, "default")].summary
    short.append(
        [
            case_label(c),
            paper(c, "accuracy_100"),
            best["accuracy_100"].pm(3),
            default["accuracy_100"].pm(3),
            f"{best.diverged}/{best.n}",
        ]
    )
    long.append(
        [
            case_label(c),
            paper(c, "nrmse_500"),
            best["nrmse_500"].pm(3),
            paper(c, "js_500"),
            best["js_500"].pm(3),
            f"{best['js_calibration_500'].mean:.3f}",
        ]
    )
header = ["case", "paper", "nwnbook, tuned", "nwnbook, defaults", "diverged within T = 500"]
display(Markdown("**Autonomous accuracy, T = 100** (Table 1)\n\n" + markdown_table(header, short)))
header = ["case", "NRMSE: paper", "nwnbook", "JS: paper", "nwnbook", "JS of two true windows"]
display(Markdown("**Long horizon, T = 500** (tuned)\n\n" + markdown_table(header, long)))
glue("summary-profile", PROFILE.name, display=False)

# %% tags=["hide-input"]
glue_figure("fig-summary", figures.paper_comparison([evaluations[(c, "best")] for c in CASES]))

# %% [markdown]
# ```{glue:figure} fig-summary
# :name: fig-summary
# The paper (black) and this build (red, tuned hyperparameters), mean ± s.d. over
# realisations; grey: the JS distance between two unrelated true windows.
# ```
#
# The last six rows of each table are software baselines the paper does not run: an
# echo state network of the network's size and the NG-RC with linear + quadratic and
# linear + cubic features, tuned with the same budget and evaluated on the same windows
# ({doc}`How good is good? <09_baselines>`).

# %% [markdown]
# ## Where this build differs from the paper
#
# Computed from the same files: for each case, the tuned accuracy against the paper's
# Table 1, in units of the paper's standard deviation, with the runs that diverged.

# %% tags=["hide-input"]
items = []
for c in CASES:
    best = evaluations[(c, "best")].summary
    mean, sd = PAPER_TABLE1[c]["accuracy_100"]
    ours = best["accuracy_100"].mean
    kept = best.score_non_diverged
    verdict = (
        "within 1 s.d. of" if abs(ours - mean) <= sd else ("above" if ours > mean else "below")
    )
    item = (
        f"- **{case_label(c)}**: {ours:.3f} against {mean:.3f}, "
        f"{(ours - mean) / sd:+.1f} paper s.d. ({verdict} the paper); "
        f"{best.diverged} of {best.n} runs diverged within T = 500"
    )
    if kept and kept.n < best.n:
        item += f"; {kept.mean:.3f} without the runs that diverged within T = 100"
    items.append(item + ".")
display(Markdown("\n".join(items)))

# %% [markdown]
# Mean ± s.d. over the evaluation realisations of the {glue:text}`summary-profile`
# profile (the paper: 10 realisations). *Tuned* is the best trial of each Optuna study
# (chosen after re-scoring its top trials on more tuning realisations: {doc}`05_tuning`),
# *defaults* the hand-picked `nwnbook.task.paper.DEFAULTS`; a diverged run counts as
# accuracy −1 and JS $\sqrt{\ln 2}$. The full tables, with train accuracy, floors and
# valid prediction times, are in `results/<profile>/table1.md` and in the chapter on VN
# and non-VN readouts; the [reproduction notes](../reproduction.md) list every
# choice behind these numbers, and the chapter
# {doc}`Departures from the paper <08_departures>` measures each gap one factor at a time.
