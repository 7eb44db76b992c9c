"""The paper in one place: its cases, its representative hyperparameters, its reported
numbers, and this project's defaults derived from them.

- :data:`CASES`: the four (method, Mackey–Glass delay) cases of Table 1;
  :data:`BASELINE_CASES`: the software baselines at the same delays.
- :data:`PAPER_PRESETS`: the hyperparameters of section 2.5.
- :data:`DEFAULTS`: this project's defaults (chosen on exploration seeds, see below).
- :data:`PAPER_TABLE1`, :data:`PAPER_LONG_HORIZON`: the reported numbers (mean, s.d.).
- :func:`preset`: a configuration for any method and series.

Examples
--------
>>> preset("vn", 18).n_readout
450
>>> preset("nonvn", 17).series.tau, preset("nonvn", 17).alpha  # nearest paper delay: 18
(17, 0.5)
>>> PAPER_TABLE1[Case("vn", 18)]["accuracy_100"]
(0.9045, 0.0386)
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..errors import NwnbookError
from .experiment import METHODS, ExperimentConfig
from .series import SeriesSource, as_series

__all__ = [
    "BASELINE_CASES",
    "CASES",
    "DEFAULTS",
    "PAPER_LONG_HORIZON",
    "PAPER_LONG_WINDOW",
    "PAPER_PRESETS",
    "PAPER_SCORE_WINDOW",
    "PAPER_TABLE1",
    "Case",
    "preset",
]

PAPER_SCORE_WINDOW = 100
"""T of the paper's accuracy (Table 1) and tuning objective (steps)."""
PAPER_LONG_WINDOW = 500
"""T of the paper's long-horizon comparison (phase space, PSD, JS distance; steps)."""


@dataclass(frozen=True)
class Case:
    """A (method, series) pair: one row of Table 1, one study, one evaluation.

    ``Case("vn", 18)`` is VN on Mackey–Glass with tau = 18.
    """

    method: str
    series: SeriesSource | int

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise NwnbookError(f"method must be one of {METHODS}, got {self.method!r}")
        object.__setattr__(self, "series", as_series(self.series))

    @property
    def slug(self) -> str:
        """``<method>-<series slug>``, e.g. ``vn-tau18`` (file and study names)."""
        return f"{self.method}-{self.series.slug}"

    @property
    def tau(self) -> int | None:
        """The Mackey–Glass delay, or None for another series."""
        return getattr(self.series, "tau", None)


CASES = (Case("vn", 18), Case("nonvn", 18), Case("vn", 21), Case("nonvn", 21))
"""The four cases, in the order of the paper's Table 1."""
BASELINE_CASES = tuple(Case(m, tau) for tau in (18, 21) for m in ("esn", "nvar", "nvar3"))
"""The software baselines (:data:`nwnbook.task.experiment.BASELINES`) at the paper's delays."""

# The paper's representative hyperparameters (section 2.5). They were found for the
# paper's own input scaling, which is not fully specified; kept as presets.
PAPER_PRESETS: dict[Case, ExperimentConfig] = {
    Case("nonvn", 18): ExperimentConfig("nonvn", 18, alpha=0.094, ridge=2.1e-4, t_train=32616),
    Case("nonvn", 21): ExperimentConfig("nonvn", 21, alpha=0.284, ridge=3.1e-8, t_train=23634),
    Case("vn", 18): ExperimentConfig(
        "vn", 18, alpha=3.094, ridge=7.29e-5, t_train=1000, period=20 * 2.875e-3, n_readout=452
    ),
    Case("vn", 21): ExperimentConfig(
        "vn", 21, alpha=1.794, ridge=1.99e-3, t_train=1000, period=20 * 5.691e-3, n_readout=470
    ),
}
"""Paper section 2.5 (VN period T = 20 x dt with dt = 2.875 ms and 5.691 ms)."""

_BASELINE_DEFAULTS = {
    Case("esn", 18): dict(alpha=1.0, ridge=1e-8, esn_radius=0.9, esn_leak=1.0),
    Case("esn", 21): dict(alpha=1.0, ridge=1e-8, esn_radius=0.9, esn_leak=0.3),
    Case("nvar", 18): dict(ridge=1e-6, nvar_delays=4, nvar_stride=6),
    Case("nvar", 21): dict(ridge=1e-6, nvar_delays=6, nvar_stride=6),
    Case("nvar3", 18): dict(ridge=1e-6, nvar_delays=2, nvar_stride=9),
    Case("nvar3", 21): dict(ridge=1e-4, nvar_delays=6, nvar_stride=1),
}

DEFAULTS: dict[Case, ExperimentConfig] = {
    Case("nonvn", 18): ExperimentConfig("nonvn", 18, alpha=0.5, ridge=1e-5, t_train=5000),
    Case("nonvn", 21): ExperimentConfig("nonvn", 21, alpha=1.0, ridge=1e-5, t_train=5000),
    Case("vn", 18): ExperimentConfig(
        "vn", 18, alpha=1.0, ridge=1e-5, t_train=3000, period=0.05, n_readout=450
    ),
    Case("vn", 21): ExperimentConfig(
        "vn", 21, alpha=1.0, ridge=1e-3, t_train=3000, period=0.1, n_readout=450
    ),
    **{
        c: ExperimentConfig(c.method, c.series, t_train=5000, **kw)
        for c, kw in _BASELINE_DEFAULTS.items()
    },
}
"""Defaults of ``nwnbook predict``: the best mean accuracy (T = 100) of small grids per
case on exploration seeds 100-102, weighted centred input
(``studies/explore_defaults.py``, 2026-12-14). On those seeds: non-VN 0.874 / 0.859 at
tau 18 / 21 (t_train 5,000); VN 0.849 / 0.825 with the paper's t_train = 1,000 and
0.903 / 0.849 with t_train = 3,000, which the VN defaults therefore use (a departure
from the paper's fixed 1,000: 20 x 450 = 9,000 features from 1,000 samples). Reported
numbers use other seeds.

The baselines' defaults (ESN of 500 units; t_train 5,000) are, of small grids on the
same exploration seeds, each run on its seed's window, the best mean accuracy (T = 100)
among settings with no run diverging within T = 500 (``studies/explore_defaults.py
--methods esn nvar nvar3``, 2026-12-17; record
``studies/results/2026-12-17-baseline-defaults.md``)."""


PAPER_TABLE1: dict[Case, dict[str, tuple[float, float]]] = {
    Case("vn", 18): {
        "train_accuracy": (0.9948, 0.0031),
        "accuracy_100": (0.9045, 0.0386),
        "train_nrmse": (0.0052, 0.0031),
        "nrmse_100": (0.0955, 0.0386),
    },
    Case("nonvn", 18): {
        "train_accuracy": (0.9655, 0.0012),
        "accuracy_100": (0.8153, 0.0592),
        "train_nrmse": (0.0345, 0.0012),
        "nrmse_100": (0.1847, 0.0592),
    },
    Case("vn", 21): {
        "train_accuracy": (0.9943, 0.0025),
        "accuracy_100": (0.8975, 0.0332),
        "train_nrmse": (0.0057, 0.0025),
        "nrmse_100": (0.1025, 0.0332),
    },
    Case("nonvn", 21): {
        "train_accuracy": (0.9530, 0.0043),
        "accuracy_100": (0.7619, 0.0686),
        "train_nrmse": (0.0470, 0.0043),
        "nrmse_100": (0.2381, 0.0686),
    },
}
"""The paper's Table 1 (mean, s.d. over 10 realisations, T = 100)."""

PAPER_LONG_HORIZON: dict[Case, dict[str, tuple[float, float]]] = {
    Case("vn", 18): {"nrmse_500": (0.172, 0.092), "js_500": (0.226, 0.100)},
    Case("nonvn", 18): {"nrmse_500": (0.174, 0.032), "js_500": (0.172, 0.056)},
    Case("vn", 21): {"nrmse_500": (0.206, 0.036), "js_500": (0.254, 0.110)},
    Case("nonvn", 21): {"nrmse_500": (0.226, 0.022), "js_500": (0.271, 0.104)},
}
"""The paper's T = 500 NRMSE and JS distance (section 3.3 text; mean, s.d.)."""

PRESETS = {"default": DEFAULTS, "paper": PAPER_PRESETS}


def preset(method: str, series: SeriesSource | int, which: str = "default") -> ExperimentConfig:
    """The configuration of ``which`` (``"default"`` or ``"paper"``) for a method and series.

    ``paper`` exists for the paper's four cases only. ``default`` exists for every
    series: the paper's cases have their own (:data:`DEFAULTS`); another Mackey–Glass
    delay takes the defaults of the nearest paper delay (18 up to 19, 21 from 20 on),
    and another series those of tau = 18, with the series replaced.
    """
    if which not in PRESETS:
        raise NwnbookError(f"preset must be one of {', '.join(PRESETS)}; got {which!r}")
    case = Case(method, series)
    table = PRESETS[which]
    if case in table:
        return table[case]
    if which == "paper":
        raise NwnbookError(
            f"the paper reports no hyperparameters for {case.slug}; its cases are "
            + ", ".join(c.slug for c in CASES)
        )
    tau = case.tau if case.tau is not None else 18
    nearest = min((18, 21), key=lambda t: (abs(t - tau), t))
    return replace(table[Case(method, nearest)], series=case.series)
