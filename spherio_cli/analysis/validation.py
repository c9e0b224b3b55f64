"""Set-ups and error measures for validating the SPH hydro against the analytic solutions of :mod:`.analytic`
(PHYSICS.md 4): shared by ``tests/physics/test_{gubser,shock_tube}.py`` and ``validation/run.py``.

Every set-up is for a conformal EOS kernel (the massless pion gas of ieos 04 in the tests): T = T1 s^{1/3} and
e = e1 s^{4/3}, with T1 and e1 read from the kernel at s = 1 fm^-3 (:func:`conformal`).

- :func:`lattice`: cell-centred square lattice positions;
- :func:`bjorken_slab`: a uniform slab at rest (PHYSICS.md 4.1);
- :func:`gubser_state`, :func:`gubser_errors`: ideal Gubser flow in 2+1D (PHYSICS.md 4.2) and the L1 errors;
- :func:`shock_tube_state`, :func:`shock_tube_measure`: the Cartesian 1D Riemann problem (PHYSICS.md 4.3);
- :func:`sph_fluid`: the SPH thermodynamic state of every particle of an :class:`SPHState`;
- :func:`l1`: the relative L1 error sum |a - a_ref| / sum |a_ref|;
- :func:`deformed_gaussian`, :func:`eps_p_history`: the flow response of a smooth elliptic state (any EOS), and the
  complex momentum anisotropy eps_p(tau) of an evolution with every particle kept (docs/validation/flow.md).

Importing this module imports the hydro (numba).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from .. import analytic
from ..eos.base import Kernel
from ..hydro import eom
from ..hydro.transport import Transport
from ..numerics import sph
from ..state import Particles, SPHState
from ..units import HBARC3


@dataclass(frozen=True)
class Conformal:
    """T = T1 s^{1/3} [GeV] and e = e1 s^{4/3} [GeV/fm^3] (s in fm^-3): a conformal EOS read off its kernel."""

    T1: float
    e1: float

    def s_of_T(self, T: np.ndarray | float) -> np.ndarray:
        return (np.asarray(T, dtype=np.float64) / self.T1) ** 3

    def s_of_e(self, e: np.ndarray | float) -> np.ndarray:
        return (np.asarray(e, dtype=np.float64) / self.e1) ** 0.75

    @property
    def c(self) -> float:
        """P = c T^4 in natural units: e = 3 c T^4/(hbar c)^3."""
        return self.e1 * HBARC3 / (3.0 * self.T1**4)


def conformal(kernel: Kernel) -> Conformal:
    """T1 and e1 of a conformal EOS kernel, from the lookup at s = 1 fm^-3 (the caller's kernel must be conformal:
    checked at s = 8, where T must double and e grow 16-fold)."""
    fl = eom.fluid(1.0, np.array([1.0, 8.0]), np.zeros((2, 3)), np.ones(2), np.zeros(2), kernel)
    T1, e1 = float(fl.T[0]), float(fl.e[0])
    if abs(fl.T[1] / (2.0 * T1) - 1.0) > 1e-6 or abs(fl.e[1] / (16.0 * e1) - 1.0) > 1e-6:
        raise ValueError("validation.conformal: the EOS kernel is not conformal (T ~ s^(1/3), e ~ s^(4/3))")
    return Conformal(T1, e1)


def lattice(half: float, dx: float, dim: int = 2) -> np.ndarray:
    """(N, 3) positions (x, y, 0) of the cell centres of a square lattice of spacing dx on [-half, half]^2
    (dim 2), or (x, 0, 0) on [-half, half] (dim 1): n = round(2 half/dx) cells per side, centred on 0."""
    n = round(2.0 * half / dx)
    g = (np.arange(n) + 0.5 - 0.5 * n) * dx
    if dim == 1:
        pos = np.zeros((g.size, 3))
        pos[:, 0] = g
        return pos
    x, y = np.meshgrid(g, g, indexing="ij")
    pos = np.zeros((x.size, 3))
    pos[:, 0], pos[:, 1] = x.ravel(), y.ravel()
    return pos


def sph_fluid(state: SPHState, kernel: Kernel) -> eom.Fluid:
    """The SPH thermodynamic state of the particles: sigma* = sum_b nu_b W_ab, then (with the state's u) the EOS at
    s = sigma*/(tau gamma) (2+1D) or s = sigma*/gamma (dim 1, Cartesian: no tau factor; PHYSICS.md 1.2)."""
    sigma = sph.density(state.pos, state.nu, state.hxy, state.het, state.dim, np.empty(len(state)))
    mom = eom.momentum_from_u(state.tau, sigma, state.u, state.nu, state.nb, kernel, state.dim)
    return eom.fluid(state.tau, sigma, mom, state.nu, state.nb, kernel, state.dim)


def l1(a: np.ndarray, ref: np.ndarray) -> float:
    """Relative L1 error sum |a - ref| / sum |ref|."""
    return float(np.sum(np.abs(a - ref)) / np.sum(np.abs(ref)))


def bjorken_slab(kernel: Kernel, half: float, dx: float, hdx: float = 1.75, T0: float = 0.3,
                 tau0: float = 1.0) -> SPHState:
    """A uniform square slab |x|, |y| < half at rest with T = T0 [GeV] at tau0 [fm] on a lattice of spacing dx,
    h = hdx dx: nu = s0 tau0 dx^2 (PHYSICS.md 1.2, 4.1)."""
    pos = lattice(half, dx)
    n = pos.shape[0]
    s0 = float(conformal(kernel).s_of_T(T0))
    zero = np.zeros(n)
    return SPHState(tau0, pos, np.zeros((n, 3)), np.full(n, s0 * tau0 * dx * dx), zero, zero, zero, 2, hdx * dx, 1.0)


@dataclass(frozen=True)
class Gubser:
    """Ideal Gubser flow parameters (PHYSICS.md 4.2): q [fm^-1], the dimensionless T0hat; T(tau = 1/q, r = 0) =
    hbar c q T0hat (T0hat = 2.5, q = 1: 0.49 GeV)."""

    q: float = 1.0
    T0hat: float = 2.5

    def T(self, tau: float, r: np.ndarray) -> np.ndarray:
        return analytic.gubser_T(tau, r, self.q, self.T0hat)

    def e(self, tau: float, r: np.ndarray, c: float) -> np.ndarray:
        return analytic.gubser_e(tau, r, self.q, analytic.gubser_e0hat(self.T0hat, c))

    def ur(self, tau: float, r: np.ndarray) -> np.ndarray:
        return analytic.gubser_ur(tau, r, self.q)


def gubser_state(kernel: Kernel, half: float, dx: float, hdx: float, flow: Gubser = Gubser(),
                 tau0: float = 1.0, match: int = 0) -> SPHState:
    """Gubser flow at tau0 as SPH particles on the cell centres of a lattice of spacing dx on [-half, half]^2,
    h = hdx dx: s from the analytic T, u = u^r (x, y)/r, nu = s gamma tau0 dx^2 (PHYSICS.md 1.2, 4.2). Outside the
    square is vacuum."""
    pos = lattice(half, dx)
    n = pos.shape[0]
    r = np.hypot(pos[:, 0], pos[:, 1])
    s = conformal(kernel).s_of_T(flow.T(tau0, r))
    ur = flow.ur(tau0, r)
    u = np.zeros((n, 3))
    with np.errstate(invalid="ignore", divide="ignore"):
        u[:, 0] = np.where(r > 0.0, ur * pos[:, 0] / r, 0.0)
        u[:, 1] = np.where(r > 0.0, ur * pos[:, 1] / r, 0.0)
    gamma = np.sqrt(1.0 + ur * ur)
    zero = np.zeros(n)
    nu = s * gamma * tau0 * dx * dx
    nu = match_density(pos, nu, s * gamma * tau0, hdx * dx, 2, match)
    return SPHState(tau0, pos, u, nu, zero, zero, zero, 2, hdx * dx, 1.0)


def match_density(pos: np.ndarray, nu: np.ndarray, target: np.ndarray, h: float, dim: int,
                  iterations: int) -> np.ndarray:
    """nu rescaled ``iterations`` times by target/sigma*, sigma*_a = sum_b nu_b W_ab: the fixed point makes the SPH
    density equal ``target`` at every particle (the smoothing of the initial profile by the kernel undone)."""
    nu = nu.copy()
    for _ in range(iterations):
        nu *= target / sph.density(pos, nu, h, 1.0, dim, np.empty(pos.shape[0]))
    return nu


def gubser_errors(state: SPHState, kernel: Kernel, flow: Gubser = Gubser(),
                  rmax: float = 3.0) -> dict[str, float]:
    """L1 relative errors (:func:`l1`) of the SPH e (from :func:`sph_fluid`) and u^x (the state's) against the
    analytic Gubser flow over the particles with r < rmax: {"e": ..., "ux": ..., "n": particle count}."""
    fl = sph_fluid(state, kernel)
    r = np.hypot(state.pos[:, 0], state.pos[:, 1])
    sel = r < rmax
    c = conformal(kernel).c
    e_an = flow.e(state.tau, r[sel], c)
    with np.errstate(invalid="ignore", divide="ignore"):
        ux_an = np.where(r[sel] > 0.0, flow.ur(state.tau, r[sel]) * state.pos[sel, 0] / r[sel], 0.0)
    return {"e": l1(fl.e[sel], e_an), "ux": l1(state.u[sel, 0], ux_an), "n": int(sel.sum())}


@dataclass(frozen=True)
class ShockTube:
    """The conformal Riemann problem of PHYSICS.md 4.3 in Cartesian 1D: e_L [GeV/fm^3] for x < x0, e_R for x > x0,
    at rest at the time t0 (the clock starts at t0 > 0, and xi = (x - x0)/(t - t0))."""

    e_l: float = 10.0
    e_r: float = 1.0
    x0: float = 0.0
    t0: float = 1.0

    def exact(self, t: float, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return analytic.riemann((np.asarray(x) - self.x0) / (t - self.t0), self.e_l, self.e_r)


def shock_tube_state(kernel: Kernel, half: float, dx_r: float, hdx: float, tube: ShockTube = ShockTube()) -> SPHState:
    """The shock tube at t = tube.t0 (:func:`riemann_state` with the conformal kernel's s(e))."""
    eos = conformal(kernel)
    return riemann_state(float(eos.s_of_e(tube.e_l)), float(eos.s_of_e(tube.e_r)), half, dx_r, hdx, tube.x0, tube.t0)


def riemann_state(s_l: float, s_r: float, half: float, dx_r: float, hdx: float, x0: float = 0.0,
                  t0: float = 1.0) -> SPHState:
    """A 1D Riemann problem at rest at t = t0 with entropy densities s_l for x < x0 and s_r for x > x0, as particles
    of equal entropy nu = s_R dx_R on [x0 - half, x0 + half] (dim 1: sigma* = gamma s, no tau factor): spacing dx_R
    on the right and dx_R s_R/s_L on the left, so that the particles of a plateau (left and right ones alike) have
    one spacing and the SPH density has no spurious contact; h = hdx dx_R (the coarser side). The discontinuity is
    sharp on the particles (the SPH sum smears it over ~2h)."""
    dx_l = dx_r * s_r / s_l
    left = x0 - (np.arange(int(half / dx_l)) + 0.5)[::-1] * dx_l
    right = x0 + (np.arange(int(half / dx_r)) + 0.5) * dx_r
    n = left.size + right.size
    pos = np.zeros((n, 3))
    pos[:, 0] = np.concatenate([left, right])
    zero = np.zeros(n)
    return SPHState(t0, pos, np.zeros((n, 3)), np.full(n, s_r * dx_r), zero, zero, zero, 1, hdx * dx_r, 1.0)


def shock_tube_measure(state: SPHState, kernel: Kernel, tube: ShockTube = ShockTube(),
                       margin: float = 4.0) -> dict[str, float]:
    """Compare an evolved shock tube with PHYSICS.md 4.3 at t = state.tau:

    - ``e_rel``, ``v_rel``: the SPH e and v = u/gamma averaged over the particles of the plateau farther than
      ``margin`` h from its ends (xi_t and v_sh), relative to the analytic e_p and v_p, minus 1;
      ``e_maxdev``, ``v_maxdev``: the largest |e/e_p - 1|, |v/v_p - 1| there (ideal entropy SPH produces no entropy
      at the shock, so the particles behind it ring);
    - ``shock_h``: the shock position (where e, scanned from the right, first exceeds (e_p + e_R)/2, interpolated
      linearly between particles) minus x0 + v_sh (t - t0), in units of h;
    - ``fan_l1``: the L1 error of e (:func:`l1`) over the rarefaction fan, ``margin`` h inside its ends."""
    fl = sph_fluid(state, kernel)
    x, h, dt = state.pos[:, 0], state.hxy, state.tau - tube.t0
    e_p, v_p, xi_t, v_sh = analytic.riemann_plateau(tube.e_l, tube.e_r)
    v = fl.u[:, 0] / fl.gamma
    lo, hi = tube.x0 + xi_t * dt + margin * h, tube.x0 + v_sh * dt - margin * h
    sel = (x > lo) & (x < hi)
    order = np.argsort(x)
    xs, es = x[order], fl.e[order]
    half = 0.5 * (e_p + tube.e_r)
    above = np.nonzero(es > half)[0]
    i = int(above[-1]) if above.size else -1
    x_sh = xs[i] + (xs[i + 1] - xs[i]) * (es[i] - half) / (es[i] - es[i + 1]) if 0 <= i < xs.size - 1 else np.nan
    fan = (x > tube.x0 - dt / analytic.SQRT3 + margin * h) & (x < tube.x0 + xi_t * dt - margin * h)
    e_fan, _ = tube.exact(state.tau, x[fan])
    return {"e_rel": float(np.mean(fl.e[sel]) / e_p - 1.0), "v_rel": float(np.mean(v[sel]) / v_p - 1.0),
            "e_maxdev": float(np.max(np.abs(fl.e[sel] / e_p - 1.0))),
            "v_maxdev": float(np.max(np.abs(v[sel] / v_p - 1.0))),
            "shock_h": float((x_sh - (tube.x0 + v_sh * dt)) / h), "fan_l1": l1(fl.e[fan], e_fan),
            "n_plateau": int(sel.sum())}


def deformed_gaussian(eos: object, eps2: float, *, T0: float = 0.4, tau0: float = 0.6, dx: float = 0.1,
                      h: float = 0.4, extent: float = 10.0, sigma_x: float = 2.0) -> SPHState:
    """A smooth elliptic initial state at rest: e = e0 exp(-x^2/(2 sx^2) - y^2/(2 sy^2)) with sy = sx sqrt((1 +
    eps2)/(1 - eps2)) (so that eps_2 = (<y^2> - <x^2>)/(<y^2> + <x^2>) of e is ``eps2``), e0 the EOS's e at ``T0``
    [GeV], at tau0 [fm/c], as 2+1D SPH particles on a lattice of spacing dx [fm] over [-extent, extent]^2 with
    smoothing length h [fm] (every site, none kept aside)."""
    from ..ic.generators import gaussian_grid
    from ..ic.lattice import to_particles

    sy = sigma_x * np.sqrt((1.0 + eps2) / (1.0 - eps2))
    e0 = float(np.asarray(eos.at_T(T0).e))  # type: ignore[attr-defined]
    n = round(2.0 * extent / dx)
    grid = gaussian_grid(e0=e0, sigma_x=sigma_x, sigma_y=sy, tau0=tau0, nx=n, ny=n, nz=1, xmin=-extent,
                         xmax=extent, ymin=-extent, ymax=extent)
    fluid, _, _ = to_particles(grid, eos, tempfinal=0.0, hxy=h, het=1.0, dim=2)
    return fluid


def eps_p_history(state: SPHState, kernel: Kernel, tau_end: float, dtau: float | None = None,
                  s_cold: float = 0.0, tempfinal: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(tau (K,), eps_p (K,) complex) after every step of an evolution of ``state`` to ``tau_end`` in which every
    particle stays in the EOM (no tempfinal, no isolated removal: the sums cover the whole fluid, as a grid code's do);
    RK2 with dtau = h/4 by default (converged: h/8 gives the same to 1e-4). A tabulated EOS ends at T = 20 MeV: there
    ``tempfinal`` (0.03 GeV) lets the particles of the dilute edge that cool below it leave the EOM (with ``s_cold``,
    the bottom of the table's s range); they carry ~1e-5 of the transverse T^ij sums."""
    from ..hydro import observe, solvediff

    taus: list[float] = []
    eps: list[complex] = []

    def on_step(log: object, level: object) -> None:
        a = level.active  # type: ignore[attr-defined]
        taus.append(level.tau)  # type: ignore[attr-defined]
        eps.append(observe.momentum_anisotropy_vector(level.e[a], level.P[a], level.u[a], level.nu[a],  # type: ignore
                                                      level.sigma[a]))  # type: ignore[attr-defined]

    settings = solvediff.Settings(dtau or state.hxy / 4.0, "rk2", taumax=tau_end, isolated=False, s_cold=s_cold,
                                  tempfinal=tempfinal)
    solvediff.solvediff(state, kernel, settings, on_step=on_step)
    return np.asarray(taus), np.asarray(eps)



@njit(cache=True)
def _cooper_frye(ds, u, T, p_t, mass, phi, eta, out):
    """out[i, j] += sum over the elements and eta of exp(-p.u/T) max(p.dSigma, 0) at (p_t[i], phi[j]), y = 0."""
    cosh = np.cosh(eta)
    boltz = np.empty(eta.shape[0])
    for k in range(T.shape[0]):
        gamma = np.sqrt(1.0 + u[k, 0] ** 2 + u[k, 1] ** 2)
        for i in range(p_t.shape[0]):
            m_t = np.sqrt(p_t[i] ** 2 + mass**2)
            for q in range(eta.shape[0]):
                boltz[q] = np.exp(-m_t * cosh[q] * gamma / T[k])
            for j in range(phi.shape[0]):
                px, py = p_t[i] * np.cos(phi[j]), p_t[i] * np.sin(phi[j])
                pds_t = px * ds[k, 1] + py * ds[k, 2]
                acc = 0.0
                for q in range(eta.shape[0]):
                    pds = m_t * cosh[q] * ds[k, 0] + pds_t
                    if pds > 0.0:
                        acc += boltz[q] * pds
                out[i, j] += acc * np.exp((px * u[k, 0] + py * u[k, 1]) / T[k])


def surface_vn(surface: object, mass: float = 0.13957, orders: tuple[int, ...] = (2, 3),
               pt: tuple[float, float] = (0.2, 2.0)) -> dict[int, complex]:
    """The Cooper-Frye flow vector v_n = <exp(i n phi)> of one hadron species at y = 0 of a boost-invariant (2+1D)
    freeze-out surface, by quadrature, without sampling noise: E dN/d^3p = sum over the elements of
    exp(-p.u/T) max(p.dSigma, 0) (Boltzmann, the emission's clipping of inflowing momenta), integrated over the
    elements' eta (61 points on [-4.5, 4.5]), over pt in [pt0, pt1] (16 Gauss-Legendre points, weight pt) and over
    phi (48 points). Complex: |v_n| and the event plane arg(v_n)/n."""
    if int(surface.dim) != 2:  # type: ignore[attr-defined]
        raise ValueError("surface_vn integrates a boost-invariant (2+1D) surface")
    xg, wg = np.polynomial.legendre.leggauss(16)
    p_t = 0.5 * (pt[1] - pt[0]) * xg + 0.5 * (pt[1] + pt[0])
    phi = np.linspace(0.0, 2.0 * np.pi, 48, endpoint=False)
    dn = np.zeros((p_t.size, phi.size))
    _cooper_frye(np.ascontiguousarray(surface.sfrs), np.ascontiguousarray(surface.ufrs),  # type: ignore[attr-defined]
                 np.ascontiguousarray(surface.tempfz), p_t, float(mass), phi,  # type: ignore[attr-defined]
                 np.linspace(-4.5, 4.5, 61), dn)
    w = dn * (0.5 * (pt[1] - pt[0]) * wg * p_t)[:, None]
    return {n: complex(np.sum(w * np.exp(1j * n * phi)[None, :]) / np.sum(w)) for n in orders}


def viscous_bjorken_slab(s0: float, half: float, dx: float = 0.5, hdx: float = 1.75,
                         tau0: float = 1.0) -> SPHState:
    """The viscous Bjorken slab of tests/physics/test_viscous_bjorken.py: a uniform square slab |x|, |y| < half at
    rest on a lattice of spacing dx, h = hdx dx, its particles' entropy scaled so that the SPH density at the centre
    is exactly s0 tau0 [fm^-3 fm] (the kernel sum of a lattice is 4e-4 off 1/dx^2 at h = 1.75 dx, which would shift T
    by as much)."""
    pos = lattice(half, dx)
    n = pos.shape[0]
    zero = np.zeros(n)
    st = SPHState(tau0, pos, np.zeros((n, 3)), np.full(n, s0 * tau0 * dx * dx), zero, zero, zero, 2, hdx * dx, 1.0)
    sigma = sph.density(st.pos, st.nu, st.hxy, st.het, 2, np.empty(n))
    centre = int(np.argmin(np.hypot(pos[:, 0], pos[:, 1])))
    st.nu *= st.nu[centre] / (sigma[centre] * dx * dx)
    return st


def viscous_bjorken_centre(kernel: Kernel, state: SPHState, transport: Transport, visinit: int,
                           taus: tuple[float, ...], dtau: float = 0.02,
                           stepper: str = "rk4") -> tuple[np.ndarray, Any]:
    """Evolve the slab with the viscous EOM and record, at the instants ``taus``, the centre particle's T,
    (pi^xx + pi^yy)/(e + P) (= phibar of Bjorken flow), Pi/(e + P) and pi^xx/pi^yy: ((len(taus), 4), the run)."""
    from ..hydro import solvediff

    got: list[tuple[float, float, float, float]] = []

    def observer(tau: float, lv: Particles) -> None:
        i = int(np.argmin(np.hypot(lv.pos[:, 0], lv.pos[:, 1])))
        w = lv.e[i] + lv.P[i]
        got.append((lv.T[i], (lv.shear[i, 0] + lv.shear[i, 2]) / w, lv.bulk[i] / w, lv.shear[i, 0] / lv.shear[i, 2]
                    if lv.shear[i, 2] else 1.0))

    settings = solvediff.Settings(dtau, stepper, taumax=max(taus), isolated=False, instants=taus,
                                  viscous=transport, visinit=visinit)
    res = solvediff.solvediff(state, kernel, settings, observer=observer)
    return np.array(got), res


def viscous_gubser_state(eos: object, half: float, dx: float, hdx: float, etas: float = 0.2,
                         tau0: float = 1.0) -> Particles:
    """Viscous Gubser flow at tau0 (PHYSICS-viscous V3, T0hat = 1.2, q = 1 fm^-1) as SPH particles with their
    shear stress, on the cell centres of a lattice of spacing dx on [-half, half]^2, h = hdx dx: T, u and pi^{ij}/(e
    + P) from the semi-analytic solution (``analytic.viscous_gubser``), s and e + P from the EOS (``eos.at_T``),
    nu = s gamma tau0 dx^2 (V3, "Initialising an SPH run"). A Particles set: the viscous EOM starts from its
    stresses."""
    pos = lattice(half, dx)
    n = pos.shape[0]
    g = analytic.viscous_gubser(tau0, pos[:, 0], pos[:, 1], etas)
    u = np.zeros((n, 3))
    u[:, 0], u[:, 1] = g["ux"], g["uy"]
    gamma = np.sqrt(1.0 + u[:, 0] ** 2 + u[:, 1] ** 2)
    st = eos.at_T(g["T"])  # type: ignore[attr-defined]
    w = st.e + st.P
    shear = np.zeros((n, 5))
    shear[:, 0], shear[:, 1], shear[:, 2] = g["pixx"] * w, g["pixy"] * w, g["piyy"] * w
    zero = np.zeros(n)
    return Particles(tau0, pos, u, st.s * gamma * tau0 * dx * dx, zero, zero, zero, 2, hdx * dx, 1.0, shear=shear)


def viscous_gubser_errors(level: Particles, etas: float = 0.2, r_max: float = 3.0) -> dict[str, float]:
    """Relative L1 errors over the particles with r < r_max of T, pi^xx/(e + P) and u^x against viscous Gubser
    flow at the level's tau, and the number of particles."""
    a = np.hypot(level.pos[:, 0], level.pos[:, 1]) < r_max
    ref = analytic.viscous_gubser(level.tau, level.pos[a, 0], level.pos[a, 1], etas)
    w = level.e[a] + level.P[a]
    return {"T": l1(level.T[a], ref["T"]), "pixx": l1(level.shear[a, 0] / w, ref["pixx"]),
            "ux": l1(level.u[a, 0], ref["ux"]), "n": int(a.sum())}


@dataclass(frozen=True)
class ShiftedBjorken:
    """Viscous Bjorken flow about (t, z) = (-d, 0) (``analytic.shifted_bjorken_frame``) of massless pions: T0 [GeV]
    and phibar0 (zero or Navier-Stokes start) at tau' = tau_ref [fm], eta/s ``etas``, Israel-Stewart."""

    d: float = 1.0
    T0: float = 0.45
    tau_ref: float = 2.0
    etas: float = 0.08
    navier_stokes: bool = True

    def reference(self, taup: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """T [GeV] and phibar at the proper times tau' (any order, repeats allowed)."""
        q, inv = np.unique(np.asarray(taup, dtype=float), return_inverse=True)
        T, ph = analytic.viscous_bjorken(q, self.T0, self.tau_ref, self.etas, navier_stokes=self.navier_stokes)
        return T[inv], ph[inv]

    def state(self, eos: Any, half: float, emax: float, dx: float, de: float, hdx: float = 1.75,
              tau0: float = 1.0) -> Particles:
        """The flow at tau0 as 3+1D SPH particles on the cell centres of a lattice |x|, |y| < half (spacing dx),
        |eta_s| < emax (de), h = hdx (dx, de): T, u^eta and pi from the reference at each particle's tau', nu = s
        gamma tau0 dx^2 de scaled so that the SPH density at the centre is exact. A Particles set (its stresses)."""
        g = (np.arange(round(2.0 * half / dx)) + 0.5) * dx - half
        e = (np.arange(round(2.0 * emax / de)) + 0.5) * de - emax
        x, y, z = np.meshgrid(g, g, e, indexing="ij")
        pos = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
        n = pos.shape[0]
        taup, rap = analytic.shifted_bjorken_frame(tau0, pos[:, 2], self.d)
        T, ph = self.reference(taup)
        u = np.zeros((n, 3))
        u[:, 2] = np.sinh(rap - pos[:, 2])
        gamma = np.cosh(rap - pos[:, 2])
        st = eos.at_T(T)
        shear = np.zeros((n, 5))
        shear[:, 0] = shear[:, 2] = 0.5 * ph * (st.e + st.P)
        zero = np.zeros(n)
        nu = st.s * gamma * tau0 * dx * dx * de
        sigma = sph.density(pos, nu, hdx * dx, hdx * de, 3, np.empty(n))
        c = int(np.argmin(np.einsum("ij,ij->i", pos, pos)))
        nu *= st.s[c] * gamma[c] * tau0 / sigma[c]
        return Particles(tau0, pos, u, nu, zero, zero, zero, 3, hdx * dx, hdx * de, shear=shear)

    def errors(self, level: Particles, reach: float, eta_max: float) -> dict[str, float]:
        """The largest relative errors of T and phibar = (pi^xx + pi^yy)/(e + P), and the largest error of
        u^eta-hat, over the particles with |x|, |y| < reach and |eta_s| < eta_max, against the reference at their
        tau' (their positions now); the eta-hat components of pi there (0 in the reference) relative to phi."""
        a = (np.abs(level.pos[:, 0]) < reach) & (np.abs(level.pos[:, 1]) < reach) & (np.abs(level.pos[:, 2]) < eta_max)
        taup, rap = analytic.shifted_bjorken_frame(level.tau, level.pos[a, 2], self.d)
        T, ph = self.reference(taup)
        w = level.e[a] + level.P[a]
        phi = level.shear[a, 0] + level.shear[a, 2]
        return {"T": float(np.max(np.abs(level.T[a] / T - 1.0))), "phibar": float(np.max(np.abs(phi / w / ph - 1.0))),
                "ueta": float(np.max(np.abs(level.u[a, 2] - np.sinh(rap - level.pos[a, 2])))),
                "pieta": float(np.max(np.abs(level.shear[a, 3:])) / np.max(np.abs(phi))), "n": int(a.sum()),
                "ueta_max": float(np.max(np.abs(level.u[a, 2])))}
