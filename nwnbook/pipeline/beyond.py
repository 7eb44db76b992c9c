"""Studies beyond the paper, through the same results cache as the protocol.

Each study is a set of evaluations (:func:`nwnbook.pipeline.protocol.run_cached`) on the
profile's evaluation realisations, named ``beyond-<study>-<value>``; a rebuild of the
book reads them back instead of simulating again.

- :func:`network_size`: non-VN at several network sizes (the paper's wire density),
  with the 500-node defaults (not re-tuned per size);
- :func:`readout_subsets`: non-VN from seeded random subsets of the free nodes.
"""

from __future__ import annotations

from dataclasses import replace

from ..task import Case
from .layout import ResultsLayout
from .profiles import Profile
from .protocol import run_cached
from .records import Evaluation
from .runs import EVALUATION_SEEDS

__all__ = ["NONVN_18", "network_size", "readout_subsets", "study_sizes"]

NONVN_18 = Case("nonvn", 18)
"""The case the studies use by default (the paper's non-VN at tau = 18)."""


def study_sizes(profile: Profile) -> dict[str, tuple]:
    """The network sizes and readout-subset sizes (None: all free nodes) of a profile."""
    if profile.name == "smoke":
        return {"nodes": (30, 40, 60), "readout": (5, 10, None)}
    return {"nodes": (250, 500, 1000), "readout": (25, 50, 100, 200, None)}


def _study(
    profile: Profile,
    layout: ResultsLayout,
    case: Case,
    field: str,
    values: tuple,
    workers: int | None,
    progress: bool,
) -> dict:
    base = profile.configure(case, horizon=500)
    seeds = EVALUATION_SEEDS[: profile.n_eval_seeds]
    out = {}
    for value in values:
        configs = [replace(base, **{field: value}).with_seed(s) for s in seeds]
        name = f"beyond-{case.slug}-{field}-{value if value is not None else 'all'}"
        out[value] = run_cached(
            name,
            case,
            configs,
            layout,
            source=f"beyond-{field}",
            workers=workers,
            progress=progress,
        )
    return out


def network_size(
    profile: Profile,
    layout: ResultsLayout,
    case: Case = NONVN_18,
    workers: int | None = None,
    progress: bool = False,
) -> dict[int, Evaluation]:
    """Evaluations of ``case`` (defaults) at each network size of :func:`study_sizes`."""
    return _study(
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
    return _study(
        profile, layout, case, "nonvn_nodes", study_sizes(profile)["readout"], workers, progress
    )
