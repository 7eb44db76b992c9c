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
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.book import LABEL, chapter_setup
from nwnbook.metrics import JS_MAX, delay_embed, normalised_psd, nrmse
from nwnbook.protocol import (
    CASES,
    PAPER_LONG_HORIZON,
    PAPER_TABLE1,
    load_evaluation,
    load_run,
    median_run,
    reproduce,
    table_markdown,
    table_rows,
)

PROFILE, RESULTS = chapter_setup()

# %%
reproduce(PROFILE.name, results=RESULTS, progress=False)  # reads the results when they exist
evaluations = {
    (m, t): load_evaluation(m, t, PROFILE.name, "best", results=RESULTS) for m, t in CASES
}


# %% [markdown]
# ## Phase space (paper Figs. 5–6)
#
# Delay coordinates $(y_n, y_{n-\tau})$ with the series' own delay as the lag (the
# paper does not state its embedding). Each panel overlays the true 500-step window and
# the prediction of the realisation with the median NRMSE at T = 500.


# %% tags=["hide-input"]
for method in ("vn", "nonvn"):
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.2), constrained_layout=True)
    for ax, tau in zip(axes, (18, 21), strict=True):
        rec, run = median_run(evaluations[(method, tau)], "nrmse_500", RESULTS)
        true, pred = delay_embed(run["y_true"], lag=tau), delay_embed(run["y_pred"], lag=tau)
        ax.plot(*true.T, color="0.6", lw=0.8, label="true")
        ax.plot(*pred.T, color="tab:red", lw=0.8, label="predicted")
        ax.set(
            title=f"{LABEL[method]}, τ = {tau} (realisation {rec['config']['network_seed']}, "
            f"NRMSE {rec['metrics']['nrmse_500']:.3f})",
            xlabel="$y_n$",
            ylabel=f"$y_{{n-{tau}}}$",
            aspect="equal",
        )
        ax.title.set_fontsize(9)
    axes[0].legend(fontsize=8, loc="lower right")
    glue(f"fig-phase-{method}", fig, display=False)
    plt.close(fig)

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
fig, axes = plt.subplots(2, 2, figsize=(9.5, 6), sharex=True, constrained_layout=True)
for ax, (method, tau) in zip(axes.T.ravel(), CASES, strict=True):
    ev = evaluations[(method, tau)]
    for k, rec in enumerate(ev["records"]):
        run = load_run(ev, rec, RESULTS)
        f, p = normalised_psd(run["y_pred"])
        ax.semilogy(
            f,
            p,
            color="tab:red",
            lw=0.8,
            alpha=0.6,
            label="predicted (each realisation)" if k == 0 else None,
        )
    f, p = normalised_psd(run["y_true"])
    ax.semilogy(f, p, color="k", lw=1.4, label="true")
    ax.set(title=f"{LABEL[method]}, τ = {tau}", ylabel="normalised PSD")
    ax.set_ylim(1e-7, 1)
axes[1, 0].set_xlabel("frequency (cycles per step)")
axes[1, 1].set_xlabel("frequency (cycles per step)")
axes[0, 0].legend(fontsize=8)
glue("fig-psd", fig, display=False)
plt.close(fig)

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
for (m, t), row in zip(CASES, rows, strict=True):
    glue(f"js-{m}-{t}", f"{row['js_500_mean']:.3f} ± {row['js_500_sd']:.3f}", display=False)
    glue(
        f"paper-js-{m}-{t}",
        "{:.3f} ± {:.3f}".format(*PAPER_LONG_HORIZON[(m, t)]["js_500"]),
        display=False,
    )
glue("js-max", f"{JS_MAX:.3f}", display=False)
calibration = [row["js_500_calibration_mean"] for row in rows]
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
# `nwnbook.mackey_glass.lyapunov_exponent`.

# %% tags=["hide-input"]
horizons = np.arange(10, 501)
fig, axes = plt.subplots(2, 2, figsize=(9.5, 6), sharex=True, sharey=True, constrained_layout=True)
for ax, (method, tau) in zip(axes.T.ravel(), CASES, strict=True):
    ev = evaluations[(method, tau)]
    for rec in ev["records"]:
        run = load_run(ev, rec, RESULTS)
        stop = rec["metrics"]["diverged_at"] or 500
        ts = horizons[horizons <= stop]
        err = [nrmse(run["y_true"][:T], run["y_pred"][:T]) for T in ts]
        ax.plot(ts, err, color="tab:red", lw=0.9, alpha=0.7)
        if stop < 500:
            ax.plot(ts[-1:], err[-1:], "x", color="k", ms=6)
    paper = {
        100: PAPER_TABLE1[(method, tau)]["nrmse_100"],
        500: PAPER_LONG_HORIZON[(method, tau)]["nrmse_500"],
    }
    ax.errorbar(
        list(paper),
        [v[0] for v in paper.values()],
        [v[1] for v in paper.values()],
        fmt="s",
        color="k",
        capsize=3,
        label="paper",
    )
    floor = 1 - ev["records"][0]["metrics"]["floor_mean_accuracy_500"]
    ax.axhline(floor, color="0.5", ls=":", lw=1, label="predict the training mean (T = 500)")
    lyap = ev["records"][0]["metrics"]["lyapunov_exponent"]
    top = ax.secondary_xaxis("top", functions=(lambda t, k=lyap: t * k, lambda x, k=lyap: x / k))
    top.set_xlabel("Lyapunov times", fontsize=8)
    ax.set(title=f"{LABEL[method]}, τ = {tau}", ylim=(0, 0.6))
    ax.title.set_fontsize(10)
axes[1, 0].set_xlabel("horizon T (steps)")
axes[1, 1].set_xlabel("horizon T (steps)")
axes[0, 0].set_ylabel("NRMSE over the first T steps")
axes[1, 0].set_ylabel("NRMSE over the first T steps")
axes[0, 0].legend(fontsize=8, loc="upper left")
glue("fig-horizon", fig, display=False)
plt.close(fig)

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
