"""The IC stage of a run (ic/build.py through pipeline.py): every icomode into spherio.h5, seeded event by event."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

import spherio_cli
from spherio_cli.errors import UserError
from spherio_cli.ic import write_ico
from spherio_cli.ic.generators import gaussian_grid
from spherio_cli.options import loads
from spherio_cli.units import HBARC3

# massless pions (no table to build) on a coarse 2+1D lattice: each run takes well under a second
BASE = ("set ieos 04 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 11 set taumax 1.5 "
        "switch freezeout off ")


def run(tmp_path, text, name="out", **kw):
    config = loads(BASE + text, str(tmp_path / "t.optns"), tmp_path)
    result = spherio_cli.run(config, tmp_path / name, **kw)
    return result, h5py.File(tmp_path / name / "spherio.h5", "r")


def ic_of(h5, i=0):
    g = h5[f"events/{i:06d}"]
    return dict(g.attrs), {k: g["ic"][k][()] for k in g["ic"]}


def test_glauber_events_are_seeded_and_independent_of_the_number_of_events(tmp_path):
    r1, one = run(tmp_path, "set icomode 03 set nfull 1", "one")
    r2, two = run(tmp_path, "set icomode 03 set nfull 2", "two")
    assert r1.events_done == 1 and r2.events_done == 2 and r2.complete
    a0, ic0 = ic_of(one)
    b0, jc0 = ic_of(two)
    _, jc1 = ic_of(two, 1)
    assert a0["status"] == "ok" and a0["npart"] == b0["npart"]
    for k in ic0:
        assert np.array_equal(ic0[k], jc0[k]), k  # event 0 is event 0, whatever nfull
    assert ic0["sn"].size != jc1["sn"].size or not np.array_equal(ic0["sn"], jc1["sn"])
    assert one.attrs["seed"] == 11 and "set icomode 03" in one.attrs["option_file"]
    # the event's entropy attribute is the sum over all its particles, the aside ones included (per unit eta in 2+1D)
    assert a0["entropy"] == pytest.approx(ic0["sn"].sum() + ic0["aside_sn"].sum(), rel=1e-12)


def test_an_ico_file_is_read_into_particles(tmp_path):
    grid = gaussian_grid(nx=15, ny=15, nz=1, tau0=0.6)
    write_ico(grid, tmp_path / "g.ico")
    _, h5 = run(tmp_path, "set icomode 00 fname ico g.ico")
    attrs, ic = ic_of(h5)
    n = attrs["n_sph"]  # every particle: the sites colder than tempfinal (kept aside) included
    assert attrs["tau0"] == 0.6 and attrs["n_sph"] == ic["sn"].size + ic["aside_sn"].size and attrs["n_aside"] > 0
    assert n == np.count_nonzero(grid.e)
    # nu = s gamma tau0 dx dy with s of the massless pion gas at the site's e (v = 0: gamma = 1)
    a = 3 * np.pi**2 / 90 / HBARC3  # P = a T^4, g = 3
    s = 4 * a * (grid.e.ravel() / (3 * a)) ** 0.75
    dx, dy, _ = grid.spacing
    assert ic["sn"].sum() + ic["aside_sn"].sum() == pytest.approx(s.sum() * 0.6 * dx * dy, rel=1e-12)


def test_icomode_01_takes_the_grid_handed_over_in_memory(tmp_path):
    grid = gaussian_grid(nx=15, ny=15, nz=1, tau0=1.0, e0=5.0)
    result, h5 = run(tmp_path, "set icomode 01", ic=grid)
    attrs = ic_of(h5)[0]
    assert result.events_done == 1 and attrs["n_sph"] == grid.e.size
    config = loads(BASE + "set icomode 01", str(tmp_path / "t.optns"), tmp_path)
    with pytest.raises(UserError, match="icomode 01 takes the IC handed over in memory, and none was"):
        spherio_cli.run(config, tmp_path / "none")


USER_IC = '''
import numpy as np
from spherio_cli.state import SPHState

def two(config, eos, rng):
    z = np.zeros(2)
    return SPHState(tau=0.8, pos=[[0, 0, 0], [1, 0, 0]], u=np.zeros((2, 3)), nu=[5.0, 7.0], nb=z, ns=z, nq=z,
                    dim=2, hxy=config.hydro.hxy, het=config.hydro.het)

def broken(config, eos, rng):
    raise RuntimeError("no particles today")
'''


def test_icomode_02_calls_the_users_config_override(tmp_path):
    (tmp_path / "myic.py").write_text(USER_IC)
    (tmp_path / "t.optns").write_text(BASE + "set icomode 02 set userico myic:two\n")
    result = spherio_cli.run(spherio_cli.load_config(str(tmp_path / "t.optns")), tmp_path / "out")
    assert result.events_done == 1
    _, ic = ic_of(h5py.File(tmp_path / "out" / "spherio.h5", "r"))
    assert list(ic["sn"]) == [5.0, 7.0] and list(ic["xx"]) == [0.0, 1.0]
    (tmp_path / "t.optns").write_text(BASE + "set icomode 02\nset userico myic:broken\n")
    with pytest.raises(UserError, match=r"t.optns:2:13: the user IC 'myic:broken' failed: RuntimeError: no particles"):
        spherio_cli.run(spherio_cli.load_config(str(tmp_path / "t.optns")), tmp_path / "out2")


def test_a_trento_grid_is_an_entropy_ic(tmp_path):
    n = 10  # grid-max 1 fm, step 0.2 fm: 10 x 10 cells
    rows = np.outer(np.hanning(n + 2)[1:-1], np.hanning(n + 2)[1:-1]) * 40.0
    text = "# event 0\n# b = 1.5\n# npart = 300\n# mult = 1000\n" + "\n".join(" ".join(f"{v:.6e}" for v in r)
                                                                               for r in rows)
    (tmp_path / "0.dat").write_text(text + "\n")
    _, h5 = run(tmp_path, "set icomode 04 fname ico 0.dat set gridmax 1.0 set gridstep 0.2 set tempoico 0.5")
    attrs, ic = ic_of(h5)
    # norm 1/tau0: s tau0 = T_R, so sum nu = sum T_R dx dy (gamma = 1)
    written = np.loadtxt(tmp_path / "0.dat")  # the 7 digits in the file
    total = ic["sn"].sum() + ic["aside_sn"].sum()
    assert attrs["tau0"] == 0.5 and total == pytest.approx(written.sum() * 0.2 * 0.2, rel=1e-12)


def _trento_rows(amplitude: float, n: int = 10) -> np.ndarray:
    return np.outer(np.hanning(n + 2)[1:-1], np.hanning(n + 2)[1:-1]) * amplitude


TRENTO = "set icomode 04 set gridmax 1.0 set gridstep 0.2 set tempoico 0.5 "


def test_a_trento_event_set_gives_each_full_event_its_own_initial_state(tmp_path):
    """An HDF5 file of TRENTo events (datasets event_0, event_1, ...): full event k reads event trentofirst + k,
    with its b; trentonorm scales the entropy."""
    with h5py.File(tmp_path / "events.h5", "w") as f:
        for k, amplitude in enumerate((10.0, 20.0, 30.0)):
            f.create_dataset(f"event_{k}", data=_trento_rows(amplitude)).attrs.update({"b": 1.0 + k, "npart": 50})
    _, h5 = run(tmp_path, TRENTO + "fname ico events.h5 set nfull 2 set trentofirst 1 set trentonorm 2")
    unit = _trento_rows(1.0).sum() * 0.2 * 0.2  # sum nu = trentonorm sum T_R dx dy (gamma = 1, s tau0 = T_R)
    for event, amplitude, b in ((0, 20.0, 2.0), (1, 30.0, 3.0)):
        attrs, ic = ic_of(h5, event)
        assert ic["sn"].sum() + ic["aside_sn"].sum() == pytest.approx(2 * amplitude * unit, rel=1e-12)
        assert attrs["b"] == b


def test_a_folder_of_trento_files_is_read_in_event_order(tmp_path):
    folder = tmp_path / "trento"
    folder.mkdir()
    for k in (0, 1, 2, 10):  # 10.dat sorts before 2.dat as text
        rows = _trento_rows(10.0 * (k + 1))
        (folder / f"{k}.dat").write_text(f"# event {k}\n# b = {k}\n" + "\n".join(" ".join(f"{v:.6e}" for v in r)
                                                                              for r in rows) + "\n")
    (folder / "notes.txt").write_text("not an event\n")
    _, h5 = run(tmp_path, TRENTO + "fname ico trento set nfull 3")
    assert [ic_of(h5, k)[0]["b"] for k in range(3)] == [0.0, 1.0, 2.0]


def test_an_event_set_shorter_than_the_run_is_refused_before_anything_is_computed(tmp_path):
    with h5py.File(tmp_path / "two.h5", "w") as f:
        for k in range(2):
            f.create_dataset(f"event_{k}", data=_trento_rows(10.0))
    (tmp_path / "t.optns").write_text(BASE + TRENTO + "fname ico two.h5 set nfull 2 set trentofirst 1\n")
    from ..helpers.cli import spherio

    for command in ("check", "run"):
        done = spherio(command, "t.optns", cwd=tmp_path)
        assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr
        assert "full event 1 reads TRENTo initial state 2 (trentofirst 1 + 1)" in done.stderr
        assert "holds 2" in done.stderr and "t.optns:1:" in done.stderr
    assert not (tmp_path / "t" / "spherio.h5").exists()  # stopped before any event


def test_one_fixed_initial_state_for_several_full_events_is_warned_about(tmp_path):
    write_ico(gaussian_grid(tau0=1.0, nx=4, ny=4, nz=1, xmin=-2, xmax=2, ymin=-2, ymax=2, zmin=0, zmax=0),
              tmp_path / "x.ico")
    config = loads(BASE + "set icomode 00 fname ico x.ico set nfull 3", str(tmp_path / "t.optns"), tmp_path)
    assert any("repeat the same hydro" in w for w in config.warnings)
    config = loads(BASE + "set icomode 03 set nfull 3", str(tmp_path / "t.optns"), tmp_path)
    assert not any("repeat the same hydro" in w for w in config.warnings)


def test_a_missing_ico_file_name_is_an_error_at_icomode(tmp_path):
    with pytest.raises(UserError, match=r"t.optns:1:\d+: icomode 04 reads a TRENTo event or event set, but no file"):
        run(tmp_path, "set icomode 04")


def test_spherio_ic_generate_writes_the_generators_event_as_an_ico_file(tmp_path):
    import subprocess

    from spherio_cli.ic import read_ico
    from spherio_cli.ic.generators import gubser_grid

    from ..helpers.cli import SPHERIO

    (tmp_path / "g.optns").write_text(BASE + "set icomode 05 set xminico -3 set xmaxico 3 set yminico -3 "
                                             "set ymaxico 3\n")
    out = subprocess.run([SPHERIO, "ic", "generate", "g.optns", "-o", "g.ico"], cwd=tmp_path, capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr
    got = read_ico(tmp_path / "g.ico")
    want = gubser_grid(1.0, nx=15, ny=15, nz=1, xmin=-3, xmax=3, ymin=-3, ymax=3, zmin=-6, zmax=6)
    assert np.array_equal(got.e, want.e) and np.array_equal(got.v, want.v) and got.tau0 == 1.0
    (tmp_path / "0.dat").write_text("# event 0\n# b = 2.5\n" + "\n".join(" ".join(f"{v:.6e}" for v in r)
                                                                     for r in _trento_rows(40.0)) + "\n")
    (tmp_path / "t.optns").write_text(BASE + TRENTO + "fname ico 0.dat set laproj 82 set maproj 208 set latarg 82 "
                                             "set matarg 208 set ecms 2760\n")
    out = subprocess.run([SPHERIO, "ic", "generate", "t.optns", "-o", "t.ico"], cwd=tmp_path, capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr
    got = read_ico(tmp_path / "t.ico")  # the header: the option file's system where TRENTo's file has none
    assert (got.laproj, got.maproj, got.latarg, got.matarg, got.engy, got.bminim) == (82, 208, 82, 208, 2760.0, 2.5)
    (tmp_path / "f.optns").write_text(BASE + "set icomode 00\n")
    out = subprocess.run([SPHERIO, "ic", "generate", "f.optns", "-o", "f.ico"], cwd=tmp_path, capture_output=True,
                         text=True)
    assert out.returncode == 2 and "icomode 00 does not generate an IC" in out.stderr and "Traceback" not in out.stderr


def test_the_ico_example_runs(tmp_path):
    from ..helpers.paths import ROOT

    config = spherio_cli.load_config(str(ROOT / "optns" / "auau-ico.optns")).replace("test", taumax=2.0,
                                                                                      freezeout=False)
    result = spherio_cli.run(config, tmp_path / "out")
    assert result.events_done == 1 and result.complete
    attrs, ic = ic_of(h5py.File(tmp_path / "out" / "spherio.h5", "r"))
    assert attrs["n_sph"] > 400 and attrs["tau0"] == 1.0 and ic["sn"].sum() > 0


def test_a_coarse_ico_lattice_is_named_in_the_setin_report():
    """An .ico file brings its own lattice: setin's report warns when hxy is under 3 of its spacings (the flow
    response is under-resolved there, docs/validation/flow.md); the example's 50 x 50 on 16 fm with hxy 1 fm is 3.1."""
    from spherio_cli.eos import build
    from spherio_cli.ic.build import initial_state

    from ..helpers.paths import ROOT

    config = spherio_cli.load_config(str(ROOT / "optns" / "auau-ico.optns"))
    eos = build(config)
    fine = initial_state(config, eos, np.random.default_rng(0))
    assert not any("WARNING: hxy" in line for line in fine.report)
    coarse = initial_state(config.replace("test", hxy=0.5), eos, np.random.default_rng(0))
    assert any("WARNING: hxy 0.5 fm is 1.56 lattice spacings (0.32 fm)" in line and "at least 96 x 96 sites" in line
               for line in coarse.report)
