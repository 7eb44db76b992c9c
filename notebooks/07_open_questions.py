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
# The paper closes with open questions. Two of them are about the non-VN readout:
#
# - Would a larger network let non-VN catch up with VN?
# - Would a selection of readout nodes do better than every free node?
#
# This chapter answers both with the same protocol as the rest of the book:
# hyperparameters chosen on tuning realisations, results reported on fresh
# evaluation realisations that nothing was chosen on. The series is Mackey–Glass
# at τ = 18. A third question, other chaotic benchmarks, has its own chapter
# ({doc}`11_other_systems`).
#
# Comparisons are paired: every setting runs on the same evaluation seeds and the same
# autonomous windows of the series, so a difference is taken run by run and its
# standard error is that of the mean difference. A difference counts as resolved when
# it exceeds twice its standard error.

# %% tags=["remove-cell"]
import numpy as np
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.pipeline.beyond import (
    NONVN_18,
    readout_selection,
    study_profile,
    study_sizes,
    tuned_sizes,
)
from nwnbook.pipeline.profiles import get_profile
from nwnbook.pipeline.protocol import load_evaluation, reproduce
from nwnbook.pipeline.sweeps import paired_effect
from nwnbook.report import figures
from nwnbook.report.style import chapter_setup, glue_figure, study_budget_text
from nwnbook.report.tables import markdown_table
from nwnbook.task import Case

PROFILE, LAYOUT = chapter_setup()
ACC = "accuracy_100"
glue("study-budget", study_budget_text(PROFILE), display=False)
glue("n-inputs", PROFILE.n_inputs, display=False)
glue("nonvn-t-train", f"{study_profile(PROFILE).configure(NONVN_18).t_train:,}", display=False)
paper_study = study_profile(get_profile("paper"))
glue("paper-study-trials", paper_study.trials, display=False)
glue("paper-study-seeds", paper_study.n_eval_seeds, display=False)
glue("paper-study-largest", f"{study_sizes(get_profile('paper'))['nodes'][-1]:,}", display=False)
reproduce(PROFILE.name, results=LAYOUT.root, progress=False)  # the references: read back
protocol = {
    m: load_evaluation(Case(m, 18), PROFILE, "best", LAYOUT.root)
    for m in ("vn", "nonvn", "esn", "nvar")
}


def paired(reference, other) -> tuple[float, float]:
    """Mean run-by-run difference ``other - reference`` in accuracy, and its standard error."""
    effect = paired_effect(reference, other, ACC)
    return effect.mean, effect.se


def resolved(diff: float, se: float) -> str:
    """How a difference compares with twice its standard error."""
    if abs(diff) > 2 * se:
        return "more than twice its standard error"
    return "within twice its standard error, so not resolved by this budget"


# %% [markdown]
# ## Network size
#
# Networks of several sizes are drawn at the paper's wire density, keeping
# {glue:text}`n-inputs` input electrodes and one ground. Each size gets its own Optuna
# study of the non-VN readout, because the ridge penalty that suits
# {glue:text}`size-features-small` features need not suit
# {glue:text}`size-features-large`. The budget is {glue:text}`study-budget`.
#
# The budget is smaller than the protocol's ({doc}`05_tuning`), so that every size gets
# the same one. It tunes only two things: the input amplitude α (by TPE) and the ridge
# λ (exactly, one readout per decade from each simulation). The training length stays at
# its default, {glue:text}`nonvn-t-train` steps. `nwnbook beyond --study sizes` runs
# the same computation from a shell; it writes `beyond-sizes.{csv,json}` under the
# profile's results.

# %%
by_size = tuned_sizes(PROFILE, LAYOUT.root)  # {nodes: Tuned(evaluation, study)}

# %% tags=["remove-cell"]
features = [t.evaluation.records[0].config.n_free for t in by_size.values()]
glue("size-features-small", f"{min(features):,}", display=False)
glue("size-features-large", f"{max(features):,}", display=False)

# %% tags=["hide-input"]
rows = []
for n, t in by_size.items():
    ev, s = t.evaluation, t.evaluation.summary
    rows.append(
        [
            n,
            ev.records[0].config.n_free,
            t.study["finished_trials"],
            f"{t.study['best_value']:.3f}",
            f"{ev.params['ridge']:.0e}",
            f"{ev.params['alpha']:.2f}",
            s[ACC].pm(3),
            s["valid_lyapunov_times"].pm(2),
            f"{s.diverged}/{s.n}",
            f"{np.mean([r.wall_s for r in ev.records]):.1f}",
            f"{t.study['trial_wall_s_total'] / 60:.1f}",
        ]
    )
header = ["nodes", "features", "trials", "best tuning accuracy", "λ", "α"]
header += ["autonomous accuracy T=100", "valid time (Lyapunov times)", "diverged"]
header += ["s per run", "tuning (min, trials summed)"]
display(Markdown(markdown_table(header, rows)))

# %% tags=["hide-input"]
references = {m: protocol[m] for m in ("vn", "esn", "nvar")}
glue_figure("fig-size", figures.accuracy_against_size(by_size, references))

# %% [markdown]
# ```{glue:figure} fig-size
# :name: fig-size
# Non-VN at τ = 18, tuned per network size. Left: autonomous accuracy over T = 100
# (diverged runs drawn at 0), one dot per fresh realisation, the mean of the dots
# joined. The dashed lines are the protocol's tuned VN, ESN and NVAR at the paper's
# size, and the grey lines the two floors. Middle: valid prediction time in Lyapunov
# times. Right: the wall time of one evaluation run and of the tuning study's trials.
# ```

# %% tags=["remove-cell"]
sizes = list(by_size)
ev_at = {n: t.evaluation for n, t in by_size.items()}
vn = protocol["vn"]
paper_n = PROFILE.n_nodes if PROFILE.n_nodes in ev_at else sizes[len(sizes) // 2]
gap_paper = paired(vn, ev_at[paper_n])
glue("size-paper-n", f"{paper_n:,}", display=False)
glue("size-largest", f"{sizes[-1]:,}", display=False)
gain = paired(ev_at[paper_n], ev_at[sizes[-1]])
glue("size-gain", f"{gain[0]:+.3f} ± {gain[1]:.3f}", display=False)
glue("size-gain-verdict", resolved(*gain), display=False)
glue("size-vn", vn.summary[ACC].pm(3), display=False)
glue("size-gap-paper", f"{gap_paper[0]:+.3f} ± {gap_paper[1]:.3f}", display=False)
protocol_nonvn = paired(vn, protocol["nonvn"])
glue("size-protocol-nonvn", protocol["nonvn"].summary[ACC].pm(3), display=False)
glue("size-protocol-gap", f"{protocol_nonvn[0]:+.3f} ± {protocol_nonvn[1]:.3f}", display=False)
larger = [n for n in sizes if n > paper_n]
if gap_paper[0] >= -2 * gap_paper[1]:
    conjecture = (
        "finds no gap to close here: at the paper's size the tuned non-VN is within two "
        "standard errors of the tuned VN, or ahead of it, so these runs cannot show a "
        "larger network closing a gap"
    )
elif not larger:
    conjecture = "cannot be tested in this profile: it has no size above the paper's"
else:
    best_large = max(larger, key=lambda n: ev_at[n].summary[ACC].mean)
    gap = paired(vn, ev_at[best_large])
    if gap[0] >= -2 * gap[1]:
        conjecture = (
            f"is consistent with these runs: at {best_large:,} nodes non-VN is within two "
            f"standard errors of VN ({gap[0]:+.3f} ± {gap[1]:.3f})"
        )
    else:
        conjecture = "fails here: no larger size brings non-VN within two standard errors of VN"
glue("size-conjecture", conjecture, display=False)
first, last = (by_size[n].study["trial_wall_s_total"] for n in (sizes[0], sizes[-1]))
glue("size-cost-ratio", f"{last / first:.0f}" if first > 0 else "–", display=False)
glue("size-ratio", f"{sizes[-1] / sizes[0]:.0f}", display=False)

# %% [markdown]
# ### Verdict
#
# From {glue:text}`size-paper-n` to {glue:text}`size-largest` nodes, the tuned non-VN
# accuracy changes by {glue:text}`size-gain` (paired mean difference ± standard
# error). That is {glue:text}`size-gain-verdict`. At the paper's size, non-VN with this
# budget differs from the protocol's tuned VN ({glue:text}`size-vn`) by
# {glue:text}`size-gap-paper`.
#
# The paper's conjecture, that a larger network would let non-VN catch up with VN,
# {glue:text}`size-conjecture`.
#
# Three cautions:
#
# - **The budgets differ.** VN had the protocol's budget (more trials, the training
#   length searched); the protocol's own tuned non-VN at the paper's size reaches
#   {glue:text}`size-protocol-nonvn`, {glue:text}`size-protocol-gap` from VN.
# - **The best size is chosen on the runs that test it**, which flatters it.
# - **The budget is small** (few trials, few realisations, training length fixed), so
#   read the curve as a trend with wide error bars. The paper profile adds
#   {glue:text}`paper-study-largest` nodes, {glue:text}`paper-study-trials` trials per
#   size and {glue:text}`paper-study-seeds` realisations.
#
# The cost is plain: tuning at the largest size took {glue:text}`size-cost-ratio`
# times the trial time of the smallest, for {glue:text}`size-ratio` times the nodes.
# {doc}`10_large_networks` measures the simulator alone.

# %% [markdown]
# ## Readout selection for non-VN
#
# The non-VN readout reads every free node (474 at 500 nodes). The paper asks whether
# a selection of readout nodes would do as well. Here `ExperimentConfig.nonvn_select`
# chooses `nonvn_nodes` of the free nodes by one of five criteria
# (`nwnbook.task.selection`):
#
# - **random**: a seeded uniform choice, the reference;
# - **far**: the nodes the most junction hops from the nearest input;
# - **variance**: the largest voltage variance during training (the most active nodes);
# - **decorrelated**: a column-pivoted QR of the standardised training voltages, so
#   that each next node adds the most that the chosen ones do not already span;
# - **greedy**: forward selection by orthogonal least squares, so that each next node
#   most reduces the training error of the readout's target.
#
# The data-driven criteria see only the teacher-forced training run, never the
# autonomous window. Every subset runs the non-VN τ = 18 defaults (α, λ and the
# training length) on the profile's {glue:text}`readout-realisations` fresh evaluation
# realisations. The ridge penalty is therefore not re-tuned for the smaller feature
# sets. It is the same for every criterion at a given size, so the criteria compete on
# equal terms. `nwnbook beyond --study readout` runs the same computation.

# %%
by_choice = readout_selection(PROFILE, LAYOUT)  # {(criterion, k or None): Evaluation}

# %% tags=["hide-input"]
glue_figure("fig-readout-selection", figures.accuracy_against_readout(by_choice))
all_free = by_choice["random", None]
glue("free-nodes", all_free.records[0].config.n_free, display=False)
glue("readout-realisations", all_free.summary.n, display=False)
glue("readout-all", all_free.summary[ACC].pm(3), display=False)
ks = sorted({k for _, k in by_choice if k is not None})
criteria = list(dict.fromkeys(c for c, _ in by_choice))
table = [[c, *[by_choice[c, k].summary[ACC].pm(3) for k in ks]] for c in criteria]
display(Markdown(markdown_table(["criterion", *[f"k = {k}" for k in ks]], table)))

# %% [markdown]
# Every free node ({glue:text}`free-nodes` features) reaches {glue:text}`readout-all`.
#
# ```{glue:figure} fig-readout-selection
# :name: fig-readout-selection
# Non-VN at τ = 18 (defaults) read from k free nodes chosen by each criterion.
# Left: autonomous accuracy over T = 100; right: valid prediction time in Lyapunov
# times. Faint dots are runs (diverged ones at 0), lines join the means of the dots,
# and the star is every free node (the paper's non-VN). Grey lines are the floors.
# ```

# %% tags=["remove-cell"]
against_random = {
    c: [paired(by_choice["random", k], by_choice[c, k]) for k in ks]
    for c in criteria
    if c != "random"
}
glue(
    "readout-wins",
    "; ".join(
        f"{c}: {sum(d > 2 * se for d, se in diffs)} better, "
        f"{sum(d < -2 * se for d, se in diffs)} worse"
        for c, diffs in against_random.items()
    ),
    display=False,
)
top = max(against_random, key=lambda c: np.mean([d for d, _ in against_random[c]]))
glue("readout-top", top, display=False)
glue("readout-top-mean", f"{np.mean([d for d, _ in against_random[top]]):+.3f}", display=False)
glue("readout-ks", f"{len(ks)}", display=False)
best = max(((c, k) for c in criteria for k in ks), key=lambda ck: by_choice[ck].summary[ACC].mean)
versus_all = paired(all_free, by_choice[best])
glue("readout-best", f"{best[0]} with k = {best[1]}", display=False)
glue("readout-best-vs-all", f"{versus_all[0]:+.3f} ± {versus_all[1]:.3f}", display=False)
glue("readout-best-verdict", resolved(*versus_all), display=False)

# %% [markdown]
# ### Verdict
#
# Against random subsets of the same size, at each of the {glue:text}`readout-ks`
# sizes, a criterion counts as better or worse when the paired difference exceeds twice
# its standard error: {glue:text}`readout-wins`. The criterion with the largest mean
# gain over random is {glue:text}`readout-top` ({glue:text}`readout-top-mean` in
# accuracy, averaged over the sizes). The best subset overall,
# {glue:text}`readout-best`, differs from every free node by
# {glue:text}`readout-best-vs-all`: {glue:text}`readout-best-verdict`. It is the best
# of many cells on the same runs, which flatters it.
#
# With a few realisations per cell only large effects are resolved. Two things were
# not tried: a ridge penalty re-tuned per subset, and the junctions' switching
# activity as a criterion (the voltage variance stands in for it).
