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
# # How good is good? Software reservoirs on the same windows
#
# An accuracy of about 0.9 over T = 100 steps, and about one Lyapunov time of valid
# prediction, say little until they stand beside what a reservoir computer *can* do on
# the same task. This chapter runs the field's two standard references through exactly
# the protocol of the nanowire network: the same series and windows, the same
# normalisation, teacher forcing, ridge readout with its skip connection
# ({eq}`eq-readout`), closed loop, divergence rule and metrics, tuned by Optuna on the
# same tuning realisations with the same budget, and evaluated on the same fresh
# realisations (`nwnbook.task.reservoirs`).
#
# The **echo state network** (ESN) {cite}`jaegerHarnessing2004,lukoseviciusPractical2012`
# has $N$ leaky tanh units with a sparse random recurrent matrix $W$ of spectral radius
# $\rho$, leak rate $a$, input weights $w_\mathrm{in}$ and biases $b$:
#
# ```{math}
# :label: eq-esn
# x_m = (1 - a)\, x_{m-1} + a \tanh\left(W x_{m-1} + w_\mathrm{in} u_m + b\right),
# ```
#
# read out from its $N$ states. It has as many units as the network has nodes (500 in
# the paper profile); a realisation is a new $W$, $w_\mathrm{in}$ and $b$.
#
# The **next-generation reservoir computer** (NG-RC, NVAR)
# {cite}`gauthierNextGeneration2021` has no reservoir at all: its features are a
# constant, $k$ delayed inputs $s$ steps apart, and their unique monomials of degree
# $p = 2$ (linear + quadratic) or $p = 3$ (linear + cubic),
#
# ```{math}
# :label: eq-nvar
# \mathbb{O}_m = 1 \oplus (u_m, u_{m-s}, \ldots, u_{m-(k-1)s}) \oplus
# \lceil (u_m, \ldots, u_{m-(k-1)s})^{\otimes p} \rceil .
# ```
#
# It has no random part: its realisations differ only in their windows.
#
# Both are small NumPy implementations in `nwnbook.model.esn` and `nwnbook.model.nvar`,
# checked against ReservoirPy's `Reservoir` and `NVAR` nodes
# {cite}`trouvainReservoirPy2020` on the same matrices (`tests/test_baselines.py`).
# ReservoirPy itself would need as much glue as the implementations: its readout
# has no skip connection, and the protocol's closed loop, divergence rule, snapshot for
# the inner ridge search and per-run records all live in nwnbook.

# %% tags=["remove-cell"]
import numpy as np
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.pipeline.protocol import load_evaluation, reproduce
from nwnbook.report import figures
from nwnbook.report.style import LABEL, chapter_setup, glue_budget, glue_figure
from nwnbook.report.tables import markdown_table
from nwnbook.task import BASELINE_CASES, CASES, Case

PROFILE, LAYOUT = chapter_setup()
glue_budget(PROFILE)

# %% [markdown]
# ```{note}
# The numbers on this page come from {glue:text}`profile-budget`; every method, the
# baselines included, was tuned with that budget on the same tuning realisations.
# ```

# %%
reproduce(PROFILE.name, results=LAYOUT.root, progress=False)  # reads the results when they exist
ORDER = ("esn", "nvar", "nvar3", "nonvn", "vn")
cases = {
    tau: [Case(m, tau) for m in ORDER if Case(m, tau) in (*CASES, *BASELINE_CASES)]
    for tau in (18, 21)
}
best = {
    c: load_evaluation(c, PROFILE.name, "best", results=LAYOUT.root)
    for tau in cases
    for c in cases[tau]
}

# %% [markdown]
# ## One table
#
# Accuracy over T = 100 (Table 1's metric), NRMSE and Jensen–Shannon distance over
# T = 500, valid prediction time (error below 20 % of the range) in Lyapunov times, the
# runs still valid at the end of the 500-step window (for them the valid time is only a
# lower bound), runs that left the attractor within T = 500, and the wall time of one
# evaluation run (teacher forcing and 500 closed-loop steps, one core). The floors are
# the two trivial predictors on the same windows: the training mean and the last
# teacher-forced value.


# %% tags=["hide-input"]
def stat(ev, key: str, digits: int = 3) -> str:
    return ev.summary[key].pm(digits)


def valid_to_the_end(ev) -> int:
    """Runs whose prediction was still valid at the last closed-loop step."""
    return sum(r.metrics["valid_steps"] >= r.config.horizon for r in ev.records)


for tau, group in cases.items():
    ref = best[group[0]].summary
    rows = [
        ["floor: training mean", ref["floor_mean_accuracy_100"].pm(3), *["–"] * 6],
        ["floor: last value", ref["floor_last_value_accuracy_100"].pm(3), *["–"] * 6],
    ]
    for c in group:
        ev = best[c]
        wall = np.mean([r.wall_s for r in ev.records])
        rows.append(
            [
                LABEL[c.method],
                stat(ev, "accuracy_100"),
                stat(ev, "nrmse_500"),
                stat(ev, "js_500"),
                stat(ev, "valid_lyapunov_times", 2),
                f"{valid_to_the_end(ev)}/{ev.summary.n}",
                f"{ev.summary.diverged}/{ev.summary.n}",
                f"{wall:.2f}",
            ]
        )
    header = [
        f"τ = {tau}",
        "accuracy T=100",
        "NRMSE T=500",
        "JS T=500",
        "valid time (Lyapunov times)",
        "valid to the end",
        "diverged",
        "s per run",
    ]
    display(Markdown(markdown_table(header, rows)))

# %% tags=["remove-cell"]
for tau, group in cases.items():
    for c in group:
        s = best[c].summary
        glue(f"acc-{c.method}-{tau}", s["accuracy_100"].pm(3), display=False)
        glue(f"lt-{c.method}-{tau}", f"{s['valid_lyapunov_times'].mean:.2f}", display=False)
nwn = [best[c] for c in CASES]
esn = [best[c] for c in BASELINE_CASES if c.method == "esn"]
ratio = np.mean([e.summary["valid_lyapunov_times"].mean for e in esn]) / np.mean(
    [e.summary["valid_lyapunov_times"].mean for e in nwn]
)
glue("esn-ratio", f"{ratio:.1f}", display=False)
censored = sum(valid_to_the_end(e) for e in esn)
n_esn = sum(e.summary.n for e in esn)
glue(
    "esn-censored",
    f" ({censored} of its {n_esn} runs were still valid at the end of the window, so "
    "these are lower bounds)"
    if censored
    else "",
    display=False,
)
if ratio >= 2:
    verdict = "keeps its prediction several times longer than the nanowire readouts"
elif ratio >= 1:
    verdict = "does not keep its prediction much longer than the nanowire readouts"
else:
    verdict = "keeps its prediction for less time than the nanowire readouts"
glue(
    "verdict",
    f"on this task a software ESN of the same size, through the same protocol, {verdict}",
    display=False,
)

# %% [markdown]
# ## Error against the horizon
#
# Each line is the median over the evaluation runs of the NRMSE over the first $T$
# closed-loop steps, with the band between the quartiles; every method's runs lie on the
# same windows of the series (the realisations' seeded windows), so the lines differ
# only by the method. A diverged run counts as NRMSE 2 from the step it was stopped.

# %% tags=["hide-input"]
glue_figure("fig-baselines-horizon", figures.error_by_method(best, LAYOUT))

# %% [markdown]
# ```{glue:figure} fig-baselines-horizon
# :name: fig-baselines-horizon
# Median NRMSE over the first T autonomous steps (quartile band) for every method at
# τ = 18 (left) and τ = 21 (right), with the error of predicting the training mean
# (dotted) and Lyapunov times on the top axis.
# ```
#
# ## Reading the comparison
#
# The ESN tracks the truth for {glue:text}`lt-esn-18` Lyapunov times at τ = 18 and
# {glue:text}`lt-esn-21` at τ = 21{glue:text}`esn-censored`, on average
# {glue:text}`esn-ratio` times as long as the nanowire readouts
# ({glue:text}`lt-vn-18` and {glue:text}`lt-nonvn-18` at τ = 18 for VN and non-VN).
# At T = 100 the ESN scores {glue:text}`acc-esn-18` and {glue:text}`acc-esn-21`,
# against {glue:text}`acc-vn-18` / {glue:text}`acc-vn-21` for VN and
# {glue:text}`acc-nonvn-18` / {glue:text}`acc-nonvn-21` for non-VN. The NG-RC scores,
# linear + quadratic {glue:text}`acc-nvar-18` / {glue:text}`acc-nvar-21`, linear +
# cubic {glue:text}`acc-nvar3-18` / {glue:text}`acc-nvar3-21`.
#
# **Verdict:** {glue:text}`verdict` (with this profile's budget). The paper compares its
# two readouts with each other and not with a software reservoir; its claim is that a
# *physical* network can predict autonomously at all, which this book reproduces. What
# a physical network offers over an ESN is not accuracy in simulation but computing in
# the material itself; in simulation its dynamics cost a Kirchhoff solve per step (the
# last column: seconds per run).
