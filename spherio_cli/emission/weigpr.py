"""Cooper-Frye yields of one hadron species per freeze-out element: weigpr() and peso() of SPheRIO.

An element has dSigma_mu (covariant, Milne components (tau, x, y, eta) [fm^3, fm^3, fm^3, fm^4]), flow u^mu
(contravariant, (u^tau, u^x, u^y, u^eta) [1, 1, 1, fm^-1]) and T [GeV]; the species has mass m [GeV], degeneracy g,
statistics stat (+1 Bose, -1 Fermi, 0 Boltzmann) and chemical potential mu [GeV]. With f(E) = 1/(e^((E - mu)/T) -
stat) in the fluid rest frame (PHYSICS.md 2.1) ::

    N_all = g/(2 pi)^3 int d^3p/E (p.dSigma) f          = (u.dSigma) n_eq(T, mu)                 (number_all)
    N_pos = g/(2 pi)^3 int d^3p/E max(0, p.dSigma) f                                              (number_positive)

divided by (hbar c)^3 (``units.HBARC3``; n_eq from :func:`~spherio_cli.hadrons.thermal.ideal_gas`, fm^-3), so both
are pure numbers. N_pos is what a sampler that rejects p.dSigma < 0 produces (PHYSICS.md 2.2 and 6).

**Rest-frame reduction** (derived here). In the rest frame dSigma_mu = (A, -B_vec) with A = u.dSigma and
|B|^2 = A^2 - dSigma.dSigma (Milne metric diag(1, -1, -1, -tau^2), so dSigma.dSigma = S_tau^2 - S_x^2 - S_y^2 -
S_eta^2/tau^2). With D = |B|^2 - A^2 = -dSigma.dSigma, a = E A, b = p |B| and c = cos(p, B_vec)::

    int_-1^1 max(0, a - b c) dc = 2 max(a, 0)          if b <= |a|
                                = (a + b)^2/(2 b)       otherwise,

and (a + b)^2/(2b) - 2a = (b - a)^2/(2b), so that, with alpha = |A| (the sign of A only decides the first term)::

    N_pos = max(A, 0) n_eq + C,   C = g/(4 pi^2) int_E*^inf f(E) (p |B| - E alpha)^2/(2 |B|) dE,

E* = m |B|/sqrt(D) the energy where p/E = alpha/|B|. C = 0 when D <= 0 (a time-like or light-like normal: no
momentum has p.dSigma < 0 if A > 0), hence N_pos = N_all exactly there, and N_pos >= N_all always (C >= 0,
max(A, 0) >= A). N_pos - N_all is the negative contribution that Cooper-Frye keeps and samplers drop. Massless,
C = n_eq D^2/(4 |B| (|B| + alpha)^2) in closed form. Massive, with p = m sinh(chi), E = m cosh(chi), tanh(chi*) =
alpha/|B| and s = chi - chi* (p |B| - E alpha = m sqrt(D) sinh s)::

    C = g m^3 sqrt(D)/(8 pi^2 |B|) int_0^inf f(E(s)) sinh^2(s) (alpha cosh s + |B| sinh s) ds,
    E(s) = m (|B| cosh s + alpha sinh s)/sqrt(D),

an entire integrand (no branch point at E = m), integrated by composite Gauss-Legendre (N_GL nodes per panel) in s
between edges placed in t = (E - E*)/T: the grid T_GRID (0 to Q_REACH = 55, panels 0.5 to 9 wide: f falls by
e^-55), shifted to the Fermi surface t_F = (mu - E*)/T where a fermion is degenerate (t_F > 0) with T_GRID_BELOW
under it, a geometric grading t = x*(2^j - 1) below t = 0.5 for bosons close to condensation (the pole of f at
t = -x*, x* = (E* - mu)/T), and edges E = E* 2^j so that no panel spans more than a factor 2 in E (light species,
m << T, where E(s) grows exponentially in s). Measured on 936 cases, m/T in [1e-3, 60], alpha/|B| in [0, 0.999],
Bose mu/m up to 0.999, Fermi (mu - m)/T up to 30, Boltzmann: N_GL = 12 agrees with N_GL = 24 to 2e-14 (N_GL = 10:
3e-14, 8: 2e-11) and with scipy ``quad`` of the E-integral to 2.5e-12, quad's own accuracy there
(``tests/unit/emission/test_weigpr.py`` asserts 1e-10 on a subset).

**2+1D surfaces** (``surface.dim == 2``): the element stands for the whole eta_s axis and its nu (snfz) and dSigma
are per unit eta_s; for a boost-invariant surface the yield integrated over eta_s at fixed rapidity y is the yield
per unit eta_s, so :func:`weigpr` and :func:`peso` give dN/dy (the same at every y). In 3+1D they give N.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy import special

from ..hadrons.thermal import BOLTZMANN, BOSE, FERMI, ideal_gas
from ..state import FreezeoutSurface
from ..units import HBARC3

N_GL = 12
Q_REACH = 55.0
T_GRID = np.array([0.0, 0.5, 1.25, 2.25, 3.5, 5.0, 7.0, 9.5, 12.5, 16.0, 20.0, 25.0, 31.0, 38.0, 46.0, Q_REACH])
T_GRID_BELOW = np.array([0.5, 1.25, 2.25, 3.5, 5.0, 7.0, 9.5, 12.5, 16.0, 20.0, 25.0, 31.0, 38.0, 46.0])
BOSE_GRADING = 0.5
U_NORM_TOL = 1e-6
CHUNK = 2048

_XGL, _WGL = np.polynomial.legendre.leggauss(N_GL)
_XGL = 0.5 * (_XGL + 1.0)
_WGL = 0.5 * _WGL


def number_all(dsigma_u: ArrayLike, T: ArrayLike, m: float, g: float, stat: int, mu: ArrayLike = 0.0) -> np.ndarray:
    """Cooper-Frye number keeping the negative contributions: N = (u.dSigma) n_eq(T, mu) (PHYSICS.md 2.1).

    dsigma_u = u^mu dSigma_mu [fm^3], T > 0 and mu [GeV] broadcast together; m [GeV], g, stat (+1 Bose, -1 Fermi,
    0 Boltzmann) as in :func:`~spherio_cli.hadrons.thermal.ideal_gas`. Returns the broadcast shape (pure numbers).
    """
    dsigma_u = np.asarray(dsigma_u, dtype=float)
    return dsigma_u * ideal_gas(m, g, stat, T, mu).n


def rest_frame(dsigma: ArrayLike, u: ArrayLike, tau: ArrayLike = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """(A, D) of elements: A = u^mu dSigma_mu and D = -dSigma.dSigma = |B|^2 - A^2 [fm^6] (module docstring).

    dsigma (..., 4) covariant and u (..., 4) contravariant Milne components (tau, x, y, eta), tau [fm] broadcasting
    with the leading shape (tau = 1 makes them Cartesian (t, x, y, z)). ValueError if u.u differs from 1 by more than
    U_NORM_TOL.
    """
    ds = np.asarray(dsigma, dtype=float)
    uu = np.asarray(u, dtype=float)
    if ds.shape[-1:] != (4,) or uu.shape[-1:] != (4,):
        raise ValueError(f"dsigma and u need 4 components in their last axis, got {ds.shape} and {uu.shape}")
    tau = np.asarray(tau, dtype=float)
    if not np.all(np.isfinite(tau) & (tau > 0)):
        raise ValueError("tau must be finite and > 0 [fm]")
    t2 = tau * tau
    norm = uu[..., 0] ** 2 - uu[..., 1] ** 2 - uu[..., 2] ** 2 - t2 * uu[..., 3] ** 2
    if not np.all(np.abs(norm - 1.0) <= U_NORM_TOL):
        raise ValueError(f"u^mu must be a unit time-like vector (u.u = 1); worst u.u = {float(np.max(np.abs(norm)))}")
    A = np.einsum("...i,...i->...", ds, uu)
    D = ds[..., 1] ** 2 + ds[..., 2] ** 2 + ds[..., 3] ** 2 / t2 - ds[..., 0] ** 2
    return np.asarray(A), np.asarray(D)


def number_positive(dsigma: ArrayLike, u: ArrayLike, T: ArrayLike, m: float | ArrayLike, g: float, stat: int,
                    mu: ArrayLike = 0.0, tau: ArrayLike = 1.0, weights: ArrayLike | None = None) -> np.ndarray:
    """Cooper-Frye number with p.dSigma < 0 clipped: g/(2 pi)^3 int d^3p/E max(0, p.dSigma) f (module docstring).

    dsigma (..., 4): dSigma_mu covariant (tau, x, y, eta) [fm^3, fm^3, fm^3, fm^4]; u (..., 4): u^mu contravariant
    (e.g. ``FreezeoutSurface.u_contravariant``); tau [fm] (default 1: Cartesian components); T > 0, mu [GeV];
    all broadcast over the leading shape. m [GeV], g, stat as in :func:`number_all`. Returns the broadcast leading
    shape; equal to :func:`number_all` where dSigma is time-like (or null) and u.dSigma >= 0, larger elsewhere.

    With ``weights``, ``m`` is an array of masses (m > 0) and the result the weighted sum sum_k w_k N(m_k): a
    resonance averaged over its mass distribution (``switch widths``) in one pass, the space-like part tabulated
    once for the average.
    """
    masses = np.atleast_1d(np.asarray(m, dtype=float))
    wts = np.ones(1) if weights is None else np.atleast_1d(np.asarray(weights, dtype=float))
    if masses.shape != wts.shape or (weights is None and masses.size != 1):
        raise ValueError(f"number_positive: {masses.size} masses for {wts.size} weights")
    g, stat = float(g), int(stat)
    A, D = rest_frame(dsigma, u, tau)
    shape = np.broadcast_shapes(A.shape, np.shape(T), np.shape(mu))
    A, D, Tb, mub = (np.broadcast_to(a, shape).ravel() for a in (A, D, np.asarray(T, float), np.asarray(mu, float)))
    n = np.zeros(A.size)
    for mk, wk in zip(masses, wts, strict=True):
        n += wk * ideal_gas(float(mk), g, stat, Tb, mub).n
    out = np.maximum(A, 0.0) * n
    sel = np.flatnonzero(D > 0)
    if sel.size:
        alpha = np.abs(A[sel])
        Bm = np.sqrt(alpha * alpha + D[sel])
        if masses.size == 1 and masses[0] == 0.0:
            out[sel] += n[sel] * D[sel] ** 2 / (4.0 * Bm * (Bm + alpha) ** 2)
        else:
            out[sel] += _spacelike_shared(alpha, D[sel], Bm, Tb[sel], mub[sel], masses, wts, g, stat)
    return out.reshape(shape)


TABLE_NODES = 65
"""Chebyshev-Lobatto nodes in r = |A|/|B| of the table of C/|B| (max relative error 1e-10 for pions, 1e-14 for
heavier species at T = 0.135 GeV, measured against the quadrature at 3000 points)."""
MU_NODES = 13
"""Chebyshev-Lobatto nodes in mu of the table where the elements of one temperature have several chemical
potentials (partial chemical equilibrium, a baryon-rich surface). The table holds e^(-(mu - mu_mid)/T) c(r, mu):
for Boltzmann statistics that is c(r, mu_mid), exactly, and one node suffices; for Bose and Fermi it varies through
the quantum terms e^(-k (E - mu)/T), k >= 2, analytic in mu up to mu = m (Bose) or within pi T of the real axis
(Fermi). Measured on the default job's surface and on spreads of 0.2 GeV: within 3e-11 of the quadrature
(tests/unit/emission/test_weigpr.py asserts 1e-9 of the yield)."""


def _lobatto(lo: float, hi: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """n Chebyshev-Lobatto nodes on [lo, hi] (ascending) and their barycentric weights."""
    k = np.arange(n)
    x = lo + (hi - lo) * (0.5 - 0.5 * np.cos(np.pi * k / (n - 1)))
    w = np.where(k % 2 == 0, 1.0, -1.0)
    w[0] *= 0.5
    w[-1] *= 0.5
    return x, w


def _basis(x: np.ndarray, nodes: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(x.size, nodes.size): the barycentric interpolation weights of the points x on ``nodes`` (a point on a node
    takes that node's value)."""
    d = x[:, None] - nodes[None, :]
    on = d == 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        q = w / d
    hit = on.any(axis=1)
    q[hit] = on[hit]
    return q / q.sum(axis=1, keepdims=True)


_R_LAST: tuple[np.ndarray, np.ndarray] | None = None
"""The last (r of the elements, their basis on the table's r nodes): every species of a surface has its elements at
the same r = |A|/|B| (the flow and the normal), so setevg()'s 300-odd species compute the basis once. Kept only up
to R_KEEP entries."""
R_KEEP = 1 << 22
TABLE_COST = 2 * (TABLE_NODES - 1)
"""The cost of a table of one mu node, in quadratures of one element: its TABLE_NODES - 1 quadratures and the
interpolation at the elements it serves (the weight of the earlier rule, a table above 2 TABLE_NODES elements; a
table over MU_NODES nodes counts MU_NODES times as much)."""


def _r_basis(x: np.ndarray) -> np.ndarray:
    """:func:`_basis` of the points x on the ``TABLE_NODES`` r nodes, from :data:`_R_LAST` when x is the last x."""
    global _R_LAST
    last = _R_LAST  # one read: another thread may replace it
    if last is not None and last[0].shape == x.shape and np.array_equal(last[0], x):
        return last[1]
    basis = _basis(x, *_lobatto(0.0, 1.0, TABLE_NODES))
    basis.flags.writeable = False  # shared by the calls that find it
    _R_LAST = (x.copy(), basis) if basis.size <= R_KEEP else None
    return basis


def _spacelike_shared(alpha: np.ndarray, D: np.ndarray, Bm: np.ndarray, T: np.ndarray, mu: np.ndarray,
                      masses: np.ndarray, wts: np.ndarray, g: float, stat: int) -> np.ndarray:
    """C at space-like elements, sum_k w_k C(m_k). C is linear in dSigma, so C(A, B) = |B| c(|A|/|B|; T, mu): where
    many elements share one T (a thermal surface: all at T_f), c is tabulated once per T on ``TABLE_NODES``
    Chebyshev nodes of r in [0, 1] (c(1) = 0: a null element has no negative part) times ``MU_NODES`` in the
    elements' mu range (one where they share one mu, or the statistics is Boltzmann), the masses in one quadrature
    call, and interpolated (barycentric, in r and mu). Where that costs more (:data:`TABLE_COST`), the elements at
    the T's most common mu get a table of one mu node and the others the quadrature, or every element gets the
    quadrature (a T shared by too few)."""
    out = np.empty(alpha.size)
    nm = masses.size
    rn = _lobatto(0.0, 1.0, TABLE_NODES)[0]

    def tabled(members: np.ndarray, Tj: float, nmu: int) -> None:
        mj = mu[members]
        lo, hi = float(mj.min()), float(mj.max())
        mid = 0.5 * (lo + hi)
        mn, mw = _lobatto(lo, hi, nmu) if nmu > 1 else (np.array([mid]), np.ones(1))
        # the table (mu node, r node < 1, mass), the masses' sum, scaled by e^(-(mu - mid)/T); r = 1: c = 0
        r = np.tile(np.repeat(rn[:-1], nm), nmu)
        mus = np.repeat(mn, (TABLE_NODES - 1) * nm)
        one = np.ones(r.size)
        c = _spacelike(r, one - r * r, one, np.full(r.size, Tj), mus, np.tile(masses, (TABLE_NODES - 1) * nmu), g,
                       stat).reshape(nmu, TABLE_NODES - 1, nm) @ wts
        c = np.append(c * np.exp(-(mn[:, None] - mid) / Tj), np.zeros((nmu, 1)), axis=1)  # (nmu, TABLE_NODES)
        br = _r_basis(alpha[members] / Bm[members])
        bm = _basis(mj, mn, mw) if nmu > 1 else np.ones((members.size, 1))
        ct = np.einsum("ei,ei->e", bm @ c, br)
        out[members] = Bm[members] * np.maximum(ct * np.exp((mj - mid) / Tj), 0.0)  # C >= 0

    Tu, it = np.unique(T, return_inverse=True)
    it = it.ravel()
    direct = np.zeros(alpha.size, dtype=bool)
    for j in range(Tu.size):
        members = np.flatnonzero(it == j)
        values, counts = np.unique(mu[members], return_counts=True)
        nmu = 1 if values.size == 1 or stat == BOLTZMANN else MU_NODES
        common = members[mu[members] == values[np.argmax(counts)]]
        # the cheapest, in quadratures (TABLE_COST per table node): one table over mu, a table at the most common mu
        # and the quadrature for the others, or the quadrature for every element
        costs = (TABLE_COST * nmu, TABLE_COST + members.size - common.size, members.size)
        best = int(np.argmin(costs))
        if best == 0:
            tabled(members, float(Tu[j]), nmu)
        elif best == 1:
            tabled(common, float(Tu[j]), 1)
            direct[np.setdiff1d(members, common, assume_unique=True)] = True
        else:
            direct[members] = True
    idx = np.flatnonzero(direct)
    for i0 in range(0, idx.size, CHUNK):
        sl = idx[i0:i0 + CHUNK]
        out[sl] = sum(wk * _spacelike(alpha[sl], D[sl], Bm[sl], T[sl], mu[sl], np.full(sl.size, mk), g, stat)
                      for mk, wk in zip(masses, wts, strict=True))
    return out


def _spacelike(alpha: np.ndarray, D: np.ndarray, Bm: np.ndarray, T: np.ndarray, mu: np.ndarray, m: np.ndarray,
               g: float, stat: int) -> np.ndarray:
    """C of the module docstring at elements with D > 0 and m > 0 (1-d arrays, the mass one per point too), by
    Gauss-Legendre in s."""
    rD = np.sqrt(D)
    Es = m * Bm / rD
    xs = (Es - mu) / T
    tF = np.maximum(-xs, 0.0) if stat == FERMI else np.zeros_like(xs)
    tmax = tF + Q_REACH
    edges = [tF[:, None] + T_GRID]
    if np.any(tF > 0):
        edges.append(np.maximum(tF[:, None] - T_GRID_BELOW, 0.0))
    if stat == BOSE and np.any(xs < BOSE_GRADING):
        jb = int(np.ceil(np.log2(BOSE_GRADING / max(float(xs.min()), 1e-300) + 1.0)))
        edges.append(np.minimum(xs[:, None] * (2.0 ** np.arange(1, min(jb, 200) + 1) - 1.0), BOSE_GRADING))
    je = int(np.ceil(np.log2(1.0 + float(np.max(tmax * T / Es)))))
    edges.append(Es[:, None] / T[:, None] * (2.0 ** np.arange(1, je + 1) - 1.0))
    t = np.sort(np.minimum(np.concatenate(edges, axis=1), tmax[:, None]), axis=1)
    # s at the edges, free of cancellation: sinh s = sqrt(D) T t (2 E* + T t)/(m (p |B| + E alpha))
    E = Es[:, None] + T[:, None] * t
    m2 = m[:, None]
    p = np.sqrt((m * alpha * alpha / (rD * (Bm + rD)))[:, None] + T[:, None] * t) * np.sqrt(E + m2)  # E - m exact
    den = m2 * (p * Bm[:, None] + E * alpha[:, None])  # 0 only at t = 0 with alpha = 0
    num = rD[:, None] * T[:, None] * t * (2.0 * Es[:, None] + T[:, None] * t)
    s = np.arcsinh(num / np.where(t > 0, den, 1.0))
    L = np.diff(s, axis=1)
    sn = s[:, :-1, None] + L[:, :, None] * _XGL
    w = L[:, :, None] * _WGL
    ch, sh = np.cosh(sn), np.sinh(sn)
    a3 = alpha[:, None, None]
    b3 = Bm[:, None, None]
    En = m[:, None, None] * (b3 * ch + a3 * sh) / rD[:, None, None]
    x = (En - mu[:, None, None]) / T[:, None, None]
    if stat == BOSE:
        ex = np.exp(-x)
        f = ex / -np.expm1(-x)  # x > 0: E >= E* >= m > mu
    elif stat == FERMI:
        f = special.expit(-x)
    else:
        f = np.exp(-x)
    integral = np.einsum("ijk,ijk->i", w * f, sh * sh * (a3 * ch + b3 * sh))
    return g * m**3 * rD / (8.0 * np.pi**2 * Bm * HBARC3) * integral


def _element_mu(surface: FreezeoutSurface, mu: ArrayLike | None, B: float, S: float) -> np.ndarray:
    if mu is None:
        return B * surface.mfrs + S * surface.msfrs
    return np.broadcast_to(np.asarray(mu, dtype=float), (len(surface),))


def weigpr(surface: FreezeoutSurface, m: float | np.ndarray, g: float, stat: int, mu: ArrayLike | None = None,
           B: float = 0.0, S: float = 0.0, weights: np.ndarray | None = None) -> np.ndarray:
    """weigpr(): the emission number of one hadron species from each element (SPH particle) of ``surface``.

    The Cooper-Frye integral of the element's dSigma_mu (``sfrs``), u^mu (``u_contravariant``) and T (``tempfz``)
    with p.dSigma < 0 clipped (:func:`number_positive`), at tau = ``xfrs[:, 0]``. m [GeV], g, stat (+1 Bose,
    -1 Fermi, 0 Boltzmann); mu [GeV] scalar or (N,), or None for the element's mu = B mu_B + S mu_S (``mfrs``,
    ``msfrs``) with the species' baryon number B and strangeness S (default 0, 0). Returns (N,) numbers: N per
    element in 3+1D, dN/dy in 2+1D (module docstring). With ``weights``, m holds masses and the numbers are
    sum_k w_k N(m_k) (:func:`number_positive`).
    """
    mue = _element_mu(surface, mu, B, S)
    return number_positive(surface.sfrs, surface.u_contravariant, surface.tempfz, m, g, stat, mue,
                           tau=surface.xfrs[:, 0], weights=weights)


def peso(surface: FreezeoutSurface, m: float, g: float, stat: int, mu: ArrayLike | None = None,
         B: float = 0.0, S: float = 0.0) -> np.ndarray:
    """peso(): weigpr() with the manual's approximation that the normal is time-like, so that the element's volume
    is that of its SPH particle: N = (nu/s) n_eq(T, mu) = (snfz/ssfz) n_eq(tempfz, mu).

    This is :func:`number_all` (u.dSigma = nu/s for ``sfrs`` = (nu/s) n_mu/(n.u)); it equals :func:`weigpr` where
    the normal is time-like, whatever the flow, and falls short of it by the clipped negative contribution where the
    normal is space-like. Arguments and result as in :func:`weigpr`.
    """
    mue = _element_mu(surface, mu, B, S)
    return (surface.snfz / surface.ssfz) * ideal_gas(m, g, stat, surface.tempfz, mue).n


__all__ = ["BOLTZMANN", "BOSE", "FERMI", "number_all", "number_positive", "peso", "rest_frame", "weigpr"]
