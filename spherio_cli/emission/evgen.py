"""evgen(): one Monte Carlo freeze-out, the primordial hadrons of a freeze-out surface (settot, prodis, pdmax, rot,
lorenz of the manual).

Given the expected numbers of :func:`.setevg.setevg` (w_ei, species i, element e):

1. **settot()**: the multiplicity of species i is Poisson(ntot_i), ntot_i = sum_e w_ei (numpy Generator).
2. Each hadron's element e is drawn with probability w_ei/ntot_i (inverse CDF, binary search in ``cumulative``).
3. **Mass**: species of nonzero width whose decay threshold is below the pole mass m0 get a mass from the
   Breit-Wigner of frzout, the one ``thermal.hrg(widths=True)`` averages over (a non-relativistic Breit-Wigner with
   an energy-dependent width, cut at the decay threshold) ::

       P(m) ~ Gamma(m)/((m - m0)^2 + Gamma(m)^2/4),  Gamma(m) = Gamma0 sqrt((m - m_min)/(m0 - m_min)),
       m in [m_min, m_max] = [max(threshold, m0 - 4 Gamma0), m0 + 4 Gamma0],

   by rejection from the constant-width Cauchy distribution truncated to [m_min, m_max] (inverse CDF in
   phi = atan(2 (m - m0)/Gamma0)), accepted with the ratio of the two densities over its maximum (taken on a grid
   of BW_GRID points, times 1 + BW_MARGIN; a candidate above that bound is counted in ``stats['bw_overflow']``).
   Other species have their pole mass. The yields (and the choice of the element) use the pole mass, or with
   ``switch widths`` the same Breit-Wigner average (setevg).
4. **Momentum** (prodis/pdmax): in the fluid rest frame the Cooper-Frye integrand is, per d^3p,
   max(0, p.dSigma)/E f(E) with p.dSigma = E A - p_vec.S_vec, (A, S_vec) the contravariant components of dSigma
   in the rest frame (A = u.dSigma). Exact rejection, three acceptance steps on one candidate, the whole candidate
   redrawn (element and mass kept) until all three accept:

   The chemical potential of species i at element e is B_i mu_B + S_i mu_S + the excluded-volume shift of setevg(),
   plus b_i . delta_e in partial chemical equilibrium (``yields.pce``, :mod:`.chemistry`).

   a. x = |p|/T from the Boltzmann spectrum x^2 exp(-sqrt(x^2 + z^2)), z = m/T, by rejection from the Gamma(3)
      envelope x^2 exp(-x/x_s) (x = -x_s ln(U1 U2 U3)): accept with exp(x/x_s - sqrt(x^2 + z^2) + z sqrt(1 -
      1/x_s^2)) <= 1 (the maximum of the ratio is exp(-z sqrt(1 - 1/x_s^2)) at x = z/sqrt(x_s^2 - 1)). x_s^2 =
      (1 + sqrt(1 + 4 z^2/9))/2 maximises the efficiency z^2 K_2(z) e^{z sqrt(1 - 1/x_s^2)}/(2 x_s^3): 1 at z = 0,
      0.95 at z = 1, 0.73 as z -> infinity (derived here).
   b. Bose/Fermi: f/exp(-(E - mu)/T) is 1/(1 - e^-x') (Bose, x' = (E - mu)/T), bounded by its value at E = m, so
      accept with (1 - e^-(m - mu)/T)/(1 - e^-x'); 1/(1 + e^-x') <= 1 (Fermi); 1 (Boltzmann).
   c. direction isotropic; accept with max(0, E A - p_vec.S_vec)/(E (|A| + |S_vec|)) <= 1 (iSS's FSSW bound).

   d. idecomode 02 (``anisotropic``), continuous-emission elements only: accept with w(rho)/w(rho_max), w = P/(1 -
      P), P(p) = P0^(1/rho), rho = p.dSigma/(E A), rho_max = 1 + |S_vec|/A (module notes below).

   e. the viscous surface (``pifz`` or ``bulkfz`` not 0): the Grad 14-moment shear delta f, delta f/f0 = (1 +- f0)
      p^i p^j pihat_ij/(2 (e + P) T^2) with pihat the stress in the rest frame (``rest_frame_shear``; iSS's form),
      plus the 14-moment bulk delta f/f0 = -(1 +- f0) Pi (B m^2 + D E + F E^2) of :mod:`.bulk` (``bulkdf`` 01):
      accept with clip(1 + delta f/f0, 0, 2)/2 (iSS's FSSW rule: f0 + delta f clipped to [0, 2 f0], the share of
      candidates clipped counted in ``stats``). The numbers of hadrons are setevg()'s: a traceless stress changes
      no yield to any order unless clipped (the clipped share is reported instead), the bulk delta f changes them by
      its delta n_i/n_i there. With the momentum rescaling of the bulk pressure (``bulkdf`` 02) the rest-frame
      momentum of the candidate is scaled, p -> lambda p (E from the scaled p), before step c; steps b and e weigh
      the momentum before the scaling (frzout's order), and setevg()'s yields carry the factor z.

   The accepted density is proportional to p^2 f(E) max(0, p.dSigma)/E dp dOmega, the clipped Cooper-Frye integrand,
   exactly (no momentum cut-off, no tabulation), times w(rho) in step d and the delta f weight in step e. ``stats``
   counts the candidates and the rejections of each step.
5. **rot/lorenz**: boost by u to the local frame of the element (tau, x, y, eta_s axes: p^tau, p^x, p^y, tau p^eta)
   with p^0 = gamma E + u.p, p_vec + (u.p/(gamma + 1) + E) u_vec; then to Cartesian (E, px, py, pz) at the element's
   eta_s: E_lab = p^tau cosh eta + tau p^eta sinh eta, pz = p^tau sinh eta + tau p^eta cosh eta.
   2+1D (dim 2): the element stands for the whole eta_s axis; eta_s is drawn uniformly in [-ywindow, ywindow]
   (the yields of setevg() are for that window), so the hadron's rapidity is eta_s + its rapidity in the local frame.
   Position: t = tau cosh eta_s, x, y, z = tau sinh eta_s of the element (its SPH particle's freeze-out point).

**idecomode (continuous emission).** 01, the manual's "isotropic original formulae" (Eq. 111): an element emitted
by checkce() emits the Cooper-Frye hadrons of its isentropic element, as any element. 02, "anisotropic momentum
dependent formulae, f_free = C P/(1 - P) f_int": the escape probability depends on the momentum. probce()'s P0 =
exp(-kappa s^2/|Ds|) (``ppfz``) takes s falling at its comoving rate |Ds|; a hadron of momentum p sees the entropy
density fall at the rate -p.d s/(p.u) along its path, which is |Ds| rho with rho = (p.n)/((p.u)(n.u)) for the normal
n ~ -d s of the isentrope, and in the rest frame rho = p.dSigma/(E A) (dSigma = (nu/s) n/(n.u)). So P(p) =
exp(-kappa s^2/(|Ds| rho)) = P0^(1/rho): larger for hadrons leaving towards lower s, 0 for those moving into the
fluid (rho <= 0, where Cooper-Frye is 0 too), P0 at rest (rho = 1) and for every momentum where the isentrope is
purely temporal. The hadrons of such an element follow (p.dSigma) f w(rho), w = P/(1 - P), and C fixes their number
to idecomode 01's (setevg() is the same for both: the element's entropy nu goes into hadrons either way; decision,
the manual names C without a formula). Elements with A <= 0 and the thermal ones are not weighted.

The rows come out grouped by species (table order), primordial (parent -1, not decayed), ``source`` = the element's
``ident``. All random numbers: numpy's Generator for the Poisson multiplicities and one 32-bit seed, which seeds
numba's generator inside the kernel (so a result is reproducible given the Generator's state; the kernel is serial).
"""

from __future__ import annotations

import functools

import numpy as np
from numba import njit

from ..hadrons.bulk import MOMENT14, RESCALING
from ..hadrons.species import SpeciesTable
from ..hadrons.table import BW_WIDTHS
from ..state import FreezeoutSurface, HadronList
from .setevg import Yields

BW_GRID = 4001
BW_MARGIN = 0.01
MAX_TRIES = 1_000_000
"""Momentum candidates per hadron before giving up (counted in ``stats['gave_up']``; never reached in practice)."""

STATS = ("hadrons", "candidates", "rejected_envelope", "rejected_statistics", "rejected_dsigma", "bw_candidates",
         "bw_rejected", "bw_overflow", "gave_up", "rejected_escape", "deltaf_candidates", "rejected_deltaf",
         "deltaf_clipped")
"""The counters of ``stats`` (evgen): hadrons made, momentum candidates, the rejections of steps a, b, c, Breit-
Wigner candidates and rejections, candidates above the Breit-Wigner bound, hadrons given up after MAX_TRIES, the
rejections of step d (idecomode 02), and of step e (shear delta f): candidates weighted, rejected, and those whose
1 + delta f/f0 fell outside [0, 2] (clipped)."""


@functools.lru_cache(maxsize=8)
def breit_wigner(species: SpeciesTable) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per species: (m_min, m_max, bound, has_bw) of the Breit-Wigner (module docstring, step 3); has_bw False
    (width 0 or threshold >= pole mass): the pole mass. bound is the maximum over [m_min, m_max] of the ratio of
    the energy-dependent to the constant-width density, times 1 + BW_MARGIN. Cached per table (tables are
    immutable); the arrays are read-only."""
    m0, g0, thr = (np.asarray(a, dtype=float) for a in (species.mass, species.width, species.threshold))
    has = (g0 > 0) & (thr < m0)
    mmin = np.array(species.lowest, dtype=float)
    mmax = np.where(has, m0 + BW_WIDTHS * g0, m0)
    bound = np.ones(len(m0))
    for i in np.flatnonzero(has):
        a, b = np.arctan(2.0 * (mmin[i] - m0[i]) / g0[i]), np.arctan(2.0 * (mmax[i] - m0[i]) / g0[i])
        m = m0[i] + 0.5 * g0[i] * np.tan(np.linspace(a, b, BW_GRID))
        bound[i] = (1.0 + BW_MARGIN) * float(np.max(_bw_ratio(m, m0[i], g0[i], mmin[i])))
    for a in (mmin, mmax, bound, has):
        a.setflags(write=False)
    return mmin, mmax, bound, has


def _bw_ratio(m: np.ndarray, m0: float, g0: float, mmin: float) -> np.ndarray:
    r2 = np.maximum(m - mmin, 0.0) / (m0 - mmin)
    d2 = ((m - m0) / g0) ** 2
    return np.sqrt(r2) * (d2 + 0.25) / (d2 + 0.25 * r2)


def rest_frame_dsigma(surface: FreezeoutSurface) -> np.ndarray:
    """(N, 4): the contravariant components (A, S_x, S_y, S_z) of each element's dSigma in its fluid rest frame
    (axes parallel to the local tau, x, y, eta_s axes), A = u.dSigma [fm^3]."""
    tau = surface.xfrs[:, 0]
    ds = surface.sfrs
    u = surface.ufrs
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    s0 = ds[:, 0]
    svec = -np.column_stack([ds[:, 1], ds[:, 2], ds[:, 3] / tau])  # contravariant spatial components
    us = np.einsum("ij,ij->i", u, svec)
    A = gamma * s0 - us
    srest = svec + u * (us / (gamma + 1.0) - s0)[:, None]
    return np.column_stack([A, srest])


def rest_frame_shear(surface: FreezeoutSurface) -> np.ndarray:
    """(N, 6): the shear stress of each element in its fluid rest frame (the axes of ``rest_frame_dsigma``) over
    2 (e + P) T^2, components xx, xy, xz, yy, yz, zz [GeV^-2]: the Grad delta f is (1 +- f0) p^i p^j c_ij (step e).
    From ``pifz`` (pi^xx, pi^xy, pi^yy, tau pi^x eta, tau pi^y eta in the local frame) and the flow: tau^2 pi^ee
    from tracelessness and orthogonality, pi^{tau i} = pi^{ij} u^j/gamma, then the boost by -u."""
    u = surface.ufrs
    n = len(surface)
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    full = surface.shear_tensor()
    lam = np.zeros((n, 4, 4))  # the boost to the rest frame
    lam[:, 0, 0] = gamma
    lam[:, 0, 1:], lam[:, 1:, 0] = -u, -u
    lam[:, 1:, 1:] = np.eye(3)[None] + u[:, :, None] * u[:, None, :] / (gamma + 1.0)[:, None, None]
    hat = np.einsum("nam,nmk,nbk->nab", lam, full, lam)[:, 1:, 1:]
    scale = 1.0 / (2.0 * (surface.edfz + surface.prfz) * surface.tempfz**2)
    c = hat * scale[:, None, None]
    return np.column_stack([c[:, 0, 0], c[:, 0, 1], c[:, 0, 2], c[:, 1, 1], c[:, 1, 2], c[:, 2, 2]])


def escape_probability(surface: FreezeoutSurface, anisotropic: bool) -> np.ndarray:
    """(N,): the momentum-independent escape probability P0 (``ppfz``) of the continuous-emission elements where
    idecomode 02 weights their momenta (step d), 0 elsewhere (and everywhere for idecomode 01)."""
    if not anisotropic:
        return np.zeros(len(surface))
    from ..freezeout.lssf import CONTINUOUS

    return np.where((surface.kind == CONTINUOUS) & (surface.ppfz > 0.0) & (surface.ppfz < 1.0), surface.ppfz, 0.0)


@njit(cache=True)
def _find(cum: np.ndarray, target: float) -> int:
    """The first index with cum > target (cum non-decreasing, target < cum[-1])."""
    lo, hi = 0, cum.shape[0] - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if cum[mid] > target:
            hi = mid
        else:
            lo = mid + 1
    return lo


@njit(cache=True)
def _u01() -> float:
    """Uniform in (0, 1]."""
    return 1.0 - np.random.random()


@njit(cache=True)
def _sample(seed, counts, cum, mass0, width, mmin, mmax, bwbound, hasbw, stat, bar, stra,
            tau, xx, yy, eta, u, T, muB, muS, shift, pce_b, pce_delta, srest, escape, shear, bulkw, pscale, has_deltaf,
            dim2, ywindow, max_tries, out_sp, out_x, out_p, out_m, out_e, stats):
    np.random.seed(seed)
    row = 0
    for i in range(counts.shape[0]):
        ni = counts[i]
        if ni == 0:
            continue
        ci = cum[i]
        total = ci[ci.shape[0] - 1]
        m0, g0, lo, hi = mass0[i], width[i], mmin[i], mmax[i]
        if hasbw[i]:
            pa = np.arctan(2.0 * (lo - m0) / g0)
            pb = np.arctan(2.0 * (hi - m0) / g0)
        for _ in range(ni):
            e = _find(ci, np.random.random() * total)
            # mass (step 3)
            m = m0
            if hasbw[i]:
                while True:
                    stats[5] += 1
                    m = m0 + 0.5 * g0 * np.tan(pa + (pb - pa) * np.random.random())
                    r2 = max(m - lo, 0.0) / (m0 - lo)
                    d2 = ((m - m0) / g0) ** 2
                    ratio = np.sqrt(r2) * (d2 + 0.25) / (d2 + 0.25 * r2)
                    if ratio > bwbound[i]:
                        stats[7] += 1
                    if np.random.random() * bwbound[i] < ratio:
                        break
                    stats[6] += 1
            Te = T[e]
            mu = bar[i] * muB[e] + stra[i] * muS[e] + shift[e]
            for k in range(pce_b.shape[1]):
                mu += pce_b[i, k] * pce_delta[e, k]
            z = m / Te
            xs = np.sqrt(0.5 * (1.0 + np.sqrt(1.0 + 4.0 * z * z / 9.0)))
            c0 = z * np.sqrt(max(1.0 - 1.0 / (xs * xs), 0.0))
            xmin = (m - mu) / Te
            bose_min = -np.expm1(-xmin) if xmin > 0.0 else 0.0
            A, sx, sy, sz = srest[e, 0], srest[e, 1], srest[e, 2], srest[e, 3]
            bound = abs(A) + np.sqrt(sx * sx + sy * sy + sz * sz)
            p0 = escape[e] if A > 0.0 else 0.0  # idecomode 02: P(p) = p0^(1/rho), weight P/(1 - P) (step d)
            lnp0 = 0.0
            wmax = 1.0
            if p0 > 0.0:
                lnp0 = np.log(p0)
                pm = np.exp(lnp0 * A / bound)  # P at the largest rho = bound/A
                wmax = pm / -np.expm1(lnp0 * A / bound)
            ok = False
            px = py = pz = E = 0.0
            qx = qy = qz = Eq = 0.0
            for _t in range(max_tries):
                stats[1] += 1
                x = -xs * np.log(_u01() * _u01() * _u01())
                if np.log(_u01()) > x / xs - np.sqrt(x * x + z * z) + c0:
                    stats[2] += 1
                    continue
                p = x * Te
                E = np.sqrt(p * p + m * m)
                if stat[i] == 1:
                    xp = (E - mu) / Te
                    if np.random.random() * (-np.expm1(-xp)) >= bose_min:
                        stats[3] += 1
                        continue
                elif stat[i] == -1:
                    xp = (E - mu) / Te
                    if np.random.random() * (1.0 + np.exp(-xp)) >= 1.0:
                        stats[3] += 1
                        continue
                cth = 2.0 * np.random.random() - 1.0
                sth = np.sqrt(max(1.0 - cth * cth, 0.0))
                phi = 2.0 * np.pi * np.random.random()
                px, py, pz = p * sth * np.cos(phi), p * sth * np.sin(phi), p * cth
                lam = pscale[e]  # the bulk rescaling p -> lambda p (1 elsewhere)
                if lam != 1.0:
                    qx, qy, qz, Eq = lam * px, lam * py, lam * pz, np.sqrt(lam * lam * p * p + m * m)
                else:
                    qx, qy, qz, Eq = px, py, pz, E
                pds = Eq * A - (qx * sx + qy * sy + qz * sz)
                if pds <= 0.0 or np.random.random() * Eq * bound >= pds:
                    stats[4] += 1
                    continue
                if p0 > 0.0:
                    x_esc = lnp0 * Eq * A / pds  # ln P(p), rho = pds/(E A)
                    if np.random.random() * wmax >= np.exp(x_esc) / -np.expm1(x_esc):
                        stats[9] += 1
                        continue
                if has_deltaf[e]:  # step e: the shear and 14-moment bulk delta f, 1 + delta f/f0 clipped to [0, 2]
                    stats[10] += 1
                    c = shear[e]
                    cb = bulkw[e]
                    q = (px * (c[0] * px + 2.0 * (c[1] * py + c[2] * pz)) + py * (c[3] * py + 2.0 * c[4] * pz)
                         + c[5] * pz * pz) + cb[0] * m * m + cb[1] * E + cb[2] * E * E
                    if stat[i] == 1:
                        q *= 1.0 + 1.0 / np.expm1((E - mu) / Te)  # 1 + f0 (Bose)
                    elif stat[i] == -1:
                        q *= 1.0 - 1.0 / (np.exp((E - mu) / Te) + 1.0)  # 1 - f0 (Fermi)
                    wgt = 1.0 + q
                    if wgt < 0.0 or wgt > 2.0:
                        stats[12] += 1
                        wgt = min(max(wgt, 0.0), 2.0)
                    if np.random.random() * 2.0 >= wgt:
                        stats[11] += 1
                        continue
                ok = True
                break
            if not ok:
                stats[8] += 1
                continue
            # boost to the local frame of the element (lorenz), then to Cartesian at eta_s
            ux, uy, uz = u[e, 0], u[e, 1], u[e, 2]
            gam = np.sqrt(1.0 + ux * ux + uy * uy + uz * uz)
            up = ux * qx + uy * qy + uz * qz
            p0 = gam * Eq + up
            k = up / (gam + 1.0) + Eq
            plx, ply, plz = qx + k * ux, qy + k * uy, qz + k * uz
            es = ywindow * (2.0 * np.random.random() - 1.0) if dim2 else eta[e]
            ch, sh = np.cosh(es), np.sinh(es)
            out_sp[row] = i
            out_e[row] = e
            out_m[row] = m
            out_p[row, 0] = p0 * ch + plz * sh
            out_p[row, 1] = plx
            out_p[row, 2] = ply
            out_p[row, 3] = p0 * sh + plz * ch
            out_x[row, 0] = tau[e] * ch
            out_x[row, 1] = xx[e]
            out_x[row, 2] = yy[e]
            out_x[row, 3] = tau[e] * sh
            row += 1
            stats[0] += 1
    return row


def evgen(surface: FreezeoutSurface, species: SpeciesTable, yields: Yields, rng: np.random.Generator,
          ywindow: float | None = None, stats: dict[str, int] | None = None, anisotropic: bool = False) -> HadronList:
    """evgen(): one Monte Carlo sample of the primordial hadrons of ``surface`` (module docstring).

    ``yields`` from :func:`.setevg.setevg` of the same surface and species table; ``rng`` a numpy Generator (its
    state advances); ``ywindow`` the eta_s half-width of a 2+1D surface (default: the one of ``yields``; it should
    be the same, the yields being for that window). ``stats``, if given, is filled with the counters of
    :data:`STATS` (efficiency of the rejection steps). ``anisotropic``: idecomode 02, the momenta of the continuous-
    emission elements weighted by their escape probability (step d). Returns a :class:`HadronList` (GeV, fm; parent
    -1, decayed False, source = the element's ident).
    """
    n = len(surface)
    if yields.cumulative.shape != (len(species), n):
        raise ValueError(f"yields are for {yields.cumulative.shape} (species, elements); the surface has {n} "
                         f"elements and the table {len(species)} species")
    yw = float(yields.ywindow if ywindow is None else ywindow)
    counts = rng.poisson(yields.total).astype(np.int64)
    seed = int(rng.integers(0, 2**32))  # numba seeds its Mersenne Twister with 32 bits
    nmax = int(counts.sum())
    counter = np.zeros(len(STATS), dtype=np.int64)
    if nmax == 0:
        hadrons = HadronList.empty()
    else:
        mmin, mmax, bwbound, has = breit_wigner(species)
        pce = yields.pce
        pce_b = np.zeros((len(species), 0)) if pce is None else np.ascontiguousarray(pce.b, dtype=np.float64)
        pce_delta = np.zeros((n, 0)) if pce is None else np.ascontiguousarray(pce.delta, dtype=np.float64)
        out_sp = np.empty(nmax, np.int64)
        out_e = np.empty(nmax, np.int64)
        out_m = np.empty(nmax)
        out_x = np.empty((nmax, 4))
        out_p = np.empty((nmax, 4))
        shear = rest_frame_shear(surface) if surface.pifz.any() else np.zeros((n, 6))
        bulk = yields.bulk
        bulkw = bulk.weights(surface) if bulk is not None and bulk.kind == MOMENT14 else np.zeros((n, 3))
        pscale = bulk.pscale if bulk is not None and bulk.kind == RESCALING else np.ones(n)
        rows = _sample(seed, counts, yields.cumulative, np.asarray(species.mass, float),
                       np.asarray(species.width, float), mmin, mmax, bwbound, has, np.asarray(species.stat),
                       np.asarray(species.B, np.int64), np.asarray(species.S, np.int64), surface.xfrs[:, 0],
                       surface.xfrs[:, 1], surface.xfrs[:, 2], surface.xfrs[:, 3], surface.ufrs, surface.tempfz,
                       surface.mfrs, surface.msfrs, yields.mu_shift, pce_b, pce_delta, rest_frame_dsigma(surface),
                       escape_probability(surface, anisotropic), shear, bulkw, pscale,
                       shear.any(axis=1) | bulkw.any(axis=1), surface.dim == 2, yw,
                       MAX_TRIES, out_sp, out_x, out_p, out_m, out_e, counter)
        sl = slice(0, rows)
        hadrons = HadronList(np.asarray(species.pdg)[out_sp[sl]], out_x[sl], out_p[sl], out_m[sl],
                             surface.ident[out_e[sl]], np.full(rows, -1, np.int64), np.zeros(rows, bool))
    if stats is not None:
        stats.update({k: int(v) for k, v in zip(STATS, counter, strict=True)})
    return hadrons


__all__ = ["STATS", "breit_wigner", "evgen", "rest_frame_dsigma", "rest_frame_shear"]
