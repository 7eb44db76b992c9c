"""Where studies live: the journal survives crashes, and one coordinator holds a study."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import optuna
import pytest

from nwnbook.errors import NwnbookError
from nwnbook.pipeline.layout import ResultsLayout
from nwnbook.pipeline.storage import StudyLock, lock_folder, make_storage, repair_journal

optuna.logging.set_verbosity(optuna.logging.WARNING)


def _journal_with_trials(root, n: int):
    layout = ResultsLayout(root, "smoke")
    study = optuna.create_study(study_name="s", storage=make_storage(None, layout))
    study.optimize(lambda t: t.suggest_float("x", 0, 1), n_trials=n)
    return layout


def test_a_torn_last_line_is_cut_off_and_every_finished_trial_kept(tmp_path, capsys):
    layout = _journal_with_trials(tmp_path, 3)
    data = layout.journal.read_bytes()
    layout.journal.write_bytes(data + b'{"op_code": 5, "worker_id": "x", "tri')
    store = make_storage(None, layout)
    assert "removed a torn last line" in capsys.readouterr().err
    study = optuna.load_study(study_name="s", storage=store)
    assert len(study.trials) == 3
    study.optimize(lambda t: t.suggest_float("x", 0, 1), n_trials=1)  # and it writes on
    assert len(optuna.load_study(study_name="s", storage=make_storage(None, layout)).trials) == 4


def test_a_whole_journal_is_left_as_it_is(tmp_path):
    layout = _journal_with_trials(tmp_path, 1)
    before = layout.journal.read_bytes()
    assert repair_journal(layout.journal) == 0 and layout.journal.read_bytes() == before


def test_a_journal_damaged_before_its_end_is_refused_naming_the_file(tmp_path):
    layout = _journal_with_trials(tmp_path, 2)
    lines = layout.journal.read_bytes().splitlines(keepends=True)
    layout.journal.write_bytes(b"".join([lines[0], b"{not json\n", *lines[1:]]))
    with pytest.raises(NwnbookError, match=r"optuna.journal: the Optuna journal is damaged"):
        make_storage(None, layout)


def test_a_writer_killed_while_it_holds_the_journal_lock_blocks_nobody(tmp_path):
    layout = _journal_with_trials(tmp_path, 1)
    hold = (
        "import fcntl, os, sys, time\n"
        f"fd = os.open({str(layout.journal) + '.flock'!r}, os.O_RDWR | os.O_CREAT)\n"
        "fcntl.flock(fd, fcntl.LOCK_EX); print('held', flush=True); time.sleep(60)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", hold], stdout=subprocess.PIPE)
    assert proc.stdout.readline().strip() == b"held"
    proc.kill()
    proc.wait()
    t0 = time.monotonic()
    study = optuna.load_study(study_name="s", storage=make_storage(None, layout))
    study.optimize(lambda t: t.suggest_float("x", 0, 1), n_trials=1)
    assert time.monotonic() - t0 < 10 and len(study.trials) == 2


def test_a_study_lock_names_its_holder_and_is_released(tmp_path):
    folder = lock_folder(None, ResultsLayout(tmp_path, "smoke"))
    with StudyLock(folder, "a/b") as lock:
        holder = lock.holder()
        assert holder["pid"] == os.getpid() and holder["since"].startswith("20")
        assert lock.path.parent == folder and "/" not in lock.path.name
        with pytest.raises(NwnbookError, match=rf"study a/b is being run by .* pid {os.getpid()}"):
            StudyLock(folder, "a/b").acquire()
    with StudyLock(folder, "a/b") as again:  # released: free for the next coordinator
        assert again.holder()["pid"] == os.getpid()


def test_a_lock_file_whose_holder_is_gone_is_free_whatever_it_holds(tmp_path):
    lock = StudyLock(tmp_path, "s")
    lock.path.write_text('{"host": "elsewhere", "pi')  # a record cut off by a crash
    with lock:
        assert lock.holder()["pid"] == os.getpid()


def test_a_torn_line_is_cut_before_the_next_append_of_a_live_writer(tmp_path):
    layout = _journal_with_trials(tmp_path, 2)
    study = optuna.load_study(study_name="s", storage=make_storage(None, layout))
    with open(layout.journal, "ab") as f:  # another writer died mid-line
        f.write(b'{"op_code": 5, "wor')
    study.optimize(lambda t: t.suggest_float("x", 0, 1), n_trials=1)
    assert len(optuna.load_study(study_name="s", storage=make_storage(None, layout)).trials) == 3


def test_locks_of_a_database_storage_live_in_the_results_folder(tmp_path):
    layout = ResultsLayout(tmp_path, "smoke")
    assert lock_folder("postgresql://u@h/db", layout) == layout.base / "locks"
    assert lock_folder(str(tmp_path / "x" / "j.journal"), layout) == tmp_path / "x" / "locks"
