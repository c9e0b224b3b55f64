"""Resonance decays (emission.decays): conservation per vertex, phase space, branching, lifetimes, bookkeeping.

Statistical checks use fixed seeds and bounds of 5 sigma (or chi2 p-values > 1e-4), so that they fail only for a
real bias.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate, stats

from spherio_cli.emission.decays import (
    ZERO_WIDTH_LIFETIME_WIDTH,
    _tables,
    decay_all,
    decay_with_stats,
    feeddown,
    final_state,
)
from spherio_cli.hadrons.species import load_species
from spherio_cli.state import HadronList
from spherio_cli.units import HBARC

SPECIES = load_species()
PI_P, PI_0, PI_M = 211, 111, -211


def _list(pdg, mass, p3, x=None, source=None) -> HadronList:
    pdg = np.asarray(pdg, dtype=np.int64)
    n = pdg.size
    mass = np.broadcast_to(np.asarray(mass, dtype=float), (n,)).copy()
    p3 = np.broadcast_to(np.asarray(p3, dtype=float), (n, 3))
    E = np.sqrt(mass**2 + (p3**2).sum(axis=1))
    x = np.zeros((n, 4)) if x is None else x
    source = np.arange(n) if source is None else source
    return HadronList(pdg, x, np.column_stack([E, p3]), mass, source, np.full(n, -1), np.zeros(n, bool))


def _same(pdg: int, n: int, p3=(0.0, 0.0, 0.0), mass=None) -> HadronList:
    i = SPECIES.index(pdg)
    return _list(np.full(n, pdg), SPECIES.mass[i] if mass is None else mass, p3)


def _all_unstable(n: int, rng: np.random.Generator) -> HadronList:
    """n hadrons of every unstable species at random, masses drawn inside their Breit-Wigner range, momenta
    Gaussian (1 GeV), production points random."""
    tab = _tables(SPECIES)
    uns = np.flatnonzero(~SPECIES.stable)
    i = rng.choice(uns, n)
    hi = SPECIES.mass[i] + 4.0 * SPECIES.width[i]
    mass = np.where(tab.bw[i], tab.low[i] + rng.random(n) * (hi - tab.low[i]), SPECIES.mass[i])
    # masses below every channel's lowest sum would stay undecayed (tested separately): keep the open ones
    lowest = np.array([tab.chan_low[SPECIES.channels(k)].min() for k in range(len(SPECIES))])
    mass = np.maximum(mass, lowest[i] + 1e-3)
    return _list(SPECIES.pdg[i], mass, rng.normal(0.0, 1.0, (n, 3)), x=rng.normal(0.0, 5.0, (n, 4)))


def _rest(p: np.ndarray, parent_p: np.ndarray) -> np.ndarray:
    """Boost 4-momenta p (rows) into the rest frame of parent_p (rows)."""
    M = np.sqrt(parent_p[:, 0] ** 2 - (parent_p[:, 1:] ** 2).sum(axis=1))
    gam = parent_p[:, 0] / M
    bg = -parent_p[:, 1:] / M[:, None]
    bp = (bg * p[:, 1:]).sum(axis=1)
    f = bp / (gam + 1.0) + p[:, 0]
    return np.column_stack([gam * p[:, 0] + bp, p[:, 1:] + bg * f[:, None]])


def _children(h: HadronList) -> list[np.ndarray]:
    order = np.argsort(h.parent, kind="stable")
    par = h.parent[order]
    out = [np.zeros(0, np.int64)] * len(h)
    starts = np.searchsorted(par, np.arange(len(h)))
    ends = np.searchsorted(par, np.arange(len(h)), side="right")
    for r in np.flatnonzero(ends > starts):
        out[r] = order[starts[r]:ends[r]]
    return out


@pytest.fixture(scope="module")
def big() -> tuple[HadronList, HadronList, object]:
    rng = np.random.default_rng(2024)
    h = _all_unstable(20000, rng)
    out, st = decay_with_stats(h, SPECIES, rng)
    return h, out, st


def test_conservation_per_vertex(big):
    h, out, st = big
    assert st.no_channel == 0 and st.unfinished == 0 and st.decays > len(h)
    dau = np.flatnonzero(out.parent >= 0)
    tot = np.zeros((len(out), 4))
    np.add.at(tot, out.parent[dau], out.p[dau])
    dec = out.decayed
    assert np.abs(tot[dec] - out.p[dec]).max() < 1e-10
    assert (np.abs(tot[dec] - out.p[dec]) / out.p[dec, :1]).max() < 1e-12
    rows = np.array([SPECIES.index(int(c)) for c in out.pdg])
    for charge in (SPECIES.B, SPECIES.S, SPECIES.Q):
        q = charge[rows]
        qsum = np.zeros(len(out), np.int64)
        np.add.at(qsum, out.parent[dau], q[dau])
        assert np.array_equal(qsum[dec], q[dec])
    nd = np.bincount(out.parent[dau], minlength=len(out))
    assert np.all(nd[dec] >= 2) and np.all(nd[~dec] == 0)


def test_daughter_masses_as_sampled(big):
    _, out, _ = big
    tab = _tables(SPECIES)
    m2 = out.p[:, 0] ** 2 - (out.p[:, 1:] ** 2).sum(axis=1)
    assert np.all(np.abs(m2 - out.mass**2) <= 1e-12 * out.p[:, 0] ** 2 + 1e-15)
    rows = np.array([SPECIES.index(int(c)) for c in out.pdg])
    d = out.parent >= 0
    fixed = d & ~tab.bw[rows]
    assert np.array_equal(out.mass[fixed], SPECIES.mass[rows[fixed]])
    res = d & tab.bw[rows]
    assert res.sum() > 1000
    assert np.all(out.mass[res] >= tab.low[rows[res]] - 1e-12)
    assert np.all(out.mass[res] <= SPECIES.mass[rows[res]] + 4 * SPECIES.width[rows[res]] + 1e-12)
    assert np.unique(out.mass[res]).size > 0.9 * res.sum()  # drawn, not pole masses


def test_final_state_stable_and_chains(big):
    h, out, _ = big
    rows = np.array([SPECIES.index(int(c)) for c in out.pdg])
    assert np.all(SPECIES.stable[rows[~out.decayed]])
    assert np.all(~SPECIES.stable[rows[out.decayed]])
    fin = final_state(out)
    assert len(fin) == np.count_nonzero(~out.decayed) and np.all(~fin.decayed)
    # parents come before their daughters, the chain ends at a primordial row, source inherited
    assert np.all(out.parent[: len(h)] == -1)
    d = np.flatnonzero(out.parent >= 0)
    assert d.min() == len(h) and np.all(out.parent[d] < d)
    root = np.arange(len(out))
    for _ in range(20):
        root = np.where(out.parent[root] >= 0, out.parent[root], root)
    assert np.all(out.parent[root] == -1) and np.all(root < len(h))
    assert np.array_equal(out.source, h.source[root])
    # the input rows unchanged but for the flag
    assert np.array_equal(out.p[: len(h)], h.p) and np.array_equal(out.x[: len(h)], h.x)
    assert np.array_equal(out.pdg[: len(h)], h.pdg) and np.all(out.decayed[: len(h)])


def test_daughters_of_one_decay_consecutive_and_at_the_decay_point(big):
    _, out, _ = big
    for r, ch in enumerate(_children(out)):
        if ch.size:
            assert np.array_equal(ch, np.arange(ch[0], ch[0] + ch.size))
            assert np.all(out.x[ch] == out.x[ch[0]])
        if r > 3000:
            break
    d = np.flatnonzero(out.parent >= 0)
    par = out.parent[d]
    dx = out.x[d] - out.x[par]
    v = out.p[par] / out.mass[par, None]
    tau = dx[:, 0] / v[:, 0]
    assert np.all(tau >= 0)
    np.testing.assert_allclose(dx[:, 1:], v[:, 1:] * tau[:, None], rtol=1e-9, atol=1e-9)


def test_reproducible():
    h = _all_unstable(500, np.random.default_rng(5))
    a = decay_all(h, SPECIES, np.random.default_rng(11))
    b = decay_all(h, SPECIES, np.random.default_rng(11))
    c = decay_all(h, SPECIES, np.random.default_rng(12))
    for k, v in a.arrays().items():
        np.testing.assert_array_equal(v, b.arrays()[k])
    assert len(a) != len(c) or not np.array_equal(a.p, c.p)


def test_two_body_isotropic():
    n = 40000
    h = _same(113, n, p3=(3.0, -1.0, 5.0))  # rho0 -> pi+ pi-, boosted
    out = decay_all(h, SPECIES, np.random.default_rng(1))
    d = np.flatnonzero(out.pdg == PI_P)
    par = out.parent[d]
    q = _rest(out.p[d], out.p[par])
    m = out.mass[par]
    np.testing.assert_allclose(q[:, 0], m / 2.0, rtol=1e-12)  # equal masses: E* = M/2, exact p*
    pstar = np.sqrt((q[:, 1:] ** 2).sum(axis=1))
    np.testing.assert_allclose(pstar, np.sqrt(m**2 / 4 - 0.138**2), rtol=1e-9)
    axis = h.p[0, 1:] / np.linalg.norm(h.p[0, 1:])
    for c in (q[:, 3] / pstar, q[:, 1:] @ axis / pstar):
        counts = np.histogram(c, bins=20, range=(-1, 1))[0]
        assert stats.chisquare(counts).pvalue > 1e-4
    phi = np.arctan2(q[:, 2], q[:, 1])
    assert stats.chisquare(np.histogram(phi, bins=20, range=(-np.pi, np.pi))[0]).pvalue > 1e-4


def test_three_body_dalitz_uniform():
    n = 60000
    out = decay_all(_same(223, n), SPECIES, np.random.default_rng(3))  # omega at 0.782 GeV
    ch = [c for c in _children(out)[:n]]
    three = np.array([c for c in ch if c.size == 3])
    pdgs = out.pdg[three]
    assert np.all(pdgs == [PI_P, PI_0, PI_M])
    M, m = SPECIES.mass[SPECIES.index(223)], 0.138
    p1, p2, p3 = out.p[three[:, 0]], out.p[three[:, 1]], out.p[three[:, 2]]

    def inv2(a, b):
        s = a + b
        return s[:, 0] ** 2 - (s[:, 1:] ** 2).sum(axis=1)

    s12, s23 = inv2(p1, p2), inv2(p2, p3)
    lo, hi = (2 * m) ** 2, (M - m) ** 2
    # the allowed s23 range at s12 (equal masses m)
    e2 = np.sqrt(s12) / 2
    e3 = (M**2 - s12 - m**2) / (2 * np.sqrt(s12))
    k2, k3 = np.sqrt(np.maximum(e2**2 - m**2, 0)), np.sqrt(np.maximum(e3**2 - m**2, 0))
    s23_min, s23_max = (e2 + e3) ** 2 - (k2 + k3) ** 2, (e2 + e3) ** 2 - (k2 - k3) ** 2
    assert np.all(s23 >= s23_min - 1e-9) and np.all(s23 <= s23_max + 1e-9)
    t = (s23 - s23_min) / (s23_max - s23_min)
    # uniform Dalitz density: s23 uniform within its range at each s12 ...
    for sel in (s12 < np.median(s12), s12 >= np.median(s12)):
        assert stats.chisquare(np.histogram(t[sel], bins=15, range=(0, 1))[0]).pvalue > 1e-4
    # ... and the s12 projection proportional to the length of that range
    edges = np.linspace(lo, hi, 16)
    fine = np.linspace(lo, hi, 200001)
    e2f, e3f = np.sqrt(fine) / 2, (M**2 - fine - m**2) / (2 * np.sqrt(fine))
    lenf = 4 * np.sqrt(np.maximum(e2f**2 - m**2, 0)) * np.sqrt(np.maximum(e3f**2 - m**2, 0))
    cum = np.concatenate(([0], np.cumsum(0.5 * (lenf[1:] + lenf[:-1]))))
    expected = np.diff(np.interp(edges, fine, cum))
    counts = np.histogram(s12, bins=edges)[0]
    assert stats.chisquare(counts, expected / expected.sum() * counts.sum()).pvalue > 1e-4


def test_four_body_conserves_and_fills_phase_space():
    # a channel of 4 daughters: pick the first species with one, at its pole mass + its width if open
    tab = _tables(SPECIES)
    j = int(np.flatnonzero(SPECIES.n_body == 4)[0])
    sp = int(np.searchsorted(SPECIES.decay_start, j, side="right") - 1)
    mass = max(SPECIES.mass[sp], tab.chan_low[j] + 0.2)
    out = decay_all(_same(int(SPECIES.pdg[sp]), 3000, p3=(0.5, 0.5, 2.0), mass=mass), SPECIES,
                    np.random.default_rng(8))
    four = [c for c in _children(out)[:3000] if c.size == 4]
    assert len(four) > 0
    for c in four[:200]:
        np.testing.assert_allclose(out.p[c].sum(axis=0), out.p[out.parent[c[0]]], rtol=0, atol=1e-12)


@pytest.mark.parametrize(("pdg", "mass"), [(221, None), (323, None), (9010221, 0.95)])
def test_branching_fractions(pdg, mass):
    n = 40000
    i = SPECIES.index(pdg)
    M = SPECIES.mass[i] if mass is None else mass
    out = decay_all(_same(pdg, n, p3=(0.3, 0.0, 1.0), mass=M), SPECIES, np.random.default_rng(pdg % 97),
                    max_generations=1)
    sl = SPECIES.channels(i)
    tab = _tables(SPECIES)
    br = np.where(tab.chan_low[sl] < M, SPECIES.branching[sl], 0.0)
    br = br / br.sum()
    keys = [tuple(sorted(SPECIES.daughters[j, : SPECIES.n_body[j]])) for j in range(sl.start, sl.stop)]
    seen: dict[tuple, int] = {}
    for c in _children(out)[:n]:
        k = tuple(sorted(out.pdg[c]))
        seen[k] = seen.get(k, 0) + 1
    assert set(seen) <= set(keys)
    for k, b in zip(keys, br, strict=True):
        got = seen.get(k, 0)
        sigma = np.sqrt(n * b * (1 - b)) + 1e-9
        assert abs(got - n * b) <= 5 * sigma, (k, got, n * b)
    if mass is not None:
        assert seen.get((-321, 321), 0) == 0 and len(seen) == 2  # the K Kbar channels closed at 0.95 GeV


def test_decay_length_mean_is_gamma_beta_c_tau():
    n = 40000
    pz = 2.0
    for pdg in (113, 323):  # rho0 (tau0 = 1.3 fm) and K*+ (3.9 fm)
        i = SPECIES.index(pdg)
        m = SPECIES.mass[i]
        out = decay_all(_same(pdg, n, p3=(0.0, 0.0, pz)), SPECIES, np.random.default_rng(4), max_generations=1)
        first = np.flatnonzero(out.parent >= 0)
        first = first[np.r_[True, out.parent[first][1:] != out.parent[first][:-1]]]  # one daughter per decay
        L = np.linalg.norm(out.x[first, 1:] - out.x[out.parent[first], 1:], axis=1)
        t = out.x[first, 0] - out.x[out.parent[first], 0]
        ctau = HBARC / SPECIES.width[i]
        mean = pz / m * ctau
        assert abs(L.mean() - mean) < 5 * mean / np.sqrt(first.size)
        assert abs(L.std() - mean) < 0.05 * mean  # exponential
        np.testing.assert_allclose(t, L * np.hypot(m, pz) / pz, rtol=1e-12)


def test_zero_width_unstable_decay_with_pdg_lifetime():
    out = decay_all(_same(221, 2000, p3=(0.0, 0.0, 1.0)), SPECIES, np.random.default_rng(6))
    d = out.parent >= 0
    L = np.abs(out.x[d, 3] - out.x[out.parent[d], 3])
    mean = 1.0 / SPECIES.mass[SPECIES.index(221)] * HBARC / ZERO_WIDTH_LIFETIME_WIDTH[221]
    assert 0.8 * mean < L.mean() < 1.2 * mean


def test_no_open_channel_keeps_the_hadron_and_counts_it():
    h = _list([9010221, 113, 2212], [0.2, 0.769, 0.938], (0.0, 0.0, 0.5))  # f0(980) below 2 m_pi, a rho, a proton
    out, st = decay_with_stats(h, SPECIES, np.random.default_rng(0))
    assert st.no_channel == 1 and st.decays == 1 and st.unfinished == 0
    assert list(out.decayed) == [False, True, False, False, False]
    assert len(final_state(out)) == 4


def test_generations_limit_and_edge_cases():
    h = _same(331, 200)  # eta' -> eta pi pi -> eta decays again
    out, st = decay_with_stats(h, SPECIES, np.random.default_rng(9), max_generations=1)
    assert st.generations == 1 and st.unfinished > 0
    rows = np.array([SPECIES.index(int(c)) for c in out.pdg])
    assert np.count_nonzero(~out.decayed & ~SPECIES.stable[rows]) == st.unfinished
    empty = decay_all(HadronList.empty(), SPECIES, np.random.default_rng(0))
    assert len(empty) == 0
    stable = _same(211, 10)
    out = decay_all(stable, SPECIES, np.random.default_rng(0))
    np.testing.assert_array_equal(out.p, stable.p)
    with pytest.raises(ValueError, match="not in the species table"):
        decay_all(_list([999999], [1.0], (0.0, 0.0, 0.0)), SPECIES, np.random.default_rng(0))


@pytest.mark.parametrize("M", [2.5, 1.0])
def test_resonance_daughter_mass_breit_wigner(M):
    """rho0 daughters of a 2-body channel (rho0 + a stable hadron): their masses follow frzout's Breit-Wigner
    (thermal.bw_nodes), truncated at M - the other daughter's mass (M = 1 GeV cuts the rho's range)."""
    rho = SPECIES.index(113)
    j = next(j for j in range(len(SPECIES.branching)) if SPECIES.n_body[j] == 2 and SPECIES.daughters[j, 0] == 113
             and SPECIES.stable[SPECIES.index(int(SPECIES.daughters[j, 1]))])
    sp = int(np.searchsorted(SPECIES.decay_start, j, side="right") - 1)
    other = SPECIES.mass[SPECIES.index(int(SPECIES.daughters[j, 1]))]
    out = decay_all(_same(int(SPECIES.pdg[sp]), 30000, mass=M), SPECIES, np.random.default_rng(21),
                    max_generations=1)
    ch = _children(out)[:30000]
    m = np.array([out.mass[c[0]] for c in ch if c.size == 2 and out.pdg[c[0]] == 113 and
                  out.mass[c[1]] == other])
    assert m.size > 2000
    m0, g, thr = SPECIES.mass[rho], SPECIES.width[rho], SPECIES.threshold[rho]
    lo, hi = max(thr, m0 - 4 * g), min(m0 + 4 * g, M - other)
    assert m.min() >= lo and m.max() <= hi

    def dens(x):
        gam = g * np.sqrt(max(x - lo, 0.0) / (m0 - lo))
        return gam / ((x - m0) ** 2 + gam * gam / 4)

    norm = integrate.quad(dens, lo, hi, points=[m0], limit=200)[0]
    grid = np.linspace(lo, hi, 400)
    cdf = np.array([integrate.quad(dens, lo, b, points=[m0] if b > m0 else None, limit=200)[0] for b in grid])
    assert stats.kstest(m, lambda x: np.interp(x, grid, cdf / norm)).pvalue > 1e-4


def test_feeddown_is_the_mean_of_the_decays():
    """feeddown() against the decay kernel: N = 1500 hadrons of every unstable species at rest, with the masses of
    their Breit-Wigner (inverse CDF of the decay tables, the distribution evgen() samples), decayed; the mean count
    of each stable hadron per primordial agrees with b within 5 standard errors, the error from the sample variance
    with a Poisson floor b/N for channels too rare to be seen in N decays (b = 8e-4: 1.2 expected)."""
    rng = np.random.default_rng(11)
    tab = _tables(SPECIES)
    fd = feeddown(SPECIES)
    n = 1500
    rows = np.flatnonzero(SPECIES.hadron & ~SPECIES.stable)
    sp = np.repeat(rows, n)
    mass = tab.mass[sp].copy()
    for j in np.flatnonzero(tab.bw[rows]):
        r = rows[j]
        mass[j * n:(j + 1) * n] = tab.bw_m0[r] + 0.5 * tab.bw_g[r] * np.tan(np.interp(rng.random(n), tab.bw_cdf[r],
                                                                                       tab.bw_phi[r]))
    full = decay_all(_list(SPECIES.pdg[sp], mass, (0.0, 0.0, 0.0)), SPECIES, rng)
    root = np.arange(len(full))  # each row's primordial ancestor
    while np.any(full.parent[root] >= 0):
        root = np.where(full.parent[root] >= 0, full.parent[root], root)
    column = {int(SPECIES.pdg[k]): c for c, k in enumerate(fd.stable)}
    fin = np.flatnonzero(~full.decayed)
    cols = np.array([column.get(int(q), -1) for q in full.pdg[fin]])
    counts = np.zeros((sp.size, fd.stable.size))
    np.add.at(counts, (root[fin][cols >= 0], cols[cols >= 0]), 1.0)
    counts = counts.reshape(rows.size, n, -1)
    b = fd.b[rows]
    err = np.sqrt(np.maximum(counts.var(axis=1, ddof=1), b) / n)
    assert np.all(np.abs(counts.mean(axis=1) - b) < 5.0 * err + 1e-12)
    assert np.all(fd.b[fd.stable] == np.eye(fd.stable.size))


def test_feeddown_conserves_the_charges_up_to_the_hadrons_left_undecayed():
    """Every channel conserves B, S, Q: b @ X = X_i, except for the share of a species' masses at which no
    channel is open (the hadron stays undecayed, decays.py notes), below 1% for every species of the table."""
    fd = feeddown(SPECIES)
    had = SPECIES.hadron
    for name in ("B", "S", "Q"):
        x = np.asarray(getattr(SPECIES, name), dtype=float)
        assert np.all(np.abs(fd.b[had] @ x[fd.stable] - x[had]) < 1e-2), name


def test_the_feeddown_table_of_the_packaged_species_is_cached_on_disk(tmp_path, monkeypatch):
    """The packaged table's feed-down is stored once in the cache of built tables and read back the same, array for
    array; a damaged file is rebuilt."""
    from spherio_cli.emission import decays

    monkeypatch.setenv("SPHERIO_CACHE", str(tmp_path))
    decays.feeddown.cache_clear()
    try:
        first = decays.feeddown(SPECIES)  # built and stored
        (stored,) = tmp_path.glob("feeddown-*.npz")
        decays.feeddown.cache_clear()
        again = decays.feeddown(SPECIES)  # read
        want = decays.mean_feeddown(SPECIES)
        for fd in (first, again):
            np.testing.assert_array_equal(fd.b, want.b)
            np.testing.assert_array_equal(fd.stable, want.stable)
        stored.write_bytes(stored.read_bytes()[:100])  # cut short
        decays.feeddown.cache_clear()
        np.testing.assert_array_equal(decays.feeddown(SPECIES).b, want.b)
    finally:
        decays.feeddown.cache_clear()


@pytest.mark.parametrize("path", [None, "smash"], ids=["packaged", "smash"])
def test_every_mass_the_sampler_draws_has_an_open_channel(path):
    """The lowest mass evgen and the decays draw for a resonance, max(threshold, m0 - 4 widths), opens a channel:
    the table's threshold counts each daughter at the lower end of its own Breit-Wigner, where the decays cut it
    (before, b1(1235) at 0.66 GeV had omega pi and eta rho closed, omega being cut at m0 - 4 widths, and stayed in
    the final state; SMASH's K*0(1430) and h_c too)."""
    from spherio_cli.hadrons.table import BW_WIDTHS
    from tests.helpers.paths import ROOT

    sp = SPECIES if path is None else load_species(ROOT / "tests" / "data" / "smash")
    rows = np.flatnonzero(~sp.stable & sp.hadron & (sp.width > 0) & (sp.threshold < sp.mass))
    lowest = np.maximum(sp.threshold[rows], sp.mass[rows] - BW_WIDTHS * sp.width[rows])
    h = _list(np.repeat(sp.pdg[rows], 20), np.repeat(lowest * (1 + 1e-9), 20), (0.0, 0.0, 0.3))
    out, st = decay_with_stats(h, sp, np.random.default_rng(5))
    assert st.no_channel == 0 and st.unfinished == 0 and rows.size > 100
    assert sp.stable[[sp.index(int(c)) for c in final_state(out).pdg]].all()
