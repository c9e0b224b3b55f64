"""The analytic solutions of ``spherio_cli.analytic`` (PHYSICS.md 4.1-4.3): reference numbers, and the equations of
ideal hydrodynamics they solve, checked by finite differences."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spherio_cli import analytic
from spherio_cli.units import HBARC, HBARC3

C = 1.0 / math.sqrt(3.0)


# --- 4.3: the Riemann problem ----------------------------------------------------------------------------------

@pytest.mark.parametrize(("ratio", "ref"), [(10.0, (0.313983, 0.463381, -0.155596, 0.752115)),
                                            (1e4, (0.008347, 0.968797, 0.888309, 0.984460))])
def test_riemann_plateau_reference_numbers(ratio, ref):
    e_l = 7.5  # the solution scales with e_L
    e_p, v_p, xi_t, v_sh = analytic.riemann_plateau(e_l, e_l / ratio)
    got = (e_p / e_l, v_p, xi_t, v_sh)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-6)


@pytest.mark.parametrize("ratio", [1.5, 10.0, 1e4])
def test_riemann_shock_obeys_rankine_hugoniot(ratio):
    """Across the shock (speed v_sh, plateau behind, e_R at rest ahead): v_sh [T^tt] = [T^tx] and
    v_sh [T^tx] = [T^xx], with T^tt = w g^2 - P, T^tx = w g^2 v, T^xx = w g^2 v^2 + P."""
    e_l, e_r = 1.0, 1.0 / ratio
    e_p, v_p, _, v_sh = analytic.riemann_plateau(e_l, e_r)

    def t(e, v):
        w, g2, p = 4.0 * e / 3.0, 1.0 / (1.0 - v * v), e / 3.0
        return np.array([w * g2 - p, w * g2 * v, w * g2 * v * v + p])

    jump = t(e_p, v_p) - t(e_r, 0.0)
    assert abs(v_sh * jump[0] - jump[1]) < 1e-13 * jump[0]
    assert abs(v_sh * jump[1] - jump[2]) < 1e-13 * jump[0]


@pytest.mark.parametrize("ratio", [10.0, 1e4])
def test_riemann_profile(ratio):
    """The states in order, continuity at the ends of the fan, and the fan solving the self-similar conservation
    laws -xi d T^tt/dxi + d T^tx/dxi = 0 and -xi d T^tx/dxi + d T^xx/dxi = 0 (finite differences)."""
    e_l, e_r = 2.0, 2.0 / ratio
    e_p, v_p, xi_t, v_sh = analytic.riemann_plateau(e_l, e_r)
    e, v = analytic.riemann(np.array([-0.9, -C - 1e-12, -C, xi_t, 0.5 * (xi_t + v_sh), v_sh - 1e-12, v_sh, 0.999]),
                            e_l, e_r)
    np.testing.assert_allclose(e, [e_l, e_l, e_l, e_p, e_p, e_p, e_r, e_r], rtol=1e-10)
    np.testing.assert_allclose(v, [0, 0, 0, v_p, v_p, v_p, 0, 0], atol=1e-10)
    xi = np.linspace(-C + 0.01, xi_t - 0.01, 50)
    d = 1e-5
    e_m, v_m = analytic.riemann(xi - d, e_l, e_r)
    e_0, v_0 = analytic.riemann(xi, e_l, e_r)
    e_q, v_q = analytic.riemann(xi + d, e_l, e_r)

    def t(e, v):
        w, g2 = 4.0 * e / 3.0, 1.0 / (1.0 - v * v)
        return w * g2 - e / 3.0, w * g2 * v, w * g2 * v * v + e / 3.0

    dt = [(a - b) / (2 * d) for a, b in zip(t(e_q, v_q), t(e_m, v_m), strict=True)]
    scale = np.abs(dt[0])
    assert np.max(np.abs(-xi * dt[0] + dt[1]) / scale) < 1e-6
    assert np.max(np.abs(-xi * dt[1] + dt[2]) / scale) < 1e-6
    assert np.all(np.diff(e_0) < 0) and np.all(np.diff(v_0) > 0)


def test_riemann_rejects_bad_states():
    with pytest.raises(ValueError):
        analytic.riemann_plateau(1.0, 2.0)


# --- 4.2: Gubser flow --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("q", [1.0, 0.7])
def test_gubser_conservation_laws(q):
    """d_tau(tau T^tt) + (tau/r) d_r(r T^tr) + P = 0 (PHYSICS.md 4.2), and its radial partner
    d_tau(tau T^tr) + (tau/r) d_r(r T^rr) - tau P/r = 0 (T^phiphi r^2 = P), by central differences."""
    e0hat = analytic.gubser_e0hat(2.5)
    tau, r = np.meshgrid(np.linspace(0.8, 3.0, 12), np.linspace(0.2, 4.0, 15), indexing="ij")

    def tmunu(tau, r):
        e = analytic.gubser_e(tau, r, q, e0hat)
        ur = analytic.gubser_ur(tau, r, q)
        w, p, g2 = 4.0 * e / 3.0, e / 3.0, 1.0 + ur * ur
        return w * g2 - p, w * np.sqrt(g2) * ur, w * ur * ur + p, p

    d = 1e-5
    ttt_p, _, _, _ = tmunu(tau + d, r)
    ttt_m, _, _, _ = tmunu(tau - d, r)
    _, ttr_tp, _, _ = tmunu(tau + d, r)
    _, ttr_tm, _, _ = tmunu(tau - d, r)
    _, ttr_rp, trr_rp, _ = tmunu(tau, r + d)
    _, ttr_rm, trr_rm, _ = tmunu(tau, r - d)
    ttt, ttr, _, p = tmunu(tau, r)
    res_t = ((tau + d) * ttt_p - (tau - d) * ttt_m) / (2 * d) + tau / r * ((r + d) * ttr_rp - (r - d) * ttr_rm) / (
        2 * d) + p
    res_r = ((tau + d) * ttr_tp - (tau - d) * ttr_tm) / (2 * d) + tau / r * ((r + d) * trr_rp - (r - d) * trr_rm) / (
        2 * d) - tau * p / r
    scale = np.abs(ttt) + np.abs(ttr)
    assert np.max(np.abs(res_t) / scale) < 1e-7
    assert np.max(np.abs(res_r) / scale) < 1e-7
    assert np.max(np.abs(ttr) / scale) > 0.3  # the radial flow is not small there


def test_gubser_units_and_closed_forms():
    q, T0hat = 1.3, 2.1
    c = analytic.C_PION
    e0hat = analytic.gubser_e0hat(T0hat, c)
    tau, r = np.linspace(0.5, 3.0, 7)[:, None], np.linspace(0.0, 5.0, 11)[None, :]
    T, e = analytic.gubser_T(tau, r, q, T0hat), analytic.gubser_e(tau, r, q, e0hat)
    # e [GeV/fm^3] = 3 c T^4/(hbar c)^3 with T in GeV
    np.testing.assert_allclose(e, 3.0 * c * T**4 / HBARC3, rtol=1e-13)
    assert analytic.gubser_T(1.0 / q, 0.0, q, T0hat) == pytest.approx(HBARC * q * T0hat, rel=1e-14)
    v = analytic.gubser_v(tau, r, q)
    np.testing.assert_allclose(analytic.gubser_ur(tau, r, q), np.sinh(np.arctanh(v)), rtol=1e-12, atol=1e-15)
    assert np.all(v < 1.0) and np.all(analytic.gubser_ur(tau, 0.0, q) == 0.0)
    # the de Sitter form: T = hbar c T0hat / (tau cosh^(2/3) rho), rho = -asinh[(1 - q^2 tau^2 + q^2 r^2)/(2 q tau)]
    rho = -np.arcsinh((1.0 - q * q * tau * tau + q * q * r * r) / (2.0 * q * tau))
    np.testing.assert_allclose(T, HBARC * T0hat / (tau * np.cosh(rho) ** (2.0 / 3.0)), rtol=1e-12)


# --- 4.1: Bjorken flow -------------------------------------------------------------------------------------------

def test_bjorken():
    tau = np.linspace(0.6, 10.0, 40)
    e = analytic.bjorken(tau, 0.6, 30.0)
    np.testing.assert_allclose(e * tau ** (4.0 / 3.0), 30.0 * 0.6 ** (4.0 / 3.0), rtol=1e-13)
    assert analytic.bjorken(0.6, 0.6, 30.0) == pytest.approx(30.0, rel=1e-15)
    for cs2 in (1.0 / 3.0, 0.15):  # de/dtau = -(1 + c_s^2) e/tau
        d = 1e-6
        dedt = (analytic.bjorken(tau + d, 0.6, 30.0, cs2) - analytic.bjorken(tau - d, 0.6, 30.0, cs2)) / (2 * d)
        np.testing.assert_allclose(dedt, -(1.0 + cs2) * analytic.bjorken(tau, 0.6, 30.0, cs2) / tau, rtol=1e-8)
