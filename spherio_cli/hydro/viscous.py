"""The viscous EOM of ``iviscosity 02`` (bulk) and ``03`` (shear and bulk), 2+1D: second-order causal viscous SPH in
spherio's entropy formulation (PHYSICS-viscous V1; PHYSICS.md 1.6 for how v-USPhydro and CCAKE write it).

Variables per particle (``Viscous.names``, the Particles columns it evolves): positions, the momentum per unit SPH
mass q = tau T^{tau i}/sigma*, the particle's entropy nu, the bulk pressure Pi and the shear stress (pi^xx, pi^xy,
pi^yy; the eta components of the 5-column ``shear`` stay 0 in 2+1D). The SPH mass of each particle is its entropy at
tau0 (``Particles.mass``), a conserved label of its fluid: sigma*_a = sum_b mass_b W_ab is the reference density of
that conserved count, n = sigma*/(gamma tau), and the entropy density is s = (nu/mass) n. In ideal hydro nu = mass
and every formula below is the ideal EOM's (``eom.Ideal``).

Equations (2+1D, Milne, the local frame (tau, x, y, eta-hat) with metric diag(1, -1, -1, -1)):

- momentum: d(q^i)/dtau = -tau sum_b mass_b (Q_a^{ji}/sigma*_a^2 + Q_b^{ji}/sigma*_b^2) d_j W_ab with the flux
  Q^{ji} = T^{ji} - T^{tau i} v^j = (P + Pi) delta^{ji} + pi^{ji} - pi^{tau i} v^j (from d_tau(tau T^{tau i}) +
  d_j(tau T^{ji}) = 0 and the continuity of sigma*): the pair sum is antisymmetric, so sum_a mass_a q_a is
  conserved to round-off, as in the ideal EOM;
- the flow from q (findbt's viscous variant, ``findbt.solve_viscous``): (w + Pi) gamma u^i + pi^{ij} u^j/gamma =
  sigma* q^i/tau, with s = (nu/mass) sigma*/(tau gamma);
- entropy: T n D(nu/mass) = -Pi theta + pi_{mu nu} sigma^{mu nu}, i.e. d nu/dtau = mass tau (-Pi theta + pi:sigma)/
  (T sigma*); the particles whose production is negative (second-order theory allows it far from Navier-Stokes)
  are counted per step;
- relaxation (DNMR form, ``transport``): tau_Pi D Pi + Pi = -zeta theta - delta_PiPi Pi theta + lambda_Pipi pi:sigma
  and tau_pi <D pi^{ij}> + pi^{ij} = 2 eta sigma^{ij} - delta_pipi pi^{ij} theta - tau_pipi pi_a^<i sigma^j>a +
  phi7 pi_a^<i pi^j>a + lambda_piPi Pi sigma^{ij}, with <D pi^{ij}> = D pi^{ij} + (u^i pi^{j a} + u^j pi^{i a}) Du_a
  and D = gamma d/dtau along the particle (G^{ij} = 0 in 2+1D, V1.2); pi^{tau i} = pi^{ij} u^j/gamma, pi^{tau tau}
  = pi^{tau i} u^i/gamma and tau^2 pi^{eta eta} = pi^{tau tau} - pi^xx - pi^yy from orthogonality and tracelessness.

sigma^{mu nu} and theta need the velocity gradient: the spatial part from SPH (``numerics.sph.viscous_sums_with``),
the time part from the acceleration a = du/dtau, which the momentum equation fixes: d/dtau of the definition of q is
linear in a (through w, Pi, pi and gamma), M a = F - b, solved per particle (the "M du/dtau = F" of v-USPhydro and
CCAKE; here M and b are found by evaluating that linear function at a = 0, e_x, e_y). theta = nabla_mu u^mu (the
trace of the same gradient, so that sigma is traceless and orthogonal to u); the density's own rate d sigma*/dtau
(exact for the SPH sum) enters through n'/n = sigma*'/sigma* - gamma'/gamma - 1/tau. The enthalpy's rate uses
dw = (1 + c_s^2)(T s d ln(nu/mass) + w d ln n), exact at mu_B = 0 (at finite mu_B its entropy-production part takes
dP = c_s^2 de, a second-order small product).

Regulation (``viscbound``): after every step, where sqrt(pi_{mu nu} pi^{mu nu}) or sqrt(3)|Pi| exceeds bound
sqrt(e^2 + 3 P^2) (the size of the ideal T^{mu nu}, MUSIC's measure), the stress is scaled down to the bound, and
the particles scaled are counted in ztr.data. The step is capped at half the smallest gamma tau_pi, gamma tau_Pi
of the particles in the EOM (the explicit steppers' stability: Heun needs dtau < 2 tau_R).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numba import njit, prange

from ..eos.base import Kernel
from ..errors import NumericalError
from ..numerics import sph
from ..state import Particles
from . import findbt
from .eom import Fluid, check
from .transport import Transport, coefficients

log = logging.getLogger("spherio")

ETA4 = np.array([1.0, -1.0, -1.0, -1.0])


@dataclass
class ViscousFluid(Fluid):
    """The Fluid of the viscous EOM, with theta [fm^-1], the entropy production -Pi theta + pi:sigma [GeV/fm^4] and
    the relaxation times tau_pi, tau_Pi [fm/c] of each particle."""

    theta: np.ndarray = field(default_factory=lambda: np.zeros(0))
    production: np.ndarray = field(default_factory=lambda: np.zeros(0))
    tau_pi: np.ndarray = field(default_factory=lambda: np.zeros(0))
    tau_bulk: np.ndarray = field(default_factory=lambda: np.zeros(0))
    eta: np.ndarray = field(default_factory=lambda: np.zeros(0))  # GeV/fm^2
    zeta: np.ndarray = field(default_factory=lambda: np.zeros(0))
    sig: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # sigma^xx, sigma^xy, sigma^yy [fm^-1]


@njit(cache=True)
def _full_pi(ux: float, uy: float, g: float, pxx: float, pxy: float, pyy: float) -> np.ndarray:
    """pi^{mu nu} (4, 4) in (tau, x, y, eta-hat) from the evolved pi^xx, pi^xy, pi^yy (orthogonal to u, traceless)."""
    p0x = (pxx * ux + pxy * uy) / g
    p0y = (pxy * ux + pyy * uy) / g
    p00 = (p0x * ux + p0y * uy) / g
    out = np.zeros((4, 4))
    out[0, 0], out[0, 1], out[0, 2] = p00, p0x, p0y
    out[1, 0], out[1, 1], out[1, 2] = p0x, pxx, pxy
    out[2, 0], out[2, 1], out[2, 2] = p0y, pxy, pyy
    out[3, 3] = p00 - pxx - pyy
    return out


@njit(cache=True)
def _rates(ax: float, ay: float, tau: float, ux: float, uy: float, g: float, gxx: float, gxy: float, gyx: float,
           gyy: float, dlogn0: float, w: float, ts: float, temp: float, cs2: float, ratio: float, sigma: float,
           bulk: float, pi4: np.ndarray, co: tuple, nab: np.ndarray, sig: np.ndarray, delta: np.ndarray,
           aps: np.ndarray, ypp: tuple) -> tuple:
    """At the acceleration (ax, ay): dK/dtau (x, y) with K = (w + Pi) gamma u + pi u/gamma, d(nu/mass)/dtau,
    dPi/dtau, d(pi^xx, pi^xy, pi^yy)/dtau, theta and the production -Pi theta + pi:sigma. Linear in (ax, ay).
    gxx = d_x u^x, gxy = d_y u^x, gyx = d_x u^y, gyy = d_y u^y; dlogn0 = sigma*'/sigma* - 1/tau; delta: the
    projector Delta^{mu nu} and ypp the xx, xy, yy components of pi_a^<mu pi^nu>a (neither depends on a: the caller
    computes them once); nab, sig, aps: (4, 4) scratch arrays."""
    eta, tau_pi, d_pipi, t_pipi, phi7, l_piPi, zeta, tau_Pi, d_PiPi, l_Pipi = co
    vx, vy = ux / g, uy / g
    gdot = (ux * ax + uy * ay) / g
    dtux = ax - (vx * gxx + vy * gxy)  # the Eulerian d_tau u^i = a^i - v . grad u^i
    dtuy = ay - (vx * gyx + vy * gyy)
    nab[:, :] = 0.0  # nabla_mu u^nu, rows mu
    nab[0, 0], nab[0, 1], nab[0, 2] = (ux * dtux + uy * dtuy) / g, dtux, dtuy
    nab[1, 0], nab[1, 1], nab[1, 2] = (ux * gxx + uy * gyx) / g, gxx, gyx
    nab[2, 0], nab[2, 1], nab[2, 2] = (ux * gxy + uy * gyy) / g, gxy, gyy
    nab[3, 3] = g / tau
    theta = nab[0, 0] + nab[1, 1] + nab[2, 2] + nab[3, 3]
    u4 = (g, ux, uy, 0.0)
    du4 = (g * gdot, g * ax, g * ay, 0.0)  # Du^nu = u^mu nabla_mu u^nu
    for m in range(4):
        for n in range(4):
            sig[m, n] = (0.5 * (ETA4[m] * nab[m, n] + ETA4[n] * nab[n, m]) - 0.5 * (u4[m] * du4[n] + u4[n] * du4[m])
                         - delta[m, n] * theta / 3.0)
    pisig = 0.0
    for m in range(4):
        for n in range(4):
            pisig += ETA4[m] * ETA4[n] * pi4[m, n] * sig[m, n]
    # pi^{j a} Du_a, and the second-order products pi_a^<mu sigma^nu>a, pi_a^<mu pi^nu>a (transverse already):
    # only the xx, xy, yx, yy entries of pi.g.sigma are needed, and its trace is pi:sigma (both symmetric)
    if t_pipi != 0.0:
        for m in range(1, 3):
            for n in range(1, 3):
                acc = 0.0
                for a in range(4):
                    acc += pi4[m, a] * ETA4[a] * sig[a, n]
                aps[m, n] = acc
    pdu1 = pi4[1, 0] * du4[0] - pi4[1, 1] * du4[1] - pi4[1, 2] * du4[2]  # pi^{j a} Du_a, j = x, y
    pdu2 = pi4[2, 0] * du4[0] - pi4[2, 1] * du4[1] - pi4[2, 2] * du4[2]
    pdu = (0.0, pdu1, pdu2, 0.0)
    d0 = d1 = d2 = 0.0
    for k in range(3):
        i, j = (1, 1) if k == 0 else ((1, 2) if k == 1 else (2, 2))
        x_ij = 0.5 * (aps[i, j] + aps[j, i]) - delta[i, j] * pisig / 3.0 if t_pipi != 0.0 else 0.0
        y_ij = ypp[k]
        src = (-pi4[i, j] + 2.0 * eta * sig[i, j] - d_pipi * pi4[i, j] * theta - t_pipi * x_ij + phi7 * y_ij
               + l_piPi * bulk * sig[i, j])
        rate = (src / tau_pi - (u4[i] * pdu[j] + u4[j] * pdu[i])) / g
        if k == 0:
            d0 = rate
        elif k == 1:
            d1 = rate
        else:
            d2 = rate
    dpi = (d0, d1, d2)
    dbulk = (-bulk - zeta * theta - d_PiPi * bulk * theta + l_Pipi * pisig) / (g * tau_Pi)
    production = -bulk * theta + pisig
    dratio = tau * production / (temp * sigma)
    dlogn = dlogn0 - gdot / g
    wdot = (1.0 + cs2) * (ts * dratio / ratio + w * dlogn)
    wb = w + bulk
    kx = ((wdot + dbulk) * g * ux + wb * (gdot * ux + g * ax) + (dpi[0] * ux + dpi[1] * uy) / g
          + (pi4[1, 1] * ax + pi4[1, 2] * ay) / g - (pi4[1, 1] * ux + pi4[1, 2] * uy) * gdot / (g * g))
    ky = ((wdot + dbulk) * g * uy + wb * (gdot * uy + g * ay) + (dpi[1] * ux + dpi[2] * uy) / g
          + (pi4[2, 1] * ax + pi4[2, 2] * ay) / g - (pi4[2, 1] * ux + pi4[2, 2] * uy) * gdot / (g * g))
    return kx, ky, dratio, dbulk, dpi[0], dpi[1], dpi[2], theta, production, sig[1, 1], sig[1, 2], sig[2, 2]


@njit(cache=True)
def _pi_pi(pi4: np.ndarray, delta: np.ndarray, app: np.ndarray) -> tuple[float, float, float]:
    """The xx, xy, yy components of pi_a^<mu pi^nu>a = sym(pi g pi) - Delta tr/3 (pi is transverse already)."""
    app[:, :] = 0.0
    for m in range(4):
        for a in range(4):
            pe = pi4[m, a] * ETA4[a]
            for n in range(4):
                app[m, n] += pe * pi4[a, n]
    tr = 0.0
    for m in range(4):
        tr += ETA4[m] * app[m, m]
    return (app[1, 1] - delta[1, 1] * tr / 3.0, 0.5 * (app[1, 2] + app[2, 1]) - delta[1, 2] * tr / 3.0,
            app[2, 2] - delta[2, 2] * tr / 3.0)


@njit(cache=True, parallel=True)
def sources(tau: float, par: np.ndarray, u: np.ndarray, gamma: np.ndarray, gradu: np.ndarray, sigma: np.ndarray,
            dsig: np.ndarray, ratio: np.ndarray, eos: np.ndarray, s: np.ndarray, bulk: np.ndarray,
            shear: np.ndarray, kdot: np.ndarray, accel: np.ndarray, dratio: np.ndarray, dbulk: np.ndarray,
            dshear: np.ndarray, theta: np.ndarray, production: np.ndarray, taus: np.ndarray,
            visc: np.ndarray, sig: np.ndarray) -> None:
    """Per particle: the acceleration from the momentum equation (``kdot`` = dK/dtau that the SPH force gives) and,
    at it, the rates of nu/mass, Pi and pi, theta, the production, (tau_pi, tau_Pi) into ``taus`` (N, 2), (eta,
    zeta) into ``visc`` (N, 2) and sigma^xx, sigma^xy, sigma^yy into ``sig`` (N, 3)."""
    for i in prange(u.shape[0]):
        ux, uy, g = u[i, 0], u[i, 1], gamma[i]
        e, p, temp, cs2 = eos[i, 0], eos[i, 1], eos[i, 2], eos[i, 5]
        w = e + p
        co = coefficients(par, temp, s[i], w, p, cs2)
        pi4 = _full_pi(ux, uy, g, shear[i, 0], shear[i, 1], shear[i, 2])
        scratch = np.empty((4, 4, 4))
        delta = scratch[2]
        u4 = (g, ux, uy, 0.0)
        for m in range(4):
            for n in range(4):
                delta[m, n] = (ETA4[m] if m == n else 0.0) - u4[m] * u4[n]
        ypp = _pi_pi(pi4, delta, scratch[3]) if co[4] != 0.0 else (0.0, 0.0, 0.0)  # phi7 (DNMR) only
        args = (tau, ux, uy, g, gradu[i, 0], gradu[i, 1], gradu[i, 2], gradu[i, 3], dsig[i] / sigma[i] - 1.0 / tau,
                w, temp * s[i], temp, cs2, ratio[i], sigma[i], bulk[i], pi4, co, scratch[0], scratch[1], delta,
                scratch[3], ypp)
        b = _rates(0.0, 0.0, *args)
        cx = _rates(1.0, 0.0, *args)
        cy = _rates(0.0, 1.0, *args)
        m00, m01 = cx[0] - b[0], cy[0] - b[0]
        m10, m11 = cx[1] - b[1], cy[1] - b[1]
        rx, ry = kdot[i, 0] - b[0], kdot[i, 1] - b[1]
        det = m00 * m11 - m01 * m10
        ax = (m11 * rx - m01 * ry) / det
        ay = (-m10 * rx + m00 * ry) / det
        # the rates are linear in a: at (ax, ay) from the three evaluations
        out = [b[m] + (cx[m] - b[m]) * ax + (cy[m] - b[m]) * ay for m in range(12)]
        accel[i, 0], accel[i, 1] = ax, ay
        dratio[i], dbulk[i] = out[2], out[3]
        dshear[i, 0], dshear[i, 1], dshear[i, 2] = out[4], out[5], out[6]
        dshear[i, 3], dshear[i, 4] = 0.0, 0.0
        theta[i], production[i] = out[7], out[8]
        taus[i, 0], taus[i, 1] = co[1], co[7]
        visc[i, 0], visc[i, 1] = co[0], co[6]
        sig[i, 0], sig[i, 1], sig[i, 2] = out[9], out[10], out[11]


@njit(cache=True)
def _stress_sizes(u: np.ndarray, gamma: np.ndarray, eos: np.ndarray, bulk: np.ndarray,
                  shear: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """sqrt(pi_{mu nu} pi^{mu nu}) and sqrt(3) |Pi|, each over sqrt(e^2 + 3 P^2), per particle."""
    n = u.shape[0]
    rs, rb = np.empty(n), np.empty(n)
    for i in range(n):
        pi4 = _full_pi(u[i, 0], u[i, 1], gamma[i], shear[i, 0], shear[i, 1], shear[i, 2])
        q = 0.0
        for m in range(4):
            for k in range(4):
                q += ETA4[m] * ETA4[k] * pi4[m, k] * pi4[m, k]
        size = np.sqrt(eos[i, 0] ** 2 + 3.0 * eos[i, 1] ** 2)
        rs[i] = np.sqrt(max(q, 0.0)) / size
        rb[i] = np.sqrt(3.0) * abs(bulk[i]) / size
    return rs, rb


def tensor_parts(u: np.ndarray, gamma: np.ndarray, shear: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """pi^{tau tau}, pi^{tau i} (N, 2) and tau^2 pi^{eta eta} (N,) from orthogonality and tracelessness (V1.1)."""
    p0 = np.column_stack([(shear[:, 0] * u[:, 0] + shear[:, 1] * u[:, 1]) / gamma,
                          (shear[:, 1] * u[:, 0] + shear[:, 2] * u[:, 1]) / gamma])
    p00 = (p0[:, 0] * u[:, 0] + p0[:, 1] * u[:, 1]) / gamma
    return p00, p0, p00 - shear[:, 0] - shear[:, 2]


@dataclass(frozen=True)
class Viscous:
    """The viscous EOM of one set of particles (module docstring): the SPH masses, baryon numbers, the geometry
    (2+1D), the transport and the regulation bound. Variables y = (pos (N, 3), q (N, 3), nu (N,), Pi (N,),
    shear (N, 5))."""

    kernel: Kernel
    nu: np.ndarray  # the SPH masses (the particles' entropy at tau0), as eom.Ideal.nu
    nb: np.ndarray
    hxy: float
    het: float
    dim: int
    transport: Transport
    bound: float = 1.0
    ident: np.ndarray | None = None
    s_cold: float = 0.0
    start: int = 0  # the initial stresses: 0 those of the particles (zero from the IC), 1 Navier-Stokes
    last_u: list = field(default_factory=list, compare=False)
    last_cells: list = field(default_factory=list, compare=False)

    names = ("pos", "mom", "nu", "bulk", "shear")

    def __post_init__(self) -> None:
        if self.dim != 2:
            raise ValueError(f"Viscous: dim {self.dim}; the viscous EOM is built for 2+1D")

    def particles(self, nu: np.ndarray, nb: np.ndarray, ident: np.ndarray | None = None) -> Viscous:
        """The same EOM for another set of particles (``nu``: their SPH masses)."""
        return replace(self, nu=nu, nb=nb, ident=ident, last_u=[], last_cells=[])

    def initial(self, p: Particles) -> tuple[np.ndarray, ...]:
        """y at p.tau of the particles in the EOM from the level's positions, flow, entropy and stresses; with
        ``start`` 1 the stresses are set to their Navier-Stokes values pi^{ij} = 2 eta sigma^{ij}, Pi = -zeta theta
        instead (sigma and theta of the flow, with the acceleration of the stress-free fluid)."""
        a = p.active
        pos, u, nu = p.pos[a].copy(), p.u[a], p.nu[a].copy()
        bulk, shear = p.bulk[a].copy(), p.shear[a].copy()
        if self.start == 1:
            n = pos.shape[0]
            free = (pos, self._q(p.tau, pos, u, nu, np.zeros(n), np.zeros((n, 5))), nu, np.zeros(n), np.zeros((n, 5)))
            _, fl = self.rhs(p.tau, free)
            assert isinstance(fl, ViscousFluid)
            bulk = -fl.zeta * fl.theta
            shear = np.zeros((n, 5))
            shear[:, :3] = 2.0 * fl.eta[:, None] * fl.sig
            # at the cold, dilute edge the Navier-Stokes stress can exceed the fluid's own T^{mu nu}: regulated
            # as after every step (else the flow has no root there)
            (_, _, _, bulk, shear), scaled = self.regulate((*free[:3], bulk, shear), fl)
            if scaled:
                log.info("firststep: the Navier-Stokes stresses of %d particles exceed viscbound, scaled down",
                         scaled)
        return pos, self._q(p.tau, pos, u, nu, bulk, shear), nu, bulk, shear

    def _q(self, tau: float, pos: np.ndarray, u: np.ndarray, nu: np.ndarray, bulk: np.ndarray,
           shear: np.ndarray) -> np.ndarray:
        """q = tau T^{tau i}/sigma* (N, 3) of the flow u and the stresses."""
        from ..eos.lookup import fill

        sigma = sph.density(pos, self.nu, self.hxy, self.het, 2, np.empty(pos.shape[0]))
        gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
        s = (nu / self.nu) * sigma / (tau * gamma)
        out, phase = np.empty((s.shape[0], 6)), np.empty(s.shape[0], dtype=np.int8)
        fill(self.kernel, np.ascontiguousarray(s), np.ascontiguousarray(s * self.nb / nu), True, out, phase)
        return self._k(u, gamma, out[:, 0] + out[:, 1], bulk, shear) * (tau / sigma)[:, None]

    @staticmethod
    def _k(u: np.ndarray, gamma: np.ndarray, w: np.ndarray, bulk: np.ndarray, shear: np.ndarray) -> np.ndarray:
        """T^{tau i} (N, 3) = (w + Pi) gamma u^i + pi^{ij} u^j/gamma."""
        out = np.zeros((u.shape[0], 3))
        out[:, 0] = (w + bulk) * gamma * u[:, 0] + (shear[:, 0] * u[:, 0] + shear[:, 1] * u[:, 1]) / gamma
        out[:, 1] = (w + bulk) * gamma * u[:, 1] + (shear[:, 1] * u[:, 0] + shear[:, 2] * u[:, 1]) / gamma
        return out

    def flow(self, tau: float, y: tuple[np.ndarray, ...]) -> Fluid:
        return self.rhs(tau, y)[1]

    def rhs(self, tau: float, y: tuple[np.ndarray, ...]) -> tuple[tuple[np.ndarray, ...], Fluid]:
        """dy/dtau and the ViscousFluid at (tau, y); a particle that goes non-physical raises NumericalError."""
        pos, q, nu, bulk, shear = y
        n = pos.shape[0]
        try:
            cl = sph.cells(pos, self.hxy, self.het, 2)
        except ValueError as exc:
            raise NumericalError(f"at tau = {tau:.6g} fm: {exc}") from None
        sigma = sph.density_with(cl, pos, self.nu, self.hxy, self.het, 2, np.empty(n))
        ratio = nu / self.nu
        kvec = q * (sigma / tau)[:, None]
        u = self.last_u[0].copy() if (self.last_u and self.last_u[0].shape == (n, 3)) else np.zeros((n, 3))
        eos = np.empty((n, 6))
        phase, status = np.empty(n, dtype=np.int8), np.empty(n, dtype=np.int8)
        findbt.solve_viscous(self.kernel, np.ascontiguousarray(sigma), float(tau), np.ascontiguousarray(kvec),
                             np.ascontiguousarray(bulk), np.ascontiguousarray(shear), np.ascontiguousarray(ratio),
                             np.ascontiguousarray(self.nb / self.nu), u, eos, phase, status)
        gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
        s = ratio * sigma / (tau * gamma)
        fl = ViscousFluid(sigma, u, gamma, s, eos, phase, status, np.arcsinh(np.sqrt(gamma * gamma - 1.0)))
        check(tau, pos, q, fl, self)
        self.last_u[:] = [u]
        self.last_cells[:] = [cl]
        # the momentum flux over sigma*^2, (y^xx, y^xy, y^yx, y^yy) with y^{ji}: through j, of momentum i
        _, p0, _ = tensor_parts(u, gamma, shear)
        press = eos[:, 1] + bulk
        flux = np.empty((n, 4))
        flux[:, 0] = press + shear[:, 0] - p0[:, 0] * u[:, 0] / gamma
        flux[:, 1] = shear[:, 1] - p0[:, 1] * u[:, 0] / gamma
        flux[:, 2] = shear[:, 1] - p0[:, 0] * u[:, 1] / gamma
        flux[:, 3] = press + shear[:, 2] - p0[:, 1] * u[:, 1] / gamma
        flux /= (sigma * sigma)[:, None]
        gradu, dsig, force = sph.viscous_sums_with(cl, pos, self.nu, sigma, u, flux, self.hxy, 2)
        dq = force * (-tau)
        kvec_dot = (sigma / tau)[:, None] * dq[:, :2] - kvec[:, :2] / tau + (dsig / sigma)[:, None] * kvec[:, :2]
        accel, dratio, dbulk = np.empty((n, 2)), np.empty(n), np.empty(n)
        dshear, theta, production, taus = np.empty((n, 5)), np.empty(n), np.empty(n), np.empty((n, 2))
        visc, sig = np.empty((n, 2)), np.empty((n, 3))
        sources(float(tau), self.transport.par, u, gamma, gradu, sigma, dsig, ratio, eos, s, np.ascontiguousarray(bulk),
                np.ascontiguousarray(shear), np.ascontiguousarray(kvec_dot), accel, dratio, dbulk, dshear, theta,
                production, taus, visc, sig)
        fl.theta, fl.production, fl.tau_pi, fl.tau_bulk = theta, production, taus[:, 0], taus[:, 1]
        fl.eta, fl.zeta, fl.sig = visc[:, 0], visc[:, 1], sig
        dpos = u / gamma[:, None]
        return (dpos, dq, dratio * self.nu, dbulk, dshear), fl

    # --- bookkeeping (solvediff) ---------------------------------------------------------------------------------

    def energies(self, tau: float, y: tuple[np.ndarray, ...], fl: Fluid) -> tuple[float, float]:
        """E = sum mass tau T^{tau tau}/sigma* and dE_z/dtau = sum mass (P + Pi + tau^2 pi^{eta eta})/sigma*
        (PHYSICS.md 1.8 with the viscous T^{mu nu}), GeV and GeV/fm, per unit eta."""
        _, _, _, bulk, shear = y
        p00, _, pee = tensor_parts(fl.u, fl.gamma, shear)
        w = fl.e + fl.P + bulk
        e = float(np.sum(self.nu * tau * (w * fl.gamma**2 - fl.P - bulk + p00) / fl.sigma))
        return e, float(np.sum(self.nu * (fl.P + bulk + pee) / fl.sigma))

    def energy(self, p: Particles, which: np.ndarray) -> float:
        """E of the particles ``which`` of a level [GeV]."""
        p00, _, _ = tensor_parts(p.u[which], p.gamma[which], p.shear[which])
        w = p.e[which] + p.P[which] + p.bulk[which]
        return float(np.sum(p.mass[which] * p.tau * (w * p.gamma[which] ** 2 - p.P[which] - p.bulk[which] + p00)
                            / p.sigma[which]))

    def work_rate(self, p: Particles) -> np.ndarray:
        """mass (P + Pi + tau^2 pi^{eta eta})/sigma* of the particles in the EOM, 0 for the others [GeV/fm]."""
        out = np.zeros(len(p))
        a = p.active
        if a.any():
            _, _, pee = tensor_parts(p.u[a], p.gamma[a], p.shear[a])
            out[a] = p.mass[a] * (p.P[a] + p.bulk[a] + pee) / p.sigma[a]
        return out

    def max_step(self, fl: Fluid | None) -> float:
        """Half the smallest gamma tau_R of the particles (module docstring); inf without particles."""
        if not isinstance(fl, ViscousFluid) or fl.tau_pi.size == 0:
            return float("inf")
        return 0.5 * float(np.min(fl.gamma * np.minimum(fl.tau_pi, fl.tau_bulk)))

    def regulate(self, y: tuple[np.ndarray, ...], fl: Fluid) -> tuple[tuple[np.ndarray, ...], int]:
        """The stresses scaled down where they exceed the bound (module docstring); the new y and the count."""
        pos, q, nu, bulk, shear = y
        rs, rb = _stress_sizes(fl.u, fl.gamma, fl.eos, bulk, shear)
        over_s, over_b = rs > self.bound, rb > self.bound
        if not (over_s.any() or over_b.any()):
            return y, 0
        shear = np.where(over_s[:, None], shear * (self.bound / np.maximum(rs, 1e-300))[:, None], shear)
        bulk = np.where(over_b, bulk * self.bound / np.maximum(rb, 1e-300), bulk)
        return (pos, q, nu, bulk, shear), int(np.count_nonzero(over_s | over_b))

    def report(self, fl: Fluid | None) -> dict[str, Any]:
        """What ztr.data logs per step: the particles with negative entropy production."""
        if not isinstance(fl, ViscousFluid):
            return {"negative_production": 0}
        return {"negative_production": int(np.count_nonzero(fl.production < 0.0))}
