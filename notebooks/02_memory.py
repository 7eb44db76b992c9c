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
# # Short-term memory
#
# A reservoir needs fading memory: its state must depend on the recent input and forget
# the distant past. In the nanowire network the memory lives in the junction states
# $\lambda$ of Eq. 1, which grow above $V_\mathrm{set}$ and decay below
# $V_\mathrm{reset}$. The paper's Fig. 2 drives a network with the Mackey–Glass series
# ($\tau = 18$) for 1000 s, drops the input below $V_\mathrm{reset}$ and reports that the
# network conductance decays over about 0.4 s. This chapter repeats that experiment.

# %% tags=["remove-cell"]
import numpy as np
from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook import choose_electrodes, paper_network
from nwnbook.model import JunctionParams
from nwnbook.report import figures
from nwnbook.report.style import chapter_setup, glue_figure
from nwnbook.report.tables import markdown_table
from nwnbook.task.memory import (
    VARIANTS,
    Relaxation,
    all_on_conductance,
    conductance_decay_bound,
    decay_after_drive,
    mackey_glass_drive,
    state_decay_times,
)
from nwnbook.task.metrics import decay_time

PROFILE, _ = chapter_setup()

# %% [markdown]
# The drive is the mean-centred series on all input electrodes at once (`uniform`,
# $\alpha = 1$ V), one value per $\Delta t = 0.05$ s, followed by 10 s at 0 V. With equal
# input voltages the network conductance is the input current over the input voltage;
# `nwnbook` records it as the two-terminal conductance between the tied inputs and the
# ground, which stays defined at 0 V. The network has the profile's size
# ({glue:text}`mem-nodes` nodes).

# %% [markdown]
# After the drop the network is simulated for 10 s at 0 V with a finer step,
# $\Delta t / 10 = 5$ ms, from the junction states at the drop, once with the published
# decay branch and once with the option `JunctionParams(decay_stops_at_zero=True)`
# (the published branch, the last case of {eq}`eq-junction-state`, lets $\lambda$
# chatter around zero;
# the option stops it there; see the reproduction notes). Both steps are
# `nwnbook.task.memory.decay_after_drive`.

# %%
dt = 0.05  # s per input value
net = paper_network(seed=0, n_nodes=PROFILE.n_nodes)
inputs, ground = choose_electrodes(net.n_nodes, PROFILE.n_inputs, seed=0)
drive = mackey_glass_drive(20_000, len(inputs), seed=0)  # 1000 s of drive (V)
# The two decay branches, and two readings of the paper discussed below, all from the
# same states at the drop.
relaxations = {
    **VARIANTS,
    "b = 2.5": Relaxation(JunctionParams(boost=2.5)),
    "b = 10, drop to 3.5 mV": Relaxation(off_level=3.5e-3),
}
run = decay_after_drive(net, inputs, ground, drive, dt, shown=300, off_s=10.0, variants=relaxations)

# %% tags=["hide-input"]
glue("mem-nodes", net.n_nodes, display=False)
fig = figures.conductance_decay(
    run.drive[:, 0],
    run.before,
    dt,
    run.after["published decay"],
    run.after["stop at zero"],
    run.fine_dt,
)
glue_figure("fig-decay", fig)

# %% [markdown]
# ```{glue:figure} fig-decay
# :name: fig-decay
# Input voltage (blue) and network conductance (orange) for the final 15 s of 1000 s of
# Mackey–Glass drive and the following 10 s at 0 V. Inset: the first 0.5 s after the
# drop on a log scale, with the stop-at-zero option (red, dashed); the dotted line marks
# the paper's 0.4 s.
# ```
#
# ## Decay time
#
# The decay time is measured from the drop: the time until the conductance has covered
# 50 %, 90 % and 99 % of its fall from its value in the last driven step to the settled
# value 10 s later (`nwnbook.task.metrics.decay_time`, resolution 5 ms).

# %%
rows = []
for name in VARIANTS:
    after = run.after[name]
    times = run.decay_times(name, (0.5, 0.9, 0.99))
    rows.append((name, run.before[-1], after[-1], *times))
    print(
        f"{name:16s} G before {run.before[-1]:.3e} S, settled {after[-1]:.3e} S; "
        f"50/90/99 % of the fall after {times[0]:.3f} / {times[1]:.3f} / {times[2]:.3f} s"
    )

# %% tags=["remove-cell"]
glue("decay-90", f"{rows[0][4]:.3f}", display=False)
glue("decay-99", f"{rows[0][5]:.3f}", display=False)
glue("decay-ratio", f"{rows[0][1] / rows[0][2]:.0f}", display=False)

# %% [markdown]
# In this model the conductance has covered 90 % of its fall
# {glue:text}`decay-90` s after the drop and 99 % after {glue:text}`decay-99` s, a fall
# by a factor of {glue:text}`decay-ratio`: faster than the paper's ≈ 0.4 s
# ({numref}`fig-decay`). The fall is a cliff rather than an exponential: the junctions
# that were on sit near $\lambda_\max$ and stay conducting until their state has decayed
# past $\lambda_\mathrm{crit}$, then their tunnelling gap opens within a few steps.
# Stopping the decay at zero changes the settled value, not the speed.
#
# ## Why no network of this model decays in 0.4 s
#
# With every electrode at 0 V, Kirchhoff's laws leave every node at 0 V, so every
# junction voltage is 0 and the last case of {eq}`eq-junction-state` takes the same
# amount, $\eta b V_\mathrm{reset}$ per second, off every state, whatever the network,
# the electrodes or the drive before the drop. With the group's constants ($\eta = 1$,
# $b = 10$, $V_\mathrm{reset} = 5$ mV) that is 0.05 V s per second: a junction at the
# cap $\lambda_\max = 0.015$ V s is off ($\lambda < \lambda_\mathrm{crit} = 0.01$ V s)
# after {glue:text}`bound-off` s and back at zero after {glue:text}`bound-zero` s
# (`nwnbook.task.memory.state_decay_times`). Every junction conductance is then at most
# $g(\lambda_\max - \eta b V_\mathrm{reset}\, t)$, and by Rayleigh's monotonicity the
# network's conductance is at most that of the same network with every junction at that
# value (`conductance_decay_bound`; a test checks simulated decays against it). The
# bound is a property of the constants, not of the network: no wire drop or electrode
# layout of this model can hold its conductance for 0.4 s after a drop to 0 V.
#
# Two readings of the paper give ≈ 0.4 s, and the figure below runs both from the same
# states at the drop:
#
# - **A slower decay constant.** At 0 V the states fall linearly at a rate
#   proportional to $b$, so the whole fall stretches by $10/b$: $b = 2.5$ puts the last
#   junction off ($t_\mathrm{off}$) at 0.4 s. The group's other published code uses
#   $b$ = 1, 2 and 10.
# - **A drop to a level below $V_\mathrm{reset}$ rather than to 0 V.** The paper
#   drops the input "below $V_\mathrm{reset}$". With every input at 3.5 mV and the
#   ground at 0 V, the junction voltages are the differences between neighbouring
#   nodes, most of them far below 3.5 mV.

# %% tags=["hide-input"]
times = state_decay_times()
glue("bound-off", f"{times['off']:.2f}", display=False)
glue("bound-zero", f"{times['zero']:.2f}", display=False)
curves = {"published: b = 10, drop to 0 V": run.after["published decay"]}
curves |= {name: run.after[name] for name in ("b = 2.5", "b = 10, drop to 3.5 mV")}
t = np.arange(run.after["published decay"].size) * run.fine_dt
bound = conductance_decay_bound(t, all_on_conductance(net, inputs, ground), dt=run.fine_dt)
fig = figures.decay_readings(run.before[-1], curves, run.fine_dt, bound)
glue_figure("fig-decay-readings", fig)
rows, found = [], {}
for label, g in curves.items():
    full = np.concatenate([run.before[-1:], g])
    found[label] = [decay_time(full, run.fine_dt, 0, f) for f in (0.5, 0.9, 0.99)]
    rows.append([label, *(f"{v:.3f}" for v in found[label])])
display(Markdown(markdown_table(["reading", "50 % (s)", "90 % (s)", "99 % (s)"], rows)))
glue("slow-90", f"{found['b = 2.5'][1]:.2f}", display=False)
# The fall at 0 V stretches by 10 / b, so b = 10 t_90 / 0.4 s puts 90 % of it at 0.4 s.
published_90 = found["published: b = 10, drop to 0 V"][1]
glue("b-match", f"{JunctionParams().boost * published_90 / 0.4:.1f}", display=False)
glue("low-90", f"{found['b = 10, drop to 3.5 mV'][1]:.2f}", display=False)
glue("low-99", f"{found['b = 10, drop to 3.5 mV'][2]:.2f}", display=False)

# %% [markdown]
# ```{glue:figure} fig-decay-readings
# :name: fig-decay-readings
# The fraction of the conductance fall still to come after the drop, from the same
# states, for the published constants, a decay constant $b = 2.5$, and a drop to 3.5 mV
# instead of 0 V. Dashed: the most any network can keep with the published constants.
# The dotted line is the paper's ≈ 0.4 s.
# ```
#
# The decay constant moves the whole fall in proportion to $1/b$: with $b = 2.5$ 90 % of
# it is covered after {glue:text}`slow-90` s, and $b$ = {glue:text}`b-match` would put
# the 90 % point at the paper's 0.4 s. The lower drop level
# leaves the bulk of the fall where it was (90 % after {glue:text}`low-90` s) and
# stretches only its tail (99 % after {glue:text}`low-99` s): the inputs all sit at the
# same voltage, so most junctions between them see almost none of it. **Verdict:** the
# gap to the paper's 0.4 s is the group's published constants at work, not the
# network; it closes with a decay constant of about 2.5–3 and not with the drop level. The
# book keeps the published $b = 10$, the constant every other result here was computed
# with, and shows this reading beside it (reproduction notes).
