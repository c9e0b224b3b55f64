"""Signals: a second SIGTERM ends a run at once (exit 143, one line, no traceback) while an event is in flight; the
finished events stay in spherio.h5 and the same command resumes the rest. (With --workers the same path stops the
pool and terminates its workers; checked by hand: its timing against the workers' events is not deterministic.)"""

from __future__ import annotations

import os
import signal
import subprocess
import time

import pytest

from spherio_cli.output.hdf5 import event_groups

from ..helpers.cli import SPHERIO, spherio

pytestmark = pytest.mark.slow  # about 15 s on the 2-core CI machine

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 40 set nyico 40 set seed 3\n"
       "set xminico -10 set xmaxico 10 set yminico -10 set ymaxico 10\n"
       "set tempfzout 0.14 set dtau 0.1 set hxy 0.8 switch quimfz off set nfreeze 20 set idecaymode 00\n"
       "set nfull 3\n")  # events of a few seconds: the second signal comes while one is in flight


def test_a_second_sigterm_stops_at_once_and_the_run_resumes(tmp_path):
    workers = os.environ.get("SIGTEST_WORKERS", "1")
    (tmp_path / "j.optns").write_text(JOB)
    run = subprocess.Popen([str(SPHERIO), "run", "j.optns", "-o", "out", "-q", "--workers", workers], cwd=tmp_path,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    ztr = tmp_path / "out" / "ztr.data"
    for _ in range(1200):  # until the first event is written
        if ztr.exists() and "event 0: evgen" in ztr.read_text(errors="replace"):
            break
        time.sleep(0.05)
    time.sleep(0.5)  # event 0 is written (with workers its log comes back just before it)
    assert run.poll() is None, "the run ended before the signals: lengthen JOB"
    run.send_signal(signal.SIGTERM)
    time.sleep(0.3)
    sent = time.monotonic()
    run.send_signal(signal.SIGTERM)
    _, err = run.communicate(timeout=60)
    assert time.monotonic() - sent < 10
    assert run.returncode == 128 + signal.SIGTERM and "Traceback" not in err, (run.returncode, err)
    assert "stopped at once by signal 15" in err
    kept = event_groups(tmp_path / "out" / "spherio.h5")
    assert kept and set(kept.values()) == {"ok"} and len(kept) < 3
    again = spherio("run", "j.optns", "-o", "out", "-q", "--workers", workers, cwd=tmp_path, timeout=300)
    assert again.returncode == 0, again.stderr
    assert event_groups(tmp_path / "out" / "spherio.h5") == {k: "ok" for k in range(3)}
