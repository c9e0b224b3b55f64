# Not split (645 lines): eos/hrgbag.py SOURCES hashes this file for the EOS table cache; code moved out would escape it.
"""Ideal quantum gases of one species (density(), peso() of SPheRIO) and the hadron resonance gas (HRG).

One species of mass m, degeneracy g and statistics eps (+1 Bose, -1 Fermi, 0 Boltzmann) at temperature T and
chemical potential mu, f(E) = 1/(exp((E - mu)/T) - eps), E = sqrt(p^2 + m^2), z_k = eps^(k+1) e^(k mu/T)
(PHYSICS.md 3.1)::

    n = g/(2 pi^2) int_0^inf p^2 f dp       = g/(2 pi^2) sum_k z_k m^2 T/k K_2(k m/T)
    P = g/(2 pi^2) int_0^inf p^4/(3E) f dp  = g/(2 pi^2) sum_k z_k m^2 T^2/k^2 K_2(k m/T)
    e = g/(2 pi^2) int_0^inf p^2 E f dp     = g/(2 pi^2) sum_k z_k [3 m^2 T^2/k^2 K_2(k m/T) + m^3 T/k K_1(k m/T)]
    s = (e + P - mu n)/T

in natural units, divided by (hbar c)^3 (``units.HBARC3``) for fm^-3 and GeV/fm^3. Boltzmann is the k = 1 term
alone (P = nT exactly). Massless gases at mu = 0 use the closed forms of PHYSICS.md 3.2 (P = g pi^2 T^4/90, times
7/8 for fermions; e = 3P; n = g zeta(3) T^3/pi^2, times 3/4 for fermions).

Method, per point, in y = m/T, nu = mu/T, x = y - nu = (m - mu)/T:

* **Bessel series** when N(x) <= N_MAX = 64 terms suffice, i.e. x >= 0.56. e^x K_nu(x) decreases with x, so term k
  over term 1 is below r^(k-1), r = e^-x, and the tail after N terms is below r^N/(1 - r):
  N(x) = ceil(log(TOL_SERIES (1 - r))/log r), TOL_SERIES = 1e-15 (:func:`n_terms`). K_0, K_1 come from scipy
  ``k0e``/``k1e`` (K_2 = K_0 + 2 K_1/z), evaluated once per distinct temperature and term: on a (T, mu) grid the
  series costs about 25 ns per point and term, 130 ns where every point has its own T (the quadrature below costs
  5-15 us per point, hence N_MAX).
* **Quadrature** otherwise (bosons close to condensation, pions above T ~ 0.25 GeV, mu > m - 0.56 T for fermions):
  composite Gauss-Legendre, N_GL = 10 nodes per panel, in q = p/T up to E - max(mu, m) = Q_REACH T = 45 T. Panels
  double in length from q = 0, the first being half the distance of the nearest singularity on the imaginary axis
  (branch points of E at +-iy, the Bose pole at +-i sqrt(y^2 - nu^2), the pole q = nu of a massless boson), and are
  at most C_CAP = 0.6 times the height above the real axis of the first pole off that axis, E = mu + i c T
  (c = pi Fermi, 2 pi Bose). (E - mu)/T is formed as q^2/(E + y) + x, free of cancellation near condensation.
  Fermions with mu > m are split at the Fermi surface (Sommerfeld): f = theta(q_F - q) + sgn(q - q_F)/(e^|E-mu|/T + 1),
  q_F = sqrt(nu^2 - y^2), the Fermi sea in closed form (Gauss-Legendre when q_F < y), the rest on panels doubling
  away from q_F, capped as above unless x < X_NOCAP = -3, and doubling from 0 below q_F/2.

The switching point and every constant above were chosen by measurement: against 30-digit mpmath quadrature on
728 points, y in {0, 0.01, ..., 60}, x in [1e-9, 40] for bosons and [-60, 40] for fermions, the largest relative
error of n, P and e is 2.9e-15 where the series is used (312 points) and 4.1e-15 where the quadrature is (416).
The series with N(x) terms stays within 5e-15 wherever N(x) <= 400, so N_MAX is a cost choice, not an accuracy one.
``tests/physics/test_thermal.py`` repeats the check against scipy ``quad`` (1e-10 asserted, 8e-15 seen).

Bosons need mu < m (ValueError, Bose condensation), except the massless gas at mu = 0.
Shapes and units: T > 0 and mu [GeV] broadcast together; results have the broadcast shape; n, s [fm^-3],
P, e [GeV/fm^3].
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from scipy import special

from ..units import HBARC3
from .species import SpeciesTable, load_species
from .table import BW_WIDTHS

BOSE = 1
FERMI = -1
BOLTZMANN = 0

TOL_SERIES = 1e-15
N_MAX = 64
N_GL = 10
Q_REACH = 45.0
C_CAP = 0.6
X_NOCAP = -3.0
N_MASS = 24
CHUNK = 1 << 15

_ZETA3 = float(special.zeta(3.0))
_XGL, _WGL = np.polynomial.legendre.leggauss(N_GL)
_XGL = 0.5 * (_XGL + 1.0)
_WGL = 0.5 * _WGL
_XGL0, _WGL0 = np.polynomial.legendre.leggauss(20)
_XGL0 = 0.5 * (_XGL0 + 1.0)
_WGL0 = 0.5 * _WGL0


class Thermo(NamedTuple):
    """Thermodynamics of one ideal gas: n, s [fm^-3], P, e [GeV/fm^3], each of the broadcast shape of (T, mu)."""

    n: np.ndarray
    P: np.ndarray
    e: np.ndarray
    s: np.ndarray


class HRGThermo(NamedTuple):
    """Hadron resonance gas: P, e [GeV/fm^3]; s, n (all hadrons), nB, nS, nQ (net charge densities) [fm^-3]."""

    P: np.ndarray
    e: np.ndarray
    s: np.ndarray
    n: np.ndarray
    nB: np.ndarray
    nS: np.ndarray
    nQ: np.ndarray


# ---------------------------------------------------------------------------------------------------------------
# dimensionless kernels: nhat, Phat, ehat with n = g T^3/(2 pi^2) nhat, P = g T^4/(2 pi^2) Phat, e likewise


def n_terms(x: np.ndarray, eps: int) -> np.ndarray:
    """Number of series terms for x = (m - mu)/T (int array, same shape; a huge number where the series diverges).

    The k-th term over the first is bounded by r^(k-1), r = exp(-x) (K_nu(k z)/K_nu(z) <= exp(-(k-1) z)), so the
    tail after N terms is below r^N/(1 - r) of the first term: N = ceil(log(TOL_SERIES (1 - r))/log(r)).
    """
    x = np.asarray(x, dtype=float)
    if eps == BOLTZMANN:
        return np.ones(x.shape, dtype=np.int64)
    big = np.iinfo(np.int64).max // 2
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        n = np.ceil(np.log(TOL_SERIES * -np.expm1(-x)) / -x)
    ok = (x > 0) & np.isfinite(n)
    return np.where(ok, np.maximum(n, 1.0), float(big)).astype(np.int64)


def _series(yu: np.ndarray, inv: np.ndarray, x: np.ndarray, eps: int, massless: bool,
            nterms: np.ndarray, bw: tuple[np.ndarray, np.ndarray] | None = None
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Bessel series at points (y = yu[inv], x = y - nu) with nterms[i] terms each.

    The points are sorted by their number of terms, so that the points still summing at term k are a prefix; the
    Bessel functions of term k are evaluated once per distinct temperature (``yu``) when that is cheaper, and
    e^(-k x) is built by repeated multiplication.

    ``bw = (dy, w)``: the average over masses y_j = yu + dy[j] (dy (nodes, yu.size) >= 0) with weights w (nodes,) at
    the same nu. Term k of mass j is e^(-k x) times e^(-k dy_j) A_k(y_j), so the average is taken over the Bessel
    factors of each distinct temperature before the points are summed (nterms must be those of the lightest mass).
    """
    npt = x.size
    if npt == 0:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    order = np.argsort(-nterms.astype(np.int16), kind="stable")  # radix sort: nterms <= N_MAX
    counts = np.bincount(nterms, minlength=2)  # counts[k]: points with exactly k terms
    active = npt - np.concatenate(([0], np.cumsum(counts)))  # active[k]: points with more than k terms
    xs = x[order]
    invs = inv[order]
    r = np.exp(-xs)
    if eps == FERMI:
        r = -r  # eps^(k+1) e^(-k x) = r^k for fermions after this, with the overall sign fixed below
    c = np.ones(npt)
    s1 = np.zeros(npt)  # sum_k c_k A_k/k,   A_k = y^2 K_2(k y) e^(k y)
    s2 = np.zeros(npt)  # sum_k c_k A_k/k^2
    s3 = np.zeros(npt)  # sum_k c_k B_k/k,   B_k = y^3 K_1(k y) e^(k y)
    ys = yu[invs] if not massless and bw is None else None
    Y = yu[None, :] + bw[0] if bw is not None else None
    if bw is not None:  # tmax[u]: the terms the points of temperature u need; term k evaluates those with tmax >= k
        tmax = np.zeros(yu.size, dtype=np.int64)
        np.maximum.at(tmax, inv, nterms)
        fbar, gbar = np.zeros(yu.size), np.zeros(yu.size)
    for k in range(1, int(nterms.max()) + 1):
        na = int(active[k - 1])
        ck = c[:na]
        ck *= r[:na]
        if massless:  # y^2 K_2(k y) e^(k y) -> 2/k^2, y^3 K_1 -> 0
            s1[:na] += ck * (2.0 / k**3)
            s2[:na] += ck * (2.0 / k**4)
            continue
        if Y is not None:
            assert bw is not None
            u = np.flatnonzero(tmax >= k)
            Yu = Y[:, u]
            f = bw[1][:, None] * np.exp(-k * bw[0][:, u])
            k1 = special.k1e(k * Yu)
            fbar[u] = (f * Yu * (Yu * special.k0e(k * Yu) + 2.0 * k1 / k)).sum(axis=0)
            gbar[u] = (f * Yu**3 * k1).sum(axis=0)
            iv = invs[:na]
            a, b = fbar[iv], gbar[iv]
        elif na < yu.size:
            assert ys is not None  # massless continued above
            y = ys[:na]
            z = k * y
            k1 = special.k1e(z)
            a = y * (y * special.k0e(z) + 2.0 * k1 / k)
            b = y**3 * k1
        else:
            k1 = special.k1e(k * yu)
            iv = invs[:na]
            a = (yu * (yu * special.k0e(k * yu) + 2.0 * k1 / k))[iv]
            b = (yu**3 * k1)[iv]
        ca = ck * a
        s1[:na] += ca * (1.0 / k)
        s2[:na] += ca * (1.0 / k**2)
        s3[:na] += ck * b * (1.0 / k)
    sign = -1.0 if eps == FERMI else 1.0
    out = []
    for v in (s1, s2, 3.0 * s2 + s3):
        res = np.empty(npt)
        res[order] = sign * v
        out.append(res)
    return out[0], out[1], out[2]


def _sum3(q: np.ndarray, wq: np.ndarray, y: np.ndarray, nu: np.ndarray, eps: int, sign: float,
          split: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """sign * sum over nodes of wq q^2 f times (1, q^2/(3E), E): nhat, Phat, ehat; q, wq (npt, nodes), y, nu (npt,).

    (E - mu)/T is formed as q^2/(E + y) + (y - nu), without cancellation near condensation. With ``split`` (Fermi
    surface), f -> 1/(e^|E - mu|/T + 1). Done in chunks of points so that the temporaries stay in cache.
    """
    npt, nodes = q.shape
    out = np.empty((3, npt))
    step = max(1, CHUNK // max(nodes, 1))
    for i0 in range(0, npt, step):
        sl = slice(i0, min(npt, i0 + step))
        qq = q[sl] * q[sl]
        yy = y[sl, None]
        E = np.sqrt(qq + yy * yy)
        a = qq / np.maximum(E + yy, 1e-300) + (yy - nu[sl, None])
        if split:
            f = 1.0 / (np.exp(np.abs(a)) + 1.0)
        elif eps == BOSE:
            f = 1.0 / np.expm1(a)  # a > 0 and a <= (m - mu)/T + Q_REACH: no overflow
        else:
            f = 1.0 / (np.exp(a) + 1.0)
        g = wq[sl] * qq * f
        out[0, sl] = g.sum(axis=1)
        out[1, sl] = np.einsum("ij,ij->i", g, qq / (3.0 * np.maximum(E, 1e-300)))
        out[2, sl] = np.einsum("ij,ij->i", g, E)
    out *= sign
    return out[0], out[1], out[2]


def _panels(c: np.ndarray, w: np.ndarray, lmax: np.ndarray, lo: np.ndarray, hi: np.ndarray, J: int,
            side: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights, shape (npt, J*N_GL), on J panels from c towards hi (side +1) or lo (-1):
    the first of length w, each next twice as long up to lmax; panels beyond lo/hi are clipped to zero length."""
    lengths = np.minimum(w[:, None] * 2.0 ** np.arange(J), lmax[:, None])
    off = np.concatenate((np.zeros((len(c), 1)), np.cumsum(lengths, axis=1)), axis=1)
    b = np.minimum(c[:, None] + off, hi[:, None]) if side > 0 else np.maximum(c[:, None] - off, lo[:, None])[:, ::-1]
    L = np.diff(b, axis=1)
    q = b[:, :-1, None] + L[:, :, None] * _XGL
    wq = L[:, :, None] * _WGL
    return q.reshape(len(c), -1), wq.reshape(len(c), -1)


def _npanels(span: np.ndarray, w: np.ndarray, lmax: np.ndarray) -> np.ndarray:
    """Number of panels of :func:`_panels` that cover ``span`` (>= 0; lmax may be inf)."""
    span = np.maximum(span, 0.0)
    jd = np.ceil(np.log2(np.maximum(lmax / w, 1.0)))  # doubling panels before the cap (inf without cap)
    sd = w * (2.0 ** np.minimum(jd, 1000.0) - 1.0)
    capped = span > sd
    j = np.ceil(np.log2(span / w + 1.0))
    j[capped] = jd[capped] + np.ceil((span[capped] - sd[capped]) / lmax[capped])
    return np.clip(j, 1, 400).astype(np.int64)


def _lmax(y: np.ndarray, nu: np.ndarray, eps: int) -> np.ndarray:
    """Longest panel: C_CAP times the distance from the real q axis of the nearest pole of f off the imaginary axis,
    E = nu + i c with c = pi (Fermi) or 2 pi (Bose), i.e. Im sqrt(nu^2 - y^2 - c^2 + 2 i c nu)."""
    c = np.pi if eps == FERMI else 2.0 * np.pi
    return C_CAP * np.sqrt(nu * nu - y * y - c * c + 2j * c * np.abs(nu)).imag


def _origin_scale(y: np.ndarray, nu: np.ndarray, eps: int) -> np.ndarray:
    """Length of the first panel at q = 0: half the distance of the nearest singularity (branch points +-iy of E,
    Bose pole at +-i sqrt(y^2 - nu^2), or at q = nu for m = 0), at most 1."""
    d = np.where(y > 0, np.minimum(2.0, y), 2.0)
    if eps == BOSE:
        qc = np.sqrt(np.maximum(y * y - nu * nu, 0.0))
        d = np.where((y > 0) & (np.abs(nu) < y), np.minimum(d, qc), d)
        d = np.where(y == 0, np.minimum(d, np.abs(nu)), d)
    return 0.5 * d


def _quad_origin(y: np.ndarray, nu: np.ndarray, eps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quadrature on panels growing from q = 0 (bosons, non- or mildly degenerate fermions)."""
    out = [np.zeros(y.size) for _ in range(3)]
    if y.size == 0:
        return out[0], out[1], out[2]
    w = _origin_scale(y, nu, eps)
    lmax = _lmax(y, nu, eps)
    emax = np.maximum(nu, y) + Q_REACH
    hi = np.sqrt(emax * emax - y * y)
    J = _npanels(hi, w, lmax)
    zero = np.zeros_like(y)
    for j in np.unique(J):
        sel = np.flatnonzero(J == j)
        q, wq = _panels(zero[sel], w[sel], lmax[sel], zero[sel], hi[sel], int(j), +1)
        r = _sum3(q, wq, y[sel], nu[sel], eps, 1.0, False)
        for o, v in zip(out, r, strict=True):
            o[sel] = v
    return out[0], out[1], out[2]


def _fermi_sea(y: np.ndarray, qf: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """int_0^qF of q^2, q^4/(3E), q^2 E dq (the T = 0 Fermi sea), closed form where qF >= y, else Gauss-Legendre."""
    ef = np.sqrt(qf * qf + y * y)
    ys = np.where(y > 0, y, 1.0)
    ash = np.where(y > 0, y**4 * np.arcsinh(qf / ys), 0.0)
    n0 = qf**3 / 3.0
    p0 = (qf * ef * (2.0 * qf * qf - 3.0 * y * y) + 3.0 * ash) / 24.0
    e0 = (qf * ef * (2.0 * qf * qf + y * y) - ash) / 8.0
    small = qf < y
    if small.any():
        i = np.flatnonzero(small)
        q = qf[i, None] * _XGL0
        wq = qf[i, None] * _WGL0
        E = np.sqrt(q * q + y[i, None] ** 2)
        p0[i] = (wq * q**4 / (3.0 * E)).sum(axis=1)
        e0[i] = (wq * q * q * E).sum(axis=1)
    return n0, p0, e0


def _quad_fermi(y: np.ndarray, nu: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Degenerate fermions (nu > y): the Fermi sea in closed form plus the smeared step, on panels doubling away from
    q_F on both sides (first length w = min(nu/q_F, nu/2)); below q_F/2, panels doubling from q = 0 instead."""
    qf = np.sqrt(nu * nu - y * y)
    out = list(_fermi_sea(y, qf))
    w = np.where(y > 0, np.minimum(nu / qf, 0.5 * nu), 1.0)
    # Strongly degenerate, the Fermi poles sit right above q_F, and panels doubling from q_F keep their distance;
    # closer to mu = m they move away from q_F and the panel length is capped (measured: needed for x > -3).
    nocap = np.where(y - nu < X_NOCAP, np.inf, _lmax(y, nu, FERMI))
    hi = np.sqrt((nu + Q_REACH) ** 2 - y * y)
    elo = np.maximum(nu - Q_REACH, y)
    reach = np.sqrt(elo * elo - y * y)  # below it 1/(e^(nu - E) + 1) < e^-45
    lo = np.maximum(reach, 0.5 * qf)
    hi0 = np.where(reach < 0.5 * qf, 0.5 * qf, 0.0)
    w0 = _origin_scale(y, nu, FERMI)
    zero = np.zeros_like(y)
    J = np.maximum(_npanels(hi - qf, w, nocap), _npanels(qf - lo, w, nocap))
    J = np.maximum(J, _npanels(hi0, w0, nocap))
    for j in np.unique(J):
        sel = np.flatnonzero(J == j)
        jj = int(j)
        parts = (
            (*_panels(qf[sel], w[sel], nocap[sel], lo[sel], hi[sel], jj, +1), 1.0),
            (*_panels(qf[sel], w[sel], nocap[sel], lo[sel], hi[sel], jj, -1), -1.0),
            (*_panels(zero[sel], w0[sel], nocap[sel], zero[sel], hi0[sel], jj, +1), -1.0),
        )
        for q, wq, sign in parts:
            r = _sum3(q, wq, y[sel], nu[sel], FERMI, sign, True)
            for o, v in zip(out, r, strict=True):
                o[sel] += v
    return out[0], out[1], out[2]


def _reduced(yu: np.ndarray, inv: np.ndarray, nu: np.ndarray, eps: int,
             massless: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """nhat, Phat, ehat at flat points (y = yu[inv], nu), choosing closed form, series or quadrature per point."""
    y = yu[inv]
    x = y - nu
    nt = n_terms(x, eps)
    use_series = nt <= N_MAX
    nh = np.empty(nu.size)
    ph = np.empty(nu.size)
    eh = np.empty(nu.size)
    if massless and eps != BOLTZMANN:
        closed = nu == 0.0
        if closed.any():
            c = 1.0 if eps == BOSE else 0.875
            nh[closed] = 2.0 * _ZETA3 * (1.0 if eps == BOSE else 0.75)
            ph[closed] = c * np.pi**4 / 45.0
            eh[closed] = 3.0 * c * np.pi**4 / 45.0
        use_series &= ~closed
    else:
        closed = np.zeros(nu.size, dtype=bool)
    if use_series.all():
        return _series(yu, inv, x, eps, massless, nt)
    i = np.flatnonzero(use_series)
    nh[i], ph[i], eh[i] = _series(yu, inv[i], x[i], eps, massless, nt[i])
    rest = ~use_series & ~closed
    if eps == FERMI:
        degenerate = rest & (nu > y)
        i = np.flatnonzero(degenerate)
        nh[i], ph[i], eh[i] = _quad_fermi(y[i], nu[i])
        rest &= ~degenerate
    i = np.flatnonzero(rest)
    nh[i], ph[i], eh[i] = _quad_origin(y[i], nu[i], eps)
    return nh, ph, eh


def _reduced_bw(masses: np.ndarray, weights: np.ndarray, Tu: np.ndarray, inv: np.ndarray, nu: np.ndarray,
                eps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """sum_j weights[j] (nhat, Phat, ehat) of mass masses[j] (> 0, one species over its Breit-Wigner nodes) at flat
    points (T = Tu[inv], nu): one series for all masses where the lightest needs at most N_MAX terms (the average
    inside :func:`_series`), mass by mass (:func:`_reduced`) at the other points."""
    m0 = float(masses.min())
    y0 = m0 / Tu
    x = y0[inv] - nu
    nt = n_terms(x, eps)
    ser = np.flatnonzero(nt <= N_MAX)
    out = [np.zeros(nu.size) for _ in range(3)]
    dy = (masses[:, None] - m0) / Tu[None, :]
    for o, v in zip(out, _series(y0, inv[ser], x[ser], eps, False, nt[ser], bw=(dy, weights)), strict=True):
        o[ser] = v
    rest = np.flatnonzero(nt > N_MAX)
    if rest.size:
        for m, w in zip(masses, weights, strict=True):
            for o, v in zip(out, _reduced(m / Tu, inv[rest], nu[rest], eps, False), strict=True):
                o[rest] += w * v
    return out[0], out[1], out[2]


# ---------------------------------------------------------------------------------------------------------------
# public API


def _check_species(m: float, g: float, stat: int) -> None:
    if not (np.isfinite(m) and m >= 0):
        raise ValueError(f"mass must be finite and >= 0, got {m}")
    if not (np.isfinite(g) and g > 0):
        raise ValueError(f"degeneracy must be > 0, got {g}")
    if stat not in (BOSE, FERMI, BOLTZMANN):
        raise ValueError(f"stat must be +1 (Bose), -1 (Fermi) or 0 (Boltzmann), got {stat}")


def _check_points(T: np.ndarray, mu: np.ndarray, m: float, stat: int, what: str = "") -> None:
    if not np.all(np.isfinite(T) & (T > 0)):
        raise ValueError("temperature must be finite and > 0 [GeV]")
    if not np.all(np.isfinite(mu)):
        raise ValueError("chemical potential must be finite [GeV]")
    if stat == BOSE:
        bad = (mu > m) | ((mu == m) & (m > 0))
        if np.any(bad):
            raise ValueError(f"Bose condensation: mu >= m for a boson{what} (m = {m} GeV, largest mu = "
                             f"{float(np.max(mu))} GeV); the ideal Bose gas needs mu < m")


def ideal_gas(m: float, g: float, stat: int, T: ArrayLike, mu: ArrayLike = 0.0) -> Thermo:
    """density() / peso() of SPheRIO: n, P, e, s of an ideal gas of one species.

    m [GeV] (>= 0), g (degeneracy), stat (+1 Bose, -1 Fermi, 0 Boltzmann) are scalars; T > 0 and mu [GeV] are
    arrays that broadcast together. Returns :class:`Thermo` (n, s in fm^-3; P, e in GeV/fm^3) of the broadcast
    shape. Bosons need mu < m (ValueError: Bose condensation), except m = mu = 0. The method (series, quadrature or
    closed form) and its accuracy are in the module docstring.
    """
    m, g, stat = float(m), float(g), int(stat)
    _check_species(m, g, stat)
    Tb, mub = np.broadcast_arrays(np.asarray(T, dtype=float), np.asarray(mu, dtype=float))
    _check_points(Tb, mub, m, stat)
    shape = Tb.shape
    Tf, muf = Tb.ravel(), mub.ravel()
    Tu, inv = np.unique(Tf, return_inverse=True)
    nh, ph, eh = _reduced(m / Tu, inv.ravel(), muf / Tf, stat, m == 0.0)
    c = g / (2.0 * np.pi**2 * HBARC3)
    T3 = Tf**3
    n = c * T3 * nh
    P = c * T3 * Tf * ph
    e = c * T3 * Tf * eh
    s = (e + P - muf * n) / Tf
    return Thermo(*(a.reshape(shape) for a in (n, P, e, s)))


def ideal_gases(m: ArrayLike, g: ArrayLike, stat: ArrayLike, T: ArrayLike, mu: ArrayLike) -> Thermo:
    """:func:`ideal_gas` of R species at P points at once: m [GeV], g, stat (R,); T (P,) > 0 [GeV]; mu (P, R) [GeV],
    species r at point p having mu[p, r]. Returns :class:`Thermo` of (P, R) arrays, equal to ideal_gas column by
    column (the same series, quadrature and closed forms per point; one pass per statistics instead of one call per
    species)."""
    m, g, stat = (np.asarray(a).ravel() for a in (m, g, stat))
    T = np.asarray(T, dtype=float).ravel()
    mu = np.asarray(mu, dtype=float).reshape(T.size, m.size)
    out = [np.empty((T.size, m.size)) for _ in range(4)]
    for eps in (BOSE, FERMI, BOLTZMANN):
        cols = np.flatnonzero((stat == eps) & (m > 0.0))
        if cols.size == 0:
            continue
        for c in cols:
            _check_species(float(m[c]), float(g[c]), eps)
            _check_points(T, mu[:, c], float(m[c]), eps)
        y = (m[cols][None, :] / T[:, None]).ravel()
        yu, inv = np.unique(y, return_inverse=True)
        mub = mu[:, cols]
        nh, ph, eh = (a.reshape(T.size, cols.size) for a in
                      _reduced(yu, inv.ravel(), (mub / T[:, None]).ravel(), eps, False))
        c = g[cols][None, :] / (2.0 * np.pi**2 * HBARC3)
        T1 = T[:, None]
        n, P, e = c * T1**3 * nh, c * T1**4 * ph, c * T1**4 * eh
        for a, v in zip(out, (n, P, e, (e + P - mub * n) / T1), strict=True):
            a[:, cols] = v
    for c in np.flatnonzero(m <= 0.0):  # massless species: ideal_gas's closed forms
        th = ideal_gas(float(m[c]), float(g[c]), int(stat[c]), T, mu[:, c])
        for a, v in zip(out, th, strict=True):
            a[:, c] = v
    return Thermo(*out)


N_YIELD_MASSES = 12
"""Gauss-Legendre nodes of the Breit-Wigner average of a resonance wherever ``switch widths`` acts: the yields,
the chemical freeze-out and the hadron-gas EOS (:func:`hrg`): within 1e-4 of 24 nodes (5e-5 in the HRG's P, e, s
and densities; tests/unit/emission/test_setevg_widths.py)."""


@functools.lru_cache(maxsize=4096)
def bw_nodes(m0: float, width: float, threshold: float, n: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Breit-Wigner masses and normalised weights (``n`` nodes, default N_MASS), the distribution of frzout
    (doc/physics.rst):

    P(m) ~ Gamma(m)/((m - m0)^2 + Gamma(m)^2/4), Gamma(m) = Gamma0 sqrt((m - m_min)/(m0 - m_min)) on
    [m_min, m_max] = [max(threshold, m0 - 4 Gamma0), m0 + 4 Gamma0]; Gauss-Legendre in phi, m = m0 + Gamma0/2 tan phi.
    """
    mmin, mmax = max(threshold, m0 - BW_WIDTHS * width), m0 + BW_WIDTHS * width
    a, b = np.arctan(2.0 * (mmin - m0) / width), np.arctan(2.0 * (mmax - m0) / width)
    x, w = np.polynomial.legendre.leggauss(n or N_MASS)
    t = 0.5 * (x + 1.0)
    phi = a + (b - a) * t * t  # phi - a = (b - a) t^2 makes sqrt(m - m_min) smooth in t
    m = m0 + 0.5 * width * np.tan(phi)
    gam = width * np.sqrt(np.maximum(m - mmin, 0.0) / (m0 - mmin))
    d2 = (m - m0) ** 2
    wt = w * t * gam / (d2 + 0.25 * gam * gam) * (d2 + 0.25 * width * width)
    m.flags.writeable = False  # cached: shared by every caller
    wt = wt / wt.sum()
    wt.flags.writeable = False
    return m, wt


@functools.lru_cache(maxsize=32)
def _groups(tab: SpeciesTable, widths: bool, use_b: bool, use_s: bool,
            use_q: bool) -> tuple[tuple[tuple, tuple[float, ...]], ...]:
    """The species of :func:`hrg` that are computed once: (key, (g, g B, g S, g Q) summed over the species of the
    key), key = (mass, width or 0, threshold or 0, stat, B, S, Q), a charge set to 0 where its chemical potential is
    0 everywhere (``use_b``, ...), in table order. Cached per table (tables are immutable)."""
    groups: dict[tuple, list[float]] = {}
    for i in np.flatnonzero(tab.hadron):
        wid = float(tab.width[i]) if widths and tab.width[i] > 0 and tab.threshold[i] < tab.mass[i] else 0.0
        key = (float(tab.mass[i]), wid, float(tab.threshold[i]) if wid else 0.0, int(tab.stat[i]),
               int(tab.B[i]) * use_b, int(tab.S[i]) * use_s, int(tab.Q[i]) * use_q)
        deg = groups.setdefault(key, [0.0, 0.0, 0.0, 0.0])
        g = float(tab.g[i])
        deg[0] += g
        deg[1] += g * tab.B[i]
        deg[2] += g * tab.S[i]
        deg[3] += g * tab.Q[i]
    return tuple((key, tuple(deg)) for key, deg in groups.items())


STACK = 1 << 18
"""Points times species groups up to which :func:`hrg` computes all groups at once (:func:`_sums_stacked`): the
solvers of the excluded-volume and strangeness-neutral gases call it at one to a few hundred points, where one
Python pass per group (:func:`_sums_by_group`, used for larger calls such as a table's grid) costs more than the
physics."""


def _sums_by_group(groups: tuple[tuple[tuple, tuple[float, ...]], ...], Tf: np.ndarray, mus: np.ndarray,
                   Tu: np.ndarray, inv: np.ndarray) -> np.ndarray:
    """The dimensionless sums of :func:`hrg` (7, points) over ``groups`` (:func:`_groups`), group by group; ``mus``
    (3 + 1, points): muB, muS, muQ and the shift mu0 [GeV]."""
    acc = np.zeros((7, Tf.size))
    for key, (g, gB, gS, gQ) in groups:
        m0, wid, thr, stat, b, sq, q = key
        mu = b * mus[0] + sq * mus[1] + q * mus[2] + mus[3]
        nu = mu / Tf
        if wid:
            masses, weights = bw_nodes(m0, wid, thr, N_YIELD_MASSES)
            _check_points(Tf, mu, float(masses.min()), stat, f" in the hadron gas (mass {m0} GeV)")
            nh, ph, eh = _reduced_bw(masses, weights, Tu, inv, nu, stat)
        else:
            _check_points(Tf, mu, m0, stat, f" in the hadron gas (mass {m0} GeV)")
            nh, ph, eh = _reduced(m0 / Tu, inv, nu, stat, m0 == 0.0)
        acc[0] += g * ph
        acc[1] += g * eh
        acc[2] += g * (eh + ph - nu * nh)
        acc[3] += g * nh
        for row, gc in ((4, gB), (5, gS), (6, gQ)):
            if gc:
                acc[row] += gc * nh
    return acc


def _sums_stacked(groups: tuple[tuple[tuple, tuple[float, ...]], ...], Tf: np.ndarray, mus: np.ndarray,
                  Tu: np.ndarray, inv: np.ndarray) -> np.ndarray:
    """:func:`_sums_by_group` with the groups as rows of (groups, points) arrays: the pole-mass groups of one
    statistics in one :func:`_reduced` call, the checks and sums vectorised. Each point of each group is computed as
    there and the groups are added in the same order (``np.add.accumulate`` adds row after row), so the result is
    the same to the last bit (tests/unit/hadrons/test_hrg_stacked.py)."""
    keys = [key for key, _ in groups]
    ng, npt = len(keys), Tf.size
    m0 = np.array([key[0] for key in keys])
    wid = np.array([key[1] for key in keys])
    stat = np.array([key[3] for key in keys])
    charge = np.array([key[4:7] for key in keys], dtype=float)
    mu = charge[:, 0:1] * mus[0] + charge[:, 1:2] * mus[1] + charge[:, 2:3] * mus[2] + mus[3]
    lightest = np.array([bw_nodes(key[0], key[1], key[2], N_YIELD_MASSES)[0].min() if key[1] else key[0]
                         for key in keys])[:, None]
    bad = ~np.isfinite(mu) | ((stat == BOSE)[:, None] & ((mu > lightest) | ((mu == lightest) & (lightest > 0))))
    if bad.any():  # the first group in order that fails, with its message
        r = int(np.flatnonzero(bad.any(axis=1))[0])
        _check_points(Tf, mu[r], float(lightest[r, 0]), int(stat[r]), f" in the hadron gas (mass {m0[r]} GeV)")
    nu = mu / Tf
    nh, ph, eh = np.empty((ng, npt)), np.empty((ng, npt)), np.empty((ng, npt))
    for eps in (BOSE, FERMI, BOLTZMANN):
        rows = np.flatnonzero((stat == eps) & (wid == 0.0) & (m0 > 0.0))
        if rows.size:
            yu = (m0[rows, None] / Tu).ravel()
            where = (inv + Tu.size * np.arange(rows.size)[:, None]).ravel()
            got = _reduced(yu, where, nu[rows].ravel(), eps, False)
            for out, v in zip((nh, ph, eh), got, strict=True):
                out[rows] = v.reshape(rows.size, npt)
    for j in np.flatnonzero((wid > 0.0) | (m0 == 0.0)):  # the Breit-Wigner and massless groups, one by one
        key = keys[j]
        if key[1]:
            masses, weights = bw_nodes(key[0], key[1], key[2], N_YIELD_MASSES)
            got = _reduced_bw(masses, weights, Tu, inv, nu[j], key[3])
        else:
            got = _reduced(key[0] / Tu, inv, nu[j], key[3], True)
        nh[j], ph[j], eh[j] = got
    g = np.array([deg for _, deg in groups]).T[:, :, None]  # (4, groups, 1): g, g B, g S, g Q
    terms = (g[0] * ph, g[0] * eh, g[0] * (eh + ph - nu * nh), g[0] * nh, g[1] * nh, g[2] * nh, g[3] * nh)
    return np.array([np.add.accumulate(t, axis=0)[-1] for t in terms])


def hrg(T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0, muQ: ArrayLike = 0.0, *,
        table: SpeciesTable | None = None, widths: bool = False, mu0: ArrayLike = 0.0) -> HRGThermo:
    """Hadron resonance gas: ideal gases of all hadrons of ``table`` (default :func:`load_species`), photon excluded.

    Species i has mu_i = B_i muB + S_i muS + Q_i muQ; P = sum_i P_i, e = sum_i e_i, s = sum_i s_i, n = sum_i n_i,
    nB = sum_i B_i n_i (likewise nS, nQ). T > 0 and the mu's [GeV] broadcast together; results (:class:`HRGThermo`,
    GeV/fm^3 and fm^-3) have the broadcast shape.

    ``mu0`` [GeV] (broadcasting with the others) is added to every species, mu_i = B_i muB + S_i muS + Q_i muQ + mu0:
    the shift mu0 = -v P of the excluded-volume gas (:mod:`.excluded`).

    ``widths=False`` (default) uses pole masses. ``widths=True`` (``switch widths``) averages each resonance of
    nonzero width (and threshold below its pole mass) over the Breit-Wigner mass distribution of frzout
    (:func:`bw_nodes` with N_YIELD_MASSES nodes, as the yields; 24 nodes are within 1e-7 of scipy quad for rho,
    omega, f0(980), f1(1285), Delta(1232), N(1440), Lambda(1520), h1'(1380)). The average is taken inside one
    Bessel series per resonance (:func:`_reduced_bw`): on a (T, mu_B) grid it costs about 5 times the pole masses,
    N_YIELD_MASSES times at points that each have their own T.

    Species with the same mass, statistics and the charges that matter (B only where some muB != 0, likewise S, Q)
    are computed once with their degeneracies added. On a 300 x 334 (T, muB) grid this takes about 2 s. Up to
    :data:`STACK` points times groups, the groups are computed side by side (:func:`_sums_stacked`, the same bits):
    1.3 ms at one point instead of 31 ms, 4.4 instead of 48 at ten, 16 instead of 62 at a hundred (2-core machine),
    which is where the solvers of ieos 01/02 (:mod:`.excluded`, :mod:`..eos.hrgbag`) call it.
    """
    tab = load_species() if table is None else table
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (T, muB, muS, muQ, mu0)))
    shape = arrays[0].shape
    Tf, mB, mS, mQ, mZ = (a.ravel() for a in arrays)
    if not np.all(np.isfinite(Tf) & (Tf > 0)):
        raise ValueError("temperature must be finite and > 0 [GeV]")
    Tu, inv = np.unique(Tf, return_inverse=True)
    inv = inv.ravel()
    groups = _groups(tab, widths, *(bool(np.any(a != 0)) for a in (mB, mS, mQ)))
    # dimensionless sums, times T^3 or T^4/(2 pi^2 (hbar c)^3) at the end: P, e, s, n, nB, nS, nQ
    sums = _sums_stacked if len(groups) * Tf.size <= STACK else _sums_by_group
    acc = sums(groups, Tf, np.array([mB, mS, mQ, mZ]), Tu, inv)
    c = 1.0 / (2.0 * np.pi**2 * HBARC3)
    T3 = c * Tf**3
    acc[:2] *= T3 * Tf
    acc[2:] *= T3
    out = list(acc)
    return HRGThermo(*(a.reshape(shape) for a in out))
