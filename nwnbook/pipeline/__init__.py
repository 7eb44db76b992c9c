"""The pipeline: compute budgets, the results layout, many runs, tuning, the protocol.

Data flows from a profile (:mod:`~nwnbook.pipeline.profiles`) to run configurations,
through many runs in parallel (:mod:`~nwnbook.pipeline.runs`) and Optuna studies
(:mod:`~nwnbook.pipeline.tuning`), to evaluations (:mod:`~nwnbook.pipeline.protocol`)
saved as typed records (:mod:`~nwnbook.pipeline.records`) at the paths of one
:class:`~nwnbook.pipeline.layout.ResultsLayout`, and to tables
(:mod:`~nwnbook.pipeline.tables`), each with provenance
(:mod:`~nwnbook.pipeline.provenance`). :mod:`~nwnbook.pipeline.bench` measures the
simulator's speed. Optuna is imported only where a study is touched.
"""

from .layout import ResultsLayout
from .profiles import PROFILES, Profile, get_profile
from .records import Evaluation, RunRecord, Stat, Summary

__all__ = [
    "PROFILES",
    "Evaluation",
    "Profile",
    "ResultsLayout",
    "RunRecord",
    "Stat",
    "Summary",
    "get_profile",
]
