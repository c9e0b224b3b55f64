"""The viscous EOM in 3+1D Milne coordinates (hydro.viscous, dim 3): the ideal limit, the conservation laws and the
entropy on a hot spot with longitudinal flow, and viscous Bjorken flow about a shifted origin, a 3+1D solution with
eta_s dependence and u^eta != 0 whose reference is the 1-D solution of PHYSICS-viscous V2.

The hot spot: a Gaussian in T (0.12 to 0.42 GeV) in x, y and eta_s, a transverse shear and drift and a longitudinal
flow tau u^eta = 0.1 eta_s + 0.02 x, massless pions, 14 x 14 x 13 particles (dx 0.5 fm, d eta 0.2; h 0.8 fm, 0.35).
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.analysis.validation import ShiftedBjorken
from spherio_cli.eos import build
from spherio_cli.hydro import solvediff
from spherio_cli.hydro.transport import Transport
from spherio_cli.options import loads
from spherio_cli.state import SPHState


@pytest.fixture(scope="module")
def pions():
    return build(loads("set ieos 04", "x.optns"))


def hot_spot(eos) -> SPHState:
    g = (np.arange(14) + 0.5) * 0.5 - 3.5
    e = (np.arange(13) + 0.5) * 0.2 - 1.3
    x, y, z = np.meshgrid(g, g, e, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    n = pos.shape[0]
    T = 0.12 + 0.3 * np.exp(-0.5 * ((pos[:, 0] / 1.3) ** 2 + (pos[:, 1] / 0.9) ** 2 + (pos[:, 2] / 0.6) ** 2))
    u = np.column_stack([0.05 * pos[:, 1], 0.02 * pos[:, 0] + 0.03, 0.1 * pos[:, 2] + 0.02 * pos[:, 0]])
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    zero = np.zeros(n)
    return SPHState(1.0, pos, u, eos.at_T(T).s * 0.5 * 0.5 * 0.2 * gamma, zero, zero, zero, 3, 0.8, 0.35)


def run(eos, transport: Transport | None, dtau: float = 0.02, visinit: int = 0):
    return solvediff.solvediff(hot_spot(eos), eos.kernel(), solvediff.Settings(
        dtau, "rung", taumax=2.0, isolated=False, viscous=transport, visinit=visinit))


def test_eta_and_zeta_zero_give_the_ideal_run(pions):
    """With no viscosity the 3+1D viscous EOM (momentum tau^2 T^{tau eta-hat}/sigma* in eta, the 3-D Newton of
    findbt's viscous variant, the 3 x 3 acceleration) is the ideal one, particle by particle, to round-off."""
    ideal, zero = run(pions, None).levels[-1], run(pions, Transport(etas=0.0)).levels[-1]
    np.testing.assert_allclose(zero.pos, ideal.pos, rtol=0, atol=1e-12)
    np.testing.assert_allclose(zero.T, ideal.T, rtol=1e-12)
    np.testing.assert_allclose(zero.u, ideal.u, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(zero.nu, ideal.nu)
    assert np.abs(ideal.u[:, 2]).max() > 0.1 and not zero.shear.any() and not zero.bulk.any()


def test_momentum_is_conserved_and_entropy_grows(pions):
    """sum mass q (the eta component covariant) is conserved to round-off; the total entropy grows every step with
    eta/s 0.08 and zeta/s 0.05; E + E_z (the longitudinal work with tau^2 T^{eta eta} of the viscous T^{mu nu}) is
    conserved to 2.5e-4 between tau 1 and 2 fm at dtau 0.02 and 0.01 alike: the discretisation, as in 2+1D, where
    the same transverse spot at this resolution (dx 0.5 fm, h 0.8) gives 1.0e-4 with bulk alone and the 3+1D run
    of it, uniform in eta_s, 1.5e-4; halving dx brings the bulk case from 2.1e-4 to 1.2e-4. The ideal run keeps
    E + E_z to 1.1e-5 (its time step)."""
    transport = Transport(etas=0.08, zetaskind=1, zetas=0.05)
    res = run(pions, transport, visinit=1)
    p0, lv = res.levels[0], res.levels[-1]
    total = (lv.mass[:, None] * lv.mom).sum(axis=0)
    np.testing.assert_allclose(total, (p0.mass[:, None] * p0.mom).sum(axis=0), rtol=0, atol=1e-12)
    assert abs(total[1]) > 0.1
    entropy = np.asarray(res.log.entropy)
    assert np.all(np.diff(entropy) > 0.0) and entropy[-1] > 1.05 * entropy[0]
    drift = [abs(r.log.total(-1) / r.log.total(0) - 1.0) for r in (res, run(pions, transport, dtau=0.01, visinit=1))]
    assert max(drift) < 4e-4, drift  # measured 2.5e-4, 2.3e-4
    assert abs(drift[0] - drift[1]) < 0.2 * drift[0]  # not the step
    assert np.abs(lv.shear[:, 3:]).max() > 1e-4  # the eta components of pi are evolved


BJORKEN = ShiftedBjorken(d=1.0, T0=0.45, tau_ref=2.0, etas=0.08, navier_stokes=True)


@pytest.fixture(scope="module")
def shifted(pions):
    """Shifted viscous Bjorken flow (module docstring) on |x|, |y| < 3 fm, |eta_s| < 2.5, dx 0.5 fm, d eta 0.1
    (h 1.75 spacings), rk4 dtau 0.02 fm from tau0 = 1 fm, where tau' runs from 2 fm (eta_s = 0) up and u^eta-hat
    from 0 to -0.95; the errors of the central column at tau = 1.25 and 1.5 fm."""
    got = {}

    def observer(tau, level):
        got[tau] = BJORKEN.errors(level, reach=0.5, eta_max=0.6)

    state = BJORKEN.state(pions, half=3.0, emax=2.5, dx=0.5, de=0.1)
    solvediff.solvediff(state, pions.kernel(), solvediff.Settings(
        0.02, "rk4", taumax=1.5, isolated=False, instants=(1.25, 1.5), viscous=Transport(etas=BJORKEN.etas)),
        observer=observer)
    return got


def test_shifted_bjorken_flow(shifted):
    """The particles of the central column (|x|, |y| < 0.5 fm, |eta_s| < 0.6, u^eta-hat up to 0.26) against V2's
    solution at their tau' (the rarefactions of the edges have not reached them). Measured at tau = 1.25, 1.5 fm: T
    2.6e-4, 2.6e-4; phibar 3.2e-3 (the Navier-Stokes start of the reference relaxing to SPH's own gradients), 3.4e-4;
    u^eta-hat 1.1e-4, 6.1e-5. The ideal run of the same lattice against ideal shifted Bjorken flow is as far: T
    2.7e-4, 2.4e-4 and u^eta-hat 1.1e-4, 7.1e-5 (the SPH resolution; 20000 particles on |x|, |y| < 5 fm give T
    3.2e-4 and phibar 2.8e-4 at 1.5 fm). The viscous heating is resolved: the reference's T is 1.7e-3 to 2.0e-3 above
    the ideal one's there. pi^{x eta}, pi^{y eta} stay 0 as in the reference (under 1e-3 of phi)."""
    assert set(shifted) == {1.25, 1.5}
    for tau, err in shifted.items():
        assert err["n"] >= 50 and err["ueta_max"] > 0.2
        assert err["T"] < 4e-4, (tau, err)
        assert err["phibar"] < (5e-3 if tau < 1.4 else 1e-3), (tau, err)
        assert err["ueta"] < 2e-4, (tau, err)
        assert err["pieta"] < 1e-3, (tau, err)
    from spherio_cli import analytic

    taup, _ = analytic.shifted_bjorken_frame(1.5, np.linspace(-0.6, 0.6, 7), BJORKEN.d)
    T, _ = BJORKEN.reference(taup)
    ideal = BJORKEN.T0 * (BJORKEN.tau_ref / taup) ** (1.0 / 3.0)
    assert np.all(T / ideal - 1.0 > 1.5e-3), T / ideal - 1.0
