"""Closed-form EOS against their analytic answers (PHYSICS.md 3.2, 3.3)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spherio_cli.eos import HADRONIC, MIXED, QGP, build
from spherio_cli.eos.bag import BagPionEOS, critical_temperature
from spherio_cli.eos.massless import MasslessPionGas
from spherio_cli.options import loads
from spherio_cli.units import HBARC

T = np.linspace(0.01, 1.0, 50)


def test_massless_pions_are_stefan_boltzmann():
    st = MasslessPionGas().at_T(T)
    np.testing.assert_allclose(st.P, math.pi**2 * T**4 / 30 / HBARC**3, rtol=1e-14)
    np.testing.assert_allclose(st.e, 3 * st.P, rtol=1e-14)
    np.testing.assert_allclose(st.s, 2 * math.pi**2 * T**3 / 15 / HBARC**3, rtol=1e-14)
    assert np.all(st.cs2 == 1 / 3) and np.all(st.phase == HADRONIC)


@pytest.mark.parametrize(("bag14", "nf", "tc_mev"), [
    (0.200, 2, 143.9), (0.220, 2, 158.3), (0.235, 2, 169.1), (0.250, 2, 179.9), (0.220, 3, 148.0),
    (0.2223, 2, 160.0), (0.2378, 3, 160.0)])
def test_critical_temperature_matches_the_closed_form_table(bag14, nf, tc_mev):
    # PHYSICS.md 3.3 rounds T_c to 0.1 MeV (and B^(1/4) to 0.1 MeV in the last two rows): 0.05 MeV plus the
    # change of T_c under a 0.05 MeV change of B^(1/4) (dT_c/dB^(1/4) = T_c/B^(1/4) ~ 0.72) bounds the error.
    assert critical_temperature(bag14, nf) * 1e3 == pytest.approx(tc_mev, abs=0.05 + 0.72 * 0.05)
    eos = BagPionEOS(bag14, nf)
    below, above = eos.at_T(eos.Tc * (1 - 1e-12)), eos.at_T(eos.Tc)
    assert float(above.P) == pytest.approx(float(below.P), rel=1e-9)  # Gibbs: equal pressures at T_c


def test_bag_phases_in_the_entropy_representation():
    eos = BagPionEOS()
    tc = eos.Tc
    sH, sQ = 4 * eos.aH * tc**3, 4 * eos.aQ * tc**3
    eps = 1e-12  # the pairs straddle a boundary: e and P differ by ~ s T eps ~ 50 P eps
    s = np.array([0.5 * sH, sH * (1 - eps), sH * (1 + eps), 0.5 * (sH + sQ), sQ * (1 - eps), sQ * (1 + eps),
                  2 * sQ])
    st = eos.at_s(s)
    assert list(st.phase) == [HADRONIC, HADRONIC, MIXED, MIXED, MIXED, QGP, QGP]
    assert np.all(st.T[2:5] == tc) and np.all(st.cs2[2:5] == 0.0) and np.all(st.P[2:5] == eos.aH * tc**4)
    # e and P are continuous through both phase boundaries
    np.testing.assert_allclose(st.e[1], st.e[2], rtol=1e-9)
    np.testing.assert_allclose(st.e[4], st.e[5], rtol=1e-9)
    np.testing.assert_allclose(st.P[1], st.P[2], rtol=1e-9)
    np.testing.assert_allclose(st.P[4], st.P[5], rtol=1e-9)
    # the QGP-volume fraction lambda = (s - sH)/(sQ - sH) is 1/2 half-way, where e = T_c s - P_c
    assert st.e[3] == pytest.approx(tc * s[3] - eos.aH * tc**4, rel=1e-14)


def test_w_minus_s_dw_ds_is_minus_cs2_w_in_every_phase():
    # PHYSICS.md 3.3: A = w - s dw/ds = -c_s^2 w with w = e + P.
    eos = BagPionEOS()
    s = np.geomspace(0.1, 100.0, 301)
    h = 1e-6 * s
    st, hi, lo = eos.at_s(s), eos.at_s(s + h), eos.at_s(s - h)
    ok = (hi.phase == lo.phase)
    dw = ((hi.e + hi.P) - (lo.e + lo.P)) / (2 * h)
    w = st.e + st.P
    np.testing.assert_allclose((w - s * dw)[ok], (-st.cs2 * w)[ok], rtol=1e-6, atol=1e-9 * w.max())


def test_build_takes_ieos_and_the_bag_constant_from_the_options():
    eos = build(loads("set ieos 03 set bagconst 0.235", "b.optns"))
    assert isinstance(eos, BagPionEOS) and eos.Tc * 1e3 == pytest.approx(169.1, abs=0.05)
    assert isinstance(build(loads("set ieos 00", "b.optns")), BagPionEOS)
    assert isinstance(build(loads("set ieos 04", "b.optns")), MasslessPionGas)
    assert "T_c = 158.3" in " ".join(BagPionEOS().checks())
