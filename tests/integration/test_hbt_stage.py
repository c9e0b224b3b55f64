"""``switch ihbt on`` in a run: the HBT radii of each event from its freeze-out surface (no hadron sampling), in
spherio.h5 and a text table, and drawn by ``spherio plot``."""

from __future__ import annotations

import subprocess

import h5py
import numpy as np
import pytest

from ..helpers.cli import SPHERIO

pytestmark = pytest.mark.slow  # 6 s on the 2-core CI machine: outside make test-fast

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off switch ihbt on\n")


def test_hbt_radii_of_a_run(tmp_path):
    (tmp_path / "h.optns").write_text(JOB)
    run = subprocess.run([str(SPHERIO), "run", "h.optns", "-o", "out", "-q"], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    with h5py.File(tmp_path / "out" / "spherio.h5", "r") as h5:
        ev = h5["events/000000"]
        assert "hbt" in ev and "hadrons" not in ev  # evgen is skipped with ihbt on
        hbt = ev["hbt"]
        kt, r_side, r_long = hbt["kt"][()], hbt["r_side"][()], hbt["r_long"][()]
        assert np.allclose(kt, [0.15, 0.25, 0.35, 0.45, 0.55, 0.65])
        # radii of a few fm, falling with K_T (flow: R_side; the longitudinal expansion: R_long ~ 1/sqrt(m_T))
        assert np.all((r_side > 1.0) & (r_side < 15.0)) and np.all(np.diff(r_long) < 0)
        assert np.all(np.isfinite(hbt["lam"][()]))
    table = np.loadtxt(tmp_path / "out" / "hbt" / "event000000.dat", comments="#")
    assert table.shape[0] == 6 and np.allclose(table[:, 0], kt)
    plot = subprocess.run([str(SPHERIO), "plot", "out"], cwd=tmp_path, capture_output=True, text=True)
    assert plot.returncode == 0, plot.stderr
    assert (tmp_path / "out" / "plots" / "hbt-event000000.png").stat().st_size > 10_000


def test_hbt_radii_of_a_viscous_run_use_its_delta_f(tmp_path):
    """iviscosity 03 with a zeta/s peak: the HBT block runs on the viscous surface with its shear and bulk delta f
    (the bulk correction's line in ztr.data), and the radii differ from those of the same surface without the
    stresses (``bulkdf`` 02 and 01 differ too)."""
    visc = JOB + ("set ieos 02 set iviscosity 03 set etas 0.2 set zetaskind 02 set zetas 0.05 set visinit 01 "
                  "set dtau 0.1\n")
    radii = {}
    for name, text in (("one", visc), ("two", visc + "set bulkdf 02\n")):
        (tmp_path / f"{name}.optns").write_text(text)
        run = subprocess.run([str(SPHERIO), "run", f"{name}.optns", "-o", name, "-q"], cwd=tmp_path,
                             capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
        ztr = (tmp_path / name / "ztr.data").read_text()
        method = "14-moment" if name == "one" else "momentum rescaling"
        assert f"evghbt: bulk delta f ({method})" in ztr
        with h5py.File(tmp_path / name / "spherio.h5", "r") as h5:
            assert np.any(h5["events/000000/freezeout/bulkfz"][()] != 0)
            radii[name] = h5["events/000000/hbt/mom_out"][()]
    assert np.all(np.isfinite(radii["one"])) and not np.allclose(radii["one"], radii["two"], rtol=1e-4)
