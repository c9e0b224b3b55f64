"""HotQCD 2014 lattice EOS and the HRG-lattice join (spherio_cli.eos.lattice) against exact answers.

The stand-in low-T EOS is a Boltzmann gas of a few hadrons, whose closed forms (x = m/T) are
p/T^4 = sum g x^2 K_2(x)/(2 pi^2) and (e - 3p)/T^4 = sum g x^3 K_1(x)/(2 pi^2), so the pressure the join
integrates from the trace anomaly is known exactly below T1.
"""

from __future__ import annotations

from math import factorial

import numpy as np
import pytest
from numpy.polynomial import Chebyshev
from scipy.integrate import quad
from scipy.special import kn

from spherio_cli.eos import lattice
from spherio_cli.units import HBARC3

pytestmark = pytest.mark.physics

# PHYSICS.md 3.4: T [GeV], p/T^4, (e - 3p)/T^4, e/T^4, s/T^3, rounded to 4 decimals
REFERENCE = [
    (0.130, 0.4413, 1.0208, 2.3448, 2.7861),
    (0.154, 0.7150, 2.3800, 4.5251, 5.2401),
    (0.200, 1.6224, 4.0476, 8.9146, 10.5370),
    (0.300, 3.0819, 2.9528, 12.1985, 15.2804),
]

# (mass [GeV], degeneracy): pi, K, eta, rho, omega, K*, N + anti-N, Lambda, Sigma, Delta (with antiparticles)
HADRONS = [(0.138, 3), (0.494, 4), (0.548, 1), (0.775, 9), (0.783, 3), (0.892, 12), (0.939, 8), (1.116, 4)]
HADRONS += [(1.193, 12), (1.232, 32)]


def boltzmann_p_T4(T):
    T = np.asarray(T, dtype=float)
    return sum(g * (m / T) ** 2 * kn(2, m / T) for m, g in HADRONS) / (2 * np.pi**2)


def boltzmann_e3p_T4(T):
    T = np.asarray(T, dtype=float)
    return sum(g * (m / T) ** 3 * kn(1, m / T) for m, g in HADRONS) / (2 * np.pi**2)


def boltzmann_de3p_T4_dT(T):
    """d/dT of x^3 K_1(x) = (2 x^2 K_1 - x^3 K_0) dx/dT, dx/dT = -x/T (from (x K_1)' = -x K_0)."""
    T = np.asarray(T, dtype=float)
    return sum(
        g * (2 * (m / T) ** 2 * kn(1, m / T) - (m / T) ** 3 * kn(0, m / T)) * (-m / T**2) for m, g in HADRONS
    ) / (2 * np.pi**2)


def fd(f, T, h):
    """df/dT by the 8th-order central difference (error ~ h^8 f^(9), well below 1e-12 here)."""
    c = (4 / 5, -1 / 5, 4 / 105, -1 / 280)
    return sum(ck * (f(T + (k + 1) * h) - f(T - (k + 1) * h)) for k, ck in enumerate(c)) / h


# ---------------------------------------------------------------------------------------------- the lattice fit


@pytest.mark.parametrize("row", REFERENCE, ids=[f"T={r[0]}" for r in REFERENCE])
def test_reference_table(row):
    """The fit reproduces PHYSICS.md's table: a 4-decimal value is within 0.5e-4 of the exact one (plus 1e-12
    for the decimal-to-binary conversion), which is tighter than the 1e-4 asked for."""
    T, *ref = row
    got = [lattice.p_T4(T), lattice.e3p_T4(T), lattice.e_T4(T), lattice.s_T3(T)]
    np.testing.assert_allclose(got, ref, rtol=0, atol=0.5e-4 + 1e-12)


def test_trace_anomaly_is_T_dphi_dT():
    T = np.linspace(0.130, 1.0, 59)
    np.testing.assert_allclose(lattice.e3p_T4(T), T * fd(lattice.p_T4, T, 1e-3), rtol=1e-8, atol=0)
    np.testing.assert_allclose(lattice.de3p_T4_dT(T), fd(lattice.e3p_T4, T, 1e-3), rtol=1e-8, atol=0)


def test_cs2_is_dp_de():
    T = np.linspace(0.130, 1.0, 59)
    cs2_fd = fd(lattice.pressure, T, 1e-3) / fd(lattice.energy_density, T, 1e-3)
    np.testing.assert_allclose(lattice.cs2(T), cs2_fd, rtol=1e-8, atol=0)
    assert np.all((lattice.cs2(T) > 0) & (lattice.cs2(T) < 1 / 3))


def test_physical_units():
    T = np.array([0.15, 0.3])
    np.testing.assert_allclose(lattice.pressure(T), lattice.p_T4(T) * T**4 / HBARC3, rtol=1e-15)
    np.testing.assert_allclose(lattice.energy_density(T), lattice.e_T4(T) * T**4 / HBARC3, rtol=1e-15)
    np.testing.assert_allclose(lattice.entropy_density(T) * T, lattice.energy_density(T) + lattice.pressure(T))


def test_stefan_boltzmann_limit_from_below():
    """p/T^4 -> p_id = 95 pi^2/180 from below; for t >> 1, p/T^4 = p_id - (p_id a_d - a_n)/t + O(1/t^2)."""
    fit = lattice.HOTQCD2014
    assert fit.p_id == pytest.approx(95 * np.pi**2 / 180, rel=1e-15)
    T = np.geomspace(0.3, 1e4, 40)
    phi = lattice.p_T4(T)
    assert np.all(np.diff(phi) > 0) and np.all(phi < fit.p_id)
    t = T[-1] / fit.Tc
    assert t * (fit.p_id - phi[-1]) == pytest.approx(fit.p_id * fit.ad - fit.an, rel=1e-3)


def _complex_phi(z):
    """The fit written for complex T (tanh, plain powers), as an independent reference for derivatives."""
    fit, t = lattice.HOTQCD2014, z / lattice.HOTQCD2014.Tc
    g = fit.p_id + fit.an / t + fit.bn / t**2 + fit.cn / t**3 + fit.dn / t**4
    h = 1 + fit.ad / t + fit.bd / t**2 + fit.cd / t**3 + fit.dd / t**4
    return 0.5 * (1 + np.tanh(fit.ct * (t - fit.t0))) * g / h


def _cauchy(f, T0, kmax, r=0.02, n=128):
    """f^(k)(T0) = k!/(2 pi i) oint f(z)/(z - T0)^(k+1) dz on a circle of radius r (poles are >= 0.06 GeV away)."""
    theta = 2 * np.pi * np.arange(n) / n
    fz = f(T0 + r * np.exp(1j * theta))
    return np.array([(factorial(k) / r**k * np.mean(fz * np.exp(-1j * k * theta))).real for k in range(kmax + 1)])


@pytest.mark.parametrize("T0", [0.165, 0.200])
def test_numerical_derivatives(T0):
    """derivatives() of (e - 3p)/T^4 = T phi' against i^(k) = T phi^(k+1) + k phi^(k) from Cauchy integrals."""
    dphi = _cauchy(_complex_phi, T0, 6)
    exact = np.array([T0 * dphi[k + 1] + k * dphi[k] for k in range(6)])
    got = lattice.derivatives(lattice.e3p_T4, np.array([T0]), 5)[:, 0]
    np.testing.assert_allclose(got, exact, rtol=1e-8, atol=0)


# -------------------------------------------------------------------------------------------------- the join

T1, T2 = 0.165, 0.200


@pytest.fixture(scope="module", params=[3, 5], ids=["n_match=3", "n_match=5"])
def joined(request):
    T0 = 0.07  # inside the range, so the integral also runs backwards to T_min
    return lattice.JoinedEOS(
        boltzmann_e3p_T4, T0, float(boltzmann_p_T4(T0)), n_match=request.param, T_min=0.04, T_max=0.8
    )


def test_pieces_are_exact(joined):
    lo, hi = np.linspace(0.04, T1, 50, endpoint=False), np.linspace(T2, 0.8, 50)[1:]
    assert np.array_equal(joined.e3p_T4(lo), boltzmann_e3p_T4(lo))
    assert np.array_equal(joined.e3p_T4(hi), lattice.e3p_T4(hi))
    assert joined.e3p_T4(T1) == boltzmann_e3p_T4(T1) and joined.e3p_T4(T2) == lattice.e3p_T4(T2)


def _one_sided(f, T, side, order, w=0.02, deg=11, m=48):
    """Derivatives at T of a least-squares Chebyshev fit (degree deg, m points) on [T - w, T] or [T, T + w]."""
    a, b = (T - w, T) if side < 0 else (T, T + w)
    x = np.cos(np.pi * (np.arange(m) + 0.5) / m)
    Ts = 0.5 * (a + b) + 0.5 * (b - a) * x
    c = Chebyshev.fit(Ts, f(Ts), deg, domain=[a, b])
    return np.array([c.deriv(k)(T) for k in range(order + 1)])


@pytest.mark.parametrize("Tj", [T1, T2])
def test_join_is_smooth_to_matched_order(joined, Tj):
    """Derivatives of order 0 .. n_match - 1 agree from both sides; order n_match does not (the test has teeth).

    Tolerances are the accuracy of one-sided fits of order k (endpoint noise grows like (2 deg^2/w)^k eps).
    """
    n = joined.n_match
    left, right = _one_sided(joined.e3p_T4, Tj, -1, n), _one_sided(joined.e3p_T4, Tj, 1, n)
    jump = np.abs(left - right) / np.maximum(np.abs(left), np.abs(right))
    rtol = np.array([1e-12, 1e-8, 1e-7, 1e-5, 1e-3])[:n]
    assert np.all(jump[:n] < rtol), jump
    assert jump[n] > 0.1


def test_pressure_integral(joined):
    """Below T1 the integrated p/T^4 is the Boltzmann gas's; above T2 it is the lattice's plus a constant, which
    equals p_low/T^4(T1) + int_{T1}^{T2} (I/T^4) dT/T - p_lat/T^4(T2) (computed here by adaptive quadrature)."""
    lo = np.linspace(0.04, T1, 60)
    np.testing.assert_allclose(joined.p_T4(lo), boltzmann_p_T4(lo), rtol=1e-13, atol=0)
    hi = np.linspace(T2, 0.8, 60)
    shift = joined.p_T4(hi) - lattice.p_T4(hi)
    assert np.ptp(shift) < 1e-12
    window = quad(lambda T: float(joined.e3p_T4(T)) / T, T1, T2, epsabs=1e-14, epsrel=1e-14)[0]
    assert shift[0] == pytest.approx(boltzmann_p_T4(T1) + window - lattice.p_T4(T2), abs=1e-12)


def test_thermodynamic_consistency(joined):
    """e + p = T s, s = dp/dT and c_s^2 = dp/de. The step is small (1e-5 GeV) because a stencil that straddles
    T1 or T2 sees the jump in the n_match-th derivative of I (measured: 1e-11 for s, 2e-9 for c_s^2)."""
    T = np.linspace(0.045, 0.79, 400)
    tab = joined.table(T)
    np.testing.assert_allclose(tab.T * tab.s, tab.e + tab.p, rtol=1e-12, atol=0)
    dp_dT = fd(joined.pressure, T, 1e-5)
    np.testing.assert_allclose(dp_dT, tab.s, rtol=1e-6, atol=0)
    np.testing.assert_allclose(tab.cs2, dp_dT / fd(joined.energy_density, T, 1e-5), rtol=1e-7, atol=0)
    assert np.all((tab.cs2 > 0) & (tab.cs2 <= 1 / 3))


@pytest.mark.parametrize("Tj", [T1, T2])
def test_cs2_continuous(joined, Tj):
    eta = 1e-9
    below, above = joined.cs2(np.array([Tj - eta, Tj + eta]))
    assert above == pytest.approx(below, abs=1e-8)


def test_analytic_and_numerical_low_derivative_agree(joined):
    exact = lattice.JoinedEOS(
        boltzmann_e3p_T4,
        0.07,
        float(boltzmann_p_T4(0.07)),
        n_match=joined.n_match,
        T_min=0.04,
        T_max=0.8,
        low_de3p_T4_dT=boltzmann_de3p_T4_dT,
    )
    T = np.linspace(0.04, 0.8, 200)
    np.testing.assert_allclose(joined.de3p_T4_dT(T), exact.de3p_T4_dT(T), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(joined.cs2(T), exact.cs2(T), rtol=1e-10, atol=0)


def test_bad_arguments(joined):
    with pytest.raises(ValueError, match="range"):
        joined.p_T4(np.array([0.03]))
    with pytest.raises(ValueError, match="range"):
        joined.cs2(0.9)
    with pytest.raises(ValueError, match="T0 <= T1"):
        lattice.JoinedEOS(boltzmann_e3p_T4, 0.17, 1.0)
    with pytest.raises(ValueError, match="n_match"):
        lattice.JoinedEOS(boltzmann_e3p_T4, 0.1, 1.0, n_match=0)
