"""Where results live: every path under ``<results>/<profile>/`` in one place.

=========================================  ===========================================
path                                       content
=========================================  ===========================================
``optuna.journal``                         the profile's Optuna studies (default)
``evaluation/<name>.json``                 an evaluation (:class:`.records.Evaluation`)
``evaluation/runs/<group>/<run>.npz``      one run's trajectories and record
``table-<case>-<source>.{md,csv,json}``    one case's table (``nwnbook evaluate``)
``table1.{md,csv,json}``                   Table 1 of the four cases (``reproduce``)
``table-<series>.{md,csv,json}``           every method on another series (``reproduce --series``)
``reproduce.json``                         cost and history of ``nwnbook reproduce``
=========================================  ===========================================

Examples
--------
>>> from nwnbook.task import Case
>>> layout = ResultsLayout("results", "quick")
>>> layout.evaluation(evaluation_name(Case("vn", 18), "best")).as_posix()
'results/quick/evaluation/vn-tau18-best.json'
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..task import Case, ExperimentConfig

__all__ = ["ResultsLayout", "evaluation_name", "run_file"]


def evaluation_name(case: Case, source: str, n_windows: int = 1) -> str:
    """The name of a case's evaluation with hyperparameters from ``source``
    (``-w<n_windows>`` appended for several windows per realisation)."""
    return f"{case.slug}-{source}" + (f"-w{n_windows}" if n_windows > 1 else "")


def run_file(config: ExperimentConfig) -> str:
    """File name of a saved run: ``<method>-<series slug>-seed<network_seed>-at<series
    offset>.npz`` (``-at...`` only when the offset is not 0)."""
    at = f"-at{config.series_offset}" if config.series_offset else ""
    return f"{config.method}-{config.series.slug}-seed{config.network_seed}{at}.npz"


@dataclass(frozen=True)
class ResultsLayout:
    """The files of one profile under a results root.

    Parameters
    ----------
    root : path
        The results root (``results/`` by default; ``$NWNBOOK_RESULTS`` in the book).
    profile : str
        The profile's name (``smoke``, ``quick``, ``paper``).
    """

    root: Path | str
    profile: str

    def __post_init__(self) -> None:
        object.__setattr__(self, "root", Path(self.root))

    @property
    def base(self) -> Path:
        """``<root>/<profile>``."""
        return self.root / self.profile

    @property
    def journal(self) -> Path:
        """The default Optuna storage of the profile."""
        return self.base / "optuna.journal"

    @property
    def evaluations(self) -> Path:
        """The folder of the profile's evaluation files."""
        return self.base / "evaluation"

    def evaluation(self, name: str) -> Path:
        """The JSON file of evaluation ``name``."""
        return self.evaluations / f"{name}.json"

    def runs(self, name: str) -> Path:
        """The folder of the saved runs of evaluation ``name`` (one folder each)."""
        return self.evaluations / "runs" / name

    def case_table(self, case: Case, source: str, n_windows: int = 1) -> Path:
        """Stem of one case's table (``.md``, ``.csv``, ``.json``)."""
        return self.base / f"table-{evaluation_name(case, source, n_windows)}"

    @property
    def table1(self) -> Path:
        """Stem of Table 1 (``.md``, ``.csv``, ``.json``)."""
        return self.base / "table1"

    def series_table(self, series) -> Path:
        """Stem of the table of every method on another series (``reproduce --series``)."""
        return self.base / f"table-{series.slug}"

    @property
    def departures(self) -> Path:
        """Stem of the factor studies' effect table (``.md``, ``.csv``, ``.json``)."""
        return self.base / "departures"

    @property
    def reproduce_log(self) -> Path:
        """The cost and history of ``nwnbook reproduce``."""
        return self.base / "reproduce.json"
