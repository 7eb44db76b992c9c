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
# # Departures from the paper
#
# Most of the paper reproduces: VN at τ = 18 and both non-VN cases reach or pass the
# paper's Table 1. Four results do not, or did not when this book was first built: VN
# at τ = 21; the NRMSE over T = 500; predictions that stay on the attractor for
# T = 500; and the decay time of Fig. 2. This chapter takes each in turn, names the
# hypotheses, measures them one factor at a time, and gives a verdict. The paper's
# non-VN training NRMSE, which is no better than persistence, is the last section.
#
# Every choice here is made on *exploration* realisations (seeds 100 and up), never on
# the realisations the book reports; the chapters before this one use the result.

# %% tags=["remove-cell"]
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.pipeline.departures import FACTORS, effect_rows, factor_studies, study_budget
from nwnbook.pipeline.protocol import evaluation_plan, load_evaluation, reproduce, run_cached
from nwnbook.pipeline.rates import all_bounded, rate_interval, runs_to_bound
from nwnbook.report import figures
from nwnbook.report.style import case_label, chapter_setup, glue_budget, glue_figure
from nwnbook.report.tables import markdown_table
from nwnbook.task import CASES, Case
from nwnbook.task.metrics import decorrelated_nrmse, nrmse
from nwnbook.task.paper import PAPER_LONG_HORIZON, PAPER_TABLE1
from nwnbook.task.windows import window_offsets, window_range_ratios

PROFILE, LAYOUT = chapter_setup()
glue_budget(PROFILE)
N_SEEDS, N_WINDOWS = study_budget(PROFILE)
glue("study-runs", f"{N_SEEDS} exploration realisations × {N_WINDOWS} windows", display=False)

# %% [markdown]
# ```{note}
# The protocol's numbers on this page come from {glue:text}`profile-budget`; each level
# of a factor study runs on {glue:text}`study-runs`.
# ```

# %%
reproduce(PROFILE.name, results=LAYOUT.root, progress=False)  # reads the results when they exist
best = {c: load_evaluation(c, PROFILE.name, "best", results=LAYOUT.root) for c in CASES}
default = {c: load_evaluation(c, PROFILE.name, "default", results=LAYOUT.root) for c in CASES}

# %% tags=["hide-input"]
rows = []
for c in CASES:
    s = best[c].summary
    paper_acc = PAPER_TABLE1[c]["accuracy_100"]
    paper_nr = PAPER_LONG_HORIZON[c]["nrmse_500"]
    rows.append(
        [
            case_label(c),
            s.score.pm(3),
            f"{paper_acc[0]:.3f} ± {paper_acc[1]:.3f}",
            s["nrmse_500"].pm(3),
            f"{paper_nr[0]:.3f} ± {paper_nr[1]:.3f}",
            f"{s.diverged}/{s.n}",
        ]
    )
header = ["case", "accuracy T=100", "paper", "NRMSE T=500", "paper", "diverged within T=500"]
display(Markdown(markdown_table(header, rows)))

# %% [markdown]
# ## One window for every realisation
#
# Eq. 2 starts from one fixed history, so read literally every realisation of the paper
# trains on the same stretch of the series and predicts the same window: the floors,
# the calibration and the window's own difficulty are the same in every run, and the
# spread over realisations says nothing about the spread over windows. The NRMSE of
# Eq. 5 divides by the window's range, so a narrow window makes the same error count
# for more. The figure shows how the range of the score window compares with the range
# of the training part over many seeded windows (`nwnbook.task.windows`), with the
# fixed window (offset 0) marked.

# %% tags=["hide-input"]
ratios, fixed = {}, {}
for c in (Case("vn", 18), Case("vn", 21)):
    cfg = default[c].records[0].config
    offsets = [
        window_offsets(s, 1, teacher_inputs=cfg.teacher_inputs)[0] for s in range(1000, 1400)
    ]
    y = cfg.series.generate(max(offsets) + cfg.teacher_inputs + cfg.score_window)
    label = f"τ = {c.tau}"
    ratios[label] = window_range_ratios(y, offsets, cfg.teacher_inputs, cfg.score_window)
    fixed[label] = float(window_range_ratios(y, [0], cfg.teacher_inputs, cfg.score_window)[0])
    glue(f"fixed-ratio-{c.tau}", f"{fixed[label]:.2f}", display=False)
    glue(f"ratio-{c.tau}", f"{ratios[label].mean():.2f} ± {ratios[label].std():.2f}", display=False)
    glue(f"ratio-below-{c.tau}", f"{np.mean(ratios[label] < fixed[label]):.0%}", display=False)
glue_figure("fig-window-ranges", figures.window_ranges(ratios, fixed))

# %% [markdown]
# ```{glue:figure} fig-window-ranges
# :name: fig-window-ranges
# Range of the 100-step score window over the range of the teacher-forced part, for 400
# seeded windows (VN defaults' training length), with the paper's single window
# (dashed).
# ```
#
# At τ = 21 the fixed window is narrow: its range is {glue:text}`fixed-ratio-21` of the
# training range, against {glue:text}`ratio-21` over seeded windows, and only
# {glue:text}`ratio-below-21` of them are narrower (at τ = 18: {glue:text}`fixed-ratio-18`
# against {glue:text}`ratio-18`). Every number in this book therefore comes from runs
# that each start at their own seeded offset into one long trajectory of Eq. 2, in tuning
# and in evaluation alike; the literal protocol stays available
# (`nwnbook reproduce --literal`). The tables report mean ± s.d. over runs and the worst
# run, and the floors and the calibration now have a spread of their own.
#
# ## Two readings of the NRMSE
#
# The paper divides by "the range of the true signal" of signals "rescaled to [0, 1]":
# the window's range, or the range of the whole rescaled series. Every run stores both
# (reproduction notes); the headline is the window's range, the stricter reading.

# %% tags=["hide-input"]
rows = []
for c in CASES:
    s = best[c].summary
    rows.append([case_label(c), s.score.pm(3), s["accuracy_series_100"].pm(3)])
display(Markdown(markdown_table(["case", "window range", "series range"], rows)))

# %% [markdown]
# ## Factor studies
#
# Six protocol choices might explain the VN τ = 21 gap; each is an option of
# `ExperimentConfig` and is swept alone, with every other setting at the defaults, on the
# same exploration realisations and windows, so that the levels can be compared run by
# run (`nwnbook.pipeline.departures`, `nwnbook departures` on the command line):
#
# - **electrodes**: 25 inputs + 1 drain (ours) against the group's reference example,
#   24 + 1 (the paper's "475 available (500 − 25)");
# - **normalisation**: mean-centred (the paper's words) against z-scored (the reference
#   code);
# - **washout**: before the $t_\mathrm{train}$ training pairs or inside them;
# - **VN training length**: 3,000 (the defaults) against the paper's 1,000;
# - **VN period** and **readout nodes** around the defaults.
#
# The first two are repeated for non-VN at τ = 21. An effect is the mean of the
# run-by-run differences from the factor's first level, ± its standard error.

# %%
levels = factor_studies(PROFILE, LAYOUT)
effects = [row for f in FACTORS for row in effect_rows(f, levels[f.name])]

# %% tags=["hide-input"]
rows = []
for r in effects:
    eff = r.get("accuracy_100_effect")
    rows.append(
        [
            r["case"],
            r["factor"],
            r["label"],
            f"{r['accuracy_100_mean']:.3f} ± {r['accuracy_100_sd']:.3f}",
            "–" if eff is None else f"{eff:+.3f} ± {r['accuracy_100_effect_se']:.3f}",
            f"{r['nrmse_500_mean']:.3f}",
            f"{r['diverged']}/{r['runs']}",
        ]
    )
header = ["case", "factor", "level", "accuracy T=100", "effect", "NRMSE T=500", "diverged"]
display(Markdown(markdown_table(header, rows)))
glue_figure("fig-factor-effects", figures.factor_effects(effects))

# %% tags=["remove-cell"]
vn21 = effects[0]
glue("vn21-defaults", f"{vn21['accuracy_100_mean']:.3f}", display=False)


def significant(rows) -> str:
    """The effects beyond two standard errors, as text."""
    big = [
        f"{r['case']} {r['factor']} = {r['label']}: "
        f"{r['accuracy_100_effect']:+.3f} ± {r['accuracy_100_effect_se']:.3f}"
        for r in rows
        if "accuracy_100_effect" in r
        and abs(r["accuracy_100_effect"]) > 2 * r["accuracy_100_effect_se"]
    ]
    return "; ".join(big) or "none"


def best_gain(rows) -> str:
    """The largest gain of a VN factor level, as text."""
    r = max(
        (r for r in rows if "accuracy_100_effect" in r and r["case"].startswith("VN")),
        key=lambda r: r["accuracy_100_effect"],
    )
    return (
        f"{r['factor']} = {r['label']}, "
        f"{r['accuracy_100_effect']:+.3f} ± {r['accuracy_100_effect_se']:.3f}"
    )


glue("significant", significant(effects), display=False)
glue("best-gain", best_gain(effects), display=False)
RECORD = Path("..") / "studies" / "results" / "2026-12-17-departures-paper-budget"
record = json.loads(RECORD.with_suffix(".json").read_text())["rows"]
ref = record[0]
glue("record-name", f"{RECORD.relative_to('..')}.md", display=False)
glue("record-runs", f"{ref['runs']} runs", display=False)
glue(
    "record-defaults",
    f"{ref['accuracy_100_mean']:.3f} ± {ref['accuracy_100_sd']:.3f}",
    display=False,
)
glue("record-defaults-sd", f"{ref['accuracy_100_sd']:.3f}", display=False)
glue("record-best", best_gain(record), display=False)
glue("record-significant", significant(record), display=False)

# %% [markdown]
# ```{glue:figure} fig-factor-effects
# :name: fig-factor-effects
# Paired effect of each factor level on the autonomous accuracy at T = 100, against the
# factor's first level (± 2 standard errors), on exploration realisations.
# ```
#
# With the defaults and seeded windows VN τ = 21 scores {glue:text}`vn21-defaults` on
# these realisations. The largest gain of a single factor here is
# {glue:text}`best-gain`.
#
# z-scoring divides the input by the series' standard deviation (0.26 at τ = 21), so at
# the same α it drives the network about four times harder: that, not the
# normalisation as such, is what makes those runs diverge, and it is a direction the
# tuning of α covers anyway.
#
# Effects on this page larger than two standard errors: {glue:text}`significant`.
#
# The decisions rest on the same studies at the paper budget,
# {glue:text}`record-runs` per level (`nwnbook departures --profile paper`, record
# {glue:text}`record-name`): there, VN τ = 21 with the defaults scored
# {glue:text}`record-defaults`, against the paper's 0.8975 ± 0.0332. The largest gain of
# a single factor was {glue:text}`record-best`, and the effects larger than two standard
# errors were {glue:text}`record-significant`. **Verdict:** none of the protocol choices
# the paper leaves open closes the gap, so the defaults stay as they were and each
# alternative stays an option. The spread over windows (s.d.
# {glue:text}`record-defaults-sd`) is several times the paper's spread over realisations
# (0.033), which is what a single fixed window gives.
#
# ## VN τ = 21 on more windows
#
# The table at the top measures each case on one window per realisation, the tuned
# VN τ = 21 with a standard error of {glue:text}`vn21-se1`. Here each evaluation
# realisation of every case predicts a second window of its own (`nwnbook
# evaluate --windows 2`; the first window's runs are those of the table, reused).

# %%
two = replace(PROFILE, n_windows=2)
plans = [evaluation_plan(c, two, "best", results=LAYOUT.root) for c in CASES]
wide = dict(zip(CASES, run_cached(plans, LAYOUT, progress=False), strict=True))
s1 = best[Case("vn", 21)].summary.score
glue("vn21-se1", f"{s1.sd / np.sqrt(s1.n):.3f} ({s1.n} runs)", display=False)
VN = [Case("vn", 18), Case("vn", 21)]

# %% tags=["hide-input"]
TARGET = PAPER_TABLE1[Case("vn", 21)]["accuracy_100"]
rows = []
for c in VN:
    for label, ev in (("1 window", best[c]), ("2 windows", wide[c])):
        s = ev.summary.score
        rows.append(
            [
                case_label(c),
                label,
                s.n,
                s.pm(4),
                f"{s.sd / np.sqrt(s.n):.4f}",
                f"{ev.summary.diverged}/{ev.summary.n}",
            ]
        )
header = ["case", "windows per realisation", "runs", "accuracy T=100", "s.e.", "diverged"]
display(Markdown(markdown_table(header, rows)))
s21 = wide[Case("vn", 21)].summary.score
se21 = s21.sd / np.sqrt(s21.n)
goal = TARGET[0] - TARGET[1]
glue("vn21-wide", f"{s21.mean:.4f} ± {s21.sd:.4f}", display=False)
glue("vn21-wide-se", f"{se21:.4f}", display=False)
glue("vn21-wide-runs", f"{s21.n}", display=False)
glue("vn21-goal-verdict", "reaches" if s21.mean >= goal else "falls short of", display=False)
glue("vn21-goal-gap", f"{s21.mean - goal:+.4f}", display=False)
gap = (TARGET[0] - s21.mean) / se21
glue(
    "vn21-paper-gap",
    f"{abs(gap):.1f} standard errors {'below' if gap > 0 else 'above'} the paper's mean",
    display=False,
)
if s21.mean >= TARGET[0]:
    verdict = "on fresh realisations and windows, the tuned VN at τ = 21 reaches the paper"
elif s21.mean >= goal:
    verdict = (
        "on fresh realisations and windows, the tuned VN at τ = 21 is within the paper's "
        "spread; what stays below the paper is its mean, by an amount the factor studies "
        "do not explain"
    )
else:
    verdict = (
        "with this profile's budget the tuned VN at τ = 21 stays below the paper's "
        "mean − 1 s.d.; the factor studies find no protocol choice that would close the gap"
    )
glue("vn21-verdict", verdict, display=False)

# %% [markdown]
# On {glue:text}`vn21-wide-runs` runs the tuned VN τ = 21 scores {glue:text}`vn21-wide`
# (standard error {glue:text}`vn21-wide-se`): it {glue:text}`vn21-goal-verdict` the
# paper's mean − 1 s.d., 0.864 ({glue:text}`vn21-goal-gap`), and it lies
# {glue:text}`vn21-paper-gap`, 0.8975. With the
# range of the whole rescaled series as the denominator (the other reading above) it
# is higher still. **Verdict:** {glue:text}`vn21-verdict`.
#
# ## Leaving the attractor: what the tuning rewards
#
# The paper tunes on T = 100 and does not say more. Scored that way, a trial is free to
# pick settings that predict the first 100 steps well and then diverge: the paper-profile
# run of 2026-12-16 (record `studies/results/2026-12-16-paper-profile-2.md`, the T = 100
# objective on one fixed window) chose for VN τ = 21 a trial that scored 0.938 on its
# tuning realisations and diverged within T = 500 on 7 of 10 evaluation realisations,
# while the paper's Figs. 5–8 show bounded predictions in every case. The objective now
# runs every tuning realisation for 500 closed-loop steps and scores a divergence
# anywhere in them as −1 (`Profile.tuning_horizon`; `--literal` restores T = 100).

# %% tags=["hide-input"]
rows = []
for c in CASES:
    for name, ev in (("tuned", best[c]), ("defaults", default[c])):
        hit100 = sum(bool(r.metrics["diverged_100"]) for r in ev.records)
        rows.append([case_label(c), name, f"{hit100}/{ev.summary.n}", f"{ev.summary.diverged}"])
display(Markdown(markdown_table(["case", "settings", "diverged by T=100", "by T=500"], rows)))

# %% [markdown]
# {glue:text}`bounded-lead` A trial is scored on {glue:text}`tuning-runs` runs, one
# per tuning realisation, and a setting that leaves the attractor in a fraction $p$ of
# its runs passes all of them with probability $(1 - p)^n$: for rare divergences the
# objective cannot tell it from a setting that never does. The rate of the tuned
# settings has to be measured on
# many runs, which the two-window evaluations above provide.

# %% tags=["hide-input"]
n_tune = PROFILE.n_tuning_seeds
runs = [r for c in CASES for r in wide[c].records]
k = sum(bool(r.metrics["diverged_500"]) for r in runs)
rate = rate_interval(k, len(runs))
rows = [
    [
        case_label(c),
        f"{wide[c].summary.diverged}/{wide[c].summary.n}",
        ", ".join(str(r.config.network_seed) for r in wide[c].records if r.metrics["diverged_500"])
        or "–",
    ]
    for c in CASES
]
display(Markdown(markdown_table(["case (tuned)", "diverged within T=500", "realisations"], rows)))
n_table = PROFILE.n_eval_seeds * len(CASES)
panels = {
    "a tuning trial": n_tune,
    "one case of Table 1": PROFILE.n_eval_seeds,
    "the paper's four cases": n_table,
}
# With no divergence seen, the odds are read at the interval's upper end.
p_read = rate[0] if k else rate[2]
glue("rate-read", "that rate" if k else "the interval's upper end", display=False)
glue_figure("fig-bounded-odds", figures.bounded_odds(panels, rate))
glue("tuning-runs", f"{n_tune}", display=False)
early = sum(bool(r.metrics["diverged_100"]) for c in CASES for r in best[c].records)
glue(
    "bounded-lead",
    "Scored this way, no tuned setting of this build leaves the attractor within the first "
    "100 steps of an evaluation run, the failure the T = 100 objective allowed."
    if early == 0
    else f"Even scored this way, {early} tuned evaluation runs of this build leave the "
    "attractor within the first 100 steps.",
    display=False,
)
glue("rate", f"{k}/{len(runs)} = {rate[0]:.3f}", display=False)
glue("rate-ci", f"{rate[1]:.3f}–{rate[2]:.3f}", display=False)
glue("pass-tuning", f"{all_bounded(p_read, n_tune):.2f}", display=False)
glue("pass-table", f"{all_bounded(p_read, n_table):.2f}", display=False)
glue("table-runs", f"{n_table}", display=False)
p90 = 1 - 0.9 ** (1 / n_table)  # the rate at which the four cases are bounded 9 times in 10
glue("p90", f"{p90:.4f}", display=False)
glue("runs-p90", f"{runs_to_bound(p90):,}", display=False)

# %% [markdown]
# ```{glue:figure} fig-bounded-odds
# :name: fig-bounded-odds
# Chance that every run of a tuning trial, of one case of Table 1 and of the paper's
# four cases stays bounded, against the per-run divergence rate, with the rate measured on the
# two-window evaluations of the tuned settings (95 % interval shaded).
# ```
#
# The tuned settings diverge within T = 500 in {glue:text}`rate` of these runs (95 %
# interval {glue:text}`rate-ci`). At {glue:text}`rate-read` a tuning trial passes all
# its runs with probability {glue:text}`pass-tuning`, while all
# {glue:text}`table-runs` runs of the paper's four cases stay bounded with probability
# {glue:text}`pass-table`. For all of them to be bounded 9 times in 10 the rate
# would have to be below {glue:text}`p90`, and showing that (at 95 %) takes
# {glue:text}`runs-p90` bounded runs of the chosen setting, two orders of magnitude
# more than a study runs per trial. **Verdict:** with an objective scored on a few
# runs, an occasional divergence among the evaluation runs is expected, not a defect of
# one study; the paper's figures show one run per case, and its Table 1 does not say
# how many of its runs stayed bounded. The divergence rule and the count of diverged
# runs stay in every table of this book.

# %% [markdown]
# ## The NRMSE over T = 500
#
# Over 500 steps, about five Lyapunov times, a chaotic prediction decorrelates from the
# truth even when it stays on the attractor. Once it has, its error is that of an
# unrelated stretch of the series: two independent values with the window's variance
# $s^2$ differ by $2 s^2$ in mean square, twice the error of predicting the window's
# mean. A prediction that tracks for $v$ of $T$ steps and then decorrelates therefore
# scores about $\frac{s}{\Delta y}\sqrt{2 (T - v) / T}$
# (`nwnbook.task.metrics.decorrelated_nrmse`), which is below the mean predictor only
# when $v > T/2$. Every bounded run of this book's evaluations is a dot below; the
# triangles on the right edge are the paper's means.

# %% tags=["hide-input"]
steps = np.arange(0, 501, 10)
windows = []
for c in (Case("vn", 18), Case("vn", 21)):  # both delays' windows, pooled
    y = best[c].records[0].config.series.generate(60_000)
    windows += [y[o : o + 500] for o in range(1000, 59_000, 500)]
cfg = best[CASES[0]].records[0].config
curve = np.mean([decorrelated_nrmse(w, steps) for w in windows], axis=0)
mean_nrmse = float(np.mean([nrmse(w, np.full(w.size, w.mean())) for w in windows]))
paper500 = {c: PAPER_LONG_HORIZON[c]["nrmse_500"][0] for c in CASES}
evs = {c: [best[c], default[c]] for c in CASES}
glue_figure("fig-t500", figures.long_horizon_error(evs, steps, curve, mean_nrmse, paper500))
v_paper = 500 * (1 - (min(paper500.values()) / mean_nrmse) ** 2 / 2)
glue("mean-nrmse", f"{mean_nrmse:.3f}", display=False)
glue("v-paper", f"{v_paper:.0f}", display=False)
glue("lyap-paper", f"{v_paper * cfg.series.lyapunov_exponent():.1f}", display=False)
bounded = [r for c in CASES for ev in evs[c] for r in ev.records if not r.metrics["diverged_500"]]
glue("v-ours", f"{np.median([r.metrics['valid_steps'] for r in bounded]):.0f}", display=False)

# %% [markdown]
# ```{glue:figure} fig-t500
# :name: fig-t500
# NRMSE over T = 500 against the valid prediction time of every bounded evaluation run
# (tuned and defaults), the curve of a prediction that tracks for $v$ steps and then
# decorrelates (averaged over many windows of τ = 18 and 21), the mean predictor (dotted,
# {glue:text}`mean-nrmse`) and the paper's means (triangles).
# ```
#
# The curve is an idealisation: a valid run already errs by up to 20 % of the range,
# and decorrelation is gradual, so real runs lie above it. Within that, what keeps a
# bounded run below the mean predictor is how long it tracks the truth, and the bounded
# runs here track for a median of {glue:text}`v-ours` steps. The paper's lowest mean
# NRMSE at T = 500 would need about {glue:text}`v-paper` steps of tracking on this
# curve, {glue:text}`lyap-paper` Lyapunov times, while its own T = 100 accuracies put a
# tenth of the range of error on the prediction within the first Lyapunov time.
# **Verdict:** the T = 500 gap is not a property of a bounded prediction that this
# model lacks; it is how long the prediction tracks. A paper value below the mean
# predictor implies a much longer tracking time than its T = 100 errors suggest, or a
# different normalisation of the long-horizon NRMSE; the paper does not say which.
#
# ## The decay time of Fig. 2
#
# Chapter 2 measures a decay of about 0.12 s against the paper's ≈ 0.4 s, and shows why
# no network of this model can do otherwise with the group's constants: at 0 V every
# junction state falls at $\eta b V_\mathrm{reset}$, so the last junction is off after
# 0.1 s, whatever the network. A decay constant $b \approx 2.5$ gives the paper's value;
# a drop to a level just below $V_\mathrm{reset}$ does not
# ({numref}`fig-decay-readings`).
#
# ## The paper's training NRMSE
#
# The paper reports a non-VN training NRMSE of 0.0345 (τ = 18) and 0.047 (τ = 21). A
# readout with a skip connection predicts $u_{m+1} = W r_m + u_m$, so $W = 0$ is
# persistence, and the ridge fit, which could choose $W = 0$ at any λ, cannot fit its own
# training data worse than that. Persistence on the training part of each case scores:

# %% tags=["hide-input"]
rows = []
for c in CASES:
    r = default[c].records[0]
    cfg = r.config
    y = cfg.series.generate(cfg.series_offset + cfg.teacher_inputs)[cfg.series_offset :]
    train = y[cfg.washout :]
    persistence = nrmse(train[1:], train[:-1])
    rows.append(
        [
            case_label(c),
            f"{persistence:.4f}",
            f"{default[c].summary['train_nrmse'].mean:.4f}",
            f"{PAPER_TABLE1[c]['train_nrmse'][0]:.4f}",
        ]
    )
header = ["case", "persistence", "this readout (defaults)", "paper"]
display(Markdown(markdown_table(header, rows)))

# %% [markdown]
# The paper's non-VN training NRMSE is no better than persistence, which its own readout
# contains, so it was probably computed differently (for example over the rescaled
# series, or with another normalisation); the table keeps the paper's numbers beside
# ours without trying to match them.
