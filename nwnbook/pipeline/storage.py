"""Where studies are kept, and who may write them.

- :func:`make_storage`: an Optuna storage, the profile's journal file by default, or any
  Optuna database URL (``sqlite:///studies.db``, ``postgresql://user@host/db``) to keep
  the record of the studies in a database. A journal is written under a kernel file
  lock (``flock``), released by the operating system when its holder dies however it
  dies, so a crash never leaves a lock that later commands wait on; a last line torn
  by a crash is cut off (said in one line) and every complete line is kept.
- :class:`StudyLock`: one coordinator per study. A second one is refused at once with
  one line naming the holder (host, pid, since when); a lock whose holder is a dead
  process of this host is taken over.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import fcntl
import json
import os
import re
import sys
import zlib
from pathlib import Path

from ..errors import NwnbookError
from .layout import ResultsLayout
from .workers import is_alive, worker_identity

__all__ = ["StudyLock", "journal_path", "lock_folder", "make_storage", "repair_journal"]


class _FlockLock:
    """The journal's write lock: ``flock`` on ``<journal>.flock`` (Optuna's journal
    backend calls ``acquire`` and ``release`` around every append)."""

    def __init__(self, journal: Path):
        self._path = Path(f"{journal}.flock")
        self._fd: int | None = None

    def acquire(self) -> bool:
        fd = os.open(self._path, os.O_RDWR | os.O_CREAT, 0o644)
        fcntl.flock(fd, fcntl.LOCK_EX)
        self._fd = fd
        return True

    def release(self) -> None:
        if self._fd is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None


def repair_journal(path: Path) -> int:
    """Cut a last line left without its newline (a write torn by a crash) off the journal
    at ``path``; the bytes removed (0 when the journal is whole)."""
    lock = _FlockLock(path)
    lock.acquire()
    try:
        size = path.stat().st_size
        if size == 0:
            return 0
        with open(path, "rb+") as f:
            f.seek(size - 1)
            if f.read(1) == b"\n":
                return 0
            # The last complete line ends at the last newline before the end.
            step, end = 1 << 16, size
            keep = 0
            while end > 0:
                start = max(0, end - step)
                f.seek(start)
                chunk = f.read(end - start)
                i = chunk.rfind(b"\n")
                if i >= 0:
                    keep = start + i + 1
                    break
                end = start
            f.truncate(keep)
            f.flush()
            os.fsync(f.fileno())
        return size - keep
    finally:
        lock.release()


def make_storage(storage: str | None, layout: ResultsLayout):
    """An Optuna storage: the layout's journal file, or the given URL / journal file path.

    A journal is read at once; a damaged one (a bad line before its end) is refused,
    naming the file; a torn last line is removed first (:func:`repair_journal`).
    """
    import optuna

    path = journal_path(storage, layout)
    if path is None:
        if storage.rstrip("/") == "sqlite:" or storage.endswith(":memory:"):
            raise NwnbookError(
                f"storage {storage!r} is in memory: it would vanish with this process; "
                "use a file (sqlite:///studies.db) or a server"
            )
        try:
            return optuna.storages.RDBStorage(storage)
        except Exception as exc:  # sqlalchemy errors of every kind: bad URL, no server
            raise NwnbookError(f"storage {storage!r} cannot be used: {exc}") from exc
    path.parent.mkdir(parents=True, exist_ok=True)
    path.touch()
    cut = repair_journal(path)
    if cut:
        print(
            f"nwnbook: {path}: removed a torn last line ({cut} bytes, a write cut off by a "
            "crash); every complete line is kept",
            file=sys.stderr,
        )
    try:
        backend = optuna.storages.journal.JournalFileBackend(str(path), lock_obj=_FlockLock(path))
        store = optuna.storages.JournalStorage(backend)
        store.get_all_studies()  # reads the whole journal now, so damage is found here
    except (json.JSONDecodeError, UnicodeDecodeError, KeyError, ValueError) as exc:
        raise NwnbookError(
            f"{path}: the Optuna journal is damaged ({exc}); move it aside to start the "
            "studies again (its finished trials cannot be read)"
        ) from None
    return store


def journal_path(storage: str | None, layout: ResultsLayout) -> Path | None:
    """The journal file of ``storage`` (the layout's by default), None for a database URL."""
    if storage is None:
        return layout.journal
    if "://" in storage:
        return None
    return Path(storage)


def lock_folder(storage: str | None, layout: ResultsLayout) -> Path:
    """Where the study locks of ``storage`` live: ``locks/`` beside a journal file, or
    the layout's ``locks/`` for a database (one coordinating machine per results
    folder)."""
    path = journal_path(storage, layout)
    return (path.parent if path is not None else layout.base) / "locks"


def _lock_name(study: str) -> str:
    safe = re.sub(r"[^A-Za-z0-9._-]", "_", study)
    return safe if safe == study else f"{safe}-{zlib.crc32(study.encode()):08x}"


class StudyLock:
    """The right to coordinate study ``name``: a file ``<folder>/<name>.lock`` holding
    the holder's host, pid and start time, created exclusively.

    Use as a context manager (or :meth:`acquire` / :meth:`release`). A lock whose holder
    is a process of this host that no longer exists is taken over; any other existing
    lock is refused at once (:class:`~nwnbook.errors.NwnbookError`).
    """

    def __init__(self, folder: Path, name: str):
        self.name = name
        self.path = Path(folder) / f"{_lock_name(name)}.lock"
        self._held = False

    def _write_new(self) -> bool:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        me = {**worker_identity(), "since": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")}
        try:
            fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        except FileExistsError:
            return False
        with os.fdopen(fd, "w") as f:
            json.dump(me, f)
        return True

    def holder(self) -> dict | None:
        """The holder's record, or None when the lock is free (or unreadable)."""
        try:
            return json.loads(self.path.read_text())
        except (FileNotFoundError, json.JSONDecodeError, UnicodeDecodeError):
            return None

    def acquire(self) -> StudyLock:
        """Take the lock, or raise naming its holder."""
        for _ in range(3):
            if self._write_new():
                self._held = True
                return self
            holder = self.holder()
            if holder is None or is_alive(holder) is False:
                # A dead holder of this host, or a record cut off by a crash: take over.
                with contextlib.suppress(FileNotFoundError):
                    self.path.unlink()
                continue
            raise NwnbookError(
                f"study {self.name} is being run by another coordinator (host "
                f"{holder.get('host')}, pid {holder.get('pid')}, since {holder.get('since')});"
                f" wait for it to finish, or stop it (if it died on another machine, "
                f"remove {self.path})"
            )
        raise NwnbookError(f"could not take the lock {self.path}: it keeps changing hands")

    def release(self) -> None:
        """Give the lock up (only if this object holds it)."""
        if self._held:
            with contextlib.suppress(FileNotFoundError):
                self.path.unlink()
            self._held = False

    def __enter__(self) -> StudyLock:
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()
