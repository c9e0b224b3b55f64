"""mklt() / prcn(): SPheRIO's link list, a cell list rebuilt at every call (manual, "Link-list method").

mklt() bins the particles into cells of side 2h/k per direction (2 hxy/k in x and y, 2 het/k in eta; one cell
across a direction that the geometry ``dim`` does not use), sorts them by cell (x fastest, then y, then eta), and
gives every occupied cell the ranges of sorted particles that hold its neighbour cells: because x is the fastest
index, the 2k + 1 cells ix - k .. ix + k of one (y, eta) row are one contiguous range, so a cell has (2k + 1)^(D-1)
ranges (1, 2k + 1 or (2k + 1)^2 in D = 1, 2, 3), and a sum kernel loops over them directly, reading copies of its
arrays sorted by cell (neighbours sit next to each other in memory whatever the particles' order). Every particle
within the kernel's support, |r_perp| < 2 hxy and |d eta| < 2 het, lies in one of these ranges (the sides carry a
margin of 1e-9 against round-off in the cell coordinates).

Cell side: ``K = 2``, cells of side h searched +-2 cells (v-USPhydro's and CCAKE's choice), by measured speed
(benchmarks/sph_sums.py, 10^4 particles, 2+1D, h/dx = 3, ~107 neighbours, one thread, best of 25): mklt +
density + gradient sum 1.32 us per particle with k = 1 (side 2h: 36 h^2 of candidates per particle against
25 h^2), 0.95 with k = 2, 0.86 with k = 3; at h/dx = 1 (13 neighbours) 0.26, 0.33, 0.33, at h/dx = 1.5 0.55,
0.47, 0.55. k = 3 is 10% faster at many neighbours but has 7 (2D) or 49 (3D) rows per cell, which loses where
cells hold few particles; k = 2 is never far from the best.

The grid is the bounding box of the particles at that call, so there are no fixed limits. The cells are numbered
key = ix + nx (iy + ny iz); where the box holds few cells (nx ny nz <= 4N + 1024, the usual case) the particles are
sorted by a counting sort over all cells, and otherwise (far outliers: a huge, almost empty box) by a radix sort of
the keys (four passes at most), which gives the same order; both are O(N). Only occupied cells are stored, and in a
sparse box a cell finds its rows by binary search among them, so far outliers cost no memory and little time (a
box of more than 2^60 cells, 1e6 fm across at h = 0.3 fm in 3+1D, gets larger cells: still exact, slower).
Positions that are not finite, or smoothing lengths that are not positive, raise ValueError.

``brute_neighbours`` is the O(N^2) reference of ``prcn`` (numpy), for the tests.
"""

from __future__ import annotations

import numpy as np
from numba import njit

K = 2
"""Cells per kernel radius 2h (cell side 2h/K, neighbour cells +-K), chosen by measured speed."""

_MARGIN = 1.0 + 1e-9
_DENSE = 4  # counting sort while the box has at most _DENSE * N + 1024 cells
_MAXCELLS = 2.0**60


@njit(cache=True)
def _grid(pos: np.ndarray, hxy: float, het: float, dim: int, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lower corner lo (3,), cell sides (3,) and cells per direction nc (3,) of the bounding box."""
    n = pos.shape[0]
    if not (hxy > 0.0 and (dim != 3 or het > 0.0)):
        raise ValueError("mklt: the smoothing lengths hxy (and het in 3+1D) must be positive")
    if k < 1:
        raise ValueError("mklt: k (cells per kernel radius) must be at least 1")
    if pos.shape[1] != 3:
        raise ValueError("mklt: positions must be (N, 3): x, y, eta")
    lo = np.zeros(3)
    hi = np.zeros(3)
    side = np.empty(3)
    nc = np.zeros(3, dtype=np.int64)  # np.zeros and fill, not np.ones: one numpy constructor less to compile (0.8 s)
    nc[:] = 1
    side[0] = side[1] = 2.0 * hxy / k * _MARGIN
    side[2] = 2.0 * het / k * _MARGIN
    for d in range(dim):
        a, b = np.inf, -np.inf
        for i in range(n):
            x = pos[i, d]
            if not np.isfinite(x):
                raise ValueError("mklt: a particle position is not finite")
            a = min(a, x)
            b = max(b, x)
        lo[d], hi[d] = a, b
        if n > 0 and not np.isfinite(b - a):
            raise ValueError("mklt: the particles span more than the largest float")
    if n == 0:
        return lo, side, nc
    while True:  # cells per direction; an absurd box (1e6 fm at h = 0.3 fm in 3D) gets larger cells
        total = 1.0
        for d in range(dim):
            total *= np.floor((hi[d] - lo[d]) / side[d]) + 1.0
        if total <= _MAXCELLS:
            break
        for d in range(dim):
            side[d] *= 1.01 * (total / _MAXCELLS) ** (1.0 / dim)
    for d in range(dim):
        nc[d] = np.int64((hi[d] - lo[d]) / side[d]) + 1
    return lo, side, nc


@njit(cache=True)
def _radix_order(key: np.ndarray) -> np.ndarray:
    """The stable order of non-negative int64 keys: LSD radix sort, 16 bits a pass (O(N) per pass)."""
    n = key.shape[0]
    order = np.arange(n)
    tmp = np.empty(n, dtype=np.int64)
    kmax = 0
    for i in range(n):
        kmax = max(kmax, key[i])
    count = np.empty(65537, dtype=np.int64)
    shift = 0
    while shift == 0 or (shift < 64 and (kmax >> shift) > 0):
        count[:] = 0
        for i in range(n):
            count[((key[order[i]] >> shift) & 0xFFFF) + 1] += 1
        for d in range(65536):
            count[d + 1] += count[d]
        for i in range(n):
            d = (key[order[i]] >> shift) & 0xFFFF
            tmp[count[d]] = order[i]
            count[d] += 1
        order, tmp = tmp, order
        shift += 16
    return order


@njit(cache=True, inline="always")
def _lower_bound(a: np.ndarray, x: int) -> int:
    """The first index i of the ascending array a with a[i] >= x (a.size if none)."""
    lo, hi = 0, a.shape[0]
    while lo < hi:
        mid = (lo + hi) >> 1
        if a[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True)
def mklt(pos: np.ndarray, hxy: float, het: float, dim: int, k: int = K,
         force_sort: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """mklt(): the cell list of the particles at ``pos`` (N, 3) = (x, y, eta) [fm, fm, 1] for the geometry ``dim``
    (1: x only, 2: x, y; 3: x, y, eta) and smoothing lengths hxy (x, y) and het (eta); k cells per 2h.

    Returns ``(order, cell, rows)``: ``order`` (N,) the particles sorted by cell (sorted index -> particle),
    ``cell`` (N,) the occupied cell of each sorted particle (0 .. M-1), and ``rows`` (M, (2k+1)^(D-1), 2): for each
    occupied cell, the half-open ranges [start, end) of sorted indices of its neighbour rows (empty where a row
    lies outside the box). The particle a itself is in its own cell's ranges. ``force_sort`` takes the radix-sort
    path of a far-spread box whatever the box (for the tests: the result is the same).
    """
    n = pos.shape[0]
    lo, side, nc = _grid(pos, hxy, het, dim, k)
    nx, ny, nz = nc[0], nc[1], nc[2]
    nrow = (2 * k + 1) ** (dim - 1)
    key = np.empty(n, dtype=np.int64)
    for i in range(n):
        cx = min(np.int64((pos[i, 0] - lo[0]) / side[0]), nx - 1)
        cy = min(np.int64((pos[i, 1] - lo[1]) / side[1]), ny - 1) if dim >= 2 else 0
        cz = min(np.int64((pos[i, 2] - lo[2]) / side[2]), nz - 1) if dim == 3 else 0
        key[i] = cx + nx * (cy + ny * cz)
    ncell = nx * ny * nz
    dense = n > 0 and ncell <= _DENSE * n + 1024 and not force_sort
    first = np.zeros(ncell + 1 if dense else 1, dtype=np.int64)  # dense: first sorted index of every cell
    if dense:  # counting sort, stable
        for i in range(n):
            first[key[i] + 1] += 1
        for c in range(ncell):
            first[c + 1] += first[c]
        fill = first[:-1].copy()
        order = np.empty(n, dtype=np.int64)
        for i in range(n):
            order[fill[key[i]]] = i
            fill[key[i]] += 1
    else:
        order = _radix_order(key)
    # the occupied cells: their keys, and the first sorted index of each
    cell = np.empty(n, dtype=np.int64)
    m = 0
    for i in range(n):
        if i == 0 or key[order[i]] != key[order[i - 1]]:
            m += 1
        cell[i] = m - 1
    ckey = np.empty(m, dtype=np.int64)
    cstart = np.empty(m + 1, dtype=np.int64)
    for i in range(n):
        if i == 0 or cell[i] != cell[i - 1]:
            ckey[cell[i]] = key[order[i]]
            cstart[cell[i]] = i
    cstart[m] = n
    rows = np.zeros((m, nrow, 2), dtype=np.int64)
    ky = 2 * k + 1 if dim >= 2 else 1
    for c in range(m):
        kc = ckey[c]
        ix = kc % nx
        iy = (kc // nx) % ny
        iz = kc // (nx * ny)
        x0 = max(ix - k, 0)
        x1 = min(ix + k, nx - 1)
        for r in range(nrow):
            jy = iy + (r % ky - k if dim >= 2 else 0)
            jz = iz + (r // ky - k if dim == 3 else 0)
            if jy < 0 or jy >= ny or jz < 0 or jz >= nz:
                continue
            row = nx * (jy + ny * jz)
            if dense:
                rows[c, r, 0] = first[row + x0]
                rows[c, r, 1] = first[row + x1 + 1]
            else:  # the occupied cells from (x0, jy, jz) on, and after (x1, jy, jz)
                rows[c, r, 0] = cstart[_lower_bound(ckey, row + x0)]
                rows[c, r, 1] = cstart[_lower_bound(ckey, row + x1 + 1)]
    return order, cell, rows


@njit(cache=True)
def within(dx: float, dy: float, de: float, h2: float, het: float, dim: int) -> bool:
    """Inside the kernel's support: |dx| < 2h (dim 1), |r_perp| < 2 hxy (2), and |d eta| < 2 het (3); h2 = 4 hxy^2."""
    if dim == 1:
        return dx * dx < h2
    return dx * dx + dy * dy < h2 and (dim == 2 or abs(de) < 2.0 * het)


@njit(cache=True)
def prcn(pos: np.ndarray, hxy: float, het: float, dim: int,
         cl: tuple[np.ndarray, np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """prcn(): the neighbours of every particle from the cell list ``cl = mklt(pos, hxy, het, dim)``, as CSR lists:
    the neighbours b of particle a (a itself included) inside the kernel's support are ``nbr[start[a]:start[a+1]]``,
    in cell-list order (``neighbours`` sorts them)."""
    order, cell, rows = cl
    n = pos.shape[0]
    nrow = rows.shape[1]
    h2 = 4.0 * hxy * hxy
    start = np.zeros(n + 1, dtype=np.int64)
    for npass in range(2):
        nbr = np.empty(start[n], dtype=np.int64)
        for i in range(n):
            a = order[i]
            c = cell[i]
            p = start[a] if npass == 1 else 0
            for r in range(nrow):
                for j in range(rows[c, r, 0], rows[c, r, 1]):
                    b = order[j]
                    if within(pos[a, 0] - pos[b, 0], pos[a, 1] - pos[b, 1], pos[a, 2] - pos[b, 2], h2, het, dim):
                        if npass == 1:
                            nbr[p] = b
                        p += 1
            if npass == 0:
                start[a + 1] = p  # the count, for now
        if npass == 0:
            for a in range(n):
                start[a + 1] += start[a]
    return start, nbr


def neighbours(pos: np.ndarray, hxy: float, het: float, dim: int, k: int = K) -> tuple[np.ndarray, np.ndarray]:
    """The CSR neighbour lists (start (N+1,), nbr) of ``prcn`` with a fresh cell list, each list ascending."""
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    start, nbr = prcn(pos, float(hxy), float(het), int(dim), mklt(pos, float(hxy), float(het), int(dim), int(k), False))
    owner = np.repeat(np.arange(pos.shape[0], dtype=np.int64), np.diff(start))
    return start, nbr[np.lexsort((nbr, owner))]


def brute_neighbours(pos: np.ndarray, hxy: float, het: float, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """O(N^2) reference of ``neighbours`` (numpy, every pair): the same support test, the same CSR layout."""
    pos = np.asarray(pos, dtype=np.float64)
    n = pos.shape[0]
    start = np.zeros(n + 1, dtype=np.int64)
    lists = []
    for a in range(n):
        d = pos[a] - pos
        if dim == 1:
            inside = d[:, 0] ** 2 < 4.0 * hxy**2
        else:
            inside = d[:, 0] ** 2 + d[:, 1] ** 2 < 4.0 * hxy**2
            if dim == 3:
                inside &= np.abs(d[:, 2]) < 2.0 * het
        lists.append(np.flatnonzero(inside))
        start[a + 1] = start[a] + lists[-1].size
    return start, (np.concatenate(lists) if lists else np.empty(0, dtype=np.int64)).astype(np.int64)
