"""`jupyter-book build book`, the README's build command, in the smoke profile.

The real command as ``make book`` runs it (every chapter executed, the API reference
generated, nitpicky, warnings as errors) into a temporary output folder, with the smoke
profile's results computed into a temporary folder; then the built-site check of
tools/check_site.py. It takes a few minutes, so it is marked ``book``: deselect it with
``pytest -m "not book"``.
"""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("check_site", ROOT / "tools" / "check_site.py")
check_site = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(check_site)

# The equations of book/model.md that the chapters ({eq}) and the docstrings (:eq:) cite,
# with their numbers in the book: the paper's Eq. 1-5 keep the paper's numbers (the text
# says "paper Eq. 3" and shows (3)), the two supporting equations follow.
EQUATIONS = {
    "eq-junction-state": 1,
    "eq-mackey-glass": 2,
    "eq-readout": 3,
    "eq-ridge": 4,
    "eq-nrmse": 5,
    "eq-conductance": 6,
    "eq-kirchhoff": 7,
}


def _jupyter_book() -> list[str]:
    """The ``jupyter-book`` entry point of this interpreter's environment."""
    if importlib.util.find_spec("jupyter_book") is None:
        pytest.fail("jupyter-book is not installed: pip install -e '.[book]' (make test does)")
    script = Path(sys.executable).parent / "jupyter-book"
    if script.is_file():
        return [str(script)]
    return [sys.executable, "-c", "from jupyter_book.cli.main import main; main()"]


@pytest.mark.book
def test_jupyter_book_build_book(tmp_path):
    out = tmp_path / "book"
    env = {
        **os.environ,
        "NWNBOOK_PROFILE": "smoke",
        "NWNBOOK_RESULTS": str(tmp_path / "results"),
        "OPENBLAS_NUM_THREADS": "1",
    }
    cmd = [*_jupyter_book(), "build", "book", "--path-output", str(out), "-n", "-W", "--keep-going"]
    proc = subprocess.run(
        cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=3600, check=False
    )
    log = (proc.stdout + proc.stderr).splitlines()
    assert proc.returncode == 0, "\n".join([" ".join(cmd), *log[-80:]])

    html = out / "_build" / "html"
    assert check_site.check_site(html) == []
    model = (html / "model.html").read_text()
    numbers = re.findall(r'id="equation-([\w-]+)">\s*<span class="eqno">\((\d+)\)', model)
    assert {label: int(n) for label, n in numbers} == EQUATIONS
