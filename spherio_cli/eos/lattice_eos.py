"""ieos 07 and 08: the HotQCD 2014 lattice EOS joined to spherio's hadron resonance gas, to second order in mu_B.

The trace anomaly i = (e - 3p)/T^4 is that of the hadron gas (``hadrons.thermal.hrg`` at mu = 0: the species
table's hadrons with pole masses) below T_1 = 0.155 GeV, the HotQCD 2014 fit above T_2 = 0.250 GeV, and in between
the polynomial matching 5 orders (the value and 4 derivatives) at both ends (Duke's recipe, PHYSICS.md 3.4;
:class:`lattice.JoinedEOS`). The HRG trace anomaly is a direct, smooth call of ``hrg`` (its derivatives at T_1 come
from ``lattice.derivatives``), not an interpolated table.

The pressure. A trace anomaly fixes p/T^4 only up to a constant (HotQCD Eq. 12):
p/T^4(T) = p/T^4(T_a) + int_{T_a}^{T} i dT'/T'. Duke take it from the HRG at T_a <= T_1, and the joined pressure
above the window is then the lattice one plus C T^4: with this HRG C = -0.097 for the window [0.155, 0.250]
(-0.122 for Duke's [0.165, 0.200]; measured at each build, :attr:`LatticeHRG.C`), because the HRG's trace anomaly lies
below the lattice one from 0.13 to 0.18 GeV. Anchoring at high T instead moves the same constant to the hadron side
(+28 % in P at 0.130 GeV), where the freeze-out happens. spherio does neither: the window's trace anomaly also carries
the pressure difference (``JoinedEOS(match_pressure=True)``: a term A x^5 (1 - x)^5, x = (T - T_1)/(T_2 - T_1), which
leaves the 5 matched orders untouched), so that the EOS is the HRG itself below T_1 and the HotQCD fit itself above
T_2, both exactly. The price is a trace anomaly above the lattice one inside the window (peak 4.8 at 0.20 GeV
against the fit's 4.05) and a c_s^2 that rises to 0.276 at 0.225 GeV before it settles on the fit's (the softest
point is c_s^2 = 0.149 at 0.17 GeV); the wide window keeps it mild (Duke's narrow one would push c_s^2 to 0.65).
Then e/T^4 = i + 3 phi, s/T^3 = i + 4 phi and c_s^2 = (4 phi + i)/(12 phi + 7 i + T di/dT) (``lattice.py``), with
T di/dT of the HRG by a central difference in ln T (step 1e-5: ~1e-9 relative), of the window polynomial and the
lattice fit analytic. p is C^5 in T, e and s C^4, c_s^2 C^3 (continuous to ~1e-9 at T_1, round-off at T_2).

Range: the exact EOS (:meth:`LatticeHRG.at_T`, :meth:`LatticeHRG.at_s`) is defined for T in [0.015, 1.1] GeV; the
hydro's table covers s from s(0.020 GeV) to s(1.0 GeV) (the lowest node up to one cell lower). Outside, states are
OUT_OF_RANGE with zeros (exact EOS) or the table's edge state flagged OUT_OF_RANGE (lookups), never NaN.
Phase: a label for the crossover, HADRONIC below T_pc = 0.154 GeV (HotQCD's T_c), QGP at and above; never MIXED.

Small mu_B (has_baryon = True). The pressure to second order in the chemical potentials (mu_Q = 0),

    P(T, mu_B, mu_S) = P(T, 0) + T^4 [chi2B/2 x^2 + chi11BS x y + chi2S/2 y^2],   x = mu_B/T, y = mu_S/T,

with the susceptibilities chi(T) (:class:`Susceptibilities`) of the hadron gas below T_1 (its own, exact: Bessel
sums of the same species, :func:`hrg_susceptibilities`, interpolated in ln T: chi to ~1e-13, D^2 chi ~1e-9), of a
lattice parametrisation above T_2, and in the same window the polynomial matching 5 orders at both ends, like the
trace anomaly (C^4). The parametrisation (:class:`LatticeChiFit`) is that of Noronha-Hostler, Parotto, Ratti,
Stafford, PRC 100, 064910 (2019), arXiv:1902.06723 (Wuppertal-Budapest data, merged there with an HRG below ~0.13
GeV, fitted on 0.03-0.80 GeV): chi2B = 0.148987 exp(0.325372/t - 0.497729/t^2) [1 + tanh(6.66388 t - 5.07725)], t =
T/0.2 GeV, and chi2S, chi11BS ratios of polynomials of degree 7 in u = 0.154 GeV/T (coefficients in LatticeChiFit,
as transcribed in TPWelle/QCD_Therms src/LatPar.cpp; they reproduce the authors' own table, cratti/EoS_BQS
Coefficients_Check/All_Chis.dat, to its 6 decimals for chi2B and chi11BS, within 3.2e-5 for chi2S). Joined values:
chi2B 0.0964 (HRG; the fit has 0.1076) at T_1 and 0.2807 at T_2, with a peak 0.302 at 0.20 GeV (the HRG's rises
steeply); chi2S 0.222 -> 0.809 and chi11BS -0.043 -> -0.283, both monotonic. Above T_2 they head for the massless
quarks' 1/3, 1, -1/3: 0.311, 0.984, -0.334 at 1.1 GeV (extrapolated beyond the fit's 0.8 GeV).

07: mu_S = 0, so P = T^4 [phi + c x^2/2] with c = chi2B (and n_S = T^3 chi11BS x != 0). 08: local strangeness
neutrality, n_S = T^3 (chi11BS x + chi2S y) = 0, i.e. mu_S = kappa mu_B with kappa = -chi11BS/chi2S (exact at this
order; 0.02 at 0.1 GeV, 0.19 at T_1, 0.35 at T_2), and along that line P = T^4 [phi + c x^2/2] again, with
c = chi2B - chi11BS^2/chi2S (dP = s dT + n_B dmu_B there, as n_S = 0). In both, with phi = P(T, 0)/T^4, D = T d/dT at
fixed x and everything else as at mu_B = 0:

    n_B = T^3 c x,   s = T^3 [4 phi + D phi + (c + D c/2) x^2],   e - 3P = T^4 [D phi + D c x^2/2],
    e + P = T s + mu_B n_B (+ mu_S n_S, = 0),

and the speed of sound at fixed s/n_B (the hydro's isentropes; for 08 along the neutral line) follows from the
Hessian of P(T, mu_B): with ds = P_TT dT + P_Tm dmu and dn = P_Tm dT + P_mm dmu, d(n/s) = 0 gives the direction
(dT, dmu) ~ (n P_Tm - s P_mm, s P_Tm - n P_TT), along which dP = s dT + n dmu and de = T ds + mu dn = (e + P) ds/s:

    c_s^2 = (s^2 P_mm - 2 s n P_Tm + n^2 P_TT) / ((e + P)(P_TT P_mm - P_Tm^2)),
    P_mm = T^2 c,   P_Tm = T^2 x (2 c + D c),   P_TT = T^2 [12 phi + 7 D phi + D^2 phi + x^2 (c + 3 D c/2 + D^2 c/2)]

(at x = 0 it is s/(T P_TT), the mu_B = 0 formula, which is used there: mu_B = 0 stays bit-identical).

Validity: the expansion is used for |mu_B|/T <= X_MAX = 2. Beyond it the next orders matter, and the second-order P
soon stops being convex: c_s^2 leaves [0, 1] (on its way to diverging where P_TT P_mm = P_Tm^2) from mu_B/T = 2.2
(07) and 2.4 (08) at T = 0.17 GeV (where chi2B rises steeply; the narrowest margin), 2.9-3.1 at 0.14 and 0.20 GeV,
5.8 at 0.1 GeV, and above 0.25 GeV not before 8.6 (08; 07 not within 12). Within |x| <= 2, 0.099 <= c_s^2 <= 0.33
(07) and 0.345 (08; at 0.21 GeV), against 0.15 at the softest point at mu_B = 0 (0.21 at x = 2, T = 0.17 GeV for 07).
:meth:`TaylorEOS.at_T` evaluates the expansion at any mu_B, and flags the state OUT_OF_RANGE beyond X_MAX;
:meth:`TaylorEOS.at_s` solves it exactly (2-d Newton, 1e-12 and better) within X_MAX, and beyond gives the state at
|mu_B|/T = X_MAX with the same s (and the n_B there), flagged OUT_OF_RANGE. The n_B/s that X_MAX allows: 0.027-0.049
(07) for 0.15-0.3 GeV, 0.030 at 1 GeV (08: 0.024 at 0.3 GeV, 0.020 at 1 GeV), but at low T the HRG's chi2B ~
e^(-m_N/T) is small: 0.019 at 0.135 GeV, 0.011 at 0.12, 0.0035 at 0.1, 1.2e-6 at 0.05 GeV. The hadron gas' own
n_B/s at a given mu_B/T is of the same order (the Taylor expansion has n_B linear in mu_B instead of ~sinh).

The hydro's table: 701 x NR = 41 nodes (NX = 700 asked, one more to align s_pc) in ln s and in the mapped baryon
coordinate of ``table.tabulate``, z = asinh(r/rho(s))/asinh(R(s)/rho(s)), r = n_B/s in [0, R(s)], rho = c/(s/T^3) at
mu_B = 0 (the n_B/s at which mu_B ~ T; 1.7e-17 at s(0.02 GeV), 0.020 (07) and 0.018 (08) at s_pc, 0.016 and 0.010 at
s(1 GeV), where the rows are nearly uniform in r). Each column ends at R(s) = min(R_MAX = 0.02, the n_B/s of
|mu_B|/T = X_MAX at that s, less EDGE_MARGIN): the whole range R_MAX is inside for T >= 0.137 GeV (07) and
0.139-0.94 GeV (08), where mu_B/T at n_B/s = 0.02 is 1.24 (07) and 1.35 (08) at 0.15 GeV, 1.05 and 1.66 at 0.3 GeV;
below, the column follows the edge (n_B/s 0.0035 at 0.1 GeV). So every node is within the expansion's domain, and a
lookup beyond the edge is clamped to it and flagged OUT_OF_RANGE, as any lookup outside a table.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar, NamedTuple

import numpy as np
from numpy.polynomial import polynomial as P
from scipy import special
from scipy.interpolate import CubicHermiteSpline, KroghInterpolator

from ..hadrons.species import load_species
from ..hadrons.thermal import hrg
from ..units import HBARC3
from . import lattice
from .base import EOS, HADRONIC, OUT_OF_RANGE, QGP, ArrayLike, Kernel, State, as_array, register
from .lookup import QGP_FRACTION
from .table import accuracy, tabulate

T1, T2, N_MATCH = 0.155, 0.250, 5  # GeV: the join window and the orders matched at each end
T_PC = lattice.HOTQCD2014.Tc  # 0.154 GeV: HotQCD's pseudo-critical temperature, the phase label's switch
T_LO, T_HI = 0.015, 1.1  # GeV: where the exact EOS is defined
TABLE_T = (0.020, 1.0)  # GeV: the temperatures whose entropies bound the hydro's table
NX = 700  # table points in ln s (measured accuracy: see checks())
N_GUESS = 800  # nodes in ln T of the starting guess T(s) of the Newton inversion
FD_STEP = 1e-5  # relative step of the central difference T di/dT of the HRG
NEWTON_TOL = 1e-8  # |ln s - ln s(T)| below which one linear correction reaches round-off (error ~ tol^2)
X_MAX = 2.0  # |mu_B|/T up to which the second-order expansion is used (and tabulated)
EDGE_MARGIN = 1e-3  # the table's top row: this far (relative, in n_B/s) inside the edge of X_MAX
R_MAX, NR = 0.02, 41  # the table's n_B/s range and rows (measured accuracy: see checks())
N_CHI = 240  # nodes in ln T of the HRG susceptibilities' interpolant (T_LO to T_1)
NEWTON_ITER = 60  # most iterations of the 2-d Newton's method of TaylorEOS.at_s
SURROGATE_TOL = 1e-12  # residual of ln s and ln n_B on the surrogate before the exact step


def _hrg_phi_i(T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """p/T^4 and (e - 3p)/T^4 of the hadron gas at mu = 0 (T [GeV], any shape)."""
    r = hrg(T)
    T4 = np.asarray(T, dtype=float) ** 4 / HBARC3
    return r.P / T4, (r.e - 3 * r.P) / T4


def hrg_e3p_T4(T: ArrayLike) -> np.ndarray:
    """(e - 3p)/T^4 of spherio's hadron resonance gas at mu = 0 (pole masses), a smooth function of T [GeV]."""
    return _hrg_phi_i(np.asarray(T, dtype=float))[1]


def hrg_p_T4(T: ArrayLike) -> np.ndarray:
    """p/T^4 of spherio's hadron resonance gas at mu = 0 (pole masses) at T [GeV]."""
    return _hrg_phi_i(np.asarray(T, dtype=float))[0]


class LatticeHRG:
    """The exact joined EOS at mu_B = 0 (module docstring): at_T, and at_s by Newton's method in ln T.

    Attributes: C, the constant Duke's anchoring (at the HRG, without the pressure-matching term) would add to the
    lattice p/T^4 above T_2; s_pc = s(T_pc), s_lo, s_hi = s(T_LO), s(T_HI), s_table_lo, s_table_hi = s at TABLE_T
    [fm^-3].
    """

    def __init__(self) -> None:
        phi1 = float(hrg_p_T4(np.array([T1]))[0])
        # p/T^4 integrated up from the HRG at T_1 through the window [T_1, T_2], reaching the lattice at T_2.
        join = dict(T1=T1, T2=T2, n_match=N_MATCH, T_min=T1, T_max=T2)
        self.window = lattice.JoinedEOS(hrg_e3p_T4, T1, phi1, match_pressure=True, **join)
        duke = lattice.JoinedEOS(hrg_e3p_T4, T1, phi1, **join)
        self.C = float(duke.p_T4(T2)) - float(lattice.p_T4(T2))
        self.hadrons = int(np.count_nonzero(load_species().hadron))
        # starting guess of ln T(ln s): cubic Hermite through nodes uniform in ln T, slope d ln T/d ln s = c_s^2
        lnT = np.linspace(np.log(T_LO), np.log(T_HI), N_GUESS)
        phi, i, Di = self._phi_i_Di(np.exp(lnT))
        self._guess = CubicHermiteSpline(np.log(i + 4 * phi) + 3 * lnT, lnT, _cs2(phi, i, Di))
        self._nodes = (lnT, phi, i, Di)  # for TaylorEOS's surrogate of phi(ln T)
        self.s_lo, self.s_hi = (float(np.exp(self._guess.x[k] - np.log(HBARC3))) for k in (0, -1))
        self.s_pc, self.s_table_lo, self.s_table_hi = (float(v) for v in self.at_T(np.array([T_PC, *TABLE_T])).s)

    def _phi_i_Di(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """phi = p/T^4, i = (e - 3p)/T^4 and T di/dT at T [GeV] in [T_LO, T_HI] (1-d)."""
        phi, i, Di = np.empty_like(T), np.empty_like(T), np.empty_like(T)
        lo, hi = T < T1, T > T2
        mid = ~(lo | hi)
        if lo.any():
            t = T[lo]
            n = t.size
            p3, i3 = _hrg_phi_i(np.concatenate([t, t * (1 + FD_STEP), t * (1 - FD_STEP)]))
            phi[lo], i[lo] = p3[:n], i3[:n]
            Di[lo] = (i3[n:2 * n] - i3[2 * n:]) / np.log((1 + FD_STEP) / (1 - FD_STEP))
        if mid.any():
            t = T[mid]
            phi[mid] = self.window.p_T4(t)
            i[mid], Di[mid] = self.window.e3p_T4(t), t * self.window.de3p_T4_dT(t)
        if hi.any():
            t = T[hi]
            phi[hi], i[hi], Di[hi] = lattice.p_T4(t), lattice.e3p_T4(t), t * lattice.de3p_T4_dT(t)
        return phi, i, Di

    def at_T(self, T: ArrayLike) -> State:
        """The state at T [GeV] and mu = 0; T outside [T_LO, T_HI] (or NaN) gives OUT_OF_RANGE with zeros."""
        t = as_array(T)
        ok = (t >= T_LO) & (t <= T_HI)
        tt = np.where(ok, t, T1).ravel()
        phi, i, Di = self._phi_i_Di(tt)
        return self._state(tt, phi, i, _cs2(phi, i, Di), ok.ravel(), t.shape, tt >= T_PC)

    @staticmethod
    def _state(T: np.ndarray, phi: np.ndarray, i: np.ndarray, cs2: np.ndarray, ok: np.ndarray,
               shape: tuple[int, ...], qgp: np.ndarray, s: np.ndarray | None = None) -> State:
        T4 = T**4 / HBARC3
        P, e = phi * T4, (i + 3 * phi) * T4
        s = (i + 4 * phi) * T4 / T if s is None else s
        phase = np.where(ok, np.where(qgp, QGP, HADRONIC), OUT_OF_RANGE).astype(np.int8)
        fields = {k: np.where(ok, v, 0.0).reshape(shape) for k, v in (("T", T), ("e", e), ("P", P), ("s", s),
                                                                        ("cs2", cs2))}
        zeros = np.zeros(shape)
        return State(**fields, muB=zeros, muS=zeros, nB=zeros, nS=zeros, phase=phase.reshape(shape))

    def at_s(self, s: ArrayLike, near: State | None = None) -> State:
        """The state at entropy density s [fm^-3] (mu = 0), exact to round-off.

        Newton's method on ln s(ln T), with d ln s/d ln T = T (ds/dT)/s = 1/c_s^2 (c_s^2 = dp/de = s dT/(T ds), as
        de = T ds at mu = 0), from a cubic Hermite guess (or from ``near``, a state of the same shape at nearby
        entropies). Once the residual r = ln s - ln s(T) is below 1e-8 the state is moved by one linear step
        (:func:`_linear_step`), with errors ~r^2; a ``near`` state that close is used without evaluating the EOS
        again. s outside [s(T_LO), s(T_HI)] gives OUT_OF_RANGE with zeros.
        """
        s_in = as_array(s)
        shape = s_in.shape
        ok = ((s_in >= self.s_lo) & (s_in <= self.s_hi)).ravel()
        target = np.where(ok, s_in.ravel(), self.s_pc)
        lns = np.log(target)
        n = lns.size
        T, phi, i, c2 = (np.empty(n) for _ in range(4))

        def finish(k: np.ndarray, t: np.ndarray, p_: np.ndarray, i_: np.ndarray, c_: np.ndarray,
                   r: np.ndarray) -> None:
            T[k], phi[k] = _linear_step(t, p_, i_, c_, r)
            i[k], c2[k] = i_, c_

        if near is not None and np.shape(near.s) == shape:
            t, P, e, s0 = (np.ravel(getattr(near, f)) for f in ("T", "P", "e", "s"))
            with np.errstate(divide="ignore", invalid="ignore"):
                r = np.where(ok & (s0 > 0), lns - np.log(np.where(s0 > 0, s0, 1.0)), np.inf)
            close = np.abs(r) < NEWTON_TOL
            if close.all():
                p_ = P * HBARC3 / t**4
                finish(np.arange(n), t, p_, e * HBARC3 / t**4 - 3 * p_, np.ravel(near.cs2), r)
                return self._finish(T, phi, target, c2, ok, shape)
            lnT = np.where(np.abs(r) < 0.1, np.log(np.where(t > 0, t, 1.0)), self._guess(lns + np.log(HBARC3)))
        else:
            lnT = self._guess(lns + np.log(HBARC3))
        todo = np.arange(n)
        for _ in range(50):
            t = np.exp(lnT[todo])
            p_, i_, D_ = self._phi_i_Di(t)
            c_ = _cs2(p_, i_, D_)
            r = lns[todo] - np.log((i_ + 4 * p_) * t**3 / HBARC3)
            done = np.abs(r) < NEWTON_TOL
            finish(todo[done], t[done], p_[done], i_[done], c_[done], r[done])
            lnT[todo[~done]] += c_[~done] * r[~done]
            todo = todo[~done]
            if todo.size == 0:
                break
        else:
            raise RuntimeError("LatticeHRG.at_s: Newton's method did not converge")
        return self._finish(T, phi, target, c2, ok, shape)

    def _finish(self, T: np.ndarray, phi: np.ndarray, s: np.ndarray, cs2: np.ndarray, ok: np.ndarray,
                shape: tuple[int, ...]) -> State:
        """The state from T, phi and the exact s: i = s/T^3 - 4 phi, so that e + p = T s (the Euler relation)."""
        i = s * HBARC3 / T**3 - 4 * phi
        return self._state(T, phi, i, cs2, ok, shape, s >= self.s_pc, s)


def _linear_step(t: np.ndarray, phi: np.ndarray, i: np.ndarray, cs2: np.ndarray,
                 r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """From the state (T = t, p/T^4 = phi, (e - 3p)/T^4 = i, c_s^2) to the one whose ln s is larger by r:
    d ln T = c_s^2 r and dp = s dT (errors ~r^2). Returns the new T and p/T^4."""
    dT = t * np.expm1(cs2 * r)
    T = t + dT
    return T, (phi + (i + 4 * phi) * dT / t) * (t / T) ** 4


def _cs2(phi: np.ndarray, i: np.ndarray, Di: np.ndarray) -> np.ndarray:
    """c_s^2 = (4 phi + i)/(12 phi + 7 i + T di/dT) (lattice.py's module docstring)."""
    return (4 * phi + i) / (12 * phi + 7 * i + Di)


# ---------------------------------------------------------------------------------------------------------------
# The susceptibilities chi2B, chi2S, chi11BS (module docstring, "Small mu_B"): rows of the (3, 3, n) arrays below are
# the three susceptibilities in this order, columns the value, D chi and D^2 chi (D = T d/dT).

CHI_NAMES = ("chi2B", "chi2S", "chi11BS")


@functools.lru_cache(maxsize=1)
def _hrg_groups() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The hadrons carrying B or S, grouped by (mass, statistics): masses, statistics, weights (g B^2, g S^2, g B S)."""
    tab = load_species()
    groups: dict[tuple[float, int], np.ndarray] = {}
    for k in np.flatnonzero(tab.hadron):
        b, sq = int(tab.B[k]), int(tab.S[k])
        if b or sq:
            w = groups.setdefault((float(tab.mass[k]), int(tab.stat[k])), np.zeros(3))
            w += float(tab.g[k]) * np.array([b * b, sq * sq, b * sq])
    keys = sorted(groups)
    return (np.array([m for m, _ in keys]), np.array([st for _, st in keys]),
            np.array([groups[key] for key in keys]))


def hrg_susceptibilities(T: ArrayLike) -> np.ndarray:
    """chi2B, chi2S, chi11BS of spherio's hadron gas (pole masses, mu = 0) and their D, D^2: shape (3, 3, *T.shape).

    Exact Bessel sums (PHYSICS.md 3.1 differentiated twice in mu/T): species i of mass m, degeneracy g, statistics
    eta and charges (B, S) adds X Y g/(2 pi^2) sum_k eta^(k+1) f_k, f_k = y^2 K_2(k y), y = m/T (the Boltzmann
    term k = 1 alone is X Y P_i/T^4); D f_k = k y^3 K_1(k y), D^2 f_k = k^2 y^4 K_0(k y) - 2 k y^3 K_1(k y). The
    sum stops where e^(-(k - 1) y) < 1e-17. About 0.1 ms per temperature: the EOS interpolates it (Susceptibilities).
    """
    T = np.asarray(T, dtype=float)
    t = T.ravel()
    out = np.zeros((3, 3, t.size))
    masses, stats, weights = _hrg_groups()
    for m, eta, w in zip(masses, stats, weights, strict=True):
        y = m / t
        f = np.zeros((3, t.size))
        for k in range(1, int(np.ceil(39.0 / y.min())) + 2):
            z = k * y
            k0, k1 = special.k0e(z) * np.exp(-z), special.k1e(z) * np.exp(-z)
            sign = float(eta) ** (k + 1)
            f[0] += sign * y * y * (k0 + 2 * k1 / z)
            f[1] += sign * k * y**3 * k1
            f[2] += sign * (k * k * y**4 * k0 - 2 * k * y**3 * k1)
        out += w[:, None, None] * f[None] / (2 * np.pi**2)
    return out.reshape((3, 3, *T.shape))


@dataclass(frozen=True)
class LatticeChiFit:
    """The lattice susceptibilities of Noronha-Hostler, Parotto, Ratti and Stafford, PRC 100, 064910 (2019),
    arXiv:1902.06723 (Wuppertal-Budapest lattice data, N_t = 12, merged with the HRG below T ~ 0.13 GeV and fitted on
    T = 0.03-0.80 GeV; module docstring). chi2B = f3 exp(-h1/t - h2/t^2) [1 + tanh(f4 t + f5)], t = T/T0; chi2S and
    chi11BS = sum_n a_n u^n / sum_n b_n u^n + c0, u = Tc/T (coefficients ascending in u)."""

    T0: float = 0.200
    h1: float = -0.325372
    h2: float = 0.497729
    f3: float = 0.148987
    f4: float = 6.66388
    f5: float = -5.07725
    Tc: float = 0.154
    a2S: tuple[float, ...] = (0.728917, -1.73212, 1.61219, -0.706361, 0.192223, -0.0164219, -0.0040308, 0.00044212)
    b2S: tuple[float, ...] = (0.634185, -0.484646, -3.02879, 7.29526, -5.94029, 0.954829, 0.782178, 0.0848009)
    c2S: float = 0.00083
    a11: tuple[float, ...] = (-3.42744, 0.0807472, 0.155933, 1.76331, -0.350538, -0.547143, 0.0641196, -0.000271926)
    b11: tuple[float, ...] = (8.81578, 4.53879, 70.1272, -212.977, -287.925, 1688.03, -2130.95, 901.004)
    c11: float = 0.0


PAROTTO2019 = LatticeChiFit()


def _rational(u: np.ndarray, a: tuple[float, ...], b: tuple[float, ...], c0: float) -> np.ndarray:
    """R = A(u)/B(u) + c0 and D R, D^2 R (D = T d/dT = -u d/du): shape (3, *u.shape)."""
    pa, pb = np.array(a), np.array(b)
    A, A1, A2 = (P.polyval(u, P.polyder(pa, k)) for k in range(3))
    B, B1, B2 = (P.polyval(u, P.polyder(pb, k)) for k in range(3))
    q = A / B
    q1 = (A1 - q * B1) / B
    q2 = (A2 - 2 * q1 * B1 - q * B2) / B
    return np.array([q + c0, -u * q1, u * q1 + u * u * q2])


def lattice_susceptibilities(T: ArrayLike, fit: LatticeChiFit = PAROTTO2019) -> np.ndarray:
    """chi2B, chi2S, chi11BS of the lattice parametrisation (:class:`LatticeChiFit`) and their D, D^2 (analytic):
    shape (3, 3, *T.shape), T [GeV]. chi2B: with L = ln chi2B and th = tanh(f4 t + f5), D L = h1/t + 2 h2/t^2 +
    f4 t (1 - th), D^2 L = -h1/t - 4 h2/t^2 + f4 t (1 - th) - f4^2 t^2 (1 - th^2), D chi = chi D L,
    D^2 chi = chi (D^2 L + (D L)^2); the rational ones: :func:`_rational`."""
    T = np.asarray(T, dtype=float)
    t = T / fit.T0
    th = np.tanh(fit.f4 * t + fit.f5)
    chi = fit.f3 * np.exp(-fit.h1 / t - fit.h2 / t**2) * (1 + th)
    DL = fit.h1 / t + 2 * fit.h2 / t**2 + fit.f4 * t * (1 - th)
    D2L = -fit.h1 / t - 4 * fit.h2 / t**2 + fit.f4 * t * (1 - th) - (fit.f4 * t) ** 2 * (1 - th * th)
    u = fit.Tc / T
    return np.array([[chi, chi * DL, chi * (D2L + DL * DL)], _rational(u, fit.a2S, fit.b2S, fit.c2S),
                     _rational(u, fit.a11, fit.b11, fit.c11)])


class _Quintic:
    """Piecewise quintic Hermite interpolation on nodes u_j (increasing) through values and first and second
    derivatives (``y`` of shape (n, 3, m): node, order, component); C^2, errors O(h^6). Calling it gives the value
    and its first two derivatives at u (1-d; clamped to the nodes' range), each of shape (len(u), m)."""

    def __init__(self, u: np.ndarray, y: np.ndarray):
        self.u, self.h = u, np.diff(u)
        h = self.h[:, None]
        y0, d0, e0 = y[:-1, 0], h * y[:-1, 1], h * h * y[:-1, 2]
        y1, d1, e1 = y[1:, 0], h * y[1:, 1], h * h * y[1:, 2]
        dy = y1 - y0
        self.coef = np.stack([y0, d0, e0 / 2, 10 * dy - 6 * d0 - 4 * d1 - (3 * e0 - e1) / 2,
                              -15 * dy + 8 * d0 + 7 * d1 + (3 * e0 - 2 * e1) / 2,
                              6 * dy - 3 * (d0 + d1) - (e0 - e1) / 2], axis=1)  # (n - 1, 6, m), in t = (u - u_j)/h
        self.u0, self.step = float(u[0]), float((u[-1] - u[0]) / (u.size - 1))

    def __call__(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        last = self.h.size - 1
        j = np.clip(np.floor((u - self.u0) / self.step), 0, last).astype(np.int64)  # the nodes are uniform ...
        j = np.clip(j - (u < self.u[j]) + (u >= self.u[j + 1]), 0, last)  # ... up to rounding
        h = self.h[j][:, None]
        t = ((u - self.u[j]) / self.h[j])[:, None]
        a = self.coef[j]
        v = a[:, 0] + t * (a[:, 1] + t * (a[:, 2] + t * (a[:, 3] + t * (a[:, 4] + t * a[:, 5]))))
        d = a[:, 1] + t * (2 * a[:, 2] + t * (3 * a[:, 3] + t * (4 * a[:, 4] + t * 5 * a[:, 5])))
        dd = 2 * a[:, 2] + t * (6 * a[:, 3] + t * (12 * a[:, 4] + t * 20 * a[:, 5]))
        return v, d / h, dd / (h * h)


class Susceptibilities:
    """The joined chi2B, chi2S, chi11BS(T) on [T_LO, T_HI]: the HRG's below T_1, the lattice fit's above T_2, and in
    between, for each, the polynomial (Krogh, degree 9 in x = (T - T_1)/(T_2 - T_1)) matching the value and 4
    derivatives at both ends, as the trace anomaly (C^4 in T). Below T_1 the HRG's are the quintic Hermite interpolant
    in ln T of ln|chi| through N_CHI nodes (T_1 one of them) carrying the exact ln|chi|, D ln|chi| and D^2 ln|chi|
    (:func:`hrg_susceptibilities`; within ~1e-15 of the Bessel sums): D chi and D^2 chi are the interpolant's own,
    so the EOS built on them is exactly consistent (s = dP/dT), and chi, D chi, D^2 chi are the exact ones at T_1."""

    def __init__(self) -> None:
        u = np.linspace(np.log(T1), np.log(0.99 * T_LO), N_CHI)[::-1]  # ln T_1 exactly the last node
        h = hrg_susceptibilities(np.exp(u))  # (3 chi, 3 orders, n)
        self._sign = np.sign(h[:, 0, -1])
        L1 = h[:, 1] / h[:, 0]
        ln = np.stack([np.log(np.abs(h[:, 0])), L1, h[:, 2] / h[:, 0] - L1 * L1], axis=-1)  # (3, n, 3 orders)
        self._hrg = _Quintic(u, np.moveaxis(ln, 0, -1))  # (n, 3 orders, 3 chi)
        width = T2 - T1
        scale = width ** np.arange(N_MATCH)
        ends = [_chi_orders(hrg_susceptibilities, T1), _chi_orders(lattice_susceptibilities, T2)]
        krogh = [KroghInterpolator([0.0] * N_MATCH + [1.0] * N_MATCH,
                                   np.concatenate([ends[0][j] * scale, ends[1][j] * scale])) for j in range(3)]
        # the same polynomials in powers of x (their Taylor series at x = 0), faster to evaluate
        fact = np.cumprod([1.0, *range(1, 2 * N_MATCH)])
        self._window = np.array([kr.derivatives(0.0, der=2 * N_MATCH) / fact for kr in krogh])  # (3, 10)

    def __call__(self, T: np.ndarray) -> np.ndarray:
        """chi2B, chi2S, chi11BS and their D, D^2 at T [GeV] in [0.99 T_LO, T_HI] (1-d): shape (3, 3, n)."""
        out = np.empty((3, 3, T.size))
        lo, hi = T < T1, T > T2
        mid = ~(lo | hi)
        if lo.any():
            u = np.log(T[lo])
            L, L1, L2 = (v.T for v in self._hrg(u))
            chi = self._sign[:, None] * np.exp(L)
            out[:, 0, lo], out[:, 1, lo], out[:, 2, lo] = chi, chi * L1, chi * (L2 + L1 * L1)
        if mid.any():
            t = T[mid]
            width = T2 - T1
            x = (t - T1) / width
            for j, c in enumerate(self._window):
                k0, k1, k2 = (P.polyval(x, P.polyder(c, m)) for m in range(3))
                d1, d2 = k1 / width, k2 / width**2  # d chi/dT, d^2 chi/dT^2
                out[j, 0, mid], out[j, 1, mid], out[j, 2, mid] = k0, t * d1, t * d1 + t * t * d2
        if hi.any():
            out[:, :, hi] = lattice_susceptibilities(T[hi])
        return out


def _chi_orders(f: Callable[[np.ndarray], np.ndarray], T: float) -> np.ndarray:
    """d^k chi/dT^k, k = 0 .. N_MATCH - 1, of the three susceptibilities of ``f`` at T: shape (3, N_MATCH). Orders
    0-2 from the analytic D chi, D^2 chi (d chi/dT = D chi/T, d^2 chi/dT^2 = (D^2 chi - D chi)/T^2), higher ones
    from :func:`lattice.derivatives` of d^2 chi/dT^2 (~1e-10)."""
    t = np.array([T])
    v = f(t)[:, :, 0]
    out = np.empty((3, N_MATCH))
    out[:, 0], out[:, 1], out[:, 2] = v[:, 0], v[:, 1] / T, (v[:, 2] - v[:, 1]) / T**2
    for j in range(3):
        def second(tt: np.ndarray, j: int = j) -> np.ndarray:
            w = f(tt.ravel())[j]
            return ((w[2] - w[1]) / tt.ravel() ** 2).reshape(tt.shape)

        out[j, 3:] = lattice.derivatives(second, t, N_MATCH - 3)[1:, 0]
    return out


@functools.lru_cache(maxsize=1)
def susceptibilities() -> Susceptibilities:
    """The joined susceptibilities, built once per process."""
    return Susceptibilities()


@functools.lru_cache(maxsize=1)
def _base() -> LatticeHRG:
    """The EOS at mu_B = 0, built once per process (shared by 07 and 08)."""
    return LatticeHRG()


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
    """The exact ieos 07 (``neutral=False``: mu_S = 0) or 08 (strangeness neutral) EOS at small mu_B (module
    docstring, "Small mu_B"): P = T^4 [phi(T) + c(T) x^2/2], x = mu_B/T, with c = chi2B (07) or chi2B -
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

    def coefficient(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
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
            for k in ("T", "e", "P", "s", "cs2", "phase"):
                f[k][zero] = getattr(st, k)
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


def _stack(st0: State, f: dict[str, np.ndarray], shape: tuple[int, ...]) -> State:
    """The grid's State: row 0 (n_B = 0) from LatticeHRG, the rows above from TaylorEOS's flat fields."""
    rows = (shape[0] - 1, shape[1])
    return State(**{k: np.concatenate([np.asarray(getattr(st0, k))[None], f[k].reshape(rows)]) for k in f})


class Built:
    """The cached parts of ieos 07 or 08: the exact EOS, its table (Kernel), the table's measured accuracy and which
    of its nodes lie beyond |mu_B|/T = X_MAX."""

    def __init__(self, neutral: bool, nx: int, nr: int, r_max: float):
        if nr < 2:
            raise ValueError("ieos 07/08 tables need n_B/s rows: nr >= 2")
        self.exact = TaylorEOS(neutral)
        base = self.exact.base
        lo, hi = base.s_table_lo, base.s_table_hi
        s_node = float(np.exp(np.log(base.s_pc)))  # the grid point tabulate puts on s_pc (align)

        def label(st: State) -> np.ndarray:
            # n_B = 0: 0 below s_pc, 1/2 on it, 1 above (the lookup's label is exact there); n_B > 0: T against T_pc
            by_s = np.where(st.s > s_node, 1.0, np.where(st.s < s_node, 0.0, 0.5))
            by_T = np.where(st.T > T_PC, 1.0, np.where(st.T < T_PC, 0.0, 0.5))
            return np.where(st.nB == 0, by_s, by_T)

        cache: dict[str, object] = {}

        def exact(s: np.ndarray, nb: np.ndarray) -> State:
            # tabulate asks for the grid, then for its neighbours (s, n_B) (1 -+ 1e-9) (c_s^2 and dT from each side
            # of a node) and (s, n_B -+ 1e-5 n_B) and (s, ~1e-5 of row 1's n_B) (dT/dr, dmu_B/dr): those start from
            # the grid's states (the node itself, or the node n_B = 0 of its column) and take one linear step (errors
            # ~1e-18, and ~1e-10 in the latter, even in the step: it cancels in the central differences); anything
            # else is solved afresh. The row n_B = 0 as LatticeHRG.at_s with near (the 1-d table's row to the bit)
            if not cache:
                st0 = base.at_s(s[0])
                f, aux = self.exact._solve(s[1:].ravel(), nb[1:].ravel())
                a0 = self.exact._aux0(st0)  # for steps off row 0
                both = _Aux(*(np.concatenate([u, v], axis=-1) for u, v in zip(a0, aux, strict=True)))
                cache.update(st0=st0, s=s.copy(), nb=nb.copy(), rho=self.exact.rho(s[0]), aux=both)
                return _stack(st0, f, s.shape)
            aux: _Aux = cache["aux"]  # type: ignore[assignment]
            cs, cn = cache["s"], cache["nb"]  # type: ignore[misc]
            flat_s, flat_nb = s.ravel(), nb.ravel()
            # step from the node itself, or from the node n_B = 0 of its column where the step in mu_B/T (~n_B/(s rho))
            # is as small
            own = np.arange(flat_s.size)
            col = own % s.shape[1]
            near_node = (np.abs(np.log(flat_s / cs.ravel())) < 1e-4) & (  # type: ignore[attr-defined]
                np.abs(flat_nb - cn.ravel()) < 1e-4 * np.abs(cn.ravel()))  # type: ignore[attr-defined]
            near_zero = (np.abs(np.log(flat_s / cs[0][col])) < 1e-4) & (  # type: ignore[index]
                np.abs(flat_nb) < 1e-4 * flat_s * cache["rho"][col])  # type: ignore[index]
            start = np.where(near_node, own, col)
            close = near_node | near_zero
            f = self.exact.near(_Aux(*(v[..., start] for v in aux)), flat_s, flat_nb)
            far = np.flatnonzero(~close)
            if far.size:
                g, _ = self.exact._solve(flat_s[far], flat_nb[far])
                for k, v in g.items():
                    f[k][far] = v
            if np.all(nb[0] == 0):
                st0 = base.at_s(s[0], near=cache["st0"])  # type: ignore[arg-type]
                return _stack(st0, {k: v[s.shape[1]:] for k, v in f.items()}, s.shape)
            return State(**{k: v.reshape(s.shape) for k, v in f.items()})

        # the rows end at n_B/s = min(r_max, the edge of |mu_B|/T <= X_MAX), 1e-3 inside it
        self.kernel = tabulate(exact, lo, hi, nx, r_max, nr, qgp_fraction=label, align=(base.s_pc, hi),
                               first_order=False, rho=self.exact.rho,
                               r_top=lambda s_: (1.0 - EDGE_MARGIN) * self.exact.r_edge(s_))
        self.r_max, self.nr = r_max, nr
        self.valid = cache["aux"].valid.reshape(nr, -1)  # type: ignore[attr-defined]
        # accuracy() skips cells whose label changes along ln s in either row; measure on a copy whose label is 0
        # at the nodes within |mu_B|/T <= X_MAX and -+1 (alternating along ln s) beyond, so that every cell with its
        # 4 nodes within counts, and no other
        table = self.kernel.table.copy()
        table[QGP_FRACTION] = np.where(self.valid, 0.0, (-1.0) ** np.arange(table.shape[2]))

        def unlabelled(s: np.ndarray, nb: np.ndarray) -> State:
            # the surrogate's states (within ~3e-10 of at_s, c_s^2 ~1e-8: far below the errors measured), fast
            f, _ = self.exact._solve(s.ravel(), nb.ravel(), fast=True)
            st = State(**{k: v.reshape(s.shape) for k, v in f.items()})
            return dataclasses.replace(st, phase=np.where(st.phase == OUT_OF_RANGE, OUT_OF_RANGE, HADRONIC)
                                       .astype(np.int8))

        self.rtol, self.cs2_atol = accuracy(Kernel(self.kernel.kind, self.kernel.par, table), unlabelled)
        self.rtol0, self.cs2_atol0 = accuracy(Kernel(self.kernel.kind, self.kernel.par, table[:, :1]), unlabelled)


def built(neutral: bool = False, nx: int = NX, nr: int = NR, r_max: float = R_MAX) -> Built:
    """The exact EOS and its table for 07 (neutral=False) or 08, built once per process (~2.5-3 s, one core)."""
    return _built(bool(neutral), int(nx), int(nr), float(r_max))


@functools.lru_cache(maxsize=4)
def _built(neutral: bool, nx: int, nr: int, r_max: float) -> Built:
    return Built(neutral, nx, nr, r_max)


@register(7)
class LatticeHRGEOS(EOS):
    """ieos 07: HotQCD 2014 lattice EOS joined to the hadron resonance gas, second order in mu_B, mu_S = 0 (module
    docstring)."""

    ieos = 7
    title = "HotQCD 2014 lattice EOS joined to the hadron resonance gas, second order in mu_B (mu_S = 0)"
    has_baryon = True
    neutral: ClassVar[bool] = False
    T_pc: ClassVar[float] = T_PC

    def __init__(self, **_: object):
        self.parts = built(self.neutral)
        self.exact = self.parts.exact
        self._kernel = self.parts.kernel
        self.lookup_rtol, self.cs2_atol = self.parts.rtol, self.parts.cs2_atol  # type: ignore[misc]

    def at_T(self, T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0) -> State:
        """The state at T [GeV] and mu_B [GeV] (mu_S is ignored: 0 in 07, the strangeness-neutral one in 08)."""
        return self.exact.at_T(T, muB, muS)

    def exact_at_s(self, s: ArrayLike, nB: ArrayLike = 0.0) -> State:
        """The exact entropy representation (what the table is made of); at_s/at_e are the hydro's lookups."""
        return self.exact.at_s(s, nB)

    def kernel(self) -> Kernel:
        return self._kernel

    def checks(self) -> list[str]:
        x, parts = self.exact, self.parts
        tab = self._kernel.table
        x0, dx = self._kernel.par[:2]
        t = np.array([0.1, 0.15, 0.2, 0.3])
        reach = ", ".join(f"{v:.3g} at {1e3 * T:g} MeV" for T, v in zip(t, r_valid(x, t), strict=True))
        mub = ", ".join((f"{v:.3g}" if np.isfinite(v) else "out of reach") + f" at {1e3 * T:g} MeV"
                        for T, v in zip(t, mu_over_T(x, t, parts.r_max), strict=True))
        return [*super().checks(),
                f"trace anomaly: HRG ({x.hadrons} hadrons, pole masses, mu = 0) below T_1 = {T1:g} GeV, HotQCD 2014 "
                f"above T_2 = {T2:g} GeV, polynomial matching {N_MATCH} orders at both ends in between",
                f"pressure: the HRG's below T_1 and HotQCD's above T_2, both exactly (the window's trace anomaly "
                f"carries the difference; anchoring at the HRG alone would leave the lattice p/T^4 + C above T_2, "
                f"C = {x.C:.6f})",
                f"T in [{T_LO:g}, {T_HI:g}] GeV (s in [{x.s_lo:.4g}, {x.s_hi:.4g}] fm^-3); T_pc = {1e3 * T_PC:g} MeV "
                f"(s = {x.s_pc:.6g} fm^-3): hadronic below, QGP above (crossover label, no mixed phase)",
                "mu_B: P = P(T, 0) + T^4 c(T) (mu_B/T)^2/2, c = "
                + ("chi2B - chi11BS^2/chi2S along n_S = 0 (mu_S = -chi11BS/chi2S mu_B)" if x.neutral
                   else "chi2B (mu_S = 0)")
                + "; chi: the HRG's below T_1, Noronha-Hostler, Parotto, Ratti, Stafford PRC 100 064910 (2019) above "
                f"T_2, joined like the trace anomaly; valid (and tabulated) for |mu_B|/T <= {X_MAX:g}, beyond: "
                "the state at the edge, flagged out of range",
                f"table: {tab.shape[2]} x {tab.shape[1]} points, s in [{np.exp(x0):.4g}, "
                f"{np.exp(x0 + dx * (tab.shape[2] - 1)):.4g}] fm^-3, n_B/s up to {parts.r_max:g} (rows uniform in "
                f"asinh(n_B/s/rho)); e, P, T within "
                f"{self.lookup_rtol:.1e} (relative), c_s^2 within {self.cs2_atol:.1e} where |mu_B|/T <= {X_MAX:g} "
                f"(n_B = 0: {parts.rtol0:.1e}, {parts.cs2_atol0:.1e}); each column ends at n_B/s = "
                f"min({parts.r_max:g}, "
                f"the edge of |mu_B|/T <= {X_MAX:g}), beyond which lookups are flagged out of range",
                f"n_B/s reached at |mu_B|/T = {X_MAX:g}: {reach}; mu_B/T at n_B/s = {parts.r_max:g}: {mub}"]


@register(8)
class LatticeHRGNeutralEOS(LatticeHRGEOS):
    """ieos 08: ieos 07 with local strangeness neutrality, n_S = 0 (module docstring)."""

    ieos = 8
    title = ("HotQCD 2014 lattice EOS joined to the hadron resonance gas, second order in mu_B, strangeness neutral "
             "(n_S = 0)")
    neutral = True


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
