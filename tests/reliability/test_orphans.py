"""Faults end cleanly: the worker processes of a `spherio run --workers 2` whose parent is killed with SIGKILL exit
within seconds (they watch their parent) instead of computing on for minutes as orphans."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from ..helpers.cli import SPHERIO

pytestmark = pytest.mark.slow  # about 15 s on the 2-core CI machine

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 50 set idecaymode 00\n"
       "set nfull 40\n")


def children(pid: int) -> set[int]:
    """The pids whose parent is ``pid`` (from /proc)."""
    found = set()
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.add(int(stat.parent.name))
    return found


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process table from /proc")
def test_the_workers_of_a_killed_run_exit(tmp_path):
    (tmp_path / "j.optns").write_text(JOB)
    run = subprocess.Popen([str(SPHERIO), "run", "j.optns", "-o", "out", "-q", "--workers", "2"], cwd=tmp_path,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers: set[int] = set()
    for _ in range(600):  # until both workers run an event (the spawned children that are not the tracker)
        workers = {p for p in children(run.pid) if "resource_tracker" not in Path(f"/proc/{p}/cmdline").read_text()}
        if len(workers) >= 2 and list((tmp_path / "out").glob("spherio.h5")):
            break
        time.sleep(0.1)
    assert len(workers) >= 2 and run.poll() is None
    os.kill(run.pid, signal.SIGKILL)
    run.wait(timeout=10)
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and any(alive(p) for p in workers):
        time.sleep(0.2)
    left = [p for p in workers if alive(p)]
    for p in left:
        os.kill(p, signal.SIGKILL)
    assert not left, f"workers {left} outlived their parent by 20 s"
