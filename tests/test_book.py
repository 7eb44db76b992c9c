"""The chapters' shared set-up: profile and results root from the environment."""

from __future__ import annotations

from pathlib import Path

import pytest

from nwnbook.report.style import STYLE, chapter_setup


def test_the_profile_and_results_root_come_from_the_environment(monkeypatch, tmp_path):
    import matplotlib.pyplot as plt

    monkeypatch.setenv("NWNBOOK_PROFILE", "smoke")
    monkeypatch.setenv("NWNBOOK_RESULTS", str(tmp_path))
    profile, layout = chapter_setup()
    assert profile.name == "smoke" and layout.root == Path(tmp_path)
    assert layout.base == Path(tmp_path) / "smoke"
    assert all(plt.rcParams[k] == v for k, v in STYLE.items())


def test_the_default_book_profile_is_quick(monkeypatch):
    monkeypatch.delenv("NWNBOOK_PROFILE", raising=False)
    assert chapter_setup()[0].name == "quick"


def test_an_unknown_book_profile_is_refused(monkeypatch):
    monkeypatch.setenv("NWNBOOK_PROFILE", "huge")
    with pytest.raises(ValueError, match="profile must be one of"):
        chapter_setup()
