"""The MIT bag QGP with massless u, d, s quarks and gluons at finite chemical potentials (eosph_original() and
eosph_strangeness() of SPheRIO, QGP side), and the Gibbs phase boundary between two phases.

Pressure (natural units, then divided by (hbar c)^3), for N_c = 3 colours, quark chemical potentials
mu_u = mu_d = mu_B/3 and mu_s = mu_B/3 - mu_S (the s quark carries S = -1), a massless Dirac flavour with
g = 2 spin x 3 colour, quarks and antiquarks:

    P = 16 pi^2 T^4/90 + sum_f [7 pi^2 T^4/60 + mu_f^2 T^2/2 + mu_f^4/(4 pi^2)] - B
    s = dP/dT = 64 pi^2 T^3/90 + sum_f [7 pi^2 T^3/15 + mu_f^2 T]
    n_f = dP/dmu_f = mu_f T^2 + mu_f^3/pi^2,   n_B = (n_u + n_d + n_s)/3,   n_S = -n_s
    e = T s + mu_B n_B + mu_S n_S - P

At mu = 0 this is a_Q T^4 - B with g_Q = 16 + (7/8) 36 = 47.5 (PHYSICS.md 3.3). ``nf = 2`` drops the s quark.
Strangeness neutrality in the QGP (n_s = 0) means mu_s = 0, i.e. mu_S = mu_B/3.

:func:`critical_temperature` solves the Gibbs condition P_Q(T, mu) = P_H(T, mu) for T at given chemical potentials,
for any hadron phase given as a function of (T, mu_B, mu_S) returning its pressure.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq

from ..units import HBARC3


class Phase(NamedTuple):
    """One phase at (T, mu_B, mu_S): P, e [GeV/fm^3]; s, nB, nS [fm^-3]."""

    P: np.ndarray
    e: np.ndarray
    s: np.ndarray
    nB: np.ndarray
    nS: np.ndarray


class BagQGP:
    """Massless quarks (nf = 2: u, d; nf = 3: u, d, s) and gluons in a bag of constant B = bag14^4."""

    def __init__(self, bag14: float = 0.220, nf: int = 3):
        if nf not in (2, 3):
            raise ValueError("nf must be 2 or 3")
        self.bag14, self.nf = bag14, nf
        self.B = bag14**4 / HBARC3  # GeV/fm^3

    def __call__(self, T: object, muB: object = 0.0, muS: object = 0.0) -> Phase:
        t, mb, ms = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (T, muB, muS)))
        mus = [mb / 3, mb / 3] + ([mb / 3 - ms] if self.nf == 3 else [])
        pi2 = math.pi**2
        p = 16 * pi2 * t**4 / 90
        s = 64 * pi2 * t**3 / 90
        n: list[np.ndarray] = []
        for mu in mus:
            p = p + 7 * pi2 * t**4 / 60 + mu**2 * t**2 / 2 + mu**4 / (4 * pi2)
            s = s + 7 * pi2 * t**3 / 15 + mu**2 * t
            n.append(mu * t**2 + mu**3 / pi2)
        nb = np.asarray(sum(n)) / 3  # sum() starts from the int 0: asarray tells mypy it is an array
        ns = -n[2] if self.nf == 3 else np.zeros_like(t)
        p, s, nb, ns = p / HBARC3 - self.B, s / HBARC3, nb / HBARC3, ns / HBARC3
        return Phase(P=p, e=t * s + mb * nb + ms * ns - p, s=s, nB=nb, nS=ns)

    def neutral_mu_s(self, muB: object) -> np.ndarray:
        """Local strangeness neutrality in the QGP: n_s = 0, i.e. mu_s = 0, mu_S = mu_B/3 (nf = 3)."""
        return np.asarray(muB, dtype=np.float64) / 3 if self.nf == 3 else np.zeros_like(np.asarray(muB, float))


PressureOf = Callable[..., np.ndarray | float]
"""A phase's pressure [GeV/fm^3] as a function of (T, mu_B, mu_S), vectorised in T."""


def critical_temperature(p_qgp: PressureOf, p_hadron: PressureOf, muB: float = 0.0, muS: float = 0.0,
                         t_lo: float = 0.05, t_hi: float = 0.4, step: float = 0.002) -> float:
    """T_c [GeV] at (mu_B, mu_S) where P_Q = P_H (Gibbs): the first crossing above t_lo, bracketed on a grid of
    ``step`` and refined by Brent's method to round-off.

    Below T_c the hadron phase has the larger pressure (it is the stable phase), above it the QGP. Only the first
    crossing counts: an ideal resonance gas, whose number of states grows with mass, overtakes the bag again at
    high T (at about 0.27 GeV for B^(1/4) = 0.220 GeV without the excluded volume), which is unphysical. Raises
    ValueError when P_Q - P_H does not become positive on [t_lo, t_hi] (no transition there).
    """
    def gap(t: float) -> float:
        return float(p_qgp(t, muB, muS)) - float(p_hadron(t, muB, muS))

    temps = np.arange(t_lo, t_hi + 0.5 * step, step)
    gaps = np.asarray(p_qgp(temps, muB, muS)) - np.asarray(p_hadron(temps, muB, muS))  # both vectorised in T
    first = np.flatnonzero(gaps > 0.0)
    if first.size == 0 or first[0] == 0:
        raise ValueError(f"no phase transition in T = [{t_lo}, {t_hi}] GeV at mu_B = {muB}, mu_S = {muS} "
                         f"(P_Q - P_H = {gaps[0]:.3g}, {gaps[-1]:.3g} GeV/fm^3 at the ends)")
    i = first[0]
    return float(brentq(gap, temps[i - 1], temps[i], xtol=1e-15, rtol=4 * np.finfo(float).eps))
