"""Set-up shared by the chapters of the book, so that they hold narrative and plots only.

The build's profile and results root come from the environment
(:func:`nwnbook.profiles.book_profile`, :func:`nwnbook.profiles.results_root`); Optuna's
per-trial log lines are silenced and every figure uses one style.
"""

from __future__ import annotations

import warnings
from pathlib import Path

from .profiles import Profile, book_profile, results_root

__all__ = ["LABEL", "STYLE", "chapter_setup"]

LABEL = {"vn": "VN", "nonvn": "non-VN"}
"""How the book names the two readouts."""

STYLE = {"figure.dpi": 110, "axes.spines.top": False, "axes.spines.right": False}
"""Matplotlib settings of every figure in the book."""


def chapter_setup() -> tuple[Profile, Path]:
    """Apply the book's figure style, quiet Optuna, and return (profile, results root)."""
    import matplotlib.pyplot as plt
    from tqdm import TqdmWarning

    with warnings.catch_warnings():
        # Optuna imports tqdm.auto, which warns in a kernel without ipywidgets; the
        # book shows no progress bars.
        warnings.simplefilter("ignore", TqdmWarning)
        import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    plt.rcParams.update(STYLE)
    return book_profile(), results_root()
