"""The bag QGP with quarks at finite mu, and the Gibbs boundary against a hadron phase (the QGP side of 01/02)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spherio_cli.eos.bag import critical_temperature as closed_form_tc
from spherio_cli.eos.massless import stefan_boltzmann
from spherio_cli.eos.qgp import BagQGP, critical_temperature
from spherio_cli.hadrons import hrg
from spherio_cli.units import HBARC3

T = np.linspace(0.1, 0.6, 26)[:, None]
MU = np.array([0.0, 0.1, 0.3, 0.6, 1.0])[None, :]


@pytest.mark.parametrize(("nf", "g"), [(2, 37.0), (3, 47.5)])
def test_at_zero_mu_it_is_the_bag_of_physics_3_3(nf, g):
    q = BagQGP(0.220, nf)(T[:, 0])
    np.testing.assert_allclose(q.P, g * math.pi**2 / 90 * T[:, 0] ** 4 / HBARC3 - 0.220**4 / HBARC3, rtol=1e-13)
    assert np.all(q.nB == 0) and np.all(q.nS == 0)


@pytest.mark.parametrize("nf", [2, 3])
def test_thermodynamic_consistency(nf):
    # Central differences, step h: truncation ~ h^2 P'''/P ~ 1e-12 for h = 1e-6 GeV; round-off ~ 1e-16 P/(h P')
    # ~ 1e-10. So 1e-8 relative bounds both.
    qgp = BagQGP(0.220, nf)
    mus = 0.05
    h = 1e-6
    q = qgp(T, MU, mus)
    dpdt = (qgp(T + h, MU, mus).P - qgp(T - h, MU, mus).P) / (2 * h)
    dpdmub = (qgp(T, MU + h, mus).P - qgp(T, MU - h, mus).P) / (2 * h)
    dpdmus = (qgp(T, MU, mus + h).P - qgp(T, MU, mus - h).P) / (2 * h)
    np.testing.assert_allclose(dpdt, q.s, rtol=1e-8)
    np.testing.assert_allclose(dpdmub, q.nB, rtol=1e-8, atol=1e-8 * q.s.max())
    np.testing.assert_allclose(dpdmus, q.nS, rtol=1e-8, atol=1e-8 * q.s.max())
    np.testing.assert_allclose(q.e + q.P, T * q.s + MU * q.nB + mus * q.nS, rtol=1e-14)


def test_strangeness_neutrality_of_the_qgp():
    qgp = BagQGP(0.220, 3)
    mub = MU[0]
    q = qgp(0.2, mub, qgp.neutral_mu_s(mub))
    assert np.all(q.nS == 0.0)


@pytest.mark.parametrize(("nf", "tc_mev"), [(2, 158.3), (3, 148.0)])
def test_gibbs_against_massless_pions_reproduces_the_closed_form(nf, tc_mev):
    qgp = BagQGP(0.220, nf)
    a_pi = stefan_boltzmann(3.0)
    tc = critical_temperature(lambda t, mb, ms: qgp(t, mb, ms).P, lambda t, mb, ms: a_pi * t**4)
    assert tc == pytest.approx(closed_form_tc(0.220, nf), rel=1e-13)
    assert tc * 1e3 == pytest.approx(tc_mev, abs=0.05)  # PHYSICS.md 3.3 quotes T_c to 0.1 MeV


def test_gibbs_against_the_hadron_gas_falls_with_mu_b():
    qgp = BagQGP(0.220, 3)
    tcs = [critical_temperature(lambda t, mb, ms: qgp(t, mb, ms).P, lambda t, mb, ms: hrg(t, mb, ms).P, mub)
           for mub in (0.0, 0.1, 0.2, 0.3)]
    print("T_c [MeV] of the bag (B^1/4 = 220 MeV, N_f = 3) against the ideal HRG at mu_B = 0, 0.1, 0.2, 0.3 GeV: "
          + ", ".join(f"{1e3 * t:.2f}" for t in tcs))
    assert 0.12 < tcs[0] < 0.16
    assert np.all(np.diff(tcs) < 0)  # a baryon density favours the QGP, whose quarks are lighter than baryons
    # and at T_c the pressures are equal while the QGP has the larger entropy (the latent heat T_c (s_Q - s_H))
    q, h = qgp(tcs[0]), hrg(tcs[0])
    assert float(q.P) == pytest.approx(float(h.P), rel=1e-10) and q.s > 2 * h.s


def test_no_transition_is_an_error():
    qgp = BagQGP(0.220, 3)
    with pytest.raises(ValueError, match="no phase transition"):
        critical_temperature(lambda t, mb, ms: qgp(t, mb, ms).P, lambda t, mb, ms: 0.0 * t, t_lo=0.3, t_hi=0.4)
