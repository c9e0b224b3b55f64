"""Excluded-volume hadron gas (ieos 01/02): fixed point, consistency, Lambert-W closed form, strangeness neutrality."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest
from scipy import special

from spherio_cli.hadrons.excluded import ev_hrg, ev_hrg_neutral, excluded_volume, neutral_mu_s, neutral_state
from spherio_cli.hadrons.species import SpeciesTable, load_species
from spherio_cli.hadrons.thermal import hrg

pytestmark = pytest.mark.physics

V03 = excluded_volume(0.3)  # 0.452 fm^3, r = 0.3 fm
VOLUMES = [V03, excluded_volume(0.5), excluded_volume(0.8)]  # 0.45, 2.09, 8.58 fm^3


@functools.cache
def _boltzmann_table() -> SpeciesTable:
    """The full hadron table with every species made a Boltzmann gas (stat 0)."""
    tab = load_species()
    return dataclasses.replace(tab, stat=np.zeros_like(tab.stat))


def _grid(*axes: list[float]) -> list[np.ndarray]:
    return [a.ravel() for a in np.meshgrid(*(np.asarray(x, dtype=float) for x in axes), indexing="ij")]


def test_excluded_volume_convention() -> None:
    # four times the own volume of a sphere of radius r (van der Waals)
    assert excluded_volume(0.3) == pytest.approx(4.0 * 4.0 * np.pi * 0.3**3 / 3.0, rel=1e-15)
    np.testing.assert_allclose(excluded_volume([0.0, 1.0]), [0.0, 16.0 * np.pi / 3.0], rtol=1e-15)


def test_mu0_shifts_every_species() -> None:
    # Boltzmann: every n_i, P_i carries e^(mu_i/T), so a common mu0 multiplies P and n by e^(mu0/T) (round-off)
    tab = _boltzmann_table()
    T = np.array([0.1, 0.15, 0.2])
    base, shifted = hrg(T, 0.3, 0.1, table=tab), hrg(T, 0.3, 0.1, table=tab, mu0=-0.07)
    f = np.exp(-0.07 / T)
    np.testing.assert_allclose(shifted.P, f * base.P, rtol=1e-13)
    np.testing.assert_allclose(shifted.nB, f * base.nB, rtol=1e-13)


def test_v_zero_is_hrg_exactly() -> None:
    # v = 0 skips the iteration and divides by denom = 1.0: the numbers are hrg's, bit for bit
    T, muB, muS = _grid([0.05, 0.15, 0.3], [0.0, 0.5, 1.2], [-0.1, 0.0, 0.2])
    ev, h = ev_hrg(T, muB, muS, v=0.0), hrg(T, muB, muS)
    for name in ("P", "e", "s", "nB", "nS", "n"):
        np.testing.assert_array_equal(getattr(ev, name), getattr(h, name), err_msg=name)
    np.testing.assert_array_equal(ev.denom, 1.0)
    np.testing.assert_array_equal(ev.mu_shift, 0.0)


@pytest.mark.parametrize("v", VOLUMES)
def test_fixed_point_and_denom(v: float) -> None:
    # Newton stops at a step below 1e-14 P, after which the error is quadratic (round-off); hrg itself is exact to
    # a few 1e-15, so P = P^id(T, mu - vP) holds to 1e-13 and the densities equal the ideal ones at mu~ over denom
    T, muB, muS = _grid([0.05, 0.1, 0.2, 0.4], [0.0, 0.6, 1.2], [0.0, 0.15])
    ev = ev_hrg(T, muB, muS, v=v)
    ideal = hrg(T, muB, muS, mu0=-v * ev.P)
    np.testing.assert_allclose(ev.P, ideal.P, rtol=1e-13, atol=0)
    np.testing.assert_array_equal(ev.mu_shift, -v * ev.P)
    np.testing.assert_allclose(ev.denom, 1.0 + v * ideal.n, rtol=1e-13)
    for name in ("e", "s", "n"):
        np.testing.assert_allclose(getattr(ev, name), getattr(ideal, name) / ev.denom, rtol=1e-13, err_msg=name)
    for name in ("nB", "nS"):  # net densities: near 0 (muB = 0 and muS = 0) they are differences at round-off
        np.testing.assert_allclose(getattr(ev, name), getattr(ideal, name) / ev.denom, rtol=1e-13,
                                   atol=1e-15 * np.max(ev.n), err_msg=name)
    assert ev.P.shape == T.shape


def test_broadcasting() -> None:
    ev = ev_hrg(np.array([[0.1], [0.2]]), np.array([0.0, 0.3, 0.6]), v=V03)
    assert ev.P.shape == (2, 3) and ev.denom.shape == (2, 3)
    flat = ev_hrg(np.repeat([0.1, 0.2], 3), np.tile([0.0, 0.3, 0.6], 2), v=V03)
    np.testing.assert_allclose(ev.P.ravel(), flat.P, rtol=1e-14)


STENCIL = np.array([1.0, -1.0, 2.0, -2.0])
WEIGHTS = np.array([8.0, -8.0, -1.0, 1.0]) / 12.0  # five-point central difference, error h^4 f^(5)/30


@pytest.mark.parametrize("v", [V03, excluded_volume(0.8)])
def test_thermodynamic_consistency(v: float) -> None:
    """s = dP/dT, nB = dP/dmuB, nS = dP/dmuS (five-point differences) and Euler's relation.

    Step h = 2e-3 GeV. Truncation h^4 f^(5)/(30 f'): the derivatives of P scale at worst as (m/T^2)^k with m ~ 1.2
    GeV (the Boltzmann factor of the baryons, T in the exponent) or 1/T (muB, muS), which at T >= 0.1 GeV gives
    (h m/T^2)^4/30 <= 2e-6 for the T derivative and (h/T)^4/30 = 5e-8 for the mu ones; round-off eps P/h ~ 1e-15 P/h,
    relative to P' ~ P/T, is 1e-13. Asserted: 1e-5 relative for s, 1e-6 for nB, nS (measured: 1.5e-6, 5e-8).
    """
    T, muB, muS = _grid([0.1, 0.15, 0.25], [0.0, 0.4, 0.9], [-0.05, 0.1])
    h = 2e-3
    # one call for the point and its 3 x 4 neighbours: rows 0 (the point), 1-4 (T), 5-8 (muB), 9-12 (muS)
    d = np.concatenate(([0.0], STENCIL)) * h
    z = np.zeros(5)
    dT, dB, dS = (np.concatenate((z[:1], *[d[1:] if k == j else z[1:] for k in range(3)]))[:, None] for j in range(3))
    out = ev_hrg(T + dT, muB + dB, muS + dS, v=v)
    ev = type(out)(*(a[0] for a in out))
    s, nB, nS = (WEIGHTS @ out.P[1 + 4 * j: 5 + 4 * j] / h for j in range(3))
    np.testing.assert_allclose(ev.s, s, rtol=1e-5)
    np.testing.assert_allclose(ev.nB, nB, rtol=1e-6, atol=1e-6 * np.max(ev.n))  # nB = 0 at muB = 0
    np.testing.assert_allclose(ev.nS, nS, rtol=1e-6, atol=1e-6 * np.max(ev.n))
    # Euler: e + P - T s - mu n = (P - P^id(mu~))/denom, the Newton residual, <= 1e-14 P
    lhs = ev.e + ev.P
    np.testing.assert_allclose(lhs, T * ev.s + muB * ev.nB + muS * ev.nS, rtol=1e-12)


def test_reduction_grows_with_v_and_T() -> None:
    T = np.array([0.08, 0.12, 0.16, 0.2, 0.25])
    ideal = hrg(T, 0.3)
    ratio_prev = np.ones_like(T)
    for r in (0.2, 0.4, 0.6):
        ev = ev_hrg(T, 0.3, v=excluded_volume(r))
        assert np.all(ev.denom > 1.0)
        for name in ("P", "e", "s", "n", "nB"):
            assert np.all(getattr(ev, name) < getattr(ideal, name)), name
        ratio = ev.P / ideal.P
        assert np.all(ratio < ratio_prev)  # more reduction with larger v ...
        assert np.all(np.diff(ratio) < 0)  # ... and with larger T (n^id grows)
        assert np.all(np.diff(ev.denom) > 0)
        ratio_prev = ratio


@pytest.mark.parametrize("v", VOLUMES)
def test_boltzmann_lambert_w(v: float) -> None:
    """All species Boltzmann: closed form through the Lambert W function.

    Each n_i^id and P_i^id carries e^(mu_i/T), and P_i = T n_i. With mu~ = mu - vP,
    P = sum_i P_i^id(mu~) = T n^id(T, mu) e^(-vP/T), i.e. (vP/T) e^(vP/T) = v n^id(T, mu), so
    vP/T = W(v n^id(T, mu)) (principal branch, argument > 0). Then n^id(mu~) = P/T = W/v, denom = 1 + W and
    n = W/(v (1 + W)); likewise nB = nB^id(mu) e^(-W)/(1 + W). (The solver's start is this solution for a Boltzmann
    gas; the check is of the formulas, to round-off: 1e-12.)
    """
    tab = _boltzmann_table()
    T, muB, muS = _grid([0.05, 0.15, 0.3], [0.0, 0.5, 1.2], [0.0, 0.1])
    ideal = hrg(T, muB, muS, table=tab)
    W = special.lambertw(v * ideal.n).real
    ev = ev_hrg(T, muB, muS, v=v, table=tab)
    np.testing.assert_allclose(ev.P, T / v * W, rtol=1e-12)  # GeV/fm^3: T [GeV], v [fm^3]
    np.testing.assert_allclose(ev.denom, 1.0 + W, rtol=1e-12)
    np.testing.assert_allclose(ev.n, W / (v * (1.0 + W)), rtol=1e-12)
    np.testing.assert_allclose(ev.nB, ideal.nB * np.exp(-W) / (1.0 + W), rtol=1e-12, atol=1e-12 * np.max(ev.n))


def test_bose_condensation_is_reported() -> None:
    with pytest.raises(ValueError, match=r"T = 0\.15 GeV, muB = 0\.0 GeV, muS = 0\.5 GeV"):
        ev_hrg(0.15, 0.0, 0.5, v=V03)  # kaons: mu = muS >= m_K = 0.494 GeV
    ev = ev_hrg(0.15, 1.5, 0.0, v=V03)  # baryons are fermions: no limit in muB
    assert np.isfinite(ev.P) and ev.P > 0


def test_invalid_arguments() -> None:
    with pytest.raises(ValueError, match="excluded volume"):
        ev_hrg(0.15, v=-1.0)
    with pytest.raises(ValueError, match="temperature"):
        ev_hrg(0.0, v=V03)


@pytest.mark.parametrize("v", [0.0, V03])
def test_strangeness_neutrality(v: float) -> None:
    """nS(T, muB, neutral_mu_s) = 0 to 1e-12 nB: the secant stops at steps of 1e-14 (|muS| + |muB|), and
    dnS/dmuS ~ n_strange/T, so the residual is ~1e-14 muB n_strange/T, below 1e-13 nB (measured: 4e-13 at worst)."""
    T, muB = _grid([0.1, 0.2], [0.0, 0.1, 0.8])
    both = neutral_mu_s(np.concatenate((T, T)), np.concatenate((muB, -muB)), v=v)
    muS, neg = both[: T.size], both[T.size:]
    zero = muB == 0
    np.testing.assert_array_equal(muS[zero], 0.0)  # exactly: charge-conjugation symmetry
    assert np.all(muS[~zero] > 0)  # strange baryons (S < 0) are favoured at muB > 0: muS > 0 balances them
    np.testing.assert_allclose(neg, -muS, rtol=1e-12)  # C symmetry: muS(-muB) = -muS(muB)
    state = ev_hrg_neutral(T, muB, v=v)
    np.testing.assert_array_less(np.abs(state.nS[~zero]), 1e-12 * state.nB[~zero])
    ev = ev_hrg(T, muB, muS, v=v)
    np.testing.assert_allclose(state.P, ev.P, rtol=1e-13)


@pytest.mark.parametrize("v", [0.0, V03])
def test_neutral_mu_s_against_quark_value(v: float) -> None:
    """muS/muB grows with T; a free-quark gas has muS = muB/3 (zero strange-quark chemical potential). The HRG
    crosses that value near T = 0.19 GeV (0.29 at 0.18, 0.35 at 0.20 for muB -> 0, r = 0 or 0.3 fm) and goes on
    rising (0.5 at 0.3 GeV: the heavy strange baryons dominate): asserted, muS/muB within 0.06 of 1/3 at
    T = 0.18-0.20 GeV, increasing in T, and between 0 and 1/3 at T <= 0.16 GeV."""
    T = np.array([0.1, 0.13, 0.16, 0.18, 0.19, 0.2])
    ratio = neutral_mu_s(T, 0.02, v=v) / 0.02
    assert np.all(np.diff(ratio) > 0)
    assert np.all(np.abs(ratio[3:] - 1.0 / 3.0) < 0.06)
    assert np.all((ratio[:3] > 0) & (ratio[:3] < 1.0 / 3.0))


def test_warm_starts_and_widths_find_the_same_states() -> None:
    """The searches started from a nearby state (P0, muS0: what the phase-boundary Newton of ieos 01/02 passes on)
    end where the cold starts do, to their tolerances (TOL_P in P, the secant's 1e-14 in muS), with pole masses and
    with widths; the neutral state with widths is neutral (nS below 1e-12 nB) and equals ev_hrg at its muS."""
    T, muB = _grid([0.12, 0.15, 0.18], [0.0, 0.2, 0.7])
    for widths in (False, True):
        cold, mus = neutral_state(T, muB, v=V03, widths=widths)
        near, _ = neutral_state(T * 1.01, muB, v=V03, widths=widths)
        warm, mus_w = neutral_state(T, muB, v=V03, widths=widths, muS0=neutral_mu_s(T * 1.01, muB, v=V03,
                                                                                    widths=widths))
        np.testing.assert_allclose(warm.P, cold.P, rtol=1e-13)
        np.testing.assert_allclose(mus_w, mus, rtol=1e-12, atol=1e-15)
        ev = ev_hrg(T, muB, mus, v=V03, widths=widths)
        np.testing.assert_allclose(ev.P, cold.P, rtol=1e-13)
        np.testing.assert_array_less(np.abs(cold.nS[muB > 0]), 1e-12 * cold.nB[muB > 0])
        again = ev_hrg(T, muB, mus, v=V03, widths=widths, P0=near.P)
        np.testing.assert_allclose(again.P, ev.P, rtol=1e-13)
        np.testing.assert_allclose(again.s, ev.s, rtol=1e-12)
    ratio = neutral_state(T, muB, v=V03, widths=True)[0].P / neutral_state(T, muB, v=V03)[0].P
    assert np.all((ratio > 1.02) & (ratio < 1.1))  # the widths' low-mass tails: about +5% at 150 MeV
