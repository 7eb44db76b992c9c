"""Where numba keeps nwnbook's compiled kernels: one cache per version of the source.

numba's on-disk cache (``cache=True``) checks only the file of the function it loads:
when a function that a kernel inlines or calls lives in another module and changes, the
cached kernel keeps running the old code. (It happened here: after the Cholesky factor
became lower-triangular in ``preconditioners.py``, a stale ``pcg.py`` kernel applied the
two triangular solves in the old order and needed ~36 PCG iterations a step instead of
~4, still converging to the right voltages, only slowly.) So, unless
``NUMBA_CACHE_DIR`` is already set, importing :mod:`nwnbook` points numba's cache at
``$XDG_CACHE_HOME/nwnbook/numba/<digest>`` (default ``~/.cache``), where the digest
covers every ``.py`` file of the package: any change to the source compiles everything
afresh, once. Each version's folder (a few MB) stays until deleted.

Examples
--------
>>> from pathlib import Path
>>> len(source_digest(Path(__file__).parent))
16
"""

from __future__ import annotations

import getpass
import hashlib
import os
import sys
import tempfile
from pathlib import Path

__all__ = ["cache_root", "configure_cache", "source_digest"]

_PACKAGE = Path(__file__).resolve().parent
_OURS = "NWNBOOK_NUMBA_CACHE_DIR"
"""The cache folder nwnbook chose (to tell it from one the user set)."""


def source_digest(package: Path = _PACKAGE) -> str:
    """First 16 hex digits of the SHA-256 of every ``.py`` file under ``package``
    (relative path and content, in sorted order)."""
    h = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        h.update(path.relative_to(package).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


def cache_root() -> Path | None:
    """``$XDG_CACHE_HOME/nwnbook/numba`` (default ``~/.cache``), else a folder in the
    system's temporary directory, else ``None`` when neither can be created."""
    roots = []
    try:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
        roots.append(base / "nwnbook" / "numba")
    except RuntimeError:  # no home directory
        pass
    try:
        user = getpass.getuser()
    except (KeyError, OSError):
        user = "user"
    roots.append(Path(tempfile.gettempdir()) / f"nwnbook-{user}" / "numba")
    for root in roots:
        try:
            root.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        return root
    return None


def configure_cache() -> Path | None:
    """Point numba's cache at ``cache_root() / source_digest()``.

    Returns the folder, or ``None`` with nothing changed when ``NUMBA_CACHE_DIR`` was set
    by the user (a value that nwnbook itself set, inherited by a child process, is
    recomputed: the source may have changed since) or no cache folder can be created.
    """
    current = os.environ.get("NUMBA_CACHE_DIR")
    if current and current != os.environ.get(_OURS):
        return None
    root = cache_root()
    if root is None:
        return None
    path = root / source_digest()
    os.environ["NUMBA_CACHE_DIR"] = os.environ[_OURS] = str(path)
    if "numba" in sys.modules and str(path) != current:
        sys.modules["numba"].config.reload_config()  # numba read its settings at import
    return path
