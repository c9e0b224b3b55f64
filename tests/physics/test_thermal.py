"""Ideal gases (density/peso) and the hadron resonance gas against quadrature, closed forms and thermodynamics."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from scipy import integrate, special

from spherio_cli.hadrons import thermal
from spherio_cli.hadrons.species import load_species
from spherio_cli.hadrons.thermal import BOLTZMANN, BOSE, FERMI, hrg, ideal_gas
from spherio_cli.units import HBARC3

pytestmark = pytest.mark.physics

TEMPS = np.array([0.05, 0.1, 0.15, 0.2, 0.3])
SPECIES = {  # name: (m [GeV], g, stat, chemical potentials [GeV])
    "pion": (0.138, 1, BOSE, None),
    "kaon": (0.494, 1, BOSE, None),
    "proton": (0.938, 2, FERMI, None),
    "Delta(1232)": (1.232, 4, FERMI, None),
    "heavy meson": (2.0, 5, BOSE, None),
    "massless boson": (0.0, 2, BOSE, [-0.5, -0.1, -0.01, -1e-3]),
    "massless fermion": (0.0, 2, FERMI, [-0.5, -0.1, 0.1, 0.5, 1.0]),
}


def _mus(m: float, stat: int, given: list[float] | None) -> np.ndarray:
    if given is not None:
        return np.array(given)
    if stat == BOSE:  # from -0.5 GeV to just below m
        return np.array([-0.5, 0.0, 0.5 * m, 0.9 * m, 0.99 * m])
    return np.array([-0.5, 0.0, 0.5, 0.9, 1.0])  # fermions up to 1 GeV (degenerate where mu > m)


@functools.cache
def _quad(m: float, g: float, stat: int, T: float, mu: float) -> tuple[float, float, float]:
    """n [fm^-3], P, e [GeV/fm^3] by scipy quad of the momentum integrals in p [GeV] (independent of thermal.py)."""

    def f(p: float) -> float:
        a = (math.sqrt(p * p + m * m) - mu) / T
        if stat == BOLTZMANN:
            return math.exp(-a)
        return 1.0 / math.expm1(a) if stat == BOSE else 1.0 / (math.exp(a) + 1.0)

    emax = max(m, mu) + 60.0 * T  # f < e^-60 beyond
    pts = [math.sqrt(emax**2 - m * m)]
    if stat == BOSE and abs(mu) < m:  # Bose pole at p = i sqrt(m^2 - mu^2)
        pc = math.sqrt(m * m - mu * mu)
        pts += [pc / 10, pc, 10 * pc]
    if stat == BOSE and m == 0:
        pts += [abs(mu) / 10, abs(mu), 10 * abs(mu)]
    if stat == FERMI and mu > m:  # Fermi surface
        pf = math.sqrt(mu * mu - m * m)
        pts += [max(pf + k * T, 0.0) for k in (-20, -5, -1, 0, 1, 5)]
    pts = sorted(p for p in set(pts) if 0 < p <= pts[0])
    c = g / (2 * math.pi**2) / HBARC3
    out = []
    def energy(p: float) -> float:
        return math.sqrt(p * p + m * m)

    for w in (lambda p: p * p, lambda p: p**4 / (3 * energy(p)), lambda p: p * p * energy(p)):
        val, _ = integrate.quad(lambda p, w=w: w(p) * f(p), 0.0, pts[-1], points=pts[:-1], limit=400, epsabs=0.0,
                                epsrel=1e-13)
        out.append(c * val)
    return out[0], out[1], out[2]


# ---------------------------------------------------------------------------------------- one species: quadrature


@pytest.mark.parametrize("name", list(SPECIES))
def test_against_quadrature(name: str) -> None:
    m, g, stat, given = SPECIES[name]
    mu = _mus(m, stat, given)
    got = ideal_gas(m, g, stat, TEMPS[:, None], mu[None, :])  # vectorised over the (T, mu) grid
    assert got.P.shape == (len(TEMPS), len(mu))
    for i, T in enumerate(TEMPS):
        for j, u in enumerate(mu):
            ref = _quad(m, g, stat, float(T), float(u))
            for k, q in enumerate("nPe"):
                assert getattr(got, q)[i, j] == pytest.approx(ref[k], rel=1e-10, abs=0), (q, T, u)


def test_boltzmann_limit() -> None:
    T = TEMPS[:, None]
    mu = np.array([-0.3, 0.0, 0.4])[None, :]
    for m, g in ((0.138, 1), (0.938, 2), (2.0, 5)):
        b = ideal_gas(m, g, BOLTZMANN, T, mu)
        np.testing.assert_allclose(b.P, b.n * T, rtol=1e-14, atol=0)
        c = g / (2 * np.pi**2) / HBARC3 * np.exp(mu / T)
        np.testing.assert_allclose(b.n, c * m * m * T * special.kn(2, m / T), rtol=1e-13, atol=0)
        e = c * (3 * m * m * T * T * special.kn(2, m / T) + m**3 * T * special.kn(1, m / T))
        np.testing.assert_allclose(b.e, e, rtol=1e-13, atol=0)
    b0 = ideal_gas(0.0, 3, BOLTZMANN, T, mu)
    np.testing.assert_allclose(b0.n, 3 * T**3 * np.exp(mu / T) / np.pi**2 / HBARC3, rtol=1e-14, atol=0)
    np.testing.assert_allclose(b0.e, 3 * b0.P, rtol=1e-14, atol=0)
    # quantum statistics -> Boltzmann when (m - mu)/T is large: the k = 2 term is below e^-(m - mu)/T of the first
    x = (2.0 - mu) / T
    for stat in (BOSE, FERMI):
        q = ideal_gas(2.0, 5, stat, T, mu)
        b = ideal_gas(2.0, 5, BOLTZMANN, T, mu)
        assert np.all(np.abs(q.P / b.P - 1) <= np.exp(-x))
        visible = np.exp(-x) > 1e-12  # elsewhere the difference is below round-off
        assert np.all(np.sign(q.P - b.P)[visible] == stat)


def test_massless_closed_forms() -> None:
    T = TEMPS
    z3 = 1.2020569031595942
    for stat, c_p, c_n in ((BOSE, 1.0, 1.0), (FERMI, 7 / 8, 3 / 4)):
        r = ideal_gas(0.0, 2, stat, T, 0.0)
        P = c_p * 2 * np.pi**2 * T**4 / 90 / HBARC3
        np.testing.assert_allclose(r.P, P, rtol=1e-12, atol=0)
        np.testing.assert_allclose(r.e, 3 * P, rtol=1e-12, atol=0)
        np.testing.assert_allclose(r.s, 4 * P / T, rtol=1e-12, atol=0)
        np.testing.assert_allclose(r.n, c_n * 2 * z3 * T**3 / np.pi**2 / HBARC3, rtol=1e-12, atol=0)
    # massless pion gas of PHYSICS.md 3.2: P = pi^2 T^4/30
    np.testing.assert_allclose(ideal_gas(0.0, 3, BOSE, T).P, np.pi**2 * T**4 / 30 / HBARC3, rtol=1e-12, atol=0)


def test_massless_fermions_with_antiparticles_closed_form() -> None:
    # particle + antiparticle of a massless fermion, exact at any mu (no series, no quadrature error to hide):
    # P = g (7 pi^2 T^4/360 + mu^2 T^2/12 + mu^4/(24 pi^2)), n_net = dP/dmu = g (mu T^2/6 + mu^3/(6 pi^2))
    T = TEMPS[:, None]
    mu = np.array([0.01, 0.1, 0.3, 0.5, 1.0])[None, :]
    g = 2
    a, b = ideal_gas(0.0, g, FERMI, T, mu), ideal_gas(0.0, g, FERMI, T, -mu)
    P = g * (7 * np.pi**2 * T**4 / 360 + mu**2 * T**2 / 12 + mu**4 / (24 * np.pi**2)) / HBARC3
    n = g * (mu * T**2 / 6 + mu**3 / (6 * np.pi**2)) / HBARC3
    np.testing.assert_allclose(a.P + b.P, P, rtol=1e-12, atol=0)
    np.testing.assert_allclose(a.e + b.e, 3 * P, rtol=1e-12, atol=0)
    np.testing.assert_allclose(a.n - b.n, n, rtol=1e-12, atol=0)


# ---------------------------------------------------------------------------------------- thermodynamic identities


def _steps(m: float, stat: int, T: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """Finite-difference step [GeV]: 1e-4 T, times 1/|x| for large x = (m - mu)/T (P ~ e^-x varies on T/x), and
    times x for bosons near condensation (P is singular at mu = m). Truncation ~ 1e-8 relative, round-off ~ 1e-11."""
    x = np.abs(m - mu) / T
    h = 1e-4 * T / np.maximum(1.0, x)
    if stat == BOSE:
        h = np.where(x > 0, h * np.minimum(1.0, x), h)
    return h


@pytest.mark.parametrize("name", list(SPECIES))
def test_thermodynamic_consistency(name: str) -> None:
    # s = dP/dT and n = dP/dmu by central differences (steps in _steps), to 1e-7 relative
    m, g, stat, given = SPECIES[name]
    T, mu = np.meshgrid(TEMPS, _mus(m, stat, given), indexing="ij")
    h = _steps(m, stat, T, mu)
    r = ideal_gas(m, g, stat, T, mu)
    dPdT = (ideal_gas(m, g, stat, T + h, mu).P - ideal_gas(m, g, stat, T - h, mu).P) / (2 * h)
    dPdmu = (ideal_gas(m, g, stat, T, mu + h).P - ideal_gas(m, g, stat, T, mu - h).P) / (2 * h)
    np.testing.assert_allclose(dPdT, r.s, rtol=1e-7, atol=0)
    np.testing.assert_allclose(dPdmu, r.n, rtol=1e-7, atol=0)
    np.testing.assert_allclose(r.e + r.P, T * r.s + mu * r.n, rtol=1e-12, atol=0)
    if m == 0:  # massless at mu = 0 (closed forms): dP/dT only (a boson cannot go above mu = 0)
        h0 = 1e-4 * TEMPS
        dP = (ideal_gas(0.0, g, stat, TEMPS + h0).P - ideal_gas(0.0, g, stat, TEMPS - h0).P) / (2 * h0)
        np.testing.assert_allclose(dP, ideal_gas(0.0, g, stat, TEMPS).s, rtol=1e-7, atol=0)


# ------------------------------------------------------------------------------------------------ domain, shapes


def test_bose_condensation_is_rejected() -> None:
    with pytest.raises(ValueError, match="Bose condensation: mu >= m"):
        ideal_gas(0.138, 1, BOSE, 0.1, 0.138)
    with pytest.raises(ValueError, match="Bose condensation"):
        ideal_gas(0.138, 1, BOSE, [0.1, 0.2], [0.0, 0.2])
    with pytest.raises(ValueError, match="Bose condensation"):
        ideal_gas(0.0, 2, BOSE, 0.1, 1e-9)
    ideal_gas(0.0, 2, BOSE, 0.1, 0.0)  # the massless gas at mu = 0 is fine
    ideal_gas(0.938, 2, FERMI, 0.1, 2.0)  # fermions have no bound
    with pytest.raises(ValueError, match="Bose condensation"):
        hrg(0.1, muS=0.6)  # kaons
    with pytest.raises(ValueError, match="Bose condensation"):
        hrg(0.1, muQ=0.2)  # pions
    for bad in ({"T": 0.0}, {"T": -0.1}, {"T": np.nan}):
        with pytest.raises(ValueError, match="temperature"):
            ideal_gas(0.1, 1, BOSE, bad["T"], 0.0)
    with pytest.raises(ValueError, match="stat"):
        ideal_gas(0.1, 1, 2, 0.1, 0.0)


def test_shapes() -> None:
    r = ideal_gas(0.938, 2, FERMI, np.full((3, 1), 0.15), np.zeros(4))
    assert all(a.shape == (3, 4) for a in r)
    assert all(np.shape(a) == () for a in ideal_gas(0.138, 1, BOSE, 0.15))
    h = hrg(np.array([0.1, 0.15])[:, None], np.array([0.0, 0.1, 0.2]))
    assert all(a.shape == (2, 3) for a in h)
    # a grid gives what the points give one by one (shared Bessel functions change nothing)
    one = hrg(0.15, 0.2)
    assert h.P[1, 2] == pytest.approx(float(one.P), rel=1e-14)
    assert h.nB[1, 2] == pytest.approx(float(one.nB), rel=1e-14)


# --------------------------------------------------------------------------------------------- hadron resonance gas


def test_hrg_at_150_mev() -> None:
    T = 0.150
    r = hrg(T)
    T4 = T**4 / HBARC3  # GeV/fm^3
    print(f"HRG (pdg-urqmd_v3.3+, pole masses) at T = 150 MeV, mu = 0: P/T^4 = {float(r.P / T4):.4f}, "
          f"e/T^4 = {float(r.e / T4):.4f}, s/T^3 = {float(r.s * HBARC3 / T**3):.4f}, n = {float(r.n):.4f} fm^-3")
    # Loose sanity range only (the precise checks are the quadrature ones): a hadron gas with resonances up to
    # ~2 GeV lies a little below lattice QCD at 150 MeV (HotQCD fit, PHYSICS.md 3.4: P/T^4 = 0.66, e/T^4 ~ 4.1);
    # published HRG curves give P/T^4 ~ 0.6-0.7 and e/T^4 ~ 3.5-4 there.
    assert 0.5 < r.P / T4 < 0.9
    assert 3.0 < r.e / T4 < 4.5
    assert r.nB == 0.0 and r.nS == 0.0 and abs(float(r.nQ)) < 1e-15


@pytest.mark.parametrize(("T", "muB", "muS", "muQ"), [(0.15, 0.0, 0.0, 0.0), (0.14, 0.3, 0.08, -0.02)])
def test_hrg_against_species_quadrature(T: float, muB: float, muS: float, muQ: float) -> None:
    # the HRG sum against an independent sum of scipy quadratures over the hadrons (photon excluded)
    tab = load_species()
    r = hrg(T, muB, muS, muQ)
    ref = dict.fromkeys(("P", "e", "s", "n", "nB", "nS", "nQ"), 0.0)
    for i in np.flatnonzero(tab.hadron):
        mu = tab.B[i] * muB + tab.S[i] * muS + tab.Q[i] * muQ
        n, P, e = _quad(float(tab.mass[i]), float(tab.g[i]), int(tab.stat[i]), T, float(mu))
        for key, val in (("P", P), ("e", e), ("s", (e + P - mu * n) / T), ("n", n), ("nB", tab.B[i] * n),
                         ("nS", tab.S[i] * n), ("nQ", tab.Q[i] * n)):
            ref[key] += val
    for key, val in ref.items():
        assert float(getattr(r, key)) == pytest.approx(val, rel=1e-10, abs=1e-14), key


def test_hrg_euler_relation() -> None:
    # e + P = T s + muB nB + muS nS + muQ nQ, with s summed species by species
    T = np.array([0.08, 0.12, 0.16, 0.2])[:, None]
    muB, muS, muQ = np.array([0.0, 0.2, 0.45])[None, :], 0.1, -0.03
    r = hrg(T, muB, muS, muQ)
    np.testing.assert_allclose(r.e + r.P, T * r.s + muB * r.nB + muS * r.nS + muQ * r.nQ, rtol=1e-12, atol=0)
    assert np.all(np.diff(r.nB, axis=1) > 0)


def test_hrg_widths() -> None:
    # Breit-Wigner widths add the low-mass tails: a few percent more pressure at 150 MeV
    pole, wide = hrg(0.15), hrg(0.15, widths=True)
    assert 0.0 < wide.P / pole.P - 1 < 0.15
    assert 0.0 < wide.e / pole.e - 1 < 0.15
    m, w = thermal.bw_nodes(0.775, 0.149, 0.276)
    assert w.sum() == pytest.approx(1.0, abs=1e-15) and np.all(w > 0) and m.min() > 0.276 and m.max() < 0.775 + 0.6


def test_ideal_gases_is_ideal_gas_for_every_species_at_once() -> None:
    """ideal_gases() (many species in one pass) against ideal_gas() species by species: the whole hadron table, the
    photon (massless, closed form) and a Boltzmann species, at points that use the series, the quadrature (pions at
    mu close to m, fermions with mu > m) and the closed form, to round-off (the same arithmetic per point)."""
    tab = load_species()
    rows = np.flatnonzero(tab.hadron)
    m = np.append(tab.mass[rows], [0.0, 0.5])
    g = np.append(tab.g[rows], [2, 3])
    stat = np.append(tab.stat[rows], [BOSE, BOLTZMANN])
    T = np.array([0.1, 0.12, 0.12, 0.25])
    rng = np.random.default_rng(4)
    mu = rng.uniform(-0.2, 1.0, (T.size, m.size))
    mu = np.where(stat[None, :] == BOSE, np.minimum(mu, 0.999 * m[None, :]), mu)  # no condensation
    mu[:, -2] = 0.0  # the massless boson at mu = 0 (closed form)
    got = thermal.ideal_gases(m, g, stat, T, mu)
    for c in range(m.size):
        want = ideal_gas(m[c], g[c], int(stat[c]), T, mu[:, c])
        for a, b in zip(got, want, strict=True):
            np.testing.assert_allclose(a[:, c], b, rtol=1e-14, atol=0.0)
    with pytest.raises(ValueError, match="Bose condensation"):
        thermal.ideal_gases(m[:1], g[:1], stat[:1], T[:1], np.array([[1.01 * m[0]]]))


def test_hrg_widths_is_the_weighted_sum_over_each_resonances_masses() -> None:
    """hrg(widths=True) averages each resonance inside one Bessel series (the average taken per temperature) and
    falls back to mass-by-mass quadrature where the lightest mass needs it. Against the independent sum of
    ideal_gases() over every resonance's Breit-Wigner nodes: points on a (T, muB, muS) grid and scattered ones with
    an excluded-volume shift mu0, reaching the quadrature (baryon resonances near threshold at muB ~ 1 GeV, T up to
    0.3 GeV), to round-off."""
    tab = load_species()
    T = np.array([0.03, 0.1, 0.15, 0.15, 0.2, 0.3, 0.12, 0.18])
    muB = np.array([0.0, 0.3, 0.0, 0.95, 1.0, 0.6, 1.05, 0.2])
    muS = np.array([0.0, 0.1, 0.0, 0.3, 0.25, 0.2, 0.35, -0.05])
    mu0 = np.array([0.0, -0.02, 0.0, -0.1, -0.2, -0.15, -0.02, 0.0])
    got = hrg(T, muB, muS, table=tab, widths=True, mu0=mu0)
    ref = np.zeros((7, T.size))
    for i in np.flatnonzero(tab.hadron):
        wide = tab.width[i] > 0 and tab.threshold[i] < tab.mass[i]
        m, w = thermal.bw_nodes(float(tab.mass[i]), float(tab.width[i]), float(tab.threshold[i]),
                                thermal.N_YIELD_MASSES) if wide else (
            np.array([tab.mass[i]]), np.array([1.0]))
        mu = tab.B[i] * muB + tab.S[i] * muS + mu0
        th = thermal.ideal_gases(m, np.full(m.size, tab.g[i]), np.full(m.size, tab.stat[i]), T,
                                 np.repeat(mu[:, None], m.size, axis=1))
        n, P, e, s = (a @ w for a in th)
        ref += np.array([P, e, s, n, tab.B[i] * n, tab.S[i] * n, tab.Q[i] * n])
    for name, a, b in zip(got._fields, got, ref, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-13 * np.abs(b).max(), err_msg=name)
    assert np.any(thermal.n_terms(thermal.bw_nodes(1.44, 0.35, 1.078)[0][0] / T - (muB + mu0) / T, FERMI)
                  > thermal.N_MAX)  # N(1440) at threshold: the quadrature branch is reached
