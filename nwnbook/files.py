"""The package's files: the ``.npz`` suffix, extensions added to stems that may hold
dots, writability checks before long work, and reading ``.npz`` files with damage
reported by name.

Examples
--------
>>> npz_path("run")
PosixPath('run.npz')
>>> npz_path("run.npz")
PosixPath('run.npz')
>>> with_extension("table-rossler-x-dt0.15", ".json")   # with_suffix would cut ".15"
PosixPath('table-rossler-x-dt0.15.json')
"""

from __future__ import annotations

import os
import zipfile
import zlib
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .errors import NwnbookError

__all__ = ["check_writable", "npz_path", "open_npz", "with_extension", "writable_dir"]

_DAMAGE = (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, zlib.error)
"""What NumPy raises on a truncated, corrupt or incomplete ``.npz``."""


def npz_path(path: str | Path) -> Path:
    """``path`` with the ``.npz`` suffix NumPy would append (so the file written and
    the name reported are the same)."""
    path = Path(path)
    return path if path.suffix == ".npz" else path.with_name(path.name + ".npz")


def with_extension(stem: str | Path, extension: str) -> Path:
    """``stem`` with ``extension`` appended (stems of series names hold dots, e.g. ``dt0.15``)."""
    stem = Path(stem)
    return stem.with_name(stem.name + extension)


def check_writable(path: str | Path, what: str = "output") -> Path:
    """``path`` if a file can be written there, else :class:`NwnbookError` naming it.

    Checked before a long computation starts, so that it does not fail at the end: the
    directory must exist and be writable, and an existing file must be writable.
    """
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise NwnbookError(f"{what} {path}: directory {parent} does not exist")
    if path.is_dir():
        raise NwnbookError(f"{what} {path} is a directory, not a file")
    if (path.exists() and not os.access(path, os.W_OK)) or not os.access(parent, os.W_OK):
        raise NwnbookError(f"{what} {path} cannot be written (no write permission)")
    return path


def writable_dir(path: str | Path, what: str = "directory") -> Path:
    """``path`` as a directory files can be written in (created if missing), else
    :class:`NwnbookError` naming it."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise NwnbookError(f"{what}: cannot create {path}: {exc.strerror}") from None
    if not os.access(path, os.W_OK):
        raise NwnbookError(f"{what} {path} cannot be written (no write permission)")
    return path


@contextmanager
def open_npz(path: str | Path, what: str) -> Iterator:
    """``numpy.load`` of an ``.npz`` (no pickles) whose damage, or a missing array, is
    one :class:`NwnbookError` naming the file and ``what`` it should have been."""
    path = Path(path)
    if not path.exists():
        raise NwnbookError(f"{path}: no such {what}")
    try:
        with np.load(path, allow_pickle=False) as f:
            yield f
    except NwnbookError:
        raise
    except _DAMAGE as exc:
        raise NwnbookError(f"{path} cannot be read as {what}: {exc!r}") from None
