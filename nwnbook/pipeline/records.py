"""Typed records of results: one run, a summary over runs, an evaluation; JSON both ways.

The chapters and the command line read these instead of nested dictionaries:
``evaluation.summary["accuracy_100"].mean`` is the mean autonomous accuracy.

Examples
--------
>>> s = Stat.of([0.8, 0.9, 1.0])
>>> s.pm(2), s.n
('0.90 ± 0.10', 3)
>>> Stat.from_json(s.to_json()) == s
True
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..errors import NwnbookError
from ..task import Case, ExperimentConfig, ExperimentResult, metric_key
from ..task.metrics import summary_keys
from ..task.series import series_from_dict

__all__ = [
    "EVALUATION_FORMAT",
    "Evaluation",
    "RunRecord",
    "Stat",
    "Summary",
    "content_digest",
    "file_digest",
]

EVALUATION_FORMAT = 4
"""Version of the evaluation files; a file of another version is recomputed
(2: a divergence after step 100 no longer voids the T = 100 metrics; 3: typed records,
series sources and metric windows in the configuration; 4: NRMSE and accuracy over the
range of the whole series beside those over the window's range)."""


def file_digest(path: str | Path) -> str:
    """SHA-256 (hex) of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def content_digest(data: dict) -> str:
    """SHA-256 (hex) of a JSON record's content (canonical: sorted keys), its own
    ``digest`` entry left out."""
    body = {k: v for k, v in data.items() if k != "digest"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


@dataclass(frozen=True)
class Stat:
    """Mean, s.d. (ddof 1 when n > 1, else 0), min, max and median of a metric over runs."""

    mean: float
    sd: float
    min: float
    max: float
    median: float
    n: int

    @classmethod
    def of(cls, values) -> Stat:
        """The statistics of ``values`` (at least one)."""
        v = np.asarray(values, dtype=float)
        if v.size == 0:
            raise NwnbookError("a statistic needs at least one value")
        return cls(
            mean=float(v.mean()),
            sd=float(v.std(ddof=1)) if v.size > 1 else 0.0,
            min=float(v.min()),
            max=float(v.max()),
            median=float(np.median(v)),
            n=int(v.size),
        )

    @property
    def se(self) -> float:
        """Standard error of the mean, ``sd / sqrt(n)``.

        Examples
        --------
        >>> round(Stat.of([0.9, 0.8, 0.85, 0.75]).se, 4)
        0.0323
        """
        return self.sd / float(np.sqrt(self.n))

    def pm(self, digits: int = 3) -> str:
        """``mean ± sd`` with ``digits`` decimals."""
        return f"{self.mean:.{digits}f} ± {self.sd:.{digits}f}"

    def to_json(self) -> dict:
        """Plain dictionary."""
        return asdict(self)

    @classmethod
    def from_json(cls, data: dict) -> Stat:
        """Read :meth:`to_json`."""
        return cls(**data)


@dataclass(frozen=True)
class RunRecord:
    """One run: its configuration, metrics, cost and saved file.

    Attributes
    ----------
    config : ExperimentConfig
    metrics : dict
        As in :attr:`nwnbook.task.experiment.ExperimentResult.metrics`.
    wall_s, cpu_s : float
        Wall-clock and CPU seconds of the run.
    solver : str
        The preconditioner used (nanowire methods), or the baseline's name.
    on_fraction_end : float or None
        Fraction of junctions ON at the end (None for a software baseline).
    file : str or None
        The saved trajectories (``.npz``, relative to the evaluation's runs folder).
    file_sha256 : str or None
        SHA-256 of that file when it was written (:func:`file_digest`); the results cache
        reuses a run only while its file still has it.
    """

    config: ExperimentConfig
    metrics: dict
    wall_s: float
    cpu_s: float
    solver: str
    on_fraction_end: float | None
    file: str | None = None
    file_sha256: str | None = None

    def metric(self, name: str, window: int | None = None):
        """The value of metric ``name`` over ``window`` steps (None: an unwindowed one)."""
        return self.metrics[metric_key(name, window)]

    @property
    def score(self) -> float:
        """Autonomous accuracy over the score window (the paper's T = 100)."""
        return self.metric("accuracy", self.config.score_window)

    @classmethod
    def of(
        cls,
        result: ExperimentResult,
        cpu_s: float,
        file: str | None = None,
        file_sha256: str | None = None,
    ) -> RunRecord:
        """The record of a finished run."""
        return cls(
            config=result.config,
            metrics=result.metrics,
            wall_s=result.info["wall_s"],
            cpu_s=cpu_s,
            solver=result.info["solver"],
            on_fraction_end=result.info.get("on_fraction_end"),
            file=file,
            file_sha256=file_sha256,
        )

    def to_json(self) -> dict:
        """Plain dictionary (the configuration as
        :meth:`~nwnbook.task.experiment.ExperimentConfig.to_dict`)."""
        return {
            "config": self.config.to_dict(),
            "metrics": self.metrics,
            "wall_s": self.wall_s,
            "cpu_s": self.cpu_s,
            "solver": self.solver,
            "on_fraction_end": self.on_fraction_end,
            "file": self.file,
            "file_sha256": self.file_sha256,
        }

    @classmethod
    def from_json(cls, data: dict) -> RunRecord:
        """Read :meth:`to_json`."""
        return cls(**{**data, "config": ExperimentConfig.from_dict(data["config"])})


@dataclass(frozen=True)
class Summary:
    """Statistics of every reported metric over a set of runs.

    Attributes
    ----------
    n : int
        Runs.
    diverged : int
        Runs that diverged within their horizon.
    stats : dict of str to Stat
        By metric key (:func:`nwnbook.task.metrics.summary_keys`).
    score_window : int
        The window of the headline accuracy.
    score_non_diverged : Stat or None
        Accuracy over the score window of the runs that did not diverge inside it.
    """

    n: int
    diverged: int
    stats: dict[str, Stat]
    score_window: int
    score_non_diverged: Stat | None = None

    def __getitem__(self, key: str) -> Stat:
        if key not in self.stats:
            raise KeyError(f"no summary of {key!r}; have {', '.join(self.stats)}")
        return self.stats[key]

    def __contains__(self, key: str) -> bool:
        return key in self.stats

    def metric(self, name: str, window: int | None = None) -> Stat:
        """The statistics of metric ``name`` over ``window`` steps."""
        return self[metric_key(name, window)]

    @property
    def score(self) -> Stat:
        """Autonomous accuracy over the score window."""
        return self.metric("accuracy", self.score_window)

    @classmethod
    def of(cls, records: list[RunRecord]) -> Summary:
        """Summarise runs that share their metric windows."""
        if not records:
            raise NwnbookError("a summary needs at least one run")
        cfg = records[0].config
        keys = summary_keys(cfg.score_window, cfg.long_window)
        stats = {}
        for key in keys:
            values = [r.metrics[key] for r in records if key in r.metrics]
            if values:
                stats[key] = Stat.of(values)
        score = metric_key("accuracy", cfg.score_window)
        hit = metric_key("diverged", cfg.score_window)
        kept = [
            r.metrics[score]
            for r in records
            if score in r.metrics and not r.metrics.get(hit, r.metrics["diverged"])
        ]
        return cls(
            n=len(records),
            diverged=int(sum(bool(r.metrics["diverged"]) for r in records)),
            stats=stats,
            score_window=cfg.score_window,
            score_non_diverged=Stat.of(kept) if kept else None,
        )

    def to_json(self) -> dict:
        """Plain dictionary."""
        return {
            "n": self.n,
            "diverged": self.diverged,
            "stats": {k: s.to_json() for k, s in self.stats.items()},
            "score_window": self.score_window,
            "score_non_diverged": (
                self.score_non_diverged.to_json() if self.score_non_diverged else None
            ),
        }

    @classmethod
    def from_json(cls, data: dict) -> Summary:
        """Read :meth:`to_json`."""
        kept = data.get("score_non_diverged")
        return cls(
            n=data["n"],
            diverged=data["diverged"],
            stats={k: Stat.from_json(v) for k, v in data["stats"].items()},
            score_window=data["score_window"],
            score_non_diverged=Stat.from_json(kept) if kept else None,
        )


@dataclass(frozen=True)
class Evaluation:
    """Runs of one hyperparameter set on several realisations, and their summary.

    Attributes
    ----------
    name : str
        The evaluation's name (its file is ``evaluation/<name>.json``).
    case : Case
        Method and series.
    source : str
        Where the hyperparameters came from (``best``, ``default``, ``paper`` or a
        study's name).
    origin : dict
        For ``best``: the study, storage, trial count and best tuning value.
    params : dict
        The hyperparameters that override the base preset.
    base_preset : str
        ``default`` or ``paper``.
    profile : str
    seeds : list of int
        The realisations (network, electrode and weight seeds).
    records : list of RunRecord
    summary : Summary
    provenance : dict
        Command, commit, versions, date, wall and CPU time.
    reused : bool
        Read from its file rather than computed now (not stored).
    """

    name: str
    case: Case
    source: str
    origin: dict
    params: dict
    base_preset: str
    profile: str
    seeds: list[int]
    records: list[RunRecord]
    summary: Summary
    provenance: dict
    reused: bool = field(default=False, compare=False)

    @property
    def configs(self) -> list[ExperimentConfig]:
        """The runs' configurations."""
        return [r.config for r in self.records]

    def median_record(self, metric: str) -> RunRecord:
        """The run with the median ``metric`` (the lower middle for an even count)."""
        recs = sorted(self.records, key=lambda r: r.metrics[metric])
        return recs[(len(recs) - 1) // 2]

    def to_json(self) -> dict:
        """Plain dictionary, with the format version and the configurations first."""
        return {
            "format": EVALUATION_FORMAT,
            "name": self.name,
            "case": {"method": self.case.method, "series": self.case.series.to_dict()},
            "source": self.source,
            "origin": self.origin,
            "params": self.params,
            "base_preset": self.base_preset,
            "profile": self.profile,
            "seeds": self.seeds,
            "configs": [c.to_dict() for c in self.configs],
            "records": [r.to_json() for r in self.records],
            "summary": self.summary.to_json(),
            "provenance": self.provenance,
        }

    @classmethod
    def from_json(cls, data: dict, reused: bool = True) -> Evaluation:
        """Read :meth:`to_json`."""
        case = Case(data["case"]["method"], series_from_dict(data["case"]["series"]))
        return cls(
            name=data["name"],
            case=case,
            source=data["source"],
            origin=data["origin"],
            params=data["params"],
            base_preset=data["base_preset"],
            profile=data["profile"],
            seeds=list(data["seeds"]),
            records=[RunRecord.from_json(r) for r in data["records"]],
            summary=Summary.from_json(data["summary"]),
            provenance=data["provenance"],
            reused=reused,
        )

    def save(self, path: str | Path) -> Path:
        """Write the evaluation as JSON, with the digest of its content
        (:func:`content_digest`), through a temporary file (never half-written)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        data = self.to_json()
        data["digest"] = content_digest(data)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(json.dumps(data, indent=2))
        tmp.replace(path)
        return path

    @classmethod
    def load(cls, path: str | Path) -> Evaluation:
        """Read an evaluation file (a clear error for a missing or damaged one)."""
        path = Path(path)
        if not path.exists():
            raise NwnbookError(f"{path}: no such evaluation file")
        try:
            data = json.loads(path.read_text())
            if data.get("format") != EVALUATION_FORMAT:
                raise NwnbookError(
                    f"{path} has format {data.get('format')!r}, not {EVALUATION_FORMAT}; "
                    "rerun the evaluation"
                )
            if "digest" in data and data["digest"] != content_digest(data):
                raise NwnbookError(
                    f"{path} was changed after it was written (its content no longer "
                    "matches its digest); delete it to recompute the evaluation"
                )
            return cls.from_json(data)
        except (ValueError, UnicodeDecodeError, KeyError, TypeError, AttributeError) as exc:
            raise NwnbookError(f"{path} cannot be read as an evaluation: {exc!r}") from None

    def damaged_runs(self, layout) -> list[str]:
        """The saved run files that are missing or no longer match their digest."""
        bad = []
        for r in self.records:
            if r.file is None:
                continue
            path = layout.runs(self.name) / r.file
            if not path.exists() or (r.file_sha256 and file_digest(path) != r.file_sha256):
                bad.append(str(path))
        return bad

    def load_run(self, record: RunRecord, layout) -> ExperimentResult:
        """The saved trajectories of one of this evaluation's runs."""
        if record.file is None:
            raise NwnbookError(f"run {record.config.network_seed} of {self.name} was not saved")
        return ExperimentResult.load(layout.runs(self.name) / record.file)
