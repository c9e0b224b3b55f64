"""ieos 07/08: HotQCD 2014 joined to the hadron resonance gas (spherio_cli.eos.lattice_eos), beyond the contract.

Reference values are PHYSICS.md 3.4 (4 decimals); the hadron gas is spherio's own ``hrg`` at mu = 0.
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.eos import (
    HADRONIC,
    MIXED,
    OUT_OF_RANGE,
    QGP,
    build,
    lattice,
    lattice_chi,
    lattice_eos,
    lattice_hrg,
    lattice_taylor,
)
from spherio_cli.hadrons.thermal import hrg
from spherio_cli.options import loads
from spherio_cli.units import HBARC3

pytestmark = pytest.mark.physics

T1, T2, T_PC = lattice_hrg.T1, lattice_hrg.T2, lattice_hrg.T_PC

# PHYSICS.md 3.4: T [GeV], p/T^4, (e - 3p)/T^4, e/T^4, s/T^3 (the rows above the window, T_2 = 0.250 GeV)
REFERENCE = [
    (0.300, 3.0819, 2.9528, 12.1985, 15.2804),
]


@pytest.fixture(scope="module")
def eos():
    """ieos 07; ieos 08 is the same EOS object underneath (test_build_from_an_option_file_and_the_cache)."""
    return build(loads("set ieos 07", "x.optns"))


def ratios(st):
    """p/T^4, (e - 3p)/T^4, e/T^4, s/T^3 of a state."""
    T4 = st.T**4 / HBARC3
    return np.array([st.P / T4, (st.e - 3 * st.P) / T4, st.e / T4, st.s * st.T / T4])


def hrg_ratios(T):
    r = hrg(T)
    T4 = np.asarray(T) ** 4 / HBARC3
    return np.array([r.P / T4, (r.e - 3 * r.P) / T4, r.e / T4, r.s * np.asarray(T) / T4])


def test_build_from_an_option_file_and_the_cache():
    eos7 = build(loads("set ieos 07", "x.optns"))
    eos8 = build(loads("set ieos 08", "x.optns"))
    assert (eos7.ieos, eos8.ieos) == (7, 8) and eos7.title != eos8.title and "strangeness" in eos8.title
    assert eos7.exact is build(loads("set ieos 07", "x.optns")).exact  # built once (lru_cache)
    assert eos7.exact is not eos8.exact and eos7.exact.base is eos8.exact.base  # 08 differs at mu_B != 0 only
    assert eos7.has_baryon and eos8.has_baryon and not hasattr(eos7, "Tc")  # no first-order T_c, no mixed phase
    for eos in (eos7, eos8):
        text = "\n".join(eos.checks())
        for needle in ("T_1 = 0.155", "T_2 = 0.25", "both exactly", "C = -0.09", "T_pc = 154 MeV", "table: 701 x 41",
                       "Noronha-Hostler", "|mu_B|/T <= 2", "n_B/s up to 0.02"):
            assert needle in text, needle
    assert "chi11BS^2/chi2S" in "\n".join(eos8.checks()) and "(mu_S = 0)" in "\n".join(eos7.checks())


@pytest.mark.parametrize("row", REFERENCE, ids=[f"T={r[0]}" for r in REFERENCE])
def test_reference_values_above_the_window(eos, row):
    """With the pressure carried through the window, the EOS is the HotQCD fit itself for T >= T_2: the 4-decimal
    values of PHYSICS.md are
    within 0.5e-4 (+ 1e-12 for the decimal-to-binary conversion), tighter than the 1e-4 asked for, and the fit's
    own functions are matched to round-off."""
    T, *ref = row
    got = ratios(eos.at_T(np.array([T])))[:, 0]
    np.testing.assert_allclose(got, ref, rtol=0, atol=0.5e-4 + 1e-12)
    fit = [lattice.p_T4(T), lattice.e3p_T4(T), lattice.e_T4(T), lattice.s_T3(T)]
    np.testing.assert_allclose(got, fit, rtol=1e-13)


def test_lattice_at_high_T(eos):
    T = np.geomspace(T2 * (1 + 1e-12), lattice_hrg.T_HI, 50)
    np.testing.assert_allclose(ratios(eos.at_T(T))[0], lattice.p_T4(T), rtol=1e-14)
    np.testing.assert_allclose(eos.at_T(T).cs2, lattice.cs2(T), rtol=1e-13)


def test_hadron_gas_below_the_window(eos):
    """Below T_1 the EOS is the HRG itself: p/T^4, (e - 3p)/T^4, e/T^4, s/T^3 to round-off of the O(1) ratios (the
    freeze-out temperatures of the manual, 0.135-0.145 GeV, are all below T_1 = 0.155 GeV)."""
    T = np.geomspace(0.016, T1 * (1 - 1e-12), 80)
    np.testing.assert_allclose(ratios(eos.at_T(T)), hrg_ratios(T), rtol=1e-12, atol=1e-13)


def test_the_window_carries_the_pressure_from_the_hrg_to_the_lattice():
    """C, what Duke's anchoring (at the HRG, no pressure term) would leave in p/T^4 above T_2, computed again from
    T_0 = 0.10 GeV through the HRG quadrature of the trace anomaly (16-point Gauss-Legendre panels: ~1e-14),
    agrees with the EOS's; |C| ~ 0.1 is why the window's trace anomaly carries the pressure instead. The result:
    the pressure is continuous and exact at both ends, and c_s^2 stays physical (between the softest point and
    1/3) through the window."""
    exact = lattice_eos.built().exact
    assert exact.C == pytest.approx(-0.0973, abs=5e-4) and abs(exact.C) > 1e-2
    duke = lattice.JoinedEOS(lattice_hrg.hrg_e3p_T4, 0.10, float(lattice_hrg.hrg_p_T4(0.10)), T1=T1, T2=T2,
                             T_min=0.10, T_max=0.3)
    assert duke.p_T4(0.3) - lattice.p_T4(0.3) == pytest.approx(exact.C, abs=1e-11)
    for t, want in ((T1 * (1 - 1e-12), float(lattice_hrg.hrg_p_T4(T1))), (T2 * (1 + 1e-12), float(lattice.p_T4(T2)))):
        assert float(ratios(exact.at_T(np.array([t])))[0, 0]) == pytest.approx(want, rel=1e-10)
    cs2 = exact.at_T(np.linspace(T1, T2, 400)).cs2
    assert 0.14 < cs2.min() and cs2.max() < 0.29


def jump(f, T, h):
    """A jump of f at T: f(T+h) - f(T-h) - [f(T+2h) - f(T-2h)]/2 removes the smooth part up to h^3 f'''/3 and
    leaves half of a jump; returns twice that."""
    v = f(T + np.array([-2 * h, -h, h, 2 * h]))
    return 2 * ((v[2] - v[1]) - (v[3] - v[0]) / 2)


@pytest.mark.parametrize("Tj", [T1, T2], ids=["T1", "T2"])
def test_continuity_through_the_join(eos, Tj):
    """c_s^2 is continuous at T_1 and T_2. Bound: the HRG side takes T di/dT by a central difference (~1e-9
    relative, measured) and the window polynomial matches the derivatives of lattice.derivatives (~1e-10), so a
    1e-7 jump bound has margin; h = 1e-4 T leaves a smooth remainder h^3 f'''/3 ~ 1e-11. The estimator does see
    the 2e-3 jump of the joined c_s^2 below T_1 against the lattice one above. p, e, s (which vary like T^8 here,
    so the smooth remainder is ~100 (h/T)^3 f) are continuous to round-off, with h = 1e-6 T."""
    h = 1e-4 * Tj
    assert abs(jump(lambda t: eos.at_T(t).cs2, Tj, h)) < 1e-7
    for f in ("P", "e", "s"):
        assert abs(jump(lambda t, f=f: getattr(eos.at_T(t), f), Tj, 1e-2 * h)) < 1e-12 * getattr(eos.at_T(Tj), f)
    if Tj == T1:
        broken = jump(lambda t: np.where(t < T1, eos.at_T(t).cs2, lattice.cs2(t)), T1, h)
        assert broken == pytest.approx(lattice.cs2(T1) - eos.at_T(T1).cs2, rel=1e-3) and abs(broken) > 1e-3


def test_sound_speed_is_dP_de_exactly(eos):
    """c_s^2 of at_T against (P(T+h) - P(T-h))/(e(T+h) - e(T-h)), h = 1e-5 T (truncation ~1e-10 relative where
    c_s^2 varies fastest, round-off ~1e-15/1e-5), on every piece of the join; and it lies in (0, 1/3)."""
    T = np.concatenate([np.geomspace(0.017, 1.05, 90), [T1 * 0.999, T1 * 1.001, T2 * 0.999, T2 * 1.001]])
    h = 1e-5 * T
    hi, lo, st = eos.at_T(T + h), eos.at_T(T - h), eos.at_T(T)
    np.testing.assert_allclose(st.cs2, (hi.P - lo.P) / (hi.e - lo.e), rtol=1e-7)
    assert np.all((st.cs2 > 0) & (st.cs2 < 1 / 3))


def test_entropy_representation_against_at_T(eos):
    """Exact at_s inverts s(T) to round-off; the hydro's lookups at_s and at_e match at_T to the measured
    lookup_rtol (which stays below 2e-4 with the table's 700 points)."""
    T = np.geomspace(0.0201, 0.999, 997)
    st = eos.at_T(T)
    ex = eos.exact_at_s(st.s)
    for f in ("T", "e", "P"):
        np.testing.assert_allclose(getattr(ex, f), getattr(st, f), rtol=1e-13)
    np.testing.assert_allclose(ex.cs2, st.cs2, rtol=1e-7)
    assert eos.lookup_rtol < 2e-4 and eos.cs2_atol < 3e-3
    for by in (eos.at_s(st.s), eos.at_e(st.e)):
        for f in ("T", "e", "P", "s"):
            assert np.max(np.abs(getattr(by, f) / getattr(st, f) - 1)) < eos.lookup_rtol, f
        assert np.max(np.abs(by.cs2 - st.cs2)) < eos.cs2_atol


def test_phases_are_labels_of_the_crossover(eos):
    T = np.concatenate([np.geomspace(0.016, 1.09, 400), T_PC * (1 + np.array([-1e-9, 0.0, 1e-9]))])
    st = eos.at_T(T)
    assert np.array_equal(st.phase, np.where(T >= T_PC, QGP, HADRONIC))
    s_pc = eos.exact.s_pc
    s = np.concatenate([np.geomspace(1e-3, 2000.0, 2001), s_pc * (1 + np.array([-1e-12, 0.0, 1e-12]))])
    for by in (eos.at_s(s), eos.exact_at_s(s)):
        assert not np.any(by.phase == MIXED)
        assert np.array_equal(by.phase, np.where(s >= s_pc, QGP, HADRONIC))
    far = np.abs(s / s_pc - 1) > 1e-10  # at_e's bisection lands within round-off of s, on either side of s_pc
    assert np.array_equal(eos.at_e(eos.at_s(s).e).phase[far], np.where(s >= s_pc, QGP, HADRONIC)[far])


def test_outside_the_range(eos):
    st = eos.at_T(np.array([0.01, 2.0, np.nan, -1.0, 0.1]))
    assert list(st.phase) == [OUT_OF_RANGE] * 4 + [HADRONIC]
    assert all(np.all(np.isfinite(getattr(st, f))) and np.all(getattr(st, f)[:4] == 0) for f in ("T", "e", "P", "s"))
    lo, hi = (float(eos.at_T(t).s) for t in lattice_hrg.TABLE_T)
    for by in (eos.at_s(np.array([0.5 * lo, 2 * hi])), eos.exact_at_s(np.array([0.01 * lo, 2 * eos.exact.s_hi]))):
        assert np.all(by.phase == OUT_OF_RANGE) and np.all(np.isfinite(by.T))
    # mu_B beyond X_MAX T: the expansion's state, flagged; mu_S is ignored (07: 0)
    st = eos.at_T(np.array([0.1, 0.3]), muB=np.array([0.3, 0.3]), muS=0.1)
    assert list(st.phase) == [OUT_OF_RANGE, QGP] and np.all(st.muB == 0.3) and np.all(st.muS == 0)


def test_record_at_150_MeV(eos):
    st = eos.at_T(np.array([0.150]))
    p, _, e, _ = ratios(st)[:, 0]
    print(f"ieos 07/08 at T = 150 MeV: P/T^4 = {p:.4f}, e/T^4 = {e:.4f}, c_s^2 = {st.cs2[0]:.4f}")
    assert p == pytest.approx(hrg_ratios(np.array([0.150]))[0, 0], abs=1e-13)


# ------------------------------------------------------------------------------------------------------------------
# Small mu_B: the second-order expansion (module docstring of lattice_eos, "Small mu_B")

X_MAX = lattice_taylor.X_MAX
CHI = lattice_chi.susceptibilities()

# cratti/EoS_BQS Coefficients_Check/All_Chis.dat (the authors' own output of the Noronha-Hostler, Parotto, Ratti,
# Stafford parametrisation, 6 decimals): T [MeV], chi2B, chi2S, chi11BS (their CHI200, CHI002, CHI101)
PAROTTO_TABLE = [
    (155, 0.107605, 0.260637, -0.058768),
    (200, 0.240720, 0.638287, -0.212670),
    (250, 0.280693, 0.809045, -0.283200),
    (300, 0.296680, 0.863112, -0.300943),
    (400, 0.309593, 0.897821, -0.300069),
    (800, 0.313325, 0.953489, -0.316615),
]


@pytest.fixture(scope="module", params=["07", "08"])
def eos_mu(request):
    return build(loads(f"set ieos {request.param}", "x.optns"))


def test_hrg_susceptibilities_are_derivatives_of_hrg():
    """Below T_1 chi2B, chi2S, chi11BS (interpolated, as the EOS uses them) against central differences of hrg's
    n_B and n_S in mu_B and mu_S, step h = 1e-4 T (truncation (h/T)^2 chi_4/(6 chi_2) ~ 1.7e-9), chi11BS both ways;
    the interpolant against the Bessel sums (1e-12; D chi, D^2 chi 1e-9) between its nodes."""
    T = np.array([0.0151, 0.02, 0.0333, 0.05, 0.0777, 0.1, 0.1217, 0.14, 0.1549])
    chi = CHI(T)
    h = 1e-4 * T
    up, dn = hrg(T, h, 0.0), hrg(T, -h, 0.0)
    fd = lambda a, b: (a - b) / (2 * h) * HBARC3 / T**2  # noqa: E731
    chi2B, chi11_a = fd(up.nB, dn.nB), fd(up.nS, dn.nS)
    up, dn = hrg(T, 0.0, h), hrg(T, 0.0, -h)
    chi2S, chi11_b = fd(up.nS, dn.nS), fd(up.nB, dn.nB)
    for got, want in ((chi[0, 0], chi2B), (chi[1, 0], chi2S), (chi[2, 0], chi11_a), (chi[2, 0], chi11_b)):
        np.testing.assert_allclose(got, want, rtol=1e-8)
    np.testing.assert_allclose(chi[:, 0], lattice_chi.hrg_susceptibilities(T)[:, 0], rtol=1e-12)
    np.testing.assert_allclose(chi[:, 1:], lattice_chi.hrg_susceptibilities(T)[:, 1:], rtol=1e-9)


def test_lattice_susceptibilities_are_the_parametrisation():
    """Above T_2 the susceptibilities are the fit's (to the bit), which reproduces the authors' table to its 6
    decimals (chi2B, chi11BS; chi2S within 4e-5: the transcribed coefficients differ by up to 3.2e-5, at 200 MeV);
    the fit's analytic D chi, D^2 chi against lattice.derivatives; towards the massless quarks at high T."""
    T = np.array([r[0] for r in PAROTTO_TABLE]) / 1e3
    fit = lattice_chi.lattice_susceptibilities(T)
    want = np.array([r[1:] for r in PAROTTO_TABLE]).T
    np.testing.assert_allclose(fit[[0, 2], 0], want[[0, 2]], rtol=0, atol=5e-7 + 1e-12)
    np.testing.assert_allclose(fit[1, 0], want[1], rtol=0, atol=4e-5)
    above = np.geomspace(T2 * (1 + 1e-12), lattice_hrg.T_HI, 40)
    assert np.array_equal(CHI(above), lattice_chi.lattice_susceptibilities(above))
    for j in range(3):
        d = lattice.derivatives(lambda t, j=j: lattice_chi.lattice_susceptibilities(t)[j, 0], T, 2)
        np.testing.assert_allclose(fit[j, 1], T * d[1], rtol=1e-8)
        np.testing.assert_allclose(fit[j, 2], T * d[1] + T**2 * d[2], rtol=1e-7)
    hot = CHI(np.array([lattice_hrg.T_HI]))[:, 0, 0]
    np.testing.assert_allclose(hot, [1 / 3, 1.0, -1 / 3], rtol=0.07)


@pytest.mark.parametrize("Tj", [T1, T2], ids=["T1", "T2"])
def test_susceptibilities_join_smoothly(Tj):
    """chi, D chi and D^2 chi are continuous at T_1 and T_2 (matched exactly; the HRG's interpolant has T_1 as a
    node, with the exact values): from either side at T_j (1 -+ 1e-12), within 1e-9 (the join's orders 3 and 4 come
    from lattice.derivatives, ~1e-10). And D chi, D^2 chi are the T-derivatives of chi on every piece (h = 1e-5 T)."""
    side = CHI(Tj * (1 + np.array([-1e-12, 1e-12])))
    np.testing.assert_allclose(side[:, :, 0], side[:, :, 1], rtol=1e-9, atol=1e-12)
    T = np.concatenate([np.geomspace(0.016, T1 * 0.999, 12), np.linspace(T1 * 1.001, T2 * 0.999, 12),
                        np.geomspace(T2 * 1.001, 1.05, 12)])
    h = 1e-5
    hi, lo = CHI(T * (1 + h)), CHI(T * (1 - h))
    D = (hi[:, :2] - lo[:, :2]) / np.log((1 + h) / (1 - h))  # D chi and D^2 chi by central differences in ln T
    np.testing.assert_allclose(D, CHI(T)[:, 1:], rtol=1e-6, atol=1e-9 * np.abs(CHI(T)[:, :1]).max())


def test_taylor_expansion(eos_mu):
    """The state at (T, mu_B) is the second-order expansion exactly: n_B = T^2 (chi2B mu_B + chi11BS mu_S),
    P - P(T, 0) = T^4 (chi2B x^2/2 + chi11BS x y + chi2S y^2/2), n_S = T^2 (chi11BS mu_B + chi2S mu_S); 07 has mu_S = 0,
    08 mu_S = -chi11BS/chi2S mu_B, along which n_S = 0 to 1e-12 (of chi11BS T^2 mu_B)."""
    T = np.repeat(np.geomspace(0.016, 1.05, 60), 4)
    x = np.tile([-1.9, 0.3, 1.0, 2.0], 60)
    st, st0 = eos_mu.at_T(T, x * T), eos_mu.at_T(T)
    c2B, c2S, c11 = CHI(T)[:, 0]
    y = st.muS / T
    if eos_mu.ieos == 7:
        assert np.all(st.muS == 0)
    else:
        np.testing.assert_allclose(y, -c11 / c2S * x, rtol=1e-14)
        assert np.all(np.abs(st.nS) <= 1e-12 * np.abs(c11 * x * T**3 / HBARC3))
    np.testing.assert_allclose(st.nB * HBARC3, T**2 * (c2B * st.muB + c11 * st.muS), rtol=1e-12)
    np.testing.assert_allclose(st.nS * HBARC3, T**2 * (c11 * st.muB + c2S * st.muS), rtol=1e-12,
                               atol=1e-12 * np.abs(c11 * x * T**3).max())
    dP = T**4 * (c2B * x**2 / 2 + c11 * x * y + c2S * y**2 / 2) / HBARC3
    np.testing.assert_allclose(st.P - st0.P, dP, rtol=1e-9, atol=1e-15 * st0.P.max())
    assert np.all(st.phase == np.where(T >= T_PC, QGP, HADRONIC))  # |x| <= X_MAX: valid


def test_thermodynamics_at_finite_muB(eos_mu):
    """The EOS contract at finite mu_B: Euler to round-off, s = dP/dT and n_B = dP/dmu_B (central differences,
    h = 1e-5 T: truncation ~1e-10, round-off ~1e-11, plus the contract's floor for n_B << P/h), 0 <= c_s^2 <= 1, and
    c_s^2 = dP/de along the isentrope (fixed s/n_B: exact at_s at (s, n_B)(1 -+ 1e-5)); for 08 along n_S = 0."""
    T = np.repeat(np.geomspace(0.02, 1.05, 80), 3)
    x = np.tile([0.3, 1.0, 1.9], 80)
    mu = x * T
    st = eos_mu.at_T(T, mu)
    rel = lambda a, b: np.abs(a - b) / np.abs(b)  # noqa: E731
    assert rel(st.e + st.P, st.T * st.s + st.muB * st.nB + st.muS * st.nS).max() < 1e-13
    h = 1e-5 * T
    dPdT = (eos_mu.at_T(T + h, mu).P - eos_mu.at_T(T - h, mu).P) / (2 * h)
    assert rel(dPdT, st.s).max() < 1e-7
    dPdmu = (eos_mu.at_T(T, mu + h).P - eos_mu.at_T(T, mu - h).P) / (2 * h)
    assert np.all(np.abs(dPdmu - st.nB) <= 1e-7 * np.abs(st.nB) + 1e-15 * st.P / h)
    assert np.all((st.cs2 > 0) & (st.cs2 <= 1))
    k = 1e-5
    hi, lo = eos_mu.exact_at_s(st.s * (1 + k), st.nB * (1 + k)), eos_mu.exact_at_s(st.s * (1 - k), st.nB * (1 - k))
    np.testing.assert_allclose((hi.P - lo.P) / (hi.e - lo.e), st.cs2, rtol=1e-7)


def test_entropy_representation_at_finite_muB(eos_mu):
    """Exact at_s inverts at_T to round-off (T, mu_B 1e-12; its state is at_T's at its (T, mu_B) to 1e-12), also for
    n_B < 0 (P even, n_B odd in mu_B); the lookups round-trip (s, n_B) -> e -> (s, n_B) to 1e-10 (lookup.eos_s and
    eos_e, through at_s and at_e)."""
    T = np.repeat(np.geomspace(0.021, 0.99, 150), 3)
    x = np.tile([-1.2, 0.4, 1.95], 150)
    st = eos_mu.at_T(T, x * T)
    ex = eos_mu.exact_at_s(st.s, st.nB)
    for f in ("T", "muB", "muS", "e", "P"):
        np.testing.assert_allclose(getattr(ex, f), getattr(st, f), rtol=1e-12, err_msg=f)
    np.testing.assert_allclose(ex.cs2, st.cs2, rtol=1e-8)
    assert np.array_equal(ex.phase, st.phase) and np.array_equal(ex.s, st.s) and np.array_equal(ex.nB, st.nB)
    again = eos_mu.at_T(ex.T, ex.muB)
    np.testing.assert_allclose(again.s, st.s, rtol=1e-12)
    np.testing.assert_allclose(again.nB, st.nB, rtol=1e-12)
    fast, _ = eos_mu.exact._solve(st.s, st.nB, fast=True)  # what the table's accuracy is measured against
    for f in ("T", "muB", "e", "P"):
        np.testing.assert_allclose(fast[f], getattr(ex, f), rtol=1e-9, err_msg=f)
    np.testing.assert_allclose(fast["cs2"], ex.cs2, rtol=0, atol=1e-7)
    lo, hi = eos_mu.s_range()
    inside = (st.s > lo) & (st.s < hi) & (st.nB >= 0) & (st.nB <= lattice_eos.R_MAX * st.s)  # the table's range
    s, nb = st.s[inside], st.nB[inside]
    assert s.size > 200
    by_s = eos_mu.at_s(s, nb)
    by_e = eos_mu.at_e(by_s.e, nb)
    assert np.abs(by_e.s / s - 1).max() < 1e-10 and np.abs(by_e.T / by_s.T - 1).max() < 1e-10
    assert np.array_equal(by_e.nB, nb) and np.array_equal(by_e.phase, by_s.phase)
    out = eos_mu.at_s(st.s[st.nB < 0], st.nB[st.nB < 0])  # the table holds n_B >= 0: n_B < 0 is out of range
    assert np.all(out.phase == OUT_OF_RANGE) and np.all(out.nB == 0)


@pytest.mark.parametrize("Tj", [T1, T2], ids=["T1", "T2"])
def test_continuity_through_the_join_at_finite_muB(eos_mu, Tj):
    """At fixed mu_B/T = 1 (and 1.9) c_s^2 is continuous at T_1 and T_2 as at mu_B = 0 (jump < 1e-7; the HRG's
    D^2 phi by a central difference, ~1e-9), and P, e, s, n_B to round-off."""
    for x in (1.0, 1.9):
        def f(t, field, x=x):
            return getattr(eos_mu.at_T(t, x * t), field)

        assert abs(jump(lambda t: f(t, "cs2"), Tj, 1e-4 * Tj)) < 1e-7
        for field in ("P", "e", "s", "nB"):
            assert abs(jump(lambda t, fd=field: f(t, fd), Tj, 1e-6 * Tj)) < 1e-12 * abs(f(np.array(Tj), field))


def test_table_against_exact(eos_mu):
    """The hydro's lookups at random points of the table's cells whose 4 nodes lie within |mu_B|/T <= X_MAX match the
    exact at_s within the accuracy measured at the build (e, P, T relative, c_s^2 absolute), which stays below
    2e-4 and 2.5e-3 (701 x 41 nodes); at n_B = 0 the table is the 1-d one (1.8e-7, 1.6e-4)."""
    from spherio_cli.eos.table import row_density

    parts = eos_mu.parts
    k = eos_mu.kernel()
    nr, nx = k.table.shape[1:]
    rng = np.random.default_rng(7)
    fx, fz = rng.uniform(0, nx - 1, 6000), rng.uniform(0, nr - 1, 6000)
    i, j = fx.astype(int), fz.astype(int)
    v = parts.valid
    ok = v[j, i] & v[j + 1, i] & v[j, i + 1] & v[j + 1, i + 1]
    s = np.exp(k.par[0] + k.par[1] * fx[ok])
    nb = row_density(k, s, fz[ok] * k.par[3])
    assert ok.sum() > 2000
    ex, by = eos_mu.exact_at_s(s, nb), eos_mu.at_s(s, nb)
    assert np.all(ex.phase != OUT_OF_RANGE) and np.all(by.phase != OUT_OF_RANGE)
    for f in ("e", "P", "T"):
        assert np.max(np.abs(getattr(by, f) / getattr(ex, f) - 1)) < eos_mu.lookup_rtol, f
    assert np.max(np.abs(by.muB / ex.muB - 1)) < 0.01
    assert np.max(np.abs(by.cs2 - ex.cs2)) < eos_mu.cs2_atol
    assert eos_mu.lookup_rtol < 2e-4 and eos_mu.cs2_atol < 2.5e-3
    assert parts.rtol0 < 2e-7 and parts.cs2_atol0 < 2e-4
    assert np.all(parts.valid)  # every column ends at the edge of |mu_B|/T <= X_MAX (or at R_MAX)


def test_beyond_the_validity(eos_mu):
    """|mu_B|/T > X_MAX: at_T gives the expansion's state flagged OUT_OF_RANGE; at_s gives the state at
    |mu_B|/T = X_MAX with the given s and a smaller n_B, flagged (the edge's, from the fast surrogate: ~1e-9), and
    the table's columns end at that edge, so a lookup beyond it is clamped and flagged. n_B/s = 0.02 is within
    X_MAX from T ~ 0.14 GeV up."""
    T = np.array([0.05, 0.1, 0.2, 0.5])
    st = eos_mu.at_T(T, 3 * T)
    assert np.all(st.phase == OUT_OF_RANGE) and np.all(np.isfinite(st.P)) and np.all(st.nB > 0)
    s0 = eos_mu.at_T(T).s
    for sign in (1, -1):
        ed = eos_mu.exact_at_s(s0, sign * 10 * st.nB)
        assert np.all(ed.phase == OUT_OF_RANGE) and np.array_equal(ed.s, s0)
        np.testing.assert_allclose(ed.muB / ed.T, sign * X_MAX, rtol=1e-13)
        edge = eos_mu.at_T(ed.T, ed.muB)
        np.testing.assert_allclose(edge.s, s0, rtol=1e-8)
        np.testing.assert_allclose(edge.nB, ed.nB, rtol=1e-8)
        assert np.all(np.abs(ed.nB) < 10 * st.nB)
    r = lattice_taylor.r_valid(eos_mu.exact, np.array([0.1, 0.145, 0.3]))
    assert r[0] < 0.004 and np.all(r[1:] > 0.02)
    grid = eos_mu.at_s(np.geomspace(1e-4, 2e3, 300), 0.02 * np.geomspace(1e-4, 2e3, 300))
    assert np.all(np.isfinite(grid.P)) and np.all(grid.T > 0)
    s1 = eos_mu.at_T(np.array([0.1, 0.3])).s  # beyond the edge at 0.1 GeV, within it at 0.3 GeV
    look = eos_mu.at_s(s1, 0.01 * s1)
    assert look.phase[0] == OUT_OF_RANGE and look.phase[1] != OUT_OF_RANGE
    inside = eos_mu.at_s(s1[:1], 0.9 * r[0] * s1[:1])
    assert inside.phase[0] != OUT_OF_RANGE


def test_mu_zero_is_the_mu_zero_eos(eos_mu):
    """At n_B = 0 (mu_B = 0) the EOS is LatticeHRG's to the bit: at_T, the exact at_s, and the table's row 0."""
    base = eos_mu.exact.base
    T = np.geomspace(0.0151, 1.09, 500)
    for a, b in ((base.at_T(T), eos_mu.at_T(T)), (base.at_s(base.at_T(T).s), eos_mu.exact_at_s(base.at_T(T).s))):
        for f in ("T", "e", "P", "s", "cs2", "phase", "muB", "nB", "muS", "nS"):
            assert np.array_equal(getattr(a, f), getattr(b, f)), f
