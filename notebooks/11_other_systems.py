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

from nwnbook.pipeline.beyond import other_systems, study_systems
from nwnbook.report import figures
from nwnbook.report.style import LABEL, chapter_setup, glue_budget, glue_figure
from nwnbook.report.tables import markdown_table

PROFILE, LAYOUT = chapter_setup()
glue_budget(PROFILE, tuned=False)

# %% [markdown]
# ```{note}
# The numbers on this page come from {glue:text}`profile-budget`. Every method runs
# with the defaults of the nearest paper delay (τ = 21 for τ = 30, τ = 18 for τ = 17
# and the flows), not re-tuned per system: a first look, not the systems' best.
# `nwnbook reproduce --series <name>` tunes every method on one series with the
# profile's Optuna budget.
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
# period and ridge penalty were chosen for those series. A verdict on the approach needs the tuned
# comparison (`nwnbook reproduce --series`), at the paper profile's budget.
