"""What choosing a study's best trial on fresh data buys (the tuning chapter).

A study scores each trial on a few tuning realisations; the best of many such noisy
scores is biased upwards (the winner's curse). The study therefore re-scores its top
trials on further tuning realisations (:mod:`nwnbook.pipeline.tuning`). Here:

- :func:`rescored_trials`: each re-scored trial's two scores, and which was chosen;
- :func:`selection_bias`: tuning score minus re-score over the re-scored trials;
- :func:`choice_effects`: tuned minus defaults on the evaluation realisations, run by
  run, for the re-scored choice (``best``) and for the best tuning score alone
  (``best-tuning``, the choice without re-scoring);
- :func:`recorded_effects`: the same, read from a committed record of a whole
  ``nwnbook reproduce`` (``studies/record_reproduction.py``), old or new.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..task import Case, metric_key
from .layout import ResultsLayout
from .profiles import Profile
from .protocol import evaluation_plan, run_cached
from .records import Stat
from .sweeps import paired_effect

__all__ = [
    "CHOICES",
    "Rescored",
    "choice_effects",
    "recorded_effects",
    "rescored_trials",
    "selection_bias",
]

CHOICES = ("best", "best-tuning")
"""The tuned sources :func:`choice_effects` compares with the defaults."""


@dataclass(frozen=True)
class Rescored:
    """A re-scored trial: its ``number``, mean ``tuning`` score (the objective's
    realisations), mean ``rescore`` (the re-scoring realisations) and whether it was
    ``chosen``."""

    number: int
    tuning: float
    rescore: float
    chosen: bool

    @property
    def bias(self) -> float:
        """Tuning score minus re-score (> 0: the tuning score flattered the trial)."""
        return self.tuning - self.rescore


def rescored_trials(study) -> list[Rescored]:
    """The re-scored trials of a study, best tuning score first (none when the study
    has no re-scoring)."""
    from .tuning import chosen_trial

    _, selection = chosen_trial(study)
    scores = study.user_attrs.get("rescore", {})
    return [
        Rescored(
            number=n,
            tuning=scores[str(n)]["tuning_value"],
            rescore=scores[str(n)]["value"],
            chosen=n == selection["best_trial"],
        )
        for n in selection["rescored"]
    ]


def selection_bias(rescored: Sequence[Rescored]) -> Stat:
    """Statistics of :attr:`Rescored.bias` over ``rescored`` (at least one).

    Examples
    --------
    >>> selection_bias([Rescored(0, 0.9, 0.8, True), Rescored(1, 0.8, 0.8, False)]).pm(2)
    '0.05 ± 0.07'
    """
    return Stat.of([r.bias for r in rescored])


def choice_effects(
    profile: Profile,
    layout: ResultsLayout,
    cases: Sequence[Case],
    workers: int | None = None,
    progress: bool = False,
) -> dict[Case, dict[str, Stat]]:
    """Tuned minus defaults in accuracy over the score window on the profile's
    evaluation realisations, paired run by run
    (:func:`~nwnbook.pipeline.sweeps.paired_effect`), for each source of
    :data:`CHOICES`; the evaluations are run (in one pool) or read back.

    Returns
    -------
    dict
        ``{case: {"best": Stat, "best-tuning": Stat}}``.
    """
    sources = (*CHOICES, "default")
    plans = [
        evaluation_plan(c, profile, src, results=layout.root) for c in cases for src in sources
    ]
    found = iter(run_cached(plans, layout, workers, progress))
    out = {}
    for case in cases:
        evs = dict(zip(sources, (next(found) for _ in sources), strict=True))
        key = metric_key("accuracy", evs["default"].records[0].config.score_window)
        out[case] = {src: paired_effect(evs["default"], evs[src], key) for src in CHOICES}
    return out


def recorded_effects(record: dict) -> dict[str, dict[str, tuple[float, float | None]]]:
    """Tuned minus defaults in accuracy over T = 100 on the evaluation realisations, by
    case slug and source, as (mean, standard error), from a record of
    ``studies/record_reproduction.py``: its paired :func:`choice_effects` where it holds
    them (``best`` and ``best-tuning``), else (a record made before re-scoring) ``best``
    as the difference of the tuned and default evaluations' means over the same runs
    (the mean of the paired differences; its standard error is not in such a record).

    Examples
    --------
    >>> old = {"cases": [{"method": "vn", "tau": 18, "evaluations": {
    ...     "best": {"summary": {"accuracy_100": {"mean": 0.85}}},
    ...     "default": {"summary": {"accuracy_100": {"mean": 0.89}}}}}]}
    >>> mean, se = recorded_effects(old)["vn-tau18"]["best"]
    >>> round(mean, 3), se
    (-0.04, None)
    >>> stat = Stat.of([0.02, -0.01, 0.0, -0.025])
    >>> new = {"choice_effects": {"vn-tau18": {"best": stat.to_json()}}}
    >>> recorded_effects(new)["vn-tau18"]["best"] == (stat.mean, stat.se)
    True
    """
    if "choice_effects" in record:
        return {
            slug: {src: (st["mean"], Stat.from_json(st).se) for src, st in effects.items()}
            for slug, effects in record["choice_effects"].items()
        }
    out = {}
    for case in record["cases"]:
        evs = case["evaluations"]
        if "best" in evs and "default" in evs:
            tuned, default = (
                evs[s]["summary"]["accuracy_100"]["mean"] for s in ("best", "default")
            )
            out[Case(case["method"], case["tau"]).slug] = {"best": (tuned - default, None)}
    return out
