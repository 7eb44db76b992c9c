"""Factor studies of the departures from the paper: one protocol choice at a time.

Where this reproduction falls short of the paper (VN at tau = 21 above all), the
candidate causes are choices the paper leaves open or that this project made
differently from the group's reference code. Each is a field of
:class:`~nwnbook.task.experiment.ExperimentConfig`, and each :class:`Factor` sweeps it
(:func:`nwnbook.pipeline.sweeps.sweep`) with every other field at the defaults, on
*exploration* realisations (:data:`nwnbook.pipeline.runs.EXPLORATION_SEEDS`, never
reported as results), each realisation on its own seeded windows of the series. The
effect of a level is the paired difference from the factor's reference level (the
defaults), run by run (:func:`nwnbook.pipeline.sweeps.paired_effect`).

The budget (:func:`study_budget`) depends on the profile: the ``paper`` profile's is
the one decisions rest on; ``quick`` shows the same studies on fewer runs.

Examples
--------
>>> [f.name for f in FACTORS][:3]
['electrodes', 'normalisation', 'washout']
>>> FACTORS[0].levels
(25, 24)
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import NwnbookError
from ..files import with_extension
from ..task import Case
from .layout import ResultsLayout
from .profiles import Profile
from .protocol import run_cached
from .provenance import provenance
from .runs import EXPLORATION_SEEDS
from .sweeps import paired_effect, sweep_plans
from .tables import METHOD_LABEL, write_table

__all__ = [
    "EFFECT_METRICS",
    "FACTORS",
    "Factor",
    "effect_rows",
    "factor_studies",
    "get_factor",
    "study_budget",
    "write_effects",
]

EFFECT_METRICS = ("accuracy_100", "accuracy_series_100", "nrmse_500", "valid_lyapunov_times")
"""Metrics whose paired effects the tables report."""


@dataclass(frozen=True)
class Factor:
    """One protocol choice and its levels.

    Attributes
    ----------
    name : str
        Short name (evaluation names, tables).
    case : Case
        The case it is measured on.
    field : str
        The :class:`~nwnbook.task.experiment.ExperimentConfig` field it sets.
    levels : tuple
        Its values; the first is the reference (this project's default).
    labels : tuple of str
        How tables name each level.
    source : str
        Where the alternative reading comes from.
    """

    name: str
    case: Case
    field: str
    levels: tuple
    labels: tuple[str, ...]
    source: str

    def __post_init__(self) -> None:
        if len(self.levels) != len(self.labels) or len(self.levels) < 2:
            raise NwnbookError(f"factor {self.name!r} needs >= 2 levels, one label each")

    def levels_for(self, profile: Profile) -> tuple:
        """The levels on ``profile``: the electrode factor is the profile's inputs and
        one fewer; readout-node counts and training lengths above what the profile
        allows (the smoke profile's small network and short training) are scaled down
        in proportion, so the levels stay distinct; the paper-size levels otherwise."""
        if self.field == "n_inputs":
            return (profile.n_inputs, profile.n_inputs - 1)
        caps = {"n_readout": profile.configure(self.case).n_free, "t_train": profile.max_t_train}
        cap = caps.get(self.field)
        if cap is None or max(self.levels) <= cap:
            return self.levels
        return tuple(max(1, round(v * cap / max(self.levels))) for v in self.levels)


VN_21 = Case("vn", 21)
NONVN_21 = Case("nonvn", 21)

FACTORS: tuple[Factor, ...] = (
    Factor(
        "electrodes",
        VN_21,
        "n_inputs",
        (25, 24),
        ("25 inputs + 1 drain", "24 inputs + 1 drain"),
        "the group's reference example: 25 electrodes in all, 475 readout nodes "
        "(the paper's '475 available (500 - 25)')",
    ),
    Factor(
        "normalisation",
        VN_21,
        "normalisation",
        ("centred", "standardised"),
        ("mean-centred", "z-scored"),
        "the paper says mean-centred; the reference code z-scores its input",
    ),
    Factor(
        "washout",
        VN_21,
        "washout_in_train",
        (False, True),
        ("before t_train", "inside t_train"),
        "the paper states neither a washout nor where it lies",
    ),
    Factor(
        "vn-t-train",
        VN_21,
        "t_train",
        (3000, 1000),
        ("3,000 (defaults)", "1,000 (the paper's)"),
        "the paper fixes t_train = 1,000 for VN",
    ),
    Factor(
        "vn-period",
        VN_21,
        "period",
        (0.1, 0.05, 0.2, 0.4),
        ("0.1 s (defaults)", "0.05 s", "0.2 s", "0.4 s"),
        "the paper's representative VN tau = 21 period is 20 x 5.691 ms = 0.114 s; its "
        "search range is 0.05-1 s",
    ),
    Factor(
        "vn-readout",
        VN_21,
        "n_readout",
        (450, 200, 474),
        ("450 (defaults)", "200", "474 (all free)"),
        "the paper's representative N_r,VN at tau = 21 is 470",
    ),
    Factor(
        "nonvn-electrodes",
        NONVN_21,
        "n_inputs",
        (25, 24),
        ("25 inputs + 1 drain", "24 inputs + 1 drain"),
        "as for VN",
    ),
    Factor(
        "nonvn-normalisation",
        NONVN_21,
        "normalisation",
        ("centred", "standardised"),
        ("mean-centred", "z-scored"),
        "as for VN",
    ),
)
"""The factor studies, VN at tau = 21 (the largest gap) first."""


def study_budget(profile: Profile) -> tuple[int, int]:
    """Exploration realisations and windows per realisation of each level (one window
    with the fixed window draw, which has only one)."""
    seeds, windows = {"smoke": (2, 1), "quick": (3, 1)}.get(profile.base_name, (8, 2))
    return seeds, windows if profile.window_draw == "seeded" else 1


def factor_studies(
    profile: Profile,
    layout: ResultsLayout,
    factors: Sequence[Factor] = FACTORS,
    workers: int | None = None,
    progress: bool = False,
    dask: str | None = None,
) -> dict[str, dict]:
    """Evaluations of each factor's levels on the profile's exploration budget
    (:func:`study_budget`), the runs of every factor on one executor (``workers``
    local processes, or the Dask cluster ``dask``).

    Returns
    -------
    dict
        ``{factor name: {level: Evaluation}}``, each factor's reference level first.
    """
    n_seeds, n_windows = study_budget(profile)
    plans = {
        f.name: sweep_plans(
            profile,
            f.case,
            f.field,
            f.levels_for(profile),
            EXPLORATION_SEEDS[:n_seeds],
            "departure",
            n_windows=n_windows,
        )
        for f in factors
    }
    flat = [plan for levels in plans.values() for plan in levels.values()]
    evaluations = iter(run_cached(flat, layout, workers, progress, dask=dask))
    return {name: {level: next(evaluations) for level in levels} for name, levels in plans.items()}


def get_factor(name: str) -> Factor:
    """The factor called ``name``; a clear error naming the known ones."""
    for factor in FACTORS:
        if factor.name == name:
            return factor
    raise NwnbookError(f"factor must be one of {', '.join(f.name for f in FACTORS)}; got {name!r}")


def effect_rows(factor: Factor, evaluations: dict) -> list[dict]:
    """One flat row per level: runs, divergences, mean ± s.d. of :data:`EFFECT_METRICS`,
    and for every level but the reference the paired effect (mean, s.d. and standard
    error of the run-by-run differences)."""
    ref = next(iter(evaluations.values()))
    rows = []
    for (level, ev), label in zip(evaluations.items(), factor.labels, strict=True):
        s = ev.summary
        row = {
            "factor": factor.name,
            "case": f"{METHOD_LABEL[factor.case.method]} {factor.case.series.label}",
            "field": factor.field,
            "level": level,
            "label": label,
            "runs": s.n,
            "diverged": s.diverged,
        }
        for metric in EFFECT_METRICS:
            row[f"{metric}_mean"] = s[metric].mean
            row[f"{metric}_sd"] = s[metric].sd
            if ev is not ref:
                d = paired_effect(ref, ev, metric)
                row[f"{metric}_effect"] = d.mean
                row[f"{metric}_effect_sd"] = d.sd
                row[f"{metric}_effect_se"] = d.sd / math.sqrt(d.n)
        rows.append(row)
    return rows


def write_effects(rows: list[dict], stem: str | Path, meta: dict | None = None) -> Path:
    """Write the effect rows as ``stem.csv``/``.json`` and a Markdown table ``stem.md``."""
    stem = Path(stem)
    info = provenance(meta or {})
    write_table(rows, stem, provenance=info)
    lines = [
        "# Factor studies of the departures (exploration realisations)",
        "",
        "Effect = mean of the run-by-run differences from the factor's first level "
        "(± standard error).",
        "",
        "| factor | case | level | runs | diverged | accuracy T=100 | effect "
        "| NRMSE T=500 | effect | Lyapunov times | effect |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        cells = []
        for metric in ("accuracy_100", "nrmse_500", "valid_lyapunov_times"):
            cells.append(f"{r[metric + '_mean']:.3f} ± {r[metric + '_sd']:.3f}")
            eff = r.get(metric + "_effect")
            cells.append("–" if eff is None else f"{eff:+.3f} ± {r[metric + '_effect_se']:.3f}")
        lines.append(
            f"| {r['factor']} | {r['case']} | {r['label']} | {r['runs']} | {r['diverged']} | "
            + " | ".join(cells)
            + " |"
        )
    cmd = {k: info[k] for k in ("command", "date", "git_commit")}
    lines += ["", "Provenance: " + json.dumps(cmd)]
    with_extension(stem, ".md").write_text("\n".join(lines) + "\n")
    return with_extension(stem, ".md")
