"""Studies beyond the paper, through the same results cache as the protocol.

Each study is a set of evaluations (:func:`nwnbook.pipeline.protocol.run_cached`) on the
profile's evaluation realisations, named ``beyond-<study>-<value>``; a rebuild of the
book reads them back instead of simulating again.

- :func:`network_size`: non-VN at several network sizes (the paper's wire density),
  with the 500-node defaults (not re-tuned per size);
- :func:`readout_subsets`: non-VN from seeded random subsets of the free nodes;
- :func:`other_systems`: VN, non-VN and the baselines on other chaotic series
  (:func:`study_systems`), with their defaults, on the profile's evaluation
  realisations (the evaluations ``reproduce --series`` makes for its ``default`` source).
"""

from __future__ import annotations

from ..task import Case
from ..task.flows import HyperRossler, Lorenz63, Rossler
from ..task.mackey_glass import MackeyGlass
from ..task.series import SeriesSource
from .layout import ResultsLayout
from .profiles import Profile
from .protocol import evaluation_plan, run_cached
from .records import Evaluation
from .runs import EVALUATION_SEEDS
from .sweeps import sweep

__all__ = [
    "NONVN_18",
    "SYSTEM_METHODS",
    "network_size",
    "other_systems",
    "readout_subsets",
    "study_sizes",
    "study_systems",
]

SYSTEM_METHODS = ("vn", "nonvn", "esn", "nvar")
"""The methods of :func:`other_systems`."""

NONVN_18 = Case("nonvn", 18)
"""The case the studies use by default (the paper's non-VN at tau = 18)."""


def study_sizes(profile: Profile) -> dict[str, tuple]:
    """The network sizes and readout-subset sizes (None: all free nodes) of a profile."""
    if profile.base_name == "smoke":
        return {"nodes": (30, 40, 60), "readout": (5, 10, None)}
    return {"nodes": (250, 500, 1000), "readout": (25, 50, 100, 200, None)}


def network_size(
    profile: Profile,
    layout: ResultsLayout,
    case: Case = NONVN_18,
    workers: int | None = None,
    progress: bool = False,
) -> dict[int, Evaluation]:
    """Evaluations of ``case`` (defaults) at each network size of :func:`study_sizes`."""
    return _beyond(
        profile, layout, case, "n_nodes", study_sizes(profile)["nodes"], workers, progress
    )


def readout_subsets(
    profile: Profile,
    layout: ResultsLayout,
    case: Case = NONVN_18,
    workers: int | None = None,
    progress: bool = False,
) -> dict[int | None, Evaluation]:
    """Evaluations of ``case`` (defaults) with each readout-subset size of :func:`study_sizes`."""
    sizes = study_sizes(profile)["readout"]
    return _beyond(profile, layout, case, "nonvn_nodes", sizes, workers, progress)


def _beyond(profile, layout, case, field, values, workers, progress) -> dict:
    seeds = EVALUATION_SEEDS[: profile.n_eval_seeds]
    return sweep(
        profile, layout, case, field, values, seeds, "beyond", workers=workers, progress=progress
    )


def study_systems(profile: Profile) -> tuple[SeriesSource, ...]:
    """The series of :func:`other_systems`: Mackey–Glass at tau = 17 and 30 (the latter
    with a higher-dimensional attractor, though a smaller largest exponent per step), and
    the three flows of :mod:`nwnbook.task.flows` at their default steps (coordinate x);
    two of them in the smoke profile."""
    if profile.base_name == "smoke":
        return (MackeyGlass(tau=17), Rossler())
    return (MackeyGlass(tau=17), MackeyGlass(tau=30), Lorenz63(), Rossler(), HyperRossler())


def other_systems(
    profile: Profile,
    layout: ResultsLayout,
    methods: tuple[str, ...] = SYSTEM_METHODS,
    workers: int | None = None,
    progress: bool = False,
) -> dict[tuple[str, str], Evaluation]:
    """Evaluations of every method's defaults on every series of :func:`study_systems`.

    Returns
    -------
    dict
        ``{(series slug, method): Evaluation}``, series in study order. An NVAR is left
        out with the fixed window draw (all its realisations would be one run).
    """
    plans = [
        evaluation_plan(Case(m, series), profile, "default", results=layout.root)
        for series in study_systems(profile)
        for m in methods
        if profile.window_draw == "seeded" or "nvar" not in m
    ]
    evaluations = run_cached(plans, layout, workers=workers, progress=progress)
    return {
        (p.case.series.slug, p.case.method): ev for p, ev in zip(plans, evaluations, strict=True)
    }
