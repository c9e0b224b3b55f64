"""@njit lookups of the EOS for the hydro: (s, n_B) -> state and (e, n_B) -> state (eosph() of SPheRIO).

A :class:`Kernel` is plain data (a kind number and a parameter array), so one compiled, cached function serves
every EOS: ``eos_s(kernel, s, nb)`` returns ``(e, P, T, muB, muS, cs2, phase)`` and ``eos_e(kernel, e, nb)``
returns ``(s, P, T, muB, muS, cs2, phase)``. Closed forms are used where they exist (massless gas, MIT bag with a
massless pion gas); tabulated EOS add their own kind. Inputs outside the domain (negative or NaN) give zeros and
the phase OUT_OF_RANGE (-1), never NaN.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .base import BAG, HADRONIC, MASSLESS, MIXED, OUT_OF_RANGE, QGP, Kernel, State, as_array


@njit(cache=True)
def eos_s(k: Kernel, s: float, nb: float) -> tuple[float, float, float, float, float, float, int]:
    """(s [fm^-3], n_B [fm^-3]) -> (e [GeV/fm^3], P [GeV/fm^3], T [GeV], mu_B, mu_S [GeV], c_s^2, phase)."""
    if not s >= 0.0:  # also catches NaN
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, OUT_OF_RANGE
    par = k.par
    if k.kind == MASSLESS:
        a = par[0]
        t = (s / (4.0 * a)) ** (1.0 / 3.0)
        p = a * t**4
        return 3.0 * p, p, t, 0.0, 0.0, 1.0 / 3.0, HADRONIC
    # BAG: hadron gas below s_H = 4 A_H T_c^3, QGP above s_Q = 4 A_Q T_c^3, mixed phase at T_c between.
    ah, aq, bag, tc = par[0], par[1], par[2], par[3]
    if s <= 4.0 * ah * tc**3:
        t = (s / (4.0 * ah)) ** (1.0 / 3.0)
        p = ah * t**4
        return 3.0 * p, p, t, 0.0, 0.0, 1.0 / 3.0, HADRONIC
    if s < 4.0 * aq * tc**3:
        pc = ah * tc**4
        return tc * s - pc, pc, tc, 0.0, 0.0, 0.0, MIXED
    t = (s / (4.0 * aq)) ** (1.0 / 3.0)
    return 3.0 * aq * t**4 + bag, aq * t**4 - bag, t, 0.0, 0.0, 1.0 / 3.0, QGP


@njit(cache=True)
def eos_e(k: Kernel, e: float, nb: float) -> tuple[float, float, float, float, float, float, int]:
    """(e [GeV/fm^3], n_B [fm^-3]) -> (s [fm^-3], P [GeV/fm^3], T [GeV], mu_B, mu_S [GeV], c_s^2, phase)."""
    if not e >= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, OUT_OF_RANGE
    par = k.par
    if k.kind == MASSLESS:
        a = par[0]
        t = (e / (3.0 * a)) ** 0.25
        return 4.0 * a * t**3, a * t**4, t, 0.0, 0.0, 1.0 / 3.0, HADRONIC
    ah, aq, bag, tc = par[0], par[1], par[2], par[3]
    if e <= 3.0 * ah * tc**4:
        t = (e / (3.0 * ah)) ** 0.25
        return 4.0 * ah * t**3, ah * t**4, t, 0.0, 0.0, 1.0 / 3.0, HADRONIC
    if e < 3.0 * aq * tc**4 + bag:
        pc = ah * tc**4
        return (e + pc) / tc, pc, tc, 0.0, 0.0, 0.0, MIXED
    t = ((e - bag) / (3.0 * aq)) ** 0.25
    return 4.0 * aq * t**3, aq * t**4 - bag, t, 0.0, 0.0, 1.0 / 3.0, QGP


@njit(cache=True)
def fill_from_s(k: Kernel, s: np.ndarray, nb: np.ndarray, out: np.ndarray, phase: np.ndarray) -> None:
    """Vectorised eos_s over 1-d arrays; ``out`` is (n, 6): e, P, T, mu_B, mu_S, c_s^2."""
    for i in range(s.shape[0]):
        e, p, t, mub, mus, cs2, ph = eos_s(k, s[i], nb[i])
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4], out[i, 5] = e, p, t, mub, mus, cs2
        phase[i] = ph


@njit(cache=True)
def fill_from_e(k: Kernel, e: np.ndarray, nb: np.ndarray, out: np.ndarray, phase: np.ndarray) -> None:
    """Vectorised eos_e over 1-d arrays; ``out`` is (n, 6): s, P, T, mu_B, mu_S, c_s^2."""
    for i in range(e.shape[0]):
        s, p, t, mub, mus, cs2, ph = eos_e(k, e[i], nb[i])
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4], out[i, 5] = s, p, t, mub, mus, cs2
        phase[i] = ph


def state_from(k: Kernel, x: object, nb: object, by_entropy: bool) -> State:
    """A :class:`State` from arrays of s (``by_entropy``) or e, and n_B, through the @njit lookups."""
    xa, nba = np.broadcast_arrays(as_array(x), as_array(nb))
    shape = xa.shape
    flat, nbf = np.ascontiguousarray(xa.ravel()), np.ascontiguousarray(nba.ravel())
    out = np.empty((flat.size, 6))
    phase = np.empty(flat.size, dtype=np.int8)
    (fill_from_s if by_entropy else fill_from_e)(k, flat, nbf, out, phase)
    e_or_s, p, t, mub, mus, cs2 = (out[:, j].reshape(shape) for j in range(6))
    bad = phase.reshape(shape) == OUT_OF_RANGE
    given = np.where(bad, 0.0, xa)
    s, e = (given, e_or_s) if by_entropy else (e_or_s, given)
    zeros = np.zeros(shape)
    return State(T=t, muB=mub, muS=mus, e=e, P=p, s=s, nB=np.where(bad, 0.0, nba), nS=zeros, cs2=cs2,
                 phase=phase.reshape(shape))


__all__ = ["BAG", "MASSLESS", "MIXED", "QGP", "Kernel", "eos_e", "eos_s", "state_from"]
