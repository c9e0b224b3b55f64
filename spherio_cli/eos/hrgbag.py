"""ieos 01 / 02: MIT bag QGP (u, d, s massless) + excluded-volume hadron resonance gas, first-order transition at
finite baryon chemical potential (eosph_original() / eosph_strangeness() of SPheRIO).

Phases (docs/eos.md): the hadron phase is :func:`..hadrons.excluded.ev_hrg` with v = excluded_volume(rhadron),
the QGP :class:`.qgp.BagQGP` (B^(1/4) = bagconst, N_f = 3). ieos 01 ("without strangeness"): mu_S = 0 in both
phases. ieos 02: local strangeness neutrality in each phase separately (hadrons: mu_S from neutral_mu_s; QGP:
mu_S = mu_B/3, i.e. mu_s = 0); as n_S = 0 in both, each phase is a function P(T, mu_B) with dP/dT = s and
dP/dmu_B = n_B, and the Gibbs conditions are equal T, mu_B and P (mu_S differs between the phases).

at_T is exact (the phase of larger pressure). The entropy representation (what the hydro reads) is a TABLE
(``table.tabulate``) of an entropy representation built as follows: (a) ln P_H of the hadron phase on a grid in
(ln T, mu_B), T in [0.015, 0.2] GeV, mu_B in [0, 1] GeV, interpolated by a quintic RectBivariateSpline (s, n_B and
the second derivatives for c_s^2 from its derivatives, so the thermodynamics is consistent); (b) the phase boundary
T_c(mu_B) on a fine mu_B grid by Newton's method on the exact P_Q - P_H, with both phases' s, n_B, e on it (cubic
splines in mu_B; T_c and P_c cubic Hermite with the exact Clausius-Clapeyron slopes); (c) at (s, r = n_B/s): the
hadron phase if s <= s_H on the boundary point whose hadron n_B/s is r (Newton in (ln T, mu_B) on the spline),
the QGP if s >= s_Q on the boundary point whose QGP n_B/s is r (closed form: n_B/s depends on mu_q/T only), else
the mixed phase: on the boundary at the mu_B where lambda n_Q + (1 - lambda) n_H = r s with
lambda = (s - s_H)/(s_Q - s_H) (bisection along the boundary), T = T_c, P = P_c, e = lambda e_Q + (1 - lambda)
e_H. In the mixed phase at fixed r the state moves along the boundary, so c_s^2 = (dP_c/dmu_B)/((T + mu_B r)
ds/dmu_B) there (analytic along the boundary splines; exactly 0 at n_B = 0). The QGP fraction channel is lambda.
"""

from __future__ import annotations

import functools
import math
import time
from typing import ClassVar

import numpy as np
from scipy.interpolate import CubicHermiteSpline, CubicSpline, RectBivariateSpline

from ..hadrons.excluded import TOL_P, EVThermo, ev_hrg, excluded_volume, neutral_state
from ..units import HBARC3
from . import cache
from .base import EOS, HADRONIC, MIXED, OUT_OF_RANGE, QGP, ArrayLike, Kernel, State, as_array, register
from .qgp import BagQGP
from .table import accuracy, tabulate

T_GRID = (0.015, 0.2, 131)  # hadron-phase interpolant: ln T from 0.02 to 0.2 GeV
MU_GRID = (0.0, 1.0, 161)  # and mu_B [GeV]
MU_C = {False: (0.0, 1.4, 281), True: (0.0, 1.2, 241)}  # the phase boundary T_c(mu_B), 01 / 02
# (02: the neutral hadron gas's mu_S reaches the kaon mass, kaon condensation, at mu_B ~ 1.3 GeV)
T_TABLE = (0.06, 0.65)  # the table's s range: s(T, mu_B = 0) of these
NX, NR = 360, 61
R_MAX = {False: 0.1, True: 0.07}  # the table's largest n_B/s, 01 / 02 (the phase boundary's reach in mu_B)


def _hadron(neutral: bool, v: float, T: np.ndarray, mu: np.ndarray, widths: bool = False,
            near: tuple[EVThermo, np.ndarray] | None = None) -> tuple[EVThermo, np.ndarray]:
    """The exact hadron phase (EVThermo) at (T, mu_B) and its mu_S (``widths``: resonances over their Breit-Wigner
    masses, :func:`..hadrons.thermal.hrg`); ``near``: the phase at nearby points, where the searches start."""
    if neutral:
        return neutral_state(T, mu, v=v, widths=widths, muS0=None if near is None else near[1])
    return (ev_hrg(T, mu, 0.0, v=v, widths=widths, P0=None if near is None else near[0].P),
            np.zeros(np.broadcast(T, mu).shape))


class Built:
    """The exact phases, the hadron interpolant, the phase boundary and the table of one (bagconst, rhadron,
    widths)."""

    def __init__(self, bag14: float, rhadron: float, neutral: bool, widths: bool = False):
        t0 = time.perf_counter()
        self._lams: dict[int, np.ndarray] = {}
        self.bag14, self.rhadron, self.neutral, self.widths = bag14, rhadron, neutral, widths
        self.v = float(excluded_volume(rhadron))
        self.qgp = BagQGP(bag14, nf=3)
        self.k = 2.0 if neutral else 3.0  # quark flavours carrying mu_q = mu_B/3 (02: the s quark has mu_s = 0)
        # (a) the hadron phase on a grid
        self.x = np.linspace(math.log(T_GRID[0]), math.log(T_GRID[1]), T_GRID[2])
        self.mu = np.linspace(*MU_GRID[:2], MU_GRID[2])
        TT, MM = np.meshgrid(np.exp(self.x), self.mu, indexing="ij")
        h, mus = _hadron(neutral, self.v, TT, MM, widths)
        self.spl = RectBivariateSpline(self.x, self.mu, np.log(h.P), kx=5, ky=5, s=0)
        self.mus_spl = RectBivariateSpline(self.x, self.mu, mus, kx=5, ky=5, s=0) if neutral else None
        lns_grid, r_grid = np.log(h.s), h.nB / h.s
        self._rows = (lns_grid, r_grid)
        # (b) the phase boundary
        mc = np.linspace(*MU_C[neutral][:2], MU_C[neutral][2])
        tc = 0.15 - 0.03 * mc  # near T_c(mu_B) of both (0.150 at 0, 0.12 at 1 GeV, 0.108 at 1.4 GeV)
        last = None
        for _ in range(40):
            hp, hmus = last = _hadron(neutral, self.v, tc, mc, widths, last)
            qp = self._qgp(tc, mc)
            step = (qp.P - hp.P) / (qp.s - hp.s)
            tc = tc - step
            if np.max(np.abs(step)) < 1e-15:
                break
        hp, hmus = _hadron(neutral, self.v, tc, mc, widths, last)
        qp = self._qgp(tc, mc)
        self.Tc = float(tc[0])
        self.boundary = dict(mu=mc, T=tc, P=hp.P, sH=hp.s, nH=hp.nB, eH=hp.e, sQ=qp.s, nQ=qp.nB, eQ=qp.e)
        dtc = -(qp.nB - hp.nB) / (qp.s - hp.s)  # Clausius-Clapeyron
        self.Tc_spl = CubicHermiteSpline(mc, tc, dtc)
        self.Pc_spl = CubicHermiteSpline(mc, hp.P, hp.nB + hp.s * dtc)
        self.b_spl = {f: CubicSpline(mc, self.boundary[f]) for f in ("sH", "nH", "eH", "sQ", "nQ", "eQ")}
        self.muS_H_spl = CubicSpline(mc, hmus)
        rH, rQ = hp.nB / hp.s, qp.nB / qp.s
        self.r_cover = float(min(rH[-1], rQ[-1]))
        self.r_max = R_MAX[neutral]
        if self.r_cover < self.r_max:
            raise ValueError(f"hrgbag: the phase boundary covers n_B/s <= {self.r_cover:.3g} only")
        # (c) the table
        s_lo = float(self.hadron_at(np.array(T_TABLE[0]), np.array(0.0))[0])
        s_hi = float(self._qgp(np.array(T_TABLE[1]), np.array(0.0)).s)
        self.s_lo, self.s_hi = s_lo, s_hi
        self.kernel = tabulate(self.at_s, s_lo, s_hi, NX, self.r_max, NR, qgp_fraction=lambda st: self._lams[id(st)],
                               align=(float(hp.s[0]), float(qp.s[0])), rho=self.rho)
        self._lams.clear()
        self.rtol, self.cs2_atol = accuracy(self.kernel, self.at_s)
        k0 = Kernel(self.kernel.kind, self.kernel.par, self.kernel.table[:, :1].copy())
        self.rtol0, self.cs2_atol0 = accuracy(k0, self.at_s)
        self.build_s = time.perf_counter() - t0

    def rho(self, s: np.ndarray) -> np.ndarray:
        """The n_B/s scale of the table's baryon coordinate at entropy s: T chi_B / s at mu_B = 0 (chi_B =
        dn_B/dmu_B), so that mu_B/T ~ asinh(r/rho) (exact for Boltzmann baryons); in the mixed phase at n_B = 0,
        ln rho linear in ln s between its two ends."""
        b = self.boundary
        sH, sQ = float(b["sH"][0]), float(b["sQ"][0])
        a = 64 * math.pi**2 / 90 + 3 * 7 * math.pi**2 / 15
        rho_q = self.k / (9 * a)  # the QGP: r = (k/3)(u + u^3/pi^2)/(a + k u^2), mu_B/T = 3u

        def rho_h(si: np.ndarray) -> np.ndarray:
            T, _mu = self._solve_hadron(si, np.zeros_like(si))
            _s, _n, _P, _sT, _sm, nm = self.hadron_at(T, np.zeros_like(T), second=True)
            return T * nm / si

        out = np.full(s.shape, rho_q)
        had, mix = s <= sH, (s > sH) & (s < sQ)
        if had.any():
            out[had] = rho_h(s[had])
        if mix.any():
            w = np.log(s[mix] / sH) / math.log(sQ / sH)
            out[mix] = np.exp((1 - w) * np.log(rho_h(np.array([sH]))[0]) + w * math.log(rho_q))
        return out

    # ---- phases -------------------------------------------------------------------------------------------
    def _qgp(self, T: np.ndarray, mu: np.ndarray):
        return self.qgp(T, mu, mu / 3 if self.neutral else 0.0)

    def hadron_at(self, T: np.ndarray, mu: np.ndarray, second: bool = False):
        """The hadron interpolant at (T, mu_B): s, n_B, P (and the second derivatives of P)."""
        x = np.log(T)
        f = self.spl.ev(x, mu)
        fx, fm = self.spl.ev(x, mu, dx=1), self.spl.ev(x, mu, dy=1)
        P = np.exp(f)
        s, n = P * fx / T, P * fm
        if not second:
            return s, n, P
        fxx, fxm, fmm = self.spl.ev(x, mu, dx=2), self.spl.ev(x, mu, dx=1, dy=1), self.spl.ev(x, mu, dy=2)
        sT = P / T**2 * (fx**2 + fxx - fx)
        sm = P / T * (fm * fx + fxm)
        nm = P * (fm**2 + fmm)
        return s, n, P, sT, sm, nm

    def _solve_hadron(self, s: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(T, mu_B) of the hadron interpolant with entropy s and n_B = r s (flat arrays)."""
        lns_grid, r_grid = self._rows
        ls = np.log(s)
        L = np.empty((s.size, self.x.size))
        M = np.empty_like(L)
        for j in range(self.x.size):
            M[:, j] = np.interp(r, r_grid[j], self.mu)
            L[:, j] = np.interp(M[:, j], self.mu, lns_grid[j])
        j = np.clip(np.sum(L < ls[:, None], axis=1) - 1, 0, self.x.size - 2)
        idx = np.arange(s.size)
        w = np.clip((ls - L[idx, j]) / (L[idx, j + 1] - L[idx, j]), 0.0, 1.0)
        x = self.x[j] + w * (self.x[j + 1] - self.x[j])
        mu = M[idx, j] + w * (M[idx, j + 1] - M[idx, j])
        for _ in range(40):
            T = np.exp(x)
            sh, nh, _P, sT, sm, nm = self.hadron_at(T, mu, second=True)
            f1, f2 = sh - s, nh - r * s
            # Jacobian in (x = ln T, mu): d/dx = T d/dT
            a11, a12, a21, a22 = T * sT, sm, T * sm, nm
            det = a11 * a22 - a12 * a21
            dx = -(f1 * a22 - a12 * f2) / det
            dm = -(a11 * f2 - a21 * f1) / det
            x, mu = x + np.clip(dx, -0.2, 0.2), np.maximum(mu + np.clip(dm, -0.1, 0.1), 0.0)
            if np.all(np.abs(dx) < 1e-14) and np.all(np.abs(dm) < 1e-14):
                break
        mu = np.where(r == 0, 0.0, mu)
        return np.exp(x), mu

    def _u_qgp(self, r: np.ndarray) -> np.ndarray:
        """u = mu_q/T of the QGP with n_B/s = r: r = (k/3)(u + u^3/pi^2)/(a + k u^2), a = s/T^3 at mu = 0."""
        a, k, pi2 = 64 * math.pi**2 / 90 + 3 * 7 * math.pi**2 / 15, self.k, math.pi**2
        lo, hi = np.zeros_like(r), np.full_like(r, 50.0)
        for _ in range(80):
            u = 0.5 * (lo + hi)
            big = (k / 3) * (u + u**3 / pi2) > r * (a + k * u**2)
            lo, hi = np.where(big, lo, u), np.where(big, u, hi)
        u = 0.5 * (lo + hi)
        for _ in range(2):  # Newton polish (smooth in r)
            g = (k / 3) * (u + u**3 / pi2) - r * (a + k * u**2)
            dg = (k / 3) * (1 + 3 * u**2 / pi2) - 2 * r * k * u
            u = u - g / dg
        return u

    def _bisect(self, fun, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Root of an increasing fun on [lo, hi] (vectorised bisection)."""
        for _ in range(64):
            m = 0.5 * (lo + hi)
            pos = fun(m) > 0
            lo, hi = np.where(pos, lo, m), np.where(pos, m, hi)
        return 0.5 * (lo + hi)

    # ---- the exact entropy representation (what the table samples) ---------------------------------------
    def at_s(self, s_in: ArrayLike, nb_in: ArrayLike) -> State:
        s_in, nb_in = np.broadcast_arrays(as_array(s_in), as_array(nb_in))
        shape = s_in.shape
        s, nb = s_in.ravel().copy(), nb_in.ravel().copy()
        bad = ~(np.isfinite(s) & np.isfinite(nb) & (s > 0) & (nb >= 0))
        s[bad], nb[bad] = 1.0, 0.0
        r = nb / s
        out = {f: np.zeros(s.size) for f in ("T", "muB", "muS", "e", "P", "cs2", "lam")}
        b = self.b_spl
        top = np.full_like(r, self.boundary["mu"][-1])
        muH = np.where(r > 0, self._bisect(lambda m: b["nH"](m) - r * b["sH"](m), np.zeros_like(r), top), 0.0)
        muQ = np.where(r > 0, self._bisect(lambda m: b["nQ"](m) - r * b["sQ"](m), np.zeros_like(r), top), 0.0)
        s_enter, s_exit = b["sH"](muH), b["sQ"](muQ)
        had = s <= s_enter
        qgp = (s >= s_exit) & ~had
        mix = ~had & ~qgp
        phase = np.where(had, HADRONIC, np.where(qgp, QGP, MIXED))
        if had.any():
            i = np.flatnonzero(had)
            T, mu = self._solve_hadron(s[i], r[i])
            _sh, _nh, P, sT, sm, nm = self.hadron_at(T, mu, second=True)
            with np.errstate(divide="ignore", invalid="ignore"):
                kk = np.where(r[i] > 0, -(sm - r[i] * sT) / (nm - r[i] * sm), 0.0)  # dmu/dT along the isentrope
            cs2 = (s[i] + r[i] * s[i] * kk) / (T * (sT + sm * kk) + mu * (sm + nm * kk))
            out["T"][i], out["muB"][i], out["cs2"][i] = T, mu, cs2
            out["e"][i] = T * s[i] + mu * r[i] * s[i] - P
            if self.mus_spl is not None:
                out["muS"][i] = self.mus_spl.ev(np.log(T), mu)
        if qgp.any():
            i = np.flatnonzero(qgp)
            u = self._u_qgp(r[i])
            a = 64 * math.pi**2 / 90 + 3 * 7 * math.pi**2 / 15
            T = (s[i] * HBARC3 / (a + self.k * u**2)) ** (1 / 3)
            mu = 3 * u * T
            q = self._qgp(T, mu)
            out["T"][i], out["muB"][i], out["cs2"][i], out["lam"][i] = T, mu, 1.0 / 3.0, 1.0
            out["e"][i] = T * s[i] + mu * r[i] * s[i] - q.P
            out["muS"][i] = mu / 3 if self.neutral else 0.0
        if mix.any():
            i = np.flatnonzero(mix)
            ri, si = r[i], s[i]

            def lam_s(m: np.ndarray, d: int = 0):
                a_, b_, c_, d_ = b["sH"](m), b["sQ"](m), b["nH"](m), b["nQ"](m)
                num, den = ri * a_ - c_, d_ - c_ - ri * (b_ - a_)
                lam = num / den
                if d == 0:
                    return lam, a_ + lam * (b_ - a_)
                a1, b1, c1, d1 = b["sH"](m, 1), b["sQ"](m, 1), b["nH"](m, 1), b["nQ"](m, 1)
                lam1 = ((ri * a1 - c1) - lam * (d1 - c1 - ri * (b1 - a1))) / den
                return lam, a1 + lam1 * (b_ - a_) + lam * (b1 - a1)

            r0 = ri == 0
            lo, hi = np.minimum(muH[i], muQ[i]), np.maximum(muH[i], muQ[i])
            sgn = np.where(muQ[i] >= muH[i], 1.0, -1.0)
            with np.errstate(divide="ignore", invalid="ignore"):
                m = self._bisect(lambda m_: sgn * (lam_s(m_)[1] - si), lo, hi)
                for _ in range(2):
                    m = np.where(r0, 0.0, m - (lam_s(m)[1] - si) / lam_s(m, 1)[1])
                lam, _s = lam_s(m)
                ds = lam_s(m, 1)[1]
            a0, b0 = b["sH"](0.0), b["sQ"](0.0)
            lam = np.where(r0, (si - a0) / (b0 - a0), lam)
            T, P = self.Tc_spl(m), self.Pc_spl(m)
            with np.errstate(divide="ignore", invalid="ignore"):
                cs2 = np.where(r0, 0.0, self.Pc_spl(m, 1) / ((T + m * ri) * ds))
            out["T"][i], out["muB"][i], out["P"][i], out["cs2"][i], out["lam"][i] = T, m, P, cs2, lam
            out["e"][i] = lam * b["eQ"](m) + (1 - lam) * b["eH"](m)
            if self.neutral:
                out["muS"][i] = (1 - lam) * self.muS_H_spl(m) + lam * m / 3
        P = out["T"] * s + out["muB"] * nb - out["e"]
        for f in out:
            out[f][bad] = 0.0
        P[bad] = 0.0
        phase = np.where(bad, OUT_OF_RANGE, phase).astype(np.int8)
        sh = lambda a: a.reshape(shape)  # noqa: E731
        st = State(T=sh(out["T"]), muB=sh(out["muB"]), muS=sh(out["muS"]), e=sh(out["e"]), P=sh(P),
                     s=sh(np.where(bad, 0.0, s)), nB=sh(np.where(bad, 0.0, nb)), nS=np.zeros(shape),
                     cs2=sh(out["cs2"]), phase=phase.reshape(shape))
        if len(self._lams) < 8 and not hasattr(self, "kernel"):
            self._lams[id(st)] = sh(out["lam"])
        return st


@functools.lru_cache(maxsize=4)
def built(bag14: float, rhadron: float, neutral: bool, widths: bool = False) -> Built:
    return Built(bag14, rhadron, neutral, widths)


# what a cached table depends on (eos/cache.py): these sources and the hadron table
SOURCES = ("eos/hrgbag.py", "eos/table.py", "eos/lookup.py", "eos/kernel.py", "eos/qgp.py", "hadrons/excluded.py",
           "hadrons/thermal.py", "hadrons/species.py", "hadrons/table.py", "hadrons/pdg-urqmd_v3.3+.dat")
_SUMMARY = ("Tc", "Tc03", "mu_top", "r_max", "rtol", "cs2_atol", "rtol0", "cs2_atol0", "build_s")


def _table(bag14: float, rhadron: float, neutral: bool, widths: bool) -> tuple[Kernel, dict[str, float], bool]:
    """The hydro's table and its landmarks, from the disk cache or built (and then cached); True if cached."""
    name, params = f"hrgbag-{'02' if neutral else '01'}", {"bagconst": bag14, "rhadron": rhadron}
    if widths:
        params["widths"] = 1.0
    got = cache.load(name, params, SOURCES)
    if got is not None and {"kind", "par", "table", *_SUMMARY} <= set(got):
        kern = Kernel(int(got["kind"]), got["par"], got["table"])
        return kern, {f: float(got[f]) for f in _SUMMARY}, True
    b = built(bag14, rhadron, neutral, widths)
    summary = dict(Tc=b.Tc, Tc03=float(b.Tc_spl(0.3)), mu_top=float(b.boundary["mu"][-1]), r_max=b.r_max,
                   rtol=b.rtol, cs2_atol=b.cs2_atol, rtol0=b.rtol0, cs2_atol0=b.cs2_atol0, build_s=b.build_s)
    cache.store(name, params, SOURCES, {"kind": np.array(b.kernel.kind), "par": b.kernel.par,
                                        "table": b.kernel.table, **{f: np.array(v) for f, v in summary.items()}})
    return b.kernel, summary, False


@register(1)
class HRGBagEOS(EOS):
    """ieos 01: MIT bag QGP (N_f = 3) + excluded-volume HRG, mu_B, mu_S = 0 (module docstring)."""

    ieos = 1
    title = "MIT bag QGP (N_f = 3) + excluded-volume hadron resonance gas, first-order transition, mu_S = 0"
    has_baryon = True
    neutral: ClassVar[bool] = False
    pressure_rtol: ClassVar[float] = TOL_P  # ev_hrg's Newton stops at a P step below TOL_P P

    def __init__(self, bagconst: float = 0.220, rhadron: float = 0.3, widths: bool = False, **_: object):
        self.bag14, self.rhadron, self.widths = float(bagconst), float(rhadron), bool(widths)
        self.v = float(excluded_volume(self.rhadron))
        self.qgp = BagQGP(self.bag14, nf=3)
        self._kernel, self.summary, self.cached = _table(self.bag14, self.rhadron, self.neutral, self.widths)
        self.Tc = self.summary["Tc"]
        self.lookup_rtol, self.cs2_atol = self.summary["rtol"], self.summary["cs2_atol"]  # type: ignore[misc]

    @property
    def parts(self) -> Built:
        """The exact phases, the boundary and the hadron interpolant (built on first use when the table came
        from the cache)."""
        return built(self.bag14, self.rhadron, self.neutral, self.widths)

    def at_T(self, T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0) -> State:
        """The stable phase at (T, mu_B): the larger pressure (mu_S: 0, or each phase's neutral one in 02)."""
        t, mb, _ = np.broadcast_arrays(as_array(T), as_array(muB), as_array(muS))
        h, hmus = _hadron(self.neutral, self.v, t, mb, self.widths)
        qmus = mb / 3 if self.neutral else np.zeros_like(t)
        q = self.qgp(t, mb, qmus)
        pick = q.P > h.P
        z = np.zeros_like(t)

        def w(a: np.ndarray, b: np.ndarray) -> np.ndarray:
            return np.where(pick, a, b)

        ns = w(q.nS, h.nS)
        return State(T=t.copy(), muB=mb.copy(), muS=w(qmus, hmus), e=w(q.e, h.e), P=w(q.P, h.P), s=w(q.s, h.s),
                     nB=w(q.nB, h.nB), nS=ns, cs2=w(1.0 / 3.0 + z, self._cs2_hadron(t, mb)),
                     phase=np.where(pick, QGP, HADRONIC).astype(np.int8))

    def _hadron(self, T: np.ndarray, mu: np.ndarray) -> EVThermo:
        return _hadron(self.neutral, self.v, T, mu, self.widths)[0]

    def _cs2_hadron(self, T: np.ndarray, mu: np.ndarray) -> np.ndarray:
        """c_s^2 = dP/de at fixed s/n_B of the exact hadron phase, from central differences of its s and n_B
        (relative steps 1e-4: ~1e-8 truncation; a label in at_T, the hydro's c_s^2 is the table's)."""
        t = np.where(T > 0, T, 1.0)
        dT, dm = 1e-4 * t, 1e-4 * np.maximum(t, mu)
        hi, lo = (self._hadron(t + dT, mu), self._hadron(t - dT, mu))
        up, dn = (self._hadron(t, mu + dm), self._hadron(t, mu - dm))
        h = self._hadron(t, mu)
        sT, sm = (hi.s - lo.s) / (2 * dT), (hi.nB - lo.nB) / (2 * dT)  # ds/dT, ds/dmu = dn/dT
        nm = (up.nB - dn.nB) / (2 * dm)
        s, n = h.s, h.nB
        r = n / s
        with np.errstate(divide="ignore", invalid="ignore"):
            k = np.where(mu > 0, -(sm - r * sT) / (nm - r * sm), 0.0)  # dmu/dT along the isentrope
            c = (s + n * k) / (t * (sT + sm * k) + mu * (sm + nm * k))
        return np.where((T > 0) & np.isfinite(c), c, 0.0)

    def exact_at_s(self, s: ArrayLike, nB: ArrayLike = 0.0) -> State:
        """The entropy representation the table samples (interpolated hadron phase, exact QGP, Gibbs mixed)."""
        return self.parts.at_s(s, nB)

    def kernel(self) -> Kernel:
        return self._kernel

    def checks(self) -> list[str]:
        p = self.summary
        tab = self._kernel.table
        x0, dx = self._kernel.par[:2]
        how = "read from the cache" if self.cached else f"built in {p['build_s']:.1f} s"
        return [*super().checks(),
                f"B^(1/4) = {self.bag14:g} GeV (N_f = 3), hadron radius r = {self.rhadron:g} fm "
                f"(v = {self.v:.6g} fm^3); resonances "
                + ("over their Breit-Wigner masses (switch widths)" if self.widths else "at their pole masses"),
                f"T_c(mu_B = 0) = {1e3 * p['Tc']:.3f} MeV, T_c(mu_B = 0.3 GeV) = {1e3 * p['Tc03']:.3f} MeV; "
                f"phase boundary tabulated for mu_B in [0, {p['mu_top']:g}] GeV",
                f"table: {tab.shape[2]} x {tab.shape[1]} points, s in [{np.exp(x0):.4g}, "
                f"{np.exp(x0 + dx * (tab.shape[2] - 1)):.4g}] fm^-3, n_B/s in [0, {p['r_max']:g}]; "
                f"e, P, T within {self.lookup_rtol:.1e} (relative), c_s^2 within {self.cs2_atol:.1e} "
                f"(n_B = 0 row: {p['rtol0']:.1e}); {how}"]


@register(2)
class HRGBagNeutralEOS(HRGBagEOS):
    """ieos 02: as 01 with local strangeness neutrality in each phase (module docstring)."""

    ieos = 2
    title = ("MIT bag QGP (N_f = 3) + excluded-volume hadron resonance gas, first-order transition, "
             "strangeness neutrality")
    neutral: ClassVar[bool] = True
