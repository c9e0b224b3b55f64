"""Write faults end cleanly: a disk that fills up, or an output folder made read-only during a run, stops it with
exit 4 and one line (no traceback, no crash inside HDF5); the finished events stay in spherio.h5 with their hadron
list, no partial file is left, and the same command resumes the rest once there is room.

The full disk is a small tmpfs (it needs the right to mount) and the read-only folder an immutable one (``chattr
+i``, which needs root): the tests are skipped without them. ``reserve`` itself is checked on any machine."""

from __future__ import annotations

import os
import subprocess
import time
from pathlib import Path

import pytest

from spherio_cli.errors import OutputError
from spherio_cli.output.atomic import SPACE_MARGIN, reserve
from spherio_cli.output.hdf5 import event_groups

from ..helpers.cli import SPHERIO, spherio

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 40 set nyico 40 set seed 3\n"
       "set xminico -10 set xmaxico 10 set yminico -10 set ymaxico 10\n"
       "set tempfzout 0.14 set dtau 0.1 set hxy 0.8 switch quimfz off set nfreeze 20 set idecaymode 00\n"
       "set nfull 3 switch xell on\n")  # events of about 20 MB (spherio.h5 and the hadron list), a second each


def test_reserve_refuses_more_than_the_free_space(tmp_path):
    stat = os.statvfs(tmp_path)
    free = stat.f_bavail * stat.f_frsize
    with pytest.raises(OutputError, match="no space left for the next event") as caught:
        reserve(tmp_path, free + 2**30)
    assert caught.value.exit_status == 4 and "rerun the same command to resume" in str(caught.value)
    reserve(tmp_path, 2**20)  # room: nothing raised, and the probe file is gone
    assert list(tmp_path.iterdir()) == []


def _mount(*args: str) -> None:
    done = subprocess.run(["mount", *args], capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount here ({done.stderr.strip() or done.returncode}): needs root")


@pytest.fixture
def mounts():
    """Mount points to unmount after the test (innermost last)."""
    points: list[Path] = []
    yield points
    for point in reversed(points):
        subprocess.run(["umount", "-l", str(point)], capture_output=True)


@pytest.fixture(scope="module")
def whole(tmp_path_factory):
    """The run computed at once: its hadron list, and the bytes one event adds to OUT."""
    folder = tmp_path_factory.mktemp("whole")
    (folder / "j.optns").write_text(JOB)
    done = spherio("run", "j.optns", "-o", "out", "-q", cwd=folder, timeout=300)
    assert done.returncode == 0, done.stderr
    out = folder / "out"
    listed = (out / "hadrons.list").read_text()
    return listed, ((out / "spherio.h5").stat().st_size + len(listed)) / 3


def _stopped_cleanly(done_rc: int, err: str, out: Path) -> dict[int, str]:
    assert done_rc == 4, (done_rc, err)
    assert "Traceback" not in err and err.strip().count("\n") == 0, err
    assert err.startswith("cannot write") and "rerun the same command to resume" in err
    return event_groups(out / "spherio.h5")


def _parts(out: Path) -> list[str]:
    return [p.name for p in out.iterdir() if p.name.endswith(".part")]


@pytest.mark.slow  # about 10 s
def test_a_full_disk_stops_with_exit_4_and_the_run_resumes(tmp_path, mounts, whole):
    listed, event = whole
    disk = tmp_path / "disk"
    disk.mkdir()
    # room for one event and its reserve, not for a second one's (the reserve is 1.0-1.5 events and the margin)
    size = int(1.6 * event + SPACE_MARGIN + 2**20)
    _mount("-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(disk))
    mounts.append(disk)
    (tmp_path / "j.optns").write_text(JOB)
    out = disk / "out"
    full = spherio("run", "j.optns", "-o", str(out), "-q", cwd=tmp_path, timeout=300)
    kept = _stopped_cleanly(full.returncode, full.stderr, out)
    assert "no space left for the next event" in full.stderr
    assert kept == {0: "ok"} and not _parts(out)
    first = listed[:listed.index("# event 1 ")]
    assert (out / "hadrons.list").read_text() == first  # the finished event's list, whole
    _mount("-o", f"remount,size={20 * size}", str(disk))
    again = spherio("run", "j.optns", "-o", str(out), "-q", cwd=tmp_path, timeout=300)
    assert again.returncode == 0, again.stderr
    assert event_groups(out / "spherio.h5") == {k: "ok" for k in range(3)}
    assert (out / "hadrons.list").read_text() == listed and not _parts(out)


@pytest.fixture
def immutable():
    """Folders made immutable (``chattr +i``: no file is created or removed in it, by root too; the files open for
    writing stay writable, as after a chmod a-w), made mutable again after the test."""
    folders: list[Path] = []
    yield folders
    for folder in folders:
        subprocess.run(["chattr", "-i", str(folder)], capture_output=True)


@pytest.mark.slow  # about 10 s
def test_a_folder_made_read_only_during_a_run_stops_with_exit_4_and_the_run_resumes(tmp_path, immutable, whole):
    listed, _ = whole
    out = tmp_path / "out"
    out.mkdir()
    probe = subprocess.run(["chattr", "+i", str(out)], capture_output=True, text=True)
    if probe.returncode != 0:
        pytest.skip(f"cannot make a folder immutable here ({probe.stderr.strip()}): needs root on ext4/xfs/tmpfs")
    subprocess.run(["chattr", "-i", str(out)], check=True)
    (tmp_path / "j.optns").write_text(JOB)
    run = subprocess.Popen([str(SPHERIO), "run", "j.optns", "-o", "out", "-q"], cwd=tmp_path,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    ztr = out / "ztr.data"
    for _ in range(1200):
        if ztr.exists() and "event 0: evgen" in ztr.read_text(errors="replace"):
            break
        time.sleep(0.05)
    immutable.append(out)
    subprocess.run(["chattr", "+i", str(out)], check=True)
    _, err = run.communicate(timeout=120)
    assert run.returncode != 0 or "event 2: evgen" not in ztr.read_text(), "the run ended first: lengthen JOB"
    subprocess.run(["chattr", "-i", str(out)], check=True)
    kept = _stopped_cleanly(run.returncode, err, out)
    assert "Operation not permitted" in err
    assert set(kept.values()) <= {"ok"} and len(kept) < 3
    # the hadron list's temporary file could not be removed from the read-only folder: the next command does
    again = spherio("run", "j.optns", "-o", "out", "-q", cwd=tmp_path, timeout=300)
    assert again.returncode == 0, again.stderr
    assert event_groups(out / "spherio.h5") == {k: "ok" for k in range(3)}
    assert (out / "hadrons.list").read_text() == listed and not _parts(out)
