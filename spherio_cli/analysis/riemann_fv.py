"""A reference for the 1D Riemann problem with any EOS: a conservative finite-volume solver (HLLE fluxes, minmod
reconstruction of ln e and v, Heun's RK2 in time) of d_t T^00 + d_x T^0x = 0, d_t T^0x + d_x T^xx = 0 in Cartesian
1D with baryon density zero.

Unlike entropy SPH, a conservative scheme makes the entropy the jump conditions ask for at a discontinuity, so it
is the independent computation against which spherio's particles are checked where an EOS with a first-order
transition forms rarefaction shocks (mixed phase to hadron gas, c_s^2 jumping from 0 to about 1/3;
docs/validation/flow.md). It is checked itself against :func:`analytic.riemann` for P = e/3
(tests/physics/test_first_order_riemann.py). The cell loop is a numba kernel; the time loop is Python.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit


@dataclass(frozen=True)
class Table:
    """P(e), s(e) and c_s^2(e) of an EOS at n_B = 0 on a logarithmic grid in e [GeV/fm^3], interpolated linearly."""

    e: np.ndarray
    P: np.ndarray
    s: np.ndarray
    cs2: np.ndarray

    @classmethod
    def of(cls, eos: object, e_min: float, e_max: float, n: int = 20000) -> Table:
        e = np.geomspace(e_min, e_max, n)
        st = eos.at_e(e)  # type: ignore[attr-defined]
        return cls(e, np.asarray(st.P, float), np.asarray(st.s, float), np.clip(np.asarray(st.cs2, float), 0, 1 / 3))

    def pressure(self, e: np.ndarray) -> np.ndarray:
        return np.interp(e, self.e, self.P)

    def entropy(self, e: np.ndarray) -> np.ndarray:
        return np.interp(e, self.e, self.s)


@dataclass(frozen=True)
class Solution:
    """Cell centres x [fm], e [GeV/fm^3], v, and the total entropy per area sum s gamma dx at the start and end."""

    x: np.ndarray
    e: np.ndarray
    v: np.ndarray
    entropy0: float
    entropy: float


@njit(cache=True)
def _interp(e: float, ln0: float, dln: float, f: np.ndarray) -> float:
    """f at e from its values on the logarithmic grid e_k = exp(ln0 + k dln) (clamped at the ends)."""
    u = (np.log(e) - ln0) / dln
    k = min(max(int(u), 0), f.size - 2)
    w = min(max(u - k, 0.0), 1.0)
    return f[k] + w * (f[k + 1] - f[k])


@njit(cache=True)
def _primitive(E: float, M: float, ln0: float, dln: float, P: np.ndarray, e_min: float) -> tuple[float, float]:
    """e and v from T^00 and T^0x: the fixed point e = E - M^2/(E + P(e)) (a contraction: v^2 c_s^2 < 1)."""
    e = max(E - M * M / (E + _interp(E, ln0, dln, P)), e_min)
    for _ in range(200):
        new = max(E - M * M / (E + _interp(e, ln0, dln, P)), e_min)
        if abs(new - e) <= 1e-14 * e:
            e = new
            break
        e = new
    return e, M / (E + _interp(e, ln0, dln, P))


@njit(cache=True)
def _minmod(a: float, b: float) -> float:
    if a * b <= 0.0:
        return 0.0
    return min(abs(a), abs(b)) * (1.0 if a > 0.0 else -1.0)


@njit(cache=True)
def _rhs(E: np.ndarray, M: np.ndarray, ln0: float, dln: float, P: np.ndarray, cs2: np.ndarray, e_min: float,
         dx: float, dE: np.ndarray, dM: np.ndarray) -> None:
    n = E.size
    le, v = np.empty(n), np.empty(n)
    for i in range(n):
        ei, v[i] = _primitive(E[i], M[i], ln0, dln, P, e_min)
        le[i] = np.log(ei)
    fe, fm = np.empty(n + 1), np.empty(n + 1)
    for j in range(n + 1):  # face j between cells j - 1 and j (outflow: the end cells' values beyond the ends)
        a, b = max(j - 1, 0), min(j, n - 1)
        if 0 < j < n:
            la = le[a] + 0.5 * _minmod(le[a] - le[max(a - 1, 0)], le[b] - le[a])
            va = v[a] + 0.5 * _minmod(v[a] - v[max(a - 1, 0)], v[b] - v[a])
            lb = le[b] - 0.5 * _minmod(le[b] - le[a], le[min(b + 1, n - 1)] - le[b])
            vb = v[b] - 0.5 * _minmod(v[b] - v[a], v[min(b + 1, n - 1)] - v[b])
        else:
            la, va, lb, vb = le[a], v[a], le[b], v[b]
        ea, eb = np.exp(la), np.exp(lb)
        pa, pb = _interp(ea, ln0, dln, P), _interp(eb, ln0, dln, P)
        wa, wb = (ea + pa) / (1.0 - va * va), (eb + pb) / (1.0 - vb * vb)
        Ea, Ma, Eb, Mb = wa - pa, wa * va, wb - pb, wb * vb
        ca = np.sqrt(min(max(_interp(ea, ln0, dln, cs2), 0.0), 1.0 / 3.0))
        cb = np.sqrt(min(max(_interp(eb, ln0, dln, cs2), 0.0), 1.0 / 3.0))
        lo = min((va - ca) / (1.0 - va * ca), (vb - cb) / (1.0 - vb * cb), 0.0)
        hi = max((va + ca) / (1.0 + va * ca), (vb + cb) / (1.0 + vb * cb), 0.0)
        den = hi - lo if hi - lo > 1e-14 else 1.0
        fe[j] = (hi * Ma - lo * Mb + hi * lo * (Eb - Ea)) / den
        fm[j] = (hi * (Ma * va + pa) - lo * (Mb * vb + pb) + hi * lo * (Mb - Ma)) / den
    for i in range(n):
        dE[i] = -(fe[i + 1] - fe[i]) / dx
        dM[i] = -(fm[i + 1] - fm[i]) / dx


def riemann(eos: object, e_l: float, e_r: float, t: float, *, half: float = 3.0, cells: int = 6000,
            cfl: float = 0.2) -> Solution:
    """The Riemann problem e = e_l for x < 0, e_r for x > 0, at rest at t = 0, evolved to t [fm/c] on ``cells``
    cells over [-half, half] (outflow ends; keep half > t so that nothing reaches them)."""
    tab = Table.of(eos, 0.2 * min(e_r, 1e-3), 5.0 * e_l)
    ln0, dln = float(np.log(tab.e[0])), float(np.log(tab.e[1] / tab.e[0]))
    dx = 2.0 * half / cells
    x = -half + (np.arange(cells) + 0.5) * dx
    e0 = np.where(x < 0.0, e_l, e_r)
    w0 = e0 + tab.pressure(e0)
    E, M = w0 - tab.pressure(e0), np.zeros(cells)
    steps = max(1, int(np.ceil(t / (cfl * dx))))
    dt = t / steps
    k1e, k1m, k2e, k2m = (np.empty(cells) for _ in range(4))
    args = (ln0, dln, tab.P, tab.cs2, float(tab.e[0]), dx)
    for _ in range(steps):
        _rhs(E, M, *args, k1e, k1m)
        _rhs(E + dt * k1e, M + dt * k1m, *args, k2e, k2m)
        E, M = E + 0.5 * dt * (k1e + k2e), M + 0.5 * dt * (k1m + k2m)
    e, v = np.empty(cells), np.empty(cells)
    for i in range(cells):
        e[i], v[i] = _primitive(E[i], M[i], ln0, dln, tab.P, float(tab.e[0]))
    s0 = float(np.sum(tab.entropy(e0)) * dx)
    s1 = float(np.sum(tab.entropy(e) / np.sqrt(1.0 - v * v)) * dx)
    return Solution(x, e, v, s0, s1)
