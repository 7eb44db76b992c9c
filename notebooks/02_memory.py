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
from myst_nb import glue

from nwnbook import choose_electrodes, paper_network
from nwnbook.report import figures
from nwnbook.report.style import chapter_setup, glue_figure
from nwnbook.task.memory import decay_after_drive, mackey_glass_drive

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
run = decay_after_drive(net, inputs, ground, drive, dt, shown=300, off_s=10.0, fine_factor=10)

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
for name, after in run.after.items():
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
# past $\lambda_\mathrm{crit}$, then their tunnelling gap opens within a few steps. With the group's
# constants ($\eta = 1$, $b = 10$, $V_\mathrm{reset} = 5$ mV) a junction at 0 V loses, by
# the last case of {eq}`eq-junction-state`, $\eta b V_\mathrm{reset} = 0.05$ V s per
# second of state, so a junction just on
# ($\lambda \approx \lambda_\mathrm{crit} = 0.01$ V s) needs 0.2 s to reach
# $\lambda = 0$, but its tunnelling conductance falls by orders of magnitude within the
# first fraction of that. The paper's 0.4 s may count the whole return of $\lambda$,
# use a larger $\lambda$ before the drop, or other constants; we do not tune the
# constants to match it (reproduction notes). Stopping the decay at zero changes the
# settled value, not the speed.
