"""Bounded work for every accepted value: SPH sizes beyond the system, a time step that does not advance or that
outruns the particles, and an IC lattice larger than the machine's memory are refused when the options are read
(spherio check and spherio run alike: exit 2 with FILE:LINE:COL, before anything is computed)."""

from __future__ import annotations

import pytest

from spherio_cli.options.validation import IC_BYTES_PER_SITE, physical_memory

from ..helpers.cli import spherio

BASE = "set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 3\n"


@pytest.mark.parametrize(("line", "said"), [
    ("set hxy 1e5", "hxy 100000 fm is larger than any collision system"),
    ("set hxy 20", "hxy 20 fm is larger than the IC lattice (16 fm across)"),
    ("set dtau 1e-300", "dtau 1e-300 fm/c would take 9.9e+301 steps"),
    ("set dtau 2.0", "dtau 2 fm/c is longer than the SPH particle size hxy 1 fm"),
    ("set idimension 3 set nzico 10 set het 30", "het 30 is larger than any collision system"),
    ("set idimension 3 set nzico 10 set het 15", "het 15 is larger than the IC lattice in eta (12)"),
], ids=["hxy-huge", "hxy-box", "dtau-tiny", "dtau-cfl", "het-huge", "het-box"])
def test_unbounded_values_are_refused_at_their_statement(tmp_path, line, said):
    (tmp_path / "b.optns").write_text(BASE + line + "\n")
    for command in ("check", "run"):
        out = spherio(command, "b.optns", cwd=tmp_path)
        assert out.returncode == 2 and "Traceback" not in out.stderr, out.stderr
        assert said in out.stderr and "b.optns:2:" in out.stderr, out.stderr
    assert not (tmp_path / "b").exists()  # run stopped before it made its output folder


def test_a_lattice_larger_than_memory_is_refused_with_the_estimate(tmp_path):
    (tmp_path / "m.optns").write_text(BASE.replace("set idimension 2 set nzico 1 set nxico 15 set nyico 15",
                                                   "set idimension 3 set nxico 4096 set nyico 4096 set nzico 4096"))
    out = spherio("check", "m.optns", cwd=tmp_path)
    gb = 4096**3 * IC_BYTES_PER_SITE / 1e9
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert f"68,719,476,736 lattice sites need about {gb:.1f} GB" in out.stderr
    assert f"this machine's {physical_memory() / 1e9:.1f} GB" in out.stderr and "m.optns:1:" in out.stderr
