"""ieos 04: the massless pion gas (eosph_pion() of SPheRIO), for debugging and analytic tests.

P = g pi^2 T^4/90 with g = 3 (pi+, pi-, pi0): P = pi^2 T^4/30, e = 3P, s = 4P/T = 2 pi^2 T^3/15, c_s^2 = 1/3
(PHYSICS.md 3.2). No conserved charge: mu_B = mu_S = 0 and n_B, carried by the hydro, does not change the state.
"""

from __future__ import annotations

import math

import numpy as np

from ..units import HBARC3
from .base import EOS, HADRONIC, MASSLESS, OUT_OF_RANGE, ArrayLike, Kernel, State, as_array, register


def stefan_boltzmann(g: float) -> float:
    """A [GeV/fm^3 per GeV^4] of a massless boson gas of degeneracy g: P = A T^4, A = g pi^2/90/(hbar c)^3."""
    return g * math.pi**2 / 90.0 / HBARC3


def closed_form(a: float, T: ArrayLike, phase: int = HADRONIC, bag: float = 0.0) -> State:
    """The state of a gas with P = a T^4 - bag at temperature T (a negative T is out of range)."""
    t = as_array(T)
    bad = ~(t >= 0.0)
    t = np.where(bad, 0.0, t)
    zeros = np.zeros_like(t)
    p = a * t**4 - np.where(bad, 0.0, bag)
    return State(T=t, muB=zeros, muS=zeros, e=3.0 * a * t**4 + np.where(bad, 0.0, bag), P=p, s=4.0 * a * t**3,
                 nB=zeros, nS=zeros, cs2=np.where(bad, 0.0, 1.0 / 3.0),
                 phase=np.where(bad, OUT_OF_RANGE, phase).astype(np.int8))


@register(4)
class MasslessPionGas(EOS):
    """ieos 04: massless pions, g = 3."""

    ieos = 4
    title = "massless pion gas (g = 3), P = pi^2 T^4/30"

    def __init__(self, degeneracy: float = 3.0, **_: object):
        self.g = degeneracy
        self.a = stefan_boltzmann(degeneracy)

    def at_T(self, T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0) -> State:
        return closed_form(self.a, T)

    def kernel(self) -> Kernel:
        return Kernel(MASSLESS, np.array([self.a]))

    def checks(self) -> list[str]:
        return [*super().checks(), f"P = A T^4 with A = {self.a:.10g} GeV/fm^3/GeV^4 (g = {self.g:g})"]
