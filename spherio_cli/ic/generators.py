"""Built-in initial conditions on the lattice: each generator returns an :class:`~.grid.ICGrid` (so any of them can
be written as a .ico, after :func:`entropy_to_energy` for an entropy grid) that config()/latt()/setin()
(:func:`.lattice.to_particles`) turn into SPH particles.

* :func:`glauber_grid` -- one Monte Carlo Glauber event (:mod:`.glauber`) as an entropy-density grid
  (``kind="entropy"``) at tau0: s(x, y) = norm sum_k w_k G_w / tau0 (2+1D, nz = 1) or s(x, y) H(eta) (3D, nz > 1,
  H the plateau-Gaussian longitudinal profile), from the option file's laproj maproj latarg matarg, ecms (the
  .ico's engy), bminim bmaxim, tempoico and the lattice nxico..zmaxico (:func:`glauber_grid_from_config`).
  Seeded: every draw comes from the numpy Generator passed in.
* :func:`gaussian_grid` -- the "Gaussian-like IC" of ``ibugflg 09`` and ``11``. The manual names it and gives no
  formula or numbers; spherio takes e(x, y[, eta]) = e0 exp(-(x - x0)^2/(2 sigma_x^2) - (y - y0)^2/(2 sigma_y^2)
  [- eta^2/(2 sigma_eta^2)]) at rest, with defaults e0 = :data:`GAUSS_E0` = 10 GeV/fm^3, sigma_x = sigma_y =
  :data:`GAUSS_SIGMA` = 2.5 fm (about the r.m.s. transverse size of the entropy of a central Au+Au Glauber event,
  ~2.9 fm), sigma_eta = :data:`GAUSS_SIGMA_ETA` = 2.0; a baryon density n_B = nb0 e/e0 can be added
  (isospin-symmetric, n_u = n_d = 3 n_B/2, n_s = 0). Deterministic.
* :func:`bjorken_slab` -- a uniform energy (or entropy) density at rest in a transverse box (the whole lattice by
  default), for the Bjorken validation (PHYSICS.md 4.1). Deterministic.
* :func:`gubser_grid` -- the ideal conformal Gubser flow at tau0 (PHYSICS.md 4.2): e(tau0, r) and the radial
  velocity v_r(tau0, r) = 2 q^2 tau0 r / (1 + q^2 tau0^2 + q^2 r^2) on the lattice, boost invariant
  (v_eta = 0). Deterministic.

Lattice conventions (sites at cell centres, etc.) are those of :mod:`.grid`. The defaults of the lattice are the
option file's (25 x 25 sites on [-8, 8] fm, eta in [-6, 6]), except where a generator says otherwise.
"""

from __future__ import annotations

from typing import Any, TypedDict

import numpy as np
from numpy.typing import ArrayLike

from ..eos.base import OUT_OF_RANGE
from ..units import HBARC
from . import glauber
from .grid import ICGrid, Kind

__all__ = ["GAUSS_E0", "GAUSS_SIGMA", "GAUSS_SIGMA_ETA", "bjorken_slab", "entropy_to_energy", "gaussian_grid",
           "glauber_grid", "glauber_grid_from_config", "gubser_energy_density", "gubser_grid", "gubser_velocity"]

GAUSS_E0 = 10.0
"""Default peak energy density of :func:`gaussian_grid` [GeV/fm^3] (the manual gives none)."""
GAUSS_SIGMA = 2.5
"""Default transverse widths sigma_x = sigma_y of :func:`gaussian_grid` [fm] (the manual gives none)."""
GAUSS_SIGMA_ETA = 2.0
"""Default width in eta of :func:`gaussian_grid` in 3D (the manual gives none)."""

_LATTICE = {"nx": 25, "ny": 25, "xmin": -8.0, "xmax": 8.0, "ymin": -8.0, "ymax": 8.0, "zmin": -6.0, "zmax": 6.0}


class _Box(TypedDict):
    """The box keywords of ICGrid [fm; z: eta]."""

    xmin: float
    xmax: float
    ymin: float
    ymax: float
    zmin: float
    zmax: float


def _box(nx: int, ny: int, nz: int, xmin: float, xmax: float, ymin: float, ymax: float, zmin: float,
         zmax: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, _Box]:
    """The site coordinates (cell centres, as ICGrid.site_coordinates) and the box keywords of ICGrid."""
    for name, n in (("nx", nx), ("ny", ny), ("nz", nz)):
        if int(n) != n or n < 1:
            raise ValueError(f"{name} must be a positive integer, not {n}")
    if nz == 1 and zmin == zmax:
        z = np.array([zmin])
    else:
        if not zmax > zmin:
            raise ValueError(f"zmax = {zmax} is not above zmin = {zmin}")
        z = zmin + (np.arange(nz) + 0.5) * (zmax - zmin) / nz
    if not (xmax > xmin and ymax > ymin):
        raise ValueError(f"the box [{xmin}, {xmax}] x [{ymin}, {ymax}] is empty")
    x = xmin + (np.arange(nx) + 0.5) * (xmax - xmin) / nx
    y = ymin + (np.arange(ny) + 0.5) * (ymax - ymin) / ny
    return x, y, z, {"xmin": xmin, "xmax": xmax, "ymin": ymin, "ymax": ymax, "zmin": zmin, "zmax": zmax}


# --- (a) Monte Carlo Glauber -------------------------------------------------------------------------------------


def glauber_grid(rng: np.random.Generator, *, laproj: int = 79, maproj: int = 197, latarg: int = 79,
                 matarg: int = 197, engy: float = 200.0, bminim: float = 0.0, bmaxim: float = 0.0,
                 tau0: float = 1.0, nx: int = 25, ny: int = 25, nz: int = 1, xmin: float = -8.0, xmax: float = 8.0,
                 ymin: float = -8.0, ymax: float = 8.0, zmin: float = -6.0, zmax: float = 6.0,
                 norm: float = glauber.NORM, alpha: float = glauber.ALPHA, width: float = glauber.WIDTH,
                 eta_flat: float = glauber.ETA_FLAT, sigma_eta: float = glauber.SIGMA_ETA,
                 sigma_nn: float | None = None) -> ICGrid:
    """One Monte Carlo Glauber event as an entropy-density ICGrid at ``tau0`` [fm/c].

    The collision: :func:`.glauber.event` (Z, A of projectile and target, sqrt(s_NN) = engy [GeV], b in
    [bminim, bmaxim] [fm], sigma_nn [mb] defaulting to the energy's, the two-component fraction alpha).
    The density: :func:`.glauber.entropy_density` (2+1D: nz = 1) or :func:`.glauber.entropy_density_3d` (nz > 1)
    with norm, width [fm] and, in 3D, eta_flat and sigma_eta, on the cell centres of the lattice. So
    ``dx dy sum_ij s tau0 = norm ((1 - alpha)/2 N_part + alpha N_coll)`` (to the Gaussian cut and grid error of
    :mod:`.glauber`, for sources inside the lattice), times ``deta sum_k H(eta_k)`` in 3D.

    The .ico header records the event: bminim = bmaxim = its b, ikolmx = ikolmxx = N_coll; ``meta`` holds b, npart,
    ncoll, sigma_nn, eps2, psi2, eps3, psi3 and the deposition parameters.
    """
    x, y, z, box = _box(nx, ny, nz, xmin, xmax, ymin, ymax, zmin, zmax)
    c = glauber.event(laproj, maproj, latarg, matarg, engy, bminim, bmaxim, rng, sigma_nn=sigma_nn, alpha=alpha)
    transverse: dict[str, Any] = {"norm": norm, "alpha": alpha, "width": width, "tau0": tau0}
    if nz == 1:
        s = glauber.entropy_density(c, x, y, **transverse)[:, :, None]
    else:
        s = glauber.entropy_density_3d(c, x, y, z, eta_flat=eta_flat, sigma_eta=sigma_eta, **transverse)
    meta = {"b": c.b, "npart": c.n_part, "ncoll": c.n_coll, "sigma_nn": c.sigma_nn, "eps2": c.eps2, "psi2": c.psi2,
            "eps3": c.eps3, "psi3": c.psi3, "norm": float(norm), "alpha": float(alpha), "width": float(width)}
    if nz > 1:
        meta.update(eta_flat=float(eta_flat), sigma_eta=float(sigma_eta))
    zeros = np.zeros((3, *s.shape))
    return ICGrid(e=s, v=zeros, f=zeros, tau0=tau0, kind="entropy", laproj=laproj, maproj=maproj, latarg=latarg,
                  matarg=matarg, engy=engy, bminim=c.b, bmaxim=c.b, ikolmx=c.n_coll, ikolmxx=c.n_coll, meta=meta,
                  **box)


def glauber_grid_from_config(config: Any, rng: np.random.Generator) -> ICGrid:
    """:func:`glauber_grid` with the option file's keywords: laproj maproj latarg matarg ecms bminim bmaxim,
    tempoico, nxico..zmaxico (nz = 1 when idimension is 2), glbnorm glbalpha glbwidth etaflat sigeta."""
    col, ic = config.collision, config.ic
    nz = 1 if int(config.hydro.idimension) == 2 else int(ic.nzico)
    return glauber_grid(rng, laproj=col.laproj, maproj=col.maproj, latarg=col.latarg, matarg=col.matarg,
                        engy=col.ecms, bminim=col.bminim, bmaxim=col.bmaxim, tau0=ic.tempoico, nx=ic.nxico,
                        ny=ic.nyico, nz=nz, xmin=ic.xminico, xmax=ic.xmaxico, ymin=ic.yminico, ymax=ic.ymaxico,
                        zmin=ic.zminico, zmax=ic.zmaxico, norm=ic.glbnorm, alpha=ic.glbalpha, width=ic.glbwidth,
                        eta_flat=ic.etaflat, sigma_eta=ic.sigeta)


# --- (b) the Gaussian-like IC of ibugflg 09/11 --------------------------------------------------------------------


def gaussian_grid(*, e0: float = GAUSS_E0, sigma_x: float = GAUSS_SIGMA, sigma_y: float = GAUSS_SIGMA,
                  sigma_eta: float = GAUSS_SIGMA_ETA, x0: float = 0.0, y0: float = 0.0, nb0: float = 0.0,
                  tau0: float = 1.0, nx: int = 25, ny: int = 25, nz: int = 1, xmin: float = -8.0, xmax: float = 8.0,
                  ymin: float = -8.0, ymax: float = 8.0, zmin: float = -6.0, zmax: float = 6.0) -> ICGrid:
    """The Gaussian-like IC (ibugflg 09/11; module docstring): e [GeV/fm^3] Gaussian in x, y (and eta when
    nz > 1, centred at eta = 0), at rest; baryon density nb0 [1/fm^3] at the peak with the same profile."""
    if not (e0 >= 0.0 and sigma_x > 0.0 and sigma_y > 0.0 and sigma_eta > 0.0 and nb0 >= 0.0):
        raise ValueError("gaussian_grid needs e0 >= 0, nb0 >= 0 and positive widths")
    x, y, z, box = _box(nx, ny, nz, xmin, xmax, ymin, ymax, zmin, zmax)
    prof = (np.exp(-0.5 * ((x - x0) / sigma_x) ** 2)[:, None, None]
            * np.exp(-0.5 * ((y - y0) / sigma_y) ** 2)[None, :, None])
    prof = prof * (np.exp(-0.5 * (z / sigma_eta) ** 2)[None, None, :] if nz > 1 else np.ones((1, 1, 1)))
    f = np.zeros((3, *prof.shape))
    f[0] = f[1] = 1.5 * nb0 * prof
    return ICGrid(e=e0 * prof, v=np.zeros((3, *prof.shape)), f=f, tau0=tau0, kind="energy",
                  meta={"ic": "gaussian", "e0": float(e0), "sigma_x": float(sigma_x), "sigma_y": float(sigma_y),
                        "sigma_eta": float(sigma_eta), "nb0": float(nb0)}, **box)


# --- (c) Bjorken slab ----------------------------------------------------------------------------------------------


def bjorken_slab(value: float = 10.0, *, kind: Kind = "energy", half_width: tuple[float, float] | None = None,
                 tau0: float = 1.0, nx: int = 20, ny: int = 20, nz: int = 1, xmin: float = -5.0, xmax: float = 5.0,
                 ymin: float = -5.0, ymax: float = 5.0, zmin: float = -6.0, zmax: float = 6.0) -> ICGrid:
    """A uniform density ``value`` (e [GeV/fm^3] for kind "energy", s [1/fm^3] for "entropy") at rest on the sites
    with |x| <= a_x and |y| <= a_y (``half_width`` = (a_x, a_y) [fm]; None: every site), 0 elsewhere; uniform in eta
    when nz > 1. Default lattice: 20 x 20 cells of 0.5 fm on [-5, 5]^2."""
    if not value > 0.0:
        raise ValueError(f"bjorken_slab needs a density > 0, not {value}")
    x, y, _, box = _box(nx, ny, nz, xmin, xmax, ymin, ymax, zmin, zmax)
    e = np.full((nx, ny, nz), float(value))
    if half_width is not None:
        ax, ay = half_width
        inside = (np.abs(x)[:, None] <= ax) & (np.abs(y)[None, :] <= ay)
        e *= inside[:, :, None]
    zeros = np.zeros((3, nx, ny, nz))
    return ICGrid(e=e, v=zeros, f=zeros, tau0=tau0, kind=kind,
                  meta={"ic": "bjorken_slab", "value": float(value)}, **box)


# --- (d) Gubser flow -----------------------------------------------------------------------------------------------


def _gubser_d(tau: ArrayLike, r: ArrayLike, q: float) -> np.ndarray:
    tau = np.asarray(tau, dtype=np.float64)
    r = np.asarray(r, dtype=np.float64)
    q2 = q * q
    return 1.0 + 2.0 * q2 * (tau * tau + r * r) + q2 * q2 * (tau * tau - r * r) ** 2


def gubser_energy_density(tau: ArrayLike, r: ArrayLike, *, q: float = 1.0, e0: float = 1.0) -> np.ndarray:
    """Ideal conformal Gubser flow (PHYSICS.md 4.2): e(tau, r) [GeV/fm^3] = hbar c e0 (2q)^(8/3) / (tau^(4/3)
    [1 + 2 q^2 (tau^2 + r^2) + q^4 (tau^2 - r^2)^2]^(4/3)), e0 dimensionless, q [1/fm], tau [fm/c], r [fm] (the
    formula gives fm^-4; times hbar c: GeV/fm^3)."""
    tau = np.asarray(tau, dtype=np.float64)
    return HBARC * e0 * (2.0 * q) ** (8.0 / 3.0) / (tau ** (4.0 / 3.0) * _gubser_d(tau, r, q) ** (4.0 / 3.0))


def gubser_velocity(tau: ArrayLike, r: ArrayLike, *, q: float = 1.0) -> np.ndarray:
    """The radial velocity of Gubser flow, v_r = tanh kappa = 2 q^2 tau r / (1 + q^2 tau^2 + q^2 r^2)."""
    tau = np.asarray(tau, dtype=np.float64)
    r = np.asarray(r, dtype=np.float64)
    q2 = q * q
    return 2.0 * q2 * tau * r / (1.0 + q2 * tau * tau + q2 * r * r)


def gubser_grid(tau0: float = 1.0, q: float = 1.0, e0: float = 1.0, *, nx: int = 101, ny: int = 101, nz: int = 1,
                xmin: float = -5.05, xmax: float = 5.05, ymin: float = -5.05, ymax: float = 5.05,
                zmin: float = 0.0, zmax: float = 0.0) -> ICGrid:
    """The ideal Gubser flow at tau0 on the lattice: e = :func:`gubser_energy_density`, v_x = v_r x/r,
    v_y = v_r y/r (:func:`gubser_velocity`), v_eta = 0; the same at every eta site when nz > 1 (boost invariance;
    give zmin < zmax then). Default lattice: 101 x 101 cells of 0.1 fm, sites at x, y = -5.0, -4.9, ..., 5.0 fm.
    Needs a conformal EOS (P = e/3, e.g. ieos 04) to be the Gubser solution."""
    if not (tau0 > 0.0 and q > 0.0 and e0 > 0.0):
        raise ValueError(f"gubser_grid needs tau0, q, e0 > 0, not {tau0}, {q}, {e0}")
    x, y, _, box = _box(nx, ny, nz, xmin, xmax, ymin, ymax, zmin, zmax)
    X, Y = np.meshgrid(x, y, indexing="ij")
    r = np.hypot(X, Y)
    e = np.repeat(gubser_energy_density(tau0, r, q=q, e0=e0)[:, :, None], nz, axis=2)
    vr = gubser_velocity(tau0, r, q=q)
    with np.errstate(invalid="ignore", divide="ignore"):
        vx = np.where(r > 0.0, vr * X / r, 0.0)
        vy = np.where(r > 0.0, vr * Y / r, 0.0)
    v = np.zeros((3, nx, ny, nz))
    v[0] = vx[:, :, None]
    v[1] = vy[:, :, None]
    return ICGrid(e=e, v=v, f=np.zeros((3, nx, ny, nz)), tau0=tau0, kind="energy",
                  meta={"ic": "gubser", "q": float(q), "e0": float(e0)}, **box)


# --- entropy -> energy ---------------------------------------------------------------------------------------------


def entropy_to_energy(grid: ICGrid, eos: Any) -> ICGrid:
    """An entropy grid as an energy grid (so that it can be written as a .ico): e = the EOS's e(s, n_B) at every
    site. Sites whose state is outside the EOS (phase OUT_OF_RANGE, e.g. the far tails of a Glauber event below a
    table's first entropy) become empty (e = 0), as setin() would throw them away; their number is
    ``meta["eos_dropped"]``. An energy grid is returned unchanged."""
    if grid.kind == "energy":
        return grid
    st = eos.at_s(grid.e, grid.baryon)
    out = (np.asarray(st.phase) == OUT_OF_RANGE) & (grid.e > 0.0)
    e = np.where(out | (grid.e == 0.0), 0.0, np.asarray(st.e, dtype=np.float64))
    meta = dict(grid.meta)
    meta["eos_dropped"] = int(np.count_nonzero(out))
    fields = {k: getattr(grid, k) for k in grid.__dataclass_fields__ if k not in ("e", "kind", "meta")}
    return ICGrid(e=e, kind="energy", meta=meta, **fields)
