"""SPH sums over neighbours, physics-agnostic (PHYSICS.md 1.2 and 1.5; fins()/bsqd() of SPheRIO's link-list block).

``density(pos, m, hxy, het, dim, out)``: out_a = sum_b m_b W(r_a - r_b), the self term b = a included; with
m = nu it is the reference density sigma*_a = tau gamma_a s_a.

``gradient_sum(pos, m, f, hxy, het, dim, out)``: out_a = sum_b m_b f_b grad_a W(r_a - r_b), (N, 3) = (x, y, eta)
components (those the geometry does not use are 0; the self term contributes nothing). With
f_b = P_b/sigma*_b^2 it is half of the pressure-gradient sum. ``symmetric_gradient_sum_with(cl, pos, m, f, ...)``
is the whole symmetric estimator in one pass, out_a = sum_b m_b (f_a + f_b) grad_a W_ab (= f_a gradient_sum(m, 1)_a
+ gradient_sum(m, f)_a), the EOM's pressure term.

W is the pair kernel of ``kernel.py`` for the geometry ``dim`` (1: Cartesian 1-D, W_1D(hxy); 2: 2+1D, W_2D(hxy);
3: 3+1D, W_2D(hxy) W_1D(het)). Both build the cell list (``linklist.mklt``) at every call; ``density_with`` and
``gradient_sum_with`` take one already built (``cells(pos, hxy, het, dim)``), for a right-hand side that makes
several sums of one configuration. Each call allocates the sorted copies (a few N-arrays, microseconds); ``out`` is
filled and returned. These four drivers are Python functions that call the compiled kernels (see the note above
them: call them from Python, not from inside another @njit function).

The loops run in parallel (numba prange) over pairs of particles of one cell, which share the cell's candidates,
each iteration writing only its two particles' outputs, and each particle's sum runs over its neighbours in the same
order whatever the pairing and the thread count: the results do not depend on the number of threads, bit for bit.
Inside the loops the coordinates, masses and factors are read from copies sorted by cell. The kernels are compiled
with fastmath flags that allow contraction and reassociation but keep NaN and infinity semantics (DESIGN.md,
Performance habits): a NaN mass or factor gives a NaN sum. The loops test no support: every candidate of the cell
list is summed, and the kernel is 0 beyond 2h by itself (kernel.py's branch-free f and g), so the inner loops have
no branch and vectorise.

``density_reference`` and ``gradient_sum_reference`` are the O(N^2) numpy references (every pair), for the tests.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .kernel import N1, N2, dfdq, f, g
from .linklist import K, mklt

FASTMATH = {"nsz", "arcp", "contract", "afn", "reassoc"}  # not nnan / ninf


@njit(cache=True)
def _sorted(order: np.ndarray, pos: np.ndarray, m: np.ndarray,
            dim: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Copies in cell order of x, y, eta (0 where the geometry does not use them) and m."""
    n = order.shape[0]
    xs, ys, es, ms = np.empty(n), np.zeros(n), np.zeros(n), np.empty(n)
    for i in range(n):
        a = order[i]
        xs[i], ms[i] = pos[a, 0], m[a]
        if dim >= 2:
            ys[i] = pos[a, 1]
        if dim == 3:
            es[i] = pos[a, 2]
    return xs, ys, es, ms


# Two kernels per sum: the plane (dim 1 and 2: with y = 0 in 1D the distance is |dx|, and W_2D's constants are
# swapped for W_1D's) and the 3+1D product kernel. One kernel for all three geometries (the dim tests are loop
# invariant) ran 2+1D 15-20% slower (the eta test in the inner loop), and a kernel per geometry is one parallel
# kernel more to compile (about 2 s on a cold cache) for no speed. The gradient sum and the symmetric sum are one
# kernel (``_gradient_*``): sum_b m_b (f_a + f_b) grad_a W_ab is the symmetric sum, and with m f for m and f = 1/2
# everywhere it is sum_b m_b f_b grad_a W_ab exactly (1/2 + 1/2 = 1).


@njit(cache=True)
def _pairs(cell: np.ndarray) -> np.ndarray:
    """The particles in sorted order, two by two within each cell: (P, 2) sorted indices (a, b), b = a + 1 of the
    same cell, or b = a for the last particle of a cell with an odd count."""
    n = cell.shape[0]
    out = np.empty((n, 2), dtype=np.int64)
    p = 0
    i = 0
    while i < n:
        b = i + 1 if i + 1 < n and cell[i + 1] == cell[i] else i
        out[p, 0], out[p, 1] = i, b
        p += 1
        i = b + 1
    return out[:p]


@njit(cache=True, inline="always")
def _q(dx: float, dy: float, ih2: float) -> float:
    """|r_perp|/h from the separation (dx, dy) and 1/h^2. Inlined by numba, unlike the kernel's f, g and dfdq
    (kernel.py): left to LLVM, the 2+1D density sum ran 15% slower (0.19-0.20 against 0.16-0.17 us a particle, A/B,
    1 thread)."""
    return np.sqrt((dx * dx + dy * dy) * ih2)


# Each kernel runs in parallel over the pairs of ``_pairs``: the two particles of a pair lie in one cell, so they
# share the cell's rows of candidates, and every candidate's coordinates are loaded once for both. At many neighbours
# this keeps the candidates in L1 instead of streaming them from L2 once per particle. Measured on 1 thread, 2-core
# AMD EPYC VM, jittered lattices, density / symmetric sum in us per particle: 3+1D ~200 neighbours 1.81 / 2.78 -> 1.29 /
# 2.15, ~850 neighbours (the default job's spacing) 6.1 / 9.6 -> 4.0 / 6.6; 2+1D 28 neighbours 0.31 / 0.38 -> 0.23 /
# 0.33, 113 neighbours 0.54 / 0.93 -> 0.38 / 0.56 (four at a time gained nothing more). Each particle still sums its
# candidates in the cell list's order, whatever the pairing and the thread count.


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def _density_plane(pairs, order, cell, rows, xs, ys, ms, h, dim, out):
    ih2 = 1.0 / (h * h)
    c0 = N1 / h if dim == 1 else N2 * ih2
    nrow = rows.shape[1]
    for p in prange(pairs.shape[0]):
        a, b = pairs[p, 0], pairs[p, 1]
        c, xa, ya, xb, yb = cell[a], xs[a], ys[a], xs[b], ys[b]
        sa = sb = 0.0
        for r in range(nrow):
            for j in range(rows[c, r, 0], rows[c, r, 1]):
                xj, yj, mj = xs[j], ys[j], ms[j]
                sa += mj * f(_q(xa - xj, ya - yj, ih2))
                sb += mj * f(_q(xb - xj, yb - yj, ih2))
        out[order[a]], out[order[b]] = c0 * sa, c0 * sb


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def _density_3d(pairs, order, cell, rows, xs, ys, es, ms, hxy, het, out):
    ih2, ihe = 1.0 / (hxy * hxy), 1.0 / het
    c0 = N2 * ih2 * N1 * ihe
    nrow = rows.shape[1]
    for p in prange(pairs.shape[0]):
        a, b = pairs[p, 0], pairs[p, 1]
        c, xa, ya, ea, xb, yb, eb = cell[a], xs[a], ys[a], es[a], xs[b], ys[b], es[b]
        sa = sb = 0.0
        for r in range(nrow):
            for j in range(rows[c, r, 0], rows[c, r, 1]):
                xj, yj, ej, mj = xs[j], ys[j], es[j], ms[j]
                sa += mj * f(_q(xa - xj, ya - yj, ih2)) * f(abs(ea - ej) * ihe)
                sb += mj * f(_q(xb - xj, yb - yj, ih2)) * f(abs(eb - ej) * ihe)
        out[order[a]], out[order[b]] = c0 * sa, c0 * sb


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def _gradient_plane(pairs, order, cell, rows, xs, ys, ms, fs, h, dim, out):
    """sum_b m_b (f_a + f_b) grad_a W_ab (ms = m, fs = f in sorted order), or sum_b m_b f_b grad_a W_ab with
    ms = m f and fs = 1/2."""
    ih2 = 1.0 / (h * h)
    c1 = N1 / h**3 if dim == 1 else N2 * ih2 * ih2  # N_D/h^(D+2)
    nrow = rows.shape[1]
    for p in prange(pairs.shape[0]):
        a, b = pairs[p, 0], pairs[p, 1]
        c, xa, ya, fa, xb, yb, fb = cell[a], xs[a], ys[a], fs[a], xs[b], ys[b], fs[b]
        ax = ay = bx = by = 0.0
        for r in range(nrow):
            for j in range(rows[c, r, 0], rows[c, r, 1]):
                xj, yj, mj, fj = xs[j], ys[j], ms[j], fs[j]
                dx, dy = xa - xj, ya - yj
                t = mj * (fa + fj) * g(_q(dx, dy, ih2))
                ax += t * dx
                ay += t * dy
                dx, dy = xb - xj, yb - yj
                t = mj * (fb + fj) * g(_q(dx, dy, ih2))
                bx += t * dx
                by += t * dy
        oa, ob = order[a], order[b]
        out[oa, 0], out[oa, 1], out[oa, 2] = c1 * ax, c1 * ay, 0.0
        out[ob, 0], out[ob, 1], out[ob, 2] = c1 * bx, c1 * by, 0.0


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def _gradient_3d(pairs, order, cell, rows, xs, ys, es, ms, fs, hxy, het, out):
    """``_gradient_plane`` in 3+1D: (grad_perp W_2D W_1D, W_2D dW_1D/d eta)."""
    ih2, ihe = 1.0 / (hxy * hxy), 1.0 / het
    cp = N2 * ih2 * ih2 * N1 * ihe  # grad_perp W_2D * W_1D
    ce = N2 * ih2 * N1 * ihe * ihe  # W_2D * dW_1D/deta = N_1/het^2 f'(q_eta) sign(d eta)
    nrow = rows.shape[1]
    for p in prange(pairs.shape[0]):
        a, b = pairs[p, 0], pairs[p, 1]
        c, xa, ya, ea, fa = cell[a], xs[a], ys[a], es[a], fs[a]
        xb, yb, eb, fb = xs[b], ys[b], es[b], fs[b]
        ax = ay = ae = bx = by = be = 0.0
        for r in range(nrow):
            for j in range(rows[c, r, 0], rows[c, r, 1]):
                xj, yj, ej, mj, fj = xs[j], ys[j], es[j], ms[j], fs[j]
                dx, dy, de = xa - xj, ya - yj, ea - ej
                q, qe, mf = _q(dx, dy, ih2), abs(de) * ihe, mj * (fa + fj)
                t = mf * g(q) * f(qe)
                ax += t * dx
                ay += t * dy
                ae += mf * f(q) * dfdq(qe) * math.copysign(1.0, de)  # no division by qe
                dx, dy, de = xb - xj, yb - yj, eb - ej
                q, qe, mf = _q(dx, dy, ih2), abs(de) * ihe, mj * (fb + fj)
                t = mf * g(q) * f(qe)
                bx += t * dx
                by += t * dy
                be += mf * f(q) * dfdq(qe) * math.copysign(1.0, de)
        oa, ob = order[a], order[b]
        out[oa, 0], out[oa, 1], out[oa, 2] = cp * ax, cp * ay, ce * ae
        out[ob, 0], out[ob, 1], out[ob, 2] = cp * bx, cp * by, ce * be


# The viscous sums keep one particle per iteration (13 sums a particle in 3+1D: two would not fit the registers).
# Their self term needs no test: at r_a = r_b the gradient grad_a W_aa is exactly 0, so it adds 0 to every sum.


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def _viscous_plane(order, cell, rows, xs, ys, ms, vol, ux, uy, vx, vy, ys4, h, gradu, dsig, force):
    """The three pair sums of the viscous 2+1D EOM in one pass over the neighbours (``viscous_sums_with``)."""
    ih2 = 1.0 / (h * h)
    c1 = N2 * ih2 * ih2
    nrow = rows.shape[1]
    for i in prange(order.shape[0]):
        c, xa, ya = cell[i], xs[i], ys[i]
        uxa, uya, vxa, vya = ux[i], uy[i], vx[i], vy[i]
        yxx, yxy, yyx, yyy = ys4[i, 0], ys4[i, 1], ys4[i, 2], ys4[i, 3]
        gxx = gxy = gyx = gyy = ds = fx = fy = 0.0
        for r in range(nrow):
            for j in range(rows[c, r, 0], rows[c, r, 1]):
                dx, dy = xa - xs[j], ya - ys[j]
                t = g(_q(dx, dy, ih2))
                wx, wy = t * dx, t * dy  # grad_a W_ab / c1
                du, dv = ux[j] - uxa, uy[j] - uya
                vb, mj = vol[j], ms[j]
                gxx += vb * du * wx
                gxy += vb * du * wy
                gyx += vb * dv * wx
                gyy += vb * dv * wy
                ds += mj * ((vxa - vx[j]) * wx + (vya - vy[j]) * wy)
                fx += mj * ((yxx + ys4[j, 0]) * wx + (yyx + ys4[j, 2]) * wy)
                fy += mj * ((yxy + ys4[j, 1]) * wx + (yyy + ys4[j, 3]) * wy)
        a = order[i]
        gradu[a, 0], gradu[a, 1], gradu[a, 2], gradu[a, 3] = c1 * gxx, c1 * gxy, c1 * gyx, c1 * gyy
        dsig[a] = c1 * ds
        force[a, 0], force[a, 1], force[a, 2] = c1 * fx, c1 * fy, 0.0


@njit(cache=True, parallel=True, fastmath=FASTMATH)
def _viscous_3d(order, cell, rows, xs, ys, es, ms, vol, us, vs, ys9, hxy, het, gradu, dsig, force):
    """The three pair sums of the viscous 3+1D EOM in one pass over the neighbours (``viscous_sums_with``): us (N,
    3) the flow (u^x, u^y, tau u^eta), vs (N, 3) the coordinate velocities (dx, dy, deta)/dtau, ys9 (N, 9) the
    fluxes y^{ji} at 3 j + i; gradu (N, 9) = d_j u^b at 3 b + j."""
    ih2, ihe = 1.0 / (hxy * hxy), 1.0 / het
    cp = N2 * ih2 * ih2 * N1 * ihe  # grad_perp W_2D * W_1D
    ce = N2 * ih2 * N1 * ihe * ihe  # W_2D * dW_1D/deta = N_1/het^2 f'(q_eta) sign(d eta)
    nrow = rows.shape[1]
    for i in prange(order.shape[0]):
        c, xa, ya, ea = cell[i], xs[i], ys[i], es[i]
        u0, u1, u2, v0, v1, v2 = us[i, 0], us[i, 1], us[i, 2], vs[i, 0], vs[i, 1], vs[i, 2]
        y0, y1, y2, y3, y4, y5, y6, y7, y8 = (ys9[i, 0], ys9[i, 1], ys9[i, 2], ys9[i, 3], ys9[i, 4], ys9[i, 5],
                                              ys9[i, 6], ys9[i, 7], ys9[i, 8])
        g00 = g01 = g02 = g10 = g11 = g12 = g20 = g21 = g22 = 0.0
        ds = f0 = f1 = f2 = 0.0
        for r in range(nrow):
            for j in range(rows[c, r, 0], rows[c, r, 1]):
                dx, dy, de = xa - xs[j], ya - ys[j], ea - es[j]
                q, qe = _q(dx, dy, ih2), abs(de) * ihe
                tp = cp * g(q) * f(qe)
                w0, w1 = tp * dx, tp * dy  # grad_a W_ab in (x, y, eta)
                w2 = ce * f(q) * dfdq(qe) * math.copysign(1.0, de)
                vb, mj = vol[j], ms[j]
                d0, d1, d2 = vb * (us[j, 0] - u0), vb * (us[j, 1] - u1), vb * (us[j, 2] - u2)
                g00 += d0 * w0
                g01 += d0 * w1
                g02 += d0 * w2
                g10 += d1 * w0
                g11 += d1 * w1
                g12 += d1 * w2
                g20 += d2 * w0
                g21 += d2 * w1
                g22 += d2 * w2
                ds += mj * ((v0 - vs[j, 0]) * w0 + (v1 - vs[j, 1]) * w1 + (v2 - vs[j, 2]) * w2)
                f0 += mj * ((y0 + ys9[j, 0]) * w0 + (y3 + ys9[j, 3]) * w1 + (y6 + ys9[j, 6]) * w2)
                f1 += mj * ((y1 + ys9[j, 1]) * w0 + (y4 + ys9[j, 4]) * w1 + (y7 + ys9[j, 7]) * w2)
                f2 += mj * ((y2 + ys9[j, 2]) * w0 + (y5 + ys9[j, 5]) * w1 + (y8 + ys9[j, 8]) * w2)
        a = order[i]
        gradu[a, 0], gradu[a, 1], gradu[a, 2] = g00, g01, g02
        gradu[a, 3], gradu[a, 4], gradu[a, 5] = g10, g11, g12
        gradu[a, 6], gradu[a, 7], gradu[a, 8] = g20, g21, g22
        dsig[a] = ds
        force[a, 0], force[a, 1], force[a, 2] = f0, f1, f2


def _check(cl: tuple[np.ndarray, np.ndarray, np.ndarray], pos: np.ndarray, m: np.ndarray, f: np.ndarray,
           out: np.ndarray, dim: int, grad: bool) -> None:
    """The shapes, checked here: the kernels do not check their indices."""
    n = pos.shape[0]
    if dim not in (1, 2, 3):
        raise ValueError(f"SPH sums: dim is {dim}; expected 1, 2 or 3")
    if (pos.ndim != 2 or pos.shape[1] != 3 or m.shape != (n,) or f.shape != (n,) or cl[0].shape != (n,)
            or out.shape != ((n, 3) if grad else (n,))):
        raise ValueError(f"SPH sums: expected pos (N, 3), m, f (N,), out {'(N, 3)' if grad else '(N,)'} and the cell "
                         f"list of these N particles; got pos {pos.shape}, m {m.shape}, f {f.shape}, out {out.shape} "
                         f"and a cell list of {cl[0].shape[0]}")


# The drivers are Python functions, not @njit: a cached @njit function that calls a cached parallel one can crash
# when it is loaded back from the cache (numba issues #8578, #4807, #10184; seen here with numba 0.68 when the
# parallel kernel had been cached by another process first). A Python call costs microseconds against the
# milliseconds of a sum; a time loop calls these from Python.


def density_with(cl: tuple[np.ndarray, np.ndarray, np.ndarray], pos: np.ndarray, m: np.ndarray, hxy: float,
                 het: float, dim: int, out: np.ndarray) -> np.ndarray:
    """``density`` with the cell list ``cl = linklist.mklt(pos, hxy, het, dim)`` of these positions."""
    _check(cl, pos, m, m, out, dim, False)
    order, cell, rows = cl
    xs, ys, es, ms = _sorted(order, pos, m, int(dim))
    if dim == 3:
        _density_3d(_pairs(cell), order, cell, rows, xs, ys, es, ms, float(hxy), float(het), out)
    else:
        _density_plane(_pairs(cell), order, cell, rows, xs, ys, ms, float(hxy), int(dim), out)
    return out


def gradient_sum_with(cl: tuple[np.ndarray, np.ndarray, np.ndarray], pos: np.ndarray, m: np.ndarray,
                      f: np.ndarray, hxy: float, het: float, dim: int, out: np.ndarray) -> np.ndarray:
    """``gradient_sum`` with the cell list ``cl = linklist.mklt(pos, hxy, het, dim)`` of these positions."""
    _check(cl, pos, m, f, out, dim, True)
    xs, ys, es, ms = _sorted(cl[0], pos, m * f, int(dim))
    _gradient(cl, xs, ys, es, ms, np.full(pos.shape[0], 0.5), hxy, het, dim, out)
    return out


def symmetric_gradient_sum_with(cl: tuple[np.ndarray, np.ndarray, np.ndarray], pos: np.ndarray, m: np.ndarray,
                                f: np.ndarray, hxy: float, het: float, dim: int, out: np.ndarray) -> np.ndarray:
    """out (N, 3) = sum_b m_b (f_a + f_b) grad_a W(r_a - r_b): the symmetric pressure-gradient sum of PHYSICS.md 1.5
    (f = P/sigma*^2) in one pass over the neighbours, equal to f_a gradient_sum(m, 1)_a + gradient_sum(m, f)_a;
    antisymmetric in a <-> b, so sum_a m_a out_a = 0 to round-off. ``cl`` as in ``density_with``."""
    _check(cl, pos, m, f, out, dim, True)
    xs, ys, es, ms = _sorted(cl[0], pos, m, int(dim))
    _gradient(cl, xs, ys, es, ms, np.ascontiguousarray(f[cl[0]], dtype=np.float64), hxy, het, dim, out)
    return out


def _gradient(cl: tuple[np.ndarray, np.ndarray, np.ndarray], xs: np.ndarray, ys: np.ndarray, es: np.ndarray,
              ms: np.ndarray, fs: np.ndarray, hxy: float, het: float, dim: int, out: np.ndarray) -> None:
    """out = sum_b ms_b (fs_a + fs_b) grad_a W_ab from the copies (xs, ys, es, ms, fs) in the cell list's order."""
    order, cell, rows = cl
    if dim == 3:
        _gradient_3d(_pairs(cell), order, cell, rows, xs, ys, es, ms, fs, float(hxy), float(het), out)
    else:
        _gradient_plane(_pairs(cell), order, cell, rows, xs, ys, ms, fs, float(hxy), int(dim), out)


def viscous_sums_with(cl: tuple[np.ndarray, np.ndarray, np.ndarray], pos: np.ndarray, m: np.ndarray,
                      sigma: np.ndarray, u: np.ndarray, y: np.ndarray, hxy: float, dim: int, het: float = 1.0,
                      tau: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pair sums of the viscous EOM (``hydro.viscous``), in one pass:

    - gradu: the velocity gradient d_j u^b, sum_b (m_b/sigma*_b) (u_b - u_a) grad_a W_ab, the volume-weighted
      difference estimate (exact for a linear field where the kernel sums are exact). 2+1D: (N, 4) = d_x u^x,
      d_y u^x, d_x u^y, d_y u^y; 3+1D: (N, 9), d_j u^b at 3 b + j, j over (x, y, eta), b over (u^x, u^y, tau u^eta);
    - dsig (N,) = d sigma*_a/d tau = sum_b m_b (v_a - v_b) . grad_a W_ab with v the coordinate velocity (u^x, u^y,
      u^eta)/gamma, the exact derivative of the density sum along the particles' paths;
    - force (N, 3) = sum_b m_b (y_a^{ji} + y_b^{ji}) d_j W_ab with y^{ji} the flux of momentum i through j over
      sigma*^2: 2+1D y = (y^xx, y^xy, y^yx, y^yy) (N, 4), 3+1D (N, 9) at 3 j + i. Antisymmetric in a <-> b:
      sum_a m_a force_a = 0 to round-off.

    ``u`` (N, 3) = u^x, u^y, tau u^eta; ``cl`` the cell list of ``pos``; het and tau for 3+1D."""
    if dim not in (2, 3):
        raise ValueError(f"viscous_sums_with: dim is {dim}; the viscous sums are built for 2+1D and 3+1D (dim 2, 3)")
    n = pos.shape[0]
    ny = 4 if dim == 2 else 9
    if not (m.shape == sigma.shape == (n,) and u.shape == (n, 3) and y.shape == (n, ny) and cl[0].shape == (n,)):
        raise ValueError(f"viscous_sums_with: pos {pos.shape}, m {m.shape}, sigma {sigma.shape}, u {u.shape}, "
                         f"y {y.shape}; expected (N, 3), (N,), (N,), (N, 3), (N, {ny})")
    order, cell, rows = cl
    xs, ys, es, ms = _sorted(order, pos, m, int(dim))
    gamma = np.sqrt(1.0 + u[:, 0] ** 2 + u[:, 1] ** 2 + u[:, 2] ** 2)
    if dim == 3:
        v = u / gamma[:, None]
        v[:, 2] /= tau
        gradu, dsig, force = np.empty((n, 9)), np.empty(n), np.empty((n, 3))
        _viscous_3d(order, cell, rows, xs, ys, es, ms, np.ascontiguousarray((m / sigma)[order]),
                    np.ascontiguousarray(u[order]), np.ascontiguousarray(v[order]), np.ascontiguousarray(y[order]),
                    float(hxy), float(het), gradu, dsig, force)
        return gradu, dsig, force
    vol, ux, uy, vx, vy = (np.ascontiguousarray(a[order]) for a in (m / sigma, u[:, 0], u[:, 1], u[:, 0] / gamma,
                                                                      u[:, 1] / gamma))
    gradu, dsig, force = np.empty((n, 4)), np.empty(n), np.empty((n, 3))
    _viscous_plane(order, cell, rows, xs, ys, ms, vol, ux, uy, vx, vy, np.ascontiguousarray(y[order]), float(hxy),
                   gradu, dsig, force)
    return gradu, dsig, force


def density(pos: np.ndarray, m: np.ndarray, hxy: float, het: float, dim: int, out: np.ndarray) -> np.ndarray:
    """out (N,) = sum_b m_b W(r_a - r_b), self term included, for positions ``pos`` (N, 3) = (x, y, eta)
    [fm, fm, 1], masses ``m`` (N,), smoothing lengths hxy [fm], het, geometry ``dim`` (1, 2, 3). Returns out."""
    return density_with(cells(pos, hxy, het, dim), pos, m, hxy, het, dim, out)


def gradient_sum(pos: np.ndarray, m: np.ndarray, f: np.ndarray, hxy: float, het: float, dim: int,
                 out: np.ndarray) -> np.ndarray:
    """out (N, 3) = sum_b m_b f_b grad_a W(r_a - r_b) (components x, y, eta; unused ones 0) for the per-particle
    factor ``f`` (N,), the other arguments as in ``density``. Returns out."""
    return gradient_sum_with(cells(pos, hxy, het, dim), pos, m, f, hxy, het, dim, out)


def cells(pos: np.ndarray, hxy: float, het: float, dim: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``linklist.mklt`` with the default cell side, the arguments cast to the types it is compiled for."""
    if dim not in (1, 2, 3):  # before the compiled cell list, which does not check it
        raise ValueError(f"SPH sums: dim is {dim}; expected 1, 2 or 3")
    return mklt(pos, float(hxy), float(het), int(dim), K, False)


def _pair_reference(pos: np.ndarray, hxy: float, het: float, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """W_ab (N, N) and grad_a W_ab (N, N, 3) for every pair, in numpy, from the formulas of PHYSICS.md 1.1."""

    def spline(r: np.ndarray, h: float, nd: float) -> tuple[np.ndarray, np.ndarray]:
        q = r / h
        fq = np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))
        # dW/dr / r: (-3 + 9q/4)/h^2 inside, -(3/4)(2 - q)^2/(h r) outside
        with np.errstate(divide="ignore", invalid="ignore"):
            gq = np.where(q < 1, (-3 + 2.25 * q) / h**2,
                          np.where(q < 2, -0.75 * (2 - q) ** 2 / (h * np.where(r > 0, r, 1.0)), 0.0))
        return nd * fq, nd * gq

    pos = np.asarray(pos, dtype=np.float64)
    d = pos[:, None, :] - pos[None, :, :]
    grad = np.zeros(d.shape)
    if dim == 1:
        wv, gv = spline(np.abs(d[..., 0]), hxy, N1 / hxy)
        grad[..., 0] = gv * d[..., 0]
        return wv, grad
    wp, gp = spline(np.hypot(d[..., 0], d[..., 1]), hxy, N2 / hxy**2)
    if dim == 2:
        grad[..., 0], grad[..., 1] = gp * d[..., 0], gp * d[..., 1]
        return wp, grad
    we, ge = spline(np.abs(d[..., 2]), het, N1 / het)
    grad[..., 0], grad[..., 1], grad[..., 2] = gp * d[..., 0] * we, gp * d[..., 1] * we, wp * ge * d[..., 2]
    return wp * we, grad


def density_reference(pos: np.ndarray, m: np.ndarray, hxy: float, het: float, dim: int) -> np.ndarray:
    """O(N^2) numpy reference of ``density``."""
    return _pair_reference(pos, hxy, het, dim)[0] @ np.asarray(m, dtype=np.float64)


def gradient_sum_reference(pos: np.ndarray, m: np.ndarray, f: np.ndarray, hxy: float, het: float,
                           dim: int) -> np.ndarray:
    """O(N^2) numpy reference of ``gradient_sum``."""
    return np.einsum("abk,b->ak", _pair_reference(pos, hxy, het, dim)[1], np.asarray(m) * np.asarray(f))


H_PER_SPACING = 3.0
"""hxy over the transverse lattice spacing below which the flow response is under-resolved (docs/validation/flow.md)."""


def resolution_warning(hxy: float, spacings: tuple[float, ...], sites: tuple[int, ...]) -> str | None:
    """The warning for a transverse lattice too coarse for the smoothing length, or None.

    One SPH particle sits at each site, so the spacing is the particles' at tau0; as the fluid expands, the
    particles within a kernel's reach 2 hxy thin out, and below hxy/spacing ~ 3 the late flow falls away: on a smooth
    elliptic Gaussian (docs/validation/flow.md) eps_p(10 fm) is 25% low at 1.56 (the manual's 25 x 25 sites on 16 fm)
    and within 2% of the converged value at 3.1, for the conformal, first-order and crossover EOS. ``spacings``
    and ``sites`` are those of the transverse axes; an axis of one site (1+1D) is not a lattice and is left out."""
    axes = [(d, n) for d, n in zip(spacings, sites, strict=True) if n > 1]
    if not axes or hxy <= 0.0:
        return None
    d = max(a for a, _ in axes)
    if hxy >= H_PER_SPACING * d * (1.0 - 1e-9):
        return None
    need = [int(np.ceil(H_PER_SPACING * n * a / hxy - 1e-9)) for a, n in axes]
    return (f"hxy {hxy:g} fm is {hxy / d:.2f} lattice spacings ({d:.3g} fm): below {H_PER_SPACING:g} the SPH "
            f"particles lose their neighbours as the fluid expands and the flow response (eps_p, v2) comes out low "
            f"(25% at 10 fm/c for 1.56; docs/validation/flow.md); use at least {' x '.join(map(str, need))} sites "
            f"(nxico, nyico) or a larger hxy")
