"""Resonance decays of the emitted hadrons (beyond SPheRIO, which stopped at the primordial hadrons).

:func:`decay_all` lets every hadron that the species table does not call stable (:attr:`SpeciesTable.stable`)
decay, generation after generation, until only stable hadrons are left. The decayed rows stay in the list with
``decayed = True``; their daughters are appended after all rows of the previous generation, the daughters of one
decay consecutive and in the order of the table's channel, with ``parent`` = the row of the decayed hadron and
``source`` inherited from it. :func:`final_state` is ``hadrons.final``.

Physics (decisions, each pinned by ``tests/unit/emission/test_decays.py``):

* Channel. Drawn with the table's branching ratios among the *open* channels, renormalised: a channel is open when
  the parent's mass (its ``mass`` column, the mass the sampler drew) exceeds the sum of its daughters' lowest
  masses (below). A hadron with no open channel (its mass at or below every channel's lowest sum; this cannot
  happen to a mass drawn above the table's ``threshold`` from the same Breit-Wigner) is kept undecayed
  (``decayed = False``) and counted in :attr:`DecayStats.no_channel`.
* Daughter masses. A stable daughter, or one of zero width (eta, Sigma0), or one whose ``threshold`` is not below
  its pole mass, gets its pole mass. Any other daughter (a resonance) gets a mass from the Breit-Wigner the
  thermal module and the sampler use (frzout's, :func:`spherio_cli.hadrons.thermal.bw_nodes`):
  P(m) ~ Gamma(m)/((m - m0)^2 + Gamma(m)^2/4), Gamma(m) = Gamma0 sqrt((m - m_min)/(m0 - m_min)) on
  [m_min, m0 + 4 Gamma0], m_min = max(threshold, m0 - 4 Gamma0), truncated above to the phase space left by the
  other daughters: m <= M - sum of the other daughters' lowest masses (m_min, or the pole mass of a fixed-mass
  daughter); with several resonance daughters, the set is redrawn until the masses add up to less than M. The
  distribution is the plain (truncated) Breit-Wigner: it is not weighted by the two-body momentum. It is drawn by
  inverting its cumulative distribution tabulated on N_BW = 513 nodes uniform in phi (m = m0 + Gamma0/2 tan phi),
  linear between nodes (exact to that table's resolution; per-species tables are built once per SpeciesTable).
* Kinematics in the parent's rest frame. Two bodies: back to back, isotropic, with the exact two-body momentum and
  energies E1 = (M^2 + m1^2 - m2^2)/(2M), E2 = M - E1. Three or more bodies: the Raubold-Lynch (GENBOD) method,
  intermediate invariant masses uniform in order, accepted with probability w/w_max, w = prod of the successive
  two-body momenta (w_max the usual bound of ROOT's TGenPhaseSpace): this is pure phase space (a uniform Dalitz
  plot for three bodies), without matrix element. Every step is exact two-body kinematics, so the daughters'
  4-momenta add up to the parent's to round-off, and each daughter is on its sampled mass shell to round-off.
  The rest-frame momenta are boosted with gamma = E/M, gamma*beta = p/M (E, p: the parent's stored 4-momentum, M:
  its ``mass``): the daughters add up to the stored (E, p) exactly up to round-off.
* Decay point. Proper time tau drawn from exp(-tau/tau0), tau0 = hbar c / Gamma0 [fm/c] with Gamma0 the table's
  (pole) width; decay point = production point + (p/M) tau (so t advances by gamma tau, the distance is
  gamma beta c tau). Two unstable species have width 0 in the table (eta 221 and Sigma0 3212, electromagnetic
  decays): their lifetimes use :data:`ZERO_WIDTH_LIFETIME_WIDTH` (PDG widths; they still decay, far outside the
  fireball); any other unstable species of zero width decays at its production point (tau = 0).
* Generations. At most ``max_generations`` rounds; a hadron still unstable and undecayed after them is left
  undecayed and counted in :attr:`DecayStats.unfinished` (the shipped table needs at most 4 generations).

Charges B, S, Q are conserved by construction (each channel of the shipped table conserves them; the tests check
every decay). All kinematics runs in numba kernels, one call per generation over all of its decaying hadrons, with
the random numbers drawn from the numpy Generator passed in (numba draws from it directly): the same seed and input
give the same output.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from numba import njit

from ..hadrons.species import MAX_DAUGHTERS, SpeciesTable
from ..hadrons.table import BW_WIDTHS
from ..state import HadronList
from ..units import HBARC

N_BW = 513
"""Nodes of the tabulated Breit-Wigner cumulative distributions."""

ZERO_WIDTH_LIFETIME_WIDTH = {221: 1.31e-6, 3212: 8.9e-6}
"""Widths [GeV] for the lifetimes of the unstable species of zero table width (by |pdg|): PDG eta (1.31 keV) and
Sigma0 (tau = 7.4e-20 s)."""

_MAX_MASS_TRIES = 1000


@dataclass(frozen=True)
class DecayStats:
    """What :func:`decay_with_stats` did: ``decays`` (hadrons decayed), ``daughters`` (rows appended),
    ``generations`` (rounds run), ``no_channel`` (rows kept undecayed because no channel is open at their mass),
    ``unfinished`` (unstable rows still undecayed after ``max_generations``)."""

    decays: int
    daughters: int
    generations: int
    no_channel: int
    unfinished: int


@dataclass(frozen=True)
class _Tables:
    sorted_pdg: np.ndarray
    sorted_row: np.ndarray
    stable: np.ndarray
    mass: np.ndarray
    life_width: np.ndarray
    low: np.ndarray  # lowest mass of a daughter of this species
    bw: np.ndarray  # bool: mass drawn from the Breit-Wigner
    bw_m0: np.ndarray
    bw_g: np.ndarray
    bw_phi: np.ndarray  # (n, N_BW)
    bw_cdf: np.ndarray  # (n, N_BW)
    decay_start: np.ndarray
    decay_count: np.ndarray
    branching: np.ndarray
    n_body: np.ndarray
    chan_sp: np.ndarray  # (n_channels, MAX_DAUGHTERS) species rows of the daughters, -1 unused
    chan_low: np.ndarray  # sum of the daughters' lowest masses


def _bw_table(m0: float, width: float, mmin: float) -> tuple[np.ndarray, np.ndarray]:
    """phi nodes and the normalised cumulative distribution of frzout's Breit-Wigner (module notes) in phi."""
    mmax = m0 + BW_WIDTHS * width
    a, b = np.arctan(2.0 * (mmin - m0) / width), np.arctan(2.0 * (mmax - m0) / width)
    phi = np.linspace(a, b, N_BW)
    m = m0 + 0.5 * width * np.tan(phi)
    gam = width * np.sqrt(np.maximum(m - mmin, 0.0) / (m0 - mmin))
    d2 = (m - m0) ** 2
    dens = gam / (d2 + 0.25 * gam * gam) * (d2 + 0.25 * width * width)  # P(m) dm/dphi up to a constant
    cdf = np.concatenate(([0.0], np.cumsum(0.5 * (dens[1:] + dens[:-1]))))
    return phi, cdf / cdf[-1]


@functools.lru_cache(maxsize=8)
def _tables(species: SpeciesTable) -> _Tables:
    n = len(species)
    order = np.argsort(species.pdg, kind="stable")
    index = {int(p): i for i, p in enumerate(species.pdg)}
    stable = np.asarray(species.stable, dtype=bool)
    mass = np.asarray(species.mass, dtype=np.float64)
    width = np.asarray(species.width, dtype=np.float64)
    thr = np.asarray(species.threshold, dtype=np.float64)
    bw = (~stable) & (width > 0) & (thr < mass)
    low = np.asarray(species.lowest, dtype=np.float64)
    bw_phi = np.zeros((n, N_BW))
    bw_cdf = np.zeros((n, N_BW))
    for i in np.flatnonzero(bw):
        bw_phi[i], bw_cdf[i] = _bw_table(mass[i], width[i], low[i])
    life = width.copy()
    for i in np.flatnonzero((~stable) & (width == 0)):
        life[i] = ZERO_WIDTH_LIFETIME_WIDTH.get(abs(int(species.pdg[i])), 0.0)
    nch = len(species.branching)
    chan_sp = np.full((nch, MAX_DAUGHTERS), -1, dtype=np.int64)
    for j in range(nch):
        for d in range(int(species.n_body[j])):
            chan_sp[j, d] = index[int(species.daughters[j, d])]
    chan_low = np.where(chan_sp >= 0, low[np.maximum(chan_sp, 0)], 0.0).sum(axis=1)
    return _Tables(
        sorted_pdg=np.ascontiguousarray(species.pdg[order]), sorted_row=order.astype(np.int64), stable=stable,
        mass=mass, life_width=life, low=low, bw=bw, bw_m0=mass, bw_g=width, bw_phi=bw_phi, bw_cdf=bw_cdf,
        decay_start=np.asarray(species.decay_start, dtype=np.int64),
        decay_count=np.asarray(species.decay_count, dtype=np.int64),
        branching=np.asarray(species.branching, dtype=np.float64),
        n_body=np.asarray(species.n_body, dtype=np.int64), chan_sp=chan_sp, chan_low=chan_low)


# ------------------------------------------------------------------------------------------------ numba kernels


@njit(cache=True)
def _pdk(a: float, b: float, c: float) -> float:
    """Momentum of b (and c) in the rest frame of a two-body decay a -> b c."""
    x = (a * a - (b + c) * (b + c)) * (a * a - (b - c) * (b - c))
    return np.sqrt(x) / (2.0 * a) if x > 0.0 else 0.0


@njit(cache=True)
def _sample_bw(s, hi, m0, g, phi, cdf, rng):
    """A mass of species s from its tabulated Breit-Wigner, truncated to m <= hi."""
    nodes = phi.shape[1]
    a = phi[s, 0]
    b = phi[s, nodes - 1]
    ph_hi = np.arctan(2.0 * (hi - m0[s]) / g[s])
    if ph_hi >= b:
        c_hi = 1.0
    elif ph_hi <= a:
        return m0[s] + 0.5 * g[s] * np.tan(a)
    else:
        t = (ph_hi - a) / (b - a) * (nodes - 1)
        k = min(int(t), nodes - 2)
        c_hi = cdf[s, k] + (t - k) * (cdf[s, k + 1] - cdf[s, k])
    u = rng.random() * c_hi
    k = np.searchsorted(cdf[s], u, side="right") - 1
    k = min(max(k, 0), nodes - 2)
    dc = cdf[s, k + 1] - cdf[s, k]
    f = (u - cdf[s, k]) / dc if dc > 0.0 else 0.0
    ph = phi[s, k] + f * (phi[s, k + 1] - phi[s, k])
    m = m0[s] + 0.5 * g[s] * np.tan(ph)
    lo = m0[s] + 0.5 * g[s] * np.tan(a)
    return min(max(m, lo), hi)


@njit(cache=True)
def _boost(v, bx, by, bz, gam):
    """Boost 4-vector v (in place) by gamma*beta = (bx, by, bz), gamma = gam."""
    bp = bx * v[1] + by * v[2] + bz * v[3]
    f = bp / (gam + 1.0) + v[0]
    v[1] += bx * f
    v[2] += by * f
    v[3] += bz * f
    v[0] = gam * v[0] + bp


@njit(cache=True)
def _direction(rng):
    c = 2.0 * rng.random() - 1.0
    ph = 2.0 * np.pi * rng.random()
    s = np.sqrt(max(0.0, 1.0 - c * c))
    return s * np.cos(ph), s * np.sin(ph), c


@njit(cache=True)
def _phase_space(M, m, n, out, rng):
    """Rest-frame 4-momenta out[0:n] of n daughters of masses m[0:n] of a parent of mass M (n >= 2): two-body
    decays in sequence (Raubold-Lynch), intermediate masses uniform, accepted with weight prod p*/w_max."""
    inv = np.empty(n)
    pd = np.empty(n)
    tm = 0.0
    for i in range(n):
        tm += m[i]
    kin = M - tm
    if n > 2:
        emmax = kin + m[0]
        emmin = 0.0
        wmax = 1.0
        for i in range(1, n):
            emmin += m[i - 1]
            emmax += m[i]
            wmax *= _pdk(emmax, emmin, m[i])
        r = np.empty(n)
        while True:
            r[0] = 0.0
            r[n - 1] = 1.0
            for i in range(1, n - 1):  # n - 2 sorted uniforms by insertion
                x = rng.random()
                k = i
                while k > 1 and r[k - 1] > x:
                    r[k] = r[k - 1]
                    k -= 1
                r[k] = x
            acc = 0.0
            for i in range(n):
                acc += m[i]
                inv[i] = r[i] * kin + acc
            inv[n - 1] = M
            w = 1.0
            for i in range(1, n):
                pd[i] = _pdk(inv[i], inv[i - 1], m[i])
                w *= pd[i]
            if rng.random() * wmax <= w:
                break
    else:
        inv[0] = m[0]
        inv[1] = M
        pd[1] = _pdk(M, m[0], m[1])
    # subsystem 1 (daughters 0, 1) in its rest frame
    nx, ny, nz = _direction(rng)
    e0 = (inv[1] * inv[1] + m[0] * m[0] - m[1] * m[1]) / (2.0 * inv[1])
    q = pd[1]
    out[0, 0], out[0, 1], out[0, 2], out[0, 3] = e0, q * nx, q * ny, q * nz
    out[1, 0], out[1, 1], out[1, 2], out[1, 3] = inv[1] - e0, -q * nx, -q * ny, -q * nz
    for k in range(2, n):  # subsystem k = subsystem k-1 + daughter k, in its rest frame
        nx, ny, nz = _direction(rng)
        ek = (inv[k] * inv[k] + m[k] * m[k] - inv[k - 1] * inv[k - 1]) / (2.0 * inv[k])
        q = pd[k]
        out[k, 0], out[k, 1], out[k, 2], out[k, 3] = ek, q * nx, q * ny, q * nz
        esub = inv[k] - ek
        gam = esub / inv[k - 1]
        bx, by, bz = -q * nx / inv[k - 1], -q * ny / inv[k - 1], -q * nz / inv[k - 1]
        for i in range(k):
            _boost(out[i], bx, by, bz, gam)


@njit(cache=True)
def _decay_generation(rows, sp, mass, p, x, branching, decay_start, decay_count, n_body, chan_sp, chan_low, low,
                      bw, bw_m0, bw_g, bw_phi, bw_cdf, life_width, hbarc, rng):
    """Decay the hadrons ``rows``: per row the number of daughters (0: no open channel), their species rows,
    masses, lab 4-momenta and the decay point."""
    k = rows.shape[0]
    nd = MAX_DAUGHTERS
    count = np.zeros(k, np.int64)
    dsp = np.full((k, nd), -1, np.int64)
    dm = np.zeros((k, nd))
    dp = np.zeros((k, nd, 4))
    dx = np.zeros((k, 4))
    md = np.empty(nd)
    rest = np.empty((nd, 4))
    for r in range(k):
        row = rows[r]
        s = sp[row]
        M = mass[row]
        j0 = decay_start[s]
        j1 = j0 + decay_count[s]
        total = 0.0
        for j in range(j0, j1):
            if chan_low[j] < M:
                total += branching[j]
        if total <= 0.0:
            continue
        u = rng.random() * total
        ch = -1
        for j in range(j0, j1):
            if chan_low[j] < M and branching[j] > 0.0:
                ch = j
                u -= branching[j]
                if u < 0.0:
                    break
        n = n_body[ch]
        # daughter masses
        nbw = 0
        for d in range(n):
            md[d] = low[chan_sp[ch, d]]
            if bw[chan_sp[ch, d]]:
                nbw += 1
        if nbw > 0:
            for tries in range(_MAX_MASS_TRIES):
                tot = 0.0
                last = tries == _MAX_MASS_TRIES - 1
                acc = 0.0  # sequential fallback on the last try: room left by the masses drawn so far
                for d in range(n):
                    sd = chan_sp[ch, d]
                    if bw[sd]:
                        if last:
                            rem = 0.0
                            for e in range(d + 1, n):
                                rem += low[chan_sp[ch, e]]
                            hi = M - acc - rem
                        else:
                            hi = M - (chan_low[ch] - low[sd])
                        md[d] = _sample_bw(sd, hi, bw_m0, bw_g, bw_phi, bw_cdf, rng)
                    acc += md[d]
                    tot += md[d]
                if tot < M:
                    break
        # kinematics
        if n == 1:
            rest[0, 0], rest[0, 1], rest[0, 2], rest[0, 3] = M, 0.0, 0.0, 0.0
            md[0] = M
        else:
            _phase_space(M, md, n, rest, rng)
        gam = p[row, 0] / M
        bx, by, bz = p[row, 1] / M, p[row, 2] / M, p[row, 3] / M
        for d in range(n):
            _boost(rest[d], bx, by, bz, gam)
            for c in range(4):
                dp[r, d, c] = rest[d, c]
            dm[r, d] = md[d]
            dsp[r, d] = chan_sp[ch, d]
        tau = rng.standard_exponential() * hbarc / life_width[s] if life_width[s] > 0.0 else 0.0
        for c in range(4):
            dx[r, c] = x[row, c] + p[row, c] / M * tau
        count[r] = n
    return count, dsp, dm, dp, dx


# ------------------------------------------------------------------------------------------------ feed-down


@dataclass(frozen=True, eq=False)
class Feeddown:
    """What the decays of one hadron give on average (:func:`feeddown`): ``stable`` (K,) the species rows of the
    stable hadrons, ``b`` (S, K) the mean number of stable hadrons k after every decay of one hadron of species
    row i (b[i, k] = 1 for i = stable[k] itself; a row of zeros but for itself where a hadron has no open channel)."""

    stable: np.ndarray
    b: np.ndarray


FEEDDOWN_SOURCES = ("emission/decays.py", "hadrons/species.py", "hadrons/table.py",
                    "hadrons/pdg-urqmd_v3.3+.dat", "hadrons/urqmd-pdg-codes.csv")
"""What the feed-down table of the packaged species depends on: a change to any of these files gives a new cache
entry (eos/cache.py)."""


@functools.lru_cache(maxsize=8)
def feeddown(species: SpeciesTable) -> Feeddown:
    """:func:`mean_feeddown` of ``species``; for the packaged table it is read from the disk cache of built tables
    (eos/cache.py: the same arrays, computed once per installation instead of 0.3 s in every run)."""
    from ..eos import cache
    from ..hadrons.species import DATA_FILE

    packaged = species.source == DATA_FILE
    if packaged:
        stored = cache.load("feeddown", {}, FEEDDOWN_SOURCES)
        if stored is not None and stored["b"].shape == (len(species), stored["stable"].size):
            stable, b = stored["stable"], stored["b"]
            stable.setflags(write=False)
            b.setflags(write=False)
            return Feeddown(stable, b)
    made = mean_feeddown(species)
    if packaged:
        cache.store("feeddown", {}, FEEDDOWN_SOURCES, {"stable": made.stable, "b": made.b})
    return made


def mean_feeddown(species: SpeciesTable) -> Feeddown:
    """The mean feed-down of every species into the stable hadrons, as :func:`decay_all` makes it.

    A hadron of species i is emitted with the mass evgen() gives it (its Breit-Wigner, the table of N_BW nodes
    above, or its pole mass) and decays by the open channels at that mass, renormalised (module notes), its
    daughters again at theirs: a resonance daughter's mass from its own Breit-Wigner truncated to the phase space
    the others leave (m <= M - their lowest masses), as in the decay kernel. The averages over masses are sums
    over the N_BW - 1 cells of each tabulated distribution (the cell's probability at its middle), so a channel
    threshold inside a distribution is resolved to one cell (the Breit-Wigner's 8 widths over 512 cells). Every
    channel conserves B, S and Q, so sum_k b[i, k] X_k = X_i for X = B, S, Q (a test pins it).
    """
    tab = _tables(species)
    stable = np.flatnonzero(tab.stable & np.asarray(species.hadron, dtype=bool))
    column = np.full(len(species), -1, dtype=np.int64)
    column[stable] = np.arange(stable.size)
    k = stable.size
    memo: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def masses(i: int) -> tuple[np.ndarray, np.ndarray]:
        if not tab.bw[i]:
            return np.array([tab.mass[i]]), np.array([1.0])
        phi, cdf = tab.bw_phi[i], tab.bw_cdf[i]
        return tab.bw_m0[i] + 0.5 * tab.bw_g[i] * np.tan(0.5 * (phi[1:] + phi[:-1])), np.diff(cdf)

    def averaged(i: int, hi: np.ndarray) -> np.ndarray:
        """(len(hi), K): the mean feed-down of species i at masses truncated to <= hi."""
        m, cum, weight = table(i)
        at = np.maximum(np.searchsorted(m, hi, side="right"), 1)  # at least the lowest cell
        return cum[at] / weight[at][:, None]

    def table(i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if i in memo:
            return memo[i]
        m, p = masses(i)
        f = np.zeros((m.size, k))
        if column[i] >= 0:
            f[:, column[i]] = 1.0
        else:
            chans = np.arange(tab.decay_start[i], tab.decay_start[i] + tab.decay_count[i])
            w = tab.branching[chans][None, :] * (tab.chan_low[chans][None, :] < m[:, None])
            total = w.sum(axis=1)  # 0 where no channel is open: the hadron stays undecayed (no stable column)
            share = w / np.where(total > 0.0, total, 1.0)[:, None]
            for c, j in enumerate(chans):
                if not np.any(share[:, c] > 0.0):
                    continue
                for d in range(int(tab.n_body[j])):
                    sd = int(tab.chan_sp[j, d])
                    f += share[:, c, None] * averaged(sd, m - (tab.chan_low[j] - tab.low[sd]))
        cum = np.vstack([np.zeros((1, k)), np.cumsum(p[:, None] * f, axis=0)])
        memo[i] = (m, cum, np.concatenate([[0.0], np.cumsum(p)]))
        return memo[i]

    b = np.empty((len(species), k))
    for i in range(len(species)):
        _, cum, weight = table(i)
        b[i] = cum[-1] / weight[-1]
    b.setflags(write=False)
    stable.setflags(write=False)
    return Feeddown(stable, b)


# ------------------------------------------------------------------------------------------------ driver


def _species_rows(pdg: np.ndarray, tab: _Tables) -> np.ndarray:
    pos = np.searchsorted(tab.sorted_pdg, pdg)
    pos = np.minimum(pos, tab.sorted_pdg.size - 1)
    bad = tab.sorted_pdg[pos] != pdg if pdg.size else np.zeros(0, bool)
    if np.any(bad):
        raise ValueError(f"decay_all: pdg codes not in the species table: {sorted(set(pdg[bad].tolist()))[:10]}")
    return tab.sorted_row[pos]


def decay_with_stats(hadrons: HadronList, species: SpeciesTable, rng: np.random.Generator,
                     max_generations: int = 10) -> tuple[HadronList, DecayStats]:
    """:func:`decay_all` and its :class:`DecayStats`."""
    tab = _tables(species)
    sp = _species_rows(hadrons.pdg, tab)
    pdg, x, p = hadrons.pdg.copy(), hadrons.x.copy(), hadrons.p.copy()
    mass, source, parent = hadrons.mass.copy(), hadrons.source.copy(), hadrons.parent.copy()
    decayed = hadrons.decayed.copy()
    todo = np.flatnonzero(~decayed & ~tab.stable[sp]).astype(np.int64)
    ndec = ndau = nochan = gens = 0
    while todo.size and gens < max_generations:
        gens += 1
        count, dsp, dm, dp, dx = _decay_generation(
            todo, sp, mass, p, x, tab.branching, tab.decay_start, tab.decay_count, tab.n_body, tab.chan_sp,
            tab.chan_low, tab.low, tab.bw, tab.bw_m0, tab.bw_g, tab.bw_phi, tab.bw_cdf, tab.life_width, HBARC, rng)
        ok = count > 0
        nochan += int(np.count_nonzero(~ok))
        decayed[todo[ok]] = True
        ndec += int(np.count_nonzero(ok))
        sel = np.arange(MAX_DAUGHTERS)[None, :] < count[:, None]  # row-major: each decay's daughters together
        new_sp = dsp[sel]
        nnew = new_sp.size
        ndau += nnew
        first = pdg.size
        par = np.repeat(todo, count)
        sp = np.concatenate([sp, new_sp])
        pdg = np.concatenate([pdg, species.pdg[new_sp]])
        x = np.concatenate([x, np.repeat(dx, count, axis=0)])
        p = np.concatenate([p, dp[sel]])
        mass = np.concatenate([mass, dm[sel]])
        source = np.concatenate([source, source[par]])
        parent = np.concatenate([parent, par])
        decayed = np.concatenate([decayed, np.zeros(nnew, bool)])
        todo = (first + np.flatnonzero(~tab.stable[new_sp])).astype(np.int64)
    stats = DecayStats(decays=ndec, daughters=ndau, generations=gens, no_channel=nochan, unfinished=int(todo.size))
    return HadronList(pdg, x, p, mass, source, parent, decayed), stats


def decay_all(hadrons: HadronList, species: SpeciesTable, rng: np.random.Generator,
              max_generations: int = 10) -> HadronList:
    """The hadrons with every unstable one decayed, in generations, until only stable hadrons are left (module
    notes): decayed rows kept with ``decayed = True``, daughters appended with ``parent`` and ``source`` set.
    Raises ``ValueError`` for a pdg code that ``species`` does not have."""
    return decay_with_stats(hadrons, species, rng, max_generations)[0]


def final_state(hadrons: HadronList) -> HadronList:
    """The hadrons that did not decay (``hadrons.final``)."""
    return hadrons.final
