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


def test_initial_conditions_without_fluid_are_a_clear_error(tmp_path):
    """An IC with no lattice site above tempfinal (a normalisation 1e-20 times too small) and a userico that returns
    no particle: exit 2 at the statement that made the IC, no traceback."""
    (tmp_path / "z.optns").write_text(BASE + "set glbnorm 1e-20\nset tempfzout 0.14\n")
    out = spherio("run", "z.optns", "-q", cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr, out.stderr
    assert "z.optns:1:" in out.stderr and "the initial conditions have no fluid: none of the 225 lattice sites" \
        in out.stderr
    (tmp_path / "noic.py").write_text(
        "import numpy as np\nfrom spherio_cli.state import SPHState\n\n"
        "def make(config, eos, rng):\n    z = np.zeros(0)\n"
        "    return SPHState(tau=1.0, pos=np.zeros((0, 3)), u=np.zeros((0, 3)), nu=z, nb=z, ns=z, nq=z, dim=2,\n"
        "                    hxy=1.0, het=1.0)\n")
    (tmp_path / "u.optns").write_text("set ieos 04 set icomode 02 set idimension 2 set userico noic:make\n")
    out = spherio("run", "u.optns", "-q", cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr, out.stderr
    assert "noic:make returned no SPH particle" in out.stderr


@pytest.mark.parametrize("line", ["switch freezeout off\nwrite fzoutTable\nfname fzout s.fzo",
                                  "switch freezeout off\nswitch ihbt on"], ids=["write-fzout", "ihbt"])
def test_contradictory_switches_are_refused(tmp_path, line):
    (tmp_path / "c.optns").write_text(BASE + line + "\n")
    out = spherio("check", "c.optns", cwd=tmp_path)
    assert out.returncode == 2 and "but 'switch freezeout off' computes no surface" in out.stderr, out.stderr


@pytest.mark.parametrize(("body", "said"), [
    ("    import sys\n    sys.exit(0)\n", "the user IC 'bad:make' called sys.exit(0)"),
    ("    z = np.zeros(2)\n    return SPHState(tau=1.0, pos=[[np.nan, 0, 0], [1, 0, 0]], u=np.zeros((2, 3)), "
     "nu=[1.0, 1.0], nb=z, ns=z, nq=z, dim=2, hxy=1.0, het=1.0)\n", "returned positions that are not finite"),
], ids=["sys-exit", "nan-positions"])
def test_a_user_ic_that_exits_or_returns_nan_is_an_error(tmp_path, body, said):
    (tmp_path / "bad.py").write_text("import numpy as np\nfrom spherio_cli.state import SPHState\n\n"
                                     "def make(config, eos, rng):\n" + body)
    (tmp_path / "u.optns").write_text("set ieos 04 set icomode 02 set idimension 2 set userico bad:make\n")
    out = spherio("run", "u.optns", "-q", cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr and said in out.stderr, out.stderr
