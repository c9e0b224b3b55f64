"""ieos 01 (spherio_cli/eos/hrgbag.py): MIT bag QGP + excluded-volume HRG at finite mu_B, mu_S = 0."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.eos import HADRONIC, MIXED, QGP
from spherio_cli.eos.hrgbag import HRGBagEOS
from spherio_cli.eos.lookup import QGP_FRACTION
from spherio_cli.eos.qgp import critical_temperature
from spherio_cli.hadrons.excluded import ev_hrg

from . import test_eos_contract as contract


@pytest.fixture(scope="module")
def eos():
    e = HRGBagEOS()
    e.ieos = 1
    return e


def tc_exact(eos, mu):
    return critical_temperature(lambda t, m, s: eos.qgp(t, m, s).P, lambda t, m, s: ev_hrg(t, m, s, v=eos.v).P, mu)


def test_critical_temperature_and_boundary(eos):
    assert eos.Tc == pytest.approx(tc_exact(eos, 0.0), rel=1e-12)
    assert float(eos.parts.Tc_spl(0.3)) == pytest.approx(tc_exact(eos, 0.3), rel=1e-9)
    b = eos.parts.boundary
    assert np.all(np.diff(b["T"]) < 0)  # T_c falls with mu_B
    assert b["P"] == pytest.approx(eos.qgp(b["T"], b["mu"]).P, rel=1e-10)


def test_at_T_picks_the_stable_phase(eos):
    for mu in (0.0, 0.3, 0.6):
        tc = tc_exact(eos, mu)
        st = eos.at_T(np.array([0.5 * tc, 0.99 * tc, 1.01 * tc, 2 * tc]), mu)
        assert list(st.phase) == [HADRONIC, HADRONIC, QGP, QGP]


def cell_is_pure(eos, s, nb):
    k = eos.kernel()
    x0, dx, dr = k.par[0], k.par[1], k.par[3]
    i, j = np.floor((np.log(s) - x0) / dx).astype(int), np.floor(nb / s / dr).astype(int)
    lam = k.table[QGP_FRACTION]
    corners = np.stack([lam[j, i], lam[j, i + 1], lam[j + 1, i], lam[j + 1, i + 1]])
    return np.all(corners == corners[0], axis=0)


def test_entropy_representation_matches_at_T_in_both_phases(eos):
    rng = np.random.default_rng(1)
    T, mu = rng.uniform(0.04, 0.4, 400), rng.uniform(0.0, 0.45, 400)
    ex = eos.at_T(T, mu)
    keep = (ex.nB / ex.s < 0.095) & (ex.s > eos.parts.s_lo) & cell_is_pure(eos, ex.s, ex.nB)
    assert keep.sum() > 250
    back = eos.at_s(ex.s[keep], ex.nB[keep])
    assert np.all(back.phase == ex.phase[keep])
    for f in ("T", "e", "P"):
        assert np.max(np.abs(getattr(back, f) / getattr(ex, f)[keep] - 1)) < eos.lookup_rtol, f
    assert np.median(np.abs(back.muB - ex.muB[keep])) < 1e-3  # mu_B is interpolated linearly


def test_zero_baryon_row_through_the_mixed_phase(eos):
    b = eos.parts.boundary
    s = np.linspace(b["sH"][0], b["sQ"][0], 41)[1:-1]
    st = eos.at_s(s)
    assert np.all(st.phase == MIXED)
    assert np.all(st.T == st.T[0]) and st.T[0] == pytest.approx(eos.Tc, rel=1e-12)
    assert st.P == pytest.approx(b["P"][0], rel=1e-6)
    assert np.all(st.cs2 == 0.0)
    assert np.abs(np.diff(st.e, 2)).max() < 1e-7 * st.e.max()  # e linear in s (the table: Hermite in ln s)
    exact = eos.exact_at_s(s)
    assert np.abs(np.diff(exact.e, 2)).max() < 1e-12 * st.e.max() and np.all(exact.cs2 == 0.0)


def test_mixed_phase_at_finite_baryon_density_is_a_gibbs_construction(eos):
    p = eos.parts
    r = np.array([0.01, 0.03, 0.06, 0.09])
    b = p.b_spl
    mu_lo = np.interp(r, p.boundary["nH"] / p.boundary["sH"], p.boundary["mu"])
    mu_hi = np.interp(r, p.boundary["nQ"] / p.boundary["sQ"], p.boundary["mu"])
    s = 0.5 * (b["sH"](mu_lo) + b["sQ"](mu_hi))
    st = p.at_s(s, r * s)
    assert np.all(st.phase == MIXED) and np.all(st.muB > 0)
    h, q = ev_hrg(st.T, st.muB, v=eos.v), eos.qgp(st.T, st.muB)
    assert h.P == pytest.approx(q.P, rel=1e-8) and st.P == pytest.approx(q.P, rel=1e-8)
    lam = (s - h.s) / (q.s - h.s)
    assert lam * q.nB + (1 - lam) * h.nB == pytest.approx(r * s, rel=1e-7)
    assert np.all((st.cs2 > 0) & (st.cs2 < 1 / 3))
    # c_s^2 = dP/de at fixed n_B/s, by a finite difference of the exact construction
    hi, lo = p.at_s(s * (1 + 1e-6), r * s * (1 + 1e-6)), p.at_s(s * (1 - 1e-6), r * s * (1 - 1e-6))
    assert (hi.P - lo.P) / (hi.e - lo.e) == pytest.approx(st.cs2, rel=1e-4, abs=1e-8)


# test_baryon_density_is_dP_dmuB: at T = 0.04 GeV, mu_B = 0.2 GeV, n_B h/P ~ 1e-11, below the round-off of the
# central difference of ev_hrg's P (converged to TOL_P); the contract's floor pressure_rtol |P|/h allows for it
@pytest.mark.parametrize("name", ["test_euler_relation", "test_entropy_is_dP_dT", "test_baryon_density_is_dP_dmuB",
                                  "test_sound_speed_is_bounded_and_is_dP_de",
                                  "test_entropy_representation_round_trips",
                                  "test_grand_canonical_and_entropy_representations_agree",
                                  "test_outside_the_domain_is_flagged_never_nan", "test_checks_for_ztr_name_the_eos",
                                  "test_mixed_phase_has_zero_sound_speed"])
def test_the_contract(eos, name):
    getattr(contract, name)(eos)
