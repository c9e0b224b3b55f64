"""Ideal entropy-SPH equations of motion in 2+1D boost-invariant Milne coordinates (PHYSICS.md 1.2, 1.3(b), 1.5).

The evolved variables are the transverse positions x_a = (x, y) and the canonical momentum per unit entropy
Pi_a = (w/s)_a u_a (w = e + P), the momentum per particle divided by nu_a (PHYSICS.md 1.3(b), the Euler-Lagrange
equation of L_SPH = -sum_a nu_a tau e(s_a)/sigma*_a):

    sigma*_a   = sum_b nu_b W_ab                               (self term included; PHYSICS.md 1.2)
    s_a        = sigma*_a / (tau gamma_a),  n_B,a = s_a nb_a/nu_a
    dPi_a/dtau = -tau sum_b nu_b (P_a/sigma*_a^2 + P_b/sigma*_b^2) grad_a W_ab      (PHYSICS.md 1.3(b))
    dx_a/dtau  = u_a / gamma_a

The pair sum is antisymmetric in a <-> b, so sum_a nu_a Pi_a is conserved to round-off, and nu_a never changes
(the total entropy is exactly constant). u is recovered from Pi (PHYSICS.md 1.3(c), the last paragraph) by solving
(w/s)(s) |u| = |Pi| with s = sigma*/(tau gamma), gamma = sqrt(1 + |u|^2), by Newton's method in |u|: with
d ln(w/s)/d ln s = c_s^2 (exact at mu_B = 0; only the Newton slope uses it) and d ln s/d ln gamma = -1, the slope
is d[(w/s)|u|]/d|u| = (w/s)(1 - c_s^2 |u|^2/gamma^2) > 0, so the root is unique.

Everything is vectorised over particles: numpy, the compiled EOS lookup ``lookup.fill`` and the SPH sums of
``numerics.sph`` (one cell list per right-hand side, called from Python). Only ``dim == 2`` is supported here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..eos.base import OUT_OF_RANGE, Kernel
from ..eos.lookup import fill
from ..numerics import sph


@dataclass
class Fluid:
    """The thermodynamic state of every particle at one (tau, positions, Pi): what ``rhs`` computes on the way."""

    sigma: np.ndarray  # sigma*_a (N,)
    u: np.ndarray  # (N, 3): u^x, u^y, 0
    gamma: np.ndarray  # (N,)
    s: np.ndarray  # rest-frame entropy density [fm^-3]
    eos: np.ndarray  # (N, 6): e, P, T, mu_B, mu_S, c_s^2
    phase: np.ndarray  # (N,) int8; -1 out of the EOS range

    @property
    def e(self) -> np.ndarray:
        return self.eos[:, 0]

    @property
    def P(self) -> np.ndarray:
        return self.eos[:, 1]

    @property
    def T(self) -> np.ndarray:
        return self.eos[:, 2]

    @property
    def w_over_s(self) -> np.ndarray:
        return (self.eos[:, 0] + self.eos[:, 1]) / self.s


def _lookup(kernel: Kernel, s: np.ndarray, nb: np.ndarray, nu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    out = np.empty((s.shape[0], 6))
    phase = np.empty(s.shape[0], dtype=np.int8)
    fill(kernel, np.ascontiguousarray(s), np.ascontiguousarray(s * nb / nu), True, out, phase)
    return out, phase


def momentum_from_u(tau: float, sigma: np.ndarray, u: np.ndarray, nu: np.ndarray, nb: np.ndarray,
                    kernel: Kernel) -> np.ndarray:
    """Pi = (w/s) u (N, 3) of the flow ``u`` at the reference densities ``sigma`` (initialisation)."""
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    s = sigma / (tau * gamma)
    out, _ = _lookup(kernel, s, nb, nu)
    return ((out[:, 0] + out[:, 1]) / s)[:, None] * u


def fluid(tau: float, sigma: np.ndarray, mom: np.ndarray, nu: np.ndarray, nb: np.ndarray, kernel: Kernel,
          tol: float = 1e-14, maxiter: int = 60) -> Fluid:
    """The state of the particles from sigma* and the canonical momentum ``mom`` = Pi (N, 3): solves
    (w/s)(sigma*/(tau gamma)) |u| = |Pi| for |u| (Newton, from |u| = 0), then the EOS at the solution."""
    pmag = np.sqrt(np.einsum("ij,ij->i", mom, mom))
    x = np.zeros_like(pmag)  # |u|
    moving = pmag > 0.0
    for _ in range(maxiter):
        if not moving.any():
            break
        idx = np.nonzero(moving)[0]
        g = np.sqrt(1.0 + x[idx] ** 2)
        s = sigma[idx] / (tau * g)
        out, _ = _lookup(kernel, s, nb[idx], nu[idx])
        ws = (out[:, 0] + out[:, 1]) / s
        cs2 = np.clip(out[:, 5], 0.0, 1.0)
        slope = ws * (1.0 - cs2 * x[idx] ** 2 / g**2)
        step = (ws * x[idx] - pmag[idx]) / np.where(slope > 0.0, slope, ws)
        xn = np.maximum(x[idx] - step, 0.5 * x[idx])  # never below zero
        x[idx] = xn
        moving[idx] = np.abs(step) > tol * np.maximum(xn, 1e-300)
    if moving.any():
        raise ArithmeticError(f"eom.fluid: |u| did not converge for {int(moving.sum())} particles")
    gamma = np.sqrt(1.0 + x * x)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(pmag[:, None] > 0.0, mom * (x / np.where(pmag > 0.0, pmag, 1.0))[:, None], 0.0)
    s = sigma / (tau * gamma)
    out, phase = _lookup(kernel, s, nb, nu)
    return Fluid(sigma, u, gamma, s, out, phase)


def rhs(tau: float, pos: np.ndarray, mom: np.ndarray, nu: np.ndarray, nb: np.ndarray, kernel: Kernel,
        hxy: float, het: float = 1.0, dim: int = 2) -> tuple[np.ndarray, np.ndarray, Fluid]:
    """d pos/dtau (N, 3) and d Pi/dtau (N, 3) at (tau, pos, Pi), and the :class:`Fluid` they were computed from.

    pos (N, 3) = (x, y, 0) [fm], mom = Pi = (w/s) u (N, 3) [GeV], nu (N,) entropy per particle (per unit eta), nb
    (N,) baryon number per particle, ``kernel`` = ``eos.kernel()``, hxy [fm]. PHYSICS.md 1.3(b) with the symmetric
    pressure-gradient sum of 1.5: sum_b nu_b (P_a/sigma*_a^2 + P_b/sigma*_b^2) grad_a W_ab =
    f_a gradient_sum(nu, 1)_a + gradient_sum(nu, f)_a with f = P/sigma*^2.
    """
    if dim != 2:
        raise NotImplementedError(f"eom.rhs: dim {dim}; only the 2+1D boost-invariant EOM (dim 2) is implemented")
    cl = sph.cells(pos, hxy, het, dim)
    sigma = sph.density_with(cl, pos, nu, hxy, het, dim, np.empty(pos.shape[0]))
    fl = fluid(tau, sigma, mom, nu, nb, kernel)
    if np.any(fl.phase == OUT_OF_RANGE):
        raise ArithmeticError(f"eom.rhs: {int(np.sum(fl.phase == OUT_OF_RANGE))} particles out of the EOS range "
                              f"at tau = {tau:g} fm")
    f = fl.P / sigma**2
    g1 = sph.gradient_sum_with(cl, pos, nu, np.ones_like(f), hxy, het, dim, np.empty((pos.shape[0], 3)))
    gf = sph.gradient_sum_with(cl, pos, nu, f, hxy, het, dim, np.empty((pos.shape[0], 3)))
    dmom = -tau * (f[:, None] * g1 + gf)
    dmom[:, 2] = 0.0
    dpos = fl.u / fl.gamma[:, None]
    dpos[:, 2] = 0.0
    return dpos, dmom, fl


def fluid_at(tau: float, pos: np.ndarray, mom: np.ndarray, nu: np.ndarray, nb: np.ndarray, kernel: Kernel,
             hxy: float, het: float = 1.0, dim: int = 2) -> Fluid:
    """The :class:`Fluid` at (tau, pos, Pi) without the derivatives (diagnostics)."""
    sigma = sph.density(pos, nu, hxy, het, dim, np.empty(pos.shape[0]))
    return fluid(tau, sigma, mom, nu, nb, kernel)


def energies(tau: float, nu: np.ndarray, fl: Fluid) -> tuple[float, float]:
    """E = sum nu tau (w gamma^2 - P)/sigma* and dE_z/dtau = sum nu P/sigma* (PHYSICS.md 1.8)."""
    w = fl.e + fl.P
    return (float(np.sum(nu * tau * (w * fl.gamma**2 - fl.P) / fl.sigma)), float(np.sum(nu * fl.P / fl.sigma)))
