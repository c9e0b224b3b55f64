"""Monte Carlo hadrons of evgen() against the Cooper-Frye distributions they sample (PHYSICS.md 2 and 6).

Every test is seeded; the tolerances are statistical: means within 5 standard errors, chi^2 tests of histograms
against the exact expected bin probabilities with p-value > 1e-3 (bins of expected count < 5 pooled into one).
A static thermal box, dSigma_mu = (V, 0, 0, 0), u = 0, gives E dN/d^3p = V g/(2 pi)^3 E f(E), hence
dN/(pT dpT dphi dy) = V g/(2 pi)^3 m_T cosh(y) f(m_T cosh y) and, integrated over y,
dN/(pT dpT) ~ m_T sum_k eps^(k+1) K_1(k m_T/T) (the Bessel-K1 form; eps = +1 Bose, -1 Fermi, k = 1 Boltzmann).
The species tables are small extracts of the packaged hadron file (pi+, K+, p; rho0 with pi+-), so that high
statistics of the species under test cost little.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy import integrate, special, stats

from spherio_cli.emission.evgen import breit_wigner, evgen
from spherio_cli.emission.setevg import setevg
from spherio_cli.emission.weigpr import number_positive
from spherio_cli.hadrons.thermal import ideal_gas
from spherio_cli.units import HBARC3

from ..helpers.sampling import T0, TAB3, f_eq, mini_table, surface

P_MIN = 1e-3
NSIG = 5.0


def chi2_p(observed, expected):
    """p-value of the chi^2 of counts against expectations (same total), bins with expected < 5 pooled."""
    observed, expected = np.asarray(observed, float), np.asarray(expected, float)
    small = expected < 5.0
    o = np.append(observed[~small], observed[small].sum())
    e = np.append(expected[~small], expected[small].sum())
    if e[-1] < 5.0:  # fold the pooled bin into the largest
        k = int(np.argmax(e[:-1]))
        o[k] += o[-1]
        e[k] += e[-1]
        o, e = o[:-1], e[:-1]
    assert o.size >= 2, "too few populated bins for a chi^2 test"
    return float(stats.chi2.sf(np.sum((o - e) ** 2 / e), o.size - 1))


SPECIES3 = (211, 321, 2212)


def test_box_multiplicities_are_poisson_with_mean_v_neq():
    V, M = 100.0, 3000
    surf = surface((V, 0, 0, 0), n=20)
    y = setevg(surf, TAB3)
    rng = np.random.default_rng(20240601)
    counts = np.zeros((M, len(TAB3)), np.int64)
    for k in range(M):
        h = evgen(surf, TAB3, y, rng)
        counts[k] = [np.sum(h.pdg == p) for p in TAB3.pdg]
    for pdg in SPECIES3:
        i = TAB3.index(pdg)
        mean = 20 * V * float(ideal_gas(TAB3.mass[i], TAB3.g[i], TAB3.stat[i], T0).n)
        c = counts[:, i]
        assert abs(c.mean() - mean) < NSIG * np.sqrt(mean / M), pdg
        # Poisson: variance = mean; Var(s^2) = (mu + 2 mu^2)/M to leading order
        assert abs(c.var(ddof=1) - mean) < NSIG * np.sqrt((mean + 2 * mean * mean) / M), pdg
        # chi^2 of the multiplicity distribution against Poisson(mean)
        kmax = int(mean + 8 * np.sqrt(mean) + 10)
        obs = np.bincount(np.minimum(c, kmax), minlength=kmax + 1)
        pk = stats.poisson.pmf(np.arange(kmax + 1), mean)
        pk[-1] += stats.poisson.sf(kmax, mean)
        assert chi2_p(obs, M * pk) > P_MIN, pdg


def test_box_pt_spectrum_bessel_k1_and_flat_phi():
    surf = surface((4.0e5, 0, 0, 0))
    y = setevg(surf, TAB3)
    h = evgen(surf, TAB3, y, np.random.default_rng(7))
    for pdg in SPECIES3:
        i = TAB3.index(pdg)
        m, stat = float(TAB3.mass[i]), int(TAB3.stat[i])
        sel = h.pdg == pdg
        pt = h.pt[sel]
        nk = 30 if stat != 0 else 1

        def dens(q, m=m, stat=stat, nk=nk):
            mt = np.sqrt(q * q + m * m)
            k = np.arange(1, nk + 1)
            sgn = (1.0 if stat == 1 else -1.0) ** (k + 1)
            return q * mt * np.sum(sgn * special.k1(k * mt / T0))

        edges = np.append(np.linspace(0.0, 2.0, 21), np.inf)
        parts = np.array([integrate.quad(dens, a, b, limit=200)[0] for a, b in itertools.pairwise(edges)])
        obs = np.histogram(np.minimum(pt, 1e9), bins=np.append(edges[:-1], 1e10))[0]
        assert obs.sum() == pt.size
        assert chi2_p(obs, pt.size * parts / parts.sum()) > P_MIN, pdg
        phi = np.arctan2(h.p[sel, 2], h.p[sel, 1])
        obs = np.histogram(phi, bins=np.linspace(-np.pi, np.pi, 17))[0]
        assert chi2_p(obs, np.full(16, pt.size / 16)) > P_MIN, pdg
        # isotropy: the rapidity of a static 3+1D element (cos theta uniform is implied by the pT and y laws)
        assert abs(np.mean(h.p[sel, 3])) < NSIG * np.std(h.p[sel, 3]) / np.sqrt(pt.size)


def _local_rapidity_cdf(m, stat, y):
    """CDF of the rapidity of a static thermal source on the grid y (dN/dy ~ int pT dpT m_T cosh y f)."""
    xg, wg = np.polynomial.legendre.leggauss(200)
    pt = 3.0 * (xg + 1.0)  # [0, 6] GeV
    w = 3.0 * wg
    E = np.sqrt(pt * pt + m * m)[None, :] * np.cosh(y)[:, None]
    g = np.sum(w * pt * E * f_eq(E, stat), axis=1)
    c = integrate.cumulative_trapezoid(g, y, initial=0.0)
    return c / c[-1]


def test_boost_invariant_dndy():
    Y = 3.0
    surf = surface((2.0e5, 0, 0, 0), dim=2)
    y = setevg(surf, TAB3, ywindow=Y)
    h = evgen(surf, TAB3, y, np.random.default_rng(11))
    grid = np.linspace(-12.0, 12.0, 24001)
    edges = np.linspace(-Y - 2.0, Y + 2.0, 41)
    for pdg in SPECIES3:
        i = TAB3.index(pdg)
        m, stat = float(TAB3.mass[i]), int(TAB3.stat[i])
        sel = h.pdg == pdg
        # the yield is that of the window: 2 Y dN/dy, dN/dy = V n_eq per unit eta
        mean = 2 * Y * 2.0e5 * float(ideal_gas(m, TAB3.g[i], stat, T0).n)
        assert abs(sel.sum() - mean) < NSIG * np.sqrt(mean), pdg
        rap = h.rapidity[sel]
        eta = np.arctanh(h.x[sel, 3] / h.x[sel, 0])
        assert np.all(np.abs(eta) <= Y)
        assert np.allclose(h.x[sel, 0] ** 2 - h.x[sel, 3] ** 2, 1.0)
        obs = np.histogram(eta, bins=np.linspace(-Y, Y, 25))[0]
        assert chi2_p(obs, np.full(24, sel.sum() / 24)) > P_MIN, pdg
        # exact dN/dy: the window convolved with the local rapidity distribution G
        G = _local_rapidity_cdf(m, stat, grid)
        H = (np.interp(grid + Y, grid, G) - np.interp(grid - Y, grid, G)) / (2 * Y)  # density in y
        cum = integrate.cumulative_trapezoid(H, grid, initial=0.0)
        prob = np.diff(np.interp(edges, grid, cum))
        obs = np.histogram(rap, bins=edges)[0]
        inside = obs.sum()
        assert chi2_p(obs, inside * prob / prob.sum()) > P_MIN, pdg
        flat = np.abs(edges[:-1] + 0.5 * np.diff(edges)) < Y - 1.0
        if pdg == 2212:  # the proton's exact dN/dy is flat to 2e-3 in |y| < Y - 1: test flatness itself there
            assert np.ptp(prob[flat]) < 2e-3 * prob[flat].mean()
            assert chi2_p(obs[flat], np.full(flat.sum(), obs[flat].sum() / flat.sum())) > P_MIN


@pytest.mark.parametrize("dsigma", [(1.0, 0.0, 0.0, 0.0), (1.2, -1.5, 0.0, 0.0)], ids=["timelike", "spacelike"])
def test_moving_element_matches_cooper_frye_on_a_lattice(dsigma):
    """u^x = 1 (u_T = 1): the sampled (px, py, pz) against max(0, p.dSigma) f(p.u/T)/E integrated over cells."""
    tab = mini_table({211, 2212})
    V = 1.0e6
    ds = V * np.asarray(dsigma)
    surf = surface(ds, u=(1.0, 0.0, 0.0))
    y = setevg(surf, tab)
    h = evgen(surf, tab, y, np.random.default_rng(3))
    u = np.array([np.sqrt(2.0), 1.0, 0.0, 0.0])
    ex = np.linspace(-1.5, 2.5, 17)
    et = np.linspace(-1.2, 1.2, 9)
    sub = 6
    for pdg in (211, 2212):
        i = tab.index(pdg)
        m, g, stat = float(tab.mass[i]), float(tab.g[i]), int(tab.stat[i])
        sel = h.pdg == pdg
        npos = float(number_positive(ds, u, T0, m, g, stat))
        assert np.isclose(y.total[i], npos, rtol=1e-12)
        # cell integrals by the midpoint rule on sub^3 points per cell
        fx = (ex[:-1, None] + np.diff(ex)[:, None] * (np.arange(sub) + 0.5) / sub).ravel()
        ft = (et[:-1, None] + np.diff(et)[:, None] * (np.arange(sub) + 0.5) / sub).ravel()
        px, py, pz = np.meshgrid(fx, ft, ft, indexing="ij")
        E = np.sqrt(px**2 + py**2 + pz**2 + m * m)
        pds = E * ds[0] + px * ds[1] + py * ds[2] + pz * ds[3]
        dens = np.maximum(pds, 0.0) / E * f_eq(E * u[0] - px * u[1], stat)
        vol = np.diff(ex)[0] * np.diff(et)[0] ** 2 / sub**3
        cell = dens.reshape(16, sub, 8, sub, 8, sub).sum(axis=(1, 3, 5)) * vol * g / (2 * np.pi) ** 3 / HBARC3
        expected = np.append(cell.ravel(), npos - cell.sum())
        assert expected[-1] > 0
        idx = np.stack([np.searchsorted(ex, h.p[sel, 1]) - 1, np.searchsorted(et, h.p[sel, 2]) - 1,
                        np.searchsorted(et, h.p[sel, 3]) - 1])
        inside = np.all((idx >= 0) & (idx < np.array([16, 8, 8])[:, None]), axis=0)
        flat = np.ravel_multi_index(idx[:, inside], (16, 8, 8))
        obs = np.append(np.bincount(flat, minlength=16 * 64), np.sum(~inside))
        n = sel.sum()
        assert abs(n - npos) < NSIG * np.sqrt(npos)
        assert chi2_p(obs, n * expected / npos) > P_MIN, pdg
        assert np.any(pds < 0) == (ds[1] ** 2 > ds[0] ** 2)  # the lattice covers the clipped region (spacelike)


def test_breit_wigner_masses_of_the_rho():
    tab = mini_table({113, 211, -211})
    i = tab.index(113)
    m0, g0, thr = float(tab.mass[i]), float(tab.width[i]), float(tab.threshold[i])
    assert np.isclose(thr, 2 * float(tab.mass[tab.index(211)]))
    surf = surface((2.0e6, 0, 0, 0))
    y = setevg(surf, tab)
    st: dict[str, int] = {}
    h = evgen(surf, tab, y, np.random.default_rng(5), stats=st)
    mass = h.mass[h.pdg == 113]
    mmin, mmax = max(thr, m0 - 4 * g0), m0 + 4 * g0
    assert mass.size > 10000
    assert np.all((mass >= mmin) & (mass <= mmax)) and mass.min() >= thr
    assert st["bw_overflow"] == 0
    assert tuple(float(a[i]) for a in breit_wigner(tab)[:2]) == (mmin, mmax)

    def bw(m):
        gam = g0 * np.sqrt(max(m - mmin, 0.0) / (m0 - mmin))
        return gam / ((m - m0) ** 2 + 0.25 * gam * gam)

    mom = [integrate.quad(lambda m, k=k: m**k * bw(m), mmin, mmax, points=[m0], limit=200)[0] for k in range(5)]
    mean = mom[1] / mom[0]
    var = mom[2] / mom[0] - mean**2
    mu4 = (mom[4] - 4 * mean * mom[3] + 6 * mean**2 * mom[2] - 3 * mean**4 * mom[0]) / mom[0]
    n = mass.size
    assert abs(mass.mean() - mean) < NSIG * np.sqrt(var / n)
    assert abs(mass.var(ddof=1) - var) < NSIG * np.sqrt((mu4 - var**2) / n)
    edges = np.linspace(mmin, mmax, 41)
    prob = np.array([integrate.quad(bw, a, b)[0] for a, b in itertools.pairwise(edges)]) / mom[0]
    assert chi2_p(np.histogram(mass, bins=edges)[0], n * prob) > P_MIN
    # the momenta of a resonance follow its drawn mass: on shell
    sel = h.pdg == 113
    assert np.allclose(h.p[sel, 0] ** 2 - np.sum(h.p[sel, 1:] ** 2, axis=1), mass**2, atol=1e-10)
