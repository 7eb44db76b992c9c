"""numba's cache is keyed by the package source, so a stale kernel is never loaded."""

from __future__ import annotations

import os
import subprocess
import sys
from types import SimpleNamespace

from nwnbook import compiled


def test_the_digest_changes_when_any_source_file_changes(tmp_path):
    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "b.py").write_text("y = 2\n")
    before = compiled.source_digest(tmp_path)
    assert compiled.source_digest(tmp_path) == before
    (tmp_path / "sub" / "b.py").write_text("y = 3\n")
    assert compiled.source_digest(tmp_path) != before


def test_importing_nwnbook_points_numba_at_the_digest_folder(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    code = "import nwnbook, numba; print(numba.config.CACHE_DIR)"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    expected = tmp_path / "nwnbook" / "numba" / compiled.source_digest()
    assert out.stdout.strip() == str(expected), out.stderr


def test_a_cache_folder_set_by_the_user_is_kept(monkeypatch, tmp_path):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert compiled.configure_cache() is None
    assert os.environ["NUMBA_CACHE_DIR"] == str(tmp_path)


def test_a_folder_nwnbook_chose_for_an_older_source_is_replaced(monkeypatch, tmp_path):
    # A child process inherits the parent's choice; the source may have changed since.
    stale = str(tmp_path / "nwnbook" / "numba" / "0123456789abcdef")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("NUMBA_CACHE_DIR", stale)
    monkeypatch.setenv("NWNBOOK_NUMBA_CACHE_DIR", stale)
    monkeypatch.setattr(compiled, "sys", SimpleNamespace(modules={}))  # keep numba's settings
    path = compiled.configure_cache()
    assert path == tmp_path / "nwnbook" / "numba" / compiled.source_digest()
    assert os.environ["NUMBA_CACHE_DIR"] == str(path)


def test_an_unwritable_cache_home_falls_back_to_the_temporary_folder(monkeypatch, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))  # a file: no folder below it
    monkeypatch.setattr(compiled.tempfile, "gettempdir", lambda: str(tmp_path))
    assert compiled.cache_root().parent.parent == tmp_path
