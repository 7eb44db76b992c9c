"""Where studies are kept, and who may write them.

- :func:`make_storage`: an Optuna storage, the profile's journal file by default, or any
  Optuna database URL (``sqlite:///studies.db``, ``postgresql://user@host/db``) to keep
  the record of the studies in a database. A journal is written under a kernel file
  lock (``flock``), released by the operating system when its holder dies however it
  dies, so a crash never leaves a lock that later commands wait on; a last line torn
  by a crash is cut off (said in one line) and every complete line is kept.
- :class:`StudyLock`: one coordinator per study, by a kernel lock held while it runs.
  A second one is refused at once with one line naming the holder (host, pid, since
  when); the lock of a coordinator that died, however it died, is free again.
"""

from __future__ import annotations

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
from .workers import worker_identity

__all__ = ["StudyLock", "journal_path", "lock_folder", "make_storage", "repair_journal"]


class _FlockLock:
    """The journal's write lock: ``flock`` on ``<journal>.flock`` (Optuna's journal
    backend calls ``acquire`` and ``release`` around every append). With ``repair``,
    each acquisition first cuts off a torn last line (:func:`_cut_torn_tail`), so that
    no append lands after the fragment a crashed writer left."""

    def __init__(self, journal: Path, repair: bool = True):
        self._journal = Path(journal)
        self._path = Path(f"{journal}.flock")
        self._repair = repair
        self._fd: int | None = None

    def acquire(self) -> bool:
        fd = os.open(self._path, os.O_RDWR | os.O_CREAT, 0o644)
        fcntl.flock(fd, fcntl.LOCK_EX)
        self._fd = fd
        if self._repair:
            _report_cut(self._journal, _cut_torn_tail(self._journal))
        return True

    def release(self) -> None:
        if self._fd is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None


def _cut_torn_tail(path: Path) -> int:
    """Cut a last line left without its newline off ``path`` (the caller holds the
    journal lock); the bytes removed."""
    try:
        size = path.stat().st_size
    except FileNotFoundError:
        return 0
    if size == 0:
        return 0
    with open(path, "rb+") as f:
        f.seek(size - 1)
        if f.read(1) == b"\n":
            return 0
        # The last complete line ends at the last newline before the end.
        end, keep = size, 0
        while end > 0:
            start = max(0, end - (1 << 16))
            f.seek(start)
            i = f.read(end - start).rfind(b"\n")
            if i >= 0:
                keep = start + i + 1
                break
            end = start
        f.truncate(keep)
        f.flush()
        os.fsync(f.fileno())
    return size - keep


def _report_cut(path: Path, cut: int) -> None:
    if cut:
        print(
            f"nwnbook: {path}: removed a torn last line ({cut} bytes, a write cut off by a "
            "crash); every complete line is kept",
            file=sys.stderr,
        )


def repair_journal(path: Path) -> int:
    """Cut a last line left without its newline (a write torn by a crash) off the journal
    at ``path``, under the journal's lock; the bytes removed (0 when it is whole)."""
    lock = _FlockLock(path, repair=False)
    lock.acquire()
    try:
        return _cut_torn_tail(Path(path))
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
    _report_cut(path, repair_journal(path))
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
    """The right to coordinate study ``name``: a kernel lock (``flock``) on the file
    ``<folder>/<name>.lock``, held for as long as the coordinator runs, which then
    writes its host, pid and start time into the file.

    The operating system releases the lock when its holder dies, however it dies, so a
    lock left by a dead coordinator is simply taken by the next one. A lock held by a
    live process is refused at once (:class:`~nwnbook.errors.NwnbookError`) naming the
    holder. Use as a context manager (or :meth:`acquire` / :meth:`release`).
    """

    def __init__(self, folder: Path, name: str):
        self.name = name
        self.path = Path(folder) / f"{_lock_name(name)}.lock"
        self._fd: int | None = None

    def holder(self) -> dict | None:
        """The last holder's record, or None when there is none (or it is unreadable)."""
        try:
            return json.loads(self.path.read_text())
        except (FileNotFoundError, json.JSONDecodeError, UnicodeDecodeError):
            return None

    def acquire(self) -> StudyLock:
        """Take the lock, or raise naming its holder."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            holder = self.holder() or {}
            raise NwnbookError(
                f"study {self.name} is being run by another coordinator (host "
                f"{holder.get('host', '?')}, pid {holder.get('pid', '?')}, since "
                f"{holder.get('since', '?')}); wait for it to finish, or stop it"
            ) from None
        me = {**worker_identity(), "since": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")}
        os.ftruncate(fd, 0)
        os.pwrite(fd, json.dumps(me).encode(), 0)
        os.fsync(fd)
        self._fd = fd
        return self

    def release(self) -> None:
        """Give the lock up (the file stays, holding the last holder's record)."""
        if self._fd is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> StudyLock:
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()
