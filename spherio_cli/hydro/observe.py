"""Observation of the hydrodynamic evolution (SPheRIO's trobsrv(), trobsrv_old(), trobsrv_pion(), outp_raw(),
fldobsrv(), fldobsrv_fin() and tranisotropy(); manual, "Hydrodynamic evolution", and the itrobmode keyword).

Everything here works on plain per-particle arrays, not on the EOM's classes: positions ``pos`` (N, 3) = (x, y, eta_s)
[fm, fm, 1], the entropy per particle ``nu`` (N,) [1; per unit eta in 2+1D], the reference density ``sigma`` (N,) =
sigma* = tau gamma s [fm^-2 in 2+1D, a density in (x, y, eta)], and named per-particle fields (a dict name -> (N,)
array: s [fm^-3], e, P [GeV/fm^3], T [GeV], ux, uy, gamma [1], ...), with the smoothing lengths ``hxy`` [fm] and
``het`` [1] and the geometry ``dim`` (2: boost-invariant tau, x, y, the eta coordinate ignored; 3: tau, x, y, eta;
1: the Cartesian 1-D test mode of ``numerics.kernel``).

itrobmode (``KIND`` and ``instants``), what trobsrv() prints at which instants tau [fm/c]:

====  =======================  ===========================  ======================================================
mode  instants tau [fm/c]      KIND                         manual
====  =======================  ===========================  ======================================================
00    none                     ()                           no output
01    1, 3, 5, 10              ("axes",)                    standard output on the x and y axes (also ibugflg 08's
                                                            preset, see 08)
02    1, 2, 3, ... (tau_end)   ("axes",)                    standard output on the x and y axes
08    1, 3, 5, 10              ("plane", "particles")       massless pion gas: output and raw output on the
                                                            transverse plane (ibugflg 08)
09    1, 4, 7, 10              ("particles",)               raw output on x, y and r (ibugflg 09): the particles'
                                                            values with their x, y and r = sqrt(x^2 + y^2)
12    1, 3, 5, 10              ("plane",)                   output on the transverse plane (ibugflg 12)
13    1, 2, 3, ... (tau_end)   ("axes", "particles")        x and y axes and raw output of each SPH particle
14    1, 2, 3, ... (tau_end)   ("plane",)                   output on the transverse plane
15    1, 3, 5, 10              ("plane", "particles")       massless pion gas (ibugflg 15): as 08
====  =======================  ===========================  ======================================================

The kinds: "axes", the SPH-interpolated fields at points along the x axis (y = 0, eta = 0) and along the y axis
(x = 0, eta = 0); "plane", the interpolated fields on a grid of the transverse plane at eta = 0; "particles", the
raw per-SPH-particle values (outp_raw(); no interpolation).

trobsrv(), trobsrv_old() and trobsrv_pion() differ, per the manual, in how they evaluate a quantity at a point; the
one evaluation here is the SPH interpolation (``interpolate``) A(r) = sum_b (nu_b / sigma*_b) A_b W(r - r_b), with
the pair kernel of ``numerics.kernel`` (W_2D(hxy) in 2+1D, W_2D(hxy) W_1D(het) in 3+1D), through a cell list of the
particles (cost O(M x neighbours) for M points). ``interpolate_reference`` is its O(M N) numpy reference.

``output.trobsrv.write_profiles`` writes one text file per profile and instant (``trobsrv-tau01.000-x_axis.dat``: a
header line ``# x[fm] T[GeV] ...`` and columns). ``momentum_anisotropy`` is tranisotropy()'s epsilon_p,
``alpha_distribution`` the entropy-weighted distribution of the fluid's longitudinal rapidity of fldobsrv() /
fldobsrv_fin(), and ``output.trobsrv.write_alpha_distribution`` its text file.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numba import njit, prange

from ..eos.base import Kernel
from ..numerics.kernel import N1, N2, pair_w
from ..numerics.linklist import K, _grid, _lower_bound, within

# --- itrobmode ---------------------------------------------------------------------------------------------------

_STANDARD = (1.0, 3.0, 5.0, 10.0)
_EVERY = "every"  # tau = 1, 2, 3, ... up to tau_end
_SCHEDULE: dict[int, tuple[float, ...] | str] = {
    0: (), 1: _STANDARD, 2: _EVERY, 8: _STANDARD, 9: (1.0, 4.0, 7.0, 10.0), 12: _STANDARD, 13: _EVERY, 14: _EVERY,
    15: _STANDARD,
}

KIND: dict[int, tuple[str, ...]] = {
    0: (), 1: ("axes",), 2: ("axes",), 8: ("plane", "particles"), 9: ("particles",), 12: ("plane",),
    13: ("axes", "particles"), 14: ("plane",), 15: ("plane", "particles"),
}
"""What each itrobmode outputs (module docstring): "axes", "plane" and/or "particles"."""


_TOL = 1e-9  # instants within this of tau0 or tau_end [fm/c] count as inside


def _check_mode(mode: int) -> int:
    mode = int(mode)
    if mode not in KIND:
        raise ValueError(f"itrobmode {mode:02d} is not one of {', '.join(f'{m:02d}' for m in sorted(KIND))}")
    return mode


def instants(itrobmode: int, tau0: float, tau_end: float) -> list[float]:
    """The instants tau [fm/c] at which trobsrv() takes a snapshot in the mode ``itrobmode`` (module docstring's
    table): 1, 3, 5, 10 (01, 08, 12, 15), 1, 2, 3, ... up to tau_end (02, 13, 14), 1, 4, 7, 10 (09), none (00); only
    those with tau0 <= tau <= tau_end (1e-9 fm/c of slack), ascending. An unknown mode raises ValueError."""
    sched = _SCHEDULE[_check_mode(itrobmode)]
    if isinstance(sched, str):  # _EVERY
        top = math.floor(tau_end + _TOL) if math.isfinite(tau_end) else 0
        sched = tuple(float(t) for t in range(1, max(top, 0) + 1))
    return [float(t) for t in sched if tau0 - _TOL <= t <= tau_end + _TOL]


# --- SPH interpolation at points ---------------------------------------------------------------------------------


def _as(a: object, shape: tuple[int, ...], name: str) -> np.ndarray:
    arr = np.ascontiguousarray(a, dtype=np.float64)
    if arr.shape != shape:
        raise ValueError(f"observe: {name} has shape {arr.shape}; expected {shape}")
    return arr


def _inputs(points: object, pos: object, nu: object, sigma: object, fields: Mapping[str, object],
            dim: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    if dim not in (1, 2, 3):
        raise ValueError(f"observe: dim is {dim}; expected 2 or 3 (1: the Cartesian test mode)")
    pts = np.ascontiguousarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError(f"observe: points has shape {pts.shape}; expected (M, 3) = (x, y, eta)")
    if np.isnan(pts[:, :dim]).any():
        raise ValueError("observe: a point's coordinate is NaN")
    p = np.ascontiguousarray(pos, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"observe: pos has shape {p.shape}; expected (N, 3) = (x, y, eta)")
    n = p.shape[0]
    if "sigma" in fields:
        raise ValueError("observe: a field may not be named 'sigma' (the interpolated reference density)")
    fl = {name: _as(v, (n,), f"field {name!r}") for name, v in fields.items()}
    return pts, p, _as(nu, (n,), "nu"), _as(sigma, (n,), "sigma"), fl


@njit(cache=True, parallel=True)
def _interpolate_kernel(pts, xs, ys, es, vals, ckey, cstart, lo, side, nc, hxy, het, dim, k, out):
    """out[p, f] = sum_b vals[b, f] W(pts[p] - r_b) over the particles (sorted by cell, keys ckey, first sorted
    index of each occupied cell cstart) in the cells within +-k of the point's cell. Each point writes its own row."""
    nf = vals.shape[1]
    nx, ny, nz = nc[0], nc[1], nc[2]
    h2 = 4.0 * hxy * hxy
    kz = k if dim == 3 else 0
    ky = k if dim >= 2 else 0
    for p in prange(pts.shape[0]):
        px, py, pe = pts[p, 0], pts[p, 1], pts[p, 2]
        for f in range(nf):
            out[p, f] = 0.0
        # the point's cell, clamped just outside the box (so that far points cost nothing and do not overflow)
        ix = np.int64(min(max(np.floor((px - lo[0]) / side[0]), -k - 1.0), nx + k + 1.0))
        iy = np.int64(min(max(np.floor((py - lo[1]) / side[1]), -k - 1.0), ny + k + 1.0)) if dim >= 2 else 0
        iz = np.int64(min(max(np.floor((pe - lo[2]) / side[2]), -k - 1.0), nz + k + 1.0)) if dim == 3 else 0
        x0, x1 = max(ix - k, 0), min(ix + k, nx - 1)
        if x0 > x1:
            continue
        for jz in range(max(iz - kz, 0), min(iz + kz, nz - 1) + 1):
            for jy in range(max(iy - ky, 0), min(iy + ky, ny - 1) + 1):
                row = nx * (jy + ny * jz)
                # linklist's binary search (np.searchsorted's left side), not numpy's: its integer version
                # compiled for this kernel alone (0.7 s of a cold start)
                a = cstart[_lower_bound(ckey, row + x0)]
                b = cstart[_lower_bound(ckey, row + x1 + 1)]
                for j in range(a, b):
                    dx, dy, de = px - xs[j], py - ys[j], pe - es[j]
                    if within(dx, dy, de, h2, het, dim):
                        wv = pair_w(dx, dy, de, hxy, het, dim)
                        for f in range(nf):
                            out[p, f] += vals[j, f] * wv


def _cells(pos: np.ndarray, hxy: float, het: float, dim: int) -> tuple[np.ndarray, ...]:
    """The particles sorted by cell (numpy): order, the keys of the occupied cells, their first sorted index (and
    N at the end), and the grid (lower corner, cell sides, cells per direction) of ``linklist``'s cell list (its
    ``_grid``: the same box, cell side 2h/K and protection against absurd boxes). Only occupied cells are kept, and
    a point finds its rows by binary search among their keys, so outliers cost no memory."""
    lo, side, nc = _grid(pos, float(hxy), float(het), int(dim), K)
    c = np.zeros((pos.shape[0], 3), dtype=np.int64)
    for d in range(dim):
        c[:, d] = np.minimum(((pos[:, d] - lo[d]) / side[d]).astype(np.int64), nc[d] - 1)
    key = c[:, 0] + nc[0] * (c[:, 1] + nc[1] * c[:, 2])
    order = np.argsort(key, kind="stable")
    ckey, first = np.unique(key[order], return_index=True)
    cstart = np.append(first, pos.shape[0]).astype(np.int64)
    return order, ckey.astype(np.int64), cstart, lo, side, nc


def interpolate(points: np.ndarray, pos: np.ndarray, nu: np.ndarray, sigma: np.ndarray,
                fields: dict[str, np.ndarray], hxy: float, het: float, dim: int) -> dict[str, np.ndarray]:
    """trobsrv()'s evaluation at given points: the SPH interpolation A(r) = sum_b (nu_b / sigma*_b) A_b W(r - r_b)
    of every field A at the points ``points`` (M, 3) = (x, y, eta) [fm, fm, 1] (any points: one at a particle's
    position gets that particle's own term, as ``numerics.sph.density`` does), and
    ``"sigma"`` = sum_b nu_b W(r - r_b), the reference density sigma* at the point [fm^-2].

    pos (N, 3), nu, sigma (N,) and every ``fields`` value (N,) as in the module docstring; W is
    ``kernel.pair_w`` of the geometry ``dim`` (in 2+1D the eta coordinates of points and particles are ignored).
    Returns a dict name -> (M,) with the fields' names and "sigma". A point farther than the kernel's support
    from every particle gets 0. The sum runs over a cell list of the particles, in parallel over points.
    """
    pts, p, nu, sig, fl = _inputs(points, pos, nu, sigma, fields, int(dim))
    m, n = pts.shape[0], p.shape[0]
    names = ["sigma", *fl]
    if n == 0 or m == 0:
        return {name: np.zeros(m) for name in names}
    vol = nu / sig
    vals = np.empty((n, len(names)))
    vals[:, 0] = nu
    for i, name in enumerate(fl, start=1):
        vals[:, i] = vol * fl[name]
    order, ckey, cstart, lo, side, nc = _cells(p, hxy, het, int(dim))
    xs = np.ascontiguousarray(p[order, 0])
    ys = np.ascontiguousarray(p[order, 1]) if dim >= 2 else np.zeros(n)
    es = np.ascontiguousarray(p[order, 2]) if dim == 3 else np.zeros(n)
    pts = pts.copy()
    if dim < 3:
        pts[:, 2] = 0.0
    if dim < 2:
        pts[:, 1] = 0.0
    out = np.empty((m, len(names)))
    _interpolate_kernel(pts, xs, ys, es, np.ascontiguousarray(vals[order]), ckey, cstart, lo, side, nc,
                        float(hxy), float(het), int(dim), K, out)
    return {name: np.ascontiguousarray(out[:, i]) for i, name in enumerate(names)}


def _spline(r: np.ndarray, h: float) -> np.ndarray:
    q = np.minimum(r / h, 2.0)  # f(2) = 0; no overflow in q^3 for far points
    return np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))


def interpolate_reference(points: np.ndarray, pos: np.ndarray, nu: np.ndarray, sigma: np.ndarray,
                          fields: dict[str, np.ndarray], hxy: float, het: float, dim: int) -> dict[str, np.ndarray]:
    """O(M N) numpy reference of ``interpolate`` (every point-particle pair, the kernel from its formulas)."""
    pts, p, nu, sig, fl = _inputs(points, pos, nu, sigma, fields, int(dim))
    d = pts[:, None, :] - p[None, :, :]
    if dim == 1:
        wm = N1 / hxy * _spline(np.abs(d[..., 0]), hxy)
    else:
        wm = N2 / hxy**2 * _spline(np.hypot(d[..., 0], d[..., 1]), hxy)
        if dim == 3:
            wm = wm * (N1 / het * _spline(np.abs(d[..., 2]), het))
    out = {"sigma": wm @ nu}
    vol = nu / sig
    for name, v in fl.items():
        out[name] = wm @ (vol * v)
    return out



def eos_consistency(tau: float, pos: np.ndarray, nu: np.ndarray, nb: np.ndarray, sigma: np.ndarray, s: np.ndarray,
                    e: np.ndarray, gamma: np.ndarray, kernel: Kernel, hxy: float, het: float,
                    dim: int) -> tuple[float, int]:
    """A check that can fail: the EOS at the SPH-interpolated fields against the interpolated particles' own values.

    On the transverse plane at eta = 0 (points every hxy/2 over the particles), sigma*(r), gamma(r), n_B(r) and
    e(r) are interpolated (``interpolate``); where the kernel sum of the particles' volumes, sum_b (nu_b/sigma*_b)
    W(r - r_b), is within 5% of 1 (inside the fluid) the EOS is evaluated at s(r) = sigma*(r)/(t gamma(r)) (t = tau,
    or 1 in the Cartesian mode) and n_B(r). Returns (sum |e_EOS(s(r), n_B(r)) - e(r)| / sum e(r), number of such
    points). Each particle's e is the EOS at its own s, so the difference is the smoothing error of a nonlinear
    e(s), O(h^2 |grad s|^2/s^2), where the particles' thermodynamics and their density sum agree; a stale or wrong
    state, or a density sum that is not the one the EOM used, shows as a larger one."""
    from ..eos.lookup import state_from

    if len(nu) == 0:
        return 0.0, 0
    step = 0.5 * float(hxy)
    extent = math.ceil(float(np.max(np.abs(pos[:, :2]))) / step) * step
    grid = _axis(extent, step)
    gx, gy = np.meshgrid(grid, grid, indexing="ij")
    pts = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    fields = {"one": np.ones(len(nu)), "gamma": gamma, "nB": s * nb / nu, "e": e}
    at = interpolate(pts, pos, nu, sigma, fields, hxy, het, dim)
    inside = np.abs(at["one"] - 1.0) < 0.05
    if not inside.any():
        return 0.0, 0
    t = float(tau) if dim >= 2 else 1.0
    s_at = at["sigma"][inside] / (t * at["gamma"][inside])
    e_eos = np.asarray(state_from(kernel, s_at, at["nB"][inside], True).e)
    return float(np.sum(np.abs(e_eos - at["e"][inside])) / np.sum(at["e"][inside])), int(inside.sum())


# --- profiles ------------------------------------------------------------------------------------------------------


def _axis(extent: float, step: float) -> np.ndarray:
    n = max(math.ceil(extent / step - 1e-9), 0)
    return np.arange(-n, n + 1, dtype=np.float64) * step


def profiles(mode: int, tau: float, pos: np.ndarray, nu: np.ndarray, sigma: np.ndarray,
             fields: dict[str, np.ndarray], hxy: float, het: float, dim: int, extent: float | None = None,
             step: float | None = None) -> dict[str, dict[str, np.ndarray]]:
    """What trobsrv() records at one instant ``tau`` [fm/c] in the itrobmode ``mode`` (``KIND[mode]``).

    The points run from -extent to +extent [fm] at ``step`` [fm] (symmetric about 0, 0 included; defaults:
    step = hxy/2 and extent = the largest |x| or |y| of the particles rounded up to a multiple of step). Returns
    a dict profile name -> dict column -> array:

    - "axes": ``"x_axis"`` {"x": (M,), "sigma": (M,), field: (M,) ...} at (x, 0, 0) and ``"y_axis"`` {"y": ...}
      at (0, y, 0), the fields SPH-interpolated (``interpolate``) and "sigma" the interpolated sigma* [fm^-2];
    - "plane": ``"plane"`` {"x": (nx,), "y": (ny,), "sigma": (nx, ny), field: (nx, ny) ...} on the grid
      (x_i, y_j, eta = 0), the first index along x;
    - "particles": ``"particles"`` {"x", "y", "eta", "r", "nu", "sigma", field ...}, each (N,): the raw
      per-particle values (outp_raw()), r = sqrt(x^2 + y^2) [fm] (the "r direction" of itrobmode 09), copies.

    Mode 00 gives {}. ``tau`` must be positive; the interpolation does not need it (sigma* and the fields are
    given at this instant).
    """
    kinds = KIND[_check_mode(mode)]
    if not tau > 0.0:
        raise ValueError(f"observe: tau is {tau}; expected a positive proper time [fm/c]")
    p = np.ascontiguousarray(pos, dtype=np.float64)
    if step is None:
        step = 0.5 * float(hxy)
    if not step > 0.0:
        raise ValueError(f"observe: step is {step}; expected a positive spacing [fm]")
    if extent is None:
        top = float(np.max(np.abs(p[:, :2]))) if p.size else 0.0
        extent = math.ceil(top / step - 1e-9) * step
    grid = _axis(float(extent), float(step))
    out: dict[str, dict[str, np.ndarray]] = {}
    if "axes" in kinds:
        zero = np.zeros_like(grid)
        for name, col, pts in (("x_axis", "x", np.column_stack([grid, zero, zero])),
                               ("y_axis", "y", np.column_stack([zero, grid, zero]))):
            out[name] = {col: grid.copy(), **interpolate(pts, p, nu, sigma, fields, hxy, het, dim)}
    if "plane" in kinds:
        gx, gy = np.meshgrid(grid, grid, indexing="ij")
        pts = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
        vals = interpolate(pts, p, nu, sigma, fields, hxy, het, dim)
        out["plane"] = {"x": grid.copy(), "y": grid.copy(), **{k: v.reshape(gx.shape) for k, v in vals.items()}}
    if "particles" in kinds:
        _, p, nu_, sig, fl = _inputs(np.zeros((0, 3)), p, nu, sigma, fields, int(dim))
        out["particles"] = {"x": p[:, 0].copy(), "y": p[:, 1].copy(), "eta": p[:, 2].copy(),
                            "r": np.hypot(p[:, 0], p[:, 1]), "nu": nu_.copy(), "sigma": sig.copy(),
                            **{k: v.copy() for k, v in fl.items()}}
    return out


# --- tranisotropy(), fldobsrv() ------------------------------------------------------------------------------------


def momentum_anisotropy(e: np.ndarray, P: np.ndarray, u: np.ndarray, gamma: np.ndarray, nu: np.ndarray,
                        sigma: np.ndarray) -> float:
    """tranisotropy(): the momentum anisotropy epsilon_p = sum_b V_b (T^xx - T^yy)_b / sum_b V_b (T^xx + T^yy)_b
    of the fluid, T^ij = (e + P) u^i u^j + P delta^ij (ideal fluid), V = nu / sigma* the particle's volume in the
    computational coordinates (dx dy [deta]: the sums are the integrals over the transverse plane at fixed tau).

    e, P (N,) [GeV/fm^3], u (N, 3) = (u^x, u^y, tau u^eta), gamma (N,) = u^tau, nu (N,) the SPH mass (the
    entropy in ideal hydro; the viscous EOM's conserved mass, not its growing entropy), sigma (N,) = sigma*.
    T^xx and T^yy need only u^x and u^y; gamma is checked for its shape (the signature is tranisotropy()'s
    particle state). Dimensionless; NaN where the denominator is 0 (no particles).
    """
    u = np.asarray(u, dtype=np.float64)
    n = u.shape[0]
    e, P, gamma = _as(e, (n,), "e"), _as(P, (n,), "P"), _as(gamma, (n,), "gamma")
    nu, sigma = _as(nu, (n,), "nu"), _as(sigma, (n,), "sigma")
    if u.shape != (n, 3):
        raise ValueError(f"observe: u has shape {u.shape}; expected (N, 3)")
    return momentum_anisotropy_vector(e, P, u, nu, sigma).real


def momentum_anisotropy_vector(e: np.ndarray, P: np.ndarray, u: np.ndarray, nu: np.ndarray,
                               sigma: np.ndarray) -> complex:
    """The complex momentum anisotropy sum_b V_b (T^xx - T^yy + 2i T^xy)_b / sum_b V_b (T^xx + T^yy)_b (its real part
    is :func:`momentum_anisotropy`; its modulus and phase are those of a rotated event; MUSIC's epsilon_p(ideal)),
    arguments as there. NaN where the denominator is 0."""
    vol = np.asarray(nu, dtype=np.float64) / np.asarray(sigma, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)
    w = np.asarray(e, dtype=np.float64) + np.asarray(P, dtype=np.float64)
    num = np.sum(vol * w * (u[:, 0] ** 2 - u[:, 1] ** 2 + 2j * u[:, 0] * u[:, 1]))
    den = np.sum(vol * (w * (u[:, 0] ** 2 + u[:, 1] ** 2) + 2.0 * np.asarray(P, dtype=np.float64)))
    return complex(num / den) if den != 0.0 else complex("nan")


def fluid_rapidity(u: np.ndarray, gamma: np.ndarray, pos: np.ndarray, dim: int) -> np.ndarray:
    """The longitudinal fluid rapidity alpha (rsph(3) of the manual) of each particle: in 3+1D Milne
    alpha = eta_s + atanh(tau u^eta / u^tau) (u[:, 2] = tau u^eta, gamma = u^tau; the manual's
    u^tau = cosh(alpha - eta) cosh(beta), tau u^eta = sinh(alpha - eta) cosh(beta)); in 2+1D (Bjorken flow) and 1D
    alpha = eta_s, which is 0 for every particle (it stands for the whole eta axis). (N,) [1]."""
    p = np.asarray(pos, dtype=np.float64)
    if dim not in (1, 2, 3):
        raise ValueError(f"observe: dim is {dim}; expected 2 or 3 (1: the Cartesian test mode)")
    if dim == 3:
        return p[:, 2] + np.arctanh(np.asarray(u, dtype=np.float64)[:, 2] / np.asarray(gamma, dtype=np.float64))
    return np.zeros(p.shape[0])


def alpha_distribution(u: np.ndarray, gamma: np.ndarray, pos: np.ndarray, nu: np.ndarray, tau: float, dim: int,
                       bins: int | np.ndarray = 40,
                       span: tuple[float, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """fldobsrv() / fldobsrv_fin(): the distribution of the longitudinal fluid rapidity alpha (``fluid_rapidity``)
    of the SPH particles at the instant ``tau`` [fm/c], entropy weighted: ``weights[i]`` = sum of nu over the
    particles with edges[i] <= alpha < edges[i + 1] (the last bin closed; divide by np.diff(edges) for
    dS/dalpha). ``bins`` and ``span`` as numpy.histogram's bins and range (an int: that many equal bins over
    ``span``, by default the particles' extent in alpha).

    3+1D: alpha = eta_s + atanh(tau u^eta / u^tau). 2+1D (Bjorken, and the 1D test mode): alpha = eta_s, and the
    state stands for every eta, so with an integer ``bins`` the result is a single bin [-0.5, 0.5] holding sum nu
    (that is dS/dalpha = dS/deta, flat in alpha); with explicit edges the whole sum nu falls in the bin of 0.
    Returns (edges (B+1,), weights (B,)); alpha is dimensionless, the weights are entropy [1] (per unit eta in
    2+1D). ``tau`` is checked (positive); alpha needs only u[:, 2] = tau u^eta.
    """
    if not tau > 0.0:
        raise ValueError(f"observe: tau is {tau}; expected a positive proper time [fm/c]")
    p = np.asarray(pos, dtype=np.float64)
    n = p.shape[0]
    nu = _as(nu, (n,), "nu")
    alpha = fluid_rapidity(_as(u, (n, 3), "u"), _as(gamma, (n,), "gamma"), p, int(dim))
    if dim != 3 and np.ndim(bins) == 0:
        return np.array([-0.5, 0.5]), np.array([float(np.sum(nu))])
    weights, edges = np.histogram(alpha, bins=bins, range=span, weights=nu)
    return edges, weights.astype(np.float64)
