"""@njit lookups of the EOS for the hydro: (s, n_B) -> state and (e, n_B) -> state (eosph() of SPheRIO).

A :class:`Kernel` is plain data (a kind number, a parameter array and a table), so one compiled, cached function
serves every EOS: ``eos_s(kernel, s, nb)`` returns ``(e, P, T, muB, muS, cs2, phase)`` and ``eos_e(kernel, e, nb)``
returns ``(s, P, T, muB, muS, cs2, phase)``. Closed forms are used where they exist (massless gas, MIT bag with a
massless pion gas), and interpolation on a grid in (ln s, n_B/s) for every other EOS (``table.py``). Inputs outside
the domain (negative or NaN) give zeros and the phase OUT_OF_RANGE (-1), never NaN.

``eos_s`` and ``eos_e`` are inlined where they are called (``inline="always"``): a call that is not inlined passes
the kernel by value and reference-counts its arrays each time, which tripled the cost of a lookup (30 -> 90 ns).
The interpolation steps ``_lin`` and ``_hermite`` are left to LLVM's inliner: inlining them in numba's IR as well
took 12 s more of the first compilation of findbt (31 -> 19 s) and 6 s of ``fill``, for the same speed (a lookup
35 ns, findbt 0.76-1.03 us a particle on a Pb+Pb event's states, measured both ways). The hydro's loops (findbt)
inline them; the callers outside them (``fill``, ``_table_e``) call ``at_s``, one compiled copy, instead.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .kernel import BAG, HADRONIC, MASSLESS, MIXED, OUT_OF_RANGE, QGP, TABLE, Kernel, State, as_array

# Channels of a TABLE kernel, on a grid uniform in x = ln s (par: x0, dx) and in a baryon coordinate z (par: 0, dz);
# par[4] = 1 for a first-order transition (a mixed phase), 0 for a crossover; par[5] = 0: z = r = n_B/s (dz = dr);
# par[5] = 1: the mapped coordinate z = asinh(r/rho(x))/Y(x) in [0, 1], with ln rho (channel LN_RHO of row 0) and Y
# (channel Y_MAP of row 0) linear in x between the nodes: r = rho sinh(z Y); the top row is r = R(x) = rho sinh(Y),
# the largest n_B/s of the column (par[6] the largest of all). rho is the n_B/s at which mu_B ~ T (a Boltzmann
# baryon gas has mu_B = T asinh(r/rho) exactly), so mu_B is nearly linear in z where it rises within a tiny n_B/s at
# low T; an EOS whose domain in n_B/s narrows with s (a Taylor expansion valid to some mu_B/T) ends its columns at
# that edge, and an input above it is clamped and flagged. DE_DX (from the cell above) and DE_DX_LEFT (from the
# cell below) are the exact slopes de/dx at fixed z at the nodes: s (T + mu_B r) + s mu_B dr/dx|_z (the second term
# only with the mapped coordinate, where the lines of fixed z bend with rho and Y). c_s^2 and the slope dT/dx jump
# at a phase boundary: *_LEFT is the value at a node seen from the cell below, *_RIGHT from the cell above. DE_DZ is
# de/dz = s mu_B dr/dz at fixed s (de = T ds + mu_B dn_B, dn_B = s dr), DT_DZ and DMU_DZ dT/dz and dmu_B/dz (central
# differences of the exact EOS), the node slopes of the cubic Hermite steps in z (2-d tables only).
(TEMP, E, DE_DX, MU_B, MU_S, CS2_LEFT, CS2_RIGHT, QGP_FRACTION, DT_LEFT, DT_RIGHT, DE_DZ, DE_DX_LEFT, LN_RHO,
 DT_DZ, DMU_DZ, Y_MAP) = range(16)
N_CHANNELS = 16


@njit(cache=True)
def _lin(tab: np.ndarray, c: int, j: int, i: int, tx: float) -> float:
    return tab[c, j, i] + tx * (tab[c, j, i + 1] - tab[c, j, i])


@njit(cache=True)
def _hermite(tab: np.ndarray, c: int, d0: int, d1: int, j: int, i: int, tx: float, dx: float) -> float:
    """Channel c at (x_i + tx dx, r_j) by cubic Hermite interpolation in x with the node slopes d0 (at node i,
    from the right) and d1 (at node i + 1, from the left): accurate to O(dx^4), C^1 where the slopes are."""
    t2 = tx * tx
    t3 = t2 * tx
    # y0 + h01 (y1 - y0) + ...: the same cubic, exact (no round-off) where y0 = y1 with zero slopes (T in a
    # mixed phase, which must never fall)
    return (tab[c, j, i] + (3 * t2 - 2 * t3) * (tab[c, j, i + 1] - tab[c, j, i])
            + (t3 - 2 * t2 + tx) * dx * tab[d0, j, i] + (t3 - t2) * dx * tab[d1, j, i + 1])


@njit(cache=True, inline="always")
def _table_s(k: Kernel, s: float, nb: float) -> tuple[float, float, float, float, float, float, int]:
    """The state at (s > 0, n_B), clamped into the grid (and then flagged OUT_OF_RANGE): e by cubic Hermite
    interpolation in x = ln s and then in z, T by cubic Hermite in x (linear in z), the other channels bilinear,
    P from the Euler relation."""
    tab, par = k.table, k.par
    x, r = np.log(s), nb / s
    nr, nx = tab.shape[1], tab.shape[2]
    x0, dx, dz = par[0], par[1], par[3]
    clamped = False
    fx = (x - x0) / dx
    if fx < 0.0:  # a grid end itself is inside: 1e-9 of a cell absorbs the round-off of ln s
        fx, clamped = 0.0, fx < -1e-9
    elif fx > nx - 1:
        fx, clamped = nx - 1.0, fx > nx - 1 + 1e-9
    i = min(int(fx), nx - 2)
    tx = fx - i
    # the row below (j) and the weight of the row above (ty); a 1-d table has one row
    j, ty = 0, 0.0
    mapped = nr > 1 and par[5] > 0.0
    rho, yy = 1.0, 0.0
    # n_B = 0 is the first row exactly (j = 0, ty = 0): skip the baryon coordinate and the second row
    two_d = nr > 1 and r != 0.0
    if two_d:
        if mapped:  # z = asinh(r/rho)/Y, rho and Y at x
            rho = np.exp(_lin(tab, LN_RHO, 0, i, tx))
            yy = _lin(tab, Y_MAP, 0, i, tx)
            fy = np.arcsinh(r / rho) / (yy * dz)
        else:
            fy = r / dz
        if fy < 0.0:
            fy, clamped = 0.0, fy < -1e-9
        elif fy > nr - 1:
            fy, clamped = nr - 1.0, fy > nr - 1 + 1e-9
        j = min(int(fy), nr - 2)
        ty = fy - j
    e = _hermite(tab, E, DE_DX, DE_DX_LEFT, j, i, tx, dx)
    t = _hermite(tab, TEMP, DT_RIGHT, DT_LEFT, j, i, tx, dx)
    mub = _lin(tab, MU_B, j, i, tx)
    mus = _lin(tab, MU_S, j, i, tx)
    lam = _lin(tab, QGP_FRACTION, j, i, tx)
    # c_s^2 from the one-sided values of the cell: CS2_RIGHT at its lower node, CS2_LEFT at its upper node
    cs2 = tab[CS2_RIGHT, j, i] + tx * (tab[CS2_LEFT, j, i + 1] - tab[CS2_RIGHT, j, i])
    if two_d:  # and towards the row above: e, T and mu_B by cubic Hermite in z, the others linearly
        jj = j + 1
        # f in z at fixed x: the cubic Hermite between rows j and j + 1 whose end values are the x-interpolated
        # values f_j(x), f_jj(x) of the two rows and whose end slopes df/dz are the node slopes (DE_DZ = s mu_B dr/dz
        # exactly for e; DT_DZ, DMU_DZ) interpolated linearly in x: f = f_j + h01 (f_jj - f_j) + dz (h10 m_j +
        # h11 m_jj), h01 = 3t^2 - 2t^3, h10 = t^3 - 2t^2 + t, h11 = t^3 - t^2 (t = ty). Error: O(dz^4), plus the
        # slopes' O(dx^2) error in x times dz.
        t2 = ty * ty
        t3 = t2 * ty
        h01, h10, h11 = 3 * t2 - 2 * t3, (t3 - 2 * t2 + ty) * dz, (t3 - t2) * dz
        e1 = _hermite(tab, E, DE_DX, DE_DX_LEFT, jj, i, tx, dx)
        e += h01 * (e1 - e) + h10 * _lin(tab, DE_DZ, j, i, tx) + h11 * _lin(tab, DE_DZ, jj, i, tx)
        t1 = _hermite(tab, TEMP, DT_RIGHT, DT_LEFT, jj, i, tx, dx)
        t += h01 * (t1 - t) + h10 * _lin(tab, DT_DZ, j, i, tx) + h11 * _lin(tab, DT_DZ, jj, i, tx)
        mu1 = _lin(tab, MU_B, jj, i, tx)
        mub += h01 * (mu1 - mub) + h10 * _lin(tab, DMU_DZ, j, i, tx) + h11 * _lin(tab, DMU_DZ, jj, i, tx)
        mus += ty * (_lin(tab, MU_S, jj, i, tx) - mus)
        lam += ty * (_lin(tab, QGP_FRACTION, jj, i, tx) - lam)
        cs2 += ty * (tab[CS2_RIGHT, jj, i] + tx * (tab[CS2_LEFT, jj, i + 1] - tab[CS2_RIGHT, jj, i]) - cs2)
    if clamped:  # the state of the grid point the input was moved to
        s = np.exp(x0 + fx * dx)
        if nr == 1:
            nb = 0.0
        elif mapped:
            nb = rho * np.sinh((j + ty) * dz * yy) * s
        else:
            nb = (j + ty) * dz * s
    elif nr == 1:
        nb = 0.0
    p = t * s + mub * nb - e  # Euler: e + P = T s + mu_B n_B (+ mu_S n_S, with n_S = 0 or mu_S = 0)
    if par[4] > 0.0:  # a first-order transition: strictly between the phases is the mixed phase
        phase = HADRONIC if lam <= 1e-9 else (QGP if lam >= 1.0 - 1e-9 else MIXED)
    else:  # a crossover: the QGP fraction is a label (0 below the pseudo-critical point, 1 above)
        phase = QGP if lam >= 0.5 else HADRONIC
    if clamped:
        phase = OUT_OF_RANGE
    return e, p, t, mub, mus, cs2, phase


@njit(cache=True, inline="always")
def eos_s(k: Kernel, s: float, nb: float) -> tuple[float, float, float, float, float, float, int]:
    """(s [fm^-3], n_B [fm^-3]) -> (e [GeV/fm^3], P [GeV/fm^3], T [GeV], mu_B, mu_S [GeV], c_s^2, phase).

    Out of a table's range the state at the nearest grid point is returned with the phase OUT_OF_RANGE (the
    manual's "phase indeterminable": setin() throws such particles away).
    """
    if not s >= 0.0:  # also catches NaN
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, OUT_OF_RANGE
    par = k.par
    if k.kind == TABLE:
        if s == 0.0:
            return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, OUT_OF_RANGE
        return _table_s(k, s, nb)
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
def at_s(k: Kernel, s: float, nb: float) -> tuple[float, float, float, float, float, float, int]:
    """``eos_s`` compiled once on its own, for the callers outside the hydro's loops (``fill``, ``_table_e``): each
    place that inlines ``eos_s`` is a copy of the table lookup to compile (1.5-3 s on a cold cache), and a call
    costs them 30-60 ns a lookup more, which they can spare."""
    return eos_s(k, s, nb)


@njit(cache=True)
def _table_e(k: Kernel, e: float, nb: float) -> tuple[float, float, float, float, float, float, int]:
    """Invert the interpolated e(s, n_B) of a TABLE kernel by bisection in ln s, so that at_s(at_e(e).s) = e to
    round-off; an e outside the table's range gives the state at its edge, flagged OUT_OF_RANGE. Its lookups call
    ``at_s`` (= ``_table_s`` for s > 0 on a TABLE kernel), compiled once with ``fill``: three inlined lookups took
    3.0 s of a cold start."""
    par = k.par
    nx = k.table.shape[2]
    lo, hi = par[0], par[0] + (nx - 1) * par[1]
    for edge in (lo, hi):
        r = at_s(k, np.exp(edge), nb)
        if (edge == lo and e < r[0] * (1.0 - 1e-13)) or (edge == hi and e > r[0] * (1.0 + 1e-13)):
            return np.exp(edge), r[1], r[2], r[3], r[4], r[5], OUT_OF_RANGE
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if at_s(k, np.exp(mid), nb)[0] < e:
            lo = mid
        else:
            hi = mid
    x = 0.5 * (lo + hi)
    r = at_s(k, np.exp(x), nb)
    return np.exp(x), r[1], r[2], r[3], r[4], r[5], r[6]


@njit(cache=True, inline="always")
def eos_e(k: Kernel, e: float, nb: float) -> tuple[float, float, float, float, float, float, int]:
    """(e [GeV/fm^3], n_B [fm^-3]) -> (s [fm^-3], P [GeV/fm^3], T [GeV], mu_B, mu_S [GeV], c_s^2, phase)."""
    if not e >= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, OUT_OF_RANGE
    par = k.par
    if k.kind == TABLE:
        return _table_e(k, e, nb)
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
def fill(k: Kernel, x: np.ndarray, nb: np.ndarray, by_entropy: bool, out: np.ndarray, phase: np.ndarray) -> None:
    """eos_s (``by_entropy``, x = s) or eos_e (x = e) over 1-d arrays; ``out`` (n, 6) receives the first six values
    they return (e or s, P, T, mu_B, mu_S, c_s^2) and ``phase`` the phase."""
    for i in range(x.shape[0]):
        a, p, t, mub, mus, cs2, ph = at_s(k, x[i], nb[i]) if by_entropy else eos_e(k, x[i], nb[i])
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4], out[i, 5] = a, p, t, mub, mus, cs2
        phase[i] = ph


def state_from(k: Kernel, x: object, nb: object, by_entropy: bool) -> State:
    """A :class:`State` from arrays of s (``by_entropy``) or e, and n_B, through the @njit lookups."""
    xa, nba = np.broadcast_arrays(as_array(x), as_array(nb))
    shape = xa.shape
    flat, nbf = xa.astype(np.float64, copy=True).ravel(), nba.astype(np.float64, copy=True).ravel()
    out = np.empty((flat.size, 6))
    phase = np.empty(flat.size, dtype=np.int8)
    fill(k, flat, nbf, by_entropy, out, phase)
    e_or_s, p, t, mub, mus, cs2 = (out[:, j].reshape(shape) for j in range(6))
    bad = phase.reshape(shape) == OUT_OF_RANGE
    given = np.where(bad, 0.0, xa)
    s, e = (given, e_or_s) if by_entropy else (e_or_s, given)
    zeros = np.zeros(shape)
    return State(T=t, muB=mub, muS=mus, e=e, P=p, s=s, nB=np.where(bad, 0.0, nba), nS=zeros, cs2=cs2,
                 phase=phase.reshape(shape))


__all__ = ["BAG", "MASSLESS", "MIXED", "QGP", "Kernel", "eos_e", "eos_s", "state_from"]
