"""Worker processes: capped at the work and the CPUs, and gone when their parent dies."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from nwnbook.errors import NwnbookError
from nwnbook.pipeline.runs import run_many
from nwnbook.pipeline.workers import worker_count, worker_identity
from nwnbook.task.experiment import ExperimentConfig

CFG = ExperimentConfig("nonvn", 18, n_nodes=40, n_inputs=4, t_train=100, washout=20, horizon=120)


def test_worker_count_is_capped_by_the_tasks_and_the_cpus():
    assert worker_count(1000, tasks=2, cpus=8) == 2
    assert worker_count(1000, tasks=50, cpus=2) == 2
    assert worker_count(None, tasks=3, cpus=16) == 3
    assert worker_count(1, tasks=0, cpus=2) == 1


@pytest.mark.parametrize("bad", [0, -3, 1.5, "two"])
def test_a_bad_worker_count_is_refused_by_name(bad):
    with pytest.raises(NwnbookError, match="workers"):
        worker_count(bad, tasks=2)


def test_a_thousand_workers_on_two_runs_start_two():
    records = run_many([CFG.with_seed(0), CFG.with_seed(1)], workers=1000, progress=False)
    assert [r.config.network_seed for r in records] == [
        CFG.with_seed(0).network_seed,
        CFG.with_seed(1).network_seed,
    ]


def test_a_process_is_named_by_its_host_and_pid():
    import os
    import socket

    assert worker_identity() == {"host": socket.gethostname(), "pid": os.getpid()}


def _spawned_children(parent: int) -> list[int]:
    """Pids of the multiprocessing workers (spawn) whose parent is ``parent``."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
            cmdline = (stat.parent / "cmdline").read_bytes()
        except OSError:
            continue
        if int(fields[1]) == parent and b"spawn_main" in cmdline:
            out.append(int(stat.parent.name))
    return out


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_tuning_workers_die_with_a_killed_parent(tmp_path):
    cmd = [sys.executable, "-m", "nwnbook.cli", "tune", "--method", "vn", "--tau", "18"]
    cmd += ["--profile", "smoke", "--trials", "40", "--workers", "2", "--results", str(tmp_path)]
    parent = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    children: list[int] = []
    while time.monotonic() < deadline and len(children) < 2:
        time.sleep(0.2)
        children = _spawned_children(parent.pid)
    assert len(children) == 2
    parent.send_signal(signal.SIGKILL)
    parent.wait()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(_exists(c) for c in children):
        time.sleep(0.1)
    assert not any(_exists(c) for c in children)


def _exists(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = Path(f"/proc/{pid}/stat")
    return stat.exists() and stat.read_text().rsplit(")", 1)[1].split()[0] != "Z"
