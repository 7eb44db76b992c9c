"""The time loop: electrode drive -> node voltages, junction states, network conductance.

Each simulated step ``s`` of length ``dt`` (s) does, in this order (as the group's
reference simulator does):

1. ``g_s = g(lambda_s)`` (tunnelling conductance :eq:`eq-conductance`,
   :mod:`nwnbook.model.junction`);
2. Kirchhoff solve :eq:`eq-kirchhoff` of the node voltages ``V_s`` with the electrodes
   at the drive's voltages (:mod:`nwnbook.model.pcg`);
3. ``lambda_{s+1} = step(lambda_s, V_s[i] - V_s[j], dt)`` (paper Eq. 1,
   :eq:`eq-junction-state`).

A drive row (one input value) is held for ``substeps`` simulated steps (virtual nodes
sample those sub-steps). Only what is asked is recorded, so memory is O(recorded).
The whole loop runs in one compiled kernel; a closed-loop run calls it once per input
value and asks a feedback function for the next electrode voltages (it sees only the
recorded readout, never a true signal).

The Kirchhoff solve is preconditioned conjugate gradients with a preconditioner built
from ``L_ff`` at a recent set of conductances (:mod:`nwnbook.model.preconditioners`; by
default a float32 Cholesky factor), refreshed by a rent-or-buy rule on the iteration
counts (``SolverOptions.refactor_cost``): most steps cost a few sparse mat-vecs and
triangular solves. ``g`` is re-evaluated only for junctions whose state changed.

Measured cost model at 500 nodes with switching activity (``chol32``; kernels timed
alone): ~21 us for the residual and ~25-30 us for each preconditioner application
(two float32 triangular solves), 14-20 us per mat-vec (so ~40-50 us per CG iteration,
3-3.5 per step at ``vtol`` = 1e-10), 45-65 us for the junction update (most of it the
conductance of the ~3,000-5,000 junctions whose state moved) and ~0.85 ms per refresh
(under the tuned Mackey-Glass drives one every ~8 steps for non-VN and ~17 for VN, at
``vtol`` = 1e-12); ``studies/results/2026-12-16-solver-experiments.md``.

Examples
--------
>>> import numpy as np
>>> from nwnbook.model import choose_electrodes, paper_network
>>> net = paper_network(seed=0, n_nodes=40)
>>> inputs, ground = choose_electrodes(net.n_nodes, 4, seed=0)
>>> sim = Simulator(net, inputs, ground, dt=0.05)
>>> run = sim.run(np.full((10, 4), 0.5), record=Record(nodes="all", conductance=True))
>>> run.node_voltages.shape, run.conductance.shape == (10, net.n_edges)
((10, 40), True)
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numba
import numpy as np

from ..errors import NwnbookError, check_int, check_memory, check_real
from ..files import npz_path, open_npz
from . import preconditioners
from .electrodes import check_electrodes
from .junction import JunctionParams, g_scalar, step_scalar
from .laplacian import wiring
from .network import NanowireNetwork
from .pcg import pcg_solve

__all__ = [
    "Record",
    "SimulationResult",
    "Simulator",
    "SimulatorState",
    "SolverOptions",
    "default_drive",
    "simulate",
]

_FACTOR_MAX_FREE = 750
# A junction whose conductance changed by more than this fraction in one step counts as
# moved: a rank-one change of L_ff that the stale preconditioner does not know. A step
# that moves at least _MOVED_BURST x the refresh cost of junctions (a switching front,
# as under a drive that is the same on every electrode) refreshes before the next solve
# (a predictive rule beside the rent-or-buy one, which would pay one slow step first).
# Moved junctions are not summed across steps: under the Mackey-Glass drive a few move
# in most steps and cost little, and summing them refreshed 2-3 times as often as the
# iterations pay for (non-VN runs 1.4-1.8x slower; measured in
# studies/results/2026-12-16-solver-experiments.md).
_MOVED_REL = 0.5
_MOVED_BURST = 4.0
# Refresh cost of each preconditioner in PCG iterations per free node, from interleaved
# timings at 474 free nodes: a float32 Cholesky refresh (assembly + lower spotrf + the
# return to Python) takes ~0.85 ms against ~40-50 us an iteration, and 20-30 iterations
# are equally fast on the bench drives while 30 is 3-11 % faster under the Mackey-Glass
# drives; float64 Cholesky 1.25-1.4 ms; inverse 4.6-5.7 ms. The rent counts iterations
# beyond two per solve although a fresh float32 factor needs one at vtol = 1e-10: the
# factor 1/16 was chosen with that count.
_REFRESH_FACTOR = {
    "chol": 1 / 16,
    "chol32": 1 / 16,
    "lowrank": 1 / 4,
    "dense": 1 / 4,
    "dense32": 1 / 4,
    "amg": 0.0,
    "jacobi": 0.0,
}
# The multigrid's refresh (pyamg's setup) and its V-cycle both cost time linear in the
# network, so its refresh cost in PCG iterations is one number for every size: set-up
# 0.37 / 2.25 s against ~8.5 / 66 ms an iteration at 20,000 / 100,000 nodes (34-44
# iterations; studies/results/2026-12-17-large-network-solvers-*.json).
_AMG_REFRESH_ITERATIONS = 40.0


@dataclass(frozen=True)
class SolverOptions:
    """Options of the Kirchhoff solver used by the time loop.

    Parameters
    ----------
    preconditioner : {"auto", "chol", "chol32", "lowrank", "dense", "dense32", "amg", "jacobi"}
        See :mod:`nwnbook.model.preconditioners`. ``auto`` picks ``chol32`` up to 750 free
        nodes and ``jacobi`` above. ``amg`` (multigrid) needs 4-7 times fewer iterations
        than ``jacobi`` from 5,000 to 100,000 nodes, but each costs 11-12 of Jacobi's,
        and it was 1.8-2.8 times slower at every size measured
        (``benchmarks/results-2026-12-17-sizes-amg.json``), so ``auto`` does not pick it.
    vtol : float or None
        Stop when the estimated voltage error ``max |M^-1 r|`` is at most ``vtol``
        times the largest electrode voltage magnitude of this or the previous step,
        and at least ``vtol`` x 1 uV. ``None`` (default): 1e-10 with a factor, an
        inverse or the multigrid, whose estimate is close to the true error (the bench
        finds node voltages within ~1e-10, relative, of the dense solve; 1.5e-10 with
        the multigrid at 5,000 nodes), and 1e-12 with Jacobi,
        whose estimate falls short of the error by a factor that grows with the
        network (2.2e-9 at 5,000 nodes with 1e-10, 1.6e-11 with 1e-12).
    refactor_cost : float or None
        Cost of refreshing the preconditioner, in PCG iterations. The loop refreshes it
        once the iterations beyond a baseline per solve, summed since the last refresh,
        reach this cost (a rent-or-buy rule that depends only on iteration counts, so a
        run is deterministic), or right after a step that moved at least four times this
        many junctions' conductance by more than 50 % (a switching front: drives that
        switch many junctions at once need this). The baseline is 2; for ``amg``, whose
        fresh hierarchy already needs ~10-20 iterations, it is the first solve's count
        after the refresh, and the switching-front rule is off (its finest level follows
        the conductances). ``None`` (default): ``n_free`` times a per-kind factor
        measured at 474 free nodes (``_REFRESH_FACTOR``); for ``amg`` 40, since its
        set-up and its cycle both grow linearly with the network.
    lowrank_max, lowrank_tol : int, float
        ``lowrank`` only: capacity of the Woodbury correction (junctions) and the
        relative conductance change that enters a junction into it.
    max_iter : int
        PCG iteration cap per solve; a step that hits it is redone after a refresh
        (dense) or reported as an error (Jacobi).
    """

    preconditioner: str = "auto"
    vtol: float | None = None
    refactor_cost: float | None = None
    max_iter: int = 2000
    lowrank_max: int = 64
    lowrank_tol: float = 1e-9

    def __post_init__(self) -> None:
        if self.preconditioner not in ("auto", *_REFRESH_FACTOR):
            raise NwnbookError(
                "SolverOptions.preconditioner must be one of auto, "
                + ", ".join(_REFRESH_FACTOR)
                + "; "
                f"got {self.preconditioner!r}"
            )
        if self.vtol is not None:
            check_real(
                "SolverOptions.vtol (None or)", self.vtol, 0, 1e-3, low_open=True, high_open=True
            )
        if self.refactor_cost is not None:
            check_real("SolverOptions.refactor_cost (None or)", self.refactor_cost, low=1)
        check_int("SolverOptions.max_iter", self.max_iter, low=1)
        check_int("SolverOptions.lowrank_max", self.lowrank_max, 1, 1024)
        check_real(
            "SolverOptions.lowrank_tol", self.lowrank_tol, 0, 1, low_open=True, high_open=True
        )

    def refresh_cost(self, n_free: int) -> float:
        """The refresh cost (PCG iterations) used for ``n_free`` free nodes."""
        if self.refactor_cost is not None:
            return self.refactor_cost
        kind = self.resolve(n_free)
        if kind == "amg":
            return _AMG_REFRESH_ITERATIONS
        return max(8.0, n_free * _REFRESH_FACTOR[kind])

    def tolerance(self, n_free: int) -> float:
        """The ``vtol`` used for ``n_free`` free nodes."""
        if self.vtol is not None:
            return self.vtol
        return 1e-12 if self.resolve(n_free) == "jacobi" else 1e-10

    def resolve(self, n_free: int) -> str:
        """The preconditioner actually used for ``n_free`` free nodes."""
        if self.preconditioner != "auto":
            return self.preconditioner
        return "chol32" if n_free <= _FACTOR_MAX_FREE else "jacobi"


@dataclass(frozen=True)
class Record:
    """What the time loop records at every simulated step.

    Parameters
    ----------
    nodes : "all", None, or sequence of int
        Node voltages to keep (``"all"``: every node; ``None``: none).
    conductance : bool
        Junction conductances ``g_s`` used to solve step ``s`` (S x E).
    junction_state : bool
        Junction states ``lambda_{s+1}`` after step ``s`` (S x E).
    network_conductance : bool
        Two-terminal conductance (S) between the input electrodes tied together and the
        ground, from ``g_s`` (one extra solve per step). For identical input voltages
        it equals input current / input voltage, the paper's Fig. 2 quantity.
    """

    nodes: str | tuple[int, ...] | None = "all"
    conductance: bool = False
    junction_state: bool = False
    network_conductance: bool = False


@dataclass
class SimulationResult:
    """Recorded output of a run (rows = simulated steps), with what is needed to re-check it.

    Attributes
    ----------
    dt : float
        Time step (s).
    recorded_nodes : numpy.ndarray, shape (R,)
    node_voltages : numpy.ndarray, shape (S, R)
        Voltages (V) of ``recorded_nodes``.
    electrode_voltages : numpy.ndarray, shape (S, K)
        Input electrode voltages (V) of each step.
    conductance, junction_state : numpy.ndarray, shape (S, E) or (0, E)
        Conductances ``g_s`` (S) used to solve step ``s``; states ``lambda_{s+1}`` (V s).
    network_conductance : numpy.ndarray, shape (S,) or (0,)
        Two-terminal conductance (S), inputs tied together against the ground.
    iterations : numpy.ndarray, shape (S,)
        PCG iterations of the main solve of each step.
    refactors : int
        Preconditioner refreshes of the simulator so far.
    edges : numpy.ndarray, shape (E, 2)
        The network's junctions.
    inputs, ground : numpy.ndarray
        Input electrodes (K,) and grounded nodes.
    """

    dt: float
    recorded_nodes: np.ndarray
    node_voltages: np.ndarray
    electrode_voltages: np.ndarray
    conductance: np.ndarray
    junction_state: np.ndarray
    network_conductance: np.ndarray
    iterations: np.ndarray
    refactors: int
    edges: np.ndarray
    inputs: np.ndarray
    ground: np.ndarray

    _ARRAYS = (
        "recorded_nodes",
        "node_voltages",
        "electrode_voltages",
        "conductance",
        "junction_state",
        "network_conductance",
        "iterations",
        "edges",
        "inputs",
        "ground",
    )

    @property
    def time(self) -> np.ndarray:
        """Time (s) at the start of each recorded step, shape (S,)."""
        return self.dt * np.arange(self.iterations.shape[0])

    @property
    def electrodes(self) -> np.ndarray:
        """Inputs then grounds, shape (K + n_ground,)."""
        return np.concatenate([self.inputs, self.ground])

    def save(self, path: str | Path, provenance: dict | None = None) -> Path:
        """Write the run to ``path`` (.npz): every array, ``dt``, ``refactors``,
        ``electrodes`` and ``params_json`` (the provenance record, JSON).

        The file alone is enough to re-check Kirchhoff's law at every recorded step
        (:func:`nwnbook.model.laplacian.kcl_residual` with ``conductance`` and ``edges``).
        """
        path = npz_path(path)
        np.savez_compressed(
            path,
            **{name: getattr(self, name) for name in self._ARRAYS},
            electrodes=self.electrodes,
            dt=np.array(self.dt),
            refactors=np.array(self.refactors),
            params_json=np.array(json.dumps(provenance or {})),
        )
        return path

    @classmethod
    def load(cls, path: str | Path) -> tuple[SimulationResult, dict]:
        """Read a run written by :meth:`save`: the result and its provenance record."""
        with open_npz(path, "a simulation file") as f:
            missing = [k for k in (*cls._ARRAYS, "dt", "params_json") if k not in f]
            if missing:
                raise NwnbookError(
                    f"{path} is not an nwnbook simulation file (missing {', '.join(missing)})"
                )
            arrays = {name: f[name] for name in cls._ARRAYS}
            result = cls(dt=float(f["dt"]), refactors=int(f.get("refactors", 0)), **arrays)
            return result, json.loads(str(f["params_json"]))


def default_drive(
    n_steps: int, n_inputs: int, dt: float, seed: int = 0, amplitude: float = 0.5
) -> np.ndarray:
    """The default drive of ``nwnbook simulate``: seeded sinusoids, one per input electrode.

    Electrode ``j`` gets ``amplitude * sin(2 pi f_j t + phi_j)`` (V) with ``f_j`` ~
    U(0.1, 1) Hz and ``phi_j`` ~ U(0, 2 pi): a mixture that switches junctions on and off.

    Returns
    -------
    numpy.ndarray, shape (n_steps, n_inputs)
    """
    rng = np.random.default_rng(seed)
    freq = rng.uniform(0.1, 1.0, size=n_inputs)
    phase = rng.uniform(0.0, 2 * math.pi, size=n_inputs)
    t = dt * np.arange(n_steps)[:, None]
    return amplitude * np.sin(2 * math.pi * freq * t + phase)


def _copy_state(pc: NamedTuple | None) -> NamedTuple | None:
    """A preconditioner state whose arrays are copies (it is mutated in place as it runs)."""
    if pc is None:
        return None
    return type(pc)(*(np.copy(f) if isinstance(f, np.ndarray) else f for f in pc))


@dataclass(frozen=True)
class SimulatorState:
    """Everything a :class:`Simulator` carries from one step to the next, copied.

    Made by :meth:`Simulator.snapshot`; :meth:`Simulator.restore` puts it back, any
    number of times, so that several continuations (e.g. one closed loop per readout)
    start from the same state. A run from a restored state is bit-for-bit the run that
    would have followed the snapshot.

    Attributes
    ----------
    lam, g : numpy.ndarray, shape (E,)
        Junction states (V s) and conductances (S).
    v, v_probe : numpy.ndarray, shape (N,)
        Node voltages (V) of the last solve (the warm start) and of the probe.
    excess : numpy.ndarray, shape (2,)
        The refresh counter (PCG iterations beyond the baseline per solve since the last
        refresh) and the baseline (2, or for ``amg`` the first solve's count after a
        refresh; -1 until that solve).
    preconditioner : NamedTuple or None
        The preconditioner state (:mod:`nwnbook.model.preconditioners`).
    refactors, steps_done : int
    """

    lam: np.ndarray
    g: np.ndarray
    v: np.ndarray
    v_probe: np.ndarray
    excess: np.ndarray
    preconditioner: NamedTuple | None
    refactors: int
    steps_done: int


class Simulator:
    """A nanowire network with electrodes, its junction state and its solver state.

    Parameters
    ----------
    network : NanowireNetwork
    inputs : sequence of int
        Input electrode nodes (K); each gets its own voltage from the drive.
    ground : sequence of int
        Grounded nodes (0 V).
    dt : float
        Simulated time step (s).
    params : JunctionParams, optional
    solver : SolverOptions, optional
    lambda0 : numpy.ndarray, optional, shape (E,)
        Initial junction states (V s); default 0 (all off).
    """

    def __init__(
        self,
        network: NanowireNetwork,
        inputs,
        ground,
        dt: float,
        params: JunctionParams | None = None,
        solver: SolverOptions | None = None,
        lambda0: np.ndarray | None = None,
    ) -> None:
        self.network = network
        self.params = params or JunctionParams()
        self.solver = solver or SolverOptions()
        self.dt = check_real("dt", dt, low=0, low_open=True, unit="s")
        self.inputs, self.ground = check_electrodes(network.n_nodes, inputs, ground)
        self.electrodes = np.concatenate([self.inputs, self.ground])
        self.wiring = wiring(network.edges, network.n_nodes, self.inputs, self.ground)
        self.free = self.wiring.free
        self._par = self.params.constants()
        self.mode = self.solver.resolve(self.free.size)
        e = network.n_edges
        if lambda0 is None:
            self.lam = np.zeros(e)
        else:
            lam = np.array(lambda0, dtype=np.float64)
            if lam.shape != (e,) or not np.all(np.isfinite(lam)):
                raise NwnbookError(f"lambda0 must be a finite array of shape ({e},)")
            self.lam = np.clip(lam, -self.params.lambda_max, self.params.lambda_max)
        self.g = _conductances(self.lam, self._par)
        self.v = np.zeros(network.n_nodes)
        self.v_probe = np.zeros(network.n_nodes)
        self._work = np.zeros((6, self.free.size))
        self._changed = np.zeros(e, dtype=np.int64)
        self._step = np.zeros(e)
        self._refresh_cost = self.solver.refresh_cost(self.free.size)
        self._excess = np.zeros(2)
        self._pc: NamedTuple | None = None
        self.refactors = 0
        self.steps_done = 0

    # ------------------------------------------------------------------ solver
    def _refresh_preconditioner(self) -> None:
        net, opt = self.network, self.solver
        if self.mode == "jacobi" and self._pc is not None:
            return
        self._pc = preconditioners.build(
            self.mode,
            self.g,
            net.edges,
            net.n_nodes,
            self.free,
            lowrank_max=opt.lowrank_max,
            lowrank_tol=opt.lowrank_tol,
        )
        self._excess[0] = 0.0
        self._excess[1] = -1.0 if self.mode == "amg" else 2.0
        self.refactors += 1

    # ------------------------------------------------------------------ state
    def snapshot(self) -> SimulatorState:
        """A copy of the state the next step starts from (:class:`SimulatorState`)."""
        return SimulatorState(
            lam=self.lam.copy(),
            g=self.g.copy(),
            v=self.v.copy(),
            v_probe=self.v_probe.copy(),
            excess=self._excess.copy(),
            preconditioner=_copy_state(self._pc),
            refactors=self.refactors,
            steps_done=self.steps_done,
        )

    def restore(self, state: SimulatorState) -> None:
        """Continue from ``state`` (a snapshot of this simulator or one like it).

        Raises
        ------
        NwnbookError
            When the state belongs to a network of another size.
        """
        if state.lam.shape != self.lam.shape or state.v.shape != self.v.shape:
            raise NwnbookError(
                f"state of a network with {state.v.size} nodes and {state.lam.size} junctions "
                f"cannot be restored into one with {self.v.size} and {self.lam.size}"
            )
        self.lam[:] = state.lam
        self.g[:] = state.g
        self.v[:] = state.v
        self.v_probe[:] = state.v_probe
        self._excess[:] = state.excess
        self._pc = _copy_state(state.preconditioner)
        self.refactors = state.refactors
        self.steps_done = state.steps_done

    # ------------------------------------------------------------------ running
    def run(
        self,
        drive: np.ndarray,
        substeps: int = 1,
        record: Record | None = None,
        progress: bool = False,
        chunk: int = 200,
    ) -> SimulationResult:
        """Advance through ``drive`` (open loop).

        Parameters
        ----------
        drive : numpy.ndarray, shape (S_in, K)
            Input electrode voltages (V) per input value, finite.
        substeps : int
            Simulated steps per input value (>= 1); the run records ``S_in * substeps`` rows.
        record : Record, optional
            Default: all node voltages.
        progress : bool
            Show a tqdm progress bar.
        chunk : int
            Input values per compiled call (granularity of the progress bar).
        """
        drive = self._check_drive(drive)
        substeps = _check_substeps(substeps)
        rec = _Recorder(self, record or Record(), drive.shape[0] * substeps)
        bar = _progress(drive.shape[0], progress)
        for start in range(0, drive.shape[0], chunk):
            block = drive[start : start + chunk]
            self._advance(block, substeps, rec)
            bar.update(block.shape[0])
        bar.close()
        return rec.result(drive, substeps)

    def run_closed_loop(
        self,
        first: np.ndarray,
        n_inputs: int,
        feedback: Callable[[int, np.ndarray], np.ndarray],
        substeps: int = 1,
        record: Record | None = None,
        progress: bool = False,
    ) -> SimulationResult:
        """Advance ``n_inputs`` input values, each chosen from the previous readout.

        Parameters
        ----------
        first : numpy.ndarray, shape (K,)
            Electrode voltages (V) of the first input value.
        n_inputs : int
            Input values to run.
        feedback : callable
            ``feedback(k, readout) -> voltages (K,)`` where ``readout`` is the recorded
            node voltages of input value ``k``, shape (substeps, R); the result drives
            input value ``k + 1``.
        substeps, record, progress
            As in :meth:`run`.
        """
        n_inputs = _check_substeps(n_inputs, "n_inputs")
        substeps = _check_substeps(substeps)
        volts = self._check_drive(np.asarray(first, dtype=np.float64)[None, :])
        rec = _Recorder(self, record or Record(), n_inputs * substeps)
        drive = np.empty((n_inputs, self.inputs.size))
        bar = _progress(n_inputs, progress)
        for k in range(n_inputs):
            drive[k] = volts[0]
            self._advance(volts, substeps, rec)
            bar.update(1)
            if k + 1 < n_inputs:
                readout = rec.node_voltages[rec.row - substeps : rec.row]
                nxt = np.asarray(feedback(k, readout), dtype=np.float64)
                if nxt.shape != (self.inputs.size,) or not np.all(np.isfinite(nxt)):
                    raise NwnbookError(
                        f"feedback must return {self.inputs.size} finite voltages; at input "
                        f"value {k} it returned shape {nxt.shape}: {nxt.ravel()[:5]}"
                    )
                volts = nxt[None, :]
        bar.close()
        return rec.result(drive, substeps)

    def _check_drive(self, drive: np.ndarray) -> np.ndarray:
        d = np.asarray(drive, dtype=np.float64)
        k = self.inputs.size
        if d.ndim != 2 or d.shape[1] != k or d.shape[0] == 0:
            raise NwnbookError(f"drive must have shape (steps, {k}) for {k} inputs, got {d.shape}")
        if not np.all(np.isfinite(d)):
            bad = np.argwhere(~np.isfinite(d))[0]
            raise NwnbookError(f"drive must be finite; found {d[tuple(bad)]} at step {bad[0]}")
        if np.max(np.abs(d)) > _V_MAX:
            bad = np.unravel_index(np.argmax(np.abs(d)), d.shape)
            raise NwnbookError(
                f"drive voltages must lie in [-{_V_MAX:g}, {_V_MAX:g}] V; found {d[bad]:g} V "
                f"at step {bad[0]}"
            )
        return np.ascontiguousarray(d)

    def _advance(self, drive: np.ndarray, substeps: int, rec: _Recorder) -> None:
        total = drive.shape[0] * substeps
        s = 0
        stuck_at = -1
        if self._pc is None:
            self._refresh_preconditioner()
        state = LoopState(
            self.v,
            self.v_probe,
            self.lam,
            self.g,
            self._excess,
            self._work,
            self._changed,
            self._step,
        )
        settings = LoopSettings(
            dt=self.dt,
            vtol=self.solver.tolerance(self.free.size),
            max_iter=self.solver.max_iter,
            refresh_cost=float(self._refresh_cost),
            burst=np.inf if self.mode == "amg" else _MOVED_BURST * float(self._refresh_cost),
            refreshable=self.mode != "jacobi",
            want_probe=rec.want_probe,
        )
        while s < total:
            done, status = _run_steps(
                drive,
                substeps,
                s,
                rec.row,
                self._par,
                self.wiring,
                state,
                settings,
                self._pc,
                rec.arrays,
            )
            rec.row += done - s
            self.steps_done += done - s
            s = done
            if status == _NOT_CONVERGED and (self.mode == "jacobi" or stuck_at == s):
                raise RuntimeError(
                    f"PCG ({self.mode}) did not converge in {self.solver.max_iter} iterations "
                    f"at step {self.steps_done}; raise SolverOptions.max_iter"
                )
            stuck_at = s if status == _NOT_CONVERGED else -1
            if status != _DONE:
                self._refresh_preconditioner()


class LoopState(NamedTuple):
    """The simulator's mutable arrays as the compiled loop updates them."""

    v: np.ndarray
    """(N,) node voltages (V) of the last solve."""
    v_probe: np.ndarray
    """(N,) node voltages (V) of the network-conductance probe (inputs at 1 V)."""
    lam: np.ndarray
    """(E,) junction states (V s)."""
    g: np.ndarray
    """(E,) junction conductances (S)."""
    excess: np.ndarray
    """(2,) PCG iterations beyond the baseline per solve since the last refresh; the
    baseline (negative: set by the next solve)."""
    work: np.ndarray
    """(6, n_f) PCG scratch."""
    changed: np.ndarray
    """(E,) int64 scratch: the junctions whose state changed in the step."""
    step: np.ndarray
    """(E,) float64 scratch: junction voltages (V), then state changes (V s) of the step."""


class LoopSettings(NamedTuple):
    """Scalars of the compiled loop (from :class:`SolverOptions` and the record)."""

    dt: float
    """Simulated time step (s)."""
    vtol: float
    """Relative voltage tolerance of the solve."""
    max_iter: int
    """PCG iteration cap."""
    refresh_cost: float
    """Refresh cost in PCG iterations."""
    burst: float
    """Junctions moved in one step that ask for a refresh (inf: never)."""
    refreshable: bool
    """Whether the preconditioner is refreshed (not for Jacobi)."""
    want_probe: bool
    """Solve for the network conductance too."""


class RecordArrays(NamedTuple):
    """Preallocated record arrays the compiled loop writes row by row."""

    nodes: np.ndarray
    """(R,) recorded node indices."""
    node_voltages: np.ndarray
    """(S, R) V."""
    conductance: np.ndarray
    """(S, E) or (0, E) S."""
    junction_state: np.ndarray
    """(S, E) or (0, E) V s."""
    network_conductance: np.ndarray
    """(S,) or (0,) S."""
    iterations: np.ndarray
    """(S,) PCG iterations."""


_V_FLOOR = 1e-6  # V: smallest voltage scale of the solver tolerance
_V_MAX = 1e6  # V: largest drive voltage accepted (real devices use a few volts)
_DONE, _REFRESH, _NOT_CONVERGED = 0, 1, 2
"""Status codes of the compiled loop: finished; refresh the preconditioner; not converged."""


def _check_substeps(n: int, name: str = "substeps") -> int:
    return check_int(name, n, low=1)


def _progress(total: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, disable=not enabled, desc="simulate", unit="input", leave=False)


class _Recorder:
    """Preallocated record arrays for a run of ``rows`` simulated steps."""

    def __init__(self, sim: Simulator, record: Record, rows: int) -> None:
        n, e = sim.network.n_nodes, sim.network.n_edges
        if record.nodes is None:
            nodes = np.zeros(0, dtype=np.int64)
        elif isinstance(record.nodes, str):
            if record.nodes != "all":
                raise NwnbookError(
                    f"Record.nodes must be 'all', None or node indices, got {record.nodes!r}"
                )
            nodes = np.arange(n, dtype=np.int64)
        else:
            raw = np.asarray(record.nodes)
            integer = raw.size == 0 or np.issubdtype(raw.dtype, np.integer)
            if raw.ndim != 1 or not integer or (raw.size and (raw.min() < 0 or raw.max() >= n)):
                raise NwnbookError(
                    f"Record.nodes must be a sequence of node indices (integers) in "
                    f"[0, {n - 1}], got {record.nodes!r}"
                )
            nodes = raw.astype(np.int64)
        per_row = nodes.size + e * (record.conductance + record.junction_state) + 2
        check_memory(f"recording {rows:,} steps", 8.0 * rows * (per_row + sim.inputs.size))
        self.sim = sim
        self.nodes = nodes
        self.row = 0
        self.node_voltages = np.zeros((rows, nodes.size))
        self.conductance = np.zeros((rows if record.conductance else 0, e))
        self.junction_state = np.zeros((rows if record.junction_state else 0, e))
        self.network_conductance = np.zeros(rows if record.network_conductance else 0)
        self.want_probe = bool(record.network_conductance)
        self.iterations = np.zeros(rows, dtype=np.int64)
        self.arrays = RecordArrays(
            self.nodes,
            self.node_voltages,
            self.conductance,
            self.junction_state,
            self.network_conductance,
            self.iterations,
        )

    def result(self, drive: np.ndarray, substeps: int) -> SimulationResult:
        return SimulationResult(
            dt=self.sim.dt,
            recorded_nodes=self.nodes,
            node_voltages=self.node_voltages,
            electrode_voltages=np.repeat(drive, substeps, axis=0),
            conductance=self.conductance,
            junction_state=self.junction_state,
            network_conductance=self.network_conductance,
            iterations=self.iterations,
            refactors=self.sim.refactors,
            edges=self.sim.network.edges,
            inputs=self.sim.inputs,
            ground=self.sim.ground,
        )


@numba.njit(cache=True)
def _conductances(lam, par):  # pragma: no cover - compiled
    out = np.empty_like(lam)
    for k in range(lam.size):
        out[k] = g_scalar(lam[k], par)
    return out


@numba.njit(cache=True)
def _run_steps(drive, substeps, s0, row0, par, w, st, opt, pc, rec):  # pragma: no cover
    """Simulated steps ``s0 ..`` of ``drive`` (held ``substeps`` each); returns (next step, status).

    ``par`` are the junction constants, ``w`` the :class:`~nwnbook.model.laplacian.Wiring`,
    ``st`` the :class:`LoopState`, ``opt`` the :class:`LoopSettings`, ``pc`` the
    preconditioner state and ``rec`` the :class:`RecordArrays` (rows from ``row0``).
    Stops early with status 1 when the preconditioner asks for a refresh before a step
    (:func:`nwnbook.model.preconditioners.prepare`) or once the iterations beyond the
    baseline ``excess[1]`` per step (2; ``amg``: the first solve's after a refresh),
    summed in ``excess[0]`` since the last refresh, reach ``refresh_cost``, or once a
    step moves ``burst`` junctions by more than ``_MOVED_REL``; and
    with status 2, before touching the state, when a solve hits ``max_iter``.
    """
    v, v_probe, lam, g, excess, work = st.v, st.v_probe, st.lam, st.g, st.excess, st.work
    changed, step = st.changed, st.step
    ea, eb, inputs, ground = w.ea, w.eb, w.inputs, w.ground
    total = drive.shape[0] * substeps
    n_in = inputs.size
    for s in range(s0, total):
        row = row0 + s - s0
        volts = drive[s // substeps]
        # Voltage scale of the error tolerance: the larger of this step's and the
        # previous step's electrode voltages (the warm start's magnitude), at least 1 uV,
        # so that a drive passing through 0 V does not ask for an error of ~0 V.
        scale = _V_FLOOR
        for k in range(n_in):
            if abs(v[inputs[k]]) > scale:
                scale = abs(v[inputs[k]])
            v[inputs[k]] = volts[k]
            if abs(volts[k]) > scale:
                scale = abs(volts[k])
        for k in range(ground.size):
            v[ground[k]] = 0.0
        if preconditioners.prepare(pc, g, w.fa, w.fb) != 0:
            return s, _REFRESH
        its = pcg_solve(v, g, w, pc, opt.vtol * scale, opt.max_iter, work)
        if its < 0:
            return s, _NOT_CONVERGED
        if opt.want_probe:
            for k in range(n_in):
                v_probe[inputs[k]] = 1.0
            for k in range(ground.size):
                v_probe[ground[k]] = 0.0
            pits = pcg_solve(v_probe, g, w, pc, opt.vtol, opt.max_iter, work)
            if pits < 0:
                return s, _NOT_CONVERGED
            current = 0.0
            for k in range(g.size):
                current += (
                    g[k] * (v_probe[ea[k]] - v_probe[eb[k]]) * _ground_sign(ea[k], eb[k], ground)
                )
            rec.network_conductance[row] = current
        rec.iterations[row] = its
        for k in range(rec.nodes.size):
            rec.node_voltages[row, k] = v[rec.nodes[k]]
        if rec.conductance.shape[0] > 0:
            rec.conductance[row, :] = g
        # Branch-free passes over the junctions: voltages (a gather); every state (a
        # loop the compiler vectorises); the list of changed states (x - y == 0 exactly
        # when x == y for finite IEEE numbers); then only their conductances.
        for k in range(g.size):
            step[k] = v[ea[k]] - v[eb[k]]
        for k in range(g.size):
            new = step_scalar(lam[k], step[k], opt.dt, par)
            step[k] = new - lam[k]
            lam[k] = new
        n_changed = 0
        for k in range(g.size):
            changed[n_changed] = k
            n_changed += step[k] != 0.0
        moved = 0
        for c in range(n_changed):
            k = changed[c]
            gk = g_scalar(lam[k], par)
            moved += abs(gk - g[k]) > _MOVED_REL * g[k]
            g[k] = gk
        if rec.junction_state.shape[0] > 0:
            rec.junction_state[row, :] = lam
        if opt.refreshable:
            if excess[1] < 0.0:
                excess[1] = max(its, 1)
            if its > excess[1]:
                excess[0] += its - excess[1]
            if excess[0] >= opt.refresh_cost or moved >= opt.burst:
                return s + 1, _REFRESH
    return total, _DONE


@numba.njit(cache=True, inline="always")
def _ground_sign(a, b, ground):  # pragma: no cover - compiled
    """+1 if edge (a, b) ends at a ground node b, -1 if it starts at one, else 0."""
    for k in range(ground.size):
        if b == ground[k]:
            return 1.0
        if a == ground[k]:
            return -1.0
    return 0.0


def simulate(
    network: NanowireNetwork,
    drive: np.ndarray,
    inputs,
    ground,
    dt: float,
    substeps: int = 1,
    params: JunctionParams | None = None,
    solver: SolverOptions | None = None,
    record: Record | None = None,
    progress: bool = False,
) -> SimulationResult:
    """Run ``drive`` (S_in, K) on a fresh network (all junctions off); see :class:`Simulator`."""
    sim = Simulator(network, inputs, ground, dt, params=params, solver=solver)
    return sim.run(drive, substeps=substeps, record=record, progress=progress)
