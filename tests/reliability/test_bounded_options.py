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


def _limited_memory(limit: int):
    """preexec_fn: the command's address space capped (a safety net: an emission that did allocate fails fast)."""
    import resource

    def limit_it() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    return limit_it


@pytest.mark.slow  # about 10 s
def test_an_emission_beyond_the_memory_budget_fails_its_event_before_it_samples(tmp_path):
    """A surface that emits far more hadrons than the machine can hold (here 10^4 times a Gubser-like one, read as a
    freeze-out table) fails its event with the estimate as its diagnostic, at once, instead of filling the memory."""
    import dataclasses
    import subprocess

    from spherio_cli.output.fzout import write_fzout
    from spherio_cli.output.hdf5 import event_attributes, event_groups, event_record
    from spherio_cli.pipeline import EMISSION_BYTES_PER_HADRON, EMISSION_MEMORY_SHARE

    from ..helpers.cli import SPHERIO
    from ..helpers.surfaces import gubser_like_surface

    surface = gubser_like_surface(dim=2, n=40)
    surface = dataclasses.replace(surface, sfrs=1e4 * surface.sfrs, sfrsxn=1e4 * surface.sfrsxn)
    write_fzout(tmp_path / "s.fzo", surface, ["test"])
    (tmp_path / "r.optns").write_text("set ieos 04 set idimension 2 set idecaymode 00\nfname fzout s.fzo\n"
                                      "read fzoutTable\n")
    one = spherio("run", "r.optns", "-o", "one", "-q", "--set", "nfreeze=1", cwd=tmp_path)
    assert one.returncode == 0, one.stderr
    per_sample = int(event_record(tmp_path / "one" / "spherio.h5", 0)["n_hadrons"])
    # four times the budget; the Poisson spread of one sample is below 1%
    nfreeze = int(4 * EMISSION_MEMORY_SHARE * physical_memory() / (per_sample * EMISSION_BYTES_PER_HADRON)) + 1
    assert nfreeze <= 10**6, "the surface emits too little for this machine's memory: scale it up"
    run = subprocess.run([str(SPHERIO), "run", "r.optns", "-o", "big", "-q", "--set", f"nfreeze={nfreeze}"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=120,
                         preexec_fn=_limited_memory(16 * 2**30))
    assert run.returncode == 65 and "Traceback" not in run.stderr, run.stderr
    assert event_groups(tmp_path / "big" / "spherio.h5") == {0: "failed"}
    said = str(event_attributes(tmp_path / "big" / "spherio.h5")[0]["diagnostic"])
    assert "the emission would hold about" in said and "of this machine's memory" in said, said
