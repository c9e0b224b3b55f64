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

The code: :mod:`.lattice_hrg` (mu_B = 0: :class:`LatticeHRG`, :func:`hrg_e3p_T4`, :func:`hrg_p_T4`, the join window
and temperatures), :mod:`.lattice_chi` (the susceptibilities: :func:`hrg_susceptibilities`, :class:`LatticeChiFit`,
:func:`lattice_susceptibilities`, :class:`Susceptibilities`), :mod:`.lattice_taylor` (the second-order expansion:
:class:`TaylorEOS`, X_MAX, :func:`r_valid`, :func:`mu_over_T`), and this module: the tables (:class:`Built`,
:func:`built`) and the EOS classes registered as ieos 07 and 08.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import ClassVar

import numpy as np

from .base import EOS, HADRONIC, OUT_OF_RANGE, ArrayLike, Kernel, State, register
from .lattice_hrg import N_MATCH, T1, T2, T_HI, T_LO, T_PC
from .lattice_taylor import X_MAX, TaylorEOS, _Aux, mu_over_T, r_valid
from .lookup import QGP_FRACTION
from .table import accuracy, tabulate

NX = 700  # table points in ln s (measured accuracy: see checks())
EDGE_MARGIN = 1e-3  # the table's top row: this far (relative, in n_B/s) inside the edge of X_MAX
R_MAX, NR = 0.02, 41  # the table's n_B/s range and rows (measured accuracy: see checks())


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
                f, fresh = self.exact._solve(s[1:].ravel(), nb[1:].ravel())
                a0 = self.exact._aux0(st0)  # for steps off row 0
                both = _Aux(*(np.concatenate([u, v], axis=-1) for u, v in zip(a0, fresh, strict=True)))
                cache.update(st0=st0, s=s.copy(), nb=nb.copy(), rho=self.exact.rho(s[0]), aux=both)
                return _stack(st0, f, s.shape)
            aux: _Aux = cache["aux"]  # type: ignore[assignment]
            cs, cn = cache["s"], cache["nb"]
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
        # the n_B = 0 row as a contiguous table: a slice would compile every lookup kernel a second time (for
        # numba's non-contiguous layout), 4-5 s of a cold start
        row0 = np.ascontiguousarray(table[:, :1])
        self.rtol0, self.cs2_atol0 = accuracy(Kernel(self.kernel.kind, self.kernel.par, row0), unlabelled)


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
