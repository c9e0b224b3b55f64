"""The viscous EOM of ``iviscosity 02`` (bulk) and ``03`` (shear and bulk), 2+1D and 3+1D: second-order causal
viscous SPH in spherio's entropy formulation (PHYSICS-viscous V1; PHYSICS.md 1.6 for how v-USPhydro and CCAKE
write it).

Variables per particle (``Viscous.names``, the Particles columns it evolves): positions, the momentum per unit SPH
mass q = tau T^{tau i}/sigma*, the particle's entropy nu, the bulk pressure Pi and the shear stress (pi^xx, pi^xy,
pi^yy, pi^{x eta-hat}, pi^{y eta-hat}: the five columns of ``shear``; the eta ones stay 0 in 2+1D). The SPH mass of
each particle is its entropy at tau0 (``Particles.mass``), a conserved label of its fluid: sigma*_a = sum_b mass_b
W_ab is the reference density of that conserved count, n = sigma*/(gamma tau), and the entropy density is s =
(nu/mass) n. In ideal hydro nu = mass
and every formula below is the ideal EOM's (``eom.Ideal``).

Equations (Milne, the local frame (tau, x, y, eta-hat) with metric diag(1, -1, -1, -1); written here for 2+1D, the
3+1D terms after the list):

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
CCAKE; here M and b are found by evaluating that linear function at a = 0 and the unit accelerations). theta =
nabla_mu u^mu (the trace of the same gradient, so that sigma is traceless and orthogonal to u); the density's own
rate d sigma*/dtau
(exact for the SPH sum) enters through n'/n = sigma*'/sigma* - gamma'/gamma - 1/tau. The enthalpy's rate uses
dw = (1 + c_s^2)(T s d ln(nu/mass) + w d ln n), exact at mu_B = 0 (at finite mu_B its entropy-production part takes
dP = c_s^2 de, a second-order small product).

3+1D (docs/viscous.md, "3+1D"): the eta momentum is q^eta = tau^2 T^{tau eta-hat}/sigma* (the covariant -tau
T^tau_eta, without source: the ideal EOM's Pi_eta in the ideal limit) and the fluxes X^{ji} = (P + Pi) delta^{ji} +
pi^{ji} - pi^{tau i} u^j/gamma carry 1/tau through eta and tau for the eta momentum (``_fluxes``); u solves the
three components, with tau^2 pi^{eta eta} from u.pi.u = gamma^2 tr(pi^{ij}) at each u (``_full_pi``); the
gradient's eta-hat row is d_eta/tau plus the Milne connection, Du^n = gamma (a^n + (u^eta-hat/tau)(u^eta-hat, 0, 0,
u^tau)), and gamma d pi^{ij}/dtau = D pi^{ij} - G^{ij} with V1.2's G in the local frame, (u^eta-hat/tau)(delta_i3
pi^{tau j} + delta_j3 pi^{i tau}); the acceleration is a 3 x 3 system.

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
    sig: np.ndarray = field(default_factory=lambda: np.zeros((0, 5)))  # sigma^xx, xy, yy, x eta-hat, y eta-hat [fm^-1]


PAIRS = ((1, 1), (1, 2), (2, 2), (1, 3), (2, 3), (3, 3))
"""The spatial components (i, j) of pi^{mu nu} in the order of ``shear``'s columns, then (eta, eta) (reconstructed)."""


@njit(cache=True)
def _full_pi(ux: float, uy: float, ue: float, g: float, pxx: float, pxy: float, pyy: float, pxe: float,
             pye: float) -> np.ndarray:
    """pi^{mu nu} (4, 4) in (tau, x, y, eta-hat) from the evolved pi^xx, pi^xy, pi^yy, pi^{x eta-hat}, pi^{y eta-hat}
    and u = (u^x, u^y, tau u^eta): pi^{eta eta} from u.pi.u = gamma^2 tr(pi^{ij}) (orthogonal to u, traceless),
    pi^{tau i} = pi^{ij} u^j/gamma, pi^{tau tau} = pi^{tau i} u^i/gamma."""
    ax = pxx * ux + pxy * uy + pxe * ue
    ay = pxy * ux + pyy * uy + pye * ue
    ae = pxe * ux + pye * uy
    pee = (ax * ux + ay * uy + ae * ue - g * g * (pxx + pyy)) / (1.0 + ux * ux + uy * uy)
    p0x, p0y, p0e = ax / g, ay / g, (ae + pee * ue) / g
    out = np.empty((4, 4))
    out[0, 0] = (p0x * ux + p0y * uy + p0e * ue) / g
    out[0, 1], out[0, 2], out[0, 3] = p0x, p0y, p0e
    out[1, 1], out[1, 2], out[1, 3] = pxx, pxy, pxe
    out[2, 2], out[2, 3], out[3, 3] = pyy, pye, pee
    for m in range(4):
        for n in range(m):
            out[m, n] = out[n, m]
    return out


@njit(cache=True)
def _rates(ax: float, ay: float, ae: float, tau: float, ux: float, uy: float, ue: float, g: float, gr: np.ndarray,
           dlogn0: float, w: float, ts: float, temp: float, cs2: float, ratio: float, sigma: float, bulk: float,
           pi4: np.ndarray, co: tuple, nab: np.ndarray, sig: np.ndarray, delta: np.ndarray, aps: np.ndarray,
           dp: np.ndarray, ypp: tuple, full: bool) -> tuple:
    """At the acceleration a = d(u^x, u^y, tau u^eta)/dtau: dK/dtau (x, y, eta-hat) with K = T^{tau i} = (w + Pi)
    gamma u^i + pi^{tau i}, d(nu/mass)/dtau, dPi/dtau, d(pi^xx, pi^xy, pi^yy, pi^{x eta}, pi^{y eta})/dtau (local
    frame), theta, the production -Pi theta + pi:sigma and sigma^{ij} (the same five). Linear in a. gr: the
    coordinate gradients d_j u^b at [b, j] (j over x, y, eta; a (4, 4) scratch); dlogn0 = sigma*'/sigma* - 1/tau;
    delta: the projector Delta^{mu nu} and ypp the components ``PAIRS`` of pi_a^<mu pi^nu>a (neither depends on a:
    the caller computes them once); nab, sig, aps, dp: (4, 4) scratch arrays. ``full`` (3+1D): the eta components
    too (in 2+1D u^eta, d_eta and pi^{i eta} are 0 and only the transverse ones are needed)."""
    eta, tau_pi, d_pipi, t_pipi, phi7, l_piPi, zeta, tau_Pi, d_PiPi, l_Pipi = co
    u4 = (g, ux, uy, ue)
    acc = (ax, ay, ae)
    vel = (ux / g, uy / g, ue / (tau * g))  # the coordinate velocities (x, y, eta)
    gdot = (ux * ax + uy * ay + ue * ae) / g
    # nabla_m u^n in the local frame, rows m: the Eulerian d_tau u^b = a^b - v^j d_j u^b; the eta-hat row is d_eta/tau
    # with the Milne connection (V1.2: nabla_eta u^tau gets u^eta-hat/tau, nabla_eta u^eta-hat gets u^tau/tau)
    for b in range(3):
        nab[0, b + 1] = acc[b] - (vel[0] * gr[b, 0] + vel[1] * gr[b, 1] + vel[2] * gr[b, 2])
        nab[1, b + 1], nab[2, b + 1], nab[3, b + 1] = gr[b, 0], gr[b, 1], gr[b, 2] / tau
    for m in range(4):
        nab[m, 0] = (ux * nab[m, 1] + uy * nab[m, 2] + ue * nab[m, 3]) / g
    nab[3, 0] += ue / tau
    nab[3, 3] += g / tau
    theta = nab[0, 0] + nab[1, 1] + nab[2, 2] + nab[3, 3]
    # Du^n = u^m nabla_m u^n = gamma (a^n + the connection's (u^eta-hat/tau) (u^eta-hat, 0, 0, u^tau))
    du4 = (g * gdot + ue * ue / tau, g * ax, g * ay, g * ae + g * ue / tau)
    # sigma^{mu nu} (symmetric: the upper triangle, mirrored) and pi:sigma; in 2+1D the entries with one eta-hat index
    # vanish (the caller zeroes them once) and only sigma^{eta eta} is added to the tau, x, y block
    nidx = 4 if full else 3
    pisig = 0.0
    for m in range(nidx):
        for n in range(m, nidx):
            v = (0.5 * (ETA4[m] * nab[m, n] + ETA4[n] * nab[n, m]) - 0.5 * (u4[m] * du4[n] + u4[n] * du4[m])
                 - delta[m, n] * theta / 3.0)
            sig[m, n] = v
            sig[n, m] = v
            pisig += (1.0 if m == n else 2.0) * ETA4[m] * ETA4[n] * pi4[m, n] * v
    if not full:
        v = ETA4[3] * nab[3, 3] - delta[3, 3] * theta / 3.0
        sig[3, 3] = v
        pisig += pi4[3, 3] * v
    top = 4 if full else 3  # the spatial rows needed
    npair = 6 if full else 3
    # the second-order product pi_a^<mu sigma^nu>a (transverse already): the spatial entries of pi.g.sigma
    if t_pipi != 0.0:
        for m in range(1, top):
            for n in range(1, top):
                acc2 = 0.0
                for a in range(4):
                    acc2 += pi4[m, a] * ETA4[a] * sig[a, n]
                aps[m, n] = acc2
    pdu = (0.0, pi4[1, 0] * du4[0] - pi4[1, 1] * du4[1] - pi4[1, 2] * du4[2] - pi4[1, 3] * du4[3],
           pi4[2, 0] * du4[0] - pi4[2, 1] * du4[1] - pi4[2, 2] * du4[2] - pi4[2, 3] * du4[3],
           pi4[3, 0] * du4[0] - pi4[3, 1] * du4[1] - pi4[3, 2] * du4[2] - pi4[3, 3] * du4[3])  # pi^{j a} Du_a
    rot = ue / tau  # the local frame's boost in (tau, eta-hat) along the particle, per unit proper time
    for k in range(npair):
        i, j = PAIRS[k]
        x_ij = 0.5 * (aps[i, j] + aps[j, i]) - delta[i, j] * pisig / 3.0 if t_pipi != 0.0 else 0.0
        src = (-pi4[i, j] + 2.0 * eta * sig[i, j] - d_pipi * pi4[i, j] * theta - t_pipi * x_ij + phi7 * ypp[k]
               + l_piPi * bulk * sig[i, j])
        # gamma d pi/dtau = D pi - G (V1.2; in the local frame G^{ij} = (u^eta-hat/tau)(delta_i3 pi^{tau j} +
        # delta_j3 pi^{i tau}))
        conn = rot * ((pi4[0, j] if i == 3 else 0.0) + (pi4[i, 0] if j == 3 else 0.0))
        rate = (src / tau_pi - (u4[i] * pdu[j] + u4[j] * pdu[i]) - conn) / g
        dp[i, j] = rate
        dp[j, i] = rate
    dbulk = (-bulk - zeta * theta - d_PiPi * bulk * theta + l_Pipi * pisig) / (g * tau_Pi)
    production = -bulk * theta + pisig
    dratio = tau * production / (temp * sigma)
    dlogn = dlogn0 - gdot / g
    wdot = (1.0 + cs2) * (ts * dratio / ratio + w * dlogn)
    wb = w + bulk
    # dK^i/dtau, K^i = (w + Pi) gamma u^i + pi^{ij} u^j/gamma
    dk0 = dk1 = dk2 = 0.0
    for i in range(1, top):
        dpu = -pi4[0, i] * gdot  # gamma d(pi^{tau i})/dtau
        for j in range(1, top):
            dpu += dp[i, j] * u4[j] + pi4[i, j] * acc[j - 1]
        dk = (wdot + dbulk) * g * u4[i] + wb * (gdot * u4[i] + g * acc[i - 1]) + dpu / g
        if i == 1:
            dk0 = dk
        elif i == 2:
            dk1 = dk
        else:
            dk2 = dk
    d3 = dp[1, 3] if full else 0.0
    d4 = dp[2, 3] if full else 0.0
    return (dk0, dk1, dk2, dratio, dbulk, dp[1, 1], dp[1, 2], dp[2, 2], d3, d4, theta, production,
            sig[1, 1], sig[1, 2], sig[2, 2], sig[1, 3] if full else 0.0, sig[2, 3] if full else 0.0)

@njit(cache=True)
def _pi_pi(pi4: np.ndarray, delta: np.ndarray, app: np.ndarray) -> tuple:
    """The components ``PAIRS`` of pi_a^<mu pi^nu>a = sym(pi g pi) - Delta tr/3 (pi is transverse already)."""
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
            app[2, 2] - delta[2, 2] * tr / 3.0, 0.5 * (app[1, 3] + app[3, 1]) - delta[1, 3] * tr / 3.0,
            0.5 * (app[2, 3] + app[3, 2]) - delta[2, 3] * tr / 3.0, app[3, 3] - delta[3, 3] * tr / 3.0)


@njit(cache=True, inline="always")
def _at(b: tuple, cx: tuple, cy: tuple, cz: tuple, k: int, a0: float, a1: float, a2: float) -> float:
    """Rate k of ``_rates`` at the acceleration (a0, a1, a2), from its values at 0 and the unit accelerations."""
    return b[k] + (cx[k] - b[k]) * a0 + (cy[k] - b[k]) * a1 + (cz[k] - b[k]) * a2


@njit(cache=True, parallel=True)
def sources(tau: float, par: np.ndarray, u: np.ndarray, gamma: np.ndarray, gradu: np.ndarray, sigma: np.ndarray,
            dsig: np.ndarray, ratio: np.ndarray, eos: np.ndarray, s: np.ndarray, bulk: np.ndarray,
            shear: np.ndarray, kdot: np.ndarray, accel: np.ndarray, dratio: np.ndarray, dbulk: np.ndarray,
            dshear: np.ndarray, theta: np.ndarray, production: np.ndarray, taus: np.ndarray,
            visc: np.ndarray, sig: np.ndarray) -> None:
    """Per particle: the acceleration from the momentum equation (``kdot`` = dK/dtau that the SPH force gives) and,
    at it, the rates of nu/mass, Pi and pi, theta, the production, (tau_pi, tau_Pi) into ``taus`` (N, 2), (eta,
    zeta) into ``visc`` (N, 2) and sigma^xx, sigma^xy, sigma^yy, sigma^{x eta}, sigma^{y eta} into ``sig`` (N, 5).
    ``gradu``: (N, 4) in 2+1D, (N, 9) in 3+1D (``sph.viscous_sums_with``); the geometry follows from its shape."""
    full = gradu.shape[1] == 9
    for i in prange(u.shape[0]):
        ux, uy, ue, g = u[i, 0], u[i, 1], u[i, 2], gamma[i]
        e, p, temp, cs2 = eos[i, 0], eos[i, 1], eos[i, 2], eos[i, 5]
        w = e + p
        co = coefficients(par, temp, s[i], w, p, cs2)
        pi4 = _full_pi(ux, uy, ue, g, shear[i, 0], shear[i, 1], shear[i, 2], shear[i, 3], shear[i, 4])
        scratch = np.zeros((6, 4, 4))  # sig's eta-hat entries stay 0 in 2+1D (_rates)
        delta = scratch[2]
        u4 = (g, ux, uy, ue)
        for m in range(4):
            for n in range(4):
                delta[m, n] = (ETA4[m] if m == n else 0.0) - u4[m] * u4[n]
        ypp = _pi_pi(pi4, delta, scratch[3]) if co[4] != 0.0 else (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # phi7 (DNMR)
        gr = scratch[5]  # d_j u^b at [b, j]
        if full:
            for m in range(3):
                gr[m, 0], gr[m, 1], gr[m, 2] = gradu[i, 3 * m], gradu[i, 3 * m + 1], gradu[i, 3 * m + 2]
        else:
            gr[0, 0], gr[0, 1], gr[1, 0], gr[1, 1] = gradu[i, 0], gradu[i, 1], gradu[i, 2], gradu[i, 3]
        args = (tau, ux, uy, ue, g, gr, dsig[i] / sigma[i] - 1.0 / tau, w, temp * s[i], temp, cs2, ratio[i],
                sigma[i], bulk[i], pi4, co, scratch[0], scratch[1], delta, scratch[3], scratch[4], ypp, full)
        b = _rates(0.0, 0.0, 0.0, *args)
        cx = _rates(1.0, 0.0, 0.0, *args)
        cy = _rates(0.0, 1.0, 0.0, *args)
        # the rates are linear in a: M a = kdot - b, M's columns from the unit accelerations (Cramer's rule)
        m00, m01, m10, m11 = cx[0] - b[0], cy[0] - b[0], cx[1] - b[1], cy[1] - b[1]
        r0, r1 = kdot[i, 0] - b[0], kdot[i, 1] - b[1]
        if full:
            cz = _rates(0.0, 0.0, 1.0, *args)
            m02, m12, m20, m21, m22 = cz[0] - b[0], cz[1] - b[1], cx[2] - b[2], cy[2] - b[2], cz[2] - b[2]
            r2 = kdot[i, 2] - b[2]
            c0, c1, c2 = m11 * m22 - m12 * m21, m10 * m22 - m12 * m20, m10 * m21 - m11 * m20
            det = m00 * c0 - m01 * c1 + m02 * c2
            a0 = (r0 * c0 - m01 * (r1 * m22 - m12 * r2) + m02 * (r1 * m21 - m11 * r2)) / det
            a1 = (m00 * (r1 * m22 - m12 * r2) - r0 * c1 + m02 * (m10 * r2 - r1 * m20)) / det
            a2 = (m00 * (m11 * r2 - r1 * m21) - m01 * (m10 * r2 - r1 * m20) + r0 * c2) / det
        else:
            cz = b
            det = m00 * m11 - m01 * m10
            a0 = (m11 * r0 - m01 * r1) / det
            a1 = (-m10 * r0 + m00 * r1) / det
            a2 = 0.0
        accel[i, 0], accel[i, 1], accel[i, 2] = a0, a1, a2
        # every rate at a, from the evaluations
        dratio[i], dbulk[i] = _at(b, cx, cy, cz, 3, a0, a1, a2), _at(b, cx, cy, cz, 4, a0, a1, a2)
        for k in range(5):
            dshear[i, k] = _at(b, cx, cy, cz, 5 + k, a0, a1, a2)
            sig[i, k] = _at(b, cx, cy, cz, 12 + k, a0, a1, a2)
        theta[i], production[i] = _at(b, cx, cy, cz, 10, a0, a1, a2), _at(b, cx, cy, cz, 11, a0, a1, a2)
        taus[i, 0], taus[i, 1] = co[1], co[7]
        visc[i, 0], visc[i, 1] = co[0], co[6]


@njit(cache=True, parallel=True)
def _stress_sizes(u: np.ndarray, gamma: np.ndarray, eos: np.ndarray, bulk: np.ndarray,
                  shear: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """sqrt(pi_{mu nu} pi^{mu nu}) and sqrt(3) |Pi|, each over sqrt(e^2 + 3 P^2), per particle."""
    n = u.shape[0]
    rs, rb = np.empty(n), np.empty(n)
    for i in prange(n):
        pi4 = _full_pi(u[i, 0], u[i, 1], u[i, 2], gamma[i], shear[i, 0], shear[i, 1], shear[i, 2], shear[i, 3],
                       shear[i, 4])
        q = 0.0
        for m in range(4):
            for k in range(4):
                q += ETA4[m] * ETA4[k] * pi4[m, k] * pi4[m, k]
        size = np.sqrt(eos[i, 0] ** 2 + 3.0 * eos[i, 1] ** 2)
        rs[i] = np.sqrt(max(q, 0.0)) / size
        rb[i] = np.sqrt(3.0) * abs(bulk[i]) / size
    return rs, rb


@njit(cache=True, parallel=True)
def _parts(u: np.ndarray, gamma: np.ndarray, shear: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """pi^{tau tau}, pi^{tau i} (N, 3) and pi^{eta-hat eta-hat} (N,) (:func:`_full_pi`)."""
    n = u.shape[0]
    p00, p0, pee = np.empty(n), np.empty((n, 3)), np.empty(n)
    for i in prange(n):
        pi4 = _full_pi(u[i, 0], u[i, 1], u[i, 2], gamma[i], shear[i, 0], shear[i, 1], shear[i, 2], shear[i, 3],
                       shear[i, 4])
        p00[i], pee[i] = pi4[0, 0], pi4[3, 3]
        p0[i, 0], p0[i, 1], p0[i, 2] = pi4[0, 1], pi4[0, 2], pi4[0, 3]
    return p00, p0, pee


def tensor_parts(u: np.ndarray, gamma: np.ndarray, shear: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """pi^{tau tau}, pi^{tau i} (N, 3) and tau^2 pi^{eta eta} (N,) from orthogonality and tracelessness (V1.1), the
    local-frame components of the flow u = (u^x, u^y, tau u^eta) and the five evolved ``shear`` columns."""
    return _parts(np.ascontiguousarray(u, dtype=np.float64), np.ascontiguousarray(gamma, dtype=np.float64),
                  np.ascontiguousarray(shear, dtype=np.float64))


@njit(cache=True, parallel=True)
def _fluxes(tau: float, u: np.ndarray, gamma: np.ndarray, press: np.ndarray, shear: np.ndarray, sigma: np.ndarray,
            full: bool, out: np.ndarray) -> None:
    """The momentum fluxes over sigma*^2 of the SPH force (``sph.viscous_sums_with``): y^{ji} = X^{ji} with X^{ab} =
    (P + Pi) delta^{ab} + pi^{ab} - pi^{tau b} u^a/gamma in the local frame (the flux through a of momentum b, less
    its advection), in 3+1D at 3 j + i with the coordinate factors of d_eta (1/tau) and of the eta momentum tau^2
    T^{tau eta} (tau); in 2+1D (y^xx, y^xy, y^yx, y^yy)."""
    nd = 3 if full else 2
    for i in prange(u.shape[0]):
        g = gamma[i]
        pi4 = _full_pi(u[i, 0], u[i, 1], u[i, 2], g, shear[i, 0], shear[i, 1], shear[i, 2], shear[i, 3],
                       shear[i, 4])
        s2 = sigma[i] * sigma[i]
        for a in range(nd):
            for b in range(nd):
                x = pi4[a + 1, b + 1] - pi4[0, b + 1] * u[i, a] / g + (press[i] if a == b else 0.0)
                if a == 2:
                    x /= tau
                if b == 2:
                    x *= tau
                out[i, nd * a + b] = x / s2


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
        if self.dim not in (2, 3):
            raise ValueError(f"Viscous: dim {self.dim}; the viscous EOM is built for 2+1D and 3+1D")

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
            shear = 2.0 * fl.eta[:, None] * fl.sig
            # at the cold, dilute edge the Navier-Stokes stress can exceed the fluid's own T^{mu nu}: regulated
            # as after every step (else the flow has no root there)
            (_, _, _, bulk, shear), scaled = self.regulate((*free[:3], bulk, shear), fl)
            if scaled:
                log.info("firststep: the Navier-Stokes stresses of %d particles exceed viscbound, scaled down",
                         scaled)
        return pos, self._q(p.tau, pos, u, nu, bulk, shear), nu, bulk, shear

    def _q(self, tau: float, pos: np.ndarray, u: np.ndarray, nu: np.ndarray, bulk: np.ndarray,
           shear: np.ndarray) -> np.ndarray:
        """q = tau T^{tau i}/sigma* (N, 3) of the flow u and the stresses (the eta component tau^2 T^{tau eta-hat}/
        sigma*, the covariant -tau T^tau_eta/sigma*: conserved, as the ideal EOM's Pi_eta, of which it is the
        viscous form)."""
        from ..eos.lookup import fill

        sigma = sph.density(pos, self.nu, self.hxy, self.het, self.dim, np.empty(pos.shape[0]))
        gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
        s = (nu / self.nu) * sigma / (tau * gamma)
        out, phase = np.empty((s.shape[0], 6)), np.empty(s.shape[0], dtype=np.int8)
        fill(self.kernel, np.ascontiguousarray(s), np.ascontiguousarray(s * self.nb / nu), True, out, phase)
        _, p0, _ = tensor_parts(u, gamma, shear)
        k = ((out[:, 0] + out[:, 1] + bulk) * gamma)[:, None] * u + p0  # T^{tau i} (local frame)
        return self._scale(tau, k * (tau / sigma)[:, None])

    def _scale(self, tau: float, k: np.ndarray) -> np.ndarray:
        """The eta column times tau (tau T^{tau eta-hat} -> tau^2 T^{tau eta-hat}); in place."""
        if self.dim == 3:
            k[:, 2] *= tau
        return k

    def flow(self, tau: float, y: tuple[np.ndarray, ...]) -> Fluid:
        return self.rhs(tau, y)[1]

    def rhs(self, tau: float, y: tuple[np.ndarray, ...]) -> tuple[tuple[np.ndarray, ...], Fluid]:
        """dy/dtau and the ViscousFluid at (tau, y); a particle that goes non-physical raises NumericalError."""
        pos, q, nu, bulk, shear = y
        n = pos.shape[0]
        try:
            cl = sph.cells(pos, self.hxy, self.het, self.dim)
        except ValueError as exc:
            raise NumericalError(f"at tau = {tau:.6g} fm: {exc}") from None
        sigma = sph.density_with(cl, pos, self.nu, self.hxy, self.het, self.dim, np.empty(n))
        ratio = nu / self.nu
        kvec = q * (sigma / tau)[:, None]  # T^{tau i} in the local frame
        if self.dim == 3:
            kvec[:, 2] /= tau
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
        # the momentum fluxes over sigma*^2 (_fluxes), y^{ji}: through j, of momentum i
        full = self.dim == 3
        flux = np.empty((n, 9 if full else 4))
        _fluxes(float(tau), u, gamma, np.ascontiguousarray(eos[:, 1] + bulk), np.ascontiguousarray(shear), sigma,
                full, flux)
        gradu, dsig, force = sph.viscous_sums_with(cl, pos, self.nu, sigma, u, flux, self.hxy, self.dim, self.het,
                                                   float(tau))
        dq = force * (-tau)
        # dK/dtau of K = sigma* q/tau (sigma* q/tau^2 for the eta column)
        kvec_dot = (sigma / tau)[:, None] * dq + ((dsig / sigma) - 1.0 / tau)[:, None] * kvec
        if full:
            kvec_dot[:, 2] = (sigma / tau**2) * dq[:, 2] + ((dsig / sigma) - 2.0 / tau) * kvec[:, 2]
        accel, dratio, dbulk = np.empty((n, 3)), np.empty(n), np.empty(n)
        dshear, theta, production, taus = np.empty((n, 5)), np.empty(n), np.empty(n), np.empty((n, 2))
        visc, sig = np.empty((n, 2)), np.empty((n, 5))
        sources(float(tau), self.transport.par, u, gamma, gradu, sigma, dsig, ratio, eos, s, np.ascontiguousarray(bulk),
                np.ascontiguousarray(shear), np.ascontiguousarray(kvec_dot), accel, dratio, dbulk, dshear, theta,
                production, taus, visc, sig)
        fl.theta, fl.production, fl.tau_pi, fl.tau_bulk = theta, production, taus[:, 0], taus[:, 1]
        fl.eta, fl.zeta, fl.sig = visc[:, 0], visc[:, 1], sig
        dpos = u / gamma[:, None]
        if full:
            dpos[:, 2] /= tau
        return (dpos, dq, dratio * self.nu, dbulk, dshear), fl

    # --- bookkeeping (solvediff) ---------------------------------------------------------------------------------

    def energies(self, tau: float, y: tuple[np.ndarray, ...], fl: Fluid) -> tuple[float, float]:
        """E = sum mass tau T^{tau tau}/sigma* and dE_z/dtau = sum mass tau^2 T^{eta eta}/sigma*, tau^2 T^{eta eta} =
        (w + Pi)(tau u^eta)^2 + P + Pi + tau^2 pi^{eta eta} (PHYSICS.md 1.8 with the viscous T^{mu nu}), GeV and
        GeV/fm (per unit eta in 2+1D)."""
        _, _, _, bulk, shear = y
        p00, _, pee = tensor_parts(fl.u, fl.gamma, shear)
        w = fl.e + fl.P + bulk
        e = float(np.sum(self.nu * tau * (w * fl.gamma**2 - fl.P - bulk + p00) / fl.sigma))
        return e, float(np.sum(self.nu * (w * fl.u[:, 2] ** 2 + fl.P + bulk + pee) / fl.sigma))

    def energy(self, p: Particles, which: np.ndarray) -> float:
        """E of the particles ``which`` of a level [GeV]."""
        p00, _, _ = tensor_parts(p.u[which], p.gamma[which], p.shear[which])
        w = p.e[which] + p.P[which] + p.bulk[which]
        return float(np.sum(p.mass[which] * p.tau * (w * p.gamma[which] ** 2 - p.P[which] - p.bulk[which] + p00)
                            / p.sigma[which]))

    def work_rate(self, p: Particles) -> np.ndarray:
        """mass tau^2 T^{eta eta}/sigma* (``energies``) of the particles in the EOM, 0 for the others [GeV/fm]."""
        out = np.zeros(len(p))
        a = p.active
        if a.any():
            _, _, pee = tensor_parts(p.u[a], p.gamma[a], p.shear[a])
            press = p.P[a] + p.bulk[a]
            out[a] = p.mass[a] * ((p.e[a] + press) * p.u[a, 2] ** 2 + press + pee) / p.sigma[a]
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
