"""One run of the paper's experiment: drive, washout, teacher-forced training, autonomy.

Data flow (paper sections 2.2–2.5)::

    network + electrodes --+
    Mackey–Glass y -> u ---+-> electrode voltages -> Simulator -> readout voltages
                                                                      |
    features (non-VN or VN) -> ridge with skip (Eq. 3-4) -> y_hat -> metrics
                 ^                                            |
                 +------------- closed loop: u = y_hat -------+

Indexing: the teacher-forced inputs are ``u_0 .. u_{M-1}`` (``M = washout + t_train + 1``);
the features ``r_m`` of input ``m`` predict ``u_{m+1} = W r_m + u_m``. The first
``washout`` inputs only settle the reservoir; the ``t_train`` pairs after them train the
readout. The prediction made from the last teacher-forced input is the first autonomous
value (``y_true[0] = y_M``); after it every input is the previous prediction, with no
access to the true signal. Metrics are computed in the units of the raw series
(NRMSE is invariant to the affine normalisation).

A run whose prediction becomes non-finite or leaves ``|u| <= divergence_bound *
max|u_train|`` is stopped and marked ``diverged`` (step ``diverged_at``); the metrics of
every window that contains that step take the worst values (:data:`NRMSE_DIVERGED`,
:data:`nwnbook.metrics.JS_MAX`), windows that end before it are scored as they are
(``diverged_100`` says whether the T = 100 window is hit), and the rest of the trajectory
holds the last accepted prediction, so no NaN reaches a table, a plot or Optuna.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from .circuit import choose_electrodes
from .inputs import InputScheme, Normaliser, make_input_map
from .junction import JunctionParams
from .mackey_glass import MackeyGlass, lyapunov_exponent, mackey_glass
from .metrics import JS_MAX, floors, js_distance, nrmse, valid_prediction_time
from .network import NanowireNetwork, paper_network
from .readout import fit_ridge, select_readout_nodes, vn_features
from .simulate import Record, Simulator, SolverOptions

__all__ = [
    "DEFAULTS",
    "NRMSE_DIVERGED",
    "PAPER_PRESETS",
    "ExperimentConfig",
    "ExperimentResult",
    "preset",
    "run_experiment",
]

METHODS = ("nonvn", "vn")
HEADLINE_METRICS = (
    "accuracy_100",
    "floor_mean_accuracy_100",
    "floor_last_value_accuracy_100",
    "train_accuracy",
    "nrmse_500",
    "js_500",
    "js_500_calibration",
    "valid_steps",
)
"""The metrics a report shows first (all are in ``ExperimentResult.metrics``)."""
NRMSE_DIVERGED = 2.0
"""NRMSE given to a diverged run: above any bounded prediction's (|u| <= 2 max|u_train|)."""

_CALIBRATION_OFFSET = 3000  # steps between the true window and the unrelated true window


@dataclass(frozen=True)
class ExperimentConfig:
    """Everything that defines one run (units in the field docs).

    Parameters
    ----------
    method : {"nonvn", "vn"}
    tau : int
        Mackey–Glass delay (18 or 21 in the paper).
    alpha : float
        Input amplitude (V per unit of normalised u).
    ridge : float
        Ridge regularisation ``lambda``.
    t_train : int
        Teacher-forced training pairs.
    dt : float
        non-VN simulated step (s) per input value (the reference code's 0.05 s).
    period : float
        VN input period ``T`` (s); simulated in ``n_virtual`` sub-steps of ``T / n_virtual``.
    n_virtual : int
        Virtual nodes per readout node (20 in the paper).
    n_readout : int
        VN readout nodes ``N_r,VN`` (chosen, seeded, among the free nodes).
    nonvn_nodes : int or None
        non-VN readout nodes (a seeded choice among the free nodes, as for VN); ``None``
        (default): every free node, as in the paper. The paper names readout selection
        for non-VN as an open question.
    scheme, normalisation : str
        See :mod:`nwnbook.inputs`.
    washout : int
        Reservoir washout (input values) before training; not stated in the paper.
    horizon : int
        Autonomous steps (>= 500 for the long-horizon metrics).
    n_nodes, n_inputs : int
        Network size and input electrodes (500 and 25).
    network_seed, electrode_seed, weight_seed : int
        Seeds of the wire drop, of the electrode and readout-node choice, and of the
        input weights and biases.
    bias : bool
        Unpenalised readout intercept (the paper's Eq. 3 has none).
    divergence_bound : float
        Autonomy stops when ``|u|`` exceeds this multiple of ``max |u_train|``.
    vpt_threshold : float
        Error (fraction of the true range) that ends the valid prediction time.
    """

    method: str = "nonvn"
    tau: int = 18
    alpha: float = 0.5
    ridge: float = 1e-5
    t_train: int = 5000
    dt: float = 0.05
    period: float = 0.05
    n_virtual: int = 20
    n_readout: int = 450
    nonvn_nodes: int | None = None
    scheme: str = "weighted"
    normalisation: str = "centred"
    washout: int = 200
    horizon: int = 500
    n_nodes: int = 500
    n_inputs: int = 25
    network_seed: int = 0
    electrode_seed: int = 0
    weight_seed: int = 0
    bias: bool = False
    divergence_bound: float = 2.0
    vpt_threshold: float = 0.2

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {self.method!r}")
        ints = {
            "tau": 1,
            "t_train": 10,
            "n_virtual": 1,
            "n_readout": 1,
            "washout": 0,
            "horizon": 10,
            "n_nodes": 10,
            "n_inputs": 1,
            "network_seed": 0,
            "electrode_seed": 0,
            "weight_seed": 0,
        }
        for name, low in ints.items():
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
        positive = {"dt": 10.0, "period": 10.0, "divergence_bound": 1e6, "vpt_threshold": 10.0}
        for name, high in positive.items():
            value = getattr(self, name)
            if not (math.isfinite(value) and 0 < value <= high):
                raise ValueError(f"{name} must lie in (0, {high}], got {value!r}")
        if not (math.isfinite(self.ridge) and self.ridge >= 0):
            raise ValueError(f"ridge must be a finite number >= 0, got {self.ridge!r}")
        InputScheme(self.scheme, self.alpha, self.normalisation)  # validates those three
        free = self.n_nodes - self.n_inputs - 1
        if self.nonvn_nodes is not None and (
            isinstance(self.nonvn_nodes, bool)
            or not isinstance(self.nonvn_nodes, (int, np.integer))
            or not 1 <= self.nonvn_nodes <= free
        ):
            raise ValueError(
                f"nonvn_nodes must be None or an integer in [1, {free}], got {self.nonvn_nodes!r}"
            )
        if self.method == "vn" and self.n_readout > free:
            raise ValueError(
                f"n_readout must lie in [1, {free}] (nodes that are neither input nor ground), "
                f"got {self.n_readout}"
            )

    @property
    def substeps(self) -> int:
        """Simulated steps per input value: 1 (non-VN) or ``n_virtual`` (VN)."""
        return self.n_virtual if self.method == "vn" else 1

    @property
    def sim_dt(self) -> float:
        """Simulated time step (s)."""
        return self.period / self.n_virtual if self.method == "vn" else self.dt

    def with_seed(self, seed: int) -> ExperimentConfig:
        """The same configuration on realisation ``seed`` (network, electrodes, weights)."""
        return replace(self, network_seed=seed, electrode_seed=seed, weight_seed=seed)

    def to_dict(self) -> dict:
        """Plain dictionary (JSON)."""
        return asdict(self)


# The paper's representative hyperparameters (section 2.5). They were found for the
# paper's own input scaling, which is not fully specified; kept as presets.
PAPER_PRESETS: dict[tuple[str, int], ExperimentConfig] = {
    ("nonvn", 18): ExperimentConfig("nonvn", 18, alpha=0.094, ridge=2.1e-4, t_train=32616),
    ("nonvn", 21): ExperimentConfig("nonvn", 21, alpha=0.284, ridge=3.1e-8, t_train=23634),
    ("vn", 18): ExperimentConfig(
        "vn", 18, alpha=3.094, ridge=7.29e-5, t_train=1000, period=20 * 2.875e-3, n_readout=452
    ),
    ("vn", 21): ExperimentConfig(
        "vn", 21, alpha=1.794, ridge=1.99e-3, t_train=1000, period=20 * 5.691e-3, n_readout=470
    ),
}
"""Paper section 2.5 (VN period T = 20 x dt with dt = 2.875 ms and 5.691 ms)."""

DEFAULTS: dict[tuple[str, int], ExperimentConfig] = {
    ("nonvn", 18): ExperimentConfig("nonvn", 18, alpha=0.5, ridge=1e-5, t_train=5000),
    ("nonvn", 21): ExperimentConfig("nonvn", 21, alpha=1.0, ridge=1e-5, t_train=5000),
    ("vn", 18): ExperimentConfig(
        "vn", 18, alpha=1.0, ridge=1e-5, t_train=3000, period=0.05, n_readout=450
    ),
    ("vn", 21): ExperimentConfig(
        "vn", 21, alpha=1.0, ridge=1e-3, t_train=3000, period=0.1, n_readout=450
    ),
}
"""Defaults of ``nwnbook predict``: the best mean accuracy (T = 100) of small grids per
(method, tau) on exploration seeds 100-102, weighted centred input
(``studies/explore_defaults.py``, 2026-12-14). On those seeds: non-VN 0.874 / 0.859 at
tau 18 / 21 (t_train 5,000); VN 0.849 / 0.825 with the paper's t_train = 1,000 and
0.903 / 0.849 with t_train = 3,000, which the VN defaults therefore use (a departure
from the paper's fixed 1,000: 20 x 450 = 9,000 features from 1,000 samples). Reported
numbers use other seeds."""


def preset(method: str, tau: int, which: str = "default") -> ExperimentConfig:
    """``which = "default"`` (:data:`DEFAULTS`) or ``"paper"`` (:data:`PAPER_PRESETS`)."""
    table = {"default": DEFAULTS, "paper": PAPER_PRESETS}.get(which)
    if table is None:
        raise ValueError(f"preset must be 'default' or 'paper', got {which!r}")
    if (method, tau) not in table:
        raise ValueError(
            f"no preset for method={method!r}, tau={tau!r} (methods {METHODS}, tau 18 or 21)"
        )
    return table[(method, tau)]


@dataclass
class ExperimentResult:
    """Metrics and trajectories of one run (raw Mackey–Glass units).

    Attributes
    ----------
    config : ExperimentConfig
    metrics : dict
        ``accuracy_100``, ``nrmse_100``, ``nrmse_500``, ``js_500``, ``train_accuracy``,
        ``train_nrmse``, floors, valid prediction time, ``diverged`` ...
    y_true, y_pred : numpy.ndarray, shape (horizon,)
        The autonomous window, from the first closed-loop value.
    y_train_true, y_train_pred : numpy.ndarray, shape (t_train,)
        Teacher-forced one-step predictions.
    info : dict
        Electrodes, readout nodes, network summary, solver statistics, wall time.
    """

    config: ExperimentConfig
    metrics: dict
    y_true: np.ndarray
    y_pred: np.ndarray
    y_train_true: np.ndarray
    y_train_pred: np.ndarray
    info: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        """Configuration, metrics and info as a JSON-ready dict."""
        return {"config": self.config.to_dict(), "metrics": self.metrics, "info": self.info}

    def save(self, path: str | Path, provenance: dict | None = None) -> Path:
        """Write the trajectories and the JSON record to ``path`` (.npz)."""
        path = Path(path)
        record = {**self.to_json(), "provenance": provenance or {}}
        np.savez_compressed(
            path,
            y_true=self.y_true,
            y_pred=self.y_pred,
            y_train_true=self.y_train_true,
            y_train_pred=self.y_train_pred,
            result_json=np.array(json.dumps(record)),
        )
        return path


class _Diverged(Exception):
    pass


def run_experiment(
    config: ExperimentConfig,
    network: NanowireNetwork | None = None,
    solver: SolverOptions | None = None,
    params: JunctionParams | None = None,
    progress: bool = False,
) -> ExperimentResult:
    """Run ``config`` once: washout, teacher-forced training, closed-loop prediction, metrics.

    Parameters
    ----------
    config : ExperimentConfig
    network : NanowireNetwork, optional
        Use this network instead of ``paper_network(config.network_seed, config.n_nodes)``.
    solver, params : optional
        Simulator options and junction constants.
    progress : bool
        tqdm bars for the teacher-forced and the autonomous runs.
    """
    c = config
    t_start = time.perf_counter()
    net = network or paper_network(c.network_seed, n_nodes=c.n_nodes)
    inputs, ground = choose_electrodes(net.n_nodes, c.n_inputs, c.electrode_seed)
    free = np.setdiff1d(np.arange(net.n_nodes), np.concatenate([inputs, ground]))
    if c.method == "vn":
        nodes = select_readout_nodes(free, c.n_readout, seed=c.electrode_seed)
    elif c.nonvn_nodes is not None:
        nodes = select_readout_nodes(free, c.nonvn_nodes, seed=c.electrode_seed)
    else:
        nodes = free
    imap = make_input_map(
        InputScheme(c.scheme, c.alpha, c.normalisation), c.n_inputs, c.weight_seed
    )
    m_total = c.washout + c.t_train + 1
    series = mackey_glass(
        m_total + c.horizon + _CALIBRATION_OFFSET + c.horizon, MackeyGlass(tau=c.tau)
    )
    y = series.raw
    norm = Normaliser.fit(y[:m_total], c.normalisation)
    u = norm.forward(y)

    sim = Simulator(net, inputs, ground, c.sim_dt, params=params, solver=solver)
    record = Record(nodes=tuple(int(k) for k in nodes))
    teacher = sim.run(
        imap.voltages(u[:m_total]), substeps=c.substeps, record=record, progress=progress
    )

    def features(voltages: np.ndarray) -> np.ndarray:
        return vn_features(voltages, c.substeps)

    feats = features(teacher.node_voltages)
    rows = slice(c.washout, m_total - 1)
    readout = fit_ridge(feats[rows], u[c.washout + 1 : m_total], u[rows], c.ridge, bias=c.bias)
    train_pred_u = readout.predict(feats[rows], u[rows])

    bound = c.divergence_bound * float(np.max(np.abs(u[:m_total])))
    preds = [float(readout.predict(feats[m_total - 1], u[m_total - 1]))]
    diverged_at = None if (math.isfinite(preds[0]) and abs(preds[0]) <= bound) else 0

    def feedback(k: int, voltages: np.ndarray) -> np.ndarray:
        nxt = float(readout.predict(features(voltages)[0], preds[-1]))
        if not (math.isfinite(nxt) and abs(nxt) <= bound):
            raise _Diverged
        preds.append(nxt)
        return imap.voltages(nxt)

    closed = None
    if diverged_at is None:
        try:
            closed = sim.run_closed_loop(
                imap.voltages(preds[0]),
                c.horizon,
                feedback,
                substeps=c.substeps,
                record=record,
                progress=progress,
            )
        except _Diverged:
            diverged_at = len(preds)
    if diverged_at is not None:
        last = preds[-1] if (math.isfinite(preds[-1]) and abs(preds[-1]) <= bound) else 0.0
        preds = preds[:diverged_at] + [last] * (c.horizon - diverged_at)
    y_pred = norm.inverse(np.array(preds[: c.horizon]))
    y_true = y[m_total : m_total + c.horizon]
    y_other = y[m_total + c.horizon + _CALIBRATION_OFFSET :][: c.horizon]
    y_train_true = y[c.washout + 1 : m_total]
    y_train_pred = norm.inverse(train_pred_u)

    metrics = _metrics(
        c,
        y_true,
        y_pred,
        y_other,
        y_train_true,
        y_train_pred,
        train_mean=float(y[:m_total].mean()),
        last_value=float(y[m_total - 1]),
        diverged_at=diverged_at,
    )
    iterations = np.concatenate(
        [teacher.iterations, closed.iterations if closed is not None else []]
    )
    info = {
        "network": net.summary(),
        "inputs": inputs.tolist(),
        "ground": ground.tolist(),
        "readout_nodes": int(nodes.size),
        "n_features": int(feats.shape[1]),
        "ridge_solver": readout.solver,
        "input_weights": imap.weights.tolist(),
        "input_bias": imap.bias.tolist(),
        "normaliser": {"mean": norm.mean, "scale": norm.scale},
        "mg_mean": series.mean,
        "simulated_steps": int(sim.steps_done),
        "solver": sim.mode,
        "mean_pcg_iterations": float(iterations.mean()) if iterations.size else 0.0,
        "on_fraction_end": float(np.mean(np.abs(sim.lam) >= sim.params.lambda_crit)),
        "wall_s": time.perf_counter() - t_start,
    }
    return ExperimentResult(c, metrics, y_true, y_pred, y_train_true, y_train_pred, info)


def _metrics(
    c, y_true, y_pred, y_other, y_train_true, y_train_pred, train_mean, last_value, diverged_at
) -> dict:
    diverged = diverged_at is not None
    out: dict = {"diverged": diverged, "diverged_at": diverged_at}
    for n in (100, 500):
        if n > c.horizon:
            continue
        t, p = y_true[:n], y_pred[:n]
        # A run that diverges after the window was still bounded inside it.
        hit = diverged and diverged_at < n
        out[f"diverged_{n}"] = hit
        value = NRMSE_DIVERGED if hit else nrmse(t, p)
        out[f"nrmse_{n}"] = value
        out[f"accuracy_{n}"] = 1.0 - value
        fl = floors(t, train_mean, last_value)
        out[f"floor_mean_accuracy_{n}"] = fl["mean"]
        out[f"floor_last_value_accuracy_{n}"] = fl["last_value"]
    if c.horizon >= 500:
        inside = diverged and diverged_at < 500
        out["js_500"] = JS_MAX if inside else js_distance(y_true[:500], y_pred[:500])
        out["js_500_calibration"] = js_distance(y_true[:500], y_other[:500])
    out["train_nrmse"] = nrmse(y_train_true, y_train_pred)
    out["train_accuracy"] = 1.0 - out["train_nrmse"]
    vpt = valid_prediction_time(y_true, y_pred, c.vpt_threshold)
    if diverged:
        vpt = min(vpt, diverged_at)
    lyap = _lyapunov(c.tau)
    out["valid_steps"] = vpt
    out["valid_lyapunov_times"] = vpt * lyap
    out["lyapunov_exponent"] = lyap
    return out


_LYAPUNOV_CACHE: dict[int, float] = {}


def _lyapunov(tau: int) -> float:
    if tau not in _LYAPUNOV_CACHE:
        _LYAPUNOV_CACHE[tau] = lyapunov_exponent(MackeyGlass(tau=tau))
    return _LYAPUNOV_CACHE[tau]
