"""Preconditioners for large networks, measured outside the time loop (issue 13).

A generated network of ``--nodes`` nodes (seed 0, 25 inputs + 1 ground) is driven by
the bench's weighted drive (:func:`nwnbook.pipeline.bench.bench_drive`, dt = 0.05 s) at
``--amplitude`` for ``--warmup`` steps with the default solver, so that the recorded
steps are past the switching transient, then for ``--steps`` more steps whose node
voltages and conductances are kept. Every candidate preconditioner is built once, at
the first recorded step, and kept for the rest (stale, as between refreshes in the
time loop). Each recorded step is then solved again from the simulator's warm start
(the previous step's voltages) by one conjugate-gradient loop in Python with the
simulator's stopping rule: estimated error ``max |M^-1 r|`` at most ``vtol`` of the
electrode voltage scale, with the simulator's ``vtol`` (1e-12 for Jacobi, whose
estimate falls short of the true error, 1e-10 for the multigrid and for every candidate
outside the package). The iterations are counted (-1: not converged within 1,000;
the mean is over the converged steps):

``jacobi``
    the diagonal of the current ``L_ff`` (fresh at every step);
``amg``
    nwnbook's multigrid (:mod:`nwnbook.model.multigrid`: Ruge–Stüben, direct
    interpolation, finest level on the current conductances);
``rs-stale``
    pyamg's Ruge–Stüben hierarchy (its default, classical interpolation) with every
    level, the finest too, at the first step;
``sa``
    pyamg's smoothed aggregation with its finest level on the current conductances;
``chol``
    the exact sparse Cholesky factor of the first step's ``L_ff`` (CHOLMOD through
    ``cholespy``, when installed: ``pip install cholespy``).

``jacobi+x`` and ``amg+x`` start instead from the warm start extrapolated along the
drive: ``v + a (v - v_prev)`` with ``a`` the drive's change projected on its previous
change. The set-up time and the time of one application (median of 5, one BLAS thread)
are reported beside the iterations.

Run::

    OPENBLAS_NUM_THREADS=1 python studies/large_network_solvers.py --nodes 20000 \
        --amplitude 0.05 --out studies/results/large-20000.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from threadpoolctl import threadpool_limits

from nwnbook.model import Record, Simulator, SolverOptions, choose_electrodes, paper_network
from nwnbook.model.multigrid import apply_amg, build_amg, prepare_amg
from nwnbook.pipeline.bench import bench_drive
from nwnbook.pipeline.provenance import provenance

VTOL = 1e-10
"""Tolerance of the candidates outside the package."""


def _laplacians(net, free, electrodes, g):
    """``(L_ff, L_fe)`` as CSR matrices at conductances ``g``."""
    n = net.n_nodes
    a, b = net.edges[:, 0], net.edges[:, 1]
    lap = sp.coo_matrix((np.r_[-g, -g], (np.r_[a, b], np.r_[b, a])), shape=(n, n)).tocsr()
    lap = (lap + sp.diags(np.bincount(a, g, n) + np.bincount(b, g, n))).tocsr()
    return lap[free][:, free].tocsr(), lap[free][:, electrodes].tocsr()


def _pcg(a, b, x, apply, tol, max_iter=1000) -> int:
    """Iterations of PCG from ``x`` to ``max |M^-1 r| <= tol`` (-1: not converged)."""
    r = b - a @ x
    z = apply(r)
    p = z.copy()
    rz = r @ z
    for it in range(max_iter):
        if np.max(np.abs(z)) <= tol:
            return it
        ap = a @ p
        alpha = rz / (p @ ap)
        x += alpha * p
        r -= alpha * ap
        z = apply(r)
        rz_new = r @ z
        p = z + (rz_new / rz) * p
        rz = rz_new
    return -1


def _candidates(net, w_free, g0, a0):
    """``name -> (set-up s, per-step factory)``; a factory maps (L_ff, g) to ``M^-1``."""
    import pyamg

    out = {}

    def jacobi(a, g):
        diag = a.diagonal()
        return lambda r: r / diag

    out["jacobi"] = (0.0, jacobi)

    t0 = time.perf_counter()
    state = build_amg(g0, net.edges, net.n_nodes, w_free)
    pos = -np.ones(net.n_nodes, dtype=np.int64)
    pos[w_free] = np.arange(w_free.size)
    fa, fb = pos[net.edges[:, 0]], pos[net.edges[:, 1]]

    def amg(a, g):
        prepare_amg(state, g, fa, fb)
        diag = a.diagonal().copy()

        def apply(r):
            z = np.zeros_like(r)
            apply_amg(state, diag, np.ascontiguousarray(r), z)
            return z

        return apply

    out["amg"] = (time.perf_counter() - t0, amg)

    smoothers = {
        "presmoother": ("gauss_seidel", {"sweep": "forward"}),
        "postsmoother": ("gauss_seidel", {"sweep": "backward"}),
    }
    t0 = time.perf_counter()
    rs = pyamg.ruge_stuben_solver(a0, max_coarse=300, **smoothers).aspreconditioner()
    out["rs-stale"] = (time.perf_counter() - t0, lambda a, g: rs.matvec)

    t0 = time.perf_counter()
    sa = pyamg.smoothed_aggregation_solver(a0, max_coarse=300, **smoothers)
    setup = time.perf_counter() - t0

    def sa_current(a, g):
        sa.levels[0].A = a
        pyamg.relaxation.smoothing.change_smoothers(
            sa, smoothers["presmoother"], smoothers["postsmoother"]
        )
        return sa.aspreconditioner().matvec

    out["sa"] = (setup, sa_current)

    try:
        from cholespy import CholeskySolverD, MatrixType
    except ImportError:
        return out
    coo = a0.tocoo()
    t0 = time.perf_counter()
    chol = CholeskySolverD(
        a0.shape[0], coo.row.astype(np.int32), coo.col.astype(np.int32), coo.data, MatrixType.COO
    )

    def chol_apply(r):
        z = np.zeros_like(r)
        chol.solve(np.ascontiguousarray(r), z)
        return z

    out["chol"] = (time.perf_counter() - t0, lambda a, g: chol_apply)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--nodes", type=int, default=20000)
    ap.add_argument("--amplitude", type=float, default=0.05, help="drive amplitude (V)")
    ap.add_argument("--warmup", type=int, default=120, help="steps before the recorded ones")
    ap.add_argument("--steps", type=int, default=20, help="recorded steps")
    ap.add_argument("--out", type=Path, help="also write the result (JSON)")
    args = ap.parse_args()
    with threadpool_limits(1):
        net = paper_network(0, n_nodes=args.nodes)
        inputs, ground = choose_electrodes(net.n_nodes, 25, 0)
        sim = Simulator(net, inputs, ground, 0.05)
        drive = bench_drive(args.warmup + args.steps, args.amplitude, 0, 0.05)
        t0 = time.perf_counter()
        sim.run(drive[: args.warmup], record=Record(nodes=None))
        warm_s = time.perf_counter() - t0
        v_prev = sim.v.copy()
        on = float(np.mean(np.abs(sim.lam) >= sim.params.lambda_crit))
        res = sim.run(drive[args.warmup :], record=Record(nodes="all", conductance=True))
        electrodes = np.concatenate([inputs, ground])
        free = sim.free
        g_all = res.conductance
        starts = np.vstack([v_prev[None], res.node_voltages[:-1]])
        a0, _ = _laplacians(net, free, electrodes, g_all[0])
        cands = _candidates(net, free, g_all[0], a0)
        tolerance = {
            k: SolverOptions(preconditioner=k).tolerance(free.size) for k in ("jacobi", "amg")
        }
        moved = [
            int(np.sum(np.abs(g_all[k + 1] - g_all[k]) > 0.5 * g_all[k]))
            for k in range(args.steps - 1)
        ]
        counts: dict[str, list[int]] = {}
        apply_ms: dict[str, float] = {}
        for k in range(1, args.steps):
            a, b_fe = _laplacians(net, free, electrodes, g_all[k])
            volts = np.concatenate([drive[args.warmup + k], np.zeros(ground.size)])
            b = -(b_fe @ volts)
            scale = max(np.abs(volts).max(), np.abs(starts[k][inputs]).max())
            d3, d2, d1 = (drive[args.warmup + k - j] for j in range(3))
            den = (d2 - d1) @ (d2 - d1)
            alpha = (d3 - d2) @ (d2 - d1) / den if den > 0 else 0.0
            extrapolated = starts[k] + alpha * (starts[k] - starts[k - 1])
            for name, (_, factory) in cands.items():
                apply = factory(a, g_all[k])
                tol = scale * tolerance.get(name, VTOL)
                counts.setdefault(name, []).append(_pcg(a, b, starts[k][free].copy(), apply, tol))
                if name in ("jacobi", "amg"):
                    counts.setdefault(name + "+x", []).append(
                        _pcg(a, b, extrapolated[free].copy(), apply, tol)
                    )
                if k == 1:
                    r = np.ones(free.size)
                    times = []
                    for _ in range(5):
                        t1 = time.perf_counter()
                        apply(r)
                        times.append(time.perf_counter() - t1)
                    apply_ms[name] = 1e3 * statistics.median(times)
        r = np.ones(free.size)
        t1 = time.perf_counter()
        for _ in range(5):
            a @ r
        matvec_ms = 1e3 * (time.perf_counter() - t1) / 5
    rows = []
    for name, its in counts.items():
        base = name.removesuffix("+x")
        done = [i for i in its if i >= 0]
        rows.append(
            {
                "candidate": name,
                "setup_s": cands[base][0],
                "apply_ms": apply_ms[base],
                "iterations": its,
                "mean_iterations": float(np.mean(done)) if done else None,
                "not_converged": len(its) - len(done),
            }
        )
    result = {
        "nodes": net.n_nodes,
        "junctions": net.n_edges,
        "on_fraction": on,
        "warmup_s": warm_s,
        "moved_per_step": moved,
        "scipy_matvec_ms": matvec_ms,
        "tolerance": {**tolerance, "others": VTOL},
        "candidates": rows,
        "provenance": provenance(vars(args) | {"out": str(args.out)}),
    }
    print(
        f"{net.n_nodes:,} nodes, {net.n_edges:,} junctions, {on:.1%} on, "
        f"{np.mean(moved):.0f} junctions moved a step, L_ff mat-vec {matvec_ms:.2f} ms"
    )
    print("| candidate | set-up s | ms per application | iterations per step | not converged |")
    print("|---|---|---|---|---|")
    for row in rows:
        mean = row["mean_iterations"]
        print(
            f"| {row['candidate']} | {row['setup_s']:.2f} | {row['apply_ms']:.2f} | "
            f"{'-' if mean is None else f'{mean:.1f}'} | {row['not_converged']} |"
        )
    if args.out:
        args.out.write_text(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
