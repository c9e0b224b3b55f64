"""ieos 07 and 08: the HotQCD 2014 lattice EOS joined to spherio's hadron resonance gas at mu_B = 0.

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

Chemical potentials: has_baryon = False, so mu_B and mu_S are ignored (the state at mu = 0, with mu = n = 0), as the
EOS contract asks of every EOS without a baryon charge. The small-mu_B extension P(T, mu_B) = P(T, 0) +
chi_2(T) mu_B^2/2 is not built yet. ieos 08 (local strangeness neutrality) is the same EOS: at mu_B = 0 strangeness
neutrality holds with mu_S = 0; the two would differ only with the mu_B extension.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import ClassVar

import numpy as np
from scipy.interpolate import CubicHermiteSpline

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


class Built:
    """The cached parts of ieos 07/08: the exact EOS, its table (Kernel) and the table's measured accuracy."""

    def __init__(self, nx: int):
        self.exact = LatticeHRG()
        lo, hi = self.exact.s_table_lo, self.exact.s_table_hi
        s_node = float(np.exp(np.log(self.exact.s_pc)))  # the grid point tabulate puts on s_pc (align)

        def label(st: State) -> np.ndarray:  # 0 below s_pc, 1/2 on it, 1 above: the lookup's label is exact
            return np.where(st.s > s_node, 1.0, np.where(st.s < s_node, 0.0, 0.5))

        last: list[State] = []

        def exact(s: np.ndarray, nb: np.ndarray) -> State:
            # tabulate asks for the grid, then for s (1 -+ 1e-9) (c_s^2 from each side of a node): those two
            # start from the grid's states and take the linear step alone (exact to ~1e-18; saves 2/3 of the time)
            st = self.exact.at_s(s, near=last[0] if last else None)
            last[:] = last or [st]
            return st

        self.kernel = tabulate(exact, lo, hi, nx, qgp_fraction=label, align=(self.exact.s_pc, hi), first_order=False)
        # accuracy() skips cells whose label changes; measure on a label-free copy so that every cell counts
        table = self.kernel.table.copy()
        table[QGP_FRACTION] = 0.0

        def unlabelled(s: np.ndarray, nb: np.ndarray) -> State:
            st = self.exact.at_s(s)
            return dataclasses.replace(st, phase=np.where(st.phase == OUT_OF_RANGE, OUT_OF_RANGE, HADRONIC)
                                       .astype(np.int8))

        self.rtol, self.cs2_atol = accuracy(Kernel(self.kernel.kind, self.kernel.par, table), unlabelled)


@functools.lru_cache(maxsize=4)
def built(nx: int = NX) -> Built:
    """The exact EOS and its table, built once per process (0.7-0.9 s on one core, mostly ``hrg``)."""
    return Built(nx)


@register(7)
class LatticeHRGEOS(EOS):
    """ieos 07: HotQCD 2014 lattice EOS joined to the hadron resonance gas at mu_B = 0 (module docstring)."""

    ieos = 7
    title = "HotQCD 2014 lattice EOS joined to the hadron resonance gas (mu_B = 0)"
    has_baryon = False
    T_pc: ClassVar[float] = T_PC

    def __init__(self, **_: object):
        parts = built()
        self.exact = parts.exact
        self._kernel = parts.kernel
        self.lookup_rtol, self.cs2_atol = parts.rtol, parts.cs2_atol  # type: ignore[misc]

    def at_T(self, T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0) -> State:
        """The state at T [GeV] and mu = 0 (mu_B and mu_S are ignored: has_baryon = False)."""
        return self.exact.at_T(T)

    def exact_at_s(self, s: ArrayLike) -> State:
        """The exact entropy representation (what the table is made of); at_s/at_e are the hydro's lookups."""
        return self.exact.at_s(s)

    def kernel(self) -> Kernel:
        return self._kernel

    def checks(self) -> list[str]:
        x = self.exact
        tab = self._kernel.table
        x0, dx = self._kernel.par[:2]
        return [*super().checks(),
                f"trace anomaly: HRG ({x.hadrons} hadrons, pole masses, mu = 0) below T_1 = {T1:g} GeV, HotQCD 2014 "
                f"above T_2 = {T2:g} GeV, polynomial matching {N_MATCH} orders at both ends in between",
                f"pressure: the HRG's below T_1 and HotQCD's above T_2, both exactly (the window's trace anomaly "
                f"carries the difference; anchoring at the HRG alone would leave the lattice p/T^4 + C above T_2, "
                f"C = {x.C:.6f})",
                f"T in [{T_LO:g}, {T_HI:g}] GeV (s in [{x.s_lo:.4g}, {x.s_hi:.4g}] fm^-3); T_pc = {1e3 * T_PC:g} MeV "
                f"(s = {x.s_pc:.6g} fm^-3): hadronic below, QGP above (crossover label, no mixed phase)",
                f"table: {tab.shape[2]} x {tab.shape[1]} points, s in [{np.exp(x0):.4g}, "
                f"{np.exp(x0 + dx * (tab.shape[2] - 1)):.4g}] fm^-3; e, P, T within {self.lookup_rtol:.1e} "
                f"(relative), c_s^2 within {self.cs2_atol:.1e}"]


@register(8)
class LatticeHRGNeutralEOS(LatticeHRGEOS):
    """ieos 08: ieos 07 with local strangeness neutrality, which at mu_B = 0 holds with mu_S = 0: the same EOS."""

    ieos = 8
    title = ("HotQCD 2014 lattice EOS joined to the hadron resonance gas, strangeness neutral (mu_B = 0, "
             "so mu_S = 0: the same as ieos 07)")
