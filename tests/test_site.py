"""The built-site check (tools/check_site.py), and the built book when there is one."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("check_site", ROOT / "tools" / "check_site.py")
check_site = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(check_site)


def _site(tmp_path, pages: dict[str, str]) -> Path:
    (tmp_path / "index.html").write_text("<html></html>")
    for name, html in pages.items():
        (tmp_path / f"{name}.html").parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / f"{name}.html").write_text(html)
    return tmp_path


def test_the_toc_lists_the_intro_and_every_chapter():
    pages = check_site.toc_pages()
    assert pages[0] == "book/intro"
    assert {"notebooks/01_network", "notebooks/03_vn_vs_nonvn", "book/reproduction"} <= set(pages)
    assert all((ROOT / f"{p}.py").exists() or (ROOT / f"{p}.md").exists() for p in pages)


def test_a_complete_site_passes(tmp_path):
    site = _site(tmp_path, {"book/intro": "<p>text</p>", "notebooks/a": '<img src="x.png">'})
    assert check_site.check_site(site, ["book/intro", "notebooks/a"]) == []


def test_an_empty_build_is_reported(tmp_path):
    assert "build produced no site" in check_site.check_site(tmp_path, [])[0]


@pytest.mark.parametrize(
    ("html", "problem"),
    [
        ("<p>no figure</p>", "no figure"),
        ('<img src="x.png"><pre>Traceback (most recent call last):</pre>', "traceback"),
        ('<img src="x.png"><div class="output stderr">warn</div>', "stderr"),
    ],
)
def test_a_broken_chapter_is_reported(tmp_path, html, problem):
    site = _site(tmp_path, {"notebooks/a": html})
    (found,) = check_site.check_site(site, ["notebooks/a"])
    assert problem in found


def test_a_missing_page_is_reported(tmp_path):
    site = _site(tmp_path, {})
    assert "missing" in check_site.check_site(site, ["notebooks/a"])[0]


def test_the_built_book_is_complete():
    site = os.environ.get("NWNBOOK_BOOK_HTML")
    if not site:
        pytest.skip("no built book: set NWNBOOK_BOOK_HTML (.ci/run does after `make book`)")
    assert check_site.check_site(site) == []
