"""The hydro stage in a run: solvediff() after the IC, its surveillance in ztr.data, its datasets in spherio.h5 and
the itrobmode snapshots (HDF5 and trobsrv text profiles)."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

import spherio_cli
from spherio_cli.options import loads
from spherio_cli.state import VOCABULARY, SPHState

BASE = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 5 "
        "set hxy 0.8 set dtau 0.3 switch freezeout off ")


def test_a_2d_event_with_snapshots_at_whole_fm(tmp_path):
    c = loads(BASE + "set itrobmode 02 set taumax 3.0", str(tmp_path / "t.optns"), tmp_path)
    result = spherio_cli.run(c, tmp_path / "out")
    assert result.events_done == 1 and result.complete  # switch freezeout off: the hydro is the last stage
    with h5py.File(tmp_path / "out" / "spherio.h5", "r") as h5:
        ev = h5["events/000000"]
        hydro = ev["hydro"]
        tau = hydro["steps_tau"][()]
        # dtau = 0.3 does not divide 1 fm: the steps land on 2.0 and 3.0 exactly (tau0 = 1 is the first instant)
        for t in (1.0, 2.0, 3.0):
            assert np.min(np.abs(tau - t)) < 1e-12, tau
        assert hydro.attrs["tau_end"] == 3.0 and "taumax" in hydro.attrs["end"]
        # the fluid and the particles the IC kept aside (they leave the EOM at tau0): the whole entropy
        total = ev["ic/sn"][()].sum() + ev["ic/aside_sn"][()].sum()
        np.testing.assert_allclose(hydro["steps_entropy"][()], total, rtol=1e-12)
        snaps = ev["evolution"]
        assert sorted(snaps) == ["0000", "0001", "0002"]
        assert [snaps[k].attrs["tau"] for k in sorted(snaps)] == [1.0, 2.0, 3.0]
        x = snaps["0002/x_axis/x"][()]
        temp = snaps["0002/x_axis/T"][()]
        assert x.shape == temp.shape and temp.max() > 0.1 and np.all(np.isfinite(temp))
        assert snaps["0000/x_axis/T"][()].max() > temp.max()  # it cooled
        n = len(ev["ic/sn"][()]) + len(ev["ic/aside_sn"][()])
        assert hydro["xx"].shape == (n,) and np.all(np.isfinite(hydro["ux"][()]))
        # the particles under the one vocabulary's names, in the IC's group and the hydro's
        names = {t.manual for t in VOCABULARY if t.column in SPHState.columns()}
        assert names == {"xx", "yy", "et", "ux", "uy", "ue", "sn", "br", "sr", "qr", "ident"}
        assert set(ev["ic"]) == names | {"aside_sn"} and names | {"left_at"} <= set(hydro)
    files = sorted(p.name for p in (tmp_path / "out" / "trobsrv" / "event000000").iterdir())
    assert "trobsrv-tau02.000-x_axis.dat" in files and "trobsrv-tau03.000-y_axis.dat" in files
    assert any(f.startswith("fldobsrv-") for f in files) and any(f.startswith("fldobsrv_fin-") for f in files)
    ztr = (tmp_path / "out" / "ztr.data").read_text()
    steps = [line for line in ztr.splitlines() if "solvediff: tau" in line]
    assert len(steps) == len(tau) and "eps_p" in steps[-1]


def test_particles_leave_below_tempfinal_and_the_event_ends(tmp_path):
    c = loads(BASE + "set tempfzout 0.25 set tempqmout 0.26 set tempfinal 0.2", str(tmp_path / "t.optns"), tmp_path)
    result = spherio_cli.run(c, tmp_path / "out")
    assert result.events_done == 1
    with h5py.File(tmp_path / "out" / "spherio.h5", "r") as h5:
        hydro = h5["events/000000/hydro"]
        assert hydro.attrs["end"] == "no particle is left in the EOM"
        n_eom = hydro["steps_n_eom"][()]
        assert n_eom[-1] == 0 and np.all(np.diff(n_eom) <= 0)
        left = hydro["left_at"][()]
        assert np.all(np.isfinite(left)) and left.max() == hydro.attrs["tau_end"]


def test_one_count_of_the_particles_at_tau0(tmp_path):
    """setin()'s report, the event's attributes and the hydro agree on the SPH particles at tau0: n_sph (every particle,
    the ones colder than tempfinal at their lattice site included) is the hydro's count, the event's entropy its S,
    and the hydro's first line splits them into those in the EOM and those colder by their SPH density."""
    import re

    from ..helpers.paths import AUAU

    text = AUAU.read_text() + "\nset nxico 12 set nyico 12 set nzico 6 set taumax 1.5 set nfreeze 1 set seed 4\n"
    result = spherio_cli.run(loads(text, "a.optns", tmp_path), tmp_path / "out")
    assert result.events_done == 1
    with h5py.File(tmp_path / "out" / "spherio.h5") as f:
        ev = f["events/000000"]
        attrs, hydro = dict(ev.attrs), ev["hydro"]
        n_hydro, s_hydro, n_eom0 = hydro["ident"].size, float(hydro["steps_entropy"][0]), int(hydro["steps_n_eom"][0])
        assert ev["ic"].attrs["n_sph"] == n_hydro
    assert attrs["n_aside"] > 0 and attrs["n_sph"] == n_hydro
    assert attrs["entropy"] == pytest.approx(s_hydro, rel=1e-12)
    ztr = (tmp_path / "out" / "ztr.data").read_text()
    setin = re.search(r"SPH particles: (\d+) = (\d+) at or above .* \+ (\d+) colder", ztr)
    total, fluid, aside = map(int, setin.groups())
    assert total == fluid + aside == n_hydro and aside == attrs["n_aside"]
    line = re.search(r"solvediff: (\d+) SPH particles at tau0 = [\d.]+ fm = (\d+) in the EOM \+ (\d+) colder", ztr)
    assert [int(g) for g in line.groups()] == [n_hydro, n_eom0, n_hydro - n_eom0]


def test_a_viscous_run_profiles_its_stresses(tmp_path):
    """iviscosity 03 with itrobmode 02: the snapshots (spherio.h5 and the trobsrv text) hold Pi and pi^{ij} beside T,
    under the names of state.VOCABULARY; the hydro group has the final stresses and the per-step counts."""
    c = loads(BASE + "set itrobmode 02 set taumax 2.0 set iviscosity 03 set etas 0.2 set visinit 01",
              str(tmp_path / "t.optns"), tmp_path)
    result = spherio_cli.run(c, tmp_path / "out")
    assert result.events_done == 1 and result.complete
    with h5py.File(tmp_path / "out" / "spherio.h5", "r") as h5:
        ev = h5["events/000000"]
        x_axis = ev["evolution/0001/x_axis"]
        assert {"bulk", "pixx", "pixy", "piyy", "T"} <= set(x_axis)
        assert np.abs(x_axis["pixx"][()]).max() > 0.0 and np.all(np.isfinite(x_axis["pixx"][()]))
        hydro = ev["hydro"]
        assert {"mass", "pixx", "bulk", "steps_regulated", "steps_negative_production"} <= set(hydro)
        assert hydro["steps_entropy"][-1] > hydro["steps_entropy"][0]
    text = (tmp_path / "out" / "trobsrv" / "event000000" / "trobsrv-tau02.000-x_axis.dat").read_text()
    assert "pixx[GeV/fm^3]" in text
    # spherio plot draws the inverse Reynolds numbers of those snapshots beside the temperature
    from ..helpers.cli import spherio

    assert spherio("plot", str(tmp_path / "out")).returncode == 0
    picture = tmp_path / "out" / "plots" / "stresses-event000000.png"
    assert picture.read_bytes()[:4] == b"\x89PNG" and picture.stat().st_size > 10_000


def test_the_eps_p_of_a_viscous_run_weighs_the_particles_by_their_sph_volume(tmp_path):
    """eps_p (ztr.data, steps_eps_p) sums T^xx - T^yy over the fluid with each particle's volume mass/sigma*: in a
    viscous run the particle's entropy nu grows by dissipation, and nu/sigma* is no longer its volume."""
    import dataclasses

    from spherio_cli import pipeline
    from spherio_cli.hydro import observe

    c = loads(BASE + "set taumax 2.0 set iviscosity 03 set etas 0.3 set visinit 01", str(tmp_path / "t.optns"),
              tmp_path)
    context = pipeline.RunContext()
    pipeline.load_eos(c, context)
    context = dataclasses.replace(context, per_event=["ic", "hydro"])
    event = pipeline.Event(0, pipeline.event_rng(1, 0))
    pipeline.build_ic(c, context, event)
    pipeline.run_hydro(c, context, event)
    evo = event.products.hydro
    level = evo.result.levels[-1]
    a = level.active
    assert level.tau == pytest.approx(2.0)
    by_volume = observe.momentum_anisotropy(level.e[a], level.P[a], level.u[a], level.gamma[a], level.mass[a],
                                            level.sigma[a])
    by_entropy = observe.momentum_anisotropy(level.e[a], level.P[a], level.u[a], level.gamma[a], level.nu[a],
                                             level.sigma[a])
    assert abs(by_entropy / by_volume - 1.0) > 5e-3  # the two weights differ here
    assert evo.eps_p[-1] == pytest.approx(by_volume, rel=1e-12)


def test_taurmin_floors_the_relaxation_times_and_keeps_the_step(tmp_path):
    """eta/s 0.01: tau_pi = 5 eta/(e + P) is ~0.02 fm, far below dtau 0.3 fm. With taurmin 0 the relaxation is exact
    and the step is shortened to half the shortest gamma tau_pi; with taurmin 2 tau_pi is at least 0.6 fm and the
    run keeps dtau, its stresses relaxing more slowly (the final pi^xx differs)."""
    runs = {}
    for floor in ("0", "2"):
        c = loads(BASE + f"set taumax 1.6 set iviscosity 03 set etas 0.01 set taurmin {floor}",
                  str(tmp_path / "t.optns"), tmp_path)
        assert spherio_cli.run(c, tmp_path / f"out{floor}").complete
        with h5py.File(tmp_path / f"out{floor}" / "spherio.h5", "r") as h5:
            hydro = h5["events/000000/hydro"]
            runs[floor] = (len(hydro["steps_tau"][()]) - 1, hydro["pixx"][()])
    assert runs["2"][0] == 2  # 1 -> 1.3 -> 1.6 fm
    assert runs["0"][0] > 20 * runs["2"][0]
    assert not np.allclose(runs["0"][1], runs["2"][1], rtol=1e-3)
