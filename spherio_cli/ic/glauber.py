"""Monte Carlo Glauber initial conditions for A+B collisions: the built-in generator (issue 4, item 3).

One event (:func:`event`): an impact parameter b with dP ~ b db in [bminim, bmaxim] (the manual's keywords, so its
``bim`` macros select the centrality), two nuclei of point nucleons drawn from Woods-Saxon densities, and the
hard-sphere collision criterion; an event without any collision is drawn again (b and both nuclei). Its products
(:class:`Collision`): b, N_part, N_coll, the participants and the binary collisions in the transverse plane, and
the participant-plane eccentricities eps_2, eps_3 of the entropy sources. :func:`entropy_density` turns the sources
into the entropy density at tau0 on a transverse grid (two-component Gaussians), :func:`longitudinal_profile` gives
the space-time rapidity profile for 3D initial conditions.

The nuclei, the cross-section and the centrality edges are in :mod:`.glauber_nuclei`.

Two nucleons, one of each nucleus, collide when their transverse distance d has d^2 < sigma_inel/pi (the hard-sphere
criterion of Miller et al. 2007); the binary collision sits at the midpoint. Nucleus A is centred at x = -b/2,
nucleus B at x = +b/2 (TGlauberMC's convention), so the reaction plane is x-z.

Entropy (:func:`entropy_density`): the sources are the participants, weight (1 - alpha)/2, and the binary
collisions, weight alpha (the two-component model: Kharzeev & Nardi, Phys. Lett. B 507 (2001) 121; alpha = ALPHA =
0.14, near x = 0.13-0.145 fitted by PHOBOS to dN_ch/deta at 200 GeV, Back et al., Phys. Rev. C 70 (2004)
021902(R)). Each is a normalised 2D Gaussian of width w (WIDTH = 0.5 fm, the usual nucleon width, e.g. TRENTo:
Moreland, Bernhard, Bass, Phys. Rev. C 92 (2015) 011901(R)), cut off beyond CUTOFF = 5 w in x and in y::

    tau0 s(x, y) = dS/(deta d^2x_T) = norm sum_k w_k G_w(x - x_k, y - y_k),   G_w = exp(-r^2/(2 w^2))/(2 pi w^2)

so s [fm^-3] is the entropy per unit space-time rapidity and per fm^2 [fm^-2] divided by tau0 [fm]; norm is the
entropy per unit rapidity per unit of source weight (dimensionless). NORM = 16.6 ~ n_pp S/N_ch, with n_pp ~ 2.3
charged hadrons per unit pseudorapidity in p+p at 200 GeV (the scale of the two-component fit) and S/N_ch ~ 7.2
(Mueller & Rajagopal, Eur. Phys. J. C 43 (2005) 15): a starting value for Au+Au at 200 GeV, to be tuned to the
measured multiplicity. The square cut loses 1 - (1 - erfc(5/sqrt 2))^2 = 1.1e-6 of each source; on a uniform grid
of spacing h the sum h_x h_y sum_ij G_w is 1 within that and ~4 exp(-2 pi^2 w^2/h^2) (Poisson summation), e.g.
6e-5 for the manual's 25 x 25 sites on [-8, 8] fm (h = 0.667 fm), as long as the sources lie inside the grid.

Longitudinal profile (:func:`longitudinal_profile`), for 3D: H(eta) = 1 for |eta| <= eta_flat and
exp(-(|eta| - eta_flat)^2/(2 sigma_eta^2)) beyond, so s(x, y, eta) = s(x, y) H(eta). ETA_FLAT = 2.95 (half of the
plateau width 5.9) and SIGMA_ETA = 0.4, the values of Schenke, Jeon, Gale, Phys. Rev. C 82 (2010) 014903 for Au+Au
at 200 GeV (MUSIC, where H shapes the energy density; here it shapes the entropy density: retune with the
multiplicity at forward rapidity).

Eccentricities (:func:`eccentricity`): eps_n e^(i n Psi_n) = -sum_k w_k r_k^n e^(i n phi_k) / sum_k w_k r_k^n about
the centre of the entropy sources, sum_k w_k x_k / sum_k w_k (the centre of s, since Gaussians keep it), with the
weights above (point sources: the Gaussian width adds 2 w^2 to the r^2 of the denominator of eps_2 and leaves every
numerator unchanged); r^2 weights for eps_2 and r^3 for eps_3 (Teaney & Yan, Phys. Rev. C 83 (2011) 064904).

Randomness: every draw comes from the numpy Generator passed in (the @njit kernels draw from it directly), in a
fixed order, so the same Generator state gives the same event.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import ArrayLike

from .glauber_nuclei import D_MIN, _check_rng, _reach, sample_nucleus, sigma_inel

ALPHA = 0.14
"""Default binary-collision fraction of the two-component entropy deposition."""
WIDTH = 0.5
"""Default width of the Gaussian of one entropy source [fm]."""
NORM = 16.6
"""Default entropy per unit rapidity per unit of source weight (dimensionless; tune to the multiplicity)."""
CUTOFF = 5.0
"""The Gaussians are cut beyond CUTOFF widths in x and in y."""
ETA_FLAT = 2.95
"""Default half-width of the plateau of the longitudinal profile (Schenke, Jeon, Gale 2010)."""
SIGMA_ETA = 0.4
"""Default width of the Gaussian tails of the longitudinal profile (Schenke, Jeon, Gale 2010)."""
MAX_TRIES = 10_000
"""Events drawn again (no collision) before :func:`event` gives up (each about 0.5 ms for Au+Au)."""


# --- kernels ------------------------------------------------------------------------------------------------------


@njit(cache=True)
def _collide(xa: np.ndarray, ya: np.ndarray, xb: np.ndarray, yb: np.ndarray,
             d2max: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Hard-sphere pairs d^2 < d2max: collisions per nucleon of A and of B, and the (N_coll, 2) midpoints."""
    na = xa.size
    nb = xb.size
    ncoll_a = np.zeros(na, np.int32)
    ncoll_b = np.zeros(nb, np.int32)
    buf = np.empty((na * nb, 2))
    n = 0
    for i in range(na):
        for j in range(nb):
            dx = xa[i] - xb[j]
            dy = ya[i] - yb[j]
            if dx * dx + dy * dy < d2max:
                ncoll_a[i] += 1
                ncoll_b[j] += 1
                buf[n, 0] = 0.5 * (xa[i] + xb[j])
                buf[n, 1] = 0.5 * (ya[i] + yb[j])
                n += 1
    return ncoll_a, ncoll_b, buf[:n].copy()


@njit(cache=True)
def _deposit(px: np.ndarray, py: np.ndarray, pw: np.ndarray, x: np.ndarray, y: np.ndarray, width: float,
             cutoff: float, out: np.ndarray) -> None:
    """out[i, j] += sum_k pw_k G_width(x_i - px_k, y_j - py_k), each Gaussian cut beyond cutoff widths in x and y
    (x, y increasing)."""
    c = 1.0 / (2.0 * math.pi * width * width)
    inv = 1.0 / (2.0 * width * width)
    cut = cutoff * width
    gx = np.empty(x.size)
    gy = np.empty(y.size)
    for k in range(px.size):
        i0 = np.searchsorted(x, px[k] - cut)
        i1 = np.searchsorted(x, px[k] + cut, side="right")
        j0 = np.searchsorted(y, py[k] - cut)
        j1 = np.searchsorted(y, py[k] + cut, side="right")
        if i0 >= i1 or j0 >= j1:
            continue
        for i in range(i0, i1):
            gx[i] = math.exp(-((x[i] - px[k]) ** 2) * inv)
        for j in range(j0, j1):
            gy[j] = math.exp(-((y[j] - py[k]) ** 2) * inv)
        wk = pw[k] * c
        for i in range(i0, i1):
            wi = wk * gx[i]
            for j in range(j0, j1):
                out[i, j] += wi * gy[j]


@njit(cache=True)
def _deposit_uniform(px: np.ndarray, py: np.ndarray, pw: np.ndarray, x0: float, hx: float, nx: int, y0: float,
                     hy: float, ny: int, width: float, cutoff: float, out: np.ndarray) -> None:
    """:func:`_deposit` on the uniform grid x_i = x0 + i hx, y_j = y0 + j hy: the window from index arithmetic and
    the Gaussian along each axis by the recurrence g_(i+1) = g_i r_i, r_(i+1) = r_i exp(-h^2/w^2) (two exp per axis
    and source instead of one per site: 2.5 times faster on the manual's grid, same values to ~1e-14)."""
    c = 1.0 / (2.0 * math.pi * width * width)
    inv = 1.0 / (2.0 * width * width)
    cut = cutoff * width
    gx = np.empty(nx)
    gy = np.empty(ny)
    qx = math.exp(-2.0 * hx * hx * inv)
    qy = math.exp(-2.0 * hy * hy * inv)
    for k in range(px.size):
        i0 = max(0, math.ceil((px[k] - cut - x0) / hx))
        i1 = min(nx, math.floor((px[k] + cut - x0) / hx) + 1)
        j0 = max(0, math.ceil((py[k] - cut - y0) / hy))
        j1 = min(ny, math.floor((py[k] + cut - y0) / hy) + 1)
        if i0 >= i1 or j0 >= j1:
            continue
        d = x0 + i0 * hx - px[k]
        gk = math.exp(-d * d * inv)
        r = math.exp(-(2.0 * d * hx + hx * hx) * inv)
        for i in range(i0, i1):
            gx[i] = gk
            gk *= r
            r *= qx
        d = y0 + j0 * hy - py[k]
        gk = math.exp(-d * d * inv)
        r = math.exp(-(2.0 * d * hy + hy * hy) * inv)
        for j in range(j0, j1):
            gy[j] = gk
            gk *= r
            r *= qy
        wk = pw[k] * c
        for i in range(i0, i1):
            wi = wk * gx[i]
            for j in range(j0, j1):
                out[i, j] += wi * gy[j]


# --- collisions ---------------------------------------------------------------------------------------------------


@njit(cache=True)
def _eccentricity(x: np.ndarray, y: np.ndarray, w: np.ndarray, n: int) -> tuple[float, float]:
    """(eps_n, Psi_n) of the points (x, y) with weights w about their weighted centre (see :func:`eccentricity`)."""
    sw = 0.0
    cx = 0.0
    cy = 0.0
    for k in range(x.size):
        sw += w[k]
        cx += w[k] * x[k]
        cy += w[k] * y[k]
    if sw <= 0.0:
        return 0.0, 0.0
    cx /= sw
    cy /= sw
    num = 0.0 + 0.0j
    den = 0.0
    for k in range(x.size):
        z = complex(x[k] - cx, y[k] - cy)
        zn = z
        for _ in range(n - 1):
            zn *= z
        num += w[k] * zn
        den += w[k] * abs(zn)
    if den <= 0.0:
        return 0.0, 0.0
    return abs(num) / den, math.atan2(-num.imag, -num.real) / n


def eccentricity(xy: np.ndarray, weights: np.ndarray, n: int) -> tuple[float, float]:
    """(eps_n, Psi_n) of weighted points xy (N, 2) [fm] about their weighted centre, with r^n weights (n >= 2).

    eps_n e^(i n Psi_n) = -sum w r^n e^(i n phi) / sum w r^n; Psi_n in [-pi/n, pi/n]. A grid works too: the
    flattened cell centres as xy and s as the weights.
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    w = np.ascontiguousarray(weights, dtype=np.float64)
    if w.shape != (xy.shape[0],):
        raise ValueError(f"weights must have shape ({xy.shape[0]},), not {w.shape}")
    if n < 1:
        raise ValueError(f"the harmonic n must be >= 1, not {n}")
    eps, psi = _eccentricity(xy[:, 0].copy(), xy[:, 1].copy(), w, int(n))
    return float(eps), float(psi)


@dataclass(frozen=True, eq=False)
class Collision:
    """One A+B collision. Positions in fm; A is centred at x = -b/2, B at x = +b/2 (reaction plane x-z).

    nucleons_a (A, 3), nucleons_b (B, 3): x, y, z of every nucleon; ncoll_a (A,), ncoll_b (B,): collisions of each
    (int32, 0 for a spectator); participants (N_part, 2): x, y of the wounded nucleons, those of A first;
    collisions (N_coll, 2): x, y of the binary collisions (pair midpoints); eps2, psi2, eps3, psi3: participant-plane
    eccentricities and angles of the entropy sources with the two-component fraction alpha (:func:`eccentricity`).
    """

    b: float
    sigma_nn: float
    alpha: float
    nucleons_a: np.ndarray
    nucleons_b: np.ndarray
    ncoll_a: np.ndarray
    ncoll_b: np.ndarray
    participants: np.ndarray
    collisions: np.ndarray
    eps2: float
    psi2: float
    eps3: float
    psi3: float

    @property
    def n_part(self) -> int:
        """Number of participants (wounded nucleons)."""
        return int(self.participants.shape[0])

    @property
    def n_coll(self) -> int:
        """Number of binary nucleon-nucleon collisions."""
        return int(self.collisions.shape[0])


def entropy_sources(collision: Collision, alpha: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The entropy sources: (N_part + N_coll, 2) positions [fm] and weights, (1 - alpha)/2 per participant and
    alpha per binary collision (alpha defaults to the collision's)."""
    alpha = collision.alpha if alpha is None else float(alpha)
    xy = np.concatenate([collision.participants, collision.collisions])
    w = np.concatenate([np.full(collision.n_part, 0.5 * (1.0 - alpha)), np.full(collision.n_coll, alpha)])
    return xy, w


def collide_nuclei(nucleons_a: np.ndarray, nucleons_b: np.ndarray, b: float, sigma_nn: float, *,
                   alpha: float = ALPHA) -> Collision:
    """Collide two sampled nuclei (centred at the origin, (A, 3) and (B, 3) [fm]) at impact parameter b [fm] with
    sigma_nn [mb]: A is moved to x = -b/2, B to x = +b/2."""
    if sigma_nn <= 0.0:
        raise ValueError(f"sigma_nn must be > 0 mb, not {sigma_nn}")
    pa = np.array(nucleons_a, dtype=np.float64)
    pb = np.array(nucleons_b, dtype=np.float64)
    pa[:, 0] -= 0.5 * b
    pb[:, 0] += 0.5 * b
    d2max = 0.1 * sigma_nn / math.pi  # mb -> fm^2
    ncoll_a, ncoll_b, coll = _collide(pa[:, 0].copy(), pa[:, 1].copy(), pb[:, 0].copy(), pb[:, 1].copy(), d2max)
    part = np.concatenate([pa[ncoll_a > 0, :2], pb[ncoll_b > 0, :2]])
    xy = np.concatenate([part, coll])
    w = np.concatenate([np.full(part.shape[0], 0.5 * (1.0 - alpha)), np.full(coll.shape[0], alpha)])
    eps = {n: eccentricity(xy, w, n) for n in (2, 3)}
    return Collision(b=float(b), sigma_nn=float(sigma_nn), alpha=float(alpha), nucleons_a=pa, nucleons_b=pb,
                     ncoll_a=ncoll_a, ncoll_b=ncoll_b, participants=part, collisions=coll,
                     eps2=eps[2][0], psi2=eps[2][1], eps3=eps[3][0], psi3=eps[3][1])


def collide(A: int, B: int, b: float, sigma: float, rng: np.random.Generator, *, d_min: float = D_MIN,
            alpha: float = ALPHA, recenter: bool = True) -> Collision:
    """One A+B collision at impact parameter b [fm] with the inelastic NN cross-section sigma [mb] (nuclei drawn
    from rng, A first; may have no collision at all)."""
    na = sample_nucleus(A, rng, d_min=d_min, recenter=recenter)
    nb = sample_nucleus(B, rng, d_min=d_min, recenter=recenter)
    return collide_nuclei(na, nb, b, sigma, alpha=alpha)


def _check_system(laproj: int, maproj: int, latarg: int, matarg: int) -> None:
    for name, z, a in (("projectile", laproj, maproj), ("target", latarg, matarg)):
        if not 1 <= a or not 0 <= z <= a:
            raise ValueError(f"{name}: need 0 <= Z <= A and A >= 1, not Z = {z}, A = {a}")


def event(laproj: int, maproj: int, latarg: int, matarg: int, sqrt_s: float, bmin: float, bmax: float,
          rng: np.random.Generator, *, sigma_nn: float | None = None, d_min: float = D_MIN, alpha: float = ALPHA,
          recenter: bool = True, max_tries: int = MAX_TRIES) -> Collision:
    """One event of the manual's collision system: Z, A of projectile and target (laproj, maproj, latarg, matarg),
    sqrt(s_NN) [GeV] (ecms), b in [bmin, bmax] [fm] (bminim, bmaxim) with dP ~ b db.

    Events without a collision are drawn again (b and both nuclei), at most max_tries times (ValueError after;
    at once if bmin is beyond R + 10 a of both nuclei plus the NN range sqrt(sigma/pi)).
    sigma_nn [mb] defaults to :func:`sigma_inel` (sqrt_s). The Glauber model does not tell protons from neutrons:
    laproj and latarg are checked, not used.
    """
    _check_system(laproj, maproj, latarg, matarg)
    if not 0.0 <= bmin <= bmax:
        raise ValueError(f"need 0 <= bmin <= bmax, not bmin = {bmin}, bmax = {bmax} fm")
    rng = _check_rng(rng)
    sigma = sigma_inel(sqrt_s) if sigma_nn is None else float(sigma_nn)
    reach = _reach(maproj) + _reach(matarg) + math.sqrt(0.1 * sigma / math.pi)
    if bmin > reach:
        raise ValueError(f"bmin = {bmin} fm is beyond the reach of the nuclei (A = {maproj}, B = {matarg}: "
                         f"no collision above b ~ {reach:.1f} fm)")
    for _ in range(max_tries):
        b = math.sqrt(bmin * bmin + rng.random() * (bmax * bmax - bmin * bmin))
        c = collide(maproj, matarg, b, sigma, rng, d_min=d_min, alpha=alpha, recenter=recenter)
        if c.n_coll > 0:
            return c
    raise ValueError(f"no collision in {max_tries} events with b in [{bmin}, {bmax}] fm: "
                     f"is bmin beyond the reach of the nuclei (A = {maproj}, B = {matarg})?")


# --- entropy density ----------------------------------------------------------------------------------------------


def _axis(v: ArrayLike, name: str) -> np.ndarray:
    v = np.ascontiguousarray(v, dtype=np.float64)
    if v.ndim != 1 or v.size == 0 or np.any(np.diff(v) <= 0.0):
        raise ValueError(f"{name} must be a non-empty increasing 1-d array of grid coordinates [fm]")
    return v


def _spacing(v: np.ndarray) -> float:
    """The spacing of a uniform axis (1.0 for a single site), 0.0 if the axis is not uniform to 1e-9."""
    if v.size == 1:
        return 1.0
    h = (v[-1] - v[0]) / (v.size - 1)
    return float(h) if np.max(np.abs(np.diff(v) - h)) <= 1e-9 * h else 0.0


def entropy_density(collision: Collision, x: ArrayLike, y: ArrayLike, *, norm: float = NORM,
                    alpha: float | None = None, width: float = WIDTH, tau0: float = 1.0,
                    cutoff: float = CUTOFF) -> np.ndarray:
    """Entropy density s [fm^-3] at tau0 [fm] on the grid x (nx,), y (ny,) [fm]: s[i, j] = s(x[i], y[j]).

    Uniform axes take the faster kernel :func:`_deposit_uniform`, any other increasing axes :func:`_deposit`.

    tau0 s = norm sum_k w_k G_width (module docstring), alpha defaulting to the collision's; the grid sum
    dx dy sum s tau0 = norm ((1 - alpha)/2 N_part + alpha N_coll) to the cut and grid error stated there.
    """
    x = _axis(x, "x")
    y = _axis(y, "y")
    if width <= 0.0 or tau0 <= 0.0 or cutoff <= 0.0:
        raise ValueError(f"width, tau0 and cutoff must be > 0 (width = {width}, tau0 = {tau0}, cutoff = {cutoff})")
    xy, w = entropy_sources(collision, alpha)
    px, py, pw = xy[:, 0].copy(), xy[:, 1].copy(), w * (norm / tau0)
    out = np.zeros((x.size, y.size))
    hx, hy = _spacing(x), _spacing(y)
    if hx > 0.0 and hy > 0.0:
        _deposit_uniform(px, py, pw, x[0], hx, x.size, y[0], hy, y.size, float(width), float(cutoff), out)
    else:
        _deposit(px, py, pw, x, y, float(width), float(cutoff), out)
    return out


def longitudinal_profile(eta: ArrayLike, *, eta_flat: float = ETA_FLAT, sigma_eta: float = SIGMA_ETA) -> np.ndarray:
    """H(eta): 1 on the plateau |eta| <= eta_flat, exp(-(|eta| - eta_flat)^2/(2 sigma_eta^2)) beyond."""
    if eta_flat < 0.0 or sigma_eta <= 0.0:
        raise ValueError(f"need eta_flat >= 0 and sigma_eta > 0, not {eta_flat}, {sigma_eta}")
    d = np.maximum(np.abs(np.asarray(eta, dtype=np.float64)) - eta_flat, 0.0)
    return np.exp(-0.5 * (d / sigma_eta) ** 2)


def entropy_density_3d(collision: Collision, x: ArrayLike, y: ArrayLike, eta: ArrayLike, *,
                       eta_flat: float = ETA_FLAT, sigma_eta: float = SIGMA_ETA, **transverse: float) -> np.ndarray:
    """s(x, y, eta) [fm^-3] = s(x, y) H(eta), shape (nx, ny, neta); ``transverse`` goes to :func:`entropy_density`."""
    s = entropy_density(collision, x, y, **transverse)
    return s[:, :, None] * longitudinal_profile(eta, eta_flat=eta_flat, sigma_eta=sigma_eta)[None, None, :]
