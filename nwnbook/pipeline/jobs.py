"""The command line's long jobs as functions: simulate a drive to a file, predict once.

Each returns a JSON-ready record with provenance; :mod:`nwnbook.cli` only parses the
arguments, calls these and prints the record.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ..errors import NwnbookError
from ..model import (
    JunctionParams,
    NanowireNetwork,
    Record,
    Simulator,
    SolverOptions,
    choose_electrodes,
)
from ..model.simulate import default_drive
from ..task import ExperimentConfig, run_experiment
from .provenance import provenance

__all__ = ["predict", "simulate_to_file"]


def simulate_to_file(
    network: NanowireNetwork,
    n_inputs: int,
    electrode_seed: int,
    dt: float,
    steps: int,
    substeps: int = 1,
    drive_file: Path | None = None,
    amplitude: float = 0.5,
    params: JunctionParams | None = None,
    solver: SolverOptions | None = None,
    out: Path | None = None,
    progress: bool = False,
) -> dict:
    """Drive ``network`` and record everything; save the run to ``out`` (.npz) if given.

    The drive is ``drive_file`` (.npy: (steps, inputs) volts, or (steps,) for the same
    on every input) or :func:`nwnbook.model.simulate.default_drive` (seeded sinusoids of
    ``amplitude`` V). Returns the summary printed by ``nwnbook simulate``.
    """
    inputs, ground = choose_electrodes(network.n_nodes, n_inputs, electrode_seed)
    if drive_file is not None:
        if not Path(drive_file).exists():
            raise NwnbookError(f"--drive {drive_file}: no such file")
        drive = np.load(drive_file)
        if drive.ndim == 1:
            drive = np.repeat(drive[:, None], n_inputs, axis=1)
    else:
        drive = default_drive(steps, n_inputs, dt, seed=electrode_seed, amplitude=amplitude)
    params = params or JunctionParams()
    sim = Simulator(network, inputs, ground, dt, params=params, solver=solver)
    t0 = time.perf_counter()
    res = sim.run(
        drive,
        substeps=substeps,
        progress=progress,
        record=Record(nodes="all", conductance=True, network_conductance=True),
    )
    wall = time.perf_counter() - t0
    parameters = {
        "network": network.summary(),
        "inputs": inputs.tolist(),
        "ground": ground.tolist(),
        "dt_s": dt,
        "substeps": substeps,
        "drive": str(drive_file or "default_drive"),
        "amplitude_V": amplitude,
        "electrode_seed": electrode_seed,
        "junction": params.to_dict(),
        "solver": sim.mode,
    }
    summary = {
        "steps": int(res.iterations.size),
        "wall_s": round(wall, 3),
        "steps_per_s": round(res.iterations.size / wall, 1),
        "final_on_fraction": float(np.mean(np.abs(sim.lam) >= params.lambda_crit)),
        "network_conductance_S": [
            float(res.network_conductance[0]),
            float(res.network_conductance[-1]),
        ],
    }
    if out is not None:
        info = provenance(parameters, wall_s=wall, refactors=res.refactors)
        summary["file"] = str(res.save(out, provenance=info))
    return summary


def predict(config: ExperimentConfig, out: Path | None = None, progress: bool = False) -> dict:
    """One run of ``config``: its JSON record with provenance; trajectories to ``out``."""
    result = run_experiment(config, progress=progress)
    info = provenance(config.to_dict())
    record = result.to_json()
    if out is not None:
        record["file"] = str(result.save(out, provenance=info))
    record["provenance"] = info
    return record
