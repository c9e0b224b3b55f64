"""Ideal 2+1D entropy SPH against ideal Gubser flow (PHYSICS.md 4.2), massless pions (ieos 04, P = e/3).

Set-up (``analysis.validation.gubser_state``): q = 1 fm^-1, T0hat = 2.5 (T = 0.49 GeV at the centre at tau0 = 1 fm,
0.18 GeV at r = 3 fm; 0.21 and 0.17 GeV at tau = 2 fm), particles on the cell centres of a square lattice of
spacing dx = 0.05 fm on [-4.5, 4.5]^2 fm (32400 particles), nu = s gamma tau0 dx^2 and u = u^r (x, y)/r from the
analytic solution, h = 2 dx = 0.1 fm, RK2 (midpoint) with dtau = 0.02 fm. Compared at tau = 1.5 and 2 fm over the
particles with r < 3 fm: the relative L1 errors sum |e_sph - e_an| / sum e_an (e_sph from the SPH sigma* and the
particle's u) and the same for u^x must be below 5e-3 (measured: e 3.2e-3 and 4.1e-3, u^x 9e-4 and 1.6e-3; the
reference grid code reaches 2.9e-3 and 4.0e-3 for e on a 0.05 fm grid).

Resolution notes (measured): at tau0 the kernel smoothing of the lattice alone gives 3.4e-3 in e (h = 0.1 fm); the
Gubser centre expands (the central particle spacing grows ~2.5 times by tau = 2 fm), so h must stay >= ~2 dx:
h = 1.5 dx runs to 2e-2 at tau = 2 fm, h = 0.15 fm on dx = 0.1 fm to 2.5e-2, h = 3 dx on dx = 0.05 fm to 8e-3 (the
smoothing error grows as h^2). At h = 2 dx the centre is still thin in particles at tau = 2 fm (u^r 3% low at
r < 0.5 fm, for any dx: the u^x floor of 1.6e-3); dx = 0.025 fm, h = 3 dx gives 2.4e-3 (e) and 3.6e-4 (u^x) with
four times the particles. Outside the square is vacuum, but the fluid at r >~ 3.5 fm streams outwards at
v >~ c_s by tau ~ 1.5 fm, so the edge rarefaction never reaches r < 3 fm: half-widths 3.5, 4 and 6 fm give the
same errors to four digits. dtau = 0.01 fm changes them by < 1e-5.
"""

from __future__ import annotations

import time

import pytest

from spherio_cli.analysis import validation
from spherio_cli.eos import build
from spherio_cli.hydro import solvediff
from spherio_cli.options import loads

HALF, DX, HDX, DTAU, METHOD = 4.5, 0.05, 2.0, 0.02, "rk2"
TOL = 5e-3


@pytest.fixture(scope="module")
def kernel():
    return build(loads("set ieos 04", "x.optns")).kernel()


def test_gubser_l1_errors(kernel):
    t = time.perf_counter()
    st = validation.gubser_state(kernel, HALF, DX, HDX)
    errs = {}
    for tau in (1.5, 2.0):
        st, _ = solvediff.evolve(st, kernel, DTAU, tau, METHOD)
        assert st.tau == pytest.approx(tau, abs=1e-12)
        errs[tau] = validation.gubser_errors(st, kernel)
    msg = "; ".join(f"tau {tau:g} fm: L1(e) {er['e']:.2e}, L1(u^x) {er['ux']:.2e} over {er['n']} particles"
                    for tau, er in errs.items())
    msg += f" (dx {DX} fm, h {HDX * DX:g} fm, dtau {DTAU} fm, {METHOD}; {time.perf_counter() - t:.1f} s)"
    print("\nGubser:", msg)
    assert all(er["n"] > 1000 for er in errs.values()), msg
    assert all(er["e"] < TOL and er["ux"] < TOL for er in errs.values()), msg
