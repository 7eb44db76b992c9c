"""Set-up shared by the chapters of the book, so that they hold narrative and plots only.

The build's profile and results root come from the environment
(:func:`nwnbook.pipeline.profiles.book_profile`,
:func:`nwnbook.pipeline.profiles.results_root`); Optuna's per-trial log lines are
silenced and every figure uses one style.
"""

from __future__ import annotations

import warnings

from ..pipeline.layout import ResultsLayout
from ..pipeline.profiles import Profile, book_profile, results_root
from ..pipeline.tables import METHOD_LABEL

__all__ = ["LABEL", "STYLE", "chapter_setup"]

LABEL = METHOD_LABEL
"""How the book names the two readouts."""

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
