"""One factor at a time: a case's runs at each value of one configuration field.

A sweep is a set of evaluations (:func:`nwnbook.pipeline.protocol.run_cached`, in one
pool of workers), one per value, on the same realisations and the same windows of the series
(:meth:`~nwnbook.pipeline.profiles.Profile.realisations`), so that two values can be
compared run by run (:func:`paired_effect`). Evaluations are named
``<prefix>-<case>-<field>-<value>`` (``<prefix>-<case>-defaults`` for the default value,
shared by every sweep of the case) and kept under the profile's results, so a rebuild
reads them back. The studies beyond the paper (:mod:`nwnbook.pipeline.beyond`) and
the factor studies of the departures (:mod:`nwnbook.pipeline.departures`) are sweeps.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..errors import NwnbookError
from ..task import Case
from .layout import ResultsLayout
from .profiles import Profile
from .protocol import EvaluationPlan, run_cached
from .records import Evaluation, Stat

__all__ = ["paired_effect", "sweep", "sweep_plans"]


def _slug(value) -> str:
    return "all" if value is None else str(value).lower()


def sweep_plans(
    profile: Profile,
    case: Case,
    field: str,
    values: Sequence,
    seeds: Sequence[int],
    prefix: str,
    n_windows: int = 1,
    base: dict | None = None,
) -> dict:
    """The evaluations of :func:`sweep`, before they run: ``{value: EvaluationPlan}``."""
    out = {}
    default = getattr(profile.configure(case, base), field)
    for value in values:
        params = {**(base or {}), field: value}
        configs = profile.realisations(case, seeds, params, 500, n_windows=n_windows)
        # The default value's runs are one evaluation, whichever sweep asks for them.
        shared = value == default and not base
        what = "defaults" if shared else f"{field}-{_slug(value)}"
        out[value] = EvaluationPlan(
            f"{prefix}-{case.slug}-{what}",
            case,
            tuple(configs),
            source=f"{prefix}-{field}",
            params=params,
        )
    return out


def sweep(
    profile: Profile,
    layout: ResultsLayout,
    case: Case,
    field: str,
    values: Sequence,
    seeds: Sequence[int],
    prefix: str,
    n_windows: int = 1,
    base: dict | None = None,
    workers: int | None = None,
    progress: bool = False,
) -> dict:
    """Evaluations of ``case`` at each value of ``field`` (the profile's defaults otherwise),
    all in one pool of workers (:func:`~nwnbook.pipeline.protocol.run_cached`).

    Parameters
    ----------
    profile, layout
        The budget and where the results go.
    case : Case
    field : str
        A field of :class:`~nwnbook.task.experiment.ExperimentConfig`.
    values : sequence
        Its values (``None`` where the field allows it).
    seeds : sequence of int
        The realisations (exploration seeds for a choice, evaluation seeds for a report).
    prefix : str
        First part of the evaluation names and the runs folder.
    n_windows : int
        Windows of the series per realisation.
    base : dict, optional
        Other fields held at a value of their own in every run of the sweep.

    Returns
    -------
    dict
        ``{value: Evaluation}`` in the order of ``values``.
    """
    plans = sweep_plans(profile, case, field, values, seeds, prefix, n_windows, base)
    evaluations = run_cached(list(plans.values()), layout, workers=workers, progress=progress)
    return dict(zip(plans, evaluations, strict=True))


def paired_effect(reference: Evaluation, other: Evaluation, metric: str) -> Stat:
    """Statistics of ``other - reference`` for ``metric``, run by run.

    The two evaluations must hold the same realisations and autonomous windows in the
    same order (as two values of one :func:`sweep` do, even of the training length:
    :mod:`nwnbook.task.windows` anchors the window, not the start of the run); pairing
    removes the spread that both share (network, electrodes, window), so the s.d. of the
    differences measures the factor.
    """

    def where(r) -> tuple[int, int]:  # realisation and first autonomous step
        return r.config.network_seed, r.config.series_offset + r.config.teacher_inputs

    pairs = list(zip(reference.records, other.records, strict=False))
    same = len(reference.records) == len(other.records) and all(
        where(a) == where(b) for a, b in pairs
    )
    if not same:
        raise NwnbookError(
            f"evaluations {reference.name!r} and {other.name!r} do not hold the same "
            "realisations and windows, so their runs cannot be paired"
        )
    return Stat.of(np.array([b.metrics[metric] - a.metrics[metric] for a, b in pairs]))
