"""``spherio example``: the example files shipped with the package, written where the user asks."""

from __future__ import annotations

from spherio_cli.cli import EXAMPLES

from ..helpers.cli import spherio
from ..helpers.paths import ROOT


def test_without_a_name_it_lists_every_example():
    out = spherio("example")
    assert out.returncode == 0
    assert [line.split()[0] for line in out.stdout.splitlines()] == list(EXAMPLES)


def test_an_example_and_the_files_it_reads_are_written_as_shipped(tmp_path):
    out = spherio("example", "auau-ico", "-o", str(tmp_path / "mine"))
    assert out.returncode == 0, out.stderr
    for name in EXAMPLES["auau-ico"][0]:  # the option file and the .ico it names
        assert (tmp_path / "mine" / name).read_bytes() == (ROOT / "optns" / name).read_bytes()
    again = spherio("example", "auau-ico", "-o", str(tmp_path / "mine"))  # never overwrites without --force
    assert again.returncode == 2 and "exists" in again.stderr and "--force" in again.stderr
    assert spherio("example", "auau-ico", "-o", str(tmp_path / "mine"), "--force").returncode == 0


def test_an_unknown_example_is_refused_with_the_names():
    out = spherio("example", "pbpb")
    assert out.returncode == 2
    assert "no example 'pbpb'" in out.stderr and "auau" in out.stderr and "Traceback" not in out.stderr


def test_the_viscous_example_runs_to_the_hadrons(tmp_path):
    """optns/auau-visc.optns (iviscosity 03, 2+1D, eta/s 0.08 and a zeta/s peak) end to end on a smaller lattice:
    exit 0, entropy made, the shear and bulk delta f applied to the hadrons and the clipped share logged, the
    surface's energy balance within 5e-3."""
    out = spherio("example", "auau-visc", "-o", str(tmp_path))
    assert out.returncode == 0, out.stderr
    run = spherio("run", str(tmp_path / "auau-visc.optns"), "-o", str(tmp_path / "out"), "--set", "seed=5",
                  "--set", "nxico=24", "--set", "nyico=24", "--set", "nfreeze=2", timeout=600)
    assert run.returncode == 0, run.stderr
    ztr = (tmp_path / "out" / "ztr.data").read_text()
    line = next(x for x in ztr.splitlines() if "solvediff:" in x and " steps, tau " in x)
    s0, s1 = (float(v) for v in line.split("; S ")[1].split(";")[0].split(" -> "))
    assert s1 > s0 * 1.01  # viscosity makes entropy
    assert "viscous delta f on" in ztr and "clipped" in ztr
    assert "setevg: bulk delta f (14-moment): yield factors" in ztr
    balance = next(x for x in ztr.splitlines() if "energy through the surface" in x)
    assert abs(float(balance.split("off by ")[1].split()[0])) < 5e-3


def test_the_viscous_example_in_3d_runs_to_the_hadrons(tmp_path):
    """The same example in 3+1D (idimension 3, 13 sites in eta_s on its 12 units): exit 0, entropy made, every
    surface element carries the stress with its eta-hat components (pi^{x eta}, pi^{y eta} not 0: the longitudinal
    flow shears), the delta f applied to the hadrons, and the surface's energy balance within 5e-3 (measured 1.0e-3;
    the default lattice of auau.optns with this transport: 4.0e-3)."""
    import h5py
    import numpy as np

    assert spherio("example", "auau-visc", "-o", str(tmp_path)).returncode == 0
    run = spherio("run", str(tmp_path / "auau-visc.optns"), "-o", str(tmp_path / "out"), "--set", "seed=5",
                  "--set", "nxico=24", "--set", "nyico=24", "--set", "nfreeze=2", "--set", "idimension=3",
                  "--set", "nzico=13", timeout=600)
    assert run.returncode == 0, run.stderr
    ztr = (tmp_path / "out" / "ztr.data").read_text()
    line = next(x for x in ztr.splitlines() if "solvediff:" in x and " steps, tau " in x)
    s0, s1 = (float(v) for v in line.split("; S ")[1].split(";")[0].split(" -> "))
    assert s1 > s0 * 1.05
    assert "viscous delta f on" in ztr and "setevg: bulk delta f (14-moment): yield factors" in ztr
    balance = next(x for x in ztr.splitlines() if "energy through the surface" in x)
    assert abs(float(balance.split("off by ")[1].split()[0])) < 5e-3
    with h5py.File(tmp_path / "out" / "spherio.h5") as f:
        event = f["events"][next(iter(f["events"]))]
        assert event["freezeout"].attrs["dim"] == 3 and event.attrs["n_hadrons"] > 1000
        pifz = event["freezeout"]["pifz"][:]
        assert np.abs(pifz[:, 3:]).max() > 0.05 * np.abs(pifz[:, :3]).max() > 0.0
        assert np.isfinite(pifz).all() and np.isfinite(event["freezeout"]["bulkfz"][:]).all()
