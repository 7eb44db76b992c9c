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
    assert pages[0] == "intro"
    assert {"notebooks/01_network", "notebooks/03_vn_vs_nonvn", "reproduction", "api"} <= set(pages)
    # Paths are relative to the source root book/, whose notebooks/ links to the chapters.
    src = check_site.SOURCE
    assert all((src / f"{p}.py").is_file() or (src / f"{p}.md").is_file() for p in pages)
    chapters = {f"notebooks/{p.stem}" for p in (ROOT / "notebooks").glob("*.py")}
    assert chapters <= set(pages)


def test_one_configuration_and_one_toc():
    """book/ reads the top-level _config.yml and _toc.yml through symlinks, never copies."""
    for name in ("_config.yml", "_toc.yml", "notebooks"):
        link = ROOT / "book" / name
        assert link.is_symlink(), f"book/{name} must be a symlink"
        assert link.resolve() == (ROOT / name).resolve()


def test_a_complete_site_passes(tmp_path):
    site = _site(tmp_path, {"intro": "<p>text</p>", "notebooks/a": '<img src="x.png">'})
    assert check_site.check_site(site, ["intro", "notebooks/a"]) == []


def test_an_api_page_without_its_generated_pages_is_reported(tmp_path):
    site = _site(tmp_path, {"api": "<p>API</p>"})
    (found,) = check_site.check_site(site, ["api"])
    assert "api/nwnbook.html is missing" in found
    _site(tmp_path, {"api/nwnbook": "<p>the package</p>"})
    assert check_site.check_site(site, ["api"]) == []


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
