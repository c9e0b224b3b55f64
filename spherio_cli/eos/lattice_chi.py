"""ieos 07/08: the susceptibilities chi2B, chi2S, chi11BS(T) of the expansion in mu_B (:class:`Susceptibilities`).

The hadron gas's own (Bessel sums, :func:`hrg_susceptibilities`) below T_1, the lattice parametrisation of
Noronha-Hostler, Parotto, Ratti and Stafford (2019; :class:`LatticeChiFit`) above T_2, joined in the window of
:mod:`.lattice_hrg`; the physics and the numbers: the module docstring of :mod:`.lattice_eos`, "Small mu_B".
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as P
from scipy import special
from scipy.interpolate import KroghInterpolator

from ..hadrons.species import load_species
from . import lattice
from .base import ArrayLike
from .lattice_hrg import N_MATCH, T1, T2, T_LO

N_CHI = 240  # nodes in ln T of the HRG susceptibilities' interpolant (T_LO to T_1)


# ---------------------------------------------------------------------------------------------------------------
# The susceptibilities chi2B, chi2S, chi11BS (lattice_eos's module docstring, "Small mu_B"): rows of the (3, 3, n)
# arrays below are the three susceptibilities in this order, columns the value, D chi and D^2 chi (D = T d/dT).

CHI_NAMES = ("chi2B", "chi2S", "chi11BS")


@functools.lru_cache(maxsize=1)
def _hrg_groups() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The hadrons carrying B or S, grouped by (mass, statistics): masses, statistics, weights (g B^2, g S^2, g B S)."""
    tab = load_species()
    groups: dict[tuple[float, int], np.ndarray] = {}
    for k in np.flatnonzero(tab.hadron):
        b, sq = int(tab.B[k]), int(tab.S[k])
        if b or sq:
            w = groups.setdefault((float(tab.mass[k]), int(tab.stat[k])), np.zeros(3))
            w += float(tab.g[k]) * np.array([b * b, sq * sq, b * sq])
    keys = sorted(groups)
    return (np.array([m for m, _ in keys]), np.array([st for _, st in keys]),
            np.array([groups[key] for key in keys]))


def hrg_susceptibilities(T: ArrayLike) -> np.ndarray:
    """chi2B, chi2S, chi11BS of spherio's hadron gas (pole masses, mu = 0) and their D, D^2: shape (3, 3, *T.shape).

    Exact Bessel sums (PHYSICS.md 3.1 differentiated twice in mu/T): species i of mass m, degeneracy g, statistics
    eta and charges (B, S) adds X Y g/(2 pi^2) sum_k eta^(k+1) f_k, f_k = y^2 K_2(k y), y = m/T (the Boltzmann
    term k = 1 alone is X Y P_i/T^4); D f_k = k y^3 K_1(k y), D^2 f_k = k^2 y^4 K_0(k y) - 2 k y^3 K_1(k y). The
    sum stops where e^(-(k - 1) y) < 1e-17. About 0.1 ms per temperature: the EOS interpolates it (Susceptibilities).
    """
    T = np.asarray(T, dtype=float)
    t = T.ravel()
    out = np.zeros((3, 3, t.size))
    masses, stats, weights = _hrg_groups()
    for m, eta, w in zip(masses, stats, weights, strict=True):
        y = m / t
        f = np.zeros((3, t.size))
        for k in range(1, int(np.ceil(39.0 / y.min())) + 2):
            z = k * y
            k0, k1 = special.k0e(z) * np.exp(-z), special.k1e(z) * np.exp(-z)
            sign = float(eta) ** (k + 1)
            f[0] += sign * y * y * (k0 + 2 * k1 / z)
            f[1] += sign * k * y**3 * k1
            f[2] += sign * (k * k * y**4 * k0 - 2 * k * y**3 * k1)
        out += w[:, None, None] * f[None] / (2 * np.pi**2)
    return out.reshape((3, 3, *T.shape))


@dataclass(frozen=True)
class LatticeChiFit:
    """The lattice susceptibilities of Noronha-Hostler, Parotto, Ratti and Stafford, PRC 100, 064910 (2019),
    arXiv:1902.06723 (Wuppertal-Budapest lattice data, N_t = 12, merged with the HRG below T ~ 0.13 GeV and fitted on
    T = 0.03-0.80 GeV; lattice_eos's module docstring). chi2B = f3 exp(-h1/t - h2/t^2) [1 + tanh(f4 t + f5)],
    t = T/T0; chi2S and chi11BS = sum_n a_n u^n / sum_n b_n u^n + c0, u = Tc/T (coefficients ascending in u)."""

    T0: float = 0.200
    h1: float = -0.325372
    h2: float = 0.497729
    f3: float = 0.148987
    f4: float = 6.66388
    f5: float = -5.07725
    Tc: float = 0.154
    a2S: tuple[float, ...] = (0.728917, -1.73212, 1.61219, -0.706361, 0.192223, -0.0164219, -0.0040308, 0.00044212)
    b2S: tuple[float, ...] = (0.634185, -0.484646, -3.02879, 7.29526, -5.94029, 0.954829, 0.782178, 0.0848009)
    c2S: float = 0.00083
    a11: tuple[float, ...] = (-3.42744, 0.0807472, 0.155933, 1.76331, -0.350538, -0.547143, 0.0641196, -0.000271926)
    b11: tuple[float, ...] = (8.81578, 4.53879, 70.1272, -212.977, -287.925, 1688.03, -2130.95, 901.004)
    c11: float = 0.0


PAROTTO2019 = LatticeChiFit()


def _rational(u: np.ndarray, a: tuple[float, ...], b: tuple[float, ...], c0: float) -> np.ndarray:
    """R = A(u)/B(u) + c0 and D R, D^2 R (D = T d/dT = -u d/du): shape (3, *u.shape)."""
    pa, pb = np.array(a), np.array(b)
    A, A1, A2 = (P.polyval(u, P.polyder(pa, k)) for k in range(3))
    B, B1, B2 = (P.polyval(u, P.polyder(pb, k)) for k in range(3))
    q = A / B
    q1 = (A1 - q * B1) / B
    q2 = (A2 - 2 * q1 * B1 - q * B2) / B
    return np.array([q + c0, -u * q1, u * q1 + u * u * q2])


def lattice_susceptibilities(T: ArrayLike, fit: LatticeChiFit = PAROTTO2019) -> np.ndarray:
    """chi2B, chi2S, chi11BS of the lattice parametrisation (:class:`LatticeChiFit`) and their D, D^2 (analytic):
    shape (3, 3, *T.shape), T [GeV]. chi2B: with L = ln chi2B and th = tanh(f4 t + f5), D L = h1/t + 2 h2/t^2 +
    f4 t (1 - th), D^2 L = -h1/t - 4 h2/t^2 + f4 t (1 - th) - f4^2 t^2 (1 - th^2), D chi = chi D L,
    D^2 chi = chi (D^2 L + (D L)^2); the rational ones: :func:`_rational`."""
    T = np.asarray(T, dtype=float)
    t = T / fit.T0
    th = np.tanh(fit.f4 * t + fit.f5)
    chi = fit.f3 * np.exp(-fit.h1 / t - fit.h2 / t**2) * (1 + th)
    DL = fit.h1 / t + 2 * fit.h2 / t**2 + fit.f4 * t * (1 - th)
    D2L = -fit.h1 / t - 4 * fit.h2 / t**2 + fit.f4 * t * (1 - th) - (fit.f4 * t) ** 2 * (1 - th * th)
    u = fit.Tc / T
    return np.array([[chi, chi * DL, chi * (D2L + DL * DL)], _rational(u, fit.a2S, fit.b2S, fit.c2S),
                     _rational(u, fit.a11, fit.b11, fit.c11)])


class _Quintic:
    """Piecewise quintic Hermite interpolation on nodes u_j (increasing) through values and first and second
    derivatives (``y`` of shape (n, 3, m): node, order, component); C^2, errors O(h^6). Calling it gives the value
    and its first two derivatives at u (1-d; clamped to the nodes' range), each of shape (len(u), m)."""

    def __init__(self, u: np.ndarray, y: np.ndarray):
        self.u, self.h = u, np.diff(u)
        h = self.h[:, None]
        y0, d0, e0 = y[:-1, 0], h * y[:-1, 1], h * h * y[:-1, 2]
        y1, d1, e1 = y[1:, 0], h * y[1:, 1], h * h * y[1:, 2]
        dy = y1 - y0
        self.coef = np.stack([y0, d0, e0 / 2, 10 * dy - 6 * d0 - 4 * d1 - (3 * e0 - e1) / 2,
                              -15 * dy + 8 * d0 + 7 * d1 + (3 * e0 - 2 * e1) / 2,
                              6 * dy - 3 * (d0 + d1) - (e0 - e1) / 2], axis=1)  # (n - 1, 6, m), in t = (u - u_j)/h
        self.u0, self.step = float(u[0]), float((u[-1] - u[0]) / (u.size - 1))

    def __call__(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        last = self.h.size - 1
        j = np.clip(np.floor((u - self.u0) / self.step), 0, last).astype(np.int64)  # the nodes are uniform ...
        j = np.clip(j - (u < self.u[j]) + (u >= self.u[j + 1]), 0, last)  # ... up to rounding
        h = self.h[j][:, None]
        t = ((u - self.u[j]) / self.h[j])[:, None]
        a = self.coef[j]
        v = a[:, 0] + t * (a[:, 1] + t * (a[:, 2] + t * (a[:, 3] + t * (a[:, 4] + t * a[:, 5]))))
        d = a[:, 1] + t * (2 * a[:, 2] + t * (3 * a[:, 3] + t * (4 * a[:, 4] + t * 5 * a[:, 5])))
        dd = 2 * a[:, 2] + t * (6 * a[:, 3] + t * (12 * a[:, 4] + t * 20 * a[:, 5]))
        return v, d / h, dd / (h * h)


class Susceptibilities:
    """The joined chi2B, chi2S, chi11BS(T) on [T_LO, T_HI]: the HRG's below T_1, the lattice fit's above T_2, and in
    between, for each, the polynomial (Krogh, degree 9 in x = (T - T_1)/(T_2 - T_1)) matching the value and 4
    derivatives at both ends, as the trace anomaly (C^4 in T). Below T_1 the HRG's are the quintic Hermite interpolant
    in ln T of ln|chi| through N_CHI nodes (T_1 one of them) carrying the exact ln|chi|, D ln|chi| and D^2 ln|chi|
    (:func:`hrg_susceptibilities`; within ~1e-15 of the Bessel sums): D chi and D^2 chi are the interpolant's own,
    so the EOS built on them is exactly consistent (s = dP/dT), and chi, D chi, D^2 chi are the exact ones at T_1."""

    def __init__(self) -> None:
        u = np.linspace(np.log(T1), np.log(0.99 * T_LO), N_CHI)[::-1]  # ln T_1 exactly the last node
        h = hrg_susceptibilities(np.exp(u))  # (3 chi, 3 orders, n)
        self._sign = np.sign(h[:, 0, -1])
        L1 = h[:, 1] / h[:, 0]
        ln = np.stack([np.log(np.abs(h[:, 0])), L1, h[:, 2] / h[:, 0] - L1 * L1], axis=-1)  # (3, n, 3 orders)
        self._hrg = _Quintic(u, np.moveaxis(ln, 0, -1))  # (n, 3 orders, 3 chi)
        width = T2 - T1
        scale = width ** np.arange(N_MATCH)
        ends = [_chi_orders(hrg_susceptibilities, T1), _chi_orders(lattice_susceptibilities, T2)]
        krogh = [KroghInterpolator([0.0] * N_MATCH + [1.0] * N_MATCH,
                                   np.concatenate([ends[0][j] * scale, ends[1][j] * scale])) for j in range(3)]
        # the same polynomials in powers of x (their Taylor series at x = 0), faster to evaluate
        fact = np.cumprod([1.0, *range(1, 2 * N_MATCH)])
        self._window = np.array([kr.derivatives(0.0, der=2 * N_MATCH) / fact for kr in krogh])  # (3, 10)

    def __call__(self, T: np.ndarray) -> np.ndarray:
        """chi2B, chi2S, chi11BS and their D, D^2 at T [GeV] in [0.99 T_LO, T_HI] (1-d): shape (3, 3, n)."""
        out = np.empty((3, 3, T.size))
        lo, hi = T < T1, T > T2
        mid = ~(lo | hi)
        if lo.any():
            u = np.log(T[lo])
            L, L1, L2 = (v.T for v in self._hrg(u))
            chi = self._sign[:, None] * np.exp(L)
            out[:, 0, lo], out[:, 1, lo], out[:, 2, lo] = chi, chi * L1, chi * (L2 + L1 * L1)
        if mid.any():
            t = T[mid]
            width = T2 - T1
            x = (t - T1) / width
            for j, c in enumerate(self._window):
                k0, k1, k2 = (P.polyval(x, P.polyder(c, m)) for m in range(3))
                d1, d2 = k1 / width, k2 / width**2  # d chi/dT, d^2 chi/dT^2
                out[j, 0, mid], out[j, 1, mid], out[j, 2, mid] = k0, t * d1, t * d1 + t * t * d2
        if hi.any():
            out[:, :, hi] = lattice_susceptibilities(T[hi])
        return out


def _chi_orders(f: Callable[[np.ndarray], np.ndarray], T: float) -> np.ndarray:
    """d^k chi/dT^k, k = 0 .. N_MATCH - 1, of the three susceptibilities of ``f`` at T: shape (3, N_MATCH). Orders
    0-2 from the analytic D chi, D^2 chi (d chi/dT = D chi/T, d^2 chi/dT^2 = (D^2 chi - D chi)/T^2), higher ones
    from :func:`lattice.derivatives` of d^2 chi/dT^2 (~1e-10)."""
    t = np.array([T])
    v = f(t)[:, :, 0]
    out = np.empty((3, N_MATCH))
    out[:, 0], out[:, 1], out[:, 2] = v[:, 0], v[:, 1] / T, (v[:, 2] - v[:, 1]) / T**2
    for j in range(3):
        def second(tt: np.ndarray, j: int = j) -> np.ndarray:
            w = f(tt.ravel())[j]
            return ((w[2] - w[1]) / tt.ravel() ** 2).reshape(tt.shape)

        out[j, 3:] = lattice.derivatives(second, t, N_MATCH - 3)[1:, 0]
    return out


@functools.lru_cache(maxsize=1)
def susceptibilities() -> Susceptibilities:
    """The joined susceptibilities, built once per process."""
    return Susceptibilities()
