"""Tabulated EOS for the hydro: an exact (slow) EOS sampled on a grid in (ln s, z) (readtb/thintp of SPheRIO).

The grid is uniform in x = ln s and in a baryon coordinate z: r = n_B/s itself (the ratio an ideal fluid element
keeps), or the mapped z = asinh(r/rho(s))/asinh(r_max/rho(s)) when the EOS gives the scale rho(s) at which
mu_B ~ T (``rho=``; see lookup.py). It stores T, e, mu_B, mu_S, c_s^2 (from each side of a node, as it jumps at a
phase boundary), the QGP volume fraction (0 hadronic, 1 QGP, in between mixed) and the slopes the @njit lookup
(``lookup.py``) needs: e is cubic Hermite in x along a row with the exact slope de/dx = s (T + mu_B r) +
s mu_B dr/dx|_z (so e is C^1 and accurate to O(dx^4), and de/ds = T holds to O(dx^3)), T cubic Hermite in x with
its slopes from each side of the nodes (T c_s^2 at n_B = 0, one-sided differences of the exact EOS elsewhere);
on 2-d tables e, T and mu_B are then cubic Hermite in z (e with the exact slope de/dz = s mu_B dr/dz, T and
mu_B with central differences), the other channels bilinear, and P comes from the Euler relation
P = T s + mu_B n_B - e (n_S = 0 with strangeness neutrality, mu_S = 0 without), so e + P = T s + mu_B n_B holds
exactly at every lookup. The kinks of a first-order transition are resolved to one cell, or exactly when ``align``
puts them on grid lines (1-d tables). (e, n_B) -> s inverts the same interpolant by bisection, so the two lookups
round-trip to round-off.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import ClassVar

import numpy as np

from .base import EOS, HADRONIC, MIXED, QGP, TABLE, ArrayLike, Kernel, State
from .lookup import (
    CS2_LEFT,
    CS2_RIGHT,
    DE_DX,
    DE_DX_LEFT,
    DE_DZ,
    DMU_DZ,
    DT_DZ,
    DT_LEFT,
    DT_RIGHT,
    LN_RHO,
    MU_B,
    MU_S,
    N_CHANNELS,
    QGP_FRACTION,
    TEMP,
    Y_MAP,
    E,
)

ExactAtS = Callable[[np.ndarray, np.ndarray], State]


def phase_fraction(state: State) -> np.ndarray:
    """QGP volume fraction from the phase alone (mixed -> 1/2), for EOS that do not know a better one."""
    return np.select([state.phase == HADRONIC, state.phase == QGP, state.phase == MIXED], [0.0, 1.0, 0.5], 0.0)


def tabulate(at_s: ExactAtS, s_min: float, s_max: float, nx: int, r_max: float = 0.0, nr: int = 1,
             qgp_fraction: Callable[[State], np.ndarray] = phase_fraction,
             align: tuple[float, float] | None = None, first_order: bool = True,
             rho: Callable[[np.ndarray], np.ndarray] | None = None,
             r_top: Callable[[np.ndarray], np.ndarray] | None = None) -> Kernel:
    """A TABLE kernel from an exact entropy representation ``at_s(s, n_B) -> State`` (arrays of shape (nr, nx)).

    s_min, s_max [fm^-3]: the range in s, nx points uniform in ln s; r_max, nr: the range of n_B/s (nr = 1: n_B
    ignored). align = (s_a, s_b): choose the grid so that both entropies are grid points (the phase boundaries of
    a first-order transition at n_B = 0); the grid then covers at least [s_min, s_max]. first_order=False (a
    crossover): no mixed phase; the QGP fraction channel is a label, QGP where it interpolates to >= 1/2.
    rho(s) -> the n_B/s scale at which mu_B ~ T on the nodes' entropies (see lookup.py): the rows are then uniform
    in the mapped coordinate z = asinh(r/rho)/Y, Y = asinh(R/rho) (Y and ln rho linear in x between the nodes),
    instead of in r, with R = r_max or, when ``r_top(s)`` is given (mapped tables only), R(s) = min(r_max, r_top(s)):
    the edge of an EOS's domain in n_B/s.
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
    mapped = rho is not None and nr > 1
    s1 = np.exp(x)
    z = np.linspace(0.0, 1.0 if mapped else r_max, nr) if nr > 1 else np.zeros(1)
    dz = z[1] - z[0] if nr > 1 else 1.0
    s = np.broadcast_to(s1, (nr, nx)).copy()
    ln_rho = np.log(rho(s1)) if mapped else np.zeros(nx)  # type: ignore[misc]
    top = np.minimum(r_max, r_top(s1)) if (mapped and r_top is not None) else np.full(nx, float(r_max))
    if mapped and not (np.all(np.isfinite(ln_rho)) and np.all(top > 0)):
        raise ValueError("tabulate: rho(s) and r_top(s) must be positive and finite")
    big_y = np.arcsinh(top / np.exp(ln_rho)) if mapped else np.zeros(nx)  # Y: the top row at R = rho sinh(Y)

    def rows(lr: np.ndarray, ly: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """r on the rows at ln rho = lr and Y = ly (per column), and dr/d ln rho, dr/dY at fixed z."""
        if not mapped:
            return np.broadcast_to(z[:, None], (nr, nx)).copy(), np.zeros((nr, nx)), np.zeros((nr, nx))
        rh = np.exp(lr)
        zy = z[:, None] * ly
        rr = rh * np.sinh(zy)
        return rr, rr, rh * np.cosh(zy) * z[:, None]

    r, dr_dlr, dr_dy = rows(ln_rho, big_y)
    if mapped:
        r[-1] = top  # the top row exactly at R
    # the slopes of ln rho and Y in x in the cell above (right) and below (left) of each node (end cells repeated)
    g = np.diff(ln_rho) / dx if nx > 1 else np.zeros(1)
    g_right, g_left = np.append(g, g[-1]), np.insert(g, 0, g[0])
    gy = np.diff(big_y) / dx if nx > 1 else np.zeros(1)
    gy_right, gy_left = np.append(gy, gy[-1]), np.insert(gy, 0, gy[0])
    nb = r * s
    st = at_s(s, nb)
    if not (np.all(st.T > 0) and np.all(np.isfinite(st.e))):
        raise ValueError("tabulate: T must be positive and e finite on the whole grid")
    # One-sided neighbours of each node along its line of fixed z (c_s^2 and dT/dx may jump at a node, an aligned
    # phase boundary): x -+ eps, with ln rho moved by the slope of the cell on that side.
    eps = 1e-9
    below = at_s(s * np.exp(-eps), rows(ln_rho - eps * g_left, big_y - eps * gy_left)[0] * s * np.exp(-eps))
    above = at_s(s * np.exp(eps), rows(ln_rho + eps * g_right, big_y + eps * gy_right)[0] * s * np.exp(eps))
    tab = np.empty((N_CHANNELS, nr, nx))
    tab[TEMP], tab[E], tab[MU_B], tab[MU_S] = st.T, st.e, st.muB, st.muS
    # de = T ds + mu_B dn_B along a line of fixed z: d n_B = n_B dx + s dr, dr = (dr/d ln rho g + dr/dY gy) dx
    tab[DE_DX] = s * (st.T + st.muB * r) + s * st.muB * (dr_dlr * g_right + dr_dy * gy_right)
    tab[DE_DX_LEFT] = s * (st.T + st.muB * r) + s * st.muB * (dr_dlr * g_left + dr_dy * gy_left)
    # dr/dz at the nodes: rho Y cosh(z Y) (mapped), 1 (z = r)
    dr_dz = np.exp(ln_rho)[None, :] * big_y[None, :] * np.cosh(z[:, None] * big_y[None, :]) if mapped else 1.0
    tab[DE_DZ] = s * st.muB * dr_dz  # de = T ds + mu_B dn_B at fixed s, dn_B = s dr (2-d tables only)
    tab[CS2_LEFT], tab[CS2_RIGHT] = below.cs2, above.cs2
    # The slope dT/dx = T d ln T/dx along the line of fixed z from each side. At n_B = 0, d ln T/d ln s is c_s^2
    # exactly (dP = s dT, de = T ds, so dP/de = (s/T) dT/ds); elsewhere by one-sided differences of step eps:
    # round-off 1e-16/eps = 1e-7 in the slope, i.e. ~1e-7 dx in T (the truncation error ~eps is negligible).
    tab[DT_LEFT] = st.T * (np.log(st.T) - np.log(below.T)) / eps
    tab[DT_RIGHT] = st.T * (np.log(above.T) - np.log(st.T)) / eps
    tab[DT_LEFT, 0], tab[DT_RIGHT, 0] = st.T[0] * below.cs2[0], st.T[0] * above.cs2[0]
    tab[QGP_FRACTION] = qgp_fraction(st)
    tab[LN_RHO], tab[Y_MAP] = ln_rho[None, :], big_y[None, :]
    tab[DT_DZ], tab[DMU_DZ] = 0.0, 0.0
    if nr > 1:  # dT/dr and dmu_B/dr at fixed s: central differences, at r = 0 the second-order forward one
        h = 1e-5 * np.maximum(r, r[1])
        hi, lo = at_s(s, (r + h) * s), at_s(s, np.maximum(r - h, 0.0) * s)
        two = at_s(s, 2 * h * s)
        zero = r == 0
        for c, f in ((DT_DZ, "T"), (DMU_DZ, "muB")):
            f0, f1, fm, f2 = getattr(st, f), getattr(hi, f), getattr(lo, f), getattr(two, f)
            tab[c] = np.where(zero, (4 * f1 - 3 * f0 - f2) / (2 * h), (f1 - fm) / (2 * h)) * dr_dz
    par = np.array([x[0], dx, 0.0, dz, 1.0 if first_order else 0.0, 1.0 if mapped else 0.0, float(top.max())])
    return Kernel(TABLE, par, tab)


def grid_position(k: Kernel, s: np.ndarray, nb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where (s, n_B) falls on the grid of a TABLE kernel, in grid steps (fx along ln s, fz along the rows), as the
    lookup computes it (unclamped)."""
    nr, nx = k.table.shape[1:]
    fx = (np.log(s) - k.par[0]) / k.par[1]
    if nr == 1:
        return fx, np.zeros_like(fx)
    if k.par[5] == 0.0:
        return fx, nb / s / k.par[3]
    c = np.clip(fx, 0.0, nx - 1)
    i = np.minimum(c.astype(int), nx - 2)
    rh, big_y = _column(k, c, i)
    return fx, np.arcsinh(nb / s / rh) / (big_y * k.par[3])


def _column(k: Kernel, c: np.ndarray, i: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """rho and Y of a mapped table at grid position c (cell i), as the lookup interpolates them."""
    lr, ly = k.table[LN_RHO, 0], k.table[Y_MAP, 0]
    w = c - i
    return np.exp(lr[i] + w * (lr[i + 1] - lr[i])), ly[i] + w * (ly[i + 1] - ly[i])


def row_density(k: Kernel, s: np.ndarray, z: np.ndarray) -> np.ndarray:
    """n_B at entropy s and baryon coordinate z (in grid steps times dz, as the lookup's) of a TABLE kernel."""
    nr, nx = k.table.shape[1:]
    if nr == 1:
        return np.zeros(np.broadcast(s, z).shape)
    if k.par[5] == 0.0:
        return z * s
    fx = np.clip((np.log(s) - k.par[0]) / k.par[1], 0.0, nx - 1)
    i = np.minimum(fx.astype(int), nx - 2)
    rh, big_y = _column(k, fx, i)
    return rh * np.sinh(z * big_y) * s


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
    x0, dx, dz = k.par[0], k.par[1], k.par[3]
    zm = dz * (np.arange(nr - 1) + 0.5) if nr > 1 else np.zeros(1)
    lam = k.table[QGP_FRACTION]
    if k.par[4] > 0.0:  # the phase of each node (a mixed-phase cell is measured too)
        lam = np.where(lam <= 1e-9, 0.0, np.where(lam >= 1.0 - 1e-9, 1.0, 0.5))
    same = np.diff(lam, axis=1) == 0
    same = same[:1] if nr == 1 else same[:-1] & same[1:]
    if nr > 1 and k.par[4] > 0.0:
        # a phase boundary crosses a 2-d grid along a curve, which may clip a cell whose four nodes are in one
        # phase: measure the cells one cell away from any node of another phase (the kink is resolved to a cell)
        pad = np.pad(same, 1, constant_values=True)
        same = same & pad[:-2, 1:-1] & pad[2:, 1:-1] & pad[1:-1, :-2] & pad[1:-1, 2:]
    rtol, cs2_atol = 0.0, 0.0
    for frac in (0.5, 0.5 - 0.5 / np.sqrt(3), 0.5 + 0.5 / np.sqrt(3)):
        s = np.broadcast_to(np.exp(x0 + dx * (np.arange(nx - 1) + frac)), (zm.size, nx - 1)).copy()
        nb = row_density(k, s, np.broadcast_to(zm[:, None], s.shape))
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
