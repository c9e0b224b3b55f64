"""ieos 07/08: HotQCD 2014 joined to the hadron resonance gas (spherio_cli.eos.lattice_eos), beyond the contract.

Reference values are PHYSICS.md 3.4 (4 decimals); the hadron gas is spherio's own ``hrg`` at mu = 0.
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.eos import HADRONIC, MIXED, OUT_OF_RANGE, QGP, build, lattice, lattice_eos
from spherio_cli.hadrons.thermal import hrg
from spherio_cli.options import loads
from spherio_cli.units import HBARC3

pytestmark = pytest.mark.physics

T1, T2, T_PC = lattice_eos.T1, lattice_eos.T2, lattice_eos.T_PC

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
    assert eos7.exact is eos8.exact and eos7.kernel() is eos8.kernel()  # built once (lru_cache), 08 = 07 at mu_B = 0
    assert (eos7.lookup_rtol, eos7.cs2_atol) == (eos8.lookup_rtol, eos8.cs2_atol)
    assert not eos7.has_baryon and not hasattr(eos7, "Tc")  # no first-order T_c: the contract checks no mixed phase
    text = "\n".join(eos7.checks())
    for needle in ("T_1 = 0.155", "T_2 = 0.25", "both exactly", "C = -0.09", "T_pc = 154 MeV", "table: "):
        assert needle in text, needle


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
    T = np.geomspace(T2 * (1 + 1e-12), lattice_eos.T_HI, 50)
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
    duke = lattice.JoinedEOS(lattice_eos.hrg_e3p_T4, 0.10, float(lattice_eos.hrg_p_T4(0.10)), T1=T1, T2=T2,
                             T_min=0.10, T_max=0.3)
    assert duke.p_T4(0.3) - lattice.p_T4(0.3) == pytest.approx(exact.C, abs=1e-11)
    for t, want in ((T1 * (1 - 1e-12), float(lattice_eos.hrg_p_T4(T1))), (T2 * (1 + 1e-12), float(lattice.p_T4(T2)))):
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
    lo, hi = (float(eos.at_T(t).s) for t in lattice_eos.TABLE_T)
    for by in (eos.at_s(np.array([0.5 * lo, 2 * hi])), eos.exact_at_s(np.array([0.01 * lo, 2 * eos.exact.s_hi]))):
        assert np.all(by.phase == OUT_OF_RANGE) and np.all(np.isfinite(by.T))
    assert np.all(eos.at_T(np.array([0.1, 0.3]), muB=0.2).muB == 0)  # no baryon charge: mu_B is ignored


def test_record_at_150_MeV(eos):
    st = eos.at_T(np.array([0.150]))
    p, _, e, _ = ratios(st)[:, 0]
    print(f"ieos 07/08 at T = 150 MeV: P/T^4 = {p:.4f}, e/T^4 = {e:.4f}, c_s^2 = {st.cs2[0]:.4f}")
    assert p == pytest.approx(hrg_ratios(np.array([0.150]))[0, 0], abs=1e-13)
