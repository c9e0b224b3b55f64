"""ieos 03 (and 00): MIT bag QGP and a massless pion gas with a first-order transition (eosph_pion_bag1/2()).

PHYSICS.md 3.3, with a_X = g_X pi^2/90:
    P_Q = a_Q T^4 - B,  e_Q = 3 a_Q T^4 + B,  s_Q = 4 a_Q T^3,   g_Q = 16 + (7/8) 12 N_f = 37 for N_f = 2,
    P_H = a_H T^4,      e_H = 3 a_H T^4,      s_H = 4 a_H T^3,   g_H = 3 (pi+, pi-, pi0).
Gibbs: P_Q(T_c) = P_H(T_c) gives T_c = [90 B/((g_Q - g_H) pi^2)]^(1/4). In the entropy representation the mixed
phase fills s_H(T_c) < s < s_Q(T_c) at T = T_c, P = P_c = a_H T_c^4, e = T_c s - P_c, c_s^2 = 0 (volume fraction
of QGP lambda = (s - s_H)/(s_Q - s_H)); c_s^2 = 1/3 in both pure phases.

The bag constant is the keyword ``bagconst`` (B^(1/4) in GeV). The QGP has N_f = 2 massless flavours (u, d), as
the hadron side has no strangeness. No conserved charge: mu_B = mu_S = 0.
"""

from __future__ import annotations

import math

import numpy as np

from ..units import HBARC3
from .base import BAG, EOS, HADRONIC, QGP, ArrayLike, Kernel, State, as_array, register
from .massless import closed_form, stefan_boltzmann

G_PION = 3.0


def g_qgp(nf: int) -> float:
    """Degeneracy of a free QGP of gluons and nf massless quark flavours: 16 + (7/8) 2 spin 2 q/qbar 3 colour nf."""
    return 16.0 + 7.0 / 8.0 * 12.0 * nf


def critical_temperature(bag14: float, nf: int = 2, g_hadron: float = G_PION) -> float:
    """T_c [GeV] = [90 B/((g_Q - g_H) pi^2)]^(1/4) for B^(1/4) = bag14 [GeV] (PHYSICS.md 3.3)."""
    return (90.0 * bag14**4 / ((g_qgp(nf) - g_hadron) * math.pi**2)) ** 0.25


@register(3, 0)
class BagPionEOS(EOS):
    """ieos 03/00: MIT bag QGP (N_f = 2) + massless pion gas, first-order transition at T_c."""

    ieos = 3
    title = "MIT bag QGP (N_f = 2) + massless pion gas, first-order transition"

    def __init__(self, bagconst: float = 0.220, nf: int = 2, **_: object):
        self.bag14 = bagconst
        self.nf = nf
        self.aH = stefan_boltzmann(G_PION)
        self.aQ = stefan_boltzmann(g_qgp(nf))
        self.B = bagconst**4 / HBARC3  # GeV/fm^3
        self.Tc = critical_temperature(bagconst, nf)

    def at_T(self, T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0) -> State:
        """The stable phase: hadrons below T_c, QGP at and above (where P_Q >= P_H)."""
        t = as_array(T)
        hadron = closed_form(self.aH, t, HADRONIC)
        qgp = closed_form(self.aQ, t, QGP, self.B)
        pick = t >= self.Tc
        return State(*(np.where(pick, getattr(qgp, f), getattr(hadron, f)) for f in State.__dataclass_fields__))

    def kernel(self) -> Kernel:
        return Kernel(BAG, np.array([self.aH, self.aQ, self.B, self.Tc]))

    def checks(self) -> list[str]:
        sH, sQ = 4 * self.aH * self.Tc**3, 4 * self.aQ * self.Tc**3
        return [*super().checks(),
                f"B^(1/4) = {self.bag14:g} GeV (B = {self.B:.6g} GeV/fm^3), g_Q = {g_qgp(self.nf):g}, g_H = {G_PION:g}",
                f"T_c = {self.Tc * 1e3:.3f} MeV; mixed phase {sH:.6g} < s < {sQ:.6g} fm^-3, "
                f"{3 * self.aH * self.Tc**4:.6g} < e < {3 * self.aQ * self.Tc**4 + self.B:.6g} GeV/fm^3"]
