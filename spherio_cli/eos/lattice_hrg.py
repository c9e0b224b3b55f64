"""ieos 07/08 at mu_B = 0: spherio's hadron resonance gas joined to the HotQCD 2014 lattice EOS (:class:`LatticeHRG`).

The physics and the numbers (the trace anomaly, the pressure, the range, the phase label): the module docstring of
:mod:`.lattice_eos`. The window and the temperatures defined here are shared by the susceptibilities
(:mod:`.lattice_chi`), the expansion in mu_B (:mod:`.lattice_taylor`) and the tables (:mod:`.lattice_eos`).
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from ..hadrons.species import load_species
from ..hadrons.thermal import hrg
from ..units import HBARC3
from . import lattice
from .base import HADRONIC, OUT_OF_RANGE, QGP, ArrayLike, State, as_array

T1, T2, N_MATCH = 0.155, 0.250, 5  # GeV: the join window and the orders matched at each end
T_PC = lattice.HOTQCD2014.Tc  # 0.154 GeV: HotQCD's pseudo-critical temperature, the phase label's switch
T_LO, T_HI = 0.015, 1.1  # GeV: where the exact EOS is defined
TABLE_T = (0.020, 1.0)  # GeV: the temperatures whose entropies bound the hydro's table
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
    """The exact joined EOS at mu_B = 0 (lattice_eos's module docstring): at_T, and at_s by Newton's method in ln T.

    Attributes: C, the constant Duke's anchoring (at the HRG, without the pressure-matching term) would add to the
    lattice p/T^4 above T_2; s_pc = s(T_pc), s_lo, s_hi = s(T_LO), s(T_HI), s_table_lo, s_table_hi = s at TABLE_T
    [fm^-3].
    """

    def __init__(self) -> None:
        phi1 = float(hrg_p_T4(np.array([T1]))[0])
        # p/T^4 integrated up from the HRG at T_1 through the window [T_1, T_2], reaching the lattice at T_2.
        join = functools.partial(lattice.JoinedEOS, hrg_e3p_T4, T1, phi1, T1=T1, T2=T2, n_match=N_MATCH, T_min=T1,
                                 T_max=T2)
        self.window = join(match_pressure=True)
        duke = join()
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


@functools.lru_cache(maxsize=1)
def _base() -> LatticeHRG:
    """The EOS at mu_B = 0, built once per process (shared by 07 and 08)."""
    return LatticeHRG()
