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
# # Results summary
#
# The paper's headline numbers beside the ones this build computed. Everything below is
# read from `results/<profile>/` as written by `nwnbook reproduce`; the profile, the
# commit and the compute time are part of the table's provenance.

# %% tags=["remove-cell"]
import json

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.book import LABEL, chapter_setup
from nwnbook.protocol import (
    CASES,
    PAPER_LONG_HORIZON,
    PAPER_TABLE1,
    load_evaluation,
    reproduce,
)

PROFILE, RESULTS = chapter_setup()

# %% tags=["hide-input"]
reproduce(PROFILE.name, results=RESULTS, progress=False)  # reads the results when they exist
log = json.loads((RESULTS / PROFILE.name / "reproduce.json").read_text())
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
def pm(summary: dict, key: str, digits: int = 3) -> str:
    return f"{summary[key]['mean']:.{digits}f} ± {summary[key]['sd']:.{digits}f}"


def paper(values: tuple[float, float], digits: int = 3) -> str:
    return f"{values[0]:.{digits}f} ± {values[1]:.{digits}f}"


summaries = {
    (m, t, src): load_evaluation(m, t, PROFILE.name, src, results=RESULTS)["summary"]
    for m, t in CASES
    for src in ("best", "default")
}
short = [
    "| case | paper | nwnbook, tuned | nwnbook, defaults | diverged within T = 500 |",
    "|---|---|---|---|---|",
]
long = [
    "| case | NRMSE: paper | nwnbook | JS: paper | nwnbook | JS of two true windows |",
    "|---|---|---|---|---|---|",
]
for m, t in CASES:
    best, default = summaries[(m, t, "best")], summaries[(m, t, "default")]
    short.append(
        f"| {LABEL[m]}, τ = {t} | {paper(PAPER_TABLE1[(m, t)]['accuracy_100'])} "
        f"| {pm(best, 'accuracy_100')} | {pm(default, 'accuracy_100')} "
        f"| {best['diverged']}/{best['n']} |"
    )
    long.append(
        f"| {LABEL[m]}, τ = {t} | {paper(PAPER_LONG_HORIZON[(m, t)]['nrmse_500'])} "
        f"| {pm(best, 'nrmse_500')} | {paper(PAPER_LONG_HORIZON[(m, t)]['js_500'])} "
        f"| {pm(best, 'js_500')} | {best['js_500_calibration']['mean']:.3f} |"
    )
display(Markdown("**Autonomous accuracy, T = 100** (Table 1)\n\n" + "\n".join(short)))
display(Markdown("**Long horizon, T = 500** (tuned)\n\n" + "\n".join(long)))
glue("summary-profile", PROFILE.name, display=False)

# %% tags=["hide-input"]
fig, axes = plt.subplots(1, 3, figsize=(11, 3.3), constrained_layout=True)
panels = (
    ("accuracy_100", PAPER_TABLE1, "autonomous accuracy, T = 100"),
    ("nrmse_500", PAPER_LONG_HORIZON, "NRMSE, T = 500"),
    ("js_500", PAPER_LONG_HORIZON, "JS distance, T = 500"),
)
x = np.arange(len(CASES))
for ax, (key, table, title) in zip(axes, panels, strict=True):
    ours = [
        load_evaluation(m, t, PROFILE.name, "best", results=RESULTS)["summary"][key]
        for m, t in CASES
    ]
    ref = [table[c][key] for c in CASES]
    ax.errorbar(
        x - 0.1,
        [r[0] for r in ref],
        [r[1] for r in ref],
        fmt="s",
        color="k",
        capsize=3,
        label="paper",
    )
    ax.errorbar(
        x + 0.1,
        [o["mean"] for o in ours],
        [o["sd"] for o in ours],
        fmt="o",
        color="tab:red",
        capsize=3,
        label=f"nwnbook ({PROFILE.name})",
    )
    if key == "js_500":
        cal = [
            load_evaluation(m, t, PROFILE.name, "best", results=RESULTS)["summary"][
                "js_500_calibration"
            ]["mean"]
            for m, t in CASES
        ]
        ax.scatter(x, cal, marker="_", s=200, color="0.5", label="two true windows")
    ax.set_xticks(x, [f"{LABEL[m]}\nτ = {t}" for m, t in CASES], fontsize=8)
    ax.set_title(title, fontsize=10)
axes[0].legend(fontsize=8)
axes[2].legend(fontsize=8)
glue("fig-summary", fig, display=False)
plt.close(fig)

# %% [markdown]
# ```{glue:figure} fig-summary
# :name: fig-summary
# The paper (black) and this build (red, tuned hyperparameters), mean ± s.d. over
# realisations; grey: the JS distance between two unrelated true windows.
# ```

# %% [markdown]
# ## Where this build differs from the paper
#
# Computed from the same files: for each case, the tuned accuracy against the paper's
# Table 1, in units of the paper's standard deviation, with the runs that diverged.

# %% tags=["hide-input"]
items = []
for m, t in CASES:
    best = summaries[(m, t, "best")]
    mean, sd = PAPER_TABLE1[(m, t)]["accuracy_100"]
    ours = best["accuracy_100"]["mean"]
    kept = best.get("accuracy_100_non_diverged")
    verdict = (
        "within 1 s.d. of" if abs(ours - mean) <= sd else ("above" if ours > mean else "below")
    )
    item = (
        f"- **{LABEL[m]}, τ = {t}**: {ours:.3f} against {mean:.3f}, "
        f"{(ours - mean) / sd:+.1f} paper s.d. ({verdict} the paper); "
        f"{best['diverged']} of {best['n']} runs diverged within T = 500"
    )
    if kept and kept["n"] < best["n"]:
        item += f"; {kept['mean']:.3f} without the runs that diverged within T = 100"
    items.append(item + ".")
display(Markdown("\n".join(items)))

# %% [markdown]
# Mean ± s.d. over the evaluation realisations of the {glue:text}`summary-profile`
# profile (the paper: 10 realisations). *Tuned* is the best trial of each Optuna study,
# *defaults* the hand-picked `nwnbook.experiment.DEFAULTS`; a diverged run counts as
# accuracy −1 and JS $\sqrt{\ln 2}$. The full tables, with train accuracy, floors and
# valid prediction times, are in `results/<profile>/table1.md` and in the chapter on VN
# and non-VN readouts; the [reproduction notes](../book/reproduction.md) list every
# choice behind these numbers and discuss the gaps.
