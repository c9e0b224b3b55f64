"""SPH particle splitting (SPheRIO's "particle decay" block; ``switch sphsplit on``): dectrl(), decay(), dectrl_off().

The manual: the kernel reaches 2h, so a particle sees a cube of (4 hxy) x (4 hxy) x (4 het); "if in [that cube] the
number of SPH particles is smaller than 64 (this estimate is not exact, though), the smoothness of SPH formulation
is questionable". dectrl() decides which particles split, decay() splits them, dectrl_off() (``switch sphsplit
off``, for debugging) selects none.

Units: positions ``pos`` (N, 3) = (x [fm], y [fm], eta_s [1]); smoothing lengths hxy [fm] and het [1]; the counts
are numbers of particles; nu, nb, ns, nq are per particle (entropy, baryon number, strangeness, charge); u
(dimensionless) and the canonical momentum per unit entropy ``mom`` (PHYSICS.md 1.3(b), Pi = (w/s) u [GeV]) are
intensive. decay() works on any particle set (``state.ParticleSet``): what a column is (shared or copied) is
declared with the column, so a new per-particle variable splits without a change here.

Decisions (where the manual is vague):

- The neighbourhood is the box centred on the particle, |dx| < 2 hxy, |dy| < 2 hxy, |d eta| < 2 het (strict: a
  particle exactly on a face is outside), the particle itself counted, over the axes the geometry uses: dim 3 the
  manual's cube, dim 2 (2+1D, eta ignored) the square (4 hxy)^2, dim 1 (the Cartesian 1-D test mode, only x) the
  segment 4 hxy. The box, not the kernel's circular support, is what the manual names.
- The default threshold keeps the manual's density of 64 per cube, 4 particles per 4h along each used axis:
  ``N_MIN = {1: 4, 2: 16, 3: 64}`` = 64^(dim/3). A particle splits when its count is strictly below n_min.
- A selected particle (the father) is replaced by k = 2^dim sons at the corners of a box of side hxy (transverse)
  and het (eta) centred on it: offsets +-hxy/2 in x (and y in dim >= 2) and +-het/2 in eta (dim 3 only); the
  coordinates the geometry ignores are copied. So 2 sons in 1D, 4 in 2D, 8 in 3D. Every son gets nu/k, nb/k, ns/k,
  nq/k (k a power of two: exact in floating point, barring subnormal values, so the sums over particles of nu, nb,
  ns, nq are conserved exactly as real sums, e.g. ``math.fsum``; an ``np.sum`` in another order can differ by
  round-off) and copies of the father's u and ``mom`` (intensive), and of every other column as it declares. The
  offsets are symmetric, so the sons' centroid is the father's position (up to the one rounding of each son
  coordinate, ~1e-16 relative) and the nu-weighted first moment is conserved. The smoothing lengths are unchanged
  (SPHState has one hxy, het for all particles).
- Order: the unselected particles keep their order and come first; the sons follow, father by father in the
  fathers' order, each father's sons with x fastest, then y, then eta (lower offset first). The fathers disappear.
  Sons get new ``ident`` values next_ident, next_ident + 1, ... in that order (default: max(ident) + 1; a given
  next_ident must exceed every ident present). ``links`` is the (K, 2) int64 array of (father ident, son ident),
  the father-son record that solvediff keeps (manual, solvediff()).
- One generation per call: sons are not re-examined in the same call (a sparse son splits at the next call to
  dectrl(), if the caller calls it again). In a region sparse enough to split twice, grandsons of neighbouring
  fathers may coincide; SPH sums allow that.
- Counting is O(N): the cell list of ``numerics.linklist.mklt`` (cells of side 2h/K, neighbour rows +-K cells in every
  used direction, 1e-9 margin) covers the whole box |dx|, |dy| < 2 hxy, |d eta| < 2 het, so a compiled loop over its
  rows that tests the box instead of the circle counts exactly. ``count_reference`` is the O(N^2) numpy reference.
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np
from numba import njit

from ..numerics.linklist import K, mklt
from ..state import SPHState

P = TypeVar("P", bound=SPHState)

N_MIN = {1: 4, 2: 16, 3: 64}
"""Default split threshold per geometry dim: 64 per (4h)^3 cube (manual), i.e. 4 per 4h along each used axis."""


def _check_geometry(hxy: float, het: float, dim: int) -> None:
    if dim not in (1, 2, 3):
        raise ValueError(f"split: dim is {dim}; expected 1, 2 or 3")
    if not (np.isfinite(hxy) and hxy > 0.0 and (dim != 3 or (np.isfinite(het) and het > 0.0))):
        raise ValueError(f"split: the smoothing lengths hxy = {hxy} (and het = {het} in 3+1D) must be positive")


def _positions(pos: object) -> np.ndarray:
    arr = np.ascontiguousarray(pos, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"split: positions have shape {arr.shape}; expected (N, 3)")
    return arr


@njit(cache=True)
def _count_box(pos: np.ndarray, hxy: float, het: float, dim: int, order: np.ndarray, cell: np.ndarray,
               rows: np.ndarray) -> np.ndarray:
    """The box counts from the cell list (order, cell, rows) = mklt(pos, hxy, het, dim)."""
    n = pos.shape[0]
    out = np.zeros(n, dtype=np.int64)
    bxy = 2.0 * hxy
    bet = 2.0 * het
    nrow = rows.shape[1]
    for i in range(n):
        a = order[i]
        c = cell[i]
        xa, ya, ea = pos[a, 0], pos[a, 1], pos[a, 2]
        cnt = 0
        for r in range(nrow):
            for j in range(rows[c, r, 0], rows[c, r, 1]):
                b = order[j]
                if abs(xa - pos[b, 0]) < bxy and (dim < 2 or abs(ya - pos[b, 1]) < bxy) \
                        and (dim < 3 or abs(ea - pos[b, 2]) < bet):
                    cnt += 1
        out[a] = cnt
    return out


def count_box(pos: np.ndarray, hxy: float, het: float, dim: int) -> np.ndarray:
    """The number of particles (itself included) in the box |dx| < 2 hxy, |dy| < 2 hxy, |d eta| < 2 het centred on
    each particle, over the axes of the geometry dim (1: x; 2: x, y; 3: x, y, eta). pos (N, 3) [fm, fm, 1], hxy [fm],
    het [1]; returns (N,) int64. O(N) through the cell list ``mklt``."""
    pos = _positions(pos)
    hxy, het, dim = float(hxy), float(het), int(dim)
    _check_geometry(hxy, het, dim)
    if pos.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    order, cell, rows = mklt(pos, hxy, het, dim, K, False)
    return _count_box(pos, hxy, het, dim, order, cell, rows)


def count_reference(pos: np.ndarray, hxy: float, het: float, dim: int, chunk: int = 512) -> np.ndarray:
    """O(N^2) numpy reference of ``count_box`` (every pair, in blocks of ``chunk`` particles), for the tests."""
    pos = _positions(pos)
    _check_geometry(float(hxy), float(het), int(dim))
    half = np.array([2.0 * hxy, 2.0 * hxy, 2.0 * het])[:dim]
    out = np.empty(pos.shape[0], dtype=np.int64)
    for s in range(0, pos.shape[0], chunk):
        d = np.abs(pos[s:s + chunk, None, :dim] - pos[None, :, :dim])
        out[s:s + chunk] = np.count_nonzero(np.all(d < half, axis=2), axis=1)
    return out


def _threshold(n_min: float | None, dim: int) -> float:
    n = float(N_MIN[dim] if n_min is None else n_min)
    if not (np.isfinite(n) and n > 0.0):
        raise ValueError(f"dectrl: n_min is {n_min}; expected a positive number")
    return n


def dectrl(pos: np.ndarray, hxy: float, het: float, dim: int, n_min: float | None = None) -> np.ndarray:
    """dectrl(): which particles split, (N,) bool: those whose box (4 hxy) x (4 hxy) x (4 het) (over the axes of
    the geometry dim; see ``count_box``) holds fewer than ``n_min`` particles, itself included. Default n_min:
    ``N_MIN[dim]`` = 4, 16, 64 in dim 1, 2, 3 (the manual's 64 per cube). pos (N, 3) [fm, fm, 1], hxy [fm], het [1]."""
    dim = int(dim)
    _check_geometry(float(hxy), float(het), dim)
    threshold = _threshold(n_min, dim)
    return count_box(pos, hxy, het, dim) < threshold


def dectrl_off(pos: np.ndarray, hxy: float, het: float, dim: int, n_min: float | None = None) -> np.ndarray:
    """dectrl_off(): the manual's switch to skip splitting (``switch sphsplit off``): selects no particle, (N,)
    bool, with dectrl()'s signature."""
    return np.zeros(_positions(pos).shape[0], dtype=bool)


def _mask(which: object, n: int) -> np.ndarray:
    arr = np.asarray(which)
    if arr.dtype == np.bool_:
        if arr.shape != (n,):
            raise ValueError(f"decay: the selection has shape {arr.shape}; expected ({n},)")
        return arr
    if arr.ndim != 1 or (arr.size and not np.issubdtype(arr.dtype, np.integer)):
        raise ValueError(f"decay: the selection must be a boolean mask ({n},) or 1-D integer indices, not {arr.dtype}"
                         f" {arr.shape}")
    idx = arr.astype(np.int64)
    if idx.size and (idx.min() < 0 or idx.max() >= n):
        raise ValueError(f"decay: a selected index lies outside 0 .. {n - 1}")
    mask = np.zeros(n, dtype=bool)
    mask[idx] = True
    if np.count_nonzero(mask) != idx.size:
        raise ValueError("decay: a particle is selected twice")
    return mask


def _offsets(hxy: float, het: float, dim: int) -> np.ndarray:
    """(2^dim, dim) son offsets from the father: the corners of the box of side hxy (x, y) and het (eta), x fastest."""
    half = np.array([0.5 * hxy, 0.5 * hxy, 0.5 * het])[:dim]
    bits = (np.arange(2**dim)[:, None] >> np.arange(dim)[None, :]) & 1
    return np.where(bits == 1, half, -half)


def decay(particles: P, which: np.ndarray, next_ident: int | None = None) -> tuple[P, np.ndarray]:
    """decay(): split the selected particles (``which``: (N,) bool mask, or integer indices) of any particle set
    (``SPHState``, or the evolution's ``Particles``) into k = 2^dim sons each (module docstring): positions father
    +- hxy/2 in x, y and +- het/2 in eta over the used axes [fm, fm, 1]; the shared columns (nu, nb, ns, nq, the
    work) divided by k exactly, the others (u, the momentum Pi, the thermodynamics) copied
    (``ParticleSet.repeat``); new idents from ``next_ident`` (default max(ident) + 1).

    Returns ``(new, links)``: the unselected particles first, in their order, then the sons; ``links`` (K, 2) int64
    (father ident, son ident), K = k * (number of fathers)."""
    n = len(particles)
    dim = int(particles.dim)
    _check_geometry(float(particles.hxy), float(particles.het), dim)
    mask = _mask(which, n)
    first = int(particles.ident.max()) + 1 if n else 0
    if next_ident is None:
        next_ident = first
    elif int(next_ident) < first:
        raise ValueError(f"decay: next_ident = {next_ident} would reuse an ident (the largest present is {first - 1})")
    fathers = np.flatnonzero(mask)
    k, nf = 2**dim, fathers.size
    sons = particles.repeat(fathers, k)
    off = _offsets(float(particles.hxy), float(particles.het), dim)
    sons.pos[:, :dim] = (particles.pos[fathers, None, :dim] + off[None, :, :]).reshape(nf * k, dim)
    sons.ident[:] = int(next_ident) + np.arange(nf * k, dtype=np.int64)
    links = np.column_stack([np.repeat(particles.ident[fathers], k), sons.ident]).astype(np.int64).reshape(nf * k, 2)
    return particles.take(~mask).join(sons), links


def split(particles: P, n_min: float | None = None, next_ident: int | None = None) -> tuple[P, np.ndarray]:
    """dectrl() then decay(): split every particle whose box holds fewer than ``n_min`` particles (default
    ``N_MIN[dim]``). Returns ``(particles, links)`` as decay(); where nothing is selected, the very same object (no
    copy) and an empty (0, 2) int64 ``links``."""
    which = dectrl(particles.pos, particles.hxy, particles.het, particles.dim, n_min)
    if not which.any():
        return particles, np.zeros((0, 2), dtype=np.int64)
    return decay(particles, which, next_ident)
