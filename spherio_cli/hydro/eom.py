"""dqfn(), dqfn_xy(): the ideal entropy-SPH equations of motion (PHYSICS.md 1.2, 1.3, 1.5, 1.8).

Geometries (``dim``, as in :class:`~spherio_cli.state.SPHState`): 3 = 3+1D Milne (tau, x, y, eta), 2 = the
boost-invariant 2+1D limit (tau, x, y; everything per unit eta), 1 = Cartesian 1-D (t, x), the internal mode of the
shock-tube validation. With the time factor t = tau (Milne) or 1 (Cartesian), the evolved variables are the
positions xi = (x, y, eta) and the canonical momentum per unit entropy Pi = (w/s)(u^x, u^y, tau^2 u^eta) (the eta
component covariant; ``u[:, 2]`` holds tau u^eta, so Pi_eta = tau (w/s) u[:, 2]); the Euler-Lagrange equations of
L_SPH = -sum_a nu_a t e(s_a)/sigma*_a are (PHYSICS.md 1.3(a)-(c)):

    sigma*_a   = sum_b nu_b W_ab                              (self term included; sigma* = t gamma s)
    s_a        = sigma*_a/(t gamma_a),   n_B,a = s_a nb_a/nu_a
    dPi_a/dtau = -t sum_b nu_b (P_a/sigma*_a^2 + P_b/sigma*_b^2) grad_a W_ab      (grad in x, y, eta)
    dxi_a/dtau = (u^x, u^y, u^eta)/gamma = (u[:, 0], u[:, 1], u[:, 2]/tau)/gamma

The pair sum is antisymmetric in a <-> b, so sum_a nu_a Pi_a is conserved to round-off (Pi_eta too: the Milne
metric does not depend on eta), and nu_a never changes: the total entropy is exact. u follows from Pi by
``findbt`` (the manual's beta = asinh |u|, ``iviscosity 00`` Newton or ``01`` iteration).

The EOM is an object with one small interface (:class:`Ideal`): ``variables(state)`` gives the tuple of evolved
per-particle arrays, ``rhs(tau, y)`` their derivatives and the :class:`Fluid` on the way, ``flow(tau, y)`` the
Fluid alone, ``particles(...)`` a copy for another particle set (after removals or splits). The time loop only adds
and scales such tuples, so a viscous EOM (``iviscosity 02/03``: bulk Pi and shear pi^ij per particle, extra
entries in the tuple and in its rhs) slots in beside :class:`Ideal` without touching solvediff.

All per-particle work is compiled: the SPH sums (``numerics.sph``, one cell list per right-hand side) and findbt.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Protocol

import numpy as np

from ..eos.base import Kernel
from ..errors import NumericalError
from ..numerics import sph
from ..state import Particles
from . import findbt

ALGORITHMS = {0: findbt.NEWTON, 1: findbt.ITERATION}
"""``iviscosity`` code -> the findbt algorithm of the ideal EOM."""


def time_factor(tau: float, dim: int) -> float:
    """t = tau in Milne coordinates (dim 2, 3), 1 in the Cartesian test mode (dim 1): sigma* = t gamma s."""
    return float(tau) if dim >= 2 else 1.0


@dataclass
class Fluid:
    """The thermodynamic state of every particle at one (tau, positions, Pi): what ``rhs`` computes on the way.

    sigma (N,) sigma* [fm^-2 in 2+1D, fm^-3 in 3+1D]; u (N, 3) = u^x, u^y, tau u^eta; gamma (N,); s (N,) rest-frame
    entropy density; eos (N, 6) = e [GeV/fm^3], P [GeV/fm^3], T, mu_B, mu_S [GeV], c_s^2; phase (N,) int8 (-1 out
    of the EOS range); status (N,) int8, findbt's (0 ok); beta (N,) = asinh |u|."""

    sigma: np.ndarray
    u: np.ndarray
    gamma: np.ndarray
    s: np.ndarray
    eos: np.ndarray
    phase: np.ndarray
    status: np.ndarray
    beta: np.ndarray  # asinh |u|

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
    def mu_B(self) -> np.ndarray:
        return self.eos[:, 3]

    @property
    def cs2(self) -> np.ndarray:
        return self.eos[:, 5]

    @property
    def w_over_s(self) -> np.ndarray:
        return (self.eos[:, 0] + self.eos[:, 1]) / self.s


def _covariant(tau: float, u: np.ndarray, dim: int) -> np.ndarray:
    """(u^x, u^y, tau^2 u^eta) from u = (u^x, u^y, tau u^eta); the components ``dim`` does not use set to 0."""
    out = np.zeros_like(u)
    out[:, 0] = u[:, 0]
    if dim >= 2:
        out[:, 1] = u[:, 1]
    if dim == 3:
        out[:, 2] = tau * u[:, 2]
    return out


def momentum_from_u(tau: float, sigma: np.ndarray, u: np.ndarray, nu: np.ndarray, nb: np.ndarray,
                    kernel: Kernel, dim: int = 2) -> np.ndarray:
    """Pi = (w/s)(u^x, u^y, tau^2 u^eta) (N, 3) of the flow ``u`` at the reference densities ``sigma``."""
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    s = sigma / (time_factor(tau, dim) * gamma)
    out = np.empty((s.shape[0], 6))
    phase = np.empty(s.shape[0], dtype=np.int8)
    from ..eos.lookup import fill

    fill(kernel, np.ascontiguousarray(s), np.ascontiguousarray(s * nb / nu), True, out, phase)
    return ((out[:, 0] + out[:, 1]) / s)[:, None] * _covariant(tau, u, dim)


def fluid(tau: float, sigma: np.ndarray, mom: np.ndarray, nu: np.ndarray, nb: np.ndarray, kernel: Kernel,
          dim: int = 2, algorithm: int = findbt.NEWTON, guess: np.ndarray | None = None) -> Fluid:
    """The state of the particles from sigma* and Pi (findbt): |Pi|^2 = Pi_x^2 + Pi_y^2 + Pi_eta^2/tau^2,
    beta = asinh |u| from (w/s)(sigma*/(t cosh beta)) sinh beta = |Pi|, u along Pi (contravariant). ``guess``
    (N,): starting values of beta (the previous call's), or None."""
    n = sigma.shape[0]
    d = np.zeros((n, 3))
    d[:, 0] = mom[:, 0]
    if dim >= 2:
        d[:, 1] = mom[:, 1]
    if dim == 3:
        d[:, 2] = mom[:, 2] / tau  # tau u^eta direction
    pmag = np.sqrt(np.einsum("ij,ij->i", d, d))
    warm = guess is not None and guess.shape == (n,)
    beta = np.array(guess, dtype=np.float64) if warm else np.empty(n)
    eos = np.empty((n, 6))
    phase, status = np.empty(n, dtype=np.int8), np.empty(n, dtype=np.int8)
    findbt.solve(kernel, np.ascontiguousarray(sigma), time_factor(tau, dim), pmag, np.ascontiguousarray(nb / nu),
                 int(algorithm), warm, beta, eos, phase, status)
    umag = np.sinh(beta)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = d * np.where(pmag > 0.0, umag / np.where(pmag > 0.0, pmag, 1.0), 0.0)[:, None]
    u[status == findbt.NO_ROOT] = 0.0  # no NaN in u: the status tells (a NaN Pi)
    gamma = np.cosh(beta)
    return Fluid(sigma, u, gamma, sigma / (time_factor(tau, dim) * gamma), eos, phase, status, beta)


def energies(tau: float, nu: np.ndarray, fl: Fluid, dim: int = 2) -> tuple[float, float]:
    """E = sum nu t (w gamma^2 - P)/sigma* and the longitudinal work rate dE_z/dtau = sum nu (w (tau u^eta)^2 +
    P)/sigma* (PHYSICS.md 1.8; from d_tau(tau T^tautau) + d_i(tau T^itau) + tau^2 T^etaeta = 0, so E + E_z is
    conserved; 0 in the Cartesian mode). Per unit eta in 2+1D, GeV and GeV/fm."""
    w = fl.e + fl.P
    t = time_factor(tau, dim)
    e = float(np.sum(nu * t * (w * fl.gamma**2 - fl.P) / fl.sigma))
    if dim == 1:
        return e, 0.0
    return e, float(np.sum(nu * (w * fl.u[:, 2] ** 2 + fl.P) / fl.sigma))


@dataclass(frozen=True)
class Ideal:
    """The ideal EOM of one set of particles (module docstring): per-particle constants and the settings.

    nu, nb (N,): entropy and baryon number per particle; ``kernel`` = ``eos.kernel()``; hxy [fm], het; dim;
    ``algorithm``: findbt's (``ALGORITHMS[iviscosity]``). Variables y = (pos (N, 3), Pi (N, 3))."""

    kernel: Kernel
    nu: np.ndarray
    nb: np.ndarray
    hxy: float
    het: float
    dim: int
    algorithm: int = findbt.NEWTON
    ident: np.ndarray | None = None  # labels for the diagnostics
    s_cold: float = 0.0  # below this s [fm^-3] an EOS lookup out of range is tolerated (the particle is too cold)
    last_beta: list = field(default_factory=list, compare=False)  # findbt's warm start: the previous rhs's beta
    last_cells: list = field(default_factory=list, compare=False)  # the last rhs's cell list (for the freeze-out)

    names = ("pos", "mom")  # the Particles columns y holds, in order (solvediff gathers and scatters them by name)

    def particles(self, nu: np.ndarray, nb: np.ndarray, ident: np.ndarray | None = None) -> Ideal:
        """The same EOM for another set of particles (after removals or splits)."""
        return replace(self, nu=nu, nb=nb, ident=ident, last_beta=[], last_cells=[])

    def initial(self, p: Particles) -> tuple[np.ndarray, ...]:
        """y of the particles of the level ``p`` (all of them: firststep())."""
        return self.variables(p.tau, p.pos, p.u)

    def energies(self, tau: float, y: tuple[np.ndarray, ...], fl: Fluid) -> tuple[float, float]:
        """E and dE_z/dtau of these particles (:func:`energies`)."""
        return energies(tau, self.nu, fl, self.dim)

    def energy(self, p: Particles, which: np.ndarray) -> float:
        """E = sum nu t (w gamma^2 - P)/sigma* of the particles ``which`` of a level [GeV]."""
        w = p.e[which] + p.P[which]
        return float(np.sum(p.nu[which] * time_factor(p.tau, p.dim) * (w * p.gamma[which] ** 2 - p.P[which])
                            / p.sigma[which]))

    def work_rate(self, p: Particles) -> np.ndarray:
        """nu (w (tau u^eta)^2 + P)/sigma* of the level's particles in the EOM, 0 for the others [GeV/fm]; 0 in the
        Cartesian mode."""
        out = np.zeros(len(p))
        a = p.active
        if p.dim == 1 or not a.any():
            return out
        w = p.e[a] + p.P[a]
        out[a] = p.nu[a] * (w * p.u[a, 2] ** 2 + p.P[a]) / p.sigma[a]
        return out

    def max_step(self, fl: Fluid | None) -> float:
        """No limit of its own on the step (the viscous EOM's relaxation times set one)."""
        return float("inf")

    def regulate(self, y: tuple[np.ndarray, ...], fl: Fluid) -> tuple[tuple[np.ndarray, ...], int]:
        """Nothing to regulate."""
        return y, 0

    def report(self, fl: Fluid | None) -> dict[str, Any]:
        """Nothing more to log per step."""
        return {}

    def variables(self, tau: float, pos: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, ...]:
        """y at tau from positions and the flow u (N, 3) = u^x, u^y, tau u^eta."""
        sigma = sph.density(pos, self.nu, self.hxy, self.het, self.dim, np.empty(pos.shape[0]))
        return pos.copy(), momentum_from_u(tau, sigma, u, self.nu, self.nb, self.kernel, self.dim)

    def flow(self, tau: float, y: tuple[np.ndarray, ...]) -> Fluid:
        """The :class:`Fluid` at (tau, y), without the derivatives (findbt warm from the last rhs's beta)."""
        pos, mom = y
        sigma = sph.density(pos, self.nu, self.hxy, self.het, self.dim, np.empty(pos.shape[0]))
        return fluid(tau, sigma, mom, self.nu, self.nb, self.kernel, self.dim, self.algorithm,
                     self.last_beta[0] if self.last_beta else None)

    def rhs(self, tau: float, y: tuple[np.ndarray, ...]) -> tuple[tuple[np.ndarray, ...], Fluid]:
        """dy/dtau and the Fluid at (tau, y); a particle that goes non-physical raises NumericalError."""
        pos, mom = y
        try:
            cl = sph.cells(pos, self.hxy, self.het, self.dim)
        except ValueError as exc:  # positions not finite
            raise NumericalError(f"at tau = {tau:.6g} fm: {exc}") from None
        n = pos.shape[0]
        sigma = sph.density_with(cl, pos, self.nu, self.hxy, self.het, self.dim, np.empty(n))
        fl = fluid(tau, sigma, mom, self.nu, self.nb, self.kernel, self.dim, self.algorithm,
                   self.last_beta[0] if self.last_beta else None)
        check(tau, pos, mom, fl, self)
        self.last_beta[:] = [fl.beta]
        self.last_cells[:] = [cl]
        grad = sph.symmetric_gradient_sum_with(cl, pos, self.nu, fl.P / sigma**2, self.hxy, self.het, self.dim,
                                               np.empty((n, 3)))
        dmom = grad
        dmom *= -time_factor(tau, self.dim)
        dpos = fl.u / fl.gamma[:, None]
        if self.dim == 3:
            dpos[:, 2] /= tau
        return (dpos, dmom), fl


class Checked(Protocol):
    """What ``check`` reads of an EOM."""

    @property
    def ident(self) -> np.ndarray | None: ...
    @property
    def dim(self) -> int: ...
    @property
    def hxy(self) -> float: ...
    @property
    def het(self) -> float: ...
    @property
    def s_cold(self) -> float: ...


def check(tau: float, pos: np.ndarray, mom: np.ndarray, fl: Fluid, eom: Checked) -> None:
    """Raise NumericalError when a particle is non-physical (not finite, s <= 0, EOS out of range, no flow),
    naming tau, the first such particle and the state of its nearest neighbours. An EOS lookup out of range at
    s < ``eom.s_cold`` (below the bottom of the table: the clamped state is used) is not an error: such a particle
    is colder than tempfinal and leaves the EOM after the step."""
    cold = (fl.status == findbt.EOS_RANGE) & (fl.s < eom.s_cold)
    bad = (((fl.status != findbt.OK) & ~cold) | ~(fl.s > 0.0) | ~np.isfinite(fl.eos).all(axis=1)
           | ~np.isfinite(mom).all(axis=1))
    if not bad.any():
        return
    i = int(np.argmax(bad))
    ident = eom.ident if eom.ident is not None else np.arange(pos.shape[0])
    why = findbt.STATUS.get(int(fl.status[i]), f"status {fl.status[i]}") if fl.status[i] != findbt.OK else \
        "non-finite or non-positive state"
    d = pos - pos[i]
    if eom.dim == 3:
        d[:, 2] *= eom.hxy / eom.het
    near = np.argsort(np.einsum("ij,ij->i", d, d))[1:6]

    def describe(j: int) -> str:
        return (f"#{int(ident[j])} at ({pos[j, 0]:.4g}, {pos[j, 1]:.4g}, {pos[j, 2]:.4g}): sigma* {fl.sigma[j]:.4g}, "
                f"s {fl.s[j]:.4g} fm^-3, T {fl.T[j]:.4g} GeV, u ({fl.u[j, 0]:.4g}, {fl.u[j, 1]:.4g}, "
                f"{fl.u[j, 2]:.4g}), |Pi| {np.linalg.norm(mom[j]):.4g}")

    raise NumericalError(f"at tau = {tau:.6g} fm, {int(bad.sum())} SPH particle(s) non-physical ({why}); first: "
                         f"{describe(i)}; nearest neighbours: " + "; ".join(describe(int(j)) for j in near))
