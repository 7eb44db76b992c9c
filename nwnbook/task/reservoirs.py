"""What a run drives: the nanowire network (non-VN, VN) or a software baseline (ESN, NVAR).

Every method turns the normalised inputs into one feature row per input value and can
run a closed loop in which each next input is the readout's prediction from the last
row; the experiment (:mod:`nwnbook.task.experiment`) does the rest the same way for all
of them: the series, the normalisation, teacher forcing, the ridge readout with its skip
connection, the divergence rule and the metrics.

==========  ===================================  ===========================================
method      reservoir                            features of input ``m``
==========  ===================================  ===========================================
``nonvn``   nanowire network (paper)             free-node voltages (V), one step
``vn``      nanowire network (paper)             readout-node voltages at ``n_virtual``
                                                 sub-steps (virtual nodes)
``esn``     echo state network                   ``esn_units`` tanh states
            (:mod:`nwnbook.model.esn`)
``nvar``    NG-RC, linear + quadratic            1, ``nvar_delays`` delayed inputs and
            (:mod:`nwnbook.model.nvar`)          their degree-2 monomials
``nvar3``   NG-RC, linear + cubic                the same with degree-3 monomials
==========  ===================================  ===========================================

A reservoir is built from a run's configuration by :func:`make_reservoir`; its
:meth:`~Reservoir.snapshot` after teacher forcing lets several readouts run their own
closed loops from the same state (:func:`nwnbook.task.experiment.run_ridges`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Protocol

import numpy as np

from ..model import JunctionParams, NanowireNetwork, Record, Simulator, SolverOptions
from ..model.electrodes import choose_electrodes, free_nodes
from ..model.esn import make_esn
from ..model.network import paper_network
from ..model.nvar import Nvar
from .inputs import InputScheme, make_input_map
from .readout import select_readout_nodes, vn_features
from .selection import input_hops, select_columns

if TYPE_CHECKING:
    from .experiment import ExperimentConfig

__all__ = [
    "EchoStateReservoir",
    "NanowireReservoir",
    "NvarReservoir",
    "Reservoir",
    "make_reservoir",
]

Predict = Callable[[np.ndarray], float]
"""The readout in the loop: the feature row of the last input -> the next input (it
raises to stop the loop, as the divergence rule does)."""


class Reservoir(Protocol):
    """The interface every method's reservoir offers the experiment."""

    def teacher(self, u: np.ndarray) -> np.ndarray:
        """Drive with the teacher-forced inputs ``u`` (shape (M,)); their feature rows,
        shape (M, F)."""

    def choose_features(self, features: np.ndarray, residual: np.ndarray) -> slice | np.ndarray:
        """The feature columns the readout uses, from the training rows ``features``
        (shape (N, F)) and the readout's residual targets (shape (N,)): ``slice(None)``
        for all of them, or column indices (a non-VN readout subset); the closed loop
        then gives only those columns."""

    def closed_loop(self, first: float, horizon: int, predict: Predict) -> None:
        """Drive with ``first``, then ``horizon - 1`` times with ``predict`` of the
        features of the input before."""

    def snapshot(self) -> object:
        """The state after the last input (restored by :meth:`restore`)."""

    def restore(self, snapshot: object) -> None:
        """Return to a :meth:`snapshot` (and forget any closed loop run since)."""

    def info(self) -> dict:
        """JSON-ready facts about the realisation and the work done."""


class NanowireReservoir:
    """The paper's nanowire network: electrodes, readout nodes, input map and simulator
    of a run (non-VN: every free node, or ``nonvn_nodes`` of them chosen by
    ``nonvn_select`` from the teacher-forced run, once per input; VN: ``n_readout``
    nodes at ``n_virtual`` sub-steps)."""

    def __init__(
        self,
        c: ExperimentConfig,
        network: NanowireNetwork | None = None,
        params: JunctionParams | None = None,
        solver: SolverOptions | None = None,
        progress: bool = False,
    ) -> None:
        net = network or paper_network(c.network_seed, n_nodes=c.n_nodes)
        inputs, ground = choose_electrodes(net.n_nodes, c.n_inputs, c.electrode_seed, c.n_ground)
        free = free_nodes(net.n_nodes, inputs, ground)
        if c.method == "vn":
            nodes = select_readout_nodes(free, c.n_readout, seed=c.electrode_seed)
        else:  # non-VN: the teacher-forced run records every free node (choose_features)
            nodes = free
        self.subset = (c.method, c.nonvn_select, c.nonvn_nodes, c.electrode_seed)
        self.mean_hops: float | None = None  # of a chosen non-VN subset
        self.network, self.inputs, self.ground, self.nodes = net, inputs, ground, nodes
        self.input_map = make_input_map(
            InputScheme(c.scheme, c.alpha, c.normalisation), c.n_inputs, c.weight_seed
        )
        self.substeps = c.substeps
        self.sim = Simulator(net, inputs, ground, c.sim_dt, params=params, solver=solver)
        self.record = Record(nodes=tuple(int(k) for k in nodes))
        self.progress = progress
        self.teacher_run = None
        self.closed_run = None

    def teacher(self, u: np.ndarray) -> np.ndarray:
        self.teacher_run = self.sim.run(
            self.input_map.voltages(u),
            substeps=self.substeps,
            record=self.record,
            progress=self.progress,
        )
        return vn_features(self.teacher_run.node_voltages, self.substeps)

    def choose_features(self, features: np.ndarray, residual: np.ndarray) -> slice | np.ndarray:
        method, criterion, k, seed = self.subset
        if method != "nonvn" or k is None:  # VN's own readout nodes, or every free node
            return slice(None)
        hops = input_hops(self.network, self.inputs)[self.nodes]
        columns = select_columns(criterion, k, features, residual, hops, seed)
        self.nodes, self.mean_hops = self.nodes[columns], float(hops[columns].mean())
        self.record = Record(nodes=tuple(int(n) for n in self.nodes))
        return columns

    def closed_loop(self, first: float, horizon: int, predict: Predict) -> None:
        def feedback(k: int, voltages: np.ndarray) -> np.ndarray:
            return self.input_map.voltages(predict(vn_features(voltages, self.substeps)[0]))

        self.closed_run = self.sim.run_closed_loop(
            self.input_map.voltages(first),
            horizon,
            feedback,
            substeps=self.substeps,
            record=self.record,
            progress=self.progress,
        )

    def snapshot(self) -> object:
        return self.sim.snapshot()

    def restore(self, snapshot: object) -> None:
        self.sim.restore(snapshot)
        self.closed_run = None

    def info(self) -> dict:
        runs = [r for r in (self.teacher_run, self.closed_run) if r is not None]
        iterations = np.concatenate([r.iterations for r in runs]) if runs else np.array([])
        sim = self.sim
        return {
            "network": self.network.summary(),
            "inputs": self.inputs.tolist(),
            "ground": self.ground.tolist(),
            "readout_nodes": int(self.nodes.size),
            **(
                {}
                if self.mean_hops is None
                else {"readout_mean_hops": self.mean_hops, "readout_node_ids": self.nodes.tolist()}
            ),
            "input_weights": self.input_map.weights.tolist(),
            "input_bias": self.input_map.bias.tolist(),
            "simulated_steps": int(sim.steps_done),
            "solver": sim.mode,
            "mean_pcg_iterations": float(iterations.mean()) if iterations.size else 0.0,
            "on_fraction_end": float(np.mean(np.abs(sim.lam) >= sim.params.lambda_crit)),
        }


class EchoStateReservoir:
    """An echo state network of ``esn_units`` units (:func:`nwnbook.model.esn.make_esn`):
    ``W`` from ``network_seed``, input weights (scaled by ``alpha``) and biases from
    ``weight_seed``."""

    def __init__(self, c: ExperimentConfig) -> None:
        self.esn = make_esn(
            units=c.esn_units,
            spectral_radius=c.esn_radius,
            density=c.esn_density,
            input_scaling=c.alpha,
            bias_scaling=c.esn_bias,
            leak=c.esn_leak,
            seed=c.network_seed,
            input_seed=c.weight_seed,
        )
        self.x = np.zeros(self.esn.units)
        self.steps = 0

    def teacher(self, u: np.ndarray) -> np.ndarray:
        states = self.esn.run(u, self.x)
        self.x = states[-1].copy()
        self.steps += len(u)
        return states

    def choose_features(self, features: np.ndarray, residual: np.ndarray) -> slice | np.ndarray:
        return slice(None)

    def closed_loop(self, first: float, horizon: int, predict: Predict) -> None:
        x, u = self.x, first
        for k in range(horizon):
            x = self.esn.step(x, u)
            self.steps += 1
            if k + 1 < horizon:
                u = predict(x)

    def snapshot(self) -> object:
        return self.x.copy(), self.steps

    def restore(self, snapshot: object) -> None:
        x, self.steps = snapshot
        self.x = x.copy()

    def info(self) -> dict:
        return {
            "readout_nodes": self.esn.units,
            "recurrent_weights": int(self.esn.w.nnz),
            "simulated_steps": self.steps,
            "solver": "esn",
        }


class NvarReservoir:
    """An NG-RC feature map (:class:`nwnbook.model.nvar.Nvar`) of ``nvar_delays`` inputs
    ``nvar_stride`` apart, degree 2 (``nvar``) or 3 (``nvar3``). It has no random part:
    its realisations differ only in their windows of the series. Inputs before the first
    teacher-forced one count as 0 (they fall inside the washout)."""

    def __init__(self, c: ExperimentConfig) -> None:
        self.nvar = Nvar(c.nvar_delays, c.nvar_stride, c.nvar_order)
        self.past = np.zeros(self.nvar.history)
        self.steps = 0

    def teacher(self, u: np.ndarray) -> np.ndarray:
        padded = np.concatenate([self.past, np.asarray(u, dtype=float)])
        self.past = padded[padded.size - self.nvar.history :]
        self.steps += len(u)
        return self.nvar.features(padded)

    def choose_features(self, features: np.ndarray, residual: np.ndarray) -> slice | np.ndarray:
        return slice(None)

    def closed_loop(self, first: float, horizon: int, predict: Predict) -> None:
        window = np.concatenate([self.past, [first]])
        for k in range(horizon):
            self.steps += 1
            if k + 1 < horizon:
                nxt = predict(self.nvar.step(window))
                window = np.concatenate([window[1:], [nxt]])

    def snapshot(self) -> object:
        return self.past.copy(), self.steps

    def restore(self, snapshot: object) -> None:
        past, self.steps = snapshot
        self.past = past.copy()

    def info(self) -> dict:
        return {
            "readout_nodes": self.nvar.n_features,
            "simulated_steps": self.steps,
            "solver": f"nvar{self.nvar.order}",
        }


def make_reservoir(
    c: ExperimentConfig,
    network: NanowireNetwork | None = None,
    params: JunctionParams | None = None,
    solver: SolverOptions | None = None,
    progress: bool = False,
) -> Reservoir:
    """The reservoir of ``c.method`` (``network``, ``params``, ``solver`` and the
    simulator's tqdm bars, ``progress``, apply to the nanowire methods only)."""
    if c.method == "esn":
        return EchoStateReservoir(c)
    if c.method in ("nvar", "nvar3"):
        return NvarReservoir(c)
    return NanowireReservoir(c, network, params, solver, progress)
