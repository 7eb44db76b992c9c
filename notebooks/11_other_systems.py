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
# # Other chaotic systems
#
# The paper tests one benchmark, the Mackey–Glass map at two delays, and names other
# chaotic benchmarks as an open question. This chapter runs the same protocol on five
# more series:
#
# - **Mackey–Glass at τ = 17**, milder than the paper's delays.
# - **Mackey–Glass at τ = 30**, whose attractor has more dimensions (though its
#   largest exponent per step is smaller than at the paper's delays).
# - **Three flows**, each integrated by a fixed-step Runge–Kutta scheme and sampled at
#   a fixed step, with coordinate x predicted (`nwnbook.task.flows`):
#   - Lorenz (1963);
#   - Rössler (1976);
#   - Rössler's hyperchaotic system (1979), which has two positive Lyapunov exponents.
#
# x is the coordinate that carries each flow's switching or spiralling. Lorenz's z
# never shows which wing the trajectory is on, and Rössler's z is a train of spikes.
#
# The protocol is unchanged: the same readouts (VN, non-VN) and baselines (ESN, NVAR),
# centred normalisation, teacher-forced training, then the closed loop, on fresh
# evaluation realisations and windows. Horizons are compared in Lyapunov times of each
# series, because one step means something different on every system.

# %% tags=["remove-cell"]
import numpy as np
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.pipeline.beyond import other_systems, study_profile, study_systems, tuned_systems
from nwnbook.pipeline.profiles import get_profile
from nwnbook.pipeline.sweeps import paired_effect
from nwnbook.report import figures
from nwnbook.report.style import (
    LABEL,
    chapter_setup,
    glue_budget,
    glue_figure,
    study_budget_text,
)
from nwnbook.report.tables import markdown_table

PROFILE, LAYOUT = chapter_setup()
glue_budget(PROFILE, tuned=False)
glue("study-budget", study_budget_text(PROFILE), display=False)

# %% [markdown]
# ```{note}
# The first comparison comes from {glue:text}`profile-budget`. Every method runs with
# the defaults of the nearest paper delay (τ = 21 for τ = 30, τ = 18 for τ = 17 and
# the flows), not re-tuned per system. The second comparison ({ref}`tuned-systems`)
# tunes every method on each series with {glue:text}`study-budget`.
# ```

# %% tags=["hide-input"]
rows = []
for src in study_systems(PROFILE):
    lam = src.lyapunov_exponent()
    rows.append([src.label, f"{lam:.4f}", f"{1 / lam:.0f}", f"{100 * lam:.2f}"])
header = ["series", "largest Lyapunov exponent (per step)", "steps per Lyapunov time"]
header += ["Lyapunov times in T = 100"]
display(Markdown(markdown_table(header, rows)))

# %%
by_system = other_systems(PROFILE, LAYOUT)  # {(series slug, method): Evaluation}

# %% tags=["hide-input"]
glue_figure("fig-systems", figures.accuracy_by_system(by_system))
table = []
for (_slug, method), ev in by_system.items():
    s = ev.summary
    table.append(
        [
            ev.case.series.label,
            LABEL[method],
            s["accuracy_100"].pm(3),
            s["valid_lyapunov_times"].pm(2),
            f"{s.diverged}/{s.n}",
        ]
    )
header = ["series", "method", "autonomous accuracy T=100", "valid time (Lyapunov times)"]
display(Markdown(markdown_table([*header, "diverged"], table)))

# %% [markdown]
# ```{glue:figure} fig-systems
# :name: fig-systems
# Every method's defaults on other series: autonomous accuracy over the first 100
# closed-loop steps (left; diverged runs at 0) and valid prediction time in Lyapunov
# times of the series (right), one dot per run; bars are means.
# ```

# %% tags=["remove-cell"]
mean_vlt = {k: ev.summary["valid_lyapunov_times"].mean for k, ev in by_system.items()}
slugs = list(dict.fromkeys(slug for slug, _ in by_system))
# Every method at the largest mean valid time (ties happen: valid times are whole steps).
best = {}
for s in slugs:
    top = max(mean_vlt[k] for k in mean_vlt if k[0] == s)
    best[s] = [m for (t, m) in mean_vlt if t == s and mean_vlt[t, m] == top]
nanowire_best = sum(len(best[s]) == 1 and best[s][0] in ("vn", "nonvn") for s in slugs)
glue("systems-n", str(len(slugs)), display=False)
glue("systems-nanowire-best", str(nanowire_best), display=False)


def _winner(methods):
    return (
        LABEL[methods[0]] if len(methods) == 1 else "a tie of " + ", ".join(map(LABEL.get, methods))
    )


glue(
    "systems-best-list",
    "; ".join(f"{by_system[s, best[s][0]].case.series.label}: {_winner(best[s])}" for s in slugs),
    display=False,
)
vn_vs_nonvn = [
    mean_vlt[s, "vn"] - mean_vlt[s, "nonvn"]
    for s in slugs
    if (s, "vn") in by_system and (s, "nonvn") in by_system
]
glue("systems-vn-ahead", str(int(np.sum(np.array(vn_vs_nonvn) > 0))), display=False)
glue("systems-vn-of", str(len(vn_vs_nonvn)), display=False)

# %% [markdown]
# ## What the runs say
#
# Ranked by mean valid time, the best method per series is
# {glue:text}`systems-best-list`. A nanowire readout is the best alone on
# {glue:text}`systems-nanowire-best` of the {glue:text}`systems-n` series. VN tracks
# longer than non-VN on {glue:text}`systems-vn-ahead` of {glue:text}`systems-vn-of`.
# With the profile's few realisations these rankings are noisy; the dots in
# {numref}`fig-systems` show the spread.
#
# These are the defaults of the paper's delays, and the readouts' input scaling,
# period and ridge penalty were chosen for those series. The next section tunes them.
#
# (tuned-systems)=
# ## Tuned on each series
#
# Each method now gets an Optuna study of its own on each series, on tuning
# realisations, and the best trial is evaluated on the same fresh realisations as
# above. The budget is {glue:text}`study-budget`. VN's studies are the expensive part
# (about 20 simulated sub-steps per input), so the quick profile tunes two series, the
# paper profile all five. `nwnbook beyond --study systems` runs the same
# computation, and `nwnbook reproduce --series <name>` runs a single series with
# the protocol's own budget.

# %%
tuned = tuned_systems(PROFILE, LAYOUT.root)  # {(series slug, method): Tuned}

# %% tags=["hide-input"]
glue_figure(
    "fig-systems-tuned",
    figures.accuracy_by_system({k: t.evaluation for k, t in tuned.items()}),
)
table = []
for (slug, method), t in tuned.items():
    s = t.evaluation.summary
    before = by_system.get((slug, method))
    table.append(
        [
            t.evaluation.case.series.label,
            LABEL[method],
            t.study["finished_trials"],
            s["accuracy_100"].pm(3),
            "–" if before is None else before.summary["accuracy_100"].pm(3),
            s["valid_lyapunov_times"].pm(2),
            f"{s.diverged}/{s.n}",
            f"{t.study['trial_wall_s_total'] / 60:.1f}",
        ]
    )
header = ["series", "method", "trials", "accuracy T=100, tuned", "defaults"]
header += ["valid time (Lyapunov times)", "diverged", "tuning (min, trials summed)"]
display(Markdown(markdown_table(header, table)))

# %% [markdown]
# ```{glue:figure} fig-systems-tuned
# :name: fig-systems-tuned
# Every method tuned on each series: autonomous accuracy over T = 100 (left; diverged
# runs at 0; grey lines are each series' floors) and valid prediction time in
# Lyapunov times (right), one dot per fresh realisation; bars are means.
# ```

# %% tags=["remove-cell"]
VLT = "valid_lyapunov_times"
NANOWIRE = ("vn", "nonvn")
tuned_vlt = {k: t.evaluation.summary[VLT].mean for k, t in tuned.items()}
tuned_slugs = list(dict.fromkeys(slug for slug, _ in tuned))
lines, verdicts = [], {"ahead": 0, "behind": 0, "not resolved": 0}
for slug in tuned_slugs:
    mine = {m: v for (s, m), v in tuned_vlt.items() if s == slug}
    nano = max((m for m in mine if m in NANOWIRE), key=mine.get)
    base = max((m for m in mine if m not in NANOWIRE), key=mine.get)
    # baseline minus nanowire readout, run by run on the same realisations and windows
    effect = paired_effect(tuned[slug, nano].evaluation, tuned[slug, base].evaluation, VLT)
    if effect.mean > 2 * effect.se:
        verdicts["ahead"] += 1
    elif effect.mean < -2 * effect.se:
        verdicts["behind"] += 1
    else:
        verdicts["not resolved"] += 1
    label = tuned[slug, nano].evaluation.case.series.label
    lines.append(
        f"{label}: the best nanowire readout, {LABEL[nano]}, {mine[nano]:.2f} Lyapunov times, "
        f"the best baseline, {LABEL[base]}, {mine[base]:.2f} "
        f"(paired difference {effect.mean:+.2f} ± {effect.se:.2f})"
    )
glue("tuned-list", "; ".join(lines), display=False)
glue(
    "tuned-baseline-verdicts",
    f"ahead by more than twice the standard error on {verdicts['ahead']}, behind on "
    f"{verdicts['behind']} and not resolved on {verdicts['not resolved']}",
    display=False,
)
glue("tuned-n", str(len(tuned_slugs)), display=False)
diverged = sum(t.evaluation.summary.diverged for t in tuned.values())
runs = sum(t.evaluation.summary.n for t in tuned.values())
glue("tuned-diverged", f"{diverged} of {runs}", display=False)
changes = {}  # tuned minus defaults, per method, averaged over the tuned series
for (slug, method), t in tuned.items():
    if (slug, method) in by_system:
        effect = paired_effect(by_system[slug, method], t.evaluation, VLT)
        changes.setdefault(method, []).append(effect.mean)
glue(
    "tuning-change",
    ", ".join(f"{LABEL[m]} {np.mean(v):+.2f}" for m, v in changes.items()),
    display=False,
)
paper_study = study_profile(get_profile("paper"))
glue("paper-study-trials", paper_study.trials, display=False)
glue("paper-study-seeds", paper_study.n_eval_seeds, display=False)

# %% [markdown]
# ### Verdict
#
# After tuning, in valid time: {glue:text}`tuned-list`. {glue:text}`tuned-diverged`
# tuned runs diverged. Tuning changed the mean valid time, against the defaults on
# the same runs' realisations and windows, by {glue:text}`tuning-change` Lyapunov
# times (averaged over the tuned series).
#
# So how does the approach fare on other chaotic benchmarks? Against the best nanowire
# readout of each of the {glue:text}`tuned-n` tuned series, the best software baseline
# is {glue:text}`tuned-baseline-verdicts`. These runs answer only for their budget: few
# trials, few realisations, the training length held at its default, and the best of
# each family picked on the runs that compare them. The paper profile tunes all five
# series with {glue:text}`paper-study-trials` trials per study and
# {glue:text}`paper-study-seeds` realisations.
