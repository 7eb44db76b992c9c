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
# # Long horizon: attractor and spectrum
#
# A chaotic prediction loses the true trajectory after a few Lyapunov times whatever the
# model (T = 100 steps is about one Lyapunov time here, reproduction notes). Over
# T = 500 autonomous steps the question is whether the prediction still *behaves* like
# the Mackey–Glass system: the same attractor in delay coordinates and the same power
# spectrum. The paper answers with phase-space plots (Figs. 5–6), normalised power
# spectral densities (Figs. 7–8) and the Jensen–Shannon distance between the spectra
# {cite}`lin1991divergence`. The runs are the evaluation runs of the previous chapter,
# whose closed loop ran for 500 steps.

# %% tags=["remove-cell"]
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.pipeline.protocol import load_evaluation, reproduce
from nwnbook.pipeline.tables import format_pm, table_markdown, table_rows
from nwnbook.report import figures
from nwnbook.report.style import chapter_setup, glue_budget, glue_figure
from nwnbook.task.metrics import JS_MAX
from nwnbook.task.paper import CASES, PAPER_LONG_HORIZON, Case

PROFILE, LAYOUT = chapter_setup()
glue_budget(PROFILE)

# %% [markdown]
# ```{note}
# The numbers on this page come from {glue:text}`profile-budget`.
# ```

# %%
reproduce(PROFILE.name, results=LAYOUT.root, progress=False)  # reads the results when they exist
evaluations = {c: load_evaluation(c, PROFILE.name, "best", results=LAYOUT.root) for c in CASES}


# %% [markdown]
# ## Phase space (paper Figs. 5–6)
#
# Delay coordinates $(y_n, y_{n-\tau})$ with the series' own delay as the lag (the
# paper does not state its embedding). Each panel overlays the true 500-step window and
# the prediction of the realisation with the median NRMSE at T = 500.


# %% tags=["hide-input"]
for method in ("vn", "nonvn"):
    best = [evaluations[Case(method, tau)] for tau in (18, 21)]
    runs = [ev.load_run(ev.median_record("nrmse_500"), LAYOUT) for ev in best]
    glue_figure(f"fig-phase-{method}", figures.phase_portraits(runs))

# %% [markdown]
# ```{glue:figure} fig-phase-vn
# :name: fig-phase-vn
# Reconstructed attractors over T = 500 autonomous steps with the VN readout at
# τ = 18 (left) and τ = 21 (right): true (grey) and predicted (red).
# ```
#
# ```{glue:figure} fig-phase-nonvn
# :name: fig-phase-nonvn
# The same for the non-VN readout.
# ```
#
# ## Power spectra (paper Figs. 7–8)
#
# Normalised PSD (Welch, Hann window, 256-sample segments; reproduction notes) of the
# true window and of every realisation's prediction.

# %% tags=["hide-input"]
glue_figure("fig-psd", figures.spectra([evaluations[c] for c in CASES], LAYOUT))

# %% [markdown]
# ```{glue:figure} fig-psd
# :name: fig-psd
# Normalised PSDs over T = 500: the true window (black) and each evaluation
# realisation's prediction (red); VN top, non-VN bottom, τ = 18 left, τ = 21 right.
# ```
#
# ## Jensen–Shannon distance and NRMSE at T = 500
#
# The JS distance is the square root of the JS divergence between the two normalised
# PSDs (natural log, so it lies in $[0, \sqrt{\ln 2}] = [0, 0.833]$). Because its value
# depends on the PSD estimator, every run also reports a *calibration*: the distance
# between the true window and an unrelated true window of the same series 3,000 steps
# later. A prediction whose JS distance is near the calibration has a spectrum as close
# to the truth as another stretch of the truth; the paper does not give one.

# %%
rows = table_rows([evaluations[c] for c in CASES])
display(Markdown(table_markdown(rows, "long")))

# %% tags=["remove-cell"]
for c in CASES:
    ours, paper = evaluations[c].summary["js_500"], PAPER_LONG_HORIZON[c]["js_500"]
    glue(f"js-{c.method}-{c.tau}", ours.pm(3), display=False)
    glue(f"paper-js-{c.method}-{c.tau}", format_pm(*paper, 3), display=False)
glue("js-max", f"{JS_MAX:.3f}", display=False)
calibration = [evaluations[c].summary["js_calibration_500"].mean for c in CASES]
glue("cal-min", f"{min(calibration):.3f}", display=False)
glue("cal-max", f"{max(calibration):.3f}", display=False)

# %% [markdown]
# The tuned readouts' JS distances are {glue:text}`js-vn-18` (VN, τ = 18),
# {glue:text}`js-vn-21` (VN, τ = 21), {glue:text}`js-nonvn-18` (non-VN, τ = 18) and
# {glue:text}`js-nonvn-21` (non-VN, τ = 21); the paper reports
# {glue:text}`paper-js-vn-18`, {glue:text}`paper-js-vn-21`, {glue:text}`paper-js-nonvn-18`
# and {glue:text}`paper-js-nonvn-21`. The calibration distances between two true windows
# range from {glue:text}`cal-min` to {glue:text}`cal-max` over the four cases (each case
# predicts a different window, because its training length differs), and a diverged
# run scores the maximum {glue:text}`js-max`. A spectrum-level comparison is therefore
# only informative next to the calibration: two stretches of the same chaotic series
# already differ by that much under this estimator.

# %% [markdown]
# ## Error against the horizon
#
# The paper reports two horizons, T = 100 and T = 500, and names longer horizons as an
# open question. The saved trajectories give the whole curve: the NRMSE over the first
# $T$ autonomous steps for every $T$, one line per evaluation realisation (a diverged
# run's line ends where it was stopped), with the paper's two points. The top axis
# counts Lyapunov times, $T \lambda_\max$, with the exponent computed by
# `nwnbook.task.mackey_glass.lyapunov_exponent`.

# %% tags=["hide-input"]
glue_figure("fig-horizon", figures.error_against_horizon([evaluations[c] for c in CASES], LAYOUT))

# %% [markdown]
# ```{glue:figure} fig-horizon
# :name: fig-horizon
# NRMSE over the first T autonomous steps for each evaluation realisation (red; a cross
# marks a run stopped for divergence), with the paper's T = 100 and T = 500 values
# (black) and the NRMSE of predicting the training mean over 500 steps (dotted). VN
# top, non-VN bottom; τ = 18 left, τ = 21 right.
# ```
#
# {numref}`fig-horizon` shows how the error grows with the horizon and where it
# levels off; the dotted line is the NRMSE over 500 steps of a prediction that only
# repeats the training mean. Where a curve has reached that level, the pointwise error
# no longer distinguishes a good model from none, and the attractor and the spectrum
# above are the meaningful comparison.
