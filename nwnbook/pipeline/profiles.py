"""Compute budgets of the protocol in one place: ``smoke``, ``quick``, ``paper``.

=========  ======  =====  ==============  ============  ======================  ===============
profile    trials  batch  tuning seeds    re-scoring    network                 purpose
=========  ======  =====  ==============  ============  ======================  ===============
smoke      4       2      3 (0-2)         top 2 on 3    40 nodes, 4 inputs      tests, CI
quick      6       4      3 (0-2)         top 2 on 3-5  paper size (500 nodes)  the quick book
paper      50      8      3 (0-2)         top 5 on 3-5  paper size              the paper
=========  ======  =====  ==============  ============  ======================  ===============

A study asks its trials in batches of ``tuning_batch`` (fixed by the profile, never by
the worker count: :mod:`nwnbook.pipeline.tuning`), then re-scores its ``rescore_top``
best trials on ``n_rescore_seeds`` further tuning realisations and picks the best on
all of them. Tuning seeds (0-99) never overlap the exploration (100-199) or evaluation
(1000+) seeds of :mod:`nwnbook.pipeline.runs`. Every profile places each realisation on its own
seeded window of the series (:mod:`nwnbook.task.windows`) and tunes on runs that must stay
bounded for the long horizon (``tuning_horizon`` = 500); ``window_draw="fixed"`` and
``tuning_horizon=100`` are the paper's literal protocol.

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

from ..errors import NwnbookError, check_int
from ..model.electrodes import n_free
from ..task import Case, ExperimentConfig, preset, window_offsets
from ..task.windows import WINDOW_DRAWS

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
        Default search space (:data:`nwnbook.pipeline.spaces.SPACES`).
    max_t_train : int or None
        Cap on the training length (smoke runs only).
    ridge_search : {"tpe", "grid"}
        How studies search the ridge ``lambda`` (:data:`nwnbook.pipeline.spaces.RIDGE_SEARCHES`).
    window_draw : {"seeded", "fixed"}
        Where runs lie on the series (:data:`nwnbook.task.windows.WINDOW_DRAWS`): a seeded
        offset per realisation, or the paper's one window for all.
    n_windows : int
        Windows per evaluation realisation (each a full run on the same network,
        electrodes and input weights); tuning uses one per realisation.
    tuning_horizon : int
        Closed-loop steps of a tuning run (>= the score window, 100). A run that diverges
        within them scores accuracy -1, so 500 rewards staying bounded over the long
        horizon; 100 is the paper's objective read literally (T = 100 only).
    tuning_batch : int
        Trials a study asks before it tells any of them (>= 1): the unit of parallel
        tuning, and part of what makes a study (its trials depend on it, never on the
        number of workers).
    rescore_top : int
        Best completed trials re-scored on the re-scoring realisations after the last
        batch (0: none; the best trial is then the best tuning score).
    n_rescore_seeds : int
        Re-scoring realisations: the tuning seeds after the objective's
        (:attr:`rescore_seeds`), never evaluated on.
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
    window_draw: str = "seeded"
    n_windows: int = 1
    tuning_horizon: int = 500
    tuning_batch: int = 4
    rescore_top: int = 0
    n_rescore_seeds: int = 0

    def __post_init__(self) -> None:
        if self.window_draw not in WINDOW_DRAWS:
            raise NwnbookError(
                f"window_draw must be one of {', '.join(WINDOW_DRAWS)}; got {self.window_draw!r}"
            )
        window_offsets(0, self.n_windows, self.window_draw)  # validates the pair
        check_int("tuning_horizon (>= the score window, 100)", self.tuning_horizon, low=100)
        check_int("tuning_batch", self.tuning_batch, low=1)
        check_int("rescore_top", self.rescore_top, low=0)
        free = len(TUNING_SEEDS) - self.n_tuning_seeds
        check_int(
            "n_rescore_seeds (tuning seeds left after the objective's)",
            self.n_rescore_seeds,
            low=1 if self.rescore_top else 0,
            high=free,
        )

    def literal(self) -> Profile:
        """This budget with the paper's protocol read literally: one fixed window for
        every realisation, tuning scored over T = 100 only; named ``<name>-literal``,
        so that its studies and results live in their own folder."""
        return replace(self, name=f"{self.name}-literal", window_draw="fixed", tuning_horizon=100)

    @property
    def base_name(self) -> str:
        """The built-in profile this one derives from (``quick`` for ``quick-literal``)."""
        return self.name.removesuffix("-literal")

    @property
    def objective_tag(self) -> str:
        """What the tuning objective depends on beyond the profile's budget, e.g.
        ``h500-seeded`` (part of every study's name, so that studies scored differently
        never share trials)."""
        return f"h{self.tuning_horizon}-{self.window_draw}"

    @property
    def tuning_seeds(self) -> tuple[int, ...]:
        """The tuning realisations."""
        return TUNING_SEEDS[: self.n_tuning_seeds]

    @property
    def rescore_seeds(self) -> tuple[int, ...]:
        """The re-scoring realisations: the next tuning seeds after :attr:`tuning_seeds`."""
        n = self.n_tuning_seeds
        return TUNING_SEEDS[n : n + self.n_rescore_seeds]

    def configure(
        self,
        case: Case,
        params: dict | None = None,
        horizon: int = 500,
        base: str = "default",
    ) -> ExperimentConfig:
        """The run configuration of ``case`` in this profile.

        The ``base`` preset (:func:`nwnbook.task.paper.preset`) is resized to the profile's
        network (an ESN gets as many units as the network has nodes; for smoke, the
        training cap too), then ``params`` (searched hyperparameters) override it, and an
        NVAR's washout is raised to its delay line if shorter. Tuning and evaluation
        both build their runs here, so they cannot drift apart.
        """
        cfg = preset(case.method, case.series, base)
        changes: dict = {
            "n_nodes": self.n_nodes,
            "n_inputs": self.n_inputs,
            "horizon": horizon,
            "n_readout": min(cfg.n_readout, n_free(self.n_nodes, self.n_inputs, cfg.n_ground)),
        }
        if case.method == "esn":
            changes["esn_units"] = self.n_nodes  # an ESN as large as the network
        if self.max_t_train is not None:
            changes["t_train"] = min(cfg.t_train, self.max_t_train)
            changes["washout"] = min(cfg.washout, 50)
        merged = {**changes, **(params or {})}
        if case.method in ("nvar", "nvar3"):  # the washout covers the delay line
            k = merged.get("nvar_delays", cfg.nvar_delays)
            stride = merged.get("nvar_stride", cfg.nvar_stride)
            merged["washout"] = max(merged.get("washout", cfg.washout), (k - 1) * stride)
        return replace(cfg, **merged)

    def realisations(
        self,
        case: Case,
        seeds,
        params: dict | None = None,
        horizon: int = 500,
        base: str = "default",
        n_windows: int = 1,
    ) -> list[ExperimentConfig]:
        """The runs of ``case`` on realisations ``seeds``: :meth:`configure`, then each
        seed's network, electrodes and weights and, ``n_windows`` times per seed, a
        window of the series (:func:`nwnbook.task.windows.window_offsets` with the
        profile's ``window_draw``: the autonomous window of window ``k`` of seed ``s``
        starts at the same point of the series whatever the training length). Seed-major
        order."""
        cfg = self.configure(case, params, horizon, base)
        draw, m = self.window_draw, cfg.teacher_inputs
        return [
            replace(cfg.with_seed(s), series_offset=offset)
            for s in seeds
            for offset in window_offsets(s, n_windows, draw, teacher_inputs=m)
        ]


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
        tuning_batch=2,
        rescore_top=2,
        n_rescore_seeds=1,
    ),
    "quick": Profile(
        "quick",
        trials=6,
        n_tuning_seeds=3,
        n_eval_seeds=3,
        n_nodes=500,
        n_inputs=25,
        space="wide",
        tuning_batch=4,
        rescore_top=2,
        n_rescore_seeds=3,
    ),
    "paper": Profile(
        "paper",
        trials=50,
        n_tuning_seeds=3,
        n_eval_seeds=10,
        n_nodes=500,
        n_inputs=25,
        space="wide",
        tuning_batch=8,
        rescore_top=5,
        n_rescore_seeds=3,
    ),
}


def get_profile(name: str | Profile) -> Profile:
    """The profile called ``name`` (a clear error for an unknown one); a
    :class:`Profile` is returned as it is."""
    if isinstance(name, Profile):
        return name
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
