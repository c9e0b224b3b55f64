"""Tabulated EOS for the hydro: an exact (slow) EOS sampled on a grid in (ln s, n_B/s) (readtb/thintp of SPheRIO).

The grid is uniform in x = ln s and in r = n_B/s (the ratio an ideal fluid element keeps), and stores ln T, e,
mu_B, mu_S, c_s^2 (from each side of a node, as it jumps at a phase boundary) and the QGP volume fraction
(0 hadronic, 1 QGP, in between mixed). The @njit lookup
(``lookup.py``) interpolates e by cubic Hermite in x with the exact slope de/dx = s (T + mu_B r) (so e is C^1 and
accurate to O(dx^4), and de/ds = T holds to O(dx^3)) and, on 2-d tables, by cubic Hermite in r with the exact
slope de/dr = s mu_B at fixed s (linear in x between the nodes), T by cubic Hermite with its slopes from each
side of the nodes (T c_s^2 at n_B = 0, one-sided differences of the exact EOS elsewhere), the other channels bilinearly,
and takes P from the Euler relation P = T s + mu_B n_B - e (n_S = 0 with strangeness neutrality, mu_S = 0 without),
so e + P = T s + mu_B n_B holds exactly at every lookup. The kinks of a first-order transition are resolved to one
cell, or exactly when ``align`` puts them on grid lines (1-d tables). (e, n_B) -> s inverts the same interpolant by
bisection, so the two lookups round-trip to round-off.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import ClassVar

import numpy as np

from .base import EOS, HADRONIC, MIXED, QGP, TABLE, ArrayLike, Kernel, State
from .lookup import (
    CS2_LEFT,
    CS2_RIGHT,
    DE_DR,
    DE_DX,
    DT_LEFT,
    DT_RIGHT,
    MU_B,
    MU_S,
    N_CHANNELS,
    QGP_FRACTION,
    TEMP,
    E,
)

ExactAtS = Callable[[np.ndarray, np.ndarray], State]


def phase_fraction(state: State) -> np.ndarray:
    """QGP volume fraction from the phase alone (mixed -> 1/2), for EOS that do not know a better one."""
    return np.select([state.phase == HADRONIC, state.phase == QGP, state.phase == MIXED], [0.0, 1.0, 0.5], 0.0)


def tabulate(at_s: ExactAtS, s_min: float, s_max: float, nx: int, r_max: float = 0.0, nr: int = 1,
             qgp_fraction: Callable[[State], np.ndarray] = phase_fraction,
             align: tuple[float, float] | None = None, first_order: bool = True) -> Kernel:
    """A TABLE kernel from an exact entropy representation ``at_s(s, n_B) -> State`` (arrays of shape (nr, nx)).

    s_min, s_max [fm^-3]: the range in s, nx points uniform in ln s; r_max, nr: the range of n_B/s (nr = 1: n_B
    ignored). align = (s_a, s_b): choose the grid so that both entropies are grid points (the phase boundaries of
    a first-order transition at n_B = 0); the grid then covers at least [s_min, s_max]. first_order=False (a
    crossover): no mixed phase; the QGP fraction channel is a label, QGP where it interpolates to >= 1/2.
    """
    x_lo, x_hi = np.log(s_min), np.log(s_max)
    if align is not None:
        xa, xb = np.log(align[0]), np.log(align[1])
        cells = max(1, round((xb - xa) / ((x_hi - x_lo) / (nx - 1))))
        dx = (xb - xa) / cells
        x_lo = xa - np.ceil((xa - x_lo) / dx) * dx
        nx = int(np.ceil((x_hi - x_lo) / dx - 1e-9)) + 1
        x = x_lo + dx * np.arange(nx)
        x[round((xa - x_lo) / dx)], x[round((xb - x_lo) / dx)] = xa, xb  # exactly on the boundaries
    else:
        x = np.linspace(x_lo, x_hi, nx)
        dx = x[1] - x[0]
    r = np.linspace(0.0, r_max, nr) if nr > 1 else np.zeros(1)
    dr = r[1] - r[0] if nr > 1 else 1.0
    s = np.broadcast_to(np.exp(x), (nr, nx)).copy()
    nb = r[:, None] * s
    st = at_s(s, nb)
    eps = 1e-9  # c_s^2 may jump at a node (an aligned phase boundary): take it from each side
    below, above = at_s(s * (1 - eps), nb * (1 - eps)), at_s(s * (1 + eps), nb * (1 + eps))
    if not (np.all(st.T > 0) and np.all(np.isfinite(st.e))):
        raise ValueError("tabulate: T must be positive and e finite on the whole grid")
    tab = np.empty((N_CHANNELS, nr, nx))
    tab[TEMP], tab[E], tab[MU_B], tab[MU_S] = st.T, st.e, st.muB, st.muS
    tab[DE_DX] = s * (st.T + st.muB * r[:, None])  # de = T ds + mu_B dn_B at fixed r = n_B/s
    tab[DE_DR] = s * st.muB  # de = T ds + mu_B dn_B at fixed s, dn_B = s dr (used by 2-d tables only)
    tab[CS2_LEFT], tab[CS2_RIGHT] = below.cs2, above.cs2
    # The slope dT/d ln s = T d ln T/d ln s at fixed r from each side. At n_B = 0, d ln T/d ln s is c_s^2 exactly
    # (dP = s dT, de = T ds, so dP/de = (s/T) dT/ds); at r > 0 by one-sided differences of step eps: round-off
    # 1e-16/eps = 1e-7 in the slope, i.e. ~1e-7 dx in T (the truncation error ~eps is negligible).
    tab[DT_LEFT] = st.T * (np.log(st.T) - np.log(below.T)) / -np.log1p(-eps)
    tab[DT_RIGHT] = st.T * (np.log(above.T) - np.log(st.T)) / np.log1p(eps)
    tab[DT_LEFT, 0], tab[DT_RIGHT, 0] = st.T[0] * below.cs2[0], st.T[0] * above.cs2[0]
    tab[QGP_FRACTION] = qgp_fraction(st)
    par = np.array([x[0], dx, 0.0, dr, 1.0 if first_order else 0.0])
    return Kernel(TABLE, par, tab)


def accuracy(k: Kernel, at_s: ExactAtS) -> tuple[float, float]:
    """Measure a TABLE kernel against the exact EOS where its interpolation errs most.

    Returns (rtol, cs2_atol): twice the largest relative error of e, P and T half-way between grid points (where
    the error of an interpolated value peaks), and twice the largest difference between the lookup's c_s^2 and
    the central-difference dP/de of the lookups (at fixed n_B/s) at 1/2 -+ 1/(2 sqrt 3) of a cell (where the error
    of a cubic Hermite derivative peaks), both over cells whose two ends are in the same phase (a kink inside a
    cell is resolved to that cell only).
    """
    from .lookup import state_from

    nr, nx = k.table.shape[1:]
    x0, dx, dr = k.par[0], k.par[1], k.par[3]
    rm = dr * (np.arange(nr - 1) + 0.5) if nr > 1 else np.zeros(1)
    lam = k.table[QGP_FRACTION]
    same = np.diff(lam, axis=1) == 0
    same = same[:1] if nr == 1 else same[:-1] & same[1:]
    rtol, cs2_atol = 0.0, 0.0
    for frac in (0.5, 0.5 - 0.5 / np.sqrt(3), 0.5 + 0.5 / np.sqrt(3)):
        s = np.broadcast_to(np.exp(x0 + dx * (np.arange(nx - 1) + frac)), (rm.size, nx - 1)).copy()
        nb = rm[:, None] * s
        exact, table = at_s(s, nb), state_from(k, s, nb, by_entropy=True)
        ok = same & (exact.phase == table.phase)
        if frac == 0.5:
            rtol = max(float(np.max(np.abs(getattr(table, f) / getattr(exact, f) - 1)[ok])) for f in ("e", "P", "T"))
        else:
            h = 1e-6
            hi = state_from(k, s * (1 + h), nb * (1 + h), by_entropy=True)
            lo = state_from(k, s * (1 - h), nb * (1 - h), by_entropy=True)
            dpde = (hi.P - lo.P) / (hi.e - lo.e)
            cs2_atol = max(cs2_atol, float(np.max(np.abs(dpde - table.cs2)[ok])))
    return max(2 * rtol, 1e-14), 2 * cs2_atol


class TabulatedEOS(EOS):
    """An exact EOS whose entropy representation the hydro reads from a table (the exact one stays for at_T)."""

    lookup_rtol: ClassVar[float] = 1e-12

    def __init__(self, exact: EOS, kernel: Kernel, rtol: float):
        self.exact = exact
        self.ieos = exact.ieos  # type: ignore[misc]
        self.title = f"{exact.title} (tabulated)"  # type: ignore[misc]
        self.has_baryon = exact.has_baryon  # type: ignore[misc]
        self.lookup_rtol = rtol  # type: ignore[misc]
        self.pressure_rtol = exact.pressure_rtol  # type: ignore[misc]
        self._kernel = kernel

    def at_T(self, T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0) -> State:
        return self.exact.at_T(T, muB, muS)

    def kernel(self) -> Kernel:
        return self._kernel

    def checks(self) -> list[str]:
        tab = self._kernel.table
        x0, dx = self._kernel.par[:2]
        return [*self.exact.checks(),
                f"table: {tab.shape[2]} x {tab.shape[1]} points, s in [{np.exp(x0):.4g}, "
                f"{np.exp(x0 + dx * (tab.shape[2] - 1)):.4g}] fm^-3; lookup tolerance {self.lookup_rtol:.1e}"]
