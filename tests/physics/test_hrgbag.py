"""ieos 01 and 02 (spherio_cli/eos/hrgbag.py): MIT bag QGP + excluded-volume HRG at finite mu_B; 01 with mu_S = 0,
02 with strangeness neutrality in each phase."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.eos import HADRONIC, MIXED, QGP
from spherio_cli.eos.hrgbag import HRGBagEOS, HRGBagNeutralEOS, _hadron
from spherio_cli.eos.lookup import QGP_FRACTION
from spherio_cli.eos.qgp import critical_temperature
from spherio_cli.eos.table import grid_position

pytestmark = pytest.mark.slow  # 138 s on the 2-core CI machine: outside make test-fast


@pytest.fixture(scope="module", params=[HRGBagEOS, HRGBagNeutralEOS], ids=["ieos01", "ieos02"])
def eos(request):
    """ieos 01 and 02 (the EOS contract of tests/helpers/eos_contract.py runs on the same two objects, built from
    an option file, in test_eos_contract.py)."""
    return request.param()


def hadron(eos, T, mu):
    """The exact hadron phase of the EOS at (T, mu_B): mu_S = 0 (01) or the neutral one (02)."""
    return _hadron(eos.neutral, eos.v, np.asarray(T, dtype=float), np.asarray(mu, dtype=float))[0]


def quarks(eos, T, mu):
    return eos.qgp(T, mu, np.asarray(mu) / 3 if eos.neutral else 0.0)


def tc_exact(eos, mu):
    return critical_temperature(lambda t, m, s: quarks(eos, t, m).P, lambda t, m, s: hadron(eos, t, m).P, mu)


def test_critical_temperature_and_boundary(eos):
    assert eos.Tc == pytest.approx(tc_exact(eos, 0.0), rel=1e-12)
    assert float(eos.parts.Tc_spl(0.3)) == pytest.approx(tc_exact(eos, 0.3), rel=1e-9)
    b = eos.parts.boundary
    # T_c falls with mu_B (02: up to mu_B = 0.77 GeV, then the neutral hadron gas, whose mu_S nears the kaon mass,
    # outgrows a QGP whose s quarks carry no mu: T_c rises again)
    falls = b["mu"] <= (0.7 if eos.neutral else b["mu"][-1])
    assert np.all(np.diff(b["T"][falls]) < 0)
    assert b["P"] == pytest.approx(quarks(eos, b["T"], b["mu"]).P, rel=1e-10)


def test_strangeness_neutrality_of_02_in_each_phase():
    eos = HRGBagNeutralEOS()
    T = np.array([0.08, 0.12, 0.14, 0.16, 0.25])
    for mu in (0.1, 0.4):
        st = eos.at_T(T, mu)
        assert set(st.phase) == {HADRONIC, QGP}
        assert np.all(np.abs(st.nS) <= 1e-10 * np.abs(st.nB))
        assert np.all(st.muS > 0)  # strange hadrons and quarks need mu_S > 0 to cancel at mu_B > 0


def test_the_table_is_cached_on_disk(tmp_path, monkeypatch):
    monkeypatch.setenv("SPHERIO_CACHE", str(tmp_path))
    first = HRGBagEOS()
    assert not first.cached and len(list(tmp_path.glob("hrgbag-01-*.npz"))) == 1
    again = HRGBagEOS()
    assert again.cached and "read from the cache" in again.checks()[-1]
    assert np.array_equal(again.kernel().table, first.kernel().table)
    assert np.array_equal(again.kernel().par, first.kernel().par) and again.summary == first.summary
    assert HRGBagEOS(rhadron=0.31).cached is False  # another parameter, another table


def test_at_T_picks_the_stable_phase(eos):
    for mu in (0.0, 0.3, 0.6):
        tc = tc_exact(eos, mu)
        st = eos.at_T(np.array([0.5 * tc, 0.99 * tc, 1.01 * tc, 2 * tc]), mu)
        assert list(st.phase) == [HADRONIC, HADRONIC, QGP, QGP]


def cell_is_pure(eos, s, nb):
    k = eos.kernel()
    fx, fz = grid_position(k, s, nb)
    i, j = np.floor(fx).astype(int), np.floor(fz).astype(int)
    lam = k.table[QGP_FRACTION]
    corners = np.stack([lam[j, i], lam[j, i + 1], lam[j + 1, i], lam[j + 1, i + 1]])
    return np.all(corners == corners[0], axis=0)


def test_entropy_representation_matches_at_T_in_both_phases(eos):
    rng = np.random.default_rng(1)
    T, mu = rng.uniform(0.04, 0.4, 400), rng.uniform(0.0, 0.45, 400)
    ex = eos.at_T(T, mu)
    keep = (ex.nB / ex.s < 0.95 * eos.parts.r_max) & (ex.s > eos.parts.s_lo) & cell_is_pure(eos, ex.s, ex.nB)
    assert keep.sum() > 250
    back = eos.at_s(ex.s[keep], ex.nB[keep])
    assert np.all(back.phase == ex.phase[keep])
    for f in ("T", "e", "P"):
        assert np.max(np.abs(getattr(back, f) / getattr(ex, f)[keep] - 1)) < eos.lookup_rtol, f
    assert np.max(np.abs(back.muB - ex.muB[keep])) < 2e-3  # mu_B: cubic Hermite in z, linear in ln s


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
    r = np.array([0.1, 0.3, 0.6, 0.9]) * p.r_max
    b = p.b_spl
    mu_lo = np.interp(r, p.boundary["nH"] / p.boundary["sH"], p.boundary["mu"])
    mu_hi = np.interp(r, p.boundary["nQ"] / p.boundary["sQ"], p.boundary["mu"])
    s = 0.5 * (b["sH"](mu_lo) + b["sQ"](mu_hi))
    st = p.at_s(s, r * s)
    assert np.all(st.phase == MIXED) and np.all(st.muB > 0)
    h, q = hadron(eos, st.T, st.muB), quarks(eos, st.T, st.muB)
    assert h.P == pytest.approx(q.P, rel=1e-8) and st.P == pytest.approx(q.P, rel=1e-8)
    lam = (s - h.s) / (q.s - h.s)
    assert lam * q.nB + (1 - lam) * h.nB == pytest.approx(r * s, rel=1e-7)
    assert np.all((st.cs2 > 0) & (st.cs2 < 1 / 3))
    # c_s^2 = dP/de at fixed n_B/s, by a finite difference of the exact construction
    hi, lo = p.at_s(s * (1 + 1e-6), r * s * (1 + 1e-6)), p.at_s(s * (1 - 1e-6), r * s * (1 - 1e-6))
    assert (hi.P - lo.P) / (hi.e - lo.e) == pytest.approx(st.cs2, rel=1e-4, abs=1e-8)
