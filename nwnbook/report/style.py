"""Set-up shared by the chapters of the book, so that they hold narrative and plots only.

The build's profile and results root come from the environment
(:func:`nwnbook.pipeline.profiles.book_profile`,
:func:`nwnbook.pipeline.profiles.results_root`); Optuna's per-trial log lines are
silenced and every figure uses one style. :func:`case_label` names a case the same way
in every figure and table, :func:`glue_figure` hands a figure to the book, and
:func:`glue_budget` names the compute budget behind a page's numbers.

Examples
--------
>>> from nwnbook.task import Case
>>> case_label(Case("nonvn", 21))
'non-VN, τ = 21'
>>> from nwnbook.pipeline.profiles import get_profile
>>> budget_text(get_profile("quick"), tuned=False)
'the quick profile: 3 fresh evaluation realisations per setting, default hyperparameters'
"""

from __future__ import annotations

import warnings

from ..pipeline.layout import ResultsLayout
from ..pipeline.profiles import Profile, book_profile, results_root
from ..pipeline.tables import METHOD_LABEL
from ..task import Case

__all__ = [
    "LABEL",
    "STYLE",
    "budget_text",
    "case_label",
    "chapter_setup",
    "glue_budget",
    "glue_figure",
    "study_budget_text",
    "tuning_text",
]

LABEL = METHOD_LABEL
"""How the book names the methods."""

STYLE = {"figure.dpi": 110, "axes.spines.top": False, "axes.spines.right": False}
"""Matplotlib settings of every figure in the book."""


def chapter_setup() -> tuple[Profile, ResultsLayout]:
    """Apply the book's figure style, quiet Optuna, and return the profile and its layout."""
    import matplotlib.pyplot as plt
    from tqdm import TqdmWarning

    with warnings.catch_warnings():
        # Optuna imports tqdm.auto, which warns in a kernel without ipywidgets; the
        # book shows no progress bars.
        warnings.simplefilter("ignore", TqdmWarning)
        import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    plt.rcParams.update(STYLE)
    profile = book_profile()
    return profile, ResultsLayout(results_root(), profile.name)


def case_label(case: Case, sep: str = ", ") -> str:
    """``VN, τ = 18``: the readout and the series of a case, joined by ``sep``.

    A series other than Mackey–Glass is named by its ``label``.
    """
    series = f"τ = {case.tau}" if case.tau is not None else case.series.label
    return f"{LABEL[case.method]}{sep}{series}"


def glue_figure(name: str, fig) -> None:
    """Glue ``fig`` under ``name`` for a ``{glue:figure}`` directive, without showing it
    in the cell, and close it."""
    import matplotlib.pyplot as plt
    from myst_nb import glue

    glue(name, fig, display=False)
    plt.close(fig)


def budget_text(profile: Profile, tuned: bool = True) -> str:
    """The compute budget of ``profile`` in words, for the page that shows its numbers.

    ``tuned=False`` names only the evaluation realisations (runs of fixed settings,
    on networks whose size the page states).
    """
    if not tuned:
        return (
            f"the {profile.name} profile: {profile.n_eval_seeds} fresh evaluation "
            "realisations per setting, default hyperparameters"
        )
    return (
        f"the {profile.name} profile: {profile.trials} Optuna trials per case on "
        f"{profile.n_tuning_seeds} tuning realisations ({tuning_text(profile)}), then "
        f"{profile.n_eval_seeds} fresh evaluation realisations of {profile.n_nodes}-node "
        "networks"
    )


def tuning_text(profile: Profile, seed: int = 0) -> str:
    """How a study of ``profile`` (seeded ``seed``, the commands' default) asks and
    chooses its trials, in words.

    Examples
    --------
    >>> from nwnbook.pipeline.profiles import get_profile
    >>> tuning_text(get_profile("paper"))
    'batches of 8, seed 0; the top 5 re-scored on 3 more realisations'
    """
    text = f"batches of {profile.tuning_batch}, seed {seed}"
    if profile.rescore_top:
        text += (
            f"; the top {profile.rescore_top} re-scored on {profile.n_rescore_seeds} more "
            f"realisation{'s' if profile.n_rescore_seeds > 1 else ''}"
        )
    return text


def study_budget_text(profile: Profile) -> str:
    """The budget of the tuned studies beyond the paper
    (:func:`nwnbook.pipeline.beyond.study_profile`) in words."""
    from ..pipeline.beyond import study_profile

    p = study_profile(profile)
    space = (
        "the smoke space"
        if p.space == "smoke"
        else "the wide ranges at the default training length"
    )
    return (
        f"the study budget of the {profile.name} profile: {p.trials} Optuna trials per "
        f"study ({space}; the ridge λ searched exactly inside each trial, by TPE for VN) "
        f"on {p.n_tuning_seeds} tuning realisations ({tuning_text(p)}), then "
        f"{p.n_eval_seeds} fresh evaluation realisations"
    )


def glue_budget(profile: Profile, tuned: bool = True) -> None:
    """Glue :func:`budget_text` as ``profile-budget`` (cite it with ``{glue:text}``)."""
    from myst_nb import glue

    glue("profile-budget", budget_text(profile, tuned), display=False)
