"""evghbt(), corr(), fndk(), raplist(): identical-pion correlations C2(q, K) from the freeze-out surface (PHYSICS.md 5).

**Emission function.** Each element i of the surface emits, at on-shell momentum K, with the Cooper-Frye weight
(PHYSICS.md 2.1 and 5) ::

    S_i(K) = g/(2 pi)^3 max(0, K.dSigma_i) f(K.u_i/T_i) / (hbar c)^3,     f(x) = 1/(e^x - stat),

at its space-time point x_i: Cartesian t = tau cosh eta_s, z = tau sinh eta_s, x, y. Negative K.dSigma is clipped
(PHYSICS.md 2.2). mu = 0 (pions). Milne components: K^tau = m_T cosh(Y - eta_s), K^eta = m_T sinh(Y - eta_s)/tau,
K.dSigma = K^mu dSigma_mu, K.u = m_T cosh(Y - eta_s) u^tau - K_T.u_T - m_T sinh(Y - eta_s) (tau u^eta).

**Viscous surface** (``pifz``, ``bulkfz``): the emission function is the sampler's (evgen step e), f = f0 clip(1 +
delta f/f0, 0, 2) with the Grad shear delta f/f0 = (1 +- f0) K_mu K_nu pi^{mu nu}/(2 (e + P) T^2) and the
14-moment bulk delta f/f0 = -(1 +- f0) Pi (B m^2 + D K.u + F (K.u)^2); with the momentum rescaling (``bulkdf`` 02)
f = (z/lambda^3) f0(K/lambda) in the rest frame, the shear weight taken at K/lambda. The bulk coefficients are
those of the whole hadron gas at the element's T, mu_B, mu_S (:mod:`..hadrons.bulk`).

Continuous emission (``kind`` 2): the element already is the outcome of checkce()'s Monte Carlo draw with the escape
probability (``ppfz``): the SPH particle left the fluid at that level with all of its dSigma. It is therefore weighted
like any other element (weight 1, not ppfz, which would count the probability twice), as the hadron emission block
(weigpr/setevg) does. Every kind (thermal, initial surface, continuous, end of the evolution) takes part.

**2+1D** (``surface.dim == 2``): each element stands for the whole eta_s axis (dSigma per unit eta_s). The eta_s
integral is done by Gauss-Legendre (``n_eta`` nodes) on Y - delta - D .. Y + delta + D, D = acosh(1 + n_cut T_max/m_T)
the rapidity distance at which the thermal factor of any element has fallen by e^-n_cut (delta = max |alpha - eta_s|,
0 in Bjorken flow). By boost invariance every pair rapidity gives the same LCMS correlator, so only Y = 0 is used.

**3+1D**: raplist() keeps, for a pair rapidity Y, only the elements whose fluid rapidity alpha (``rfrs[:, 2]``) lies
within D of Y (bisection in the elements sorted by alpha): K.u >= m_T gamma_T cosh(Y - alpha) - K_T u_T, so the
thermal factor of an element farther away is below e^-n_cut of what the same element emits at Y = alpha.

**Pairs** (fndk()). For each K_T the pair momenta are K = (K_T cos phi, K_T sin phi, m_T sinh Y) on ``n_phi`` equally
spaced azimuths phi_j = 2 pi j/n_phi (``n_phi = 1``: K along x, enough for an azimuthally symmetric source) and, in
3+1D with ``y_window > 0``, ``n_y`` Gauss-Legendre rapidities in |Y| <= y_window (weights w_k: dphi dY/(2 pi 2 y_w)).
Each K has its own LCMS (boost by -Y: t' = tau cosh(eta_s - Y), z' = tau sinh(eta_s - Y)) and out-side-long axes
(out along K_T). The bin's correlator is the pair-weighted average, as a histogram of pairs gives it in the smoothness
approximation (|I(0, K)|^2 = the pair density)::

    C2(q) = 1 + sum_k w_k |I_k(q)|^2 / sum_k w_k |I_k(0)|^2,    I_k(q) = sum_i S_i(K_k) e^{i q.x_i},

so C2(0) = 2 exactly. On shell q.K = 0, so in the LCMS q.x = -(q_o (x_o - beta_T t') + q_s x_s + q_l z'),
beta_T = K_T/m_T. I(-q) = I(q)*, so the grid is q_o, q_s in [-q_max, q_max] (2 n_q + 1 points each) and q_l in
[0, q_max] (n_q + 1 points).

**Source moments**: R_o^2 = <(x~_o - beta_T t~')^2>, R_s^2 = <x~_s^2>, R_l^2 = <z~'^2>, R_os^2 = <(x~_o - beta_T t~')
x~_s>, R_ol^2 likewise, each K's variance over S_i(K), then averaged with the weights w_k |I_k(0)|^2: these are the
curvature radii of the bin's C2 at q = 0 (equal to the Gaussian fit for a Gaussian source).

**q grid**: by default q_max along each axis is ``q_reach`` hbar c/R_j with R_j the moment radius (q_reach = 2: C2 - 1
falls to e^-4 at the end of a Gaussian's axis), so that the grid resolves the peak whatever the source size.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numba import njit, prange

from ..state import FreezeoutSurface
from ..units import HBARC, HBARC3

if TYPE_CHECKING:
    from ..hadrons.bulk import BulkCorrection
    from .fit import HBTResult

PION_MASS = 0.13957
"""m_pi+ [GeV]."""
DEFAULT_KT = (0.15, 0.25, 0.35, 0.45, 0.55, 0.65)
"""K_T [GeV] of the default bins."""
N_CUT = 20.0
"""e-folds of the thermal factor beyond which raplist() drops an element (and the 2+1D eta_s range ends)."""
N_PHI = 8
N_Y = 3
N_ETA = 32
N_Q = 5
Q_REACH = 2.0
MIN_RADIUS = 0.05
"""[fm] floor of a moment radius when it sets q_max (a point source)."""


@dataclass
class PairMomenta:
    """fndk(): the pair momenta K of every K_T bin, one row per K: ``kt`` [GeV], ``phi`` (azimuth of K_T), ``y`` (pair
    rapidity), ``weight`` (the measure, summing to 1 in each bin) and ``bin`` (index into the K_T values)."""

    kt: np.ndarray
    phi: np.ndarray
    y: np.ndarray
    weight: np.ndarray
    bin: np.ndarray

    def __len__(self) -> int:
        return int(self.kt.size)


def fndk(kt: Sequence[float], n_phi: int = N_PHI, y_window: float = 0.5, n_y: int = N_Y,
         boost_invariant: bool = False) -> PairMomenta:
    """The pair momenta of each K_T bin (module docstring): n_phi azimuths times (boost invariant or y_window = 0:
    Y = 0 only; else n_y Gauss-Legendre rapidities in |Y| <= y_window)."""
    kts = np.asarray(kt, dtype=float).ravel()
    if kts.size == 0 or not np.all(np.isfinite(kts) & (kts > 0)):
        raise ValueError(f"evghbt: K_T values must be finite and > 0 GeV, got {kts.tolist()}")
    if int(n_phi) < 1 or int(n_y) < 1:
        raise ValueError(f"evghbt: n_phi and n_y must be >= 1, got {n_phi} and {n_y}")
    if not (np.isfinite(y_window) and y_window >= 0):
        raise ValueError(f"evghbt: y_window must be >= 0, got {y_window}")
    phi = 2.0 * np.pi * np.arange(int(n_phi)) / int(n_phi)
    wphi = np.full(phi.size, 1.0 / phi.size)
    if boost_invariant or y_window == 0.0:
        ys, wy = np.zeros(1), np.ones(1)
    else:
        x, w = np.polynomial.legendre.leggauss(int(n_y))
        ys, wy = y_window * x, 0.5 * w
    b, p, y = np.meshgrid(np.arange(kts.size), phi, ys, indexing="ij")
    _, wp, wyy = np.meshgrid(np.arange(kts.size), wphi, wy, indexing="ij")
    bins = b.ravel()
    return PairMomenta(kts[bins], p.ravel(), y.ravel(), (wp * wyy).ravel(), bins)


def rapidity_reach(mt: np.ndarray | float, tmax: float, n_cut: float = N_CUT) -> np.ndarray:
    """D = acosh(1 + n_cut T_max/m_T): the rapidity distance at which exp(-m_T (cosh D - 1)/T) = e^-n_cut."""
    return np.arccosh(1.0 + n_cut * tmax / np.asarray(mt, dtype=float))


def raplist(alpha_sorted: np.ndarray, y: np.ndarray, reach: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The link list in rapidity: for pair rapidities ``y`` and reaches D (arrays of one length), the ranges
    [lo, hi) of the elements (sorted by fluid rapidity ``alpha_sorted``) with |alpha - y| <= D."""
    y = np.asarray(y, dtype=float)
    reach = np.broadcast_to(np.asarray(reach, dtype=float), y.shape)
    lo = np.searchsorted(alpha_sorted, y - reach, side="left")
    hi = np.searchsorted(alpha_sorted, y + reach, side="right")
    return lo.astype(np.int64), hi.astype(np.int64)


def elements(surface: FreezeoutSurface, bulk: BulkCorrection | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The surface packed for the kernels, sorted by fluid rapidity alpha: (el (N, 13), alpha (N,)), columns tau, x,
    y, eta_s, dSigma_mu (4, covariant), u^tau, u^x, u^y, tau u^eta, T; a viscous surface (N, 28), with the
    viscous emission's (module docstring): the Grad shear coefficients c_{mu nu} = pi_{mu nu}/(2 (e + P) T^2) in
    the local frame (tau, x, y, eta_s axes; 00 01 02 03 11 12 13 22 23 33) [GeV^-2], the 14-moment bulk weights
    -Pi (B, D, F) of ``bulk``, and its rescaling lambda, z (1, 1 without)."""
    if surface.dim not in (2, 3):
        raise ValueError(f"evghbt: the surface has dim {surface.dim}; expected 2 (boost invariant) or 3")
    if len(surface) == 0:
        raise ValueError("evghbt: the freeze-out surface has no element")
    if not np.all(np.isfinite(surface.tempfz) & (surface.tempfz > 0)):
        raise ValueError("evghbt: every element needs a finite temperature > 0 GeV")
    alpha = surface.rfrs[:, 2]
    order = np.argsort(alpha, kind="stable")
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", surface.ufrs, surface.ufrs))
    columns = [surface.xfrs, surface.sfrs, gamma, surface.ufrs, surface.tempfz]
    if viscous(surface, bulk):
        columns.append(_viscous_columns(surface, bulk))
    el = np.column_stack(columns)[order]
    return np.ascontiguousarray(el), np.ascontiguousarray(alpha[order])


def viscous(surface: FreezeoutSurface, bulk: BulkCorrection | None) -> bool:
    """Whether the emission function of the surface has a delta f (its stresses, or a bulk correction)."""
    return bool(surface.pifz.any() or bulk is not None)


def _viscous_columns(surface: FreezeoutSurface, bulk: BulkCorrection | None) -> np.ndarray:
    """(N, 15): the Grad shear coefficients, the 14-moment bulk weights, lambda and z of ``elements``."""
    n = len(surface)
    visc = np.zeros((n, 15))
    visc[:, 13:] = 1.0
    if surface.pifz.any():
        metric = np.array([1.0, -1.0, -1.0, -1.0])
        c = surface.shear_tensor() * (metric[:, None] * metric[None, :])[None]
        c /= (2.0 * (surface.edfz + surface.prfz) * surface.tempfz**2)[:, None, None]
        visc[:, :10] = c[:, [0, 0, 0, 0, 1, 1, 1, 2, 2, 3], [0, 1, 2, 3, 1, 2, 3, 2, 3, 3]]
    if bulk is not None:
        visc[:, 10:13] = bulk.weights(surface)
        visc[:, 13], visc[:, 14] = np.maximum(bulk.pscale, 1e-6), bulk.nscale
    return visc


# ------------------------------------------------------------------------------------------------ numba kernels


@njit(cache=True, inline="always")
def _f(x, stat):
    """1/(e^x - stat)."""
    if stat == 1:
        return 1.0 / np.expm1(x)
    if stat == -1:
        return 1.0 / (np.exp(x) + 1.0)
    return np.exp(-x)


@njit(cache=True, inline="always")
def _viscous_f(e, x, kt, mt, ch, sh, kx, ky, stat):
    """The viscous distribution at x = K.u/T of element e (columns 13.. of ``elements``; module docstring)."""
    lam = e[26]
    m2 = mt * mt - kt * kt
    energy = x * e[12]  # K.u
    if lam != 1.0:  # the rescaling: f0 at the momentum K/lambda of the rest frame
        x = np.sqrt(m2 + (energy * energy - m2) / (lam * lam)) / e[12]
    f = _f(x, stat)
    k0, k1, k2, k3 = mt * ch, kx, ky, mt * sh
    q = (e[13] * k0 * k0 + 2.0 * k0 * (e[14] * k1 + e[15] * k2 + e[16] * k3) + e[17] * k1 * k1
         + 2.0 * k1 * (e[18] * k2 + e[19] * k3) + e[20] * k2 * k2 + 2.0 * e[21] * k2 * k3
         + e[22] * k3 * k3) / (lam * lam)
    q += e[23] * m2 + e[24] * energy + e[25] * energy * energy
    q *= 1.0 + stat * f
    return f * min(max(1.0 + q, 0.0), 2.0) * e[27] / (lam * lam * lam)


@njit(cache=True, inline="always")
def _source(e, eta, kt, cphi, sphi, y, mt, stat, visc):
    """S (without g/(2 pi)^3/(hbar c)^3) and the LCMS coordinates a = x_o - beta_T t', b = x_s, c = z' of element e
    at eta_s = eta for the pair (kt, phi, y); ``visc``: the element's delta f (columns 13.. of ``elements``)."""
    tau = e[0]
    ch = np.cosh(y - eta)
    sh = np.sinh(y - eta)
    kx = kt * cphi
    ky = kt * sphi
    kds = mt * ch * e[4] + kx * e[5] + ky * e[6] + mt * sh / tau * e[7]
    if kds <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    x = (mt * ch * e[8] - kx * e[9] - ky * e[10] - mt * sh * e[11]) / e[12]
    f = _viscous_f(e, x, kt, mt, ch, sh, kx, ky, stat) if visc else _f(x, stat)
    tp = tau * ch  # cosh(eta - y) = cosh(y - eta)
    zp = -tau * sh
    xo = e[1] * cphi + e[2] * sphi
    xs = -e[1] * sphi + e[2] * cphi
    return kds * f, xo - kt / mt * tp, xs, zp


@njit(cache=True, parallel=True)
def _moments_kernel(el, kt, phi, y, m, lo, hi, etas, wetas, boost, stat, visc):
    nk = kt.size
    out = np.zeros((nk, 10))
    neta = etas.shape[1]
    for k in prange(nk):
        mt = np.sqrt(m * m + kt[k] * kt[k])
        cphi = np.cos(phi[k])
        sphi = np.sin(phi[k])
        acc = np.zeros(10)
        for i in range(lo[k], hi[k]):
            e = el[i]
            for j in range(neta):
                if boost:
                    eta = etas[k, j]
                    w = wetas[k, j]
                else:
                    eta = e[3]
                    w = 1.0
                s, a, b, c = _source(e, eta, kt[k], cphi, sphi, y[k], mt, stat, visc)
                if s <= 0.0:
                    continue
                s *= w
                acc[0] += s
                acc[1] += s * a
                acc[2] += s * b
                acc[3] += s * c
                acc[4] += s * a * a
                acc[5] += s * b * b
                acc[6] += s * c * c
                acc[7] += s * a * b
                acc[8] += s * a * c
                acc[9] += s * b * c
        out[k] = acc
    return out


@njit(cache=True, parallel=True)
def _corr_kernel(el, kt, phi, y, m, lo, hi, etas, wetas, boost, stat, visc, qo, qs, ql):
    """|I_k(q)|^2 on the grid qo (nk, no) x qs (nk, ns) x ql (nk, nl) [fm^-1] of each pair momentum k."""
    nk = kt.size
    no, ns, nl = qo.shape[1], qs.shape[1], ql.shape[1]
    out = np.zeros((nk, no, ns, nl))
    neta = etas.shape[1]
    for k in prange(nk):
        mt = np.sqrt(m * m + kt[k] * kt[k])
        cphi = np.cos(phi[k])
        sphi = np.sin(phi[k])
        re = np.zeros((no, ns, nl))
        im = np.zeros((no, ns, nl))
        co = np.empty(no)
        so = np.empty(no)
        cs = np.empty(ns)
        ss = np.empty(ns)
        cl = np.empty(nl)
        sl = np.empty(nl)
        for i in range(lo[k], hi[k]):
            e = el[i]
            for j in range(neta):
                if boost:
                    eta = etas[k, j]
                    w = wetas[k, j]
                else:
                    eta = e[3]
                    w = 1.0
                s, a, b, c = _source(e, eta, kt[k], cphi, sphi, y[k], mt, stat, visc)
                if s <= 0.0:
                    continue
                s *= w
                for io in range(no):
                    co[io] = s * np.cos(qo[k, io] * a)
                    so[io] = s * np.sin(qo[k, io] * a)
                for js in range(ns):
                    cs[js] = np.cos(qs[k, js] * b)
                    ss[js] = np.sin(qs[k, js] * b)
                for jl in range(nl):
                    cl[jl] = np.cos(ql[k, jl] * c)
                    sl[jl] = np.sin(ql[k, jl] * c)
                for io in range(no):
                    for js in range(ns):
                        r1 = co[io] * cs[js] - so[io] * ss[js]
                        i1 = co[io] * ss[js] + so[io] * cs[js]
                        for jl in range(nl):
                            re[io, js, jl] += r1 * cl[jl] - i1 * sl[jl]
                            im[io, js, jl] += r1 * sl[jl] + i1 * cl[jl]
        out[k] = re * re + im * im
    return out


# ------------------------------------------------------------------------------------------------ driver


@dataclass
class _Setup:
    el: np.ndarray
    pairs: PairMomenta
    lo: np.ndarray
    hi: np.ndarray
    etas: np.ndarray
    wetas: np.ndarray
    boost: bool
    m: float
    stat: int
    visc: bool


def _setup(surface: FreezeoutSurface, m: float, kt: Sequence[float], y_window: float, n_phi: int, n_y: int,
           n_eta: int, n_cut: float, stat: int, bulk: BulkCorrection | None = None) -> _Setup:
    if not (np.isfinite(m) and m > 0):
        raise ValueError(f"evghbt: the mass must be > 0 GeV, got {m}")
    if stat not in (-1, 0, 1):
        raise ValueError(f"evghbt: stat must be +1 (Bose), -1 (Fermi) or 0 (Boltzmann), got {stat}")
    el, alpha = elements(surface, bulk)
    boost = surface.dim == 2
    pairs = fndk(kt, n_phi, y_window, n_y, boost)
    mt = np.sqrt(m * m + pairs.kt ** 2)
    reach = rapidity_reach(mt, float(np.max(el[:, 12])), n_cut)
    if boost:
        delta = float(np.max(np.abs(alpha - el[:, 3])))
        x, w = np.polynomial.legendre.leggauss(int(n_eta))
        half = reach + delta
        etas = pairs.y[:, None] + half[:, None] * x[None, :]
        wetas = half[:, None] * w[None, :]
        lo = np.zeros(len(pairs), dtype=np.int64)
        hi = np.full(len(pairs), el.shape[0], dtype=np.int64)
    else:
        etas = np.zeros((len(pairs), 1))
        wetas = np.ones((len(pairs), 1))
        lo, hi = raplist(alpha, pairs.y, reach)
    return _Setup(el, pairs, lo, hi, np.ascontiguousarray(etas), np.ascontiguousarray(wetas), boost, float(m),
                  int(stat), viscous(surface, bulk))


def _run_moments(st: _Setup) -> np.ndarray:
    p = st.pairs
    return _moments_kernel(st.el, p.kt, p.phi, p.y, st.m, st.lo, st.hi, st.etas, st.wetas, st.boost, st.stat,
                           st.visc)


def corr(st: _Setup, q_out: np.ndarray, q_side: np.ndarray, q_long: np.ndarray) -> np.ndarray:
    """|I_k(q)|^2 for every pair momentum k of the set-up on the grid of its K_T bin: q_out (nbin, no), q_side (nbin,
    ns), q_long (nbin, nl) [GeV]. Returns (nk, no, ns, nl) (S without its constant factor)."""
    p = st.pairs
    b = p.bin
    qo, qs, ql = (np.ascontiguousarray(np.asarray(q, dtype=float)[b] / HBARC) for q in (q_out, q_side, q_long))
    return _corr_kernel(st.el, p.kt, p.phi, p.y, st.m, st.lo, st.hi, st.etas, st.wetas, st.boost, st.stat, st.visc,
                        qo, qs, ql)


def _bin_moments(mom: np.ndarray, pairs: PairMomenta, nbin: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per bin: the pair-weighted central moments (nbin, 5) = R_o^2, R_s^2, R_l^2, R_os^2, R_ol^2 [fm^2], the
    mean emission sum_k w_k I_k(0) (nbin,) and the pair normalisation sum_k w_k I_k(0)^2 (nbin,)."""
    s0 = mom[:, 0]
    safe = np.where(s0 > 0, s0, 1.0)
    ma, mb, mc = mom[:, 1] / safe, mom[:, 2] / safe, mom[:, 3] / safe
    var = np.column_stack([mom[:, 4] / safe - ma * ma, mom[:, 5] / safe - mb * mb, mom[:, 6] / safe - mc * mc,
                           mom[:, 7] / safe - ma * mb, mom[:, 8] / safe - ma * mc])
    pw = pairs.weight * s0 * s0
    out = np.zeros((nbin, 5))
    mean = np.zeros(nbin)
    norm = np.zeros(nbin)
    for j in range(nbin):
        sel = pairs.bin == j
        norm[j] = np.sum(pw[sel])
        mean[j] = np.sum(pairs.weight[sel] * s0[sel])
        if norm[j] > 0:
            out[j] = np.sum(pw[sel, None] * var[sel], axis=0) / norm[j]
    return out, mean, norm


def evghbt(surface: FreezeoutSurface, m: float = PION_MASS, kt: Sequence[float] = DEFAULT_KT, y_window: float = 0.5,
           *, g: float = 1.0, stat: int = 1, n_phi: int = N_PHI, n_y: int = N_Y, n_eta: int = N_ETA, n_q: int = N_Q,
           q_max: float | None = None, q_reach: float = Q_REACH, n_cut: float = N_CUT, fit: bool = True,
           bulk: BulkCorrection | None = None) -> HBTResult:
    """HBT radii of identical bosons of mass m [GeV] (default pi+: g = 1, Bose) from the freeze-out surface.

    kt: the K_T values [GeV] (each bin is evaluated at its K_T); y_window: pairs with |Y| <= y_window (3+1D; a 2+1D
    surface uses Y = 0, exact by boost invariance); n_phi pair azimuths (1: K along x), n_y pair rapidities, n_eta
    eta_s nodes (2+1D); q grid: 2 n_q + 1 points in q_o and q_s, n_q + 1 in q_l >= 0, to q_max [GeV] (None: q_reach
    hbar c/R_moment per axis); n_cut: e-folds of the thermal factor kept by raplist(); fit: do the Gaussian fit;
    bulk: the bulk correction of the surface's elements (:func:`..hadrons.bulk.bulk_correction`; the shear delta f
    comes from the surface's ``pifz``). Returns a :class:`~spherio_cli.hbt.fit.HBTResult` (module docstring for
    the method).
    """
    from .fit import HBTResult, fit_gaussian

    if int(n_q) < 1:
        raise ValueError(f"evghbt: n_q must be >= 1, got {n_q}")
    st = _setup(surface, m, kt, y_window, n_phi, n_y, n_eta, n_cut, stat, bulk)
    kts = np.asarray(kt, dtype=float).ravel()
    nbin = kts.size
    mom = _run_moments(st)
    var, mean, norm = _bin_moments(mom, st.pairs, nbin)
    if np.any(norm <= 0):
        bad = kts[norm <= 0].tolist()
        raise ValueError(f"evghbt: no emission at K_T = {bad} GeV (every K.dSigma <= 0 in the rapidity window)")
    rad = np.sqrt(np.maximum(var[:, :3], 0.0))
    steps = np.arange(-int(n_q), int(n_q) + 1) / int(n_q)
    if q_max is None:
        qm = q_reach * HBARC / np.maximum(rad, MIN_RADIUS)
    else:
        if not (np.isfinite(q_max) and q_max > 0):
            raise ValueError(f"evghbt: q_max must be > 0 GeV, got {q_max}")
        qm = np.full((nbin, 3), float(q_max))
    q_out = qm[:, 0, None] * steps[None, :]
    q_side = qm[:, 1, None] * steps[None, :]
    q_long = qm[:, 2, None] * steps[None, int(n_q):]
    abs2 = corr(st, q_out, q_side, q_long)
    c2 = np.empty((nbin, q_out.shape[1], q_side.shape[1], q_long.shape[1]))
    for j in range(nbin):
        sel = st.pairs.bin == j
        c2[j] = 1.0 + np.tensordot(st.pairs.weight[sel], abs2[sel], axes=1) / norm[j]
    counts = np.array([np.mean(st.hi[st.pairs.bin == j] - st.lo[st.pairs.bin == j]) for j in range(nbin)])
    fits = [fit_gaussian(q_out[j], q_side[j], q_long[j], c2[j], guess=var[j, :4]) if fit else None
            for j in range(nbin)]
    return HBTResult.build(kts, float(m), c2, q_out, q_side, q_long, var, mean * g / (2 * np.pi) ** 3 / HBARC3,
                           fits, counts, {"dim": int(surface.dim), "y_window": 0.0 if st.boost else float(y_window),
                                          "n_phi": int(n_phi), "n_y": 1 if st.boost or y_window == 0 else int(n_y),
                                          "n_eta": int(n_eta) if st.boost else 0, "n_cut": float(n_cut),
                                          "g": float(g), "stat": int(stat), "elements": len(surface)})
