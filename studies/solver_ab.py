"""Solver settings side by side on the drives the protocol and the bench use.

Each variant (``name:key=value,key=value`` with :class:`nwnbook.model.SolverOptions`
fields) runs every drive on the generated 500-node network (seed 0, 25 inputs + 1
ground) after a warm-up, in interleaved rounds; the table gives the median us per
simulated step, PCG iterations per step and refreshes per 1,000 steps. The drives:

- ``nonvn`` / ``vn``: the protocol's drives at the tau = 18 defaults of each method
  (:func:`nwnbook.pipeline.bench.mackey_glass_drive`; 1,200 input values at 50 ms; 150
  at 20 x 2.5 ms);
- ``10%`` / ``50%``: the bench's steady points (:func:`nwnbook.pipeline.bench.bench_drive`);
- ``uniform``: one 0.6 V sine (period 2 s) on every electrode, which switches
  hundreds of junctions at once (the case of the predictive refresh rule).

To compare two versions of the code, run the script from two checkouts (``git worktree
add``) with ``PYTHONPATH`` set to each, alternating.

Run::

    OPENBLAS_NUM_THREADS=1 python studies/solver_ab.py --rounds 3 \
        default: vtol12:vtol=1e-12 cost40:refactor_cost=40
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from threadpoolctl import threadpool_limits

from nwnbook.model import Record, Simulator, SolverOptions, choose_electrodes, paper_network
from nwnbook.pipeline.bench import bench_drive, mackey_glass_drive

WARMUP = 300


def drives() -> dict[str, tuple[float, int, np.ndarray]]:
    """``name -> (dt (s), sub-steps, drive (S, 25))``; the first ``WARMUP`` rows warm up."""
    out = {}
    for method, n in (("nonvn", 1200), ("vn", 150)):
        volts, dt, substeps = mackey_glass_drive(method, WARMUP + n)
        out[method] = (dt, substeps, volts)
    for name, amplitude in (("10%", 0.005274338135156116), ("50%", 0.059019577164802633)):
        out[name] = (0.05, 1, bench_drive(WARMUP + 1200, amplitude, 0, 0.05))
    t = np.arange(WARMUP + 400)
    out["uniform"] = (0.05, 1, np.repeat((0.6 * np.sin(2 * np.pi * t / 40))[:, None], 25, 1))
    return out


def parse_variant(text: str) -> tuple[str, SolverOptions]:
    """``name:key=value,...`` -> (name, SolverOptions)."""
    name, _, spec = text.partition(":")
    kwargs: dict[str, object] = {}
    for item in filter(None, spec.split(",")):
        key, _, value = item.partition("=")
        if key == "preconditioner":
            kwargs[key] = value
        else:
            kwargs[key] = int(value) if key in ("max_iter", "lowrank_max") else float(value)
    return name, SolverOptions(**kwargs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("variants", nargs="+", help="name:key=value,... (SolverOptions fields)")
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    variants = [parse_variant(v) for v in args.variants]
    net = paper_network(0)
    inputs, ground = choose_electrodes(net.n_nodes, 25, 0)
    runs: dict[tuple[str, str], list[tuple[float, float, float]]] = {}
    with threadpool_limits(1):
        for _ in range(args.rounds):
            for drive_name, (dt, sub, drive) in drives().items():
                for name, options in variants:
                    sim = Simulator(net, inputs, ground, dt, solver=options)
                    sim.run(drive[:WARMUP], substeps=sub, record=Record(nodes=None))
                    r0, t0 = sim.refactors, time.perf_counter()
                    res = sim.run(drive[WARMUP:], substeps=sub, record=Record(nodes=None))
                    wall, n = time.perf_counter() - t0, res.iterations.size
                    runs.setdefault((drive_name, name), []).append(
                        (wall / n * 1e6, res.iterations.mean(), (sim.refactors - r0) / n * 1e3)
                    )
    print("| drive | variant | us/step (median) | PCG iterations/step | refreshes/1000 steps |")
    print("|---|---|---|---|---|")
    for (drive_name, name), rows in runs.items():
        us = statistics.median(r[0] for r in rows)
        print(f"| {drive_name} | {name} | {us:.0f} | {rows[0][1]:.2f} | {rows[0][2]:.1f} |")


if __name__ == "__main__":
    main()
