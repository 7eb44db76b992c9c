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
# # Simulating large networks
#
# Real nanowire devices hold far more than the paper's 500 wires, and the paper asks
# whether a larger network would close the gap between the non-VN and VN readouts
# ({doc}`07_open_questions`). Both need a simulator whose cost per step grows with the
# network no faster than it must. This chapter measures how far that holds, from
# 500 to 100,000 nodes.
#
# Every simulated step costs one pass over the junctions (their voltages, the state
# update of {eq}`eq-junction-state`, the conductances that changed) and one Kirchhoff solve
# {eq}`eq-kirchhoff` by preconditioned conjugate gradients (PCG), warm-started from the
# previous step. Each PCG iteration is one more pass over the junctions (a product
# with $L_{ff}$) plus the preconditioner. So the cost of a step is about
# (1 + iterations) passes over the junctions, and it grows linearly with the network
# only if the iteration count stays flat.
#
# - Up to 750 free nodes the preconditioner is the float32 Cholesky factor of a recent
#   $L_{ff}$, refreshed when its iterations cost more than a new one: about 3.5
#   iterations a step at the paper's size.
# - Above that a dense factor costs $O(n^2)$ per application, and the default is the
#   Jacobi diagonal, whose iteration count grows with the network.
# - `SolverOptions(preconditioner="amg")` is a classical algebraic multigrid V-cycle
#   (`nwnbook.model.multigrid`): pyamg's Ruge–Stüben hierarchy run as compiled code,
#   with its finest level on the current conductances.
#
# The numbers below come from a benchmark record under `benchmarks/`, not from this
# build: the 100,000-node lines take about half an hour. The command that made it is
# printed under the table, and rerunning it rewrites the record.

# %% tags=["remove-cell"]
import json
from pathlib import Path

from IPython.display import Markdown, display
from myst_nb import glue

from nwnbook.pipeline.bench import scaling_rows
from nwnbook.report import figures
from nwnbook.report.style import chapter_setup, glue_figure
from nwnbook.report.tables import markdown_table

chapter_setup()
RECORD = Path("../benchmarks/results-2026-12-17-sizes-amg.json")
TARGET_NODES, TARGET_RATE = 100_000, 20.0  # issue 13's target: steps/s at 100,000 nodes
bench = json.loads(RECORD.read_text())
rows = scaling_rows(bench["sizes"])
prov = bench["provenance"]

# %% tags=["hide-input"]
table = [
    [
        f"{r['nodes']:,}",
        f"{r['edges']:,}",
        r["solver"],
        f"{r['steps_per_s']:,.1f}",
        f"{r['iterations']:.1f}",
        f"{r['ms_per_step']:,.1f}",
        f"{r['ns_per_junction_step']:.0f}",
        f"{r['ms_per_iteration']:.2f}",
        f"{r['kcl']:.1e}",
        f"{r['peak_mb']:,.0f}",
    ]
    for r in rows
]
header = ["nodes", "junctions", "solver", "steps/s", "PCG iterations/step", "ms/step"]
header += ["ns per junction and step", "ms per iteration", "KCL residual / input", "peak MB"]
display(Markdown(markdown_table(header, table)))
display(
    Markdown(
        f"Record `{RECORD.name}`: `{prov['command']}` at commit `{prov['git_commit'][:10]}`, "
        "one core per process, the `10% on` operating point (drive amplitude found by "
        "bisection with the first solver of each size and reused for the others)."
    )
)

# %% tags=["hide-input"]
glue_figure(
    "fig-speed-size", figures.speed_against_size(bench["sizes"], (TARGET_NODES, TARGET_RATE))
)

# %% [markdown]
# ```{glue:figure} fig-speed-size
# :name: fig-speed-size
# Simulated steps per second on one core (left) and PCG iterations per step (right)
# against the network size, at 10 % of the junctions on. Black squares: the published
# simulators' dense solve where it runs; dotted: a cost proportional to the junction
# count, through the first Jacobi line; star: the target of 20 steps/s at 100,000 nodes.
# ```

# %% tags=["remove-cell"]
by = {(r["nodes"], r["solver"]): r for r in rows}
jac = sorted((r for r in rows if r["solver"] == "jacobi"), key=lambda r: r["nodes"])
amg = sorted((r for r in rows if r["solver"] == "amg"), key=lambda r: r["nodes"])
first, last = jac[0], jac[-1]
growth = last["ns_per_junction_step"] / first["ns_per_junction_step"]
best_large = max(
    (r for r in rows if r["nodes"] == TARGET_NODES), key=lambda r: r["steps_per_s"], default=None
)
pairs = [(j, by[(j["nodes"], "amg")]) for j in jac if (j["nodes"], "amg") in by]
vcycle = [a["ms_per_iteration"] / j["ms_per_iteration"] for j, a in pairs]
fewer = [j["iterations"] / a["iterations"] for j, a in pairs]
slower = [j["steps_per_s"] / a["steps_per_s"] for j, a in pairs]
glue("jac-first-nodes", f"{first['nodes']:,}", display=False)
glue("jac-last-nodes", f"{last['nodes']:,}", display=False)
glue("jac-iter-first", f"{first['iterations']:.0f}", display=False)
glue("jac-iter-last", f"{last['iterations']:.0f}", display=False)
glue("cost-growth", f"{growth:.1f}", display=False)
glue("fewer-range", f"{min(fewer):.0f}–{max(fewer):.0f}", display=False)
glue("vcycle-range", f"{min(vcycle):.0f}–{max(vcycle):.0f}", display=False)
glue("slower-range", f"{min(slower):.1f}–{max(slower):.1f}", display=False)
glue(
    "amg-iter-range",
    f"{min(a['iterations'] for a in amg):.0f}–{max(a['iterations'] for a in amg):.0f}",
    display=False,
)
glue("large-best", f"{best_large['steps_per_s']:.2f}", display=False)
glue("large-best-solver", best_large["solver"], display=False)
glue("large-shortfall", f"{TARGET_RATE / best_large['steps_per_s']:.0f}", display=False)
glue("large-iteration-ms", f"{by[(TARGET_NODES, 'jacobi')]['ms_per_iteration']:.1f}", display=False)
glue(
    "large-budget-iterations",
    f"{1e3 / TARGET_RATE / by[(TARGET_NODES, 'jacobi')]['ms_per_iteration']:.0f}",
    display=False,
)
glue("kcl-worst", f"{max(r['kcl'] for r in rows):.1e}", display=False)
glue("peak-worst", f"{max(r['peak_mb'] for r in rows):,.0f}", display=False)
par = bench.get("parallel") or {}
glue(
    "par-line",
    f"{par['processes']} processes at {par['nodes']:,} nodes: "
    + " and ".join(f"{x:.1f}" for x in par["per_process_steps_per_s"])
    + f" steps/s, {par['aggregate_steps_per_s']:.1f} together",
    display=False,
)

# %% [markdown]
# ## What the measurements say
#
# **Jacobi.** From {glue:text}`jac-first-nodes` to {glue:text}`jac-last-nodes` nodes
# the iterations per step grow from {glue:text}`jac-iter-first` to
# {glue:text}`jac-iter-last`, and the time per junction and step grows
# {glue:text}`cost-growth`-fold with them: the cost of a step grows faster than the
# junction count, because the iterations do.
#
# **Multigrid.** The V-cycle needs {glue:text}`fewer-range` times fewer iterations than
# Jacobi ({glue:text}`amg-iter-range` a step), but one of its iterations costs as much
# as {glue:text}`vcycle-range` of Jacobi's: two Gauss–Seidel sweeps, a residual and the
# transfers on the finest level, plus the coarse levels, which are denser than the
# network itself (each node touches ~44 junctions). The Ruge–Stüben hierarchy also
# loses accuracy when junctions switch, which forces new set-ups. So it is
# {glue:text}`slower-range` times slower than Jacobi at every size measured. That is
# why `auto` does not choose it.
#
# **The target.** The fastest solver at 100,000 nodes runs
# {glue:text}`large-best` steps/s ({glue:text}`large-best-solver`), which is
# {glue:text}`large-shortfall` times short of 20 steps/s. One Jacobi iteration there
# costs {glue:text}`large-iteration-ms` ms with the junction pass shared out. So
# 50 ms a step allows about {glue:text}`large-budget-iterations` iterations, against
# hundreds needed to bring the warm start to the solver's tolerance.
#
# **Checks.** Kirchhoff's current law holds at every size, to at most
# {glue:text}`kcl-worst` of the current the inputs inject. The largest process peaked
# at {glue:text}`peak-worst` MB. Throughput with more than one process:
# {glue:text}`par-line`.
#
# ## Past the switching transient
#
# At 5,000 nodes and up the bench warms a network up for only 20–60 steps, to keep
# the bisection on the drive amplitude affordable. So its large-size lines fall in the
# first steps after the drive switches on, while many junctions switch every step,
# which a preconditioner built a few steps earlier does not know (the multigrid is
# rebuilt 5–12 times in the 23 steps of those lines). `studies/large_network_solvers.py`
# measures the candidates past that transient instead:
#
# - the network is driven for 120 steps (20,000 nodes) or 100 steps (100,000 nodes);
# - every candidate is built once, at the first recorded step, and kept;
# - each later step is solved again from the simulator's warm start with the
#   simulator's stopping rule.
#
# Candidates that are not in the package are measured there too: pyamg's own V-cycle
# with every level stale, smoothed aggregation, and an exact sparse Cholesky factor
# (CHOLMOD through `cholespy`). So is a warm start extrapolated along the drive
# (`+x`).

# %% tags=["hide-input"]
STUDY = Path("../studies/results")
study_rows = []
for n in (20_000, 100_000):
    rec = json.loads((STUDY / f"2026-12-17-large-network-solvers-{n}.json").read_text())
    for c in rec["candidates"]:
        done = [i for i in c["iterations"] if i >= 0]
        mean = sum(done) / len(done) if done else float("nan")
        per_step = mean * (c["apply_ms"] + rec["scipy_matvec_ms"])
        study_rows.append(
            [
                f"{n:,}",
                f"{rec['on_fraction']:.1%}",
                f"{sum(rec['moved_per_step']) / len(rec['moved_per_step']):.0f}",
                c["candidate"],
                f"{c['setup_s']:.2f}",
                f"{c['apply_ms']:.2f}",
                f"{mean:.0f}",
                f"{len(c['iterations']) - len(done)} of {len(c['iterations'])}",
                f"{per_step:,.0f}",
            ]
        )
study = {}
for n in (20_000, 100_000):
    rec = json.loads((STUDY / f"2026-12-17-large-network-solvers-{n}.json").read_text())
    for c in rec["candidates"]:
        done = [i for i in c["iterations"] if i >= 0]
        study[n, c["candidate"]] = {
            "its": done,
            "mean": sum(done) / max(len(done), 1),
            "iteration_ms": c["apply_ms"] + rec["scipy_matvec_ms"],
            "setup_s": c["setup_s"],
            "apply_ms": c["apply_ms"],
        }
for n in (20_000, 100_000):
    for name in ("amg", "jacobi", "sa"):
        c = study[n, name]
        glue(f"st-{name}-{n}-ms", f"{c['mean'] * c['iteration_ms']:,.0f}", display=False)
    glue(
        f"st-ratio-{n}",
        f"{study[n, 'amg']['iteration_ms'] / study[n, 'jacobi']['iteration_ms']:.0f}",
        display=False,
    )
    glue(f"st-sa-{n}", f"{study[n, 'sa']['mean']:.0f}", display=False)
glue("st-amg-20000", f"{study[20_000, 'amg']['mean']:.0f}", display=False)
big = study[100_000, "amg"]["its"]
glue("st-amg-100000", f"{min(big)}–{max(big)}", display=False)
glue("st-chol-setup", f"{study[100_000, 'chol']['setup_s']:.0f}", display=False)
glue("st-chol-apply", f"{study[100_000, 'chol']['apply_ms']:.0f}", display=False)
saving = [
    1 - study[n, k + "+x"]["mean"] / study[n, k]["mean"]
    for n in (20_000, 100_000)
    for k in ("jacobi", "amg")
]
glue("st-extrapolation", f"{min(saving):.1%}–{max(saving):.1%}", display=False)
header = ["nodes", "on", "junctions moved a step", "candidate", "set-up (s)"]
header += ["ms per application", "iterations a step", "not converged in 1,000"]
header += ["≈ ms a step (iterations × (application + mat-vec))"]
display(Markdown(markdown_table(header, study_rows)))

# %% [markdown]
# Past the transient, the package's multigrid (`amg`) holds about
# {glue:text}`st-amg-20000` iterations a step at 20,000 nodes on a hierarchy 20 steps
# old, and {glue:text}`st-amg-100000` at 100,000. One of its iterations costs as much
# as {glue:text}`st-ratio-20000` Jacobi iterations at 20,000 nodes and
# {glue:text}`st-ratio-100000` at 100,000.
#
# The last column of the table estimates a step as iterations × (one application +
# one mat-vec), leaving out the junction pass and the loop's own work. By that
# estimate a multigrid step takes {glue:text}`st-amg-20000-ms` ms against Jacobi's
# {glue:text}`st-jacobi-20000-ms` at 20,000 nodes, and {glue:text}`st-amg-100000-ms`
# against {glue:text}`st-jacobi-100000-ms` at 100,000.
#
# - **pyamg's cycle with every level stale (`rs-stale`) and the exact sparse factor
#   (`chol`)** need more iterations as they age, even at 20,000 nodes where few
#   junctions switch a step. At 100,000 nodes the junctions that switch after the
#   set-up leave them hundreds of iterations from convergence, or unconverged after
#   1,000. The factor also takes {glue:text}`st-chol-setup` s to build there and
#   {glue:text}`st-chol-apply` ms a solve.
# - **Smoothed aggregation (`sa`)** has the cheapest cycle: an estimated
#   {glue:text}`st-sa-20000-ms` ms a step at 20,000 nodes, and
#   {glue:text}`st-sa-100000-ms` at 100,000 with {glue:text}`st-sa-100000` iterations.
# - **The extrapolated warm start** saves {glue:text}`st-extrapolation` of the
#   iterations.
#
# By these estimates a multigrid can pay at 20,000 nodes once the network has settled,
# but not at 100,000. In the bench's end-to-end lines, during the transient, the
# package's multigrid is slower than Jacobi at every size. The default therefore stays
# Jacobi. Two things are open: an end-to-end comparison past the transient, and
# smoothed aggregation inside the package's compiled cycle.
#
# The remaining lever is a looser solver tolerance (`SolverOptions.vtol`). The
# Kirchhoff residuals of the bench are more than three orders of magnitude below the
# 1e-9 bound, but how the trajectories depend on the tolerance has not been studied
# here. The defaults stay.
