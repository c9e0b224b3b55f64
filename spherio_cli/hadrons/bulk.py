"""The bulk viscous correction of the Cooper-Frye emission (``bulkdf``; PHYSICS-viscous V4.1): what a bulk pressure
Pi on a freeze-out element does to its hadrons, in the two forms the field uses.

Both are computed per element from spherio's own hadron gas (the hadrons of the species table, with the chemical
potential each has at that element in evgen: B mu_B + S mu_S + the excluded-volume shift + the partial-equilibrium
b . delta of a chemical freeze-out), so the correction is consistent with the gas the hadrons are drawn from:

**01, 14-moment** (iSS's ``bulk_deltaf_kind`` 0): delta f_i = -f0 (1 +- f0) Pi (B m_i^2 + D E + F E^2), E = u.p,
with the three coefficients fixed at each element by

    delta n = sum_i int d^3p delta f_i = 0            (the hadron number: partial chemical equilibrium)
    delta e = sum_i int d^3p E delta f_i = 0          (Landau matching)
    sum_i int d^3p (p^2/3E) delta f_i = Pi            (the bulk pressure reproduced)

a 3 x 3 linear system of the moments K_i[h] = g_i/(2 pi)^3 int d^3p f0 (1 +- f0) h(p). Decision: the hadron number
is matched (the 14-moment closure of a gas whose particle number is conserved, as between chemical and kinetic
freeze-out); with the coefficients of iSS's table s95p-v0-PCE at T = 150 MeV (B0 = 107.35 fm^3/GeV^3, D0 = 124.78
fm^3/GeV^2, E0 = -151.23 fm^3/GeV^3) spherio's gas would reproduce 41% of Pi and violate Landau matching
(delta e = -0.88 Pi): those coefficients belong to another gas. For a pion-only gas at T = 150 MeV (three pions
of 0.13957 GeV) the system gives PHYSICS-viscous V4.2's B = 2.915e5, D = -2.338e4, F = 1.862e4. The yields of
setevg() change by delta n_i/n_i = -Pi (B m^2 K_i[1] + D K_i[E] + F K_i[E^2])/n_i (exact for a time-like element;
the same ratio on a space-like one, whose clipped Cooper-Frye part is then computed with f0's shape); a factor that
would go negative is set to 0 and counted. evgen samples f0 (1 + delta f/f0) with the shear delta f, the sum clipped
to [0, 2 f0].

**02, momentum rescaling** (frzout's Pratt-Torrieri form, ``prepare_bulk``): the rest-frame momenta of f0 are
scaled, p -> lambda p, and the number multiplied by z; with e_lam = sum_i int d^3p f0_i(p) E(lambda p) and P_lam
likewise (the true E), z = e0/e_lam keeps the energy density and Pi = P_lam e0/e_lam - P0. lambda is solved per
element (Newton with bisection, lambda in [0, LAMBDA_MAX]: Pi from -P0 at lambda = 0, all hadrons at rest, up to
Pi(LAMBDA_MAX)); a Pi outside that range is clipped to it and counted. Exact (non-linear) down to Pi = -P0, never
a negative f. setevg() multiplies every yield of the element by z; evgen scales each hadron's rest-frame momentum by
lambda before the Cooper-Frye acceptance (the shear delta f weighs the momentum before the scaling).

The momentum integrals: composite Gauss-Legendre in t = p/T on the panels EDGES (N_NODES points each), exact to
1e-10 of scipy quad for m/T in [0.5, 20] and Bose pions up to mu = 0.9 m (tests/unit/emission/test_bulk.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from ..state import FreezeoutSurface
from ..units import HBARC3
from .species import SpeciesTable

MOMENT14 = 1
RESCALING = 2
KINDS = {MOMENT14: "14-moment", RESCALING: "momentum rescaling"}

LAMBDA_MAX = 3.0
"""The largest momentum scale factor of the rescaling (frzout's grid ends at 3)."""

EDGES = np.array([0.0, 0.25, 0.75, 1.5, 2.5, 4.0, 6.0, 9.0, 13.0, 18.0, 25.0, 34.0, 45.0, 60.0, 80.0])
N_NODES = 8


def _nodes() -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(N_NODES)
    lo, hi = EDGES[:-1, None], EDGES[1:, None]
    t = (0.5 * (hi - lo) * (x[None, :] + 1.0) + lo).ravel()
    wt = (0.5 * (hi - lo) * w[None, :]).ravel()
    return t, wt


T_NODES, T_WEIGHTS = _nodes()


@dataclass(frozen=True, eq=False)
class BulkCorrection:
    """The bulk correction of one surface (module docstring). ``kind`` MOMENT14 or RESCALING; per element (N,):
    ``coefficients`` (N, 3) B, D, F [fm^3/GeV^3, fm^3/GeV^2, fm^3/GeV^3] (14-moment; 0 for the rescaling),
    ``pscale`` lambda and ``nscale`` z (rescaling; 1 for the 14-moment), ``clipped`` the elements whose Pi was outside
    the rescaling's range; ``ratio`` (S, N) the 14-moment's 1 + delta n_i/n_i of each species and element (None for
    the rescaling, whose factor z is the same for every species), and ``negative`` the (species, element) pairs whose
    14-moment factor went below 0 (set to 0). :meth:`yield_factor` is what setevg() multiplies the yields by."""

    kind: int
    coefficients: np.ndarray
    pscale: np.ndarray
    nscale: np.ndarray
    ratio: np.ndarray | None = None
    clipped: int = 0
    negative: int = 0

    def weights(self, surface: FreezeoutSurface) -> np.ndarray:
        """(N, 3): -Pi (B, D, F) of each element, the terms of evgen's 14-moment weight delta f/f0 = (1 +- f0)
        (w0 m^2 + w1 E + w2 E^2) [GeV^-2, GeV^-1, GeV^-2] (zeros for the rescaling)."""
        return -surface.bulkfz[:, None] * self.coefficients

    def yield_factor(self, i: int) -> np.ndarray:
        """(N,): the factor of species row i's yields at each element (1 + delta n_i/n_i, or z)."""
        return self.nscale if self.ratio is None else self.ratio[i]

    def line(self) -> str:
        """One line for ztr.data."""
        every = self.nscale if self.ratio is None else self.ratio
        f = every[every > 0]
        text = f"bulk delta f ({KINDS[self.kind]}): yield factors {f.min():.4f} .. {f.max():.4f}" if f.size else \
            f"bulk delta f ({KINDS[self.kind]})"
        if self.kind == RESCALING:
            text += f", lambda {self.pscale.min():.4f} .. {self.pscale.max():.4f}, {self.clipped} elements with Pi " \
                    "outside the rescaling's range clipped"
        else:
            text += f", {self.negative} (species, element) yields that would go negative set to 0"
        return text


def element_mu(surface: FreezeoutSurface, species: SpeciesTable, mu_shift: np.ndarray,
               pce_b: np.ndarray | None = None, pce_delta: np.ndarray | None = None) -> np.ndarray:
    """(N, S) [GeV]: the chemical potential of every species at every element, as evgen samples it: B_i mu_B + S_i
    mu_S + mu_shift (excluded volume) + b_i . delta_e (partial chemical equilibrium, when given)."""
    mu = (surface.mfrs[:, None] * np.asarray(species.B, float)[None, :]
          + surface.msfrs[:, None] * np.asarray(species.S, float)[None, :] + np.asarray(mu_shift, float)[:, None])
    if pce_b is not None and pce_delta is not None and pce_b.shape[1]:
        mu = mu + pce_delta @ pce_b.T
    return mu


@dataclass(frozen=True, eq=False)
class Gas:
    """The hadron gas at the elements with its species grouped: species of equal mass and statistics with the same
    chemical potential at every element (isospin partners at mu_Q = 0, particle and antiparticle at mu = 0) have
    proportional moments and are one group. ``mass``, ``stat``, ``g`` (summed degeneracy) per group (G,), ``mu``
    (N, G) [GeV], ``group`` (S,) the group of each species (-1: not in the gas)."""

    mass: np.ndarray
    stat: np.ndarray
    g: np.ndarray
    mu: np.ndarray
    group: np.ndarray

    @classmethod
    def of(cls, species: SpeciesTable, mu: np.ndarray, use: np.ndarray | None = None) -> Gas:
        use = np.asarray(species.hadron if use is None else use, dtype=bool)
        mu = np.asarray(mu, dtype=float)
        keys: dict[tuple, int] = {}
        group = np.full(len(species), -1, dtype=np.int64)
        first: list[int] = []
        g: list[float] = []
        for i in np.flatnonzero(use).tolist():
            key = (float(species.mass[i]), int(species.stat[i]), mu[:, i].tobytes())
            if key not in keys:
                keys[key] = len(first)
                first.append(i)
                g.append(0.0)
            group[i] = keys[key]
            g[keys[key]] += float(species.g[i])
        rows = np.asarray(first, dtype=np.int64)
        return cls(np.asarray(species.mass, float)[rows], np.asarray(species.stat, np.int64)[rows], np.asarray(g),
                   np.ascontiguousarray(mu[:, rows]), group)


@njit(cache=True)
def _f0(E: float, mu: float, T: float, stat: int) -> tuple[float, float]:
    """f0 and f0 (1 +- f0)."""
    x = (E - mu) / T
    if stat == 1:
        f = 1.0 / np.expm1(x)
        return f, f * (1.0 + f)
    if stat == -1:
        f = 1.0 / (np.exp(x) + 1.0)
        return f, f * (1.0 - f)
    f = np.exp(-x)
    return f, f


@njit(cache=True)
def species_moments(T: float, mu: float, m: float, stat: int, t: np.ndarray, wt: np.ndarray) -> np.ndarray:
    """(8,): K[1], K[E], K[E^2], K[E^3], K[p^2/3E], K[p^2/3], K[E p^2/3] [fm^-3 GeV^k] and n0 [fm^-3] of one
    species of degeneracy 1 at (T, mu), K[h] = 1/(2 pi^2) int p^2 dp f0 (1 +- f0) h (module docstring)."""
    out = np.zeros(8)
    for j in range(t.shape[0]):
        p = t[j] * T
        E = np.sqrt(p * p + m * m)
        f, ff = _f0(E, mu, T, stat)
        w = wt[j] * T * p * p
        out[7] += w * f
        w *= ff
        out[0] += w
        out[1] += w * E
        out[2] += w * E * E
        out[3] += w * E * E * E
        q = w * p * p / 3.0
        out[4] += q / E
        out[5] += q
        out[6] += q * E
    return out / (2.0 * np.pi * np.pi) / HBARC3


@njit(cache=True, parallel=True)
def _moment14(T, mu, mass, g, stat, Pi, t, wt, coef, ratio):
    """Per element: the coefficients (B, D, F) into coef (N, 3) and each group's 1 + delta n/n0 into ratio (N, G)."""
    for e in prange(T.shape[0]):
        k = np.empty((mass.shape[0], 8))
        M = np.zeros((3, 3))
        for i in range(mass.shape[0]):
            km = species_moments(T[e], mu[e, i], mass[i], stat[i], t, wt)
            for c in range(8):  # not k[i] = km: numba's shape check formats its error message, 2 s to compile
                k[i, c] = km[c]
            m2 = mass[i] * mass[i]
            M[0, 0] += g[i] * m2 * k[i, 0]
            M[0, 1] += g[i] * k[i, 1]
            M[0, 2] += g[i] * k[i, 2]
            M[1, 0] += g[i] * m2 * k[i, 1]
            M[1, 1] += g[i] * k[i, 2]
            M[1, 2] += g[i] * k[i, 3]
            M[2, 0] += g[i] * m2 * k[i, 4]
            M[2, 1] += g[i] * k[i, 5]
            M[2, 2] += g[i] * k[i, 6]
        # M c = (0, 0, -1) by Cramer's rule: c_j = -C_2j/det, C the cofactors (numba's np.linalg.solve took 20 s
        # of the first compilation of the viscous job for this 3 x 3 system)
        c00 = M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1]
        c01 = M[1, 2] * M[2, 0] - M[1, 0] * M[2, 2]
        c02 = M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0]
        det = M[0, 0] * c00 + M[0, 1] * c01 + M[0, 2] * c02
        b = -(M[0, 1] * M[1, 2] - M[0, 2] * M[1, 1]) / det
        d = -(M[0, 2] * M[1, 0] - M[0, 0] * M[1, 2]) / det
        f = -(M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]) / det
        coef[e, 0], coef[e, 1], coef[e, 2] = b, d, f
        for i in range(mass.shape[0]):
            dn = -Pi[e] * (b * mass[i] * mass[i] * k[i, 0] + d * k[i, 1] + f * k[i, 2])
            ratio[e, i] = 1.0 + dn / k[i, 7] if k[i, 7] > 0.0 else 1.0


@njit(cache=True)
def _scaled(a, mass, p2, lam):
    """e_lam, P_lam and their derivatives in lambda, from the node weights a (G, Q) and p^2 at the nodes."""
    el = pl = de = dp = 0.0
    for i in range(mass.shape[0]):
        m2 = mass[i] * mass[i]
        for j in range(p2.shape[0]):
            E = np.sqrt(m2 + lam * lam * p2[j])
            el += a[i, j] * E
            pl += a[i, j] * lam * lam * p2[j] / (3.0 * E)
            de += a[i, j] * lam * p2[j] / E
            dp += a[i, j] * (2.0 * lam * p2[j] / (3.0 * E) - lam ** 3 * p2[j] * p2[j] / (3.0 * E ** 3))
    return el, pl, de, dp


@njit(cache=True, parallel=True)
def _rescale(T, mu, mass, g, stat, Pi, t, wt, lam_max, out_lam, out_z, clipped):
    """Per element: lambda and z of the rescaling (module docstring); clipped[e] = 1 where Pi was outside the range."""
    ng, nq = mass.shape[0], t.shape[0]
    for e in prange(T.shape[0]):
        out_lam[e], out_z[e], clipped[e] = 1.0, 1.0, 0
        target = Pi[e]
        if target == 0.0:
            continue
        Te = T[e]
        a = np.empty((ng, nq))  # the weight of node j of group i: g/(2 pi^2 hbarc^3) T wt p^2 f0 [fm^-3 GeV^-2]
        p2 = np.empty(nq)
        e0 = P0 = em = 0.0
        for j in range(nq):
            p2[j] = (t[j] * Te) ** 2
        for i in range(ng):
            m = mass[i]
            for j in range(nq):
                E = np.sqrt(p2[j] + m * m)
                f, _ = _f0(E, mu[e, i], Te, stat[i])
                a[i, j] = g[i] / (2.0 * np.pi * np.pi) / HBARC3 * Te * wt[j] * p2[j] * f
                e0 += a[i, j] * E
                P0 += a[i, j] * p2[j] / (3.0 * E)
                em += a[i, j] * m
        if target <= -P0:  # lambda = 0: every hadron at rest
            clipped[e] = 1
            out_lam[e], out_z[e] = 0.0, e0 / em
            continue
        lo, hi = 0.0, lam_max
        if target > 0.0:
            el, pl, de, dp = _scaled(a, mass, p2, lam_max)
            if pl * e0 / el - P0 <= target:
                clipped[e] = 1
                out_lam[e], out_z[e] = lam_max, e0 / el
                continue
        lam = 1.0
        el = e0
        for _ in range(200):
            el, pl, de, dp = _scaled(a, mass, p2, lam)
            r = pl * e0 / el - P0 - target  # increasing in lambda
            if r > 0.0:
                hi = lam
            else:
                lo = lam
            if abs(r) <= 1e-14 * P0 or hi - lo < 1e-15:
                break
            dr = e0 * (dp * el - pl * de) / (el * el)
            step = lam - r / dr if dr > 0.0 else -1.0
            lam = step if lo < step < hi else 0.5 * (lo + hi)
        out_lam[e] = lam
        out_z[e] = e0 / el


def bulk_correction(surface: FreezeoutSurface, species: SpeciesTable, kind: int, mu: np.ndarray,
                    use: np.ndarray | None = None) -> BulkCorrection:
    """The bulk correction of ``surface`` (its ``bulkfz``) of ``kind`` (MOMENT14, RESCALING) with the chemical
    potentials ``mu`` (N, S) of :func:`element_mu` (module docstring); ``use`` (S,) bool the species of the gas
    (default every hadron of the table)."""
    if kind not in KINDS:
        raise ValueError(f"bulk delta f kind must be {MOMENT14} or {RESCALING}, got {kind}")
    n, ns = len(surface), len(species)
    T = np.ascontiguousarray(surface.tempfz, dtype=float)
    Pi = np.ascontiguousarray(surface.bulkfz, dtype=float)
    gas = Gas.of(species, mu, use)
    member = gas.group >= 0
    if kind == MOMENT14:
        coef, ratio = np.empty((n, 3)), np.empty((n, gas.mass.size))
        _moment14(T, gas.mu, gas.mass, gas.g, gas.stat, Pi, T_NODES, T_WEIGHTS, coef, ratio)
        if not np.isfinite(coef).all():  # a singular moment matrix: no hadron of the gas carries the correction
            from ..errors import NumericalError

            bad = int(np.argmax(~np.isfinite(coef).all(axis=1)))
            raise NumericalError(f"the 14-moment bulk delta f has no solution at element {bad} (T = {T[bad]:.4g} "
                                 "GeV): the hadron gas's moment matrix is singular")
        factor = np.ones((ns, n))
        factor[member] = ratio.T[gas.group[member]]
        negative = int(np.count_nonzero(factor < 0))
        return BulkCorrection(MOMENT14, coef, np.ones(n), np.ones(n), np.maximum(factor, 0.0), negative=negative)
    lam, z, clipped = np.ones(n), np.ones(n), np.zeros(n, dtype=np.int64)
    _rescale(T, gas.mu, gas.mass, gas.g, gas.stat, Pi, T_NODES, T_WEIGHTS, LAMBDA_MAX, lam, z, clipped)
    return BulkCorrection(RESCALING, np.zeros((n, 3)), lam, z, clipped=int(clipped.sum()))


def coefficients(T: float, mu: np.ndarray, species: SpeciesTable, use: np.ndarray | None = None) -> np.ndarray:
    """(3,): the 14-moment B, D, F of the gas of ``species`` at one point T [GeV], mu (S,) [GeV] (module
    docstring)."""
    gas = Gas.of(species, np.asarray(mu, float)[None, :], use)
    coef, ratio = np.empty((1, 3)), np.empty((1, gas.mass.size))
    _moment14(np.array([float(T)]), gas.mu, gas.mass, gas.g, gas.stat, np.zeros(1), T_NODES, T_WEIGHTS, coef, ratio)
    return coef[0]


__all__ = ["KINDS", "LAMBDA_MAX", "MOMENT14", "RESCALING", "BulkCorrection", "Gas", "bulk_correction",
           "coefficients", "element_mu", "species_moments"]
