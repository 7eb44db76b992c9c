"""Speed benchmark of the simulator against the published simulators' dense MNA solve.

Measured, never asserted: ``nwnbook bench`` (or ``benchmarks/bench_simulator.py``) prints
steps/s of :class:`nwnbook.model.simulate.Simulator` and of a plain reference loop (the full
``(N + K)`` MNA system with ``numpy.linalg.solve`` every step, conductance and state
updates in NumPy, as in the group's code) in the same process with one BLAS thread,
their ratio, the largest relative difference of one-step node voltages computed
from identical junction states (up to :data:`DENSE_LIMIT` nodes) and, at every size,
the largest Kirchhoff residual of a free node relative to the current the inputs
inject. Each scaling size runs in a process of its own, which reports its peak memory.

Operating points are set by the drive. The steady ones use the weighted input scheme's
biases ``+-U(2.5 a, 5 a)`` (V) on 25 inputs with one ground, plus ``a * w_j * u(t)`` for
a test signal ``u``, at ``dt`` = 0.05 s: ``off`` keeps every electrode within
``+-V_set / 2`` so that no junction can switch on, and ``10%``/``50%`` pick ``a`` by
bisection so that the fraction of junctions with ``|lambda| >= lambda_crit`` after a
warm-up is near the target. ``VN sub-steps`` is the point the protocol spends its time
on: the VN tau = 18 defaults (:data:`nwnbook.task.paper.DEFAULTS`) driven by the
Mackey-Glass series through the weighted input map, each input value held for 20 steps
of ``T / 20`` (2.5 ms), after 200 input values of warm-up.
"""

from __future__ import annotations

import itertools
import multiprocessing as mp
import os
import sys
import time
from dataclasses import dataclass, replace

import numpy as np

from ..errors import check_int
from ..model import (
    JunctionParams,
    NanowireNetwork,
    Record,
    Simulator,
    SolverOptions,
    choose_electrodes,
    conductance,
    paper_network,
    update_state,
)
from ..model.laplacian import kcl_residual
from ..model.mna import solve_mna_dense

__all__ = [
    "OperatingPoint",
    "bench_drive",
    "format_table",
    "reference_steps",
    "run_benchmark",
    "scaling_rows",
]

N_INPUTS = 25
DENSE_LIMIT = 5000
"""Largest network whose one-step voltages are compared with the dense MNA solve (its
matrix needs 8 N^2 bytes); above it only Kirchhoff's residual is checked."""


@dataclass(frozen=True)
class OperatingPoint:
    """A named drive regime.

    Attributes
    ----------
    name : str
    on_fraction : float or None
        Steady drive: target fraction of junctions ON (None = all off).
    vn_substeps : bool
        Instead, the protocol's VN sub-steps under the Mackey-Glass drive.
    """

    name: str
    on_fraction: float | None = None
    vn_substeps: bool = False


OPERATING_POINTS = (
    OperatingPoint("off"),
    OperatingPoint("10% on", 0.10),
    OperatingPoint("50% on", 0.50),
    OperatingPoint("VN sub-steps", vn_substeps=True),
)
VN_WARMUP_INPUTS = 200
"""Input values of warm-up before the VN sub-step point is timed."""


def mackey_glass_drive(method: str, n_values: int) -> tuple[np.ndarray, float, int]:
    """The protocol's drive of ``method`` at its tau = 18 defaults
    (:data:`nwnbook.task.paper.DEFAULTS`): the Mackey-Glass series, normalised as in the
    protocol, through the weighted input map.

    Returns
    -------
    volts : numpy.ndarray, shape (n_values, 25)
        Electrode voltages (V), one row per input value.
    dt : float
        Simulated step (s).
    substeps : int
        Simulated steps each input value is held for (20 for VN, 1 for non-VN).
    """
    from ..task import Case
    from ..task.inputs import InputScheme, Normaliser, make_input_map
    from ..task.paper import DEFAULTS

    cfg = replace(DEFAULTS[Case(method, 18)], n_inputs=N_INPUTS)
    y = cfg.series.generate(n_values)
    u = Normaliser.fit(y, cfg.normalisation).forward(y)
    scheme = InputScheme(cfg.scheme, cfg.alpha, cfg.normalisation)
    volts = make_input_map(scheme, N_INPUTS, cfg.weight_seed).voltages(u)
    return volts, cfg.sim_dt, cfg.substeps


def vn_substep_drive(n_steps: int) -> tuple[np.ndarray, float, int]:
    """The VN sub-step point's drive: ``(drive (warm-up + n_steps, 25) V, dt s, warm-up steps)``.

    :func:`mackey_glass_drive` for VN, each input value repeated for its 20 sub-steps of
    ``T / 20``.
    """
    from ..task import Case
    from ..task.paper import DEFAULTS

    sub = DEFAULTS[Case("vn", 18)].substeps
    warmup = VN_WARMUP_INPUTS * sub
    volts, dt, _ = mackey_glass_drive("vn", -(-(warmup + n_steps) // sub))
    return np.repeat(volts, sub, axis=0)[: warmup + n_steps], dt, warmup


def bench_drive(n_steps: int, amplitude: float, seed: int, dt: float) -> np.ndarray:
    """Drive (n_steps, 25) of the weighted scheme with amplitude ``amplitude`` (V).

    Electrode j: ``bias_j + amplitude * w_j * u(t)``, ``w_j ~ U(-1, 1)``,
    ``bias_j = +-U(2.5, 5) * amplitude``, ``u`` a two-tone test signal in [-0.5, 0.5].
    """
    rng = np.random.default_rng(seed)
    w = rng.uniform(-1.0, 1.0, N_INPUTS)
    bias = rng.choice([-1.0, 1.0], N_INPUTS) * rng.uniform(2.5, 5.0, N_INPUTS)
    t = dt * np.arange(n_steps)
    u = 0.3 * np.sin(2 * np.pi * 0.06 * t) + 0.2 * np.sin(2 * np.pi * 0.26 * t)
    return amplitude * (bias[None, :] + w[None, :] * u[:, None])


def _on_fraction(sim: Simulator) -> float:
    return float(np.mean(np.abs(sim.lam) >= sim.params.lambda_crit))


def _simulator(net: NanowireNetwork, seed: int, dt: float, solver: SolverOptions) -> Simulator:
    inputs, ground = choose_electrodes(net.n_nodes, N_INPUTS, seed)
    return Simulator(net, inputs, ground, dt, solver=solver)


def _amplitude_for(net, point, seed, dt, solver, warmup) -> float:
    """Drive amplitude (V) reaching the operating point (bisection in log amplitude)."""
    if point.on_fraction is None:
        return JunctionParams().v_set / 2 / 5.0  # |bias| <= 5 a = V_set / 2: nothing switches
    lo, hi = 1e-3, 1.0
    for _ in range(10):
        mid = float(np.sqrt(lo * hi))
        sim = _simulator(net, seed, dt, solver)
        sim.run(bench_drive(warmup, mid, seed, dt), record=Record(nodes=None))
        if _on_fraction(sim) < point.on_fraction:
            lo = mid
        else:
            hi = mid
    return float(np.sqrt(lo * hi))


def reference_steps(
    net: NanowireNetwork,
    inputs,
    ground,
    lam: np.ndarray,
    drive: np.ndarray,
    dt: float,
    params: JunctionParams | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The reference loop: NumPy conductance, dense MNA solve, NumPy state update.

    Returns the node voltages (S, N) and the final states (E,).
    """
    p = params or JunctionParams()
    electrodes = np.concatenate([inputs, ground])
    lam = lam.copy()
    out = np.empty((drive.shape[0], net.n_nodes))
    zeros = np.zeros(len(ground))
    for s in range(drive.shape[0]):
        g = conductance(lam, p)
        v = solve_mna_dense(
            g, net.edges, net.n_nodes, electrodes, np.concatenate([drive[s], zeros])
        )
        out[s] = v
        lam = update_state(lam, v[net.edges[:, 0]] - v[net.edges[:, 1]], dt, p)
    return out, lam


def _time_point(
    net,
    point,
    seed,
    dt,
    solver,
    warmup,
    steps,
    ref_steps,
    compare_steps,
    rounds=3,
    amplitude=None,
):
    """Steps/s of the simulator and the reference at one operating point.

    The two are timed in ``rounds`` interleaved rounds (the machine's speed drifts) and
    the medians reported; the relative difference is the worst over ``compare_steps``
    live steps of the simulator against the dense solve of the same conductances.
    ``amplitude`` (V): the drive amplitude of a steady point, if already found.
    """
    if point.vn_substeps:
        drive, dt, warmup = vn_substep_drive(steps + compare_steps)
        amplitude = float(np.max(np.abs(drive)))
    else:
        if amplitude is None:
            amplitude = _amplitude_for(net, point, seed, dt, solver, warmup)
        drive = bench_drive(warmup + steps + compare_steps, amplitude, seed, dt)
    sim = _simulator(net, seed, dt, solver)
    sim.run(drive[:warmup], record=Record(nodes=None))
    refactors0 = sim.refactors
    if ref_steps:
        reference_steps(net, sim.inputs, sim.ground, sim.lam, drive[:1], dt)  # compile, warm up
    rates, ref_rates, iterations = [], [], []
    bounds = np.linspace(warmup, warmup + steps, rounds + 1).astype(int)
    for lo, hi in itertools.pairwise(bounds):
        t0 = time.perf_counter()
        res = sim.run(drive[lo:hi], record=Record(nodes=None))
        rates.append((hi - lo) / (time.perf_counter() - t0))
        iterations.append(res.iterations)
        if ref_steps:
            n_ref = max(1, ref_steps // rounds)
            t0 = time.perf_counter()
            reference_steps(net, sim.inputs, sim.ground, sim.lam, drive[lo : lo + n_ref], dt)
            ref_rates.append(n_ref / (time.perf_counter() - t0))
    on = _on_fraction(sim)
    tail = sim.run(drive[warmup + steps :], record=Record(conductance=True))
    residual = kcl_residual(tail.node_voltages, tail.conductance, net.edges, sim.free)
    injected = kcl_residual(tail.node_voltages, tail.conductance, net.edges, sim.inputs)
    kcl = float(np.max(np.abs(residual).max(axis=1) / np.abs(injected).sum(axis=1)))
    worst = None
    if net.n_nodes <= DENSE_LIMIT:
        electrodes = np.concatenate([sim.inputs, sim.ground])
        worst = 0.0
        for k in range(compare_steps):
            volts = np.concatenate([tail.electrode_voltages[k], np.zeros(sim.ground.size)])
            ref = solve_mna_dense(tail.conductance[k], net.edges, net.n_nodes, electrodes, volts)
            diff = np.max(np.abs(tail.node_voltages[k] - ref)) / np.max(np.abs(ref))
            worst = max(worst, float(diff))
    rate = float(np.median(rates))
    ref_rate = float(np.median(ref_rates)) if ref_rates else None
    return {
        "nodes": net.n_nodes,
        "edges": net.n_edges,
        "operating_point": point.name,
        "on_fraction": on,
        "amplitude_V": amplitude,
        "dt_s": dt,
        "preconditioner": sim.mode,
        "steps": steps,
        "steps_per_s": rate,
        "steps_per_s_rounds": rates,
        "mean_iterations": float(np.concatenate(iterations).mean()),
        "refactors": sim.refactors - refactors0,
        "max_rel_diff": worst,
        "kcl_rel_residual": kcl,
        "reference_steps_per_s": ref_rate,
        "reference_steps_per_s_rounds": ref_rates,
        "ratio": rate / ref_rate if ref_rate else None,
    }


def _size_worker(args) -> dict:
    """One scaling line at ``10% on`` in a process of its own, with its peak memory.

    ``args``: nodes, seed, dt (s), timed steps, warm-up steps, reference steps, the
    preconditioner and the drive amplitude (V) of the point (None: find it).
    """
    import resource

    from threadpoolctl import threadpool_limits

    n, seed, dt, steps, warmup, ref_steps, kind, amplitude = args
    with threadpool_limits(1):
        paper_network(seed, n_nodes=10)  # loads the compiled wire drop outside the timing
        t0 = time.perf_counter()
        net = paper_network(seed, n_nodes=n)
        build = time.perf_counter() - t0
        few = max(20, min(steps, int(steps * 500 / n)))
        rec = _time_point(
            net,
            OPERATING_POINTS[1],
            seed,
            dt,
            SolverOptions(preconditioner=kind),
            min(warmup, few),
            few,
            ref_steps if n <= 1000 else 0,
            3,
            amplitude=amplitude,
        )
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    peak *= 1 if sys.platform == "darwin" else 1024  # bytes on macOS, kB elsewhere
    return {**rec, "network_build_s": build, "peak_memory_bytes": int(peak)}


def _parallel_worker(args) -> float:
    n_nodes, seed, dt, steps = args
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        net = paper_network(seed, n_nodes=n_nodes)
        sim = _simulator(net, seed, dt, SolverOptions())
        drive = bench_drive(steps, 0.02, seed, dt)
        sim.run(drive[:20], record=Record(nodes=None))
        t0 = time.perf_counter()
        sim.run(drive[20:], record=Record(nodes=None))
        return (steps - 20) / (time.perf_counter() - t0)


def run_benchmark(
    sizes=(250, 500, 1000, 2000, 5000),
    steps: int = 600,
    warmup: int = 300,
    ref_steps: int = 60,
    compare_steps: int = 10,
    dt: float = 0.05,
    seed: int = 0,
    preconditioners=("chol32", "chol", "lowrank", "dense", "jacobi"),
    processes: int = 2,
    parallel_nodes: int = 500,
    size_preconditioners=("auto",),
    progress=print,
) -> dict:
    """Run the benchmark; returns ``{"records": [...], "sizes": [...], "parallel": {...}}``.

    ``records`` hold one entry per (preconditioner, operating point) on the paper-size
    network with the reference's steps/s and the ratio; ``sizes`` the steps/s at
    ``10% on`` for each size and each of ``size_preconditioners`` (``auto``: the default
    solver), all on the drive amplitude the first of them finds (the reference only up
    to 1,000 nodes);
    ``parallel`` the aggregate steps/s of ``processes`` independent realisations of
    ``parallel_nodes`` nodes, one process each.
    """
    from threadpoolctl import threadpool_limits

    check_int(f"parallel_nodes (>= {N_INPUTS + 2})", parallel_nodes, low=N_INPUTS + 2)
    out: dict = {"records": [], "sizes": [], "parallel": {}}
    with threadpool_limits(1):
        net = paper_network(seed)
        for name in preconditioners:
            for point in OPERATING_POINTS:
                rec = _time_point(
                    net,
                    point,
                    seed,
                    dt,
                    SolverOptions(preconditioner=name),
                    warmup,
                    steps,
                    ref_steps,
                    compare_steps,
                )
                out["records"].append(rec)
                progress(_row(rec))
    ctx = mp.get_context("spawn")
    for n in sizes:
        amplitude = None
        for kind in size_preconditioners:
            job = (n, seed, dt, steps, warmup, ref_steps, kind, amplitude)
            with ctx.Pool(1) as pool:  # a fresh process: its peak memory is this line's
                rec = pool.apply(_size_worker, (job,))
            amplitude = rec["amplitude_V"]
            out["sizes"].append(rec)
            progress(_row(rec))
    if processes > 1:
        jobs = [(parallel_nodes, seed + k, dt, steps) for k in range(processes)]
        t0 = time.perf_counter()
        with ctx.Pool(processes) as pool:
            rates = pool.map(_parallel_worker, jobs)
        out["parallel"] = {
            "processes": processes,
            "nodes": parallel_nodes,
            "per_process_steps_per_s": rates,
            "aggregate_steps_per_s": float(sum(rates)),
            "wall_s": time.perf_counter() - t0,
            "cpu_count": os.cpu_count(),
        }
        progress(
            f"parallel: {processes} processes at {parallel_nodes:,} nodes, "
            f"aggregate {sum(rates):,.0f} steps/s"
        )
    return out


def scaling_rows(lines: list[dict]) -> list[dict]:
    """The scaling lines of a bench result with their costs per step and per junction.

    Parameters
    ----------
    lines : list of dict
        ``result["sizes"]`` of :func:`run_benchmark`.

    Returns
    -------
    list of dict
        Per line, sorted by nodes then solver: ``nodes``, ``edges``, ``solver``,
        ``steps_per_s``, ``iterations`` (PCG per step), ``ms_per_step``,
        ``ns_per_junction_step`` (the step's time over the junction count),
        ``ms_per_iteration`` (the step's time over its iterations, the junction pass
        included), ``kcl`` (the largest Kirchhoff residual of a free node over the
        injected current) and ``peak_mb`` (the line's process, MB).
    """
    out = []
    for r in sorted(lines, key=lambda r: (r["nodes"], r["preconditioner"])):
        ms = 1e3 / r["steps_per_s"]
        out.append(
            {
                "nodes": r["nodes"],
                "edges": r["edges"],
                "solver": r["preconditioner"],
                "steps_per_s": r["steps_per_s"],
                "iterations": r["mean_iterations"],
                "ms_per_step": ms,
                "ns_per_junction_step": 1e6 * ms / r["edges"],
                "ms_per_iteration": ms / max(r["mean_iterations"], 1.0),
                "kcl": r["kcl_rel_residual"],
                "peak_mb": r.get("peak_memory_bytes", 0) / 2**20,
            }
        )
    return out


def _row(rec: dict) -> str:
    ref = rec["reference_steps_per_s"]
    ref_txt = f"{ref:8.0f}" if ref else "       -"
    ratio = f"{rec['ratio']:6.1f}x" if rec["ratio"] else "      -"
    diff = f"{rec['max_rel_diff']:9.1e}" if rec["max_rel_diff"] is not None else "        -"
    peak = rec.get("peak_memory_bytes")
    peak_txt = f"{peak / 2**20:8.0f}" if peak else "       -"
    return (
        f"{rec['nodes']:7d} {rec['edges']:9d} {rec['operating_point']:>12s} "
        f"{rec['on_fraction']:6.1%} {rec['preconditioner']:>8s} {rec['steps_per_s']:8.1f} "
        f"{ref_txt} {ratio} {rec['mean_iterations']:6.2f} {rec['refactors']:5d} "
        f"{diff} {rec['kcl_rel_residual']:9.1e} {peak_txt}"
    )


HEADER = (
    "  nodes     edges        point    on%   solver  steps/s    ref/s    ratio  iters refac"
    "  rel.diff  KCL/I_in  peak MB"
)


def format_table(result: dict) -> str:
    """The benchmark as a plain-text table."""
    lines = ["Paper-size network (one BLAS thread):", HEADER]
    lines += [_row(r) for r in result["records"]]
    lines += ["", "Scaling at '10% on':", HEADER]
    lines += [_row(r) for r in result["sizes"]]
    par = result.get("parallel") or {}
    if par:
        lines += [
            "",
            (
                f"{par['processes']} processes x 1 realisation of {par['nodes']:,} nodes: "
                + ", ".join(f"{r:,.0f}" for r in par["per_process_steps_per_s"])
                + f" steps/s; aggregate {par['aggregate_steps_per_s']:,.0f} steps/s"
            ),
        ]
    return "\n".join(lines)
