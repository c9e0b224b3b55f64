"""krln(): the cubic-spline SPH kernel of SPheRIO and its gradient (PHYSICS.md 1.1).

The manual's krln() uses the cubic spline (Schlatter 1999, Eq. 39), support 2h::

    W(r; h) = N_D / h^D f(q),   q = |r| / h,
    f(q) = 1 - 3/2 q^2 + 3/4 q^3   (0 <= q < 1),   1/4 (2 - q)^3   (1 <= q < 2),   0   (q >= 2),
    N_1 = 2/3,  N_2 = 10/(7 pi),  N_3 = 1/pi,

normalised so that the integral of W over R^D is 1, with second moment int x^2 W d^D r = h^2/3, 31 h^2/98 and
3 h^2/10 in D = 1, 2, 3 (per Cartesian component). The gradient with respect to the particle a, r = r_a - r_b, is
grad_a W = (1/r) dW/dr * r = N_D/h^(D+2) g(q) r with g(q) = f'(q)/q = -3 + 9q/4 (q < 1), -3/4 (2 - q)^2 / q
(1 <= q < 2): ``dwr`` returns (1/r) dW/dr, which is finite at r = 0 (no division by r, and grad W = 0 there).

Scalar functions, usable inside other numba kernels: ``f``, ``dfdq``, ``g``, ``norm(D)``, ``w(q, h, D)`` = W,
``dw(q, h, D)`` = dW/dr, ``dwr(q, h, D)`` = (1/r) dW/dr, all isotropic in D = 1, 2, 3. They take and return
scalars only, so LLVM inlines them into the kernels that call them (the pair sums still vectorise): numba's own
inlining (``inline="always"``) gave the same speed and compiled every copy again (the four pair sums of sph.py
compiled 1 s faster without it, A/B on a cold cache, 1 thread).

The geometry of an SPH state (``SPHState.dim``) picks the pair kernel ``pair_w`` / ``pair_grad`` of a
separation (dx, dy, d eta):

- dim 1, the Cartesian 1-D test mode: W_1D(|dx|; hxy) (dy, d eta ignored);
- dim 2, boost-invariant 2+1D (tau, x, y): W_2D(|r_perp|; hxy), r_perp = (dx, dy) (d eta ignored);
- dim 3, 3+1D (tau, x, y, eta): the factorised kernel of CCAKE (src/kernel.cpp),
  W = W_2D(|r_perp|; hxy) W_1D(|d eta|; het), with gradient (grad_perp W_2D W_1D, W_2D dW_1D/d eta).
  SPheRIO sizes the particles differently across (hxy, fm) and along the beam (het, units of eta), so an isotropic
  3-D kernel would need a rescaled eta anyway; the product keeps both 1-D and 2-D normalisations exact, integrates
  to 1 over (x, y, eta), and its support is the cylinder |r_perp| < 2 hxy, |d eta| < 2 het. The eta distance is the
  plain |eta_a - eta_b| (no tau factor), as in CCAKE: sigma* is a density in (x, y, eta).

``krln(sep, hxy, het, dim)`` evaluates the pair kernel and its gradient for an array of separations.
"""

from __future__ import annotations

import numpy as np
from numba import njit

N1 = 2.0 / 3.0
N2 = 10.0 / (7.0 * np.pi)
N3 = 1.0 / np.pi


@njit(cache=True)
def norm(dim: int) -> float:
    """N_D: 2/3, 10/(7 pi), 1/pi for D = 1, 2, 3."""
    if dim == 1:
        return N1
    if dim == 2:
        return N2
    return N3


# f, dfdq and g are written without branches: both pieces are evaluated and one is selected, and beyond the
# support the outer piece is 0 by itself (max(2 - q, 0) = 0). The pair sums (sph.py) then need no support test
# either: their inner loops have no branch to mispredict (particles off a lattice are inside or outside 2h at random,
# candidate after candidate) and the compiler vectorises them (AVX2 sqrt, blends). Measured in pairs, one thread,
# 2-core Xeon: 3+1D sums on 8000 jittered particles (~170 neighbours) density 4.5-4.9 -> 1.4-2.9 us per particle,
# pressure sum 5.1-6.4 -> 2.3-2.4 us; whole hydro of the Pb+Pb 2+1D event (benchmarks/hydro.py PBPB) 8.7, 10.0 ->
# 7.1, 7.3 s, of the default 3+1D Au+Au event to tau 4 fm 30.6, 30.1 -> 19.8, 23.9 s. The values are the same
# expressions as with branches (equal to round-off on those particles: 2.6e-15 relative in the density).


@njit(cache=True)
def f(q: float) -> float:
    """The cubic spline f(q), q = r/h >= 0 (f(0) = 1, zero from q = 2 on)."""
    t = max(2.0 - q, 0.0)
    inner = 1.0 - 1.5 * q * q + 0.75 * q * q * q
    outer = 0.25 * t * t * t
    return inner if q < 1.0 else outer


@njit(cache=True)
def dfdq(q: float) -> float:
    """f'(q) = -3 q + 9/4 q^2 (q < 1), -3/4 (2 - q)^2 (1 <= q < 2), 0 beyond."""
    t = max(2.0 - q, 0.0)
    inner = q * (-3.0 + 2.25 * q)
    outer = -0.75 * t * t
    return inner if q < 1.0 else outer


@njit(cache=True)
def g(q: float) -> float:
    """f'(q)/q, finite at q = 0 (-3): -3 + 9q/4 (q < 1), -3/4 (2 - q)^2/q (1 <= q < 2), 0 beyond."""
    t = max(2.0 - q, 0.0)
    inner = -3.0 + 2.25 * q
    outer = -0.75 * t * t / max(q, 1.0)  # the max only guards the unused lane at q < 1
    return inner if q < 1.0 else outer


@njit(cache=True)
def w(q: float, h: float, dim: int) -> float:
    """W = N_D/h^D f(q), the isotropic kernel in D = dim dimensions at q = r/h."""
    return norm(dim) / h**dim * f(q)


@njit(cache=True)
def dw(q: float, h: float, dim: int) -> float:
    """dW/dr = N_D/h^(D+1) f'(q) (<= 0)."""
    return norm(dim) / h ** (dim + 1) * dfdq(q)


@njit(cache=True)
def dwr(q: float, h: float, dim: int) -> float:
    """(1/r) dW/dr = N_D/h^(D+2) f'(q)/q, so that grad_a W = dwr * (r_a - r_b); finite at r = 0."""
    return norm(dim) / h ** (dim + 2) * g(q)


@njit(cache=True)
def pair_w(dx: float, dy: float, de: float, hxy: float, het: float, dim: int) -> float:
    """W(r_a - r_b) of the geometry ``dim`` (module docstring) at the separation (dx, dy, d eta)."""
    if dim == 1:
        return w(abs(dx) / hxy, hxy, 1)
    wp = w(np.sqrt(dx * dx + dy * dy) / hxy, hxy, 2)
    if dim == 2:
        return wp
    return wp * w(abs(de) / het, het, 1)


@njit(cache=True)
def pair_grad(dx: float, dy: float, de: float, hxy: float, het: float,
              dim: int) -> tuple[float, float, float, float]:
    """(W, dW/dx_a, dW/dy_a, dW/deta_a) of the geometry ``dim`` at the separation r_a - r_b = (dx, dy, d eta);
    the components a geometry does not use are 0."""
    if dim == 1:
        q = abs(dx) / hxy
        return w(q, hxy, 1), dwr(q, hxy, 1) * dx, 0.0, 0.0
    q = np.sqrt(dx * dx + dy * dy) / hxy
    wp, gp = w(q, hxy, 2), dwr(q, hxy, 2)
    if dim == 2:
        return wp, gp * dx, gp * dy, 0.0
    qe = abs(de) / het
    we = w(qe, het, 1)
    return wp * we, gp * dx * we, gp * dy * we, wp * dwr(qe, het, 1) * de


@njit(cache=True)
def krln(sep: np.ndarray, hxy: float, het: float, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """krln(): the pair kernel W and grad_a W (N, 3) at N separations ``sep`` (N, 3) = r_a - r_b = (dx, dy, d eta)
    [fm, fm, 1] of the geometry ``dim`` (1, 2 or 3; module docstring)."""
    n = sep.shape[0]
    wv = np.empty(n)
    gv = np.zeros((n, 3))
    for i in range(n):
        wv[i], gv[i, 0], gv[i, 1], gv[i, 2] = pair_grad(sep[i, 0], sep[i, 1], sep[i, 2], hxy, het, dim)
    return wv, gv
