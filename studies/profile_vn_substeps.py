"""Speed of the operating point the protocol spends its time on: VN sub-steps under the
Mackey-Glass drive (issue 10). The quick profile's VN tau = 18 defaults on tuning
realisation 0 (500 nodes, T = 0.05 s, dt = T/20): 200 inputs of warm-up, then 800 inputs
(16,000 steps) timed, for three preconditioners, with and without recording the readout.

Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python studies/profile_vn_substeps.py``
"""

from __future__ import annotations

import time

from threadpoolctl import threadpool_limits

from nwnbook.model import Record, Simulator, SolverOptions, choose_electrodes, paper_network
from nwnbook.model.electrodes import free_nodes
from nwnbook.pipeline.bench import mackey_glass_drive
from nwnbook.pipeline.profiles import get_profile
from nwnbook.task import Case
from nwnbook.task.readout import select_readout_nodes


def main() -> None:
    cfg = get_profile("quick").configure(Case("vn", 18), horizon=100).with_seed(0)
    net = paper_network(cfg.network_seed, n_nodes=cfg.n_nodes)
    inputs, ground = choose_electrodes(net.n_nodes, cfg.n_inputs, cfg.electrode_seed)
    nodes = select_readout_nodes(free_nodes(net.n_nodes, inputs, ground), cfg.n_readout, 0)
    drive, _, _ = mackey_glass_drive("vn", 1000)  # the same defaults as cfg
    for pc in ("chol32", "lowrank", "jacobi"):
        for recorded in (tuple(int(k) for k in nodes), None):
            sim = Simulator(net, inputs, ground, cfg.sim_dt, solver=SolverOptions(pc))
            sim.run(drive[:200], substeps=cfg.substeps, record=Record(nodes=None))
            r0 = sim.refactors
            t0 = time.perf_counter()
            res = sim.run(drive[200:], substeps=cfg.substeps, record=Record(nodes=recorded))
            wall = time.perf_counter() - t0
            n, refreshes = res.iterations.size, sim.refactors - r0
            print(
                f"{pc:8s} readout recorded: {recorded is not None!s:5s} {n / wall:7.0f} steps/s  "
                f"iterations/step {res.iterations.mean():.2f}  "
                f"refreshes per 1000 steps {refreshes / n * 1000:.1f}"
            )


if __name__ == "__main__":
    with threadpool_limits(1):
        main()
