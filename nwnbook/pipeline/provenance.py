"""Provenance of a result: command, parameters, seeds, git commit, package versions, time."""

from __future__ import annotations

import datetime as _dt
import json
import platform
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path

__all__ = ["cpu_clock", "git_commit", "package_versions", "provenance"]

_PACKAGES = ("nwnbook", "numpy", "scipy", "numba", "networkx", "optuna", "matplotlib")


def git_commit(path: str | Path | None = None) -> str | None:
    """The commit of the working tree holding ``path`` (``-dirty`` if modified), or None."""
    cwd = Path(path or Path(__file__).resolve().parent)
    try:
        sha = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=cwd, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=cwd,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None
    return sha + ("-dirty" if dirty else "")


def cpu_clock() -> float:
    """CPU seconds of this process plus its finished (waited-for) child processes."""
    import resource

    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + children.ru_utime + children.ru_stime


def package_versions() -> dict[str, str | None]:
    """Installed versions of the packages that shape the numbers."""
    out: dict[str, str | None] = {"python": platform.python_version()}
    for name in _PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def provenance(parameters: dict | None = None, **extra) -> dict:
    """A JSON-ready provenance record for a result file."""
    record = {
        "command": " ".join([Path(sys.argv[0]).name, *sys.argv[1:]]),
        "date": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "git_commit": git_commit(),
        "versions": package_versions(),
        "platform": platform.platform(),
        "parameters": parameters or {},
    }
    record.update(extra)
    json.dumps(record)  # fail early on anything that is not JSON-serialisable
    return record
