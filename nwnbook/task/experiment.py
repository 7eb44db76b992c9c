"""One run of the paper's experiment: drive, washout, teacher-forced training, autonomy.

Data flow (paper sections 2.2–2.5)::

    network + electrodes --+
    series source y -> u --+-> electrode voltages -> Simulator -> readout voltages
                                                                      |
    features (non-VN or VN) -> ridge with skip (Eq. 3-4) -> y_hat -> metrics
                 ^                                            |
                 +------------- closed loop: u = y_hat -------+

Indexing: the teacher-forced inputs are ``u_0 .. u_{M-1}`` (``M = washout + t_train + 1``,
or ``t_train + 1`` with ``washout_in_train``); the features ``r_m`` of input ``m`` predict
``u_{m+1} = W r_m + u_m``. The first ``washout`` inputs only settle the reservoir; the
pairs after them (``t_train``, or ``t_train - washout`` with ``washout_in_train``) train
the readout. The prediction made from the last teacher-forced input is the first autonomous
value (``y_true[0] = y_M``); after it every input is the previous prediction, with no
access to the true signal. Metrics are computed in the units of the raw series
(NRMSE is invariant to the affine normalisation).

The series comes from any series source (:mod:`nwnbook.task.series`; the paper's is
Mackey–Glass, Eq. 2), and the metric windows are parameters: ``score_window`` (the
paper's T = 100: accuracy, Table 1, the tuning objective) and ``long_window`` (T = 500:
spectra and the Jensen–Shannon distance).

A run whose prediction becomes non-finite or leaves ``|u| <= divergence_bound *
max|u_train|`` is stopped and marked ``diverged`` (step ``diverged_at``); the metrics of
every window that contains that step take the worst values (:data:`NRMSE_DIVERGED`,
:data:`nwnbook.task.metrics.JS_MAX`), windows that end before it are scored as they are
(``diverged_100`` says whether the T = 100 window is hit), and the rest of the trajectory
holds the last accepted prediction, so no NaN reaches a table, a plot or Optuna.

Examples
--------
>>> cfg = ExperimentConfig("nonvn", 18, t_train=200, washout=20, horizon=100,
...                        n_nodes=40, n_inputs=4)
>>> result = run_experiment(cfg)
>>> sorted(k for k in result.metrics if k.startswith("accuracy"))
['accuracy_100', 'accuracy_series_100']
>>> result.y_pred.shape
(100,)
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

import numpy as np

from ..errors import NwnbookError, check_int, check_memory, check_real
from ..files import npz_path, open_npz
from ..model import JunctionParams, NanowireNetwork, SolverOptions
from ..model.electrodes import n_free
from ..model.network import BYTES_PER_WIRE
from ..model.nvar import Nvar
from .inputs import InputScheme, Normaliser
from .mackey_glass import MackeyGlass
from .metrics import JS_MAX, floors, js_distance, metric_key, nrmse, valid_prediction_time
from .readout import RidgeProblem
from .reservoirs import Reservoir, make_reservoir
from .selection import SELECTIONS
from .series import SeriesSource, as_series, series_from_dict

__all__ = [
    "BASELINES",
    "METHODS",
    "NANOWIRE_METHODS",
    "NRMSE_DIVERGED",
    "ExperimentConfig",
    "ExperimentResult",
    "run_experiment",
    "run_ridges",
]

NANOWIRE_METHODS = ("nonvn", "vn")
"""The paper's two readouts of the nanowire network: all node voltages once per input
(non-VN); virtual nodes (VN)."""
BASELINES = ("esn", "nvar", "nvar3")
"""Software reservoirs run through the same protocol (:mod:`nwnbook.task.reservoirs`):
an echo state network, and the NG-RC with linear + quadratic or linear + cubic features."""
METHODS = NANOWIRE_METHODS + BASELINES
"""Every method a run can use."""
NRMSE_DIVERGED = 2.0
"""NRMSE given to a diverged run: above any bounded prediction's (``|u| <= 2 max|u_train|``)."""

_CALIBRATION_OFFSET = 3000  # steps between the true window and the unrelated true window
_DEFAULT_SERIES = MackeyGlass(tau=18)


@dataclass(frozen=True)
class ExperimentConfig:
    """Everything that defines one run (units in the field docs).

    Parameters
    ----------
    method : {"nonvn", "vn", "esn", "nvar", "nvar3"}
        The paper's readouts of the nanowire network, or a software baseline
        (:mod:`nwnbook.task.reservoirs`); the fields of other methods do not change the
        run (they are still part of the configuration, so keep them at their defaults).
    series : SeriesSource or int
        The signal to predict (:mod:`nwnbook.task.series`); an integer is the delay of
        the Mackey–Glass map (18 or 21 in the paper; any integer >= 1).
    alpha : float
        Input amplitude (V per unit of normalised u); for ``esn``, the half-width of the
        uniform input weights (per unit of normalised u); unused by NVAR.
    ridge : float
        Ridge regularisation ``lambda`` (paper Eq. 4).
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
    nonvn_select : str
        How the ``nonvn_nodes`` are chosen (:data:`nwnbook.task.selection.SELECTIONS`):
        ``random`` (default, seeded), ``far`` (most junction hops from the inputs),
        ``variance``, ``decorrelated`` or ``greedy`` (from the teacher-forced training
        rows only; :func:`nwnbook.task.selection.select_columns`).
    scheme, normalisation : str
        See :mod:`nwnbook.task.inputs`.
    washout : int
        Reservoir washout (input values) before training; not stated in the paper.
    washout_in_train : bool
        ``False`` (default): the washout comes before the ``t_train`` training pairs.
        ``True``: it is the first part of ``t_train`` (``t_train - washout`` pairs are
        fitted), as when a training length counts every teacher-forced input.
    series_offset : int
        Input steps of the series skipped before the washout starts: where on the
        attractor the run (washout, training, autonomous window) lies. 0 is the
        paper's single fixed window; :func:`nwnbook.task.windows.window_offsets` places
        a seeded window per realisation.
    horizon : int
        Autonomous steps (>= ``long_window`` for the long-horizon metrics).
    score_window, long_window : int
        Metric windows (steps): accuracy and NRMSE over the first ``score_window``
        autonomous steps (the paper's T = 100), spectra and the Jensen–Shannon distance
        over ``long_window`` (T = 500); NRMSE and the floors over both.
    n_nodes, n_inputs, n_ground : int
        Network size, input electrodes and grounded nodes (500, 25 and 1).
    network_seed, electrode_seed, weight_seed : int
        Seeds of the wire drop, of the electrode and readout-node choice, and of the
        input weights and biases.
    bias : bool
        Unpenalised readout intercept (the paper's Eq. 3 has none).
    divergence_bound : float
        Autonomy stops when ``|u|`` exceeds this multiple of ``max |u_train|``.
    vpt_threshold : float
        Error (fraction of the true range) that ends the valid prediction time.
    esn_units, esn_radius, esn_leak, esn_density, esn_bias : int or float
        ``esn``: units (2-5,000), spectral radius of ``W`` in (0, 3], leak rate in (0, 1],
        fraction of non-zero recurrent weights in (0, 1], half-width of the uniform
        biases (:func:`nwnbook.model.esn.make_esn`; ``W`` from ``network_seed``, input
        weights and biases from ``weight_seed``).
    nvar_delays, nvar_stride : int
        ``nvar``/``nvar3``: delayed inputs ``k`` (1-50) and the steps between them ``s``
        (1-100) (:class:`nwnbook.model.nvar.Nvar`; ``(k - 1) s <= washout``).
    """

    method: str = "nonvn"
    series: SeriesSource = _DEFAULT_SERIES
    alpha: float = 0.5
    ridge: float = 1e-5
    t_train: int = 5000
    dt: float = 0.05
    period: float = 0.05
    n_virtual: int = 20
    n_readout: int = 450
    nonvn_nodes: int | None = None
    nonvn_select: str = "random"
    scheme: str = "weighted"
    normalisation: str = "centred"
    washout: int = 200
    washout_in_train: bool = False
    series_offset: int = 0
    horizon: int = 500
    score_window: int = 100
    long_window: int = 500
    n_nodes: int = 500
    n_inputs: int = 25
    n_ground: int = 1
    network_seed: int = 0
    electrode_seed: int = 0
    weight_seed: int = 0
    bias: bool = False
    divergence_bound: float = 2.0
    vpt_threshold: float = 0.2
    esn_units: int = 500
    esn_radius: float = 0.9
    esn_leak: float = 1.0
    esn_density: float = 0.02
    esn_bias: float = 0.2
    nvar_delays: int = 2
    nvar_stride: int = 1

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise NwnbookError(f"method must be one of {METHODS}, got {self.method!r}")
        object.__setattr__(self, "series", as_series(self.series))
        ints = {
            "t_train": 10,
            "n_virtual": 1,
            "n_readout": 1,
            "washout": 0,
            "series_offset": 0,
            "score_window": 2,
            "n_nodes": 10,
            "n_inputs": 1,
            "n_ground": 1,
            "network_seed": 0,
            "electrode_seed": 0,
            "weight_seed": 0,
        }
        for name, low in ints.items():
            check_int(name, getattr(self, name), low=low)
        check_int("long_window (>= score_window)", self.long_window, max(8, self.score_window))
        check_int("horizon (>= score_window)", self.horizon, low=max(10, self.score_window))
        highs = {"dt": 10.0, "period": 10.0, "divergence_bound": 1e6, "vpt_threshold": 10.0}
        for name, high in highs.items():
            check_real(name, getattr(self, name), 0, high, low_open=True)
        check_real("ridge", self.ridge, low=0)
        check_int("esn_units", self.esn_units, low=2, high=5000)
        check_real("esn_radius", self.esn_radius, 0, 3, low_open=True)
        check_real("esn_leak", self.esn_leak, 0, 1, low_open=True)
        check_real("esn_density", self.esn_density, 0, 1, low_open=True)
        check_real("esn_bias", self.esn_bias, 0, 1e3)
        check_int("nvar_delays", self.nvar_delays, low=1, high=50)
        check_int("nvar_stride", self.nvar_stride, low=1, high=100)
        if self.method in ("nvar", "nvar3"):
            history = (self.nvar_delays - 1) * self.nvar_stride
            check_int(
                f"washout (>= (nvar_delays - 1) x nvar_stride = {history} for NVAR)",
                self.washout,
                low=history,
            )
        InputScheme(self.scheme, self.alpha, self.normalisation)  # validates those three
        free = n_free(self.n_nodes, self.n_inputs, self.n_ground)
        limit = "<= free nodes = n_nodes - n_inputs - n_ground"
        if self.nonvn_nodes is not None:
            check_int(f"nonvn_nodes (None or {limit})", self.nonvn_nodes, 1, free)
        if self.nonvn_select not in SELECTIONS:
            raise NwnbookError(
                f"nonvn_select must be one of {', '.join(SELECTIONS)}; got {self.nonvn_select!r}"
            )
        if self.nonvn_select != "random" and (self.nonvn_nodes is None or self.method != "nonvn"):
            raise NwnbookError(
                f"nonvn_select={self.nonvn_select!r} chooses a non-VN readout among the free "
                f"nodes: use it with method='nonvn' and nonvn_nodes (1 to {free}), or leave "
                "it at 'random'"
            )
        if self.method == "vn":
            check_int(f"n_readout ({limit})", self.n_readout, 1, free)
        if self.washout_in_train:
            check_int(
                "t_train (>= washout + 10 with washout_in_train)",
                self.t_train,
                low=self.washout + 10,
            )
        steps = (self.teacher_inputs + self.horizon) * self.substeps
        features = self.n_features
        # recorded nodes: a non-VN subset is chosen after a teacher-forced run of every free node
        readout = free if self.method == "nonvn" else features // self.substeps
        size = {
            "vn": f"n_readout={self.n_readout:,} x n_virtual={self.n_virtual}",
            "nonvn": f"nonvn_nodes={self.nonvn_nodes} or {free:,} free nodes",
            "esn": f"esn_units={self.esn_units:,}",
        }.get(self.method, f"nvar_delays={self.nvar_delays} and their monomials")
        check_memory(
            f"a run on n_nodes={self.n_nodes:,} with {steps:,} simulated steps "
            f"({self.teacher_inputs:,} teacher-forced inputs from t_train={self.t_train:,} "
            f"and washout={self.washout:,}, + horizon={self.horizon:,}, x {self.substeps} "
            f"substeps) and {features:,} features ({size})",
            8.0 * (steps * readout + self.t_train * features + min(features, self.t_train) ** 2)
            + (2 * BYTES_PER_WIRE * self.n_nodes if self.method in NANOWIRE_METHODS else 0),
        )

    @property
    def teacher_inputs(self) -> int:
        """Teacher-forced inputs ``M``: washout, training pairs and one more."""
        return self.t_train + 1 + (0 if self.washout_in_train else self.washout)

    @property
    def n_features(self) -> int:
        """Features per input value: VN ``n_readout x n_virtual``, non-VN its readout
        nodes, ESN its units, NVAR ``1 + k + C(k + p - 1, p)``."""
        if self.method == "vn":
            return self.n_readout * self.n_virtual
        if self.method == "nonvn":
            return self.nonvn_nodes or self.n_free
        if self.method == "esn":
            return self.esn_units
        return Nvar(self.nvar_delays, self.nvar_stride, self.nvar_order).n_features

    @property
    def nvar_order(self) -> int:
        """Degree of the NVAR monomials: 3 for ``nvar3``, else 2."""
        return 3 if self.method == "nvar3" else 2

    @property
    def substeps(self) -> int:
        """Simulated steps per input value: 1 (non-VN) or ``n_virtual`` (VN)."""
        return self.n_virtual if self.method == "vn" else 1

    @property
    def sim_dt(self) -> float:
        """Simulated time step (s)."""
        return self.period / self.n_virtual if self.method == "vn" else self.dt

    @property
    def n_free(self) -> int:
        """Nodes that are neither inputs nor grounds."""
        return n_free(self.n_nodes, self.n_inputs, self.n_ground)

    def with_seed(self, seed: int) -> ExperimentConfig:
        """The same configuration on realisation ``seed`` (network, electrodes, weights)."""
        return replace(self, network_seed=seed, electrode_seed=seed, weight_seed=seed)

    def to_dict(self) -> dict:
        """Plain dictionary (JSON); :meth:`from_dict` reads it back."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["series"] = self.series.to_dict()
        return out

    @classmethod
    def from_dict(cls, data: dict) -> ExperimentConfig:
        """The configuration written by :meth:`to_dict`."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise NwnbookError(f"unknown configuration fields: {', '.join(unknown)}")
        return cls(**{**data, "series": series_from_dict(data["series"])})


@dataclass
class ExperimentResult:
    """Metrics and trajectories of one run (raw series units).

    Attributes
    ----------
    config : ExperimentConfig
    metrics : dict
        ``accuracy_100``, ``nrmse_100``, ``nrmse_500``, ``js_500``, ``train_accuracy``,
        ``train_nrmse``, floors, valid prediction time, ``diverged`` ... (keys from
        :func:`nwnbook.task.metrics.metric_key` with the config's windows).
    y_true, y_pred : numpy.ndarray, shape (horizon,)
        The autonomous window, from the first closed-loop value.
    y_train_true, y_train_pred : numpy.ndarray, shape (n_pairs,)
        Teacher-forced one-step predictions of the fitted pairs (``t_train``, or
        ``t_train - washout`` with ``washout_in_train``).
    info : dict
        What the reservoir reports (:meth:`~nwnbook.task.reservoirs.Reservoir.info`: for
        the nanowire methods electrodes, readout nodes, network summary and solver
        statistics), the feature count, the ridge solver, the normaliser and wall time.
    """

    config: ExperimentConfig
    metrics: dict
    y_true: np.ndarray
    y_pred: np.ndarray
    y_train_true: np.ndarray
    y_train_pred: np.ndarray
    info: dict = field(default_factory=dict)

    _ARRAYS = ("y_true", "y_pred", "y_train_true", "y_train_pred")

    def to_json(self) -> dict:
        """Configuration, metrics and info as a JSON-ready dict."""
        return {"config": self.config.to_dict(), "metrics": self.metrics, "info": self.info}

    def save(self, path: str | Path, provenance: dict | None = None) -> Path:
        """Write the trajectories and the JSON record (with ``provenance``) to ``path`` (.npz)."""
        path = npz_path(path)
        record = {**self.to_json(), "provenance": provenance or {}}
        np.savez_compressed(
            path,
            **{name: getattr(self, name) for name in self._ARRAYS},
            result_json=np.array(json.dumps(record)),
        )
        return path

    @classmethod
    def load(cls, path: str | Path) -> ExperimentResult:
        """Read a run written by :meth:`save` (a clear error for a missing or damaged file)."""
        with open_npz(path, "a run file") as f:
            arrays = {name: f[name] for name in cls._ARRAYS}
            record = json.loads(str(f["result_json"]))
        return cls(
            config=ExperimentConfig.from_dict(record["config"]),
            metrics=record["metrics"],
            info=record.get("info", {}),
            **arrays,
        )


class _Diverged(Exception):
    pass


@dataclass(frozen=True)
class _Drive:
    """The series of a run: raw ``y`` and normalised ``u`` (teacher-forced part,
    autonomous window, calibration window), and the normaliser fitted on the first
    ``m_total`` values."""

    y: np.ndarray
    u: np.ndarray
    normaliser: Normaliser
    m_total: int


def _drive(c: ExperimentConfig) -> _Drive:
    """The normalised series of ``c``."""
    m_total = c.teacher_inputs
    length = m_total + c.horizon + _CALIBRATION_OFFSET + c.horizon
    y = c.series.generate(c.series_offset + length)[c.series_offset :]
    for part, values in (("training", y[:m_total]), ("score", y[m_total:][: c.score_window])):
        if np.ptp(values) == 0:  # found before anything is simulated
            raise NwnbookError(
                f"series {c.series.label} is constant over the {part} window (it settles "
                "to a fixed point), so its NRMSE is undefined; choose another series "
                "(for Mackey-Glass, a larger tau)"
            )
    norm = Normaliser.fit(y[:m_total], c.normalisation)
    return _Drive(y, norm.forward(y), norm, m_total)


def _autonomous(c, reservoir: Reservoir, readout, first_features, d: _Drive):
    """The closed loop from the first autonomous value: predictions (normalised units,
    ``c.horizon`` of them) and the step of a divergence (or None)."""
    u, m_total = d.u, d.m_total
    bound = c.divergence_bound * float(np.max(np.abs(u[:m_total])))
    preds = [float(readout.predict(first_features, u[m_total - 1]))]
    diverged_at = None if (math.isfinite(preds[0]) and abs(preds[0]) <= bound) else 0

    def predict(features: np.ndarray) -> float:
        nxt = float(readout.predict(features, preds[-1]))
        if not (math.isfinite(nxt) and abs(nxt) <= bound):
            raise _Diverged
        preds.append(nxt)
        return nxt

    if diverged_at is None:
        try:
            reservoir.closed_loop(preds[0], c.horizon, predict)
        except _Diverged:
            diverged_at = len(preds)
    if diverged_at is not None:
        last = preds[-1] if (math.isfinite(preds[-1]) and abs(preds[-1]) <= bound) else 0.0
        preds = preds[:diverged_at] + [last] * (c.horizon - diverged_at)
    return np.array(preds[: c.horizon]), diverged_at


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
        Use this network instead of ``paper_network(config.network_seed, config.n_nodes)``
        (nanowire methods).
    solver, params : optional
        Simulator options and junction constants (nanowire methods).
    progress : bool
        tqdm bars for the teacher-forced and the autonomous runs (nanowire methods).
    """
    return run_ridges(config, [config.ridge], network, solver, params, progress)[0]


def run_ridges(
    config: ExperimentConfig,
    ridges: Sequence[float],
    network: NanowireNetwork | None = None,
    solver: SolverOptions | None = None,
    params: JunctionParams | None = None,
    progress: bool = False,
) -> list[ExperimentResult]:
    """:func:`run_experiment` for several ridge values from one teacher-forced simulation.

    The ridge ``lambda`` changes only the readout, not the reservoir: the washout and the
    teacher-forced inputs are run once, the reservoir is snapshotted
    (:meth:`~nwnbook.task.reservoirs.Reservoir.snapshot`; for the nanowire methods
    :meth:`~nwnbook.model.simulate.Simulator.snapshot`) and each readout (one
    :class:`~nwnbook.task.readout.RidgeProblem`, solved per ``lambda``) runs its own
    closed loop from the restored state. Each result equals, bit for bit,
    ``run_experiment(replace(config, ridge=r))``.

    Parameters
    ----------
    config : ExperimentConfig
        The run; its ``ridge`` is ignored.
    ridges : sequence of float
        The ``lambda`` values (>= 0), at least one.

    Returns
    -------
    list of ExperimentResult
        One per ridge value, in order; ``info["wall_s"]`` counts the shared part once
        per result.
    """
    ridges = [check_real("ridge", r, low=0) for r in ridges]
    if not ridges:
        raise NwnbookError("ridges must hold at least one value")
    c = config
    t_start = time.perf_counter()
    d = _drive(c)
    u, m_total = d.u, d.m_total
    reservoir = make_reservoir(c, network, params, solver, progress)
    feats = reservoir.teacher(u[:m_total])
    rows = slice(c.washout, m_total - 1)
    feats = feats[:, reservoir.choose_features(feats[rows], u[c.washout + 1 : m_total] - u[rows])]
    problem = RidgeProblem(feats[rows], u[c.washout + 1 : m_total], u[rows], bias=c.bias)
    after_teacher = reservoir.snapshot()
    shared_wall = time.perf_counter() - t_start
    results = []
    for ridge in ridges:
        t_own = time.perf_counter()
        reservoir.restore(after_teacher)
        cfg = replace(c, ridge=ridge)
        readout = problem.solve(ridge)
        train_pred_u = readout.predict(feats[rows], u[rows])
        preds, diverged_at = _autonomous(cfg, reservoir, readout, feats[m_total - 1], d)
        results.append(
            _result(
                cfg,
                d,
                reservoir,
                readout,
                feats,
                preds,
                train_pred_u,
                diverged_at,
                wall_s=shared_wall + time.perf_counter() - t_own,
            )
        )
    return results


def _result(
    c, d: _Drive, reservoir, readout, feats, preds, train_pred_u, diverged_at, wall_s
) -> ExperimentResult:
    """Trajectories in series units, metrics and info of one finished run."""
    y, m_total = d.y, d.m_total
    y_pred = d.normaliser.inverse(preds)
    y_true = y[m_total : m_total + c.horizon]
    y_other = y[m_total + c.horizon + _CALIBRATION_OFFSET :][: c.horizon]
    y_train_true = y[c.washout + 1 : m_total]
    y_train_pred = d.normaliser.inverse(train_pred_u)
    metrics = _metrics(
        c,
        y_true,
        y_pred,
        y_other,
        y_train_true,
        y_train_pred,
        train_mean=float(y[:m_total].mean()),
        last_value=float(y[m_total - 1]),
        series_range=float(np.ptp(y)),
        diverged_at=diverged_at,
    )
    info = {
        **reservoir.info(),
        "n_features": int(feats.shape[1]),
        "ridge_solver": readout.solver,
        "normaliser": {"mean": d.normaliser.mean, "scale": d.normaliser.scale},
        "series_mean": float(y.mean()),
        "wall_s": wall_s,
    }
    return ExperimentResult(c, metrics, y_true, y_pred, y_train_true, y_train_pred, info)


def _metrics(
    c,
    y_true,
    y_pred,
    y_other,
    y_train_true,
    y_train_pred,
    train_mean,
    last_value,
    series_range,
    diverged_at,
) -> dict:
    """Every metric of a run; ``series_range`` is the range of the whole generated series
    (training, scored and calibration windows), the second reading of Eq. 5's range."""
    diverged = diverged_at is not None
    out: dict = {"diverged": diverged, "diverged_at": diverged_at}
    for n in sorted({c.score_window, c.long_window}):
        if n > c.horizon:
            continue
        t, p = y_true[:n], y_pred[:n]
        # A run that diverges after the window was still bounded inside it.
        hit = diverged and diverged_at < n
        out[metric_key("diverged", n)] = hit
        value = NRMSE_DIVERGED if hit else nrmse(t, p)
        out[metric_key("nrmse", n)] = value
        out[metric_key("accuracy", n)] = 1.0 - value
        value = NRMSE_DIVERGED if hit else nrmse(t, p, span=series_range)
        out[metric_key("nrmse_series", n)] = value
        out[metric_key("accuracy_series", n)] = 1.0 - value
        fl = floors(t, train_mean, last_value)
        out[metric_key("floor_mean_accuracy", n)] = fl["mean"]
        out[metric_key("floor_last_value_accuracy", n)] = fl["last_value"]
    n = c.long_window
    if c.horizon >= n:
        inside = diverged and diverged_at < n
        out[metric_key("js", n)] = JS_MAX if inside else js_distance(y_true[:n], y_pred[:n])
        out[metric_key("js_calibration", n)] = js_distance(y_true[:n], y_other[:n])
    out["train_nrmse"] = nrmse(y_train_true, y_train_pred)
    out["train_accuracy"] = 1.0 - out["train_nrmse"]
    vpt = valid_prediction_time(y_true, y_pred, c.vpt_threshold)
    if diverged:
        vpt = min(vpt, diverged_at)
    lyap = c.series.lyapunov_exponent()
    out["valid_steps"] = vpt
    out["valid_lyapunov_times"] = vpt * lyap
    out["lyapunov_exponent"] = lyap
    return out
