"""The viscous EOM (iviscosity 03, Israel-Stewart) against viscous Gubser flow (PHYSICS-viscous V3; Marrochio et al.,
PRC 91 014903): the test with transverse flow, its gradients and its acceleration, which Bjorken flow has none of.

Set-up (``analysis.validation.viscous_gubser_state``): q = 1 fm^-1, T0hat = 1.2 (T = 0.237 GeV at the centre at tau0 =
1 fm), eta/s = 0.2, tau_pi = 5 eta/(e + P), massless pions (ieos 04), each particle with T, u and its shear stress
from the semi-analytic solution at tau0 (pi/(e + P) reaches 0.3 at r = 2 fm on that slice), h = 2 dx on
[-4.5, 4.5]^2 fm, RK2 with dtau 0.02 fm. Relative L1 errors over r < 3 fm at tau = 1.2, 1.5, 2 fm, measured:

| dx, h [fm] | T | pi^xx/(e + P) | u^x |
|---|---|---|---|
| 0.1, 0.2 | 3.2e-3, 3.3e-3, 3.3e-3 | 1.4e-2, 1.7e-2, 2.1e-2 | 4.2e-4, 1.1e-3, 2.1e-3 |
| 0.05, 0.1 (the ideal Gubser test's) | 8.1e-4, 8.2e-4, 9.9e-4 | 3.4e-3, 4.4e-3, 7.6e-3 | 2.1e-4, 7.3e-4, 1.5e-3 |

second order in h (the T error is the kernel's smoothing of the initial state, as in the ideal test); dtau 0.01 fm
changes them by < 2e-4. The reference reproduces V3's table to its five digits (checked first).
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli import analytic
from spherio_cli.analysis import validation
from spherio_cli.eos import build
from spherio_cli.hydro import solvediff
from spherio_cli.hydro.transport import Transport
from spherio_cli.options import loads

TAUS = (1.2, 1.5, 2.0)


@pytest.fixture(scope="module")
def pions():
    return build(loads("set ieos 04", "x.optns"))


def test_the_reference_gives_the_published_numbers():
    """PHYSICS-viscous V3 table (A): T, u^x, pi^xx/(e + P), pi^yy/(e + P) at y = 0."""
    ref = {1.2: ([0.195167, 0.193877, 0.136740], [0, 0.973841, 1.117985], [-2.0522e-3, -7.5640e-3, -2.5718e-1],
                 [-2.0522e-3, -3.8822e-3, -1.1431e-1]),
           2.0: ([0.102216, 0.109962, 0.116033], [0, 0.894427, 1.940285], [-2.3199e-2, -2.2379e-2, -2.1293e-2],
                 [-2.3199e-2, -1.2433e-2, -4.4690e-3])}
    for tau, (T, ux, pxx, pyy) in ref.items():
        g = analytic.viscous_gubser(tau, np.array([0.0, 1.0, 2.0]), np.zeros(3), 0.2)
        np.testing.assert_allclose(g["T"], T, atol=6e-7)
        np.testing.assert_allclose(g["ux"], ux, atol=6e-7)
        np.testing.assert_allclose(g["pixx"], pxx, rtol=5e-5, atol=1e-8)
        np.testing.assert_allclose(g["piyy"], pyy, rtol=5e-5, atol=1e-8)
        # tracelessness and orthogonality of the mapped tensor at y = 0: tau^2 pi^ee = pi^tautau - pi^xx - pi^yy
        # with pi^tautau = (u^x)^2 pi^xx/gamma^2
        pitt = g["ux"] ** 2 * g["pixx"] / (1.0 + g["ux"] ** 2)
        np.testing.assert_allclose(g["piee"], pitt - g["pixx"] - g["piyy"], rtol=1e-12, atol=1e-15)


def errors(pions, dx: float) -> dict[float, dict[str, float]]:
    state = validation.viscous_gubser_state(pions, 4.5, dx, 2.0)
    out: dict[float, dict[str, float]] = {}
    solvediff.solvediff(state, pions.kernel(), solvediff.Settings(0.02, "rk2", taumax=2.0, isolated=False,
                                                                  instants=TAUS, viscous=Transport(etas=0.2)),
                        observer=lambda tau, lv: out.setdefault(tau, validation.viscous_gubser_errors(lv)))
    return out


def test_viscous_gubser_on_h_02(pions):
    err = errors(pions, 0.1)
    assert sorted(err) == list(TAUS) and all(e["n"] > 1000 for e in err.values())
    assert all(e["T"] < 5e-3 and e["pixx"] < 3e-2 and e["ux"] < 3e-3 for e in err.values()), err


@pytest.mark.slow
def test_viscous_gubser_converges_in_h(pions):
    coarse, fine = errors(pions, 0.1), errors(pions, 0.05)
    assert all(fine[t]["T"] < 1.5e-3 and fine[t]["pixx"] < 1e-2 for t in TAUS), fine  # T within the 5e-3 asked
    assert all(coarse[t]["T"] > 3.0 * fine[t]["T"] and coarse[t]["pixx"] > 2.5 * fine[t]["pixx"] for t in TAUS)
