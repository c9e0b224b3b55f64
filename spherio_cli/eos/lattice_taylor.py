"""ieos 07/08 at small mu_B: the pressure to second order in mu_B, in (T, mu_B) and in (s, n_B) (:class:`TaylorEOS`).

P = T^4 [phi(T) + c(T) x^2/2], x = mu_B/T, with phi of :mod:`.lattice_hrg` and c of the susceptibilities of
:mod:`.lattice_chi`; the physics, its validity (|mu_B|/T <= X_MAX) and the numbers: the module docstring of
:mod:`.lattice_eos`, "Small mu_B".
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..units import HBARC3
from .base import HADRONIC, OUT_OF_RANGE, QGP, ArrayLike, State, as_array
from .lattice_chi import _Quintic, susceptibilities
from .lattice_hrg import NEWTON_TOL, T1, T_HI, T_LO, T_PC, _base, _cs2

X_MAX = 2.0  # |mu_B|/T up to which the second-order expansion is used (and tabulated)
NEWTON_ITER = 60  # most iterations of the 2-d Newton's method of TaylorEOS.at_s
SURROGATE_TOL = 1e-12  # residual of ln s and ln n_B on the surrogate before the exact step


class _Point(NamedTuple):
    """The exact second-order EOS at (T, x = mu_B/T) in units of T (natural units, T [GeV]): P/T^4 = F, s/T^3 = sig,
    n_B/T^3 = nu, (e + P)/T^4 = w, and the Hessian of P in (T, mu_B) over T^2: d = P_TT, b = P_Tmu, a = P_mumu;
    c2 = c_s^2; mu_S/T = y; n_S/T^3 = nuS; the trace anomaly (e - 3P)/T^4 = ia."""

    T: np.ndarray
    x: np.ndarray
    F: np.ndarray
    sig: np.ndarray
    nu: np.ndarray
    w: np.ndarray
    a: np.ndarray
    b: np.ndarray
    d: np.ndarray
    c2: np.ndarray
    y: np.ndarray
    nuS: np.ndarray
    ia: np.ndarray


class _Aux(NamedTuple):
    """Exact states of :meth:`TaylorEOS.at_s` (flat) with what a small step from them needs: T, mu_B [GeV], P
    [GeV/fm^3], s, n_B [fm^-3], c_s^2, the Hessian H = (P_TT, P_Tmu, P_mumu) of P in (T, mu_B), and valid
    (|mu_B|/T <= X_MAX; False: the state at x = X_MAX)."""

    T: np.ndarray
    mu: np.ndarray
    P: np.ndarray
    s: np.ndarray
    n: np.ndarray
    cs2: np.ndarray
    H: np.ndarray
    valid: np.ndarray

    @classmethod
    def empty(cls, n: int) -> _Aux:
        z = np.zeros(n)
        return cls(z, z.copy(), z.copy(), z.copy(), z.copy(), z.copy(), np.zeros((3, n)), np.zeros(n, dtype=bool))

    def put(self, k: np.ndarray, other: _Aux) -> None:
        for mine, theirs in zip(self, other, strict=True):
            mine[..., k] = theirs


class TaylorEOS:
    """The exact ieos 07 (``neutral=False``: mu_S = 0) or 08 (strangeness neutral) EOS at small mu_B (lattice_eos's
    module docstring, "Small mu_B"): P = T^4 [phi(T) + c(T) x^2/2], x = mu_B/T, with c = chi2B (07) or chi2B -
    chi11BS^2/chi2S (08, where mu_S = kappa mu_B, kappa = -chi11BS/chi2S). mu_B = 0 is :class:`LatticeHRG`, to the
    bit. at_T evaluates the expansion at any mu_B (flagged OUT_OF_RANGE where |mu_B|/T > X_MAX); at_s solves it for
    |mu_B|/T <= X_MAX and gives the state at x = X_MAX (same s, smaller n_B) flagged OUT_OF_RANGE beyond."""

    def __init__(self, neutral: bool) -> None:
        self.neutral = neutral
        self.base = _base()
        self.chi = susceptibilities()
        lnT, phi, i, Di = self.base._nodes
        self._fast = _Quintic(lnT, np.stack([phi, i, Di], axis=1)[:, :, None])  # phi(ln T), quintic Hermite

    # the mu_B = 0 landmarks
    C = property(lambda self: self.base.C)
    hadrons = property(lambda self: self.base.hadrons)
    s_lo = property(lambda self: self.base.s_lo)
    s_hi = property(lambda self: self.base.s_hi)
    s_pc = property(lambda self: self.base.s_pc)
    s_table_lo = property(lambda self: self.base.s_table_lo)
    s_table_hi = property(lambda self: self.base.s_table_hi)

    def coefficient(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                                   np.ndarray]:
        """c, D c, D^2 c of P = T^4 [phi + c x^2/2], kappa = mu_S/mu_B, and chi11BS, chi2S at T [GeV] (1-d)."""
        ch = self.chi(T)
        (b0, b1, b2), (s0, s1, s2), (p0, p1, p2) = ch
        if not self.neutral:
            return b0, b1, b2, np.zeros_like(T), ch[2, 0], ch[1, 0]
        # c = chi2B - g, g = p^2/q (p = chi11BS, q = chi2S): the second-order P along n_S = 0
        g = p0 * p0 / s0
        g1 = 2 * p0 * p1 / s0 - g * s1 / s0
        g2 = (2 * p1 * p1 + 2 * p0 * p2) / s0 - 4 * p0 * p1 * s1 / s0**2 - g * s2 / s0 + 2 * g * s1 * s1 / s0**2
        return b0 - g, b1 - g1, b2 - g2, -p0 / s0, p0, s0

    def _point(self, T: np.ndarray, x: np.ndarray, phi: np.ndarray, i: np.ndarray, Di: np.ndarray) -> _Point:
        """The state at (T, x) from phi = P/T^4, i = D phi, Di = D^2 phi at mu = 0 (exact or the fast surrogate)."""
        c, c1, c2, kap, p11, q2S = self.coefficient(T)
        x2 = x * x
        F = phi + 0.5 * c * x2
        sig = (i + 4 * phi) + (c + 0.5 * c1) * x2  # s/T^3 = 4 phi + D phi + (c + D c/2) x^2
        nu = c * x
        ia = i + 0.5 * c1 * x2  # (e - 3P)/T^4 = D(P/T^4) at fixed x
        w = sig + c * x2  # (e + P)/T^4 = s/T^3 + x n/T^3
        d0 = 12 * phi + 7 * i + Di
        d = d0 + (c + 1.5 * c1 + 0.5 * c2) * x2  # P_TT/T^2
        g = 2 * c + c1
        b = g * x  # P_Tmu/T^2
        with np.errstate(divide="ignore", invalid="ignore"):
            # c_s^2 = (s^2 P_mumu - 2 s n P_Tmu + n^2 P_TT)/((e + P)(P_TT P_mumu - P_Tmu^2)), divided through by c
            c2s = (sig * sig - 2 * sig * x2 * g + c * x2 * d) / (w * (d - x2 * g * g / c))
        c2s = np.where(x == 0, _cs2(phi, i, Di), np.where(np.isfinite(c2s), c2s, 0.0))
        y = kap * x
        nuS = p11 * x + q2S * y
        return _Point(T, x, F, sig, nu, w, c, b, d, c2s, y, nuS, ia)

    def _exact(self, T: np.ndarray, x: np.ndarray) -> _Point:
        phi, i, Di = self.base._phi_i_Di(T)
        return self._point(T, x, phi, i, Di)

    def _surrogate(self, T: np.ndarray, x: np.ndarray) -> _Point:
        phi, i, Di = (v[:, 0] for v in self._fast(np.log(T)))
        return self._point(T, x, phi, i, Di)

    def rho(self, s: np.ndarray) -> np.ndarray:
        """The n_B/s scale of the table's mapped baryon coordinate (table.tabulate's rho): c/(s/T^3) at mu_B = 0 and
        the T of s there (the starting guess of at_s), i.e. the n_B/s at which mu_B = T to first order."""
        T = np.exp(np.clip(self.base._guess(np.log(np.asarray(s, dtype=float) * HBARC3)), np.log(T_LO),
                           np.log(T_HI)))
        p = self._surrogate(T, np.zeros_like(T))
        return p.a / p.sig

    def _make(self, T: np.ndarray, x: np.ndarray, P: np.ndarray, s: np.ndarray, nB: np.ndarray, cs2: np.ndarray,
              valid: np.ndarray, keep: np.ndarray, e: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """State fields (flat): mu_S and n_S from the susceptibilities at T, e from the Euler relation unless given,
        the phase label (T >= T_pc) where ``valid``, else OUT_OF_RANGE; zeros where not ``keep``."""
        _, _, _, kap, p11, q2S = self.coefficient(T)
        muB = x * T
        muS = kap * muB
        nS = (p11 * x + q2S * (kap * x)) * T**3 / HBARC3  # 08: chi11 x + chi2S y with y = kappa x, i.e. 0
        if e is None:
            e = T * s + muB * nB + muS * nS - P
        out = {k: np.where(keep, v, 0.0) for k, v in (("T", T), ("muB", muB), ("muS", muS), ("e", e), ("P", P),
                                                      ("s", s), ("nB", nB), ("nS", nS), ("cs2", cs2))}
        out["phase"] = np.where(valid, np.where(T >= T_PC, QGP, HADRONIC), OUT_OF_RANGE).astype(np.int8)
        return out

    def at_T(self, T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0) -> State:
        """The state at T [GeV] and mu_B [GeV]; mu_S is ignored (0 in 07, kappa mu_B in 08). T outside [T_LO, T_HI]
        (or NaN) gives OUT_OF_RANGE with zeros; |mu_B|/T > X_MAX the expansion's own state, flagged OUT_OF_RANGE.
        At mu_B = 0 this is :meth:`LatticeHRG.at_T` to the bit."""
        t, mb, _ = np.broadcast_arrays(as_array(T), as_array(muB), as_array(muS))
        inside = ((t >= T_LO) & (t <= T_HI) & np.isfinite(mb)).ravel()
        tt = np.where(inside, t.ravel(), T1)
        x = np.where(inside, mb.ravel(), 0.0) / tt
        p = self._exact(tt, x)
        T4 = tt**4 / HBARC3
        f = self._make(tt, x, p.F * T4, p.sig * T4 / tt, p.nu * T4 / tt, p.c2, inside & (np.abs(x) <= X_MAX),
                       inside, e=(p.ia + 3 * p.F) * T4)
        return State(**{k: v.reshape(t.shape) for k, v in f.items()})

    def at_s(self, s: ArrayLike, nB: ArrayLike = 0.0) -> State:
        """The state at entropy density s [fm^-3] and baryon density n_B [fm^-3], exact to round-off.

        n_B = 0 is :meth:`LatticeHRG.at_s` (to the bit). Otherwise Newton's method in (ln T, mu_B) on the residuals
        ln s - ln s(T, mu_B), ln n_B - ln n_B(T, mu_B), whose Jacobian is the Hessian of P ((s, n_B) = grad P), on the
        fast surrogate of phi (a quintic Hermite interpolant through the 800 nodes of :class:`LatticeHRG`, within
        ~1e-9) to 1e-12, from T(s) at mu_B = 0 and x = n_B/(T^3 c); then the exact EOS is evaluated once there and
        moved by one linear step to (s, n_B) exactly (:meth:`_step`: errors ~1e-9^2). s outside [s(T_LO), s(T_HI)]
        (mu = 0) gives OUT_OF_RANGE with zeros; an n_B that would need |mu_B|/T > X_MAX gives the state at
        |mu_B|/T = X_MAX with the same s (n_B = n_max(s) < n_B), flagged OUT_OF_RANGE.
        """
        s_in, nb_in = np.broadcast_arrays(as_array(s), as_array(nB))
        f, _ = self._solve(s_in.ravel(), nb_in.ravel())
        return State(**{k: v.reshape(s_in.shape) for k, v in f.items()})

    def _solve(self, s: np.ndarray, nb: np.ndarray, fast: bool = False) -> tuple[dict[str, np.ndarray], _Aux]:
        """at_s on flat arrays: the State's fields, and the exact points (_Aux) that :meth:`near` steps from.
        ``fast``: the surrogate's states alone, n_B = 0 included (within ~3e-10 of at_s, c_s^2 ~1e-8; for measuring
        the table)."""
        n = s.size
        ok = (s >= self.s_lo) & (s <= self.s_hi) & np.isfinite(nb)
        f = {k: np.zeros(n) for k in ("T", "muB", "muS", "e", "P", "s", "nB", "nS", "cs2")}
        f["phase"] = np.full(n, OUT_OF_RANGE, dtype=np.int8)
        aux = _Aux.empty(n)
        zero = np.flatnonzero(ok & (nb == 0))
        groups = []
        if zero.size and not fast:
            st = self.base.at_s(s[zero])
            for name in ("T", "e", "P", "s", "cs2", "phase"):
                f[name][zero] = getattr(st, name)
            aux.put(zero, self._aux0(st))
        elif zero.size:
            groups.append((zero, self._newton0(s[zero])))
        live = np.flatnonzero(ok & (nb != 0))
        if live.size:
            groups.append((live, self._newton(s[live], np.abs(nb[live]), exact=not fast)))
        for k, (T, x, valid, p) in groups:
            sign = np.sign(nb[k])
            T4 = T**4 / HBARC3
            H = (T * T / HBARC3) * np.array([p.d, sign * p.b, p.a])  # P_TT, P_Tmu (odd in mu_B), P_mumu
            a = _Aux(T, sign * x * T, p.F * T4, p.sig * T4 / T, sign * p.nu * T4 / T, p.c2, H, valid)
            g = self._step(a, s[k], nb[k])
            for key, v in g.items():
                f[key][k] = v
            aux.put(k, _Aux(g["T"], g["muB"], g["P"], g["s"], g["nB"], p.c2, H, valid))
        return f, aux

    def _aux0(self, st: State) -> _Aux:
        """The _Aux of states at mu_B = 0 (1-d): P_TT = ds/dT = s/(T c_s^2), P_Tmu = 0, P_mumu = T^2 c."""
        z = np.zeros(st.T.size)
        c = self.coefficient(st.T)[0]
        H = np.array([st.s / (st.T * st.cs2), z, st.T**2 * c / HBARC3])
        return _Aux(st.T, z, st.P, st.s, z.copy(), st.cs2, H, np.ones(z.size, dtype=bool))

    def _newton0(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, _Point]:
        """:meth:`_newton` at n_B = 0 on the surrogate alone (d ln s/d ln T = P_TT T/s)."""
        lnS = np.log(s * HBARC3)
        u = np.clip(self.base._guess(lnS), np.log(T_LO), np.log(T_HI))
        x = np.zeros(s.size)
        todo = np.arange(s.size)
        for _ in range(NEWTON_ITER):
            p = self._surrogate(np.exp(u[todo]), x[todo])
            F1 = np.log(p.sig) + 3 * u[todo] - lnS[todo]
            u[todo] -= np.clip(p.sig * F1 / p.d, -0.2, 0.2)
            todo = todo[np.abs(F1) >= SURROGATE_TOL]
            if todo.size == 0:
                break
        T = np.exp(u)
        return T, x, np.ones(s.size, dtype=bool), self._surrogate(T, x)

    def _edge(self, lnS: np.ndarray) -> tuple[np.ndarray, np.ndarray, _Point]:
        """ln T at mu_B = 0 (the start), ln T at x = X_MAX, and the surrogate's point there, for ln(s hbar c^3)
        (Newton in ln T; d ln s/d ln T at fixed x = (P_TT + x P_Tmu) T/s)."""
        lo, hi = np.log(T_LO), np.log(T_HI)
        u0 = np.clip(self.base._guess(lnS), lo, hi)
        ue = u0.copy()
        xe = np.full(lnS.size, X_MAX)
        todo = np.arange(lnS.size)
        for _ in range(NEWTON_ITER):
            p = self._surrogate(np.exp(ue[todo]), xe[todo])
            F1 = np.log(p.sig) + 3 * ue[todo] - lnS[todo]
            ue[todo] = np.clip(ue[todo] - np.clip(p.sig * F1 / (p.d + p.b * X_MAX), -0.2, 0.2), lo, hi)
            todo = todo[np.abs(F1) >= SURROGATE_TOL]
            if todo.size == 0:
                break
        return u0, ue, self._surrogate(np.exp(ue), xe)

    def r_edge(self, s: np.ndarray) -> np.ndarray:
        """n_B/s at |mu_B|/T = X_MAX and entropy s [fm^-3] (1-d): the edge of the expansion's domain."""
        _, _, p = self._edge(np.log(np.asarray(s, dtype=np.float64) * HBARC3))
        return p.nu / p.sig

    def _newton(self, s: np.ndarray, n: np.ndarray,
                exact: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray, _Point]:
        """(T, x, valid, the exact point) for s, n_B > 0 [fm^-3] (1-d), on the surrogate (at_s). First the edge: T at
        x = X_MAX and the given s (Newton in ln T; d ln s/d ln T at fixed x = (P_TT + x P_Tmu) T/s), whose n_B is
        n_max(s): n_B >= n_max gives the edge (valid False). Below it, Newton's method in (ln T, mu_B/T) from
        x = X_MAX n/n_max and ln T between T(s) at mu_B = 0 and the edge's, with x kept in (0, X_MAX]."""
        lnS, lnN = np.log(s * HBARC3), np.log(n * HBARC3)
        lo, hi = np.log(T_LO), np.log(T_HI)
        u0, ue, p = self._edge(lnS)
        valid = lnN < np.log(p.nu) + 3 * ue
        x = np.where(valid, X_MAX * np.exp(lnN - np.log(p.nu) - 3 * ue), X_MAX)
        u = np.where(valid, u0 + (ue - u0) * (x / X_MAX) ** 2, ue)
        todo = np.flatnonzero(valid)
        for _ in range(NEWTON_ITER):
            if todo.size == 0:
                break
            t, xx = np.exp(u[todo]), x[todo]
            p = self._surrogate(t, xx)
            F1 = np.log(p.sig) + 3 * u[todo] - lnS[todo]
            F2 = np.log(p.nu) + 3 * u[todo] - lnN[todo]
            # [[P_TT, P_Tmu], [P_Tmu, P_mumu]] (d ln T, d mu/T) = -(s F1, n F2), all over T^2
            det = p.d * p.a - p.b * p.b
            du = (-p.sig * F1 * p.a + p.b * p.nu * F2) / det
            dm = (-p.d * p.nu * F2 + p.b * p.sig * F1) / det
            damp = np.minimum(1.0, 0.2 / np.maximum(np.abs(du), 1e-300))
            xn = (xx + dm * damp) * np.exp(-du * damp)
            u[todo] = np.clip(u[todo] + du * damp, lo, hi)
            x[todo] = np.where(xn > 0, np.minimum(xn, X_MAX), 0.5 * xx)
            todo = todo[np.maximum(np.abs(F1), np.abs(F2)) >= SURROGATE_TOL]
        else:
            if np.any(np.maximum(np.abs(F1), np.abs(F2)) > NEWTON_TOL):  # the linear step takes the rest
                raise RuntimeError("TaylorEOS.at_s: Newton's method did not converge")
        T = np.exp(u)
        # the exact EOS where valid; the edge states (flagged) keep the surrogate's (~1e-9; c_s^2 ~1e-8)
        pe, k = self._surrogate(T, x), np.flatnonzero(valid)
        if exact and k.size:
            pv = self._exact(T[k], x[k])
            for field, v in zip(pe, pv, strict=True):
                field[k] = v
        return T, x, valid, pe

    def _step(self, a: _Aux, s: np.ndarray, n: np.ndarray) -> dict[str, np.ndarray]:
        """The State fields at (s, n_B) from the exact points ``a`` close by (relative distance eps): one Newton step
        with the Hessian H of P, H (dT, dmu) = (ds, dn) (at fixed x = mu_B/T = X_MAX, dT = ds/(P_TT + x P_Tmu), where
        ``a.valid`` is False), P moved by (s + ds/2) dT + (n + dn/2) dmu (trapezoidal); errors ~eps^2 (~eps^3 in P).
        c_s^2 is kept (error ~eps)."""
        ds, dn = s - a.s, n - a.n
        Htt, Htm, Hmm = a.H
        det = Htt * Hmm - Htm * Htm
        x0 = np.where(a.valid, 0.0, a.mu / a.T)
        dT = np.where(a.valid, (Hmm * ds - Htm * dn) / det, ds / (Htt + Htm * x0))
        dmu = np.where(a.valid, (Htt * dn - Htm * ds) / det, x0 * dT)
        dn = np.where(a.valid, dn, (Htm + Hmm * x0) * dT)
        P = a.P + (a.s + 0.5 * ds) * dT + (a.n + 0.5 * dn) * dmu
        T = a.T + dT
        return self._make(T, (a.mu + dmu) / T, P, s, a.n + dn, a.cs2, a.valid, np.ones(s.size, dtype=bool))

    def near(self, aux: _Aux, s: np.ndarray, nb: np.ndarray) -> dict[str, np.ndarray]:
        """at_s's fields at (s, n_B) close to the exact points ``aux`` (relative distance ~1e-9, same sign of n_B),
        by :meth:`_step` alone; used for the one-sided neighbours of a table's nodes."""
        return self._step(aux, s, nb)


def r_valid(eos: TaylorEOS, T: ArrayLike, x: float = X_MAX) -> np.ndarray:
    """n_B/s at |mu_B|/T = x (default X_MAX) and temperature T [GeV]: how far in n_B/s the expansion holds."""
    st = eos.at_T(np.asarray(T, dtype=float), x * np.asarray(T, dtype=float))
    return st.nB / st.s


def mu_over_T(eos: TaylorEOS, T: ArrayLike, r: float) -> np.ndarray:
    """mu_B/T of the second-order EOS at temperature T [GeV] and n_B/s = r, whatever X_MAX: the root of
    c x/(sig0 + sig2 x^2) = r (s/T^3 = sig0 + sig2 x^2, n_B/T^3 = c x), the smaller one."""
    T = np.asarray(T, dtype=float)
    phi, i, _ = eos.base._phi_i_Di(T)
    c, c1 = eos.coefficient(T)[:2]
    sig0, sig2 = i + 4 * phi, c + 0.5 * c1
    disc = c * c - 4 * r * r * sig0 * sig2
    return np.where(disc >= 0, 2 * r * sig0 / (c + np.sqrt(np.maximum(disc, 0.0))), np.inf)
