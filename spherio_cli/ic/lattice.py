"""config() / latt() / setin() / newvel(): SPH particles from a lattice initial condition (manual, section IV).

config() divides space into the lattice of the IC (nxico x nyico x nzico sites on the box xminico..zmaxico at
tau0 = tempoico), latt() loops over its sites and setin() gives the SPH particle sitting on each site its four-velocity
and its entropy, baryon number, strangeness and electric charge. Here the loop is vectorised
(:func:`to_particles`, no Python loop over sites) and starts from an :class:`~spherio_cli.ic.grid.ICGrid`, whatever
made it (a .ico file, TRENTo, the built-in generators of :mod:`.generators`).

setin(), site by site (the manual's order):

1. **Velocity.** The .ico gives the rest-frame energy density IcoE and the velocity IcoV = (v_x, v_y, v_eta), so
   u = gamma (v_x, v_y, tau0 v_eta), gamma = 1/sqrt(1 - |v_local|^2) (the convention of :mod:`.grid`). When an IC
   supplies the energy-momentum tensor instead, newvel() (:func:`newvel`) solves the Landau condition
   T^mu_nu u^nu = e u^mu for e and u; :func:`grid_from_tmunu` turns such a tensor field into an ICGrid.
2. **Flavour densities** from IcoF = net (n_u, n_d, n_s) in the rest frame: n_B = (n_u + n_d + n_s)/3,
   n_S = -n_s, n_Q = (2 n_u - n_d - n_s)/3 (:attr:`ICGrid.baryon` ...).
3. **rfactor().** The manual's "energy rescaling factor as a function of the spatial coordinate eta"
   (:mod:`.rfactor`): the rest-frame energy density is multiplied by R(eta) of the site (eta = 0 in 2+1D). For an
   entropy grid (``kind == "entropy"``) the factor still multiplies the *energy* density: e = R e_EOS(s, n_B),
   then s is that of e. The flavour densities are not rescaled (the manual rescales the energy only).
4. **Thermodynamics** from the EOS at (e, n_B) (``eos.at_e``) for an energy grid, at (s, n_B) (``eos.at_s``) for an
   entropy grid.
5. **Selection.** A site with e = 0 (s = 0) has no particle. A particle "beyond the boundary of the EOS (its phase
   is indeterminable)", phase OUT_OF_RANGE, is thrown away (counted in the report). One colder than ``tempfinal``
   but inside the EOS is kept aside: the manual's "ic" arrays, "stored for future use" and excluded from the EOM
   (the second SPHState returned). The others are the fluid.
6. **SPH charges** (PHYSICS.md 1.2): nu_i = s gamma tau0 dx dy [deta], the entropy of the cell in the reference
   density sigma* = tau gamma s, so sum_i nu_i is the lattice integral of s gamma tau0 dV; likewise
   nb_i = n_B gamma tau0 dV, ns_i = n_S gamma tau0 dV, nq_i = n_Q gamma tau0 dV. In 2+1D (one eta site, dim 2,
   eta = 0 for every particle) dV = dx dy and every charge is per unit eta; the IC's v_eta is then ignored (Bjorken
   flow has u^eta = 0; the report counts the sites where it was not 0).

The initial transverse boosts of settrinimode() and the Mach-cone particle of machconeini() act on the particles
afterwards (:mod:`.boost`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..eos.base import OUT_OF_RANGE
from ..state import SPHState
from .grid import ICGrid

__all__ = ["LatticeReport", "grid_from_tmunu", "newvel", "perfect_fluid_tmunu", "site_charges", "to_particles"]

METRIC = np.diag([1.0, -1.0, -1.0, -1.0])
"""g_{mu nu} of the local orthonormal frame (tau, x, y, tau eta), signature (+ - - -)."""

NEWTON_STEPS = 3
"""Newton steps of :func:`newvel` after the eigenvector guess (quadratic convergence: 2 suffice)."""


# --- newvel(): Landau matching -----------------------------------------------------------------------------------


def perfect_fluid_tmunu(e: ArrayLike, P: ArrayLike, u: ArrayLike) -> np.ndarray:
    """T^{mu nu} = (e + P) u^mu u^nu - P g^{mu nu} (..., 4, 4) of a perfect fluid, spatial u (..., 3), local frame."""
    e = np.asarray(e, dtype=np.float64)
    P = np.asarray(P, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)
    g = np.sqrt(1.0 + np.einsum("...i,...i->...", u, u))
    U = np.concatenate([g[..., None], u], axis=-1)
    return (e + P)[..., None, None] * U[..., :, None] * U[..., None, :] - P[..., None, None] * METRIC


def _eigen_guess(T: np.ndarray) -> np.ndarray:
    """The velocity v (N, 3) of the timelike eigenvector of T^mu_nu = T^{mu lambda} g_{lambda nu} (NaN if none)."""
    lam, vec = np.linalg.eig(T @ METRIC)
    re = vec.real
    norm2 = np.einsum("nik,nik->nk", re, re)
    minkowski = re[:, 0, :] ** 2 - np.einsum("nik,nik->nk", re[:, 1:, :], re[:, 1:, :])
    scale = np.max(np.abs(lam), axis=1, keepdims=True)
    real = np.abs(lam.imag) <= 1e-9 * np.maximum(scale, np.finfo(np.float64).tiny)
    score = np.where(real & (norm2 > 0.0), minkowski / np.where(norm2 > 0.0, norm2, 1.0), -np.inf)
    k = np.argmax(score, axis=1)
    best = np.take_along_axis(re, k[:, None, None], axis=2)[:, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        v = best[:, 1:] / best[:, :1]
    v[np.take_along_axis(score, k[:, None], axis=1)[:, 0] <= 0.0] = np.nan
    return v


def newvel(tmunu: ArrayLike, *, steps: int = NEWTON_STEPS) -> tuple[np.ndarray, np.ndarray]:
    """newvel(): solve the Landau condition T^mu_nu u^nu = e u^mu, vectorised over sites.

    ``tmunu`` (..., 4, 4) holds the contravariant T^{mu nu} in the local orthonormal frame of Milne coordinates,
    components (tau, x, y, tau eta) (so T^{tau eta} enters as tau T^{tau eta}, T^{eta eta} as tau^2 T^{eta eta}),
    symmetric (it is symmetrised). Returns ``(e, u)``: the rest-frame energy density e (...) in the unit of T and the
    four-velocity u^mu (..., 4) = (gamma, u^x, u^y, tau u^eta). A zero tensor gives e = 0, u = (1, 0, 0, 0); a tensor
    without a timelike eigenvector (not a fluid) gives NaN.

    Method: the timelike eigenvector of T^mu_nu (numpy.linalg.eig) as a first guess of v = u/gamma, then Newton steps
    on F(v) = T^{0i} - T^{ij} v^j - e(v) v^i = 0 with e(v) = T^{00} - T^{0j} v^j (the space and time components of
    the Landau condition divided by gamma), whose residual is summed in long double: the eigenvectors of a boosted
    tensor are good to ~ eps gamma^4 only (1e-10 at |v| = 0.999), the Newton steps to ~ eps gamma^2 where long
    double is wider than double (x86-64). The input itself limits the answer: a tensor whose entries carry relative
    round-off eps determines e and u only to ~ eps gamma^4.
    """
    T = np.asarray(tmunu, dtype=np.float64)
    if T.ndim < 2 or T.shape[-2:] != (4, 4):
        raise ValueError(f"newvel: T^mu^nu must have shape (..., 4, 4), not {T.shape}")
    shape = T.shape[:-2]
    T = T.reshape(-1, 4, 4)
    T = 0.5 * (T + np.swapaxes(T, 1, 2))
    n = T.shape[0]
    e = np.zeros(n)
    u = np.zeros((n, 4))
    u[:, 0] = 1.0
    live = np.any(T != 0.0, axis=(1, 2))
    if live.any():
        Tl = T[live]
        v = _eigen_guess(Tl)
        ok = np.all(np.isfinite(v), axis=1)
        v[~ok] = 0.0
        LD = np.longdouble
        TL = Tl.astype(LD)
        E, M, S = TL[:, 0, 0], TL[:, 0, 1:], TL[:, 1:, 1:]
        Mf, Sf = Tl[:, 0, 1:], Tl[:, 1:, 1:]
        eye = np.eye(3)
        for _ in range(steps):
            vl = v.astype(LD)
            el = E - np.einsum("ni,ni->n", M, vl)
            F = M - np.einsum("nij,nj->ni", S, vl) - el[:, None] * vl
            J = -Sf - el.astype(np.float64)[:, None, None] * eye + v[:, :, None] * Mf[:, None, :]
            with np.errstate(all="ignore"):
                try:
                    dv = np.linalg.solve(J, F.astype(np.float64)[..., None])[..., 0]
                except np.linalg.LinAlgError:  # a singular Jacobian (e + P = 0) at some site: solve one by one
                    rhs = F.astype(np.float64)
                    dv = np.stack([np.linalg.lstsq(j, f, rcond=None)[0] for j, f in zip(J, rhs, strict=True)])
            v = (vl - dv.astype(LD)).astype(np.float64)
        el = (E - np.einsum("ni,ni->n", M, v.astype(LD))).astype(np.float64)
        v2 = np.einsum("ni,ni->n", v, v)
        ok &= np.isfinite(el) & np.isfinite(v2) & (v2 < 1.0)
        with np.errstate(all="ignore"):
            gam = 1.0 / np.sqrt(1.0 - v2)
        ul = np.concatenate([gam[:, None], gam[:, None] * v], axis=1)
        el[~ok] = np.nan
        ul[~ok] = np.nan
        e[live] = el
        u[live] = ul
    return e.reshape(shape), u.reshape((*shape, 4))


def grid_from_tmunu(tmunu: ArrayLike, *, tau0: float, xmin: float, xmax: float, ymin: float, ymax: float,
                    zmin: float, zmax: float, f: ArrayLike | None = None, **header: object) -> ICGrid:
    """An energy ICGrid from a tensor field: newvel() at every site of ``tmunu`` (nx, ny, nz, 4, 4) (local frame,
    see :func:`newvel`), e = the Landau energy density, v = (u^x, u^y, tau0 u^eta)/gamma with v_eta = that / tau0.

    ``f`` (3, nx, ny, nz) are the rest-frame net (n_u, n_d, n_s) densities (zero by default); ``header`` goes to
    ICGrid (laproj, engy, ...). Round-off negatives of e down to -1e-12 T^{00} become 0; a site without a timelike
    eigenvector or with e < 0 is an error (ValueError naming the site).
    """
    T = np.asarray(tmunu, dtype=np.float64)
    if T.ndim != 5 or T.shape[-2:] != (4, 4):
        raise ValueError(f"grid_from_tmunu: the tensor field must have shape (nx, ny, nz, 4, 4), not {T.shape}")
    e, u = newvel(T)
    e = np.where((e < 0.0) & (e >= -1e-12 * np.abs(T[..., 0, 0])), 0.0, e)
    bad = ~np.isfinite(e) | (e < 0.0)
    if bad.any():
        site = [int(i) for i in np.argwhere(bad)[0]]
        raise ValueError(f"grid_from_tmunu: T^mu^nu at site [ix, iy, iz] = {site} (0-based) is not that of a fluid "
                         "(no timelike eigenvector with e >= 0)")
    v = np.moveaxis(u[..., 1:] / u[..., :1], -1, 0).copy()
    v[2] /= tau0
    f = np.zeros((3, *e.shape)) if f is None else np.asarray(f)
    return ICGrid(e=e, v=v, f=f, tau0=tau0, xmin=xmin, xmax=xmax, ymin=ymin, ymax=ymax, zmin=zmin, zmax=zmax,
                  kind="energy", **header)  # type: ignore[arg-type]


# --- config() / latt() / setin() ---------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class LatticeReport:
    """What latt() / setin() did with the sites (for ztr.data; :meth:`lines`).

    n_sites: lattice sites; n_empty: sites with e = 0 (s = 0), rescaled ones included; n_particles: SPH particles of
    the fluid; n_aside: particles colder than tempfinal kept aside (the "ic" arrays); n_dropped: particles outside
    the EOS (phase OUT_OF_RANGE) thrown away; n_veta_ignored: sites of a 2+1D IC with v_eta != 0 (ignored);
    entropy, entropy_aside: sum nu of the fluid and of the aside particles (per unit eta in 2+1D); baryon,
    strangeness, charge: the fluid's totals; energy, energy_aside: sum over the fluid (the aside particles) of
    T^{tau tau} tau0 dV [GeV] (per unit eta in 2+1D), T^{tau tau} = (e + P) gamma^2 - P, at the lattice sites' own
    densities; e_max [GeV/fm^3], T_max [GeV]: the fluid's maxima;
    dropped_max: the largest IC density (grid.e, in the grid's unit, before rfactor) among the dropped sites
    (0 if none); tempfinal [GeV]; rfactor: the factor's label; dim, tau0, dV (dx dy [deta]); sites,
    sites_aside: the flat (C-order) lattice index of each fluid / aside particle.
    """

    n_sites: int
    n_empty: int
    n_particles: int
    n_aside: int
    n_dropped: int
    n_veta_ignored: int
    entropy: float
    entropy_aside: float
    baryon: float
    strangeness: float
    charge: float
    energy: float
    energy_aside: float
    e_max: float
    T_max: float
    dropped_max: float
    tempfinal: float
    dim: int
    tau0: float
    dV: float
    rfactor: str
    sites: np.ndarray
    sites_aside: np.ndarray

    def lines(self) -> list[str]:
        """The report as lines for ztr.data."""
        per = " per unit eta" if self.dim == 2 else ""
        total = self.n_particles + self.n_aside
        out = [
            f"latt/setin: {self.n_sites} lattice sites, dim {self.dim}, tau0 = {self.tau0:g} fm/c, dV = {self.dV:.6g}",
            f"  SPH particles: {total} = {self.n_particles} at or above tempfinal = {self.tempfinal:g} GeV at their "
            f"lattice site + {self.n_aside} colder there (kept aside; the hydro counts again with the SPH densities),"
            f" {self.n_dropped} thrown away (outside the EOS), {self.n_empty} empty sites",
            f"  rfactor: {self.rfactor}",
            f"  entropy{per}: {self.entropy + self.entropy_aside:.10g} (all SPH particles, the hydro's S) = "
            f"{self.entropy:.10g} + {self.entropy_aside:.10g} (aside)",
            f"  energy{per} at the lattice sites' densities: {self.energy + self.energy_aside:.10g} GeV = "
            f"{self.energy:.10g} + {self.energy_aside:.10g} (aside); baryon number {self.baryon:.10g}, strangeness "
            f"{self.strangeness:.10g}, charge {self.charge:.10g}",
            f"  e_max = {self.e_max:.6g} GeV/fm^3, T_max = {self.T_max:.6g} GeV",
        ]
        if self.n_dropped:
            out.append(f"  WARNING: {self.n_dropped} sites outside the EOS thrown away (largest IC density there "
                       f"{self.dropped_max:.6g})")
        if self.n_veta_ignored:
            out.append(f"  WARNING: v_eta != 0 at {self.n_veta_ignored} sites of a 2+1D IC: ignored (Bjorken flow)")
        return out


def site_charges(density: ArrayLike, gamma: ArrayLike, tau0: float, dV: float) -> np.ndarray:
    """The SPH charge of a cell: density * gamma * tau0 * dV (nu_i from s, nb_i from n_B, ...; PHYSICS.md 1.2)."""
    return np.asarray(density, dtype=np.float64) * np.asarray(gamma, dtype=np.float64) * (tau0 * dV)


def _dimension(grid: ICGrid, dim: int | None) -> int:
    want = 2 if grid.boost_invariant else 3
    if dim is None:
        return want
    if dim not in (2, 3):
        raise ValueError(f"to_particles: dim must be 2 or 3, not {dim}")
    if dim != want:
        if dim == 2:
            raise ValueError(f"to_particles: a 2+1D run (idimension 2) needs a 2-dimensional IC (nzico = 1), "
                             f"not {grid.nz} sites in eta")
        raise ValueError("to_particles: a 3+1D run (idimension 3) needs more than one lattice site in eta; "
                         "this IC is boost invariant (nzico = 1)")
    return dim


def to_particles(grid: ICGrid, eos: object, *, tempfinal: float, rfactor: Callable[[np.ndarray], ArrayLike]
                 | None = None, hxy: float = 1.0, het: float = 1.0,
                 dim: int | None = None) -> tuple[SPHState, SPHState, LatticeReport]:
    """config() / latt() / setin(): one SPH particle per lattice site with e > 0 (s > 0 for an entropy grid).

    Returns ``(fluid, aside, report)``: the SPH particles at tau0 = grid.tau0 that enter the EOM, those colder than
    ``tempfinal`` [GeV] kept aside (the manual's "ic" arrays), and a :class:`LatticeReport`. ``eos`` is an EOS of
    :mod:`spherio_cli.eos` (``at_e``, ``at_s``); ``rfactor`` a function of eta (an :class:`~.rfactor.RFactor`; None
    is the unit factor); ``hxy``, ``het`` the smoothing lengths stored in the states; ``dim`` 2 or 3 (None: 2 for a
    grid with one eta site, else 3; a mismatch is a ValueError). The module docstring gives setin()'s steps.

    Particles are in the C order of the lattice (iz fastest), fluid ``ident`` 0..N-1 and aside N..N+M-1.
    """
    dim = _dimension(grid, dim)
    if not tempfinal >= 0.0:
        raise ValueError(f"to_particles: tempfinal must be >= 0 GeV, not {tempfinal}")
    tau0 = grid.tau0
    dx, dy, deta = grid.spacing
    dV = dx * dy * (deta if dim == 3 else 1.0)

    dens = grid.e.ravel()
    sites = np.flatnonzero(dens > 0.0)
    n_sites = dens.size
    x_ax, y_ax, z_ax = grid.site_coordinates()
    ix, iy, iz = np.unravel_index(sites, grid.shape)
    x, y = x_ax[ix], y_ax[iy]
    eta = z_ax[iz] if dim == 3 else np.zeros(sites.size)

    vx, vy = grid.v[0].ravel()[sites], grid.v[1].ravel()[sites]
    veta = tau0 * grid.v[2].ravel()[sites]
    n_veta_ignored = 0
    if dim == 2:
        n_veta_ignored = int(np.count_nonzero(veta))
        veta = np.zeros_like(veta)
    gamma = 1.0 / np.sqrt(1.0 - (vx * vx + vy * vy + veta * veta))
    u = np.stack([gamma * vx, gamma * vy, gamma * veta], axis=1)

    nB = grid.baryon.ravel()[sites]
    nS = grid.strangeness.ravel()[sites]
    nQ = grid.charge.ravel()[sites]
    d = dens[sites]

    label = "rfactor_unit (1)"
    if rfactor is None:
        st = eos.at_e(d, nB) if grid.kind == "energy" else eos.at_s(d, nB)  # type: ignore[attr-defined]
    else:
        label = str(getattr(rfactor, "label", None) or getattr(rfactor, "name", None) or repr(rfactor))
        R = np.broadcast_to(np.asarray(rfactor(eta), dtype=np.float64), eta.shape)
        if not (np.all(np.isfinite(R)) and np.all(R >= 0.0)):
            raise ValueError(f"to_particles: the rescaling factor {label} must be finite and >= 0 at every site")
        if grid.kind == "energy":
            e_site = d * R
        else:
            st0 = eos.at_s(d, nB)  # type: ignore[attr-defined]
            e_site = np.where(st0.phase == OUT_OF_RANGE, np.nan, st0.e) * R
        rescaled_empty = e_site == 0.0
        st = eos.at_e(np.where(np.isnan(e_site), 0.0, e_site), nB)  # type: ignore[attr-defined]
        phase = np.where(np.isnan(e_site), OUT_OF_RANGE, np.asarray(st.phase))
        keep = ~rescaled_empty
        st = type(st)(**{k: np.asarray(getattr(st, k))[keep] for k in st.__dataclass_fields__ if k != "phase"},
                      phase=phase[keep])
        sites, x, y, eta, u, gamma, nB, nS, nQ, d = (a[keep] for a in (sites, x, y, eta, u, gamma, nB, nS, nQ, d))

    phase = np.asarray(st.phase)
    T = np.asarray(st.T, dtype=np.float64)
    out = phase == OUT_OF_RANGE
    cold = ~out & (T < tempfinal)
    fluid = ~out & ~cold

    s = np.asarray(st.s, dtype=np.float64)
    nu = site_charges(s, gamma, tau0, dV)
    nb = site_charges(nB, gamma, tau0, dV)
    ns = site_charges(nS, gamma, tau0, dV)
    nq = site_charges(nQ, gamma, tau0, dV)
    pos = np.stack([x, y, eta], axis=1)

    def state(m: np.ndarray, first: int) -> SPHState:
        return SPHState(tau=tau0, pos=pos[m], u=u[m], nu=nu[m], nb=nb[m], ns=ns[m], nq=nq[m], dim=dim, hxy=hxy,
                        het=het, ident=first + np.arange(int(np.count_nonzero(m)), dtype=np.int64))

    live = state(fluid, 0)
    aside = state(cold, len(live))
    e_st = np.asarray(st.e, dtype=np.float64)
    P = np.asarray(st.P, dtype=np.float64)
    report = LatticeReport(
        n_sites=n_sites, n_empty=n_sites - sites.size, n_particles=len(live), n_aside=len(aside),
        n_dropped=int(np.count_nonzero(out)), n_veta_ignored=n_veta_ignored, entropy=float(np.sum(nu[fluid])),
        entropy_aside=float(np.sum(nu[cold])), baryon=float(np.sum(nb[fluid])),
        strangeness=float(np.sum(ns[fluid])), charge=float(np.sum(nq[fluid])),
        energy=float(np.sum(((e_st + P) * gamma**2 - P)[fluid]) * tau0 * dV),
        energy_aside=float(np.sum(((e_st + P) * gamma**2 - P)[cold]) * tau0 * dV),
        e_max=float(e_st[fluid].max(initial=0.0)), T_max=float(T[fluid].max(initial=0.0)),
        dropped_max=float(d[out].max(initial=0.0)), tempfinal=float(tempfinal), dim=dim, tau0=tau0, dV=dV,
        rfactor=label, sites=sites[fluid], sites_aside=sites[cold])
    return live, aside, report
