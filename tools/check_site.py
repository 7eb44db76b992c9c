"""Check a built Jupyter Book: every page of ``_toc.yml`` exists, chapters hold figures,
the API reference has its generated module pages, and no page shows error output.

A wrong Jupyter Book version (2.x on this layout) exits 0 and builds nothing, and a
chapter can fail quietly into a page with a traceback; ``make book`` runs this after the
build, and ``tests/test_site.py`` runs it on a built site and on broken examples.

Usage: ``python tools/check_site.py _build/quick/_build/html``
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "book"  # the source root of `jupyter-book build book`
FIGURE_PAGES = "notebooks/"  # chapters under this prefix must hold at least one figure
# Pages that autosummary generates (not in _toc.yml), required when their parent is listed.
GENERATED_PAGES = {"api": ["api/nwnbook"]}
BAD_MARKERS = {
    "Traceback (most recent call last)": "a Python traceback",
    'class="output stderr"': "stderr output",
    'class="output traceback"': "an error output",
}


def toc_pages(toc: Path = SOURCE / "_toc.yml") -> list[str]:
    """The ``root`` and every ``file:`` entry of the table of contents, in order.

    They are relative to the source root ``book/`` (which reads the top-level
    ``_toc.yml`` through a symlink), as are the page paths of the built site.
    """
    text = toc.read_text()
    return re.findall(r"^\s*(?:root|-?\s*file):\s*(\S+)\s*$", text, flags=re.M)


def check_site(html_dir: str | Path, pages: list[str] | None = None) -> list[str]:
    """Problems found in the built site (an empty list when it is complete)."""
    html_dir = Path(html_dir)
    if not (html_dir / "index.html").is_file():
        return [f"{html_dir / 'index.html'} is missing: the build produced no site"]
    problems = []
    for page in pages if pages is not None else toc_pages():
        path = html_dir / f"{page}.html"
        problems += [
            f"{html_dir / sub}.html is missing (generated for {page})"
            for sub in GENERATED_PAGES.get(page, [])
            if not (html_dir / f"{sub}.html").is_file()
        ]
        if not path.is_file():
            problems.append(f"{path} is missing")
            continue
        html = path.read_text(errors="replace")
        if page.startswith(FIGURE_PAGES) and "<img" not in html:
            problems.append(f"{path} has no figure")
        problems += [
            f"{path} shows {what}" for marker, what in BAD_MARKERS.items() if marker in html
        ]
    return problems


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    problems = check_site(argv[0])
    for p in problems:
        print(f"book: {p}", file=sys.stderr)
    if not problems:
        print(f"book: {len(toc_pages())} pages present in {argv[0]}, no error output")
    return 1 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
