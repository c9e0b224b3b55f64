"""The hydro stage in a run: solvediff() after the IC, its surveillance in ztr.data, its datasets in spherio.h5 and
the itrobmode snapshots (HDF5 and trobsrv text profiles)."""

from __future__ import annotations

import h5py
import numpy as np

from spherio_cli import pipeline
from spherio_cli.options import loads

BASE = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 5 "
        "set hxy 0.8 set dtau 0.3 switch freezeout off ")


def test_a_2d_event_with_snapshots_at_whole_fm(tmp_path):
    c = loads(BASE + "set itrobmode 02 set taumax 3.0", str(tmp_path / "t.optns"), tmp_path)
    result = pipeline.run(c, tmp_path / "out")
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
        total = ev["ic/ss"][()].sum() + ev["ic/aside_ss"][()].sum()
        np.testing.assert_allclose(hydro["steps_entropy"][()], total, rtol=1e-12)
        snaps = ev["evolution"]
        assert sorted(snaps) == ["0000", "0001", "0002"]
        assert [snaps[k].attrs["tau"] for k in sorted(snaps)] == [1.0, 2.0, 3.0]
        x = snaps["0002/x_axis/x"][()]
        temp = snaps["0002/x_axis/T"][()]
        assert x.shape == temp.shape and temp.max() > 0.1 and np.all(np.isfinite(temp))
        assert snaps["0000/x_axis/T"][()].max() > temp.max()  # it cooled
        n = len(ev["ic/ss"][()]) + len(ev["ic/aside_ss"][()])
        assert hydro["xx"].shape == (n,) and np.all(np.isfinite(hydro["ux"][()]))
    files = sorted(p.name for p in (tmp_path / "out" / "trobsrv" / "event000000").iterdir())
    assert "trobsrv-tau02.000-x_axis.dat" in files and "trobsrv-tau03.000-y_axis.dat" in files
    assert any(f.startswith("fldobsrv-") for f in files) and any(f.startswith("fldobsrv_fin-") for f in files)
    ztr = (tmp_path / "out" / "ztr.data").read_text()
    steps = [line for line in ztr.splitlines() if "solvediff: tau" in line]
    assert len(steps) == len(tau) and "eps_p" in steps[-1]


def test_particles_leave_below_tempfinal_and_the_event_ends(tmp_path):
    c = loads(BASE + "set tempfzout 0.25 set tempqmout 0.26 set tempfinal 0.2", str(tmp_path / "t.optns"), tmp_path)
    result = pipeline.run(c, tmp_path / "out")
    assert result.events_done == 1
    with h5py.File(tmp_path / "out" / "spherio.h5", "r") as h5:
        hydro = h5["events/000000/hydro"]
        assert hydro.attrs["end"] == "no particle is left in the EOM"
        n_eom = hydro["steps_n_eom"][()]
        assert n_eom[-1] == 0 and np.all(np.diff(n_eom) <= 0)
        left = hydro["left_at"][()]
        assert np.all(np.isfinite(left)) and left.max() == hydro.attrs["tau_end"]
