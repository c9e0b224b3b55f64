"""ieos 01, 02: SPheRIO's 13 EOS files from the exact phases of the hadron resonance gas + bag EOS (:class:`_HRGBag`).

Over 500 lines: it is one class, _HRGBag (493 lines: the phases, their boundary and the files), kept whole.

Called by :func:`.tablebuild.tables`; the layout, the methods and the decisions: the module docstring of
:mod:`.tablebuild`; the grids, the tolerances and the helpers it shares with ieos 03: :mod:`.tablebuild_common`.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from ..units import HBARC3
from . import files
from .tablebuild_common import (
    E_MAX,
    MAX_ITER,
    N_BDY0,
    N_INNER,
    N_OUTER,
    NB0_MIN,
    NB_MIN,
    STABL_MU,
    STABL_T,
    T_ZERO,
    TOL,
    Rec,
    Tables,
    _put,
    _rows,
    _secant,
    _stabl2,
    _take,
)

MU_STEP = 0.005
MU_REACH = {False: 1.4, True: 1.2}
"""How far in mu_B [GeV] the boundary is solved for 01 / 02 (as in hrgbag); kept while T_c falls."""
N_FRACTION = 0.9
HADRON_NOISE = 1e-13
"""The relative precision of a hadron-gas state (mu_S to 1e-13 (|mu_S| + |mu_B|), P to 1e-14): residuals that
involve the hadron gas allow it on top of TOL."""
N_ABS = 1e-16
"""Absolute residual allowed in n_B [fm^-3] on top of TOL: the hadron gas's n_B is a difference of baryons and
antibaryons, ~1e-17 fm^-3 of round-off near mu_B = 0."""
COARSE = (32, 64)
"""The exact hadron gas on this (T, mu_B) grid gives the starting points of the 2-d inversions."""

_PI2 = math.pi**2
_A = 16 * _PI2 / 90 + 3 * 7 * _PI2 / 60  # P/T^4 of gluons and 3 massless quark flavours at mu = 0


def _xfs(nS: np.ndarray, nB: np.ndarray, limit: float) -> np.ndarray:
    """n_S / n_B, and its mu_B -> 0 limit where n_B = 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(nB != 0, nS / np.where(nB != 0, nB, 1.0), limit)


def _ln_sinh(nu: np.ndarray) -> np.ndarray:
    """ln sinh(nu) for nu > 0, without overflow."""
    return nu + np.log1p(-np.exp(-2 * nu)) - math.log(2.0)


# ------------------------------------------------------------------------------------------------------------
# ieos 01 / 02
# ------------------------------------------------------------------------------------------------------------


class _Warm:
    """The last states of an iteration, by point, to warm-start the hadron gas at the next trial point."""

    def __init__(self, n: int):
        self.n = n
        self.rec: Rec | None = None

    def get(self, idx: np.ndarray) -> Rec | None:
        return None if self.rec is None else _take(self.rec, idx)

    def put(self, rec: Rec, idx: np.ndarray) -> None:
        self.rec = _put(self.rec, rec, idx, self.n)


class _HRGBag:
    """The exact phases of ieos 01 / 02, their boundary, and the tables (tablebuild's module docstring)."""

    def __init__(self, bag14: float, rhadron: float, neutral: bool):
        from ..hadrons.excluded import excluded_volume
        from ..hadrons.species import load_species
        from .qgp import BagQGP

        self.neutral = neutral
        self.v = float(excluded_volume(rhadron))
        self.quarks = BagQGP(bag14, nf=3)
        self.B = self.quarks.B
        self.k = 2.0 if neutral else 3.0  # flavours with mu_q = mu_B/3 (02: the s quark has mu_s = 0)
        tab = load_species()
        self.m_kaon = float(np.min(tab.mass[tab.hadron & (tab.stat == 1) & (tab.S != 0)]))

    # ---- the exact phases ----------------------------------------------------------------------------------
    def hadron(self, T: np.ndarray, mu: np.ndarray, warm: Rec | None = None, tol: np.ndarray | float = 0.0
               ) -> Rec:
        """The excluded-volume hadron gas at (T, mu_B), mu_S = 0 (01) or strangeness-neutral (02).

        The equations of ``ev_hrg`` / ``neutral_mu_s`` (:mod:`..hadrons.excluded`), solved as its ``_neutral``
        does: one ``hrg`` call a round gives a Newton step for P = P^id(T, mu - v P) and n_S at the trial mu_S,
        which is moved by the secant method (bracketed, bisection as the fallback). Two differences: the
        iteration starts from ``warm`` (the state at a nearby point: its mu_S, P and secant slope) where given,
        which takes 2-4 rounds instead of 8-35 (``hrg`` costs ~40 ms a call); and it also stops when the steps no
        longer shrink below 1e-12 P: near the onset of the nucleons' Fermi sea at low T (T = 0.012 GeV,
        mu_B = 0.939 GeV) the pressure of ``hrg`` has ~1.2e-14 of noise, where excluded.py's Newton (stopping at
        1e-14) never stops. The state is that of the last ``hrg`` call with P + dP (consistent with the Euler
        relation, as in ev_hrg); mu_S is converged to 1e-13 (|mu_S| + |mu_B|), |n_S| to ~1e-13 n_B. ``tol`` > 0
        stops at that relative step instead (for the early, far-off iterates of an outer iteration).
        """
        from scipy import special

        from ..hadrons.thermal import hrg

        T, mu = (np.ascontiguousarray(a, dtype=float).ravel().copy() for a in np.broadcast_arrays(T, mu))
        n, v = T.size, self.v
        tol_p = np.maximum(np.broadcast_to(np.asarray(tol, dtype=float), (n,)), 1e-14)
        tol_x = np.maximum(tol_p, 1e-13)
        neutral = self.neutral
        if warm is not None:
            x, P, slope = (np.array(warm[f], dtype=float) for f in ("muS", "P", "slope"))
        else:
            x = 0.25 * mu if neutral else np.zeros(n)  # the HRG's mu_S/mu_B is 0.2-0.33
            ideal = hrg(T, mu, x)
            lam = v * ideal.n
            with np.errstate(invalid="ignore", divide="ignore"):
                P = ideal.P * np.where(lam > 0, special.lambertw(lam).real / lam, 1.0)  # ev_hrg's start
            slope = np.full(n, np.nan)
        if not neutral:
            x[:] = 0.0
        x = np.where(mu == 0, 0.0, x)
        lo, hi = np.full(n, -np.inf), np.full(n, np.inf)
        xp, fp = np.full(n, np.nan), np.full(n, np.nan)
        dPp = np.full(n, np.inf)
        top = self.m_kaon  # |mu_S| < m_K: no kaon condensation
        out: Rec | None = None
        act = np.arange(n)
        for _ in range(4 * MAX_ITER):
            h = hrg(T[act], mu[act], x[act], mu0=-v * P[act])
            D = 1.0 + v * h.n
            dP = (h.P - P[act]) / D
            Pn = np.maximum(P[act] + dP, 0.0)
            xa = x[act]
            rel = np.abs(dP) / np.where(Pn > 0, Pn, 1.0)
            pconv = (rel <= tol_p[act]) | ((rel <= 1e-12) & (rel >= 0.5 * dPp[act]))
            if neutral:
                f = h.nS / D
                lo[act] = np.where(f < 0, np.maximum(lo[act], xa), lo[act])
                hi[act] = np.where(f > 0, np.minimum(hi[act], xa), hi[act])
                with np.errstate(divide="ignore", invalid="ignore"):
                    sec = (f - fp[act]) / (xa - xp[act])
                sl = np.where(np.isfinite(sec) & (sec > 0), sec, slope[act])
                with np.errstate(divide="ignore", invalid="ignore"):
                    nx = np.where(np.isfinite(sl) & (sl > 0), xa - f / sl, np.nan)
                probe = xa - np.sign(f) * 1e-3 * np.maximum(mu[act], T[act])  # no slope yet
                nx = np.where(np.isnan(nx), probe, nx)
                la, ha = lo[act], hi[act]
                inside = (nx > la) & (nx < ha)
                nx = np.where(np.isfinite(la) & np.isfinite(ha) & ~inside, 0.5 * (la + ha), nx)
                nx = np.clip(nx, 0.5 * (xa - top), 0.5 * (xa + top))
                nx = np.where((mu[act] == 0) | (f == 0), xa, nx)
                dx = np.abs(nx - xa)
                scale = np.abs(xa) + np.abs(mu[act])
                xconv = dx <= tol_x[act] * scale
                slope[act], xp[act], fp[act] = sl, xa, f
                Pn2 = np.maximum(Pn + f * (nx - xa), 0.0)  # dP/dmu_S = n_S
            else:
                nx, xconv, Pn2 = xa, np.ones(act.size, dtype=bool), Pn
            done = pconv & xconv
            dPp[act] = rel
            rec = dict(T=T[act], muB=mu[act], muS=xa, e=h.e / D, s=h.s / D, nB=h.nB / D, nS=h.nS / D, P=Pn,
                       denom=D, shift=-v * P[act], slope=slope[act])
            out = _put(out, rec, act, n)
            x[act], P[act] = np.where(done, xa, nx), np.where(done, P[act], Pn2)
            act = act[~done]
            if act.size == 0:
                assert out is not None
                zero = mu == 0  # n_B = n_S = 0 exactly there (the sums leave ~1e-17 of round-off)
                out["nB"], out["nS"] = np.where(zero, 0.0, out["nB"]), np.where(zero, 0.0, out["nS"])
                return out
        raise RuntimeError(f"eos tables: the hadron gas did not converge at T = {T[act[0]]} GeV, "
                           f"mu_B = {mu[act[0]]} GeV")

    def qgp(self, T: np.ndarray, mu: np.ndarray) -> Rec:
        T, mu = (np.ascontiguousarray(a, dtype=float).ravel() for a in np.broadcast_arrays(T, mu))
        mus = mu / 3 if self.neutral else np.zeros_like(T)
        q = self.quarks(T, mu, mus)
        return dict(T=T, muB=mu, muS=mus, e=q.e, s=q.s, nB=q.nB, nS=q.nS, P=q.P)

    # ---- the QGP in closed form ----------------------------------------------------------------------------
    def _x_bisect(self, g: Callable[[np.ndarray], np.ndarray], target: np.ndarray) -> np.ndarray:
        """x = mu_q/T with g(x) = target for an increasing g: bisection in ln x down to adjacent doubles."""
        lo, hi = np.full(target.shape, -40.0), np.full(target.shape, 12.0)
        for _ in range(120):
            m = 0.5 * (lo + hi)
            pos = g(np.exp(m)) > target
            lo, hi = np.where(pos, lo, m), np.where(pos, m, hi)
        return np.exp(0.5 * (lo + hi))

    def qgp_at(self, is_e: np.ndarray, q: np.ndarray, nB: np.ndarray) -> Rec:
        """The QGP at (e, n_B) where is_e, else at (s, n_B). With x = mu_q/T: n_B/s depends on x alone, and so
        does n_B^(4/3)/(P + B), where P + B = (e - B)/3."""
        k = self.k

        def g_e(x: np.ndarray) -> np.ndarray:
            return ((k / 3) * (x + x**3 / _PI2)) ** (4 / 3) / (_A + k * (x**2 / 2 + x**4 / (4 * _PI2)))

        def g_s(x: np.ndarray) -> np.ndarray:
            return (k / 3) * (x + x**3 / _PI2) / (4 * _A + k * x**2)

        p0 = (q - self.B) / 3 * HBARC3  # GeV^4, where is_e
        with np.errstate(invalid="ignore"):
            target = np.where(is_e, (nB * HBARC3) ** (4 / 3) / p0, nB / q)
        if np.any(is_e & ~(target < (k / (3 * _PI2)) ** (4 / 3) * 4 * _PI2 / k)):
            raise ValueError("eos tables: a QGP grid point lies below T = 0")
        x = self._x_bisect(lambda x: np.where(is_e, g_e(x), g_s(x)), target)
        with np.errstate(invalid="ignore"):
            Te = (p0 / (_A + k * (x**2 / 2 + x**4 / (4 * _PI2)))) ** 0.25
        Ts = (q * HBARC3 / (4 * _A + k * x**2)) ** (1 / 3)
        T = np.where(is_e, Te, Ts)
        return self.qgp(T, 3 * x * T)

    def qgp_at_T(self, T: float, nB: np.ndarray) -> Rec:
        """The QGP at temperature T with baryon density n_B: n_B = (k/3)(u T^2 + u^3/pi^2), u = mu_B/3."""
        c = 3 * nB * HBARC3 / self.k
        u = np.cbrt(_PI2 * c)  # T = 0: an upper bound; Newton decreases monotonically from it
        for _ in range(MAX_ITER):
            step = (u * T**2 + u**3 / _PI2 - c) / (T**2 + 3 * u**2 / _PI2)
            u = u - step
            if np.all(np.abs(step) <= 1e-16 * u):
                break
        return self.qgp(np.full(nB.shape, T), 3 * u)

    # ---- the phase boundary --------------------------------------------------------------------------------
    def _gibbs(self, mu: np.ndarray, T: np.ndarray, warm: Rec | None = None) -> tuple[Rec, Rec]:
        """Both phases on the boundary at mu_B: Newton's method on P_Q - P_H in T (dP/dT = s on each side)."""
        n = mu.size
        T = T.copy()
        act = np.arange(n)
        H: Rec | None = None
        Q: Rec | None = None
        last = np.full(n, np.inf)  # the last |step|/T
        for _ in range(MAX_ITER):
            w = warm if H is None else _take(H, act)  # H is None in the first iteration only
            far = float(np.max(last[act]))  # while T is still far off, the hadron gas need not be exact
            h = self.hadron(T[act], mu[act], w, tol=1e-3 * far if np.isfinite(far) and far > 1e-8 else 0.0)
            q = self.qgp(T[act], mu[act])
            H, Q = _put(H, h, act, n), _put(Q, q, act, n)
            step = (q["P"] - h["P"]) / (q["s"] - h["s"])
            rel = np.abs(step) / T[act]
            exact = not (np.isfinite(far) and far > 1e-8)
            conv = exact & ((rel <= 1e-15) | ((rel <= 1e-13) & (rel >= 0.5 * last[act])))
            last[act] = rel
            T[act[~conv]] -= step[~conv]
            act = act[~conv]
            if act.size == 0:
                assert H is not None and Q is not None
                return H, Q
        raise RuntimeError("eos tables: the phase boundary did not converge")

    def _boundary(self) -> None:
        mu = np.linspace(0.0, MU_REACH[self.neutral], round(MU_REACH[self.neutral] / MU_STEP) + 1)
        H, Q = self._gibbs(mu, 0.15 - 0.03 * mu)
        T = H["T"]
        rise = np.flatnonzero(np.diff(T) >= 0)
        last = int(rise[0]) if rise.size else mu.size - 1  # the T_c minimum
        keep = np.arange(last + 1)
        self.H, self.Q = _take(H, keep), _take(Q, keep)
        mu = mu[keep]
        self.mu_end = float(mu[-1])
        self.n_end = N_FRACTION * float(min(self.H["nB"][-1], self.Q["nB"][-1]))
        dT = -(self.Q["nB"] - self.H["nB"]) / (self.Q["s"] - self.H["s"])  # Clausius-Clapeyron
        self.T_spl = CubicHermiteSpline(mu, self.H["T"], dT)
        self.muS_spl, self.P_spl = CubicSpline(mu, self.H["muS"]), CubicSpline(mu, self.H["P"])
        self.spl = {f"{f}{side}": CubicSpline(mu, rec[f]) for side, rec in (("H", self.H), ("Q", self.Q))
                    for f in ("e", "s", "nB")}

    def gibbs(self, mu: np.ndarray, warm: Rec | None = None) -> tuple[Rec, Rec]:
        """Both phases on the exact boundary at mu_B (T from the nodes' Hermite spline, then Newton; the hadron
        gas warm-started from ``warm`` or else from the nodes' splines of its mu_S and P)."""
        if warm is None:
            near = np.clip(np.rint(mu / MU_STEP).astype(int), 0, self.H["T"].size - 1)
            warm = dict(muS=self.muS_spl(mu), P=self.P_spl(mu), slope=self.H["slope"][near])
        return self._gibbs(mu, self.T_spl(mu), warm)

    def on_boundary(self, side_h: np.ndarray, nB: np.ndarray) -> tuple[Rec, Rec]:
        """The boundary point where the hadron side (side_h) or the QGP side has baryon density n_B: (H, Q)."""
        spl_h, spl_q = self.spl["nBH"], self.spl["nBQ"]

        def n_spl(m: np.ndarray, d: int = 0) -> np.ndarray:
            return np.where(side_h, spl_h(m, d), spl_q(m, d))

        lo, hi = np.zeros_like(nB), np.full_like(nB, self.mu_end)
        for _ in range(64):  # a start on the nodes' splines
            m = 0.5 * (lo + hi)
            pos = n_spl(m) > nB
            lo, hi = np.where(pos, lo, m), np.where(pos, m, hi)
        mu0 = 0.5 * (lo + hi)
        warm = _Warm(nB.size)
        store: dict[str, Rec] = {}

        def fun(m: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, Rec]:
            h, q = self.gibbs(m, warm.get(idx))
            warm.put(h, idx)
            store["H"], store["Q"] = _put(store.get("H"), h, idx, nB.size), _put(store.get("Q"), q, idx, nB.size)
            return np.log(np.where(side_h[idx], h["nB"], q["nB"]) / nB[idx]), {}

        _secant(fun, mu0, n_spl(mu0, 1) / n_spl(mu0), np.zeros_like(nB), np.full_like(nB, self.mu_end),
                "the boundary point of a baryon density", TOL + HADRON_NOISE + N_ABS / nB)
        return store["H"], store["Q"]

    # ---- the hadron gas: coarse table and inversions -------------------------------------------------------
    def _coarse(self) -> None:
        """The exact hadron gas on COARSE points: T geometric from T_ZERO to T_c(0) x mu_B > 0 uniform up to a
        top that covers n_end at T_ZERO (the first row, a scan up to the boundary's reach + 0.2 GeV, finds it)."""
        nt, nm = COARSE
        T = np.geomspace(T_ZERO, float(self.H["T"][0]), nt)
        scan = np.linspace(0.0, MU_REACH[self.neutral] + 0.2, nm)[1:]
        first = self.hadron(np.full(scan.shape, T_ZERO), scan)
        ln0 = np.log(first["nB"])
        if ln0[-1] <= math.log(self.n_end):
            raise RuntimeError(f"eos tables: the hadron gas at T = {T_ZERO} GeV does not reach n_B = "
                               f"{self.n_end:.4g} fm^-3 below mu_B = {scan[-1]:.3g} GeV")
        top = min(float(scan[-1]), 1.02 * float(np.interp(math.log(self.n_end), ln0, scan)) + 0.01)
        MM = np.vstack([scan] + [np.linspace(0.0, top, nm)[1:]] * (nt - 1))
        TT = np.broadcast_to(T[:, None], MM.shape)
        rest = self.hadron(TT[1:].ravel(), MM[1:].ravel())
        allr = {f: np.concatenate([first[f], rest[f]]).reshape(MM.shape) for f in first}
        self.cx, self.cmu, self.crec = np.log(T), MM, allr
        self.cY = _ln_sinh(MM / TT)
        self.cL = {f: np.log(allr[f]) for f in ("nB", "e", "s")}
        if not np.all(np.diff(self.cL["nB"], axis=1) > 0):
            raise RuntimeError("eos tables: n_B of the hadron gas does not rise with mu_B on the coarse table")

    def _y_at(self, j: int, ln_n: np.ndarray) -> np.ndarray:
        """y = ln sinh(mu_B/T) at the coarse table's j-th temperature where ln n_B = ln_n (n_B ~ sinh(mu_B/T))."""
        LN, Y = self.cL["nB"][j], self.cY[j]
        y = np.interp(ln_n, LN, Y)
        below = ln_n < LN[0]
        return np.where(below, Y[0] + (ln_n - LN[0]), y)

    def hadron_at_T0(self, nB: np.ndarray) -> Rec:
        """The hadron gas at T = T_ZERO with baryon density n_B (the coarse table's first row brackets mu_B)."""
        ln_n = np.log(nB)
        LN = self.cL["nB"][0]
        k = np.clip(np.searchsorted(LN, ln_n) - 1, 0, LN.size - 2)
        lo, hi = self.cmu[0, k], self.cmu[0, k + 1]
        mu0 = np.clip(T_ZERO * np.arcsinh(np.exp(self._y_at(0, ln_n))), lo, hi)
        slope0 = (LN[k + 1] - LN[k]) / (hi - lo)
        warm = _Warm(nB.size)
        # a (row, column) index: tablebuild_common._take's idx is annotated as one array
        warm.put(_take(self.crec, (np.zeros_like(k), k)), np.arange(nB.size))

        def fun(m: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, Rec]:
            rec = self.hadron(np.full(m.shape, T_ZERO), m, warm.get(idx))
            warm.put(rec, idx)
            return np.log(rec["nB"]) - ln_n[idx], rec

        return _secant(fun, mu0, slope0, lo, hi, f"the hadron gas at T = {T_ZERO} GeV",
                       TOL + HADRON_NOISE + N_ABS / nB)[1]

    def hadron_at(self, is_e: np.ndarray, q: np.ndarray, nB: np.ndarray) -> Rec:
        """The hadron gas with e (where is_e) or s = q and baryon density n_B: Newton's method in (ln T, mu_B)
        on (ln q, ln n_B), from the coarse table, a finite-difference Jacobian, then Broyden's updates."""
        lq, ln_n = np.log(q), np.log(nB)
        n, nt = q.size, self.cx.size
        ys, ls = np.empty((n, nt)), np.empty((n, nt))
        for j in range(nt):
            ys[:, j] = self._y_at(j, ln_n)
            ls[:, j] = np.where(is_e, np.interp(ys[:, j], self.cY[j], self.cL["e"][j]),
                                np.interp(ys[:, j], self.cY[j], self.cL["s"][j]))
        j = np.clip(np.sum(ls < lq[:, None], axis=1) - 1, 0, nt - 2)
        i = np.arange(n)
        w = np.clip((lq - ls[i, j]) / (ls[i, j + 1] - ls[i, j]), 0.0, 1.0)
        x = self.cx[j] + w * (self.cx[j + 1] - self.cx[j])
        y = ys[i, j] + w * (ys[i, j + 1] - ys[i, j])
        z = np.column_stack([x, np.exp(x) * np.arcsinh(np.exp(y))])  # (ln T, mu_B)
        near = np.clip(np.sum(self.cmu[j] < z[:, 1:2], axis=1), 0, self.cmu.shape[1] - 1)
        warm = _Warm(n)
        warm.put(_take(self.crec, (j, near)), i)  # (row, column), as in hadron_at_T0

        def resid(zz: np.ndarray, idx: np.ndarray, w: Rec | None, tol: np.ndarray | float = 0.0
                  ) -> tuple[np.ndarray, Rec]:
            rec = self.hadron(np.exp(zz[:, 0]), zz[:, 1], w, tol)
            val = np.where(is_e[idx], rec["e"], rec["s"])
            return np.column_stack([np.log(val) - lq[idx], np.log(rec["nB"]) - ln_n[idx]]), rec

        J = np.zeros((n, 2, 2))
        zp, Rp = np.zeros((n, 2)), np.zeros((n, 2))
        act = np.arange(n)
        out: Rec | None = None
        loose = np.zeros(n)  # the hadron gas's tolerance: 1e-2 of the last residual until close
        for it in range(MAX_ITER):
            strict = np.zeros(act.size) if it % 8 == 0 else loose[act]
            R, rec = resid(z[act], act, warm.get(act), strict)
            warm.put(rec, act)
            out = _put(out, rec, act, n)
            conv = ((np.abs(R[:, 0]) <= TOL + HADRON_NOISE) & (np.abs(R[:, 1]) <= TOL + HADRON_NOISE + N_ABS / nB[act])
                    & (strict == 0))  # only a state solved to the end counts
            if it % 8 == 0:  # a finite-difference Jacobian (then Broyden's updates)
                za = z[act]
                h = np.column_stack([np.full(act.size, 1e-7), 1e-7 * np.minimum(za[:, 1], np.exp(za[:, 0]))])
                zc = np.concatenate([za + h * [1, 0], za + h * [0, 1]])
                both = np.concatenate([act, act])
                Rc = resid(zc, both, _take(rec, np.concatenate([np.arange(act.size)] * 2)))[0]
                J[act, :, 0] = (Rc[: act.size] - R) / h[:, :1]
                J[act, :, 1] = (Rc[act.size:] - R) / h[:, 1:]
            else:
                dz, dR = z[act] - zp[act], R - Rp[act]
                u = dR - np.einsum("nij,nj->ni", J[act], dz)
                J[act] += u[:, :, None] * dz[:, None, :] / np.sum(dz * dz, axis=1)[:, None, None]
            zp[act], Rp[act] = z[act], R
            big = np.max(np.abs(R), axis=1)
            loose[act] = np.where(big > 1e-8, 1e-2 * big, 0.0)
            Ja = J[act]
            det = Ja[:, 0, 0] * Ja[:, 1, 1] - Ja[:, 0, 1] * Ja[:, 1, 0]
            dx = -(Ja[:, 1, 1] * R[:, 0] - Ja[:, 0, 1] * R[:, 1]) / det
            dm = -(Ja[:, 0, 0] * R[:, 1] - Ja[:, 1, 0] * R[:, 0]) / det
            za = z[act]
            mu_new = za[:, 1] + np.clip(dm, -0.1, 0.1)
            mu_new = np.where(mu_new > 0, mu_new, 0.5 * za[:, 1])
            z[act] = np.where(conv[:, None], za, np.column_stack([za[:, 0] + np.clip(dx, -0.3, 0.3), mu_new]))
            act = act[~conv]
            if act.size == 0:
                assert out is not None
                return out
        raise RuntimeError(f"eos tables: the hadron gas at (e or s, n_B) did not converge at {act.size} points")

    # ---- the mixed phase -----------------------------------------------------------------------------------
    def mixed_at(self, is_e: np.ndarray, q: np.ndarray, nB: np.ndarray, mu_h: np.ndarray, mu_q: np.ndarray
                 ) -> Rec:
        """The mixed phase with e (where is_e) or s = q and baryon density n_B, mu_B between mu_q (the QGP
        end, lambda = 1) and mu_h (the hadron end, lambda = 0)."""
        sp = self.spl

        def pick(m: np.ndarray, side: str, d: int = 0) -> np.ndarray:
            return np.where(is_e, sp[f"e{side}"](m, d), sp[f"s{side}"](m, d))

        def q_mix(m: np.ndarray, d: int = 0) -> np.ndarray:
            """q of the mixed phase at mu_B = m on the nodes' splines (d = 1: its derivative in mu_B)."""
            nh, nq, qh, qq = sp["nBH"](m), sp["nBQ"](m), pick(m, "H"), pick(m, "Q")
            lam = (nB - nh) / (nq - nh)
            if d == 0:
                return qh + lam * (qq - qh)
            nh1, nq1, qh1, qq1 = sp["nBH"](m, 1), sp["nBQ"](m, 1), pick(m, "H", 1), pick(m, "Q", 1)
            lam1 = (-nh1 - lam * (nq1 - nh1)) / (nq - nh)
            return qh1 + lam1 * (qq - qh) + lam * (qq1 - qh1)

        lo, hi = mu_q.copy(), mu_h.copy()  # q_mix falls from q_Q(mu_q) to q_H(mu_h)
        for _ in range(64):  # a start on the nodes' splines
            m = 0.5 * (lo + hi)
            big = q_mix(m) > q
            lo, hi = np.where(big, m, lo), np.where(big, hi, m)
        mu0 = 0.5 * (lo + hi)
        slope0 = -q_mix(mu0, 1) / q
        # lambda carries the noise of n_H, amplified by 1/(n_Q - n_H): that much more residual is allowed
        gap = np.abs(pick(mu0, "Q") - pick(mu0, "H")) / q
        noise = HADRON_NOISE * sp["nBH"](mu0) + N_ABS
        tol = TOL + HADRON_NOISE + gap * noise / np.abs(sp["nBQ"](mu0) - sp["nBH"](mu0))
        warm = _Warm(q.size)
        store: dict[str, Rec] = {}

        def fun(m: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, Rec]:
            h, qq = self.gibbs(m, warm.get(idx))
            warm.put(h, idx)
            store["H"], store["Q"] = _put(store.get("H"), h, idx, q.size), _put(store.get("Q"), qq, idx, q.size)
            lam = (nB[idx] - h["nB"]) / (qq["nB"] - h["nB"])
            hv, qv = np.where(is_e[idx], h["e"], h["s"]), np.where(is_e[idx], qq["e"], qq["s"])
            return (q[idx] - (hv + lam * (qv - hv))) / q[idx], {"lam": lam}

        _, got = _secant(fun, mu0, slope0, mu_q, mu_h, "the mixed phase", tol)
        lam, h, qq = got["lam"], store["H"], store["Q"]
        mix = {f: lam * qq[f] + (1 - lam) * h[f] for f in ("e", "s", "nB", "muS")}
        return dict(T=h["T"], muB=h["muB"], muS=mix["muS"], e=mix["e"], s=mix["s"], nB=mix["nB"], P=h["P"], lam=lam)

    # ---- the files -----------------------------------------------------------------------------------------
    def tables(self) -> Tables:
        self._boundary()
        self._coarse()
        out: Tables = self._bdy()
        nb = np.geomspace(NB_MIN, self.n_end, N_OUTER)
        nb0 = np.geomspace(NB0_MIN, self.n_end, N_BDY0)
        cold = self.hadron_at_T0(np.concatenate([nb, nb0]))
        low, cold0 = _take(cold, np.arange(N_OUTER)), _take(cold, np.arange(N_OUTER, N_OUTER + N_BDY0))
        cols0 = ("T", "muB", "muS", "e", "s", "nB", "P")
        cold0["nB"] = nb0
        out["bdy-hrg0.dat"] = (_rows(cold0, cols0), (N_BDY0,))
        q0 = self.qgp_at_T(T_ZERO, nb0)
        q0["nB"] = nb0
        out["bdy-qgp0.dat"] = (_rows(q0, cols0), (N_BDY0,))
        H, Q = self.on_boundary(np.repeat([True, False], N_OUTER), np.concatenate([nb, nb]))
        hb, qb = _take(H, np.arange(N_OUTER)), _take(Q, np.arange(N_OUTER, 2 * N_OUTER))
        e_top = np.full(N_OUTER, E_MAX)
        s_top = self.qgp_at(np.ones(N_OUTER, dtype=bool), e_top, nb)["s"]
        t = np.linspace(0.0, 1.0, N_INNER)
        grids = {}  # (phase, which) -> the inner variable, (N_OUTER, N_INNER)
        for which in ("e", "s"):
            top = e_top if which == "e" else s_top
            for phase, lo, hi in (("q", qb[which], top), ("r", low[which], hb[which]), ("m", hb[which], qb[which])):
                g = lo[:, None] + (hi - lo)[:, None] * t if phase == "m" else \
                    np.exp(np.log(lo)[:, None] + np.log(hi / lo)[:, None] * t)
                g[:, 0], g[:, -1] = lo, hi
                grids[phase, which] = g
        ends = {"q": (qb, None), "r": (low, hb), "m": (hb, qb)}
        for phase in ("q", "r", "m"):
            inner = slice(1, None) if phase == "q" else slice(1, -1)
            m = N_INNER - (1 if phase == "q" else 2)
            q = np.concatenate([grids[phase, "e"][:, inner].ravel(), grids[phase, "s"][:, inner].ravel()])
            is_e = np.repeat([True, False], N_OUTER * m)
            n = np.tile(np.repeat(nb, m), 2)
            if phase == "q":
                st = self.qgp_at(is_e, q, n)
            elif phase == "r":
                st = self.hadron_at(is_e, q, n)
            else:
                rows = np.tile(np.repeat(np.arange(N_OUTER), m), 2)
                st = self.mixed_at(is_e, q, n, hb["muB"][rows], qb["muB"][rows])
            first, last = ends[phase]
            for k, which in enumerate(("e", "s")):
                part = _take(st, np.arange(k * N_OUTER * m, (k + 1) * N_OUTER * m))
                name = f"mix-{'ee' if which == 'e' else 'tp'}.dat" if phase == "m" else f"eos-{which}{phase}.dat"
                out[name] = self._grid(which, nb, grids[phase, which], part, inner, first, last, phase == "m")
        out.update(self._stabl())
        return {name: out[name] for name in files.SCHEMAS}

    @staticmethod
    def _grid(which: str, nb: np.ndarray, grid: np.ndarray, st: Rec, inner: slice, first: Rec, last: Rec | None,
              mixed: bool) -> tuple[np.ndarray, tuple[int, int]]:
        """One 2-d file from the solved interior points and the rows' end states."""
        fields = ("T", "muB", "muS", "e", "s", "P") + (("lam",) if mixed else ())
        full = {}
        for f in fields:
            a = np.zeros(grid.shape)
            a[:, inner] = st[f].reshape(grid.shape[0], -1)
            a[:, 0] = np.zeros(grid.shape[0]) if f == "lam" else first[f]
            if last is not None:
                a[:, -1] = np.ones(grid.shape[0]) if f == "lam" else last[f]
            full[f] = a
        full[which] = grid
        full["nB"] = np.broadcast_to(nb[:, None], grid.shape)
        cols = ("e", "s", "nB", "P", "T", "muB", "muS") + (("lam",) if mixed else ())
        return np.column_stack([full[c].ravel() for c in cols]), grid.shape

    def _bdy(self) -> Tables:
        H, Q = self.H, self.Q
        order = np.arange(H["T"].size)[::-1]  # increasing T
        H, Q = _take(H, order), _take(Q, order)
        lim_q, lim_h = (0.0, 0.0) if self.neutral else (-1.0, self._xfs_hadron_limit(float(H["T"][-1])))
        side = {}
        for tag, rec, lim in (("qgp", Q, lim_q), ("hrg", H, lim_h)):
            side[tag] = [rec["e"], rec["s"], rec["nB"], rec["nS"], _xfs(rec["nS"], rec["nB"], lim), rec["P"]]
        both = np.column_stack(side["qgp"] + side["hrg"])
        out: Tables = {}
        for name, mus in (("bdy-qgp.dat", Q["muS"]), ("bdy-hrg.dat", H["muS"])):
            out[name] = (np.column_stack([H["T"], H["muB"], mus, both]), (H["T"].size,))
        return out

    def _xfs_hadron_limit(self, T: float) -> float:
        """lim n_S/n_B at mu_B -> 0 of the hadron gas with mu_S = 0: Richardson on mu_B = h, 2h."""
        h = self.hadron(np.full(2, T), np.array([1e-4, 2e-4]))
        r = h["nS"] / h["nB"]
        return float((4 * r[0] - r[1]) / 3)

    def _stabl(self) -> Tables:
        T, mu = np.linspace(*STABL_T[:2], STABL_T[2]), np.linspace(*STABL_MU[:2], STABL_MU[2])
        TT, MM = np.meshgrid(T, mu, indexing="ij")
        h = self.hadron(TT.ravel(), MM.ravel())
        t, m = TT.ravel(), MM.ravel()
        return {"stabl1.dat": (np.column_stack([t, m, (m + h["shift"]) / t, (-m + h["shift"]) / t, h["denom"]]),
                               TT.shape),
                "stabl2.dat": _stabl2(),
                "stabl3.dat": (np.column_stack([t, m, h["P"]]), TT.shape)}
