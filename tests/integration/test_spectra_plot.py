"""``spherio plot spectra``: a picture of an event's spectra from a real run, and a clear error where the event has
no observables (a run without the hadron emission)."""

from __future__ import annotations

import subprocess

import h5py
import numpy as np
import pytest

from ..helpers.cli import SPHERIO

pytestmark = pytest.mark.slow  # 13 s on the 2-core CI machine: outside make test-fast

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 3 set itrobmode 14\n")


def test_spectra_of_a_run_and_the_missing_observables(tmp_path):
    (tmp_path / "s.optns").write_text(JOB)
    run = subprocess.run([str(SPHERIO), "run", "s.optns", "-o", "out", "-q"], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    with h5py.File(tmp_path / "out" / "spherio.h5", "r") as h5:
        obs = h5["events/000000/observables"]
        assert obs.attrs["nsamplings"] == 3
        # pions dominate, the spectrum falls with pT, dN/deta is positive in the window |eta| < ywindow = 1
        assert obs.attrs["charged_dN/deta_eta_lt_0.5"] > 0
        spec = obs["spectrum_pi+"][()]
        assert spec[1] > spec[10] > 0 and np.all(obs["dndeta_charged"][()] > 0)
    plot = subprocess.run([str(SPHERIO), "plot", "spectra", "out"], cwd=tmp_path, capture_output=True, text=True)
    assert plot.returncode == 0, plot.stderr
    png = tmp_path / "out" / "spectra-event000000.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    every = subprocess.run([str(SPHERIO), "plot", "out"], cwd=tmp_path, capture_output=True, text=True)  # = plot all
    assert every.returncode == 0, every.stderr
    for name in ("temperature", "surface", "spectra"):
        pic = tmp_path / "out" / "plots" / f"{name}-event000000.png"
        assert pic.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and pic.stat().st_size > 10_000, name
    missing = subprocess.run([str(SPHERIO), "plot", "nowhere"], cwd=tmp_path, capture_output=True, text=True)
    assert missing.returncode == 2 and "no such file" in missing.stderr
    (tmp_path / "h.optns").write_text(JOB + "switch freezeout off set taumax 1.5\n")
    subprocess.run([str(SPHERIO), "run", "h.optns", "-o", "hydro", "-q"], cwd=tmp_path, check=True, timeout=300)
    bad = subprocess.run([str(SPHERIO), "plot", "spectra", "hydro"], cwd=tmp_path, capture_output=True, text=True)
    assert bad.returncode == 2 and "no observables" in bad.stderr and "Traceback" not in bad.stderr
