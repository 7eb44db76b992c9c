"""What a study searches: the hyperparameter spaces, the ridge grid, the first trial.

This is the module to edit to change a search (paper section 2.5); the search itself
(sampler, batches, objective) is :mod:`nwnbook.pipeline.tuning`. Spaces are data
(:data:`SPACES`), by name and method:

``paper``
    The paper's: VN lambda in [1e-6, 1] (log), alpha in [0.005, 2], N_r,VN in [10, 474]
    (the paper's 497 exceeds the free nodes), T in [0.05, 1] s, t_train fixed at 1,000;
    non-VN lambda in [1e-6, 1e-1] (log), alpha in [0.04, 0.7], t_train in
    [20,000, 40,000].
``wide``
    Widened where the paper's own values or this model's exploration lie outside:
    alpha up to 4 (the paper's VN alpha is 3.094), lambda down to 1e-9, VN t_train up
    to 5,000, non-VN t_train from 2,000; and the baselines' spaces.
``lean``
    ``wide`` without the training length (held at the defaults): for the studies that
    tune many cases or large networks (:mod:`nwnbook.pipeline.beyond`).
``smoke``
    Tiny ranges for tests.

Examples
--------
>>> [d.name for d in searched("paper", "nonvn", "grid")]
['alpha', 't_train']
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import NwnbookError
from ..task import Case
from ..task.experiment import METHODS
from .profiles import Profile

__all__ = [
    "RIDGE_SEARCHES",
    "SPACES",
    "Dimension",
    "check_ridge_search",
    "ridge_grid",
    "searched",
    "space_dimensions",
    "start_params",
]


@dataclass(frozen=True)
class Dimension:
    """One searched hyperparameter (a field of :class:`ExperimentConfig`) and its range."""

    name: str
    low: float
    high: float
    log: bool = False
    integer: bool = False

    def __post_init__(self) -> None:
        if not (self.low < self.high) or (self.log and self.low <= 0):
            raise NwnbookError(
                f"search dimension {self.name!r} must have low < high (and low > 0 when "
                f"log), got [{self.low}, {self.high}]"
            )

    def suggest(self, trial):
        """Draw the value of this dimension for an Optuna trial."""
        if self.integer:
            return trial.suggest_int(self.name, int(self.low), int(self.high), log=self.log)
        return trial.suggest_float(self.name, self.low, self.high, log=self.log)


D = Dimension
SPACES: dict[str, dict[str, tuple[Dimension, ...]]] = {
    "paper": {
        "vn": (
            D("ridge", 1e-6, 1.0, log=True),
            D("alpha", 0.005, 2.0),
            D("n_readout", 10, 474, integer=True),
            D("period", 0.05, 1.0),
        ),
        "nonvn": (
            D("ridge", 1e-6, 1e-1, log=True),
            D("alpha", 0.04, 0.7),
            D("t_train", 20_000, 40_000, integer=True),
        ),
    },
    "wide": {
        "vn": (
            D("ridge", 1e-9, 1.0, log=True),
            D("alpha", 0.05, 4.0, log=True),
            D("n_readout", 10, 474, integer=True),
            D("period", 0.05, 1.0, log=True),
            D("t_train", 1000, 5000, integer=True),
        ),
        "nonvn": (
            D("ridge", 1e-9, 1e-1, log=True),
            D("alpha", 0.04, 2.0, log=True),
            D("t_train", 2000, 40_000, integer=True),
        ),
        "esn": (
            D("ridge", 1e-10, 1e-2, log=True),
            D("alpha", 0.05, 2.0, log=True),
            D("esn_radius", 0.1, 1.5),
            D("esn_leak", 0.05, 1.0, log=True),
            D("t_train", 1000, 10_000, integer=True),
        ),
        **{
            nvar: (
                D("ridge", 1e-10, 1e-2, log=True),
                D("nvar_delays", 1, 10, integer=True),
                D("nvar_stride", 1, 12, integer=True),
                D("t_train", 1000, 10_000, integer=True),
            )
            for nvar in ("nvar", "nvar3")
        },
    },
    "smoke": {
        "vn": (
            D("ridge", 1e-6, 1.0, log=True),
            D("alpha", 0.1, 2.0),
            D("n_readout", 5, 30, integer=True),
            D("period", 0.05, 0.2),
        ),
        "nonvn": (
            D("ridge", 1e-8, 1e-2, log=True),
            D("alpha", 0.1, 2.0),
            D("t_train", 100, 300, integer=True),
        ),
        "esn": (
            D("ridge", 1e-8, 1e-2, log=True),
            D("alpha", 0.1, 2.0),
            D("esn_radius", 0.3, 1.2),
        ),
        **{
            nvar: (
                D("ridge", 1e-8, 1e-2, log=True),
                D("nvar_delays", 1, 4, integer=True),
                D("nvar_stride", 1, 5, integer=True),
            )
            for nvar in ("nvar", "nvar3")
        },
    },
}
"""Search spaces by name and method (``paper``: the paper's ranges, nanowire methods only;
``wide``: wider ranges and the baselines; ``lean``: ``wide`` at the default training
length; ``smoke``: tests)."""
SPACES["lean"] = {
    method: tuple(d for d in dims if d.name != "t_train") for method, dims in SPACES["wide"].items()
}


def space_dimensions(space: str, method: str) -> tuple[Dimension, ...]:
    """The dimensions of ``space`` for ``method`` (a clear error for an unknown space or
    method, or an empty space)."""
    if method not in METHODS:
        raise NwnbookError(f"method must be one of {METHODS}, got {method!r}")
    if space not in SPACES:
        raise NwnbookError(f"space must be one of {', '.join(SPACES)}; got {space!r}")
    dims = SPACES[space].get(method, ())
    if not dims:
        raise NwnbookError(f"search space {space!r} is empty for method {method!r}")
    return dims


RIDGE_SEARCHES = ("tpe", "grid")
"""How a study searches the ridge ``lambda``: ``tpe`` (a dimension of the TPE search, like
every other hyperparameter) or ``grid`` (inside each trial, exactly, over
:func:`ridge_grid`: the trial simulates each realisation once and fits and runs one
readout per ``lambda`` from it, :func:`nwnbook.task.experiment.run_ridges`; TPE searches
only the hyperparameters that change the simulation)."""


def check_ridge_search(ridge_search: str) -> str:
    """``ridge_search`` if it is one of :data:`RIDGE_SEARCHES` (else a clear error)."""
    if ridge_search not in RIDGE_SEARCHES:
        raise NwnbookError(
            f"ridge_search must be one of {', '.join(RIDGE_SEARCHES)}; got {ridge_search!r}"
        )
    return ridge_search


def searched(space: str, method: str, ridge_search: str) -> tuple[Dimension, ...]:
    """The dimensions TPE searches: all, or all but the ridge when it is searched inside
    each trial."""
    dims = space_dimensions(space, method)
    if check_ridge_search(ridge_search) == "grid":
        dims = tuple(d for d in dims if d.name != "ridge")
    return dims


def ridge_grid(case: Case, profile: Profile, space: str) -> list[float]:
    """The ``lambda`` values a ``grid`` trial tries: one per decade of the space's ridge
    range, both ends included, plus the defaults' ``lambda`` (so the first trial, the
    defaults, is scored with its own readout too)."""
    (dim,) = [d for d in space_dimensions(space, case.method) if d.name == "ridge"]
    decades = round(np.log10(dim.high / dim.low))
    grid = {float(v) for v in np.geomspace(dim.low, dim.high, decades + 1)}
    default = profile.configure(case).ridge
    if dim.low <= default <= dim.high:
        grid.add(float(default))
    return sorted(grid)


def start_params(case: Case, profile: Profile, space: str, ridge_search: str = "tpe") -> dict:
    """The first trial of a new study: the profile's configuration of the project
    defaults (:data:`nwnbook.task.paper.DEFAULTS`), clipped into the search space, so that
    a study never reports worse than the defaults on its own tuning realisations."""
    base = profile.configure(case)
    out = {}
    for d in searched(space, case.method, ridge_search):
        value = min(max(getattr(base, d.name), d.low), d.high)
        out[d.name] = round(value) if d.integer else float(value)
    return out
