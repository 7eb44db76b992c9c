"""Studies beyond the paper, through the same results cache as the protocol.

Each study is a set of evaluations (:func:`nwnbook.pipeline.protocol.run_cached`) on the
profile's evaluation realisations, named ``beyond-<study>-<value>``; a rebuild of the
book reads them back instead of simulating again.

- :func:`network_size`: non-VN at several network sizes (the paper's wire density),
  with the 500-node defaults (not re-tuned per size);
- :func:`readout_subsets`: non-VN from seeded random subsets of the free nodes.
"""

from __future__ import annotations

from ..task import Case
from .layout import ResultsLayout
from .profiles import Profile
from .records import Evaluation
from .runs import EVALUATION_SEEDS
from .sweeps import sweep

__all__ = ["NONVN_18", "network_size", "readout_subsets", "study_sizes"]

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
