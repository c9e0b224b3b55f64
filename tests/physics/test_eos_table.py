"""table.py and the TABLE lookups: bilinear interpolation in (ln s, n_B/s), clamping, and the e -> s inversion."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.eos import HADRONIC, MIXED, OUT_OF_RANGE, QGP
from spherio_cli.eos.bag import BagPionEOS
from spherio_cli.eos.base import State
from spherio_cli.eos.massless import MasslessPionGas
from spherio_cli.eos.table import TabulatedEOS, tabulate

from ..helpers.eos import hermite_T_bound


def bag_table(nx: int = 400) -> tuple[BagPionEOS, TabulatedEOS]:
    bag = BagPionEOS()
    sH, sQ = 4 * bag.aH * bag.Tc**3, 4 * bag.aQ * bag.Tc**3
    lam = lambda st: np.clip((st.s - sH) / (sQ - sH), 0.0, 1.0)  # noqa: E731
    k = tabulate(bag.at_s, 1e-3, 1e3, nx, qgp_fraction=lam, align=(sH, sQ))
    return bag, TabulatedEOS(bag, k, rtol=1e-12)


def test_a_1d_table_of_the_massless_gas():
    gas = MasslessPionGas()
    tab = TabulatedEOS(gas, tabulate(gas.at_s, 1e-3, 1e3, 200), rtol=1e-13)
    s = np.geomspace(1e-3, 1e3, 997)
    a, b = tab.at_s(s), gas.at_s(s)
    dx = tab.kernel().par[1]
    np.testing.assert_allclose(a.T, b.T, rtol=hermite_T_bound(dx))
    np.testing.assert_allclose(a.cs2, b.cs2, rtol=1e-15)
    np.testing.assert_allclose(a.e, b.e, rtol=hermite_bound(dx))
    np.testing.assert_allclose(a.P, b.P, rtol=3 * hermite_bound(dx))
    assert np.all(a.phase == HADRONIC)


def hermite_bound(dx: float) -> float:
    """Relative error bound of e from cubic Hermite interpolation in x = ln s: max|d4e/dx4| dx^4/384 / e, with
    d4e/dx4 <= (4/3)^4 e for e = 3 a T^4 (+ B) ~ s^(4/3) and <= (4/3) e for the mixed phase's e = T_c s - P_c;
    the maximum over a cell exceeds the value at the point by at most exp(4 dx/3)."""
    return (4 / 3) ** 4 * np.exp(4 * dx / 3) * dx**4 / 384


def test_aligned_bag_table_reproduces_the_closed_form():
    bag, tab = bag_table()
    s = np.geomspace(1.001e-3, 999.0, 5003)
    a, b = tab.at_s(s), bag.at_s(s)
    assert np.all(a.phase == b.phase) and (b.phase == MIXED).sum() > 100
    dx = tab.kernel().par[1]
    np.testing.assert_allclose(a.T, b.T, rtol=hermite_T_bound(dx))
    np.testing.assert_allclose(a.cs2, b.cs2, atol=1e-15)
    np.testing.assert_allclose(a.e, b.e, rtol=hermite_bound(dx))
    # P = T s - e with T exact: the error of P is the error of e
    assert np.all(np.abs(a.P - b.P) <= hermite_bound(dx) * b.e)


def test_a_2d_table_interpolates_in_both_directions():
    # A consistent made-up EOS: e(s, n_B) = c s^(4/3) + c s^(1/3) n_B = c s^(4/3) (1 + r), so mu_B = de/dn_B =
    # c s^(1/3), T = de/ds = (4/3) c s^(1/3) (1 + r/4), P = T s + mu_B n_B - e = e/3. Interpolation errors: e is
    # linear in r, so its Hermite step in r is exact up to the linear-in-x error of the slopes de/dr = s mu_B
    # (relative (dx^2/8)(4/3)^2 exp(4 dx/3)), weighted by max|h01 - t| = sqrt(3)/18, times dr; plus the Hermite
    # error in x (hermite_bound). T is linear in r too: its Hermite step in r is exact but for its slopes (central
    # differences, linear in x), far below dr^2/128 (a linear-in-r ln T), kept as the bound;
    # mu_B is linear in x: (dx^2/8)(1/3)^2 exp(dx/3); P = T s + mu_B n_B - e = e/3 then errs as below.
    c = 3.0

    def consistent(s: np.ndarray, nb: np.ndarray) -> State:
        r = nb / s
        z = np.zeros_like(s)
        return State(T=4 / 3 * c * np.cbrt(s) * (1 + r / 4), muB=c * np.cbrt(s), muS=z, e=c * s ** (4 / 3) * (1 + r),
                     P=c * s ** (4 / 3) * (1 + r) / 3, s=s, nB=nb, nS=z, cs2=np.full_like(s, 1 / 3),
                     phase=np.full(s.shape, HADRONIC, dtype=np.int8))

    k = tabulate(consistent, 0.01, 100.0, 200, r_max=0.5, nr=51)
    dx, dr = k.par[1], k.par[3]
    tab = TabulatedEOS(MasslessPionGas(), k, rtol=1e-12)
    rng = np.random.default_rng(3)
    s = np.exp(rng.uniform(np.log(0.01), np.log(100.0), 2000))
    nb = rng.uniform(0.0, 0.5, 2000) * s
    a, b = tab.at_s(s, nb), consistent(s, nb)
    e_tol = hermite_bound(dx) + np.sqrt(3) / 18 * dr * dx**2 / 8 * (4 / 3) ** 2 * np.exp(4 * dx / 3)
    t_tol = dr**2 / 128 + hermite_T_bound(dx)
    mu_tol = dx**2 / 8 / 9 * np.exp(dx / 3)
    np.testing.assert_allclose(a.e, b.e, rtol=e_tol)
    np.testing.assert_allclose(a.T, b.T, rtol=t_tol)
    np.testing.assert_allclose(a.muB, b.muB, rtol=mu_tol)
    # |dP| <= T s dT/T + mu_B n_B dmu/mu + |de| with T s <= (4/3)(1 + r/4) e/(1 + r) <= (4/3) e, mu_B n_B <= e/2
    np.testing.assert_allclose(a.P, b.P, rtol=3 * (4 / 3 * t_tol + mu_tol / 2 + e_tol))
    back = tab.at_e(a.e, nb)
    np.testing.assert_allclose(back.s, s, rtol=1e-12)


def test_outside_the_table_is_clamped_and_flagged():
    bag, tab = bag_table(100)
    st = tab.at_s(np.array([1e-5, 1e5, 1.0, 1.0]), np.array([0.0, 0.0, 0.0, -0.1]))
    assert list(st.phase[:2]) == [OUT_OF_RANGE, OUT_OF_RANGE]
    s_edge = np.exp(tab.kernel().par[0])  # the first grid point (alignment may put it below 1e-3)
    assert st.T[0] == pytest.approx(float(bag.at_s(s_edge).T), rel=1e-12)
    assert np.all(np.isfinite(st.T)) and np.all(np.isfinite(st.e))
    assert st.phase[2] == HADRONIC or st.phase[2] == MIXED  # n_B is ignored by a 1-d table, even negative
    e = tab.at_e(np.array([1e-12, 1e12]))
    assert list(e.phase) == [OUT_OF_RANGE, OUT_OF_RANGE] and np.all(np.isfinite(e.s))


def test_the_qgp_fraction_sets_the_phase():
    bag, tab = bag_table()
    sH, sQ = 4 * bag.aH * bag.Tc**3, 4 * bag.aQ * bag.Tc**3
    st = tab.at_s(np.array([0.99 * sH, 1.01 * sH, 0.99 * sQ, 1.01 * sQ]))
    assert list(st.phase) == [HADRONIC, MIXED, MIXED, QGP]
