"""The flow response: the fluid's momentum anisotropy eps_p(tau) of a smooth elliptic state, and v2 of an event's
hadrons, converged with the particle spacing and against a grid code (docs/validation/flow.md).

* The deformed Gaussian (``validation.deformed_gaussian``: eps_2 = 0.2, sx = 2 fm, T0 = 0.4 GeV, at rest at
  tau0 = 0.6 fm, 2+1D, every particle kept) with the massless pion gas (ieos 04) against MUSIC (ideal, KT, dx = 0.2
  fm, the same EOS as a table; tests/data/music/, with its provenance): at h = 0.8 fm spherio is 2-4% below MUSIC at
  tau = 2-9 fm, the O(h^2) smoothing of SPH (max 4.3%, 2.8%, 2.3% at h = 0.8, 0.6, 0.4 fm, where MUSIC's own
  error is ~1%); asserted: within 5%.
* The same state at the particle spacing of the default option file (hxy over its lattice spacing) against the
  same h at spacing h/4: the spacing error. 2.0% at hxy/spacing = 3.1 (ieos 03: 0.3%, 08: 0.4%); at the manual's
  25 x 25 sites (1.56) eps_p(10 fm) is 25% low (ieos 03: 22%, 08: 31%): the particles lose their neighbours as the
  fluid expands.
  Asserted: within 3% on tau = 2-10 fm, for the conformal and the first-order (ieos 03) EOS.
* v2 of the pions of one 20-30% Au+Au event (the default job in 2+1D), Cooper-Frye by quadrature from its surface
  (``validation.surface_vn``, no sampling noise), at the option file's lattice and at twice as many sites per axis:
  |v2| 0.0198 vs 0.0195, psi_2 -0.17 vs -0.06 (6 events of seed 77: |v2| within 1.5-7%, psi_2 within 0.01-0.03 but
  for this one, whose v2 is the smallest); at the manual's 25 x 25 against 50 x 50, |v2| 0.0064 vs 0.0198.
  Asserted: |v2| within 10% and psi_2 within 0.15 rad.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from spherio_cli.analysis.validation import deformed_gaussian, eps_p_history, surface_vn
from spherio_cli.eos import build
from spherio_cli.options import load, loads
from spherio_cli.output.hdf5 import read_surface

from ..helpers.paths import AUAU, ROOT

pytestmark = pytest.mark.slow  # 15 s on the 2-core CI machine: outside make test-fast

MUSIC = ROOT / "tests" / "data" / "music"


def _eos(ieos: str):
    return build(loads(f"set ieos {ieos}", "e.optns", ROOT))


def _eps_p(eos, h: float, dx: float) -> tuple[np.ndarray, np.ndarray]:
    state = deformed_gaussian(eos, 0.2, dx=dx, h=h, extent=10.0)
    tau, eps = eps_p_history(state, eos.kernel(), 10.0)
    return tau, eps


def _spacing_ratio() -> float:
    """hxy over the transverse lattice spacing of the default option file."""
    c = load(AUAU)
    return float(c.hydro.hxy) / ((c.ic.xmaxico - c.ic.xminico) / c.ic.nxico)


@pytest.fixture(scope="module")
def conformal():
    eos = _eos("04")
    return eos, _eps_p(eos, 0.8, 0.2)


def test_the_smooth_conformal_response_against_music(conformal):
    _, (tau, eps) = conformal
    music = np.loadtxt(MUSIC / "gaussian_eos04_eps0.2.dat")
    sel = (music[:, 0] >= 2.0) & (music[:, 0] <= 9.0 + 1e-9)
    ours = np.interp(music[sel, 0], tau, eps.real)
    assert np.max(np.abs(ours / music[sel, 1] - 1.0)) < 0.05
    assert np.max(np.abs(eps.imag)) < 1e-9  # the state is symmetric under y -> -y: the event plane is the x axis
    assert 0.09 < eps.real[-1] < 0.11  # the response saturates (MUSIC: 0.106 at 10 fm)


@pytest.mark.parametrize("ieos", ["04", "03"])
def test_the_default_lattice_resolves_the_flow_response(conformal, ieos):
    eos = conformal[0] if ieos == "04" else _eos(ieos)
    tau, fine = conformal[1] if ieos == "04" else _eps_p(eos, 0.8, 0.2)
    tau_d, default = _eps_p(eos, 0.8, 0.8 / _spacing_ratio())
    sel = (tau >= 2.0) & (tau <= 10.0)
    ratio = np.interp(tau[sel], tau_d, np.abs(default)) / np.abs(fine[sel])
    assert np.max(np.abs(ratio - 1.0)) < 0.03


def _event_v2(tmp_path, nx: int) -> complex:
    out = tmp_path / f"n{nx}"
    args = [sys.executable, "-m", "spherio_cli", "run", str(AUAU), "-o", str(out), "-q", "--centrality", "20-30",
            "--events", "1", "--set", "seed=77", "--set", "idimension=2", "--set", "nzico=1", "--set", "nfreeze=1",
            "--set", "quimfz=off", "--set", f"nxico={nx}", "--set", f"nyico={nx}"]
    done = subprocess.run(args, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return surface_vn(read_surface(str(out / "spherio.h5"), 0))[2]


def test_the_v2_of_an_event_converges_with_the_lattice(tmp_path):
    nx = int(load(AUAU).ic.nxico)
    here, finer = _event_v2(tmp_path, nx), _event_v2(tmp_path, 2 * nx)
    assert abs(abs(here) / abs(finer) - 1.0) < 0.1
    assert abs(np.angle(here / finer)) / 2.0 < 0.15  # the event plane psi_2 = arg(v2)/2 [rad]
    assert 0.01 < abs(finer) < 0.05  # (0.0195: the event's eps_2 is 0.175)
