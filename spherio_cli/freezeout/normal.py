"""normal(), normal_ce(): the covariant normal of the freeze-out surface at an SPH particle (PHYSICS.md 1.9).

For a scalar field phi carried by the particles (T for the isotherm of normal(), s for the isentropic surface of
normal_ce()) the surface is phi = const and its normal n_mu = -d_mu phi/sqrt|d phi . d phi|, covariant, in Milne
coordinates (tau, x, y, eta) with g = diag(1, -1, -1, -tau^2):

- the spatial gradient by the SPH difference estimator of PHYSICS.md 1.5 (CCAKE's, exact for a constant field and
  first-order consistent), grad phi_a = sum_b (nu_b/sigma*_a)(phi_b - phi_a) grad_a W_ab, summed over the particles in
  the fluid; ``level_gradient`` evaluates it only at the particles that freeze out (one cell list of the time level,
  kept with it, and loops over the targets' neighbour cells: O(targets x neighbours));
- the time component from the particle's own history: d phi/dtau along its path (the three-point interpolation's
  derivative) is d_tau phi + v^i d_i phi, so d_tau phi = d phi/dtau|_path - v . grad phi, v = (u^x, u^y, u^eta)/gamma;
- |d phi . d phi| = (d_tau phi)^2 - (d_x phi)^2 - (d_y phi)^2 - (d_eta phi)^2/tau^2; n is time-like where that is
  positive (and then n_tau > 0 for a field falling with time). A degenerate gradient (0) gives the time-like
  normal (1, 0, 0, 0).

``element(nu, s, n, u, tau)`` is the surface element dSigma_mu = (nu/s) n_mu/(n.u) (PHYSICS.md 1.9), n.u = n_mu u^mu:
its entropy flux s u.dSigma is nu exactly, also where the surface is space-like and n.u < 0 (then dSigma points
against n: the fluid crosses it the other way). Where n.u vanishes (the surface moves with the fluid, an element of
no thickness in time) the rest-frame element n_mu = u_mu is used instead.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..numerics.kernel import N1, N2, f, g
from ..numerics.sph import FASTMATH, cells
from ..state import Particles


@njit(cache=True, fastmath=FASTMATH)
def _gradient(targets, where, cell, rows, xs, ys, es, ms, fs, hxy, het, dim, out):
    """out[t] = sum_b ms_b (fs_b - fs_a) grad_a W_ab at the sorted particle a = where[t] (ms = nu; / sigma*_a later)."""
    ih2 = 1.0 / (hxy * hxy)
    ihe = 1.0 / het
    if dim == 1:
        cp, ce = N1 / hxy**3, 0.0
    elif dim == 2:
        cp, ce = N2 * ih2 * ih2, 0.0
    else:
        cp, ce = N2 * ih2 * ih2 * N1 * ihe, N2 * ih2 * N1 * ihe * ihe * ihe
    nrow = rows.shape[1]
    for t in range(targets.shape[0]):  # serial: a few freezing particles per step; no thread wake-up
        i = where[t]
        c, xa, ya, ea, fa = cell[i], xs[i], ys[i], es[i], fs[i]
        gx = gy = ge = 0.0
        for r in range(nrow):
            for j in range(rows[c, r, 0], rows[c, r, 1]):
                dx, dy, de = xa - xs[j], ya - ys[j], ea - es[j]
                q2 = (dx * dx + dy * dy) * ih2
                if q2 >= 4.0:
                    continue
                q = np.sqrt(q2)
                df = ms[j] * (fs[j] - fa)
                if dim == 3:
                    qe = abs(de) * ihe
                    if qe >= 2.0:
                        continue
                    t1 = df * g(q) * f(qe)
                    gx += t1 * dx
                    gy += t1 * dy
                    ge += df * f(q) * g(qe) * de
                else:
                    t1 = df * g(q)
                    gx += t1 * dx
                    gy += t1 * dy
        out[t, 0], out[t, 1], out[t, 2] = cp * gx, cp * gy, ce * ge


def level_gradient(level: Particles, idx: np.ndarray, phi: np.ndarray, hxy: float, het: float, dim: int) -> np.ndarray:
    """grad phi (K, 3) at the particles ``idx`` of a time level (``state.Particles``), summed over the particles in
    the fluid there: those out of the EOM get zero weight, so one cell list of the level (built once and kept in
    ``level.cache``) serves every field and every caller."""
    idx = np.ascontiguousarray(idx, dtype=np.int64)
    out = np.zeros((idx.shape[0], 3))
    if idx.size == 0:
        return out
    cache = level.cache
    active = level.active
    shared = cache.get("active_cells")
    if shared is not None and "cells_active" not in cache and bool(np.all(active[idx])):
        # the hydro's own cell list of this level (its last right-hand side, over the particles in the EOM)
        sub = np.nonzero(active)[0]
        order, cell, rows = shared
        pos = level.pos[sub]
        n = order.shape[0]
        where_sorted = np.empty(n, dtype=np.int64)
        where_sorted[order] = np.arange(n)
        cache["cells_active"] = (sub, order, cell, rows, where_sorted, np.ascontiguousarray(pos[order, 0]),
                                 np.ascontiguousarray(pos[order, 1]) if dim >= 2 else np.zeros(n),
                                 np.ascontiguousarray(pos[order, 2]) if dim == 3 else np.zeros(n),
                                 np.ascontiguousarray(level.nu[sub][order]))
    if "cells_active" in cache and bool(np.all(active[idx])):
        sub, order, cell, rows, where_sorted, xs, ys, es, ms = cache["cells_active"]
        local = np.searchsorted(sub, idx)
        _gradient(local, where_sorted[local], cell, rows, xs, ys, es, ms,
                  np.ascontiguousarray(phi[sub][order], dtype=np.float64), float(hxy), float(het), int(dim), out)
        out /= level.sigma[idx][:, None]
        return out
    if "cells" not in cache:
        pos = level.pos
        order, cell, rows = cells(pos, hxy, het, dim)
        where_sorted = np.empty(order.shape[0], dtype=np.int64)
        where_sorted[order] = np.arange(order.shape[0])
        n = order.shape[0]
        xs = np.ascontiguousarray(pos[order, 0])
        ys = np.ascontiguousarray(pos[order, 1]) if dim >= 2 else np.zeros(n)
        es = np.ascontiguousarray(pos[order, 2]) if dim == 3 else np.zeros(n)
        ms = np.where(level.active, level.nu, 0.0)[order]
        cache["cells"] = (order, cell, rows, where_sorted, xs, ys, es, np.ascontiguousarray(ms))
    order, cell, rows, where_sorted, xs, ys, es, ms = cache["cells"]
    _gradient(idx, where_sorted[idx], cell, rows, xs, ys, es, ms, np.ascontiguousarray(phi[order], dtype=np.float64),
              float(hxy), float(het), int(dim), out)
    out /= level.sigma[idx][:, None]
    return out


def covariant_normal(dphi_dtau_path: np.ndarray, grad: np.ndarray, u: np.ndarray, tau: np.ndarray,
                     dim: int) -> tuple[np.ndarray, np.ndarray]:
    """n_mu (K, 4) covariant and the time-likeness flag (K,) from d phi/dtau along the path, grad phi (K, 3) =
    (d_x, d_y, d_eta) and the flow u (K, 3) = (u^x, u^y, tau u^eta) at the instants tau (K,)."""
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    v = u / gamma[:, None]
    v[:, 2] /= tau  # d eta/dtau
    if dim < 3:
        v[:, 2] = 0.0
    d = np.zeros((u.shape[0], 4))
    d[:, 1:] = grad
    d[:, 0] = dphi_dtau_path - np.einsum("ij,ij->i", v, grad)
    norm2 = d[:, 0] ** 2 - d[:, 1] ** 2 - d[:, 2] ** 2 - d[:, 3] ** 2 / tau**2
    size = np.sqrt(np.abs(norm2))
    n = np.zeros_like(d)
    ok = size > 0.0
    n[ok] = -d[ok] / size[ok, None]
    n[~ok, 0] = 1.0
    return n, (norm2 > 0.0) | ~ok


def element(nu: np.ndarray, s: np.ndarray, n: np.ndarray, u: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """dSigma_mu = (nu/s) n_mu/(n.u) (K, 4) [fm^3 per unit eta in 2+1D], with n.u = n_tau gamma + n_x u^x + n_y u^y
    + n_eta u^eta, so that s u^mu dSigma_mu = nu exactly."""
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    nu_dot = n[:, 0] * gamma + n[:, 1] * u[:, 0] + n[:, 2] * u[:, 1] + n[:, 3] * u[:, 2] / tau
    flat = np.abs(nu_dot) < 1e-9 * gamma  # the surface moves with the fluid: its rest-frame element instead
    if flat.any():
        n = n.copy()
        n[flat] = np.column_stack([gamma[flat], -u[flat, 0], -u[flat, 1], -tau[flat] * u[flat, 2]])
        nu_dot = np.where(flat, 1.0, nu_dot)
    return (nu / s / nu_dot)[:, None] * n
