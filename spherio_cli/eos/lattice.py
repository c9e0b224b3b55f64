"""The HotQCD 2014 lattice EOS at mu_B = 0, and the join of a low-temperature EOS to it (Duke's recipe).

HotQCD (Bazavov et al., PRD 90, 094503 (2014), arXiv:1407.6387, Eq. 16 and Table II) parametrise the pressure,
with t = T/T_c and T_c = 0.154 GeV (PHYSICS.md 3.4):

    phi = p/T^4 = f(t) g(t)/h(t),   f = [1 + tanh(c_t (t - t_0))]/2,
    g = p_id + a_n/t + b_n/t^2 + c_n/t^3 + d_n/t^4,   h = 1 + a_d/t + b_d/t^2 + c_d/t^3 + d_d/t^4.

Everything else follows from phi at mu_B = 0, where s = dp/dT and e = T s - p. Write D = T d/dT = t d/dt
(a derivation: D(ab) = a Db + b Da, and D t^-k = -k t^-k). Then

    (e - 3p)/T^4 = D phi                                  (trace anomaly, HotQCD Eq. 5)
    e/T^4 = 3 phi + D phi,   s/T^3 = 4 phi + D phi
    c_s^2 = dp/de = s/(T ds/dT) = (4 phi + D phi)/(12 phi + 7 D phi + D^2 phi)

The last line: de = T ds at mu_B = 0, so dp/de = s dT/(T ds); and T ds/dT = D(T^3 (4 phi + D phi))
= T^3 [3 (4 phi + D phi) + 4 D phi + D^2 phi]. With q = g/h, D phi = (Df) q + f Dq and
D^2 phi = (D^2 f) q + 2 (Df)(Dq) + f D^2 q, where Dq = (Dg - q Dh)/h, D^2 q = (D^2 g - 2 Dq Dh - q D^2 h)/h,
D^k (sum_n a_n t^-n) = sum_n (-n)^k a_n t^-n, and, with sigma = expit(2 c_t (t - t_0)) = f and sigma~ = 1 - sigma,
Df = 2 c_t t sigma sigma~ and D^2 f = Df + 4 c_t^2 t^2 sigma sigma~ (sigma~ - sigma). (Written with expit so
that nothing overflows at large or small t.) This is PHYSICS.md's I/T^4 = t [f' g/h + (f/h)(g' - g h'/h)].

The fit is valid above about 0.130 GeV; h has a real zero at T = 44.8 MeV, so never use it far below that.

Joining (:class:`JoinedEOS`), after Duke-QCD hic-eventgen / j-f-paquet eos_maker ``models/eos.py``: the trace
anomaly is the low-T one below T_1, the lattice one above T_2, and in between the polynomial that matches the
value and the first n_match - 1 derivatives at both ends (Duke: n_match = 5, T_1 = 0.165, T_2 = 0.200 GeV).
The pressure then follows from HotQCD Eq. 12 (derived in :class:`JoinedEOS`).
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.polynomial import chebyshev as _cheb
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import KroghInterpolator
from scipy.special import expit

from spherio_cli.units import HBARC3

Array = NDArray[np.float64]
Function = Callable[[Array], Array]


@dataclass(frozen=True)
class HotQCDFit:
    """Coefficients of the HotQCD 2014 pressure fit (arXiv:1407.6387, Eq. 16 and Table II; PHYSICS.md 3.4).

    Tc: T_c [GeV]; p_id: the Stefan-Boltzmann limit 95 pi^2/180 (3 massless flavours and gluons);
    an..dn: numerator, ad..dd: denominator coefficients of 1/t, 1/t^2, 1/t^3, 1/t^4.
    """

    Tc: float = 0.154
    p_id: float = 95 * np.pi**2 / 180
    ct: float = 3.8706
    t0: float = 0.9761
    an: float = -8.7704
    bn: float = 3.9200
    cn: float = 0.0
    dn: float = 0.3419
    ad: float = -1.2600
    bd: float = 0.8425
    cd: float = 0.0
    dd: float = -0.0475


HOTQCD2014 = HotQCDFit()
"""The published HotQCD 2014 fit."""


def _phi_D(T: ArrayLike, fit: HotQCDFit) -> tuple[Array, Array, Array]:
    """phi = p/T^4 and its log-derivatives D phi, D^2 phi (D = T d/dT), vectorised in T [GeV] > 0."""
    t = np.asarray(T, dtype=float) / fit.Tc
    u = 1.0 / t
    num = (fit.p_id, fit.an, fit.bn, fit.cn, fit.dn)
    den = (1.0, fit.ad, fit.bd, fit.cd, fit.dd)
    g = sum(a * u**n for n, a in enumerate(num))
    Dg = sum(-n * a * u**n for n, a in enumerate(num))
    D2g = sum(n * n * a * u**n for n, a in enumerate(num))
    h = sum(b * u**n for n, b in enumerate(den))
    Dh = sum(-n * b * u**n for n, b in enumerate(den))
    D2h = sum(n * n * b * u**n for n, b in enumerate(den))
    y = 2 * fit.ct * (t - fit.t0)
    sig, sigb = expit(y), expit(-y)
    f = sig
    Df = 2 * fit.ct * t * sig * sigb
    D2f = Df + 4 * fit.ct**2 * t**2 * sig * sigb * (sigb - sig)
    q = g / h
    Dq = (Dg - q * Dh) / h
    D2q = (D2g - 2 * Dq * Dh - q * D2h) / h
    return f * q, Df * q + f * Dq, D2f * q + 2 * Df * Dq + f * D2q


def p_T4(T: ArrayLike, fit: HotQCDFit = HOTQCD2014) -> Array:
    """p/T^4 of the HotQCD fit (HotQCD Eq. 16) at T [GeV]."""
    return _phi_D(T, fit)[0]


def e3p_T4(T: ArrayLike, fit: HotQCDFit = HOTQCD2014) -> Array:
    """Trace anomaly (e - 3p)/T^4 = T d(p/T^4)/dT (HotQCD Eq. 5), analytic, at T [GeV]."""
    return _phi_D(T, fit)[1]


def de3p_T4_dT(T: ArrayLike, fit: HotQCDFit = HOTQCD2014) -> Array:
    """d/dT [(e - 3p)/T^4] = D^2 phi / T [GeV^-1], analytic, at T [GeV]."""
    return _phi_D(T, fit)[2] / np.asarray(T, dtype=float)


def e_T4(T: ArrayLike, fit: HotQCDFit = HOTQCD2014) -> Array:
    """e/T^4 = 3 phi + D phi at T [GeV]."""
    phi, Dphi, _ = _phi_D(T, fit)
    return 3 * phi + Dphi


def s_T3(T: ArrayLike, fit: HotQCDFit = HOTQCD2014) -> Array:
    """s/T^3 = (e + p)/T^4 = 4 phi + D phi at T [GeV]."""
    phi, Dphi, _ = _phi_D(T, fit)
    return 4 * phi + Dphi


def cs2(T: ArrayLike, fit: HotQCDFit = HOTQCD2014) -> Array:
    """Speed of sound squared c_s^2 = dp/de = s/(T ds/dT) = (4 phi + D phi)/(12 phi + 7 D phi + D^2 phi)."""
    phi, Dphi, D2phi = _phi_D(T, fit)
    return (4 * phi + Dphi) / (12 * phi + 7 * Dphi + D2phi)


def pressure(T: ArrayLike, fit: HotQCDFit = HOTQCD2014) -> Array:
    """p [GeV/fm^3] = (p/T^4) T^4/(hbar c)^3 at T [GeV]."""
    T = np.asarray(T, dtype=float)
    return p_T4(T, fit) * T**4 / HBARC3


def energy_density(T: ArrayLike, fit: HotQCDFit = HOTQCD2014) -> Array:
    """e [GeV/fm^3] = (e/T^4) T^4/(hbar c)^3 at T [GeV]."""
    T = np.asarray(T, dtype=float)
    return e_T4(T, fit) * T**4 / HBARC3


def entropy_density(T: ArrayLike, fit: HotQCDFit = HOTQCD2014) -> Array:
    """s [fm^-3] = (s/T^3) T^3/(hbar c)^3 at T [GeV]."""
    T = np.asarray(T, dtype=float)
    return s_T3(T, fit) * T**3 / HBARC3


@functools.lru_cache(maxsize=16)
def _stencil(nodes: int, order: int) -> tuple[Array, Array]:
    """Chebyshev nodes x_j on [-1, 1] and weights w[k, j] with sum_j w[k, j] F(x_j) = P^(k)(0), k <= order.

    P is the polynomial of degree nodes - 1 through (x_j, F(x_j)); the weights solve V^T w_k = T_n^(k)(0).
    """
    x = np.cos(np.pi * (np.arange(nodes) + 0.5) / nodes)
    V = _cheb.chebvander(x, nodes - 1)
    eye = np.eye(nodes)
    rhs = np.array([[_cheb.chebval(0.0, _cheb.chebder(eye[n], k)) for n in range(nodes)] for k in range(order + 1)])
    return x, np.linalg.solve(V.T, rhs.T).T


def derivatives(f: Function, T: ArrayLike, order: int, *, rel_half_width: float = 0.1, nodes: int = 21) -> Array:
    """Numerical derivatives f^(k)(T), k = 0 .. order, of a smooth vectorised f; shape (order + 1, *T.shape).

    f is sampled at the ``nodes`` Chebyshev points of [T - delta, T + delta], delta = rel_half_width * T, and the
    interpolating polynomial is differentiated at the centre. For an f analytic within ~0.06 GeV of the real
    axis (the HotQCD fit; a Boltzmann hadron gas) the defaults give a relative accuracy of about 1e-10 up to
    k = 5 near T = 0.165-0.2 GeV (tested against Cauchy-integral derivatives). Noise of size eps in f
    becomes roughly eps * 10^k / delta^k in f^(k); a tabulated, spline-interpolated f is not smooth enough.
    """
    T = np.asarray(T, dtype=float)
    x, w = _stencil(nodes, order)
    delta = rel_half_width * T
    F = f(T[..., None] + delta[..., None] * x)
    return np.moveaxis(F @ w[: order + 1].T, -1, 0) / delta[None] ** np.arange(order + 1).reshape((-1,) + (1,) * T.ndim)


class EOSTable(NamedTuple):
    """A joined EOS on a temperature grid: T [GeV], p and e [GeV/fm^3], s [fm^-3], c_s^2."""

    T: Array
    p: Array
    e: Array
    s: Array
    cs2: Array


_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(16)
_PANEL = 0.05  # widest quadrature panel in ln T


class JoinedEOS:
    """Low-T EOS below T1, lattice above T2, joined in the trace anomaly (Duke's recipe, PHYSICS.md 3.4).

    Inputs are dimensionless and vectorised in T [GeV]: ``low_e3p_T4(T)`` = (e - 3p)/T^4 of the low-T EOS (for
    one given in GeV/fm^3, multiply by (hbar c)^3/T^4), ``p0_T4`` = its p/T^4 at T0 (T_min <= T0 <= T1).
    ``high_e3p_T4`` is the high-T trace anomaly (None: HotQCD, :func:`e3p_T4`, with :func:`de3p_T4_dT`).
    The ``*_de3p_T4_dT`` are optional analytic derivatives d/dT [(e - 3p)/T^4] [GeV^-1]; without them
    :func:`derivatives` is used (relative accuracy ~1e-10 for smooth inputs). The low EOS must be valid on
    [0.9 T_min, 1.1 T1], the high one on [0.9 T2, 1.1 T_max]. The joined EOS is defined on [T_min, T_max].

    Trace anomaly: I/T^4 = low (T < T1), P(T) on [T1, T2], high (T > T2), where P is the polynomial of degree
    2 n_match - 1 (scipy KroghInterpolator with T1 and T2 each repeated n_match times) matching the value and
    the derivatives of order 1 .. n_match - 1 at both ends, so I/T^4 is C^(n_match - 1). The values at T1, T2
    are exact; derivative order 1 is analytic where given, higher orders come from :func:`derivatives`.

    Pressure (HotQCD Eq. 12): at mu_B = 0, s = dp/dT and e = T s - p, so e - 3p = T dp/dT - 4p = T^5 d(p/T^4)/dT:

        p/T^4 (T) = p0_T4 + int_{T0}^{T} I(T')/T'^5 dT' = p0_T4 + int_{ln T0}^{ln T} (I/T'^4) d ln T'

    with I = e - 3p in GeV^4 (the integrand I/T'^5 is in GeV^-1). It is evaluated with 16-point Gauss-Legendre
    rules on panels at most 0.05 wide in ln T whose edges include T0, T1, T2 (so no panel straddles a join):
    cumulative sums at the edges, plus one rule from the edge below T to T. Then e/T^4 = I/T^4 + 3 p/T^4,
    s/T^3 = I/T^4 + 4 p/T^4 (e + p = T s up to rounding) and c_s^2 = (4 phi + i)/(12 phi + 7 i + T di/dT), with
    phi = p/T^4 and i = I/T^4 (module docstring). Above T2 the joined p/T^4 is the lattice one plus a constant,
    p/T^4(T2) - p_lat/T^4(T2): the joined pressure is the lattice one plus (constant) T^4.

    ``match_pressure=True`` removes that constant: the window's trace anomaly gets a term A x^n (1 - x)^n, with
    x = (T - T1)/(T2 - T1) and n = n_match (its derivatives up to order n - 1 vanish at both ends, so the matching
    above is untouched), whose amplitude A makes p/T^4 reach the high-T pressure ``high_p_T4`` (HotQCD's by
    default) at T2 exactly. Then the EOS is the low one below T1 and the lattice one above T2, both exactly.
    """

    def __init__(
        self,
        low_e3p_T4: Function,
        T0: float,
        p0_T4: float,
        *,
        T1: float = 0.165,
        T2: float = 0.200,
        n_match: int = 5,
        T_min: float | None = None,
        T_max: float = 1.0,
        low_de3p_T4_dT: Function | None = None,
        high_e3p_T4: Function | None = None,
        high_de3p_T4_dT: Function | None = None,
        match_pressure: bool = False,
        high_p_T4: Function | None = None,
    ):
        if high_e3p_T4 is None:  # HotQCD, with its analytic derivative and its pressure
            high_e3p_T4, high_de3p_T4_dT, high_p_T4 = e3p_T4, de3p_T4_dT, high_p_T4 or p_T4
        T_min = T0 if T_min is None else T_min
        if not 0 < T_min <= T0 <= T1 < T2 <= T_max:
            raise ValueError(f"need 0 < T_min <= T0 <= T1 < T2 <= T_max, got {T_min}, {T0}, {T1}, {T2}, {T_max}")
        if not 1 <= n_match <= 7:
            raise ValueError(f"n_match must be 1 to 7 (orders 0 .. n_match - 1 matched), got {n_match}")
        self.T0, self.p0_T4, self.T1, self.T2 = float(T0), float(p0_T4), float(T1), float(T2)
        self.T_min, self.T_max, self.n_match = float(T_min), float(T_max), n_match
        self._low, self._dlow = low_e3p_T4, low_de3p_T4_dT
        self._high, self._dhigh = high_e3p_T4, high_de3p_T4_dT
        width = T2 - T1
        scale = width ** np.arange(n_match)  # Krogh in x = (T - T1)/(T2 - T1): d^k/dx^k = width^k d^k/dT^k
        ends = (_match(low_e3p_T4, low_de3p_T4_dT, T1, n_match), _match(high_e3p_T4, high_de3p_T4_dT, T2, n_match))
        yi = np.concatenate(ends)
        self._krogh = KroghInterpolator([0.0] * n_match + [1.0] * n_match, yi * np.tile(scale, 2))
        knots = sorted({self.T_min, self.T0, self.T1, self.T2, self.T_max})
        edges = [knots[0]]
        for a, b in itertools.pairwise(knots):
            n = max(1, int(np.ceil(np.log(b / a) / _PANEL)))
            edges.extend(a * (b / a) ** (np.arange(1, n) / n))
            edges.append(b)  # the knots exactly, so no panel straddles T1 or T2
        self._edges = np.array(edges)
        self._bump = 0.0
        if match_pressure:
            if high_p_T4 is None:
                raise ValueError("match_pressure needs the high-T pressure high_p_T4")
            # p/T^4 jumps by int_{T1}^{T2} (I/T^4) d ln T across the window; the high side needs
            # p_high(T2) - p(T1). Add A x^n (1 - x)^n (n = n_match: it leaves the matched derivatives alone).
            window = (self._edges[:-1] >= self.T1) & (self._edges[1:] <= self.T2)
            lo, hi = self._edges[:-1][window], self._edges[1:][window]
            p_t1 = self.p0_T4 + self._integral_from_t0(self.T1)
            need = float(high_p_T4(np.array(self.T2))) - p_t1
            have = float(self._integral(lo, hi).sum())
            self._bump = 1.0
            bump = float(self._integral(lo, hi).sum()) - have  # int of the bump x^n (1-x)^n alone
            self._bump = (need - have) / bump
        cum = np.concatenate([[0.0], np.cumsum(self._integral(self._edges[:-1], self._edges[1:]))])
        self._cum = cum - cum[edges.index(self.T0)]  # int_{T0}^{edge}

    def _integral_from_t0(self, T: float) -> float:
        """int_{T0}^{T} (I/T^4) d ln T for T0 <= T <= T1 (the low-T piece only)."""
        e = self._edges
        inside = (e[:-1] >= self.T0) & (e[1:] <= T)
        return float(self._integral(e[:-1][inside], e[1:][inside]).sum())

    def _integral(self, a: Array, b: Array) -> Array:
        """int_a^b (I/T^4) d ln T by 16-point Gauss-Legendre in ln T; [a, b] must lie within one piece."""
        la, lb = np.log(a), np.log(b)
        L = 0.5 * (la + lb)[..., None] + 0.5 * (lb - la)[..., None] * _GAUSS_X
        return 0.5 * (lb - la) * (self._e3p(np.exp(L)) @ _GAUSS_W)

    def _check(self, T: ArrayLike) -> Array:
        T = np.asarray(T, dtype=float)
        if np.any(~(T >= self.T_min)) or np.any(~(T <= self.T_max)):
            raise ValueError(f"T outside the joined EOS's range [{self.T_min}, {self.T_max}] GeV")
        return T

    def _pieces(self, T: Array, low: Function, mid: Function, high: Function) -> Array:
        """Apply low, mid, high on T < T1, T1 <= T <= T2, T > T2 (each only where it applies)."""
        out = np.empty_like(T)
        lo, hi = T < self.T1, T > self.T2
        mi = ~(lo | hi)
        for mask, fn in ((lo, low), (mi, mid), (hi, high)):
            if np.any(mask):
                out[mask] = fn(T[mask])
        return out

    def _mid(self, t: Array) -> Array:
        """The trace anomaly in the window: the Krogh polynomial, plus the pressure-matching bump if any."""
        x = (t - self.T1) / (self.T2 - self.T1)
        return self._krogh(x) + self._bump * (x * (1 - x)) ** self.n_match

    def _dmid(self, t: Array) -> Array:
        width = self.T2 - self.T1
        x = (t - self.T1) / width
        n = self.n_match
        bump = n * (x * (1 - x)) ** (n - 1) * (1 - 2 * x)
        return (self._krogh.derivative(x, 1) + self._bump * bump) / width

    def _e3p(self, T: Array) -> Array:
        return self._pieces(T, self._low, self._mid, self._high)

    def _de3p(self, T: Array) -> Array:
        def slope(fn: Function, dfn: Function | None) -> Function:
            return dfn if dfn is not None else (lambda t: derivatives(fn, t, 1)[1])

        return self._pieces(T, slope(self._low, self._dlow), self._dmid, slope(self._high, self._dhigh))

    def e3p_T4(self, T: ArrayLike) -> Array:
        """Joined trace anomaly (e - 3p)/T^4 at T [GeV]."""
        return self._e3p(self._check(T))

    def de3p_T4_dT(self, T: ArrayLike) -> Array:
        """d/dT of the joined (e - 3p)/T^4 [GeV^-1] at T [GeV]."""
        return self._de3p(self._check(T))

    def p_T4(self, T: ArrayLike) -> Array:
        """p/T^4 = p0_T4 + int_{T0}^{T} (I/T'^4) dT'/T' at T [GeV] (HotQCD Eq. 12)."""
        T = self._check(T)
        k = np.clip(np.searchsorted(self._edges, T, side="right") - 1, 0, len(self._edges) - 2)
        return self.p0_T4 + self._cum[k] + self._integral(self._edges[k], T)

    def e_T4(self, T: ArrayLike) -> Array:
        """e/T^4 = I/T^4 + 3 p/T^4."""
        return self.e3p_T4(T) + 3 * self.p_T4(T)

    def s_T3(self, T: ArrayLike) -> Array:
        """s/T^3 = (e + p)/T^4 = I/T^4 + 4 p/T^4."""
        return self.e3p_T4(T) + 4 * self.p_T4(T)

    def cs2(self, T: ArrayLike) -> Array:
        """c_s^2 = dp/de = (4 phi + i)/(12 phi + 7 i + T di/dT), phi = p/T^4, i = (e - 3p)/T^4."""
        T = self._check(T)
        phi, i = self.p_T4(T), self._e3p(T)
        return (4 * phi + i) / (12 * phi + 7 * i + T * self._de3p(T))

    def pressure(self, T: ArrayLike) -> Array:
        """p [GeV/fm^3] at T [GeV]."""
        T = self._check(T)
        return self.p_T4(T) * T**4 / HBARC3

    def energy_density(self, T: ArrayLike) -> Array:
        """e [GeV/fm^3] at T [GeV]."""
        T = self._check(T)
        return self.e_T4(T) * T**4 / HBARC3

    def entropy_density(self, T: ArrayLike) -> Array:
        """s [fm^-3] = (e + p)/T at T [GeV]."""
        T = self._check(T)
        return self.s_T3(T) * T**3 / HBARC3

    def table(self, T: ArrayLike) -> EOSTable:
        """The joined EOS on the grid T [GeV]: (T, p, e, s, c_s^2) in GeV, GeV/fm^3, fm^-3 (s = (e + p)/T)."""
        T = self._check(T)
        phi, i = self.p_T4(T), self._e3p(T)
        T4 = T**4 / HBARC3
        c2 = (4 * phi + i) / (12 * phi + 7 * i + T * self._de3p(T))
        return EOSTable(T, phi * T4, (i + 3 * phi) * T4, (i + 4 * phi) * T4 / T, c2)


def _match(f: Function, df: Function | None, T: float, n: int) -> Array:
    """[f(T), f'(T), ..., f^(n-1)(T)]: the value exact, order 1 analytic if df is given, the rest numerical."""
    out = np.empty(n)
    out[0] = float(np.asarray(f(np.array([T])))[0])
    if n > 1:
        if df is None:
            out[1:] = derivatives(f, np.array([T]), n - 1)[1:, 0]
        else:
            out[1:] = derivatives(df, np.array([T]), n - 2)[:, 0]
    return out
