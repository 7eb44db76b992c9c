"""Compute budgets of the protocol in one place: ``smoke``, ``quick``, ``paper``.

=========  ======  ==============  ======================  =========================
profile    trials  tuning seeds    network                 purpose
=========  ======  ==============  ======================  =========================
smoke      4       3 (0-2)         40 nodes, 4 inputs      tests, nbmake, CI (seconds)
quick      6       3 (0-2)         paper size (500 nodes)  the default book build
paper      50      3 (0-2)         paper size              the paper's protocol
=========  ======  ==============  ======================  =========================

Tuning seeds (0-99) never overlap the exploration (100-199) or evaluation (1000+)
seeds of :mod:`nwnbook.pipeline.runs`.

Examples
--------
>>> cfg = get_profile("smoke").configure(Case("vn", 18), {"alpha": 0.7})
>>> cfg.n_nodes, cfg.alpha, cfg.n_readout
(40, 0.7, 35)
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from pathlib import Path

from ..errors import NwnbookError
from ..model.electrodes import n_free
from ..task import Case, ExperimentConfig, preset

__all__ = [
    "PROFILES",
    "TUNING_SEEDS",
    "Profile",
    "book_profile",
    "get_profile",
    "results_root",
]

TUNING_SEEDS = tuple(range(100))
"""Realisations of the tuning objective (never evaluated on)."""


@dataclass(frozen=True)
class Profile:
    """A compute budget.

    Parameters
    ----------
    name : str
    trials : int
        Finished trials per study.
    n_tuning_seeds : int
        Realisations averaged by the tuning objective (>= 3).
    n_eval_seeds : int
        Realisations of the evaluation.
    n_nodes, n_inputs : int
        Network size (the paper: 500, 25).
    space : str
        Default search space (:data:`nwnbook.pipeline.tuning.SPACES`).
    max_t_train : int or None
        Cap on the training length (smoke runs only).
    ridge_search : {"tpe", "grid"}
        How studies search the ridge ``lambda`` (:data:`nwnbook.pipeline.tuning.RIDGE_SEARCHES`).
    """

    name: str
    trials: int
    n_tuning_seeds: int
    n_eval_seeds: int
    n_nodes: int
    n_inputs: int
    space: str
    max_t_train: int | None = None
    ridge_search: str = "tpe"

    @property
    def tuning_seeds(self) -> tuple[int, ...]:
        """The tuning realisations."""
        return TUNING_SEEDS[: self.n_tuning_seeds]

    def configure(
        self,
        case: Case,
        params: dict | None = None,
        horizon: int = 500,
        base: str = "default",
    ) -> ExperimentConfig:
        """The run configuration of ``case`` in this profile.

        The ``base`` preset (:func:`nwnbook.task.paper.preset`) is resized to the profile's
        network (and, for smoke, its training cap), then ``params`` (searched
        hyperparameters) override it. Tuning and evaluation both build their runs here,
        so they cannot drift apart.
        """
        cfg = preset(case.method, case.series, base)
        changes: dict = {
            "n_nodes": self.n_nodes,
            "n_inputs": self.n_inputs,
            "horizon": horizon,
            "n_readout": min(cfg.n_readout, n_free(self.n_nodes, self.n_inputs, cfg.n_ground)),
        }
        if self.max_t_train is not None:
            changes["t_train"] = min(cfg.t_train, self.max_t_train)
            changes["washout"] = min(cfg.washout, 50)
        return replace(cfg, **{**changes, **(params or {})})


PROFILES = {
    "smoke": Profile(
        "smoke",
        trials=4,
        n_tuning_seeds=3,
        n_eval_seeds=2,
        n_nodes=40,
        n_inputs=4,
        space="smoke",
        max_t_train=300,
    ),
    "quick": Profile(
        "quick", trials=6, n_tuning_seeds=3, n_eval_seeds=3, n_nodes=500, n_inputs=25, space="wide"
    ),
    "paper": Profile(
        "paper",
        trials=50,
        n_tuning_seeds=3,
        n_eval_seeds=10,
        n_nodes=500,
        n_inputs=25,
        space="wide",
    ),
}


def get_profile(name: str) -> Profile:
    """The profile called ``name``; a clear error for an unknown one."""
    if name not in PROFILES:
        raise NwnbookError(f"profile must be one of {', '.join(PROFILES)}; got {name!r}")
    return PROFILES[name]


def book_profile() -> Profile:
    """The profile the book is built with: ``$NWNBOOK_PROFILE`` (default ``quick``)."""
    return get_profile(os.environ.get("NWNBOOK_PROFILE", "quick"))


def results_root() -> Path:
    """Where results live: ``$NWNBOOK_RESULTS`` (``make book`` sets the repository's
    ``results/``), else ``results`` under the current directory."""
    return Path(os.environ.get("NWNBOOK_RESULTS", "results"))
