"""Resume and merge keep everything: the hadron list rebuilt for the events already in spherio.h5 (a resumed run,
a merge of shards) equals the list of the run computed at once, event headers (impact parameter) included."""

from __future__ import annotations

import re

import pytest

from ..helpers.cli import spherio

pytestmark = pytest.mark.slow  # about 15 s on the 2-core CI machine

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 12 set nyico 12 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 2 set idecaymode 00\n"
       "set bminim 2 set bmaxim 8 switch xell on\n")


def run(cwd, *args):
    done = spherio("run", "j.optns", "-q", *args, cwd=cwd, timeout=300)
    assert done.returncode == 0, done.stderr
    return done


def test_resumed_and_merged_lists_equal_the_whole_run(tmp_path):
    (tmp_path / "j.optns").write_text(JOB)
    run(tmp_path, "-o", "whole", "--set", "nfull=3")
    whole = (tmp_path / "whole" / "hadrons.list").read_text()
    impacts = re.findall(r"\bb\s+([0-9.]+)", whole) or re.findall(r"impact\s+([0-9.]+)", whole)
    assert impacts and all(float(b) > 0 for b in impacts)  # the headers carry each event's b (2-8 fm)
    run(tmp_path, "-o", "resumed", "--set", "nfull=1")
    run(tmp_path, "-o", "resumed", "--set", "nfull=3")  # resumes: event 0 is replayed from spherio.h5
    assert (tmp_path / "resumed" / "hadrons.list").read_text() == whole
    for k in (1, 2, 3):
        run(tmp_path, "-o", "s", "--set", "nfull=3", "--shard", f"{k}/3")
    merged = spherio("merge", *(f"s-shard{k}-of-3" for k in (1, 2, 3)), "-o", "all", cwd=tmp_path)
    assert merged.returncode == 0, merged.stderr
    assert (tmp_path / "all" / "hadrons.list").read_text() == whole
    assert not list(tmp_path.rglob("*.part"))


def test_partial_files_a_killed_run_left_are_removed_with_a_warning(tmp_path):
    (tmp_path / "j.optns").write_text(JOB)
    run(tmp_path, "-o", "out", "--set", "nfull=1")
    left = [tmp_path / "out" / n for n in (".hadrons.list.x1y2.part", "spherio.h5.part", ".ztr.data.ab.part")]
    for p in left:
        p.write_text("cut")
    run(tmp_path, "-o", "out", "--set", "nfull=2")
    assert not list((tmp_path / "out").glob("*.part")) and not list((tmp_path / "out").glob(".*.part"))
    assert "removed 3 partial files a killed run left" in (tmp_path / "out" / "ztr.data").read_text()
