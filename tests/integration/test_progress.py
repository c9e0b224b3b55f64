"""The progress bar is seen in a terminal: a batch of events shows tqdm's bar on stderr when stderr is a terminal,
also one that reports no width (a pseudo-terminal opened without a size, as script(1) and some remote shells
give: tqdm drew a bar of no width there, nothing); -q and a stderr that is not a terminal show none."""

from __future__ import annotations

import os
import pty
import re
import select
import subprocess
import time

import pytest

from ..helpers.cli import SPHERIO, spherio

pytestmark = pytest.mark.slow  # about 10 s

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 12 set nyico 12 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 2 set nfull 3\n")


def in_terminal(args: list[str], cwd) -> str:
    """What spherio writes to its stderr when that is a fresh pseudo-terminal (no window size set: 0 columns)."""
    master, slave = pty.openpty()
    try:
        proc = subprocess.Popen([str(SPHERIO), *args], cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                stderr=slave)
        os.close(slave)
        chunks = []
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline:
            ready, _, _ = select.select([master], [], [], 0.5)
            if ready:
                try:
                    data = os.read(master, 65536)
                except OSError:  # the other end closed
                    break
                if not data:
                    break
                chunks.append(data)
            elif proc.poll() is not None:
                break
        assert proc.wait(timeout=60) == 0
        return b"".join(chunks).decode("utf-8", "replace")
    finally:
        os.close(master)


def test_a_terminal_run_shows_the_events_bar(tmp_path):
    (tmp_path / "j.optns").write_text(JOB)
    shown = in_terminal(["run", "j.optns", "-o", "out"], tmp_path)
    assert re.search(r"spherio: +100%\|.*\| 3/3 \[", shown), shown[-2000:]
    quiet = in_terminal(["run", "j.optns", "-o", "q", "-q"], tmp_path)
    assert "3/3" not in quiet
    piped = spherio("run", "j.optns", "-o", "p", cwd=tmp_path, timeout=300)
    assert piped.returncode == 0 and "3/3" not in piped.stderr
