"""Where numba keeps nwnbook's compiled kernels: one cache per version of the source.

numba's on-disk cache (``cache=True``) checks only the file of the function it loads:
when a function that a kernel inlines or calls lives in another module and changes, the
cached kernel keeps running the old code. (It happened here: after the Cholesky factor
became lower-triangular in ``preconditioners.py``, a stale ``pcg.py`` kernel applied the
two triangular solves in the old order and needed ~36 PCG iterations a step instead of
~4, still converging to the right voltages, only slowly.) So, unless
``NUMBA_CACHE_DIR`` is already set, importing :mod:`nwnbook` points numba's cache at
``<user cache>/nwnbook/numba/<digest>``, where the digest covers every ``.py`` file of
the package: any change to the source compiles everything afresh, once.

Examples
--------
>>> from pathlib import Path
>>> len(source_digest(Path(__file__).parent))
16
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
from pathlib import Path

__all__ = ["cache_root", "configure_cache", "source_digest"]

_PACKAGE = Path(__file__).resolve().parent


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


def cache_root() -> Path:
    """``$XDG_CACHE_HOME/nwnbook/numba`` (default ``~/.cache``), or a folder in the
    system's temporary directory when that cannot be created."""
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    root = base / "nwnbook" / "numba"
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError:
        root = Path(tempfile.gettempdir()) / f"nwnbook-numba-{os.getuid()}"
        root.mkdir(parents=True, exist_ok=True)
    return root


def configure_cache() -> Path | None:
    """Point numba's cache at ``cache_root() / source_digest()``; ``None`` (and nothing
    changed) when ``NUMBA_CACHE_DIR`` is set by the user."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return None
    path = cache_root() / source_digest()
    os.environ["NUMBA_CACHE_DIR"] = str(path)
    if "numba" in sys.modules:  # numba read its configuration at import: read it again
        sys.modules["numba"].config.reload_config()
    return path
