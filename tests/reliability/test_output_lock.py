"""One writer per output folder (output/lock.py): a second run on a folder in use exits 2 at once and leaves the
first run's files whole; a lock left by a killed run is taken over with a warning; merge takes the same lock."""

from __future__ import annotations

import os
import subprocess
import time

import h5py
import pytest

from spherio_cli.errors import UserError
from spherio_cli.output.hdf5 import event_groups
from spherio_cli.output.lock import NAME, OutputLock

from ..helpers.cli import SPHERIO, spherio

pytestmark = pytest.mark.slow  # about 20 s on the 2-core CI machine

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 20 set idecaymode 00\n"
       "set nfull 4\n")


def test_a_lock_is_held_once_and_released(tmp_path):
    with OutputLock(tmp_path, "first") as lock:
        text = (tmp_path / NAME).read_text()
        assert f"pid={os.getpid()}" in text and "command=first" in text and lock.took_over == ""
        with pytest.raises(UserError, match=rf"in use by pid {os.getpid()} on \S+ since \d{{4}}-\d\d-\d\dT"):
            OutputLock(tmp_path, "second").acquire()  # flock conflicts between two open files, one process too
    assert not (tmp_path / NAME).exists()
    with OutputLock(tmp_path, "again"):
        pass


def test_a_second_run_on_a_folder_in_use_exits_2_and_the_first_run_is_whole(tmp_path):
    (tmp_path / "j.optns").write_text(JOB)
    first = subprocess.Popen([str(SPHERIO), "run", "j.optns", "-o", "out", "-q"], cwd=tmp_path,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lock = tmp_path / "out" / NAME
    for _ in range(600):
        if lock.exists() and lock.read_text().strip():
            break
        time.sleep(0.05)
    assert first.poll() is None, "the first run ended before the second started: lengthen JOB"
    started = time.monotonic()
    second = spherio("run", "j.optns", "-o", "out", "-q", cwd=tmp_path)
    assert time.monotonic() - started < 30
    assert second.returncode == 2 and "Traceback" not in second.stderr
    assert f"the output folder is in use by pid {first.pid}" in second.stderr
    for reader in (("analyze", "out"), ("compare", "out", "-o", "cmp")):  # the run holds spherio.h5 open
        busy = spherio(*reader, cwd=tmp_path)
        assert busy.returncode == 2 and "Traceback" not in busy.stderr, busy.stderr
        assert f"the run writing it is still in progress (pid {first.pid}" in busy.stderr
    _, err = first.communicate(timeout=300)
    assert first.returncode == 0, err
    with h5py.File(tmp_path / "out" / "spherio.h5", "r") as h5:  # opens: not truncated by the second run
        assert len(h5["events"]) == 4
    assert event_groups(tmp_path / "out" / "spherio.h5") == {k: "ok" for k in range(4)}
    assert (tmp_path / "out" / "ztr.data").read_text().count("modeprint()") == 1  # one run wrote the log
    assert not lock.exists()


def test_a_lock_left_by_a_killed_run_is_taken_over_with_a_warning(tmp_path):
    (tmp_path / "j.optns").write_text(JOB.replace("set nfull 4", "set nfull 1"))
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / NAME).write_text("pid=999999\nhost=node7\nsince=2026-12-01T10:00:00Z\ncommand=spherio run\n")
    done = spherio("run", "j.optns", "-o", "out", "-q", cwd=tmp_path, timeout=300)
    assert done.returncode == 0, done.stderr
    said = "took over the lock left by pid 999999 on node7 since 2026-12-01T10:00:00Z (spherio run)"
    assert said in (tmp_path / "out" / "ztr.data").read_text()
    assert not (tmp_path / "out" / NAME).exists()


def test_merge_into_a_folder_in_use_exits_2(tmp_path):
    (tmp_path / "j.optns").write_text(JOB.replace("set nfull 4", "set nfull 1"))
    assert spherio("run", "j.optns", "-o", "a", "-q", cwd=tmp_path, timeout=300).returncode == 0
    (tmp_path / "all").mkdir()
    with OutputLock(tmp_path / "all", "spherio run"):
        busy = spherio("merge", "a", "-o", "all", cwd=tmp_path)
    assert busy.returncode == 2 and "in use by pid" in busy.stderr and not (tmp_path / "all" / "spherio.h5").exists()


def test_a_file_system_without_locks_runs_unlocked_with_a_warning(tmp_path, monkeypatch, caplog):
    import errno
    import fcntl
    import logging

    def no_locks(fd: int, op: int) -> None:
        raise OSError(errno.ENOLCK, "No locks available")

    monkeypatch.setattr(fcntl, "flock", no_locks)
    with caplog.at_level(logging.WARNING, logger="spherio"), OutputLock(tmp_path, "spherio run") as lock:
        lock.warn()
    assert "does not support locks (No locks available)" in caplog.text
    assert not (tmp_path / NAME).exists()
