"""settrinimode() / machconeini(): the predefined initial transverse boosts and the Mach-cone IC (``itrinimode``).

The option file's ``set itrinimode NN`` (manual, section II): "this switcher provides user with some predefined IC
to choose from ... pure NEXUS IC, NEXUS plus some initial transverse velocity using two different formulae and
Mach Cone IC": 00 pure NeXus initial transverse boost, 09 NeXus + tanh() initial transverse boost, 11 a way of
transverse boost using rapfactor, 15 Mach Cone IC. The manual gives neither the formulae nor their parameters;
spherio's choices:

* **00** -- the IC's velocity is kept as it is.
* **09** -- NeXus + tanh(): on top of the IC's velocity, a radial boost whose velocity is v_r = tanh(alpha r),
  r the transverse distance from the beam axis (x = y = 0). "On top" is the relativistic composition: the IC's
  four-velocity is taken as measured in a local frame that moves radially with tanh(alpha r), u' = L(beta) u with
  beta = tanh(alpha r) r_hat, so |v| < 1 always and an IC at rest gets exactly v_r = tanh(alpha r), v_phi = 0.
  ``alpha`` defaults to :data:`ALPHA_TANH` = 0.02 / fm (v_r = 0.10 at r = 5 fm, 0.16 at 8 fm: a small
  pre-equilibrium flow for tau0 ~ 1 fm/c).
* **11** -- rapfactor: the transverse flow is replaced by the radial profile of transverse rapidity
  y_T = rapfactor * r (v_r = tanh(rapfactor r)); the IC's longitudinal motion is kept (the IC's transverse velocity is
  dropped, then the same radial boost is applied: u^eta is unchanged, u_T = sinh(y_T) sqrt(1 + (tau u^eta)^2)).
  ``rapfactor`` defaults to :data:`RAPFACTOR` = 0.02 / fm, the same profile as 09's default for an IC at rest (the
  two modes differ in what they do with the IC's own transverse flow).
* **15** -- machconeini(): the IC is kept and one extra, heavy SPH particle is placed on top of it with its own
  position, velocity and entropy (:class:`MachCone`; defaults: at x = -4 fm, y = 0, eta = 0, moving with v_x = 0.9,
  entropy nu = 300, about ten times that of a particle within 2 fm of the axis of a central Au+Au Glauber IC (default
  norm) on the manual's 25 x 25 lattice, ~30 per unit eta in 2+1D; no baryon number or charges. In 3+1D a lattice
  particle carries deta times less, ~15 with deta = 0.48: scale nu to taste).

A boost changes gamma, and setin() computes nu_i = s gamma tau0 dV after the boost, so the rest-frame densities of
the IC are kept: :func:`radial_boost` multiplies nu, nb, ns and nq by gamma'/gamma. Apply the boost to the aside
particles (T < tempfinal) as well when they are to be consistent with the fluid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..state import SPHState

__all__ = ["ALPHA_TANH", "ITRINIMODES", "RAPFACTOR", "MachCone", "machconeini", "radial_boost", "settrinimode"]

ALPHA_TANH = 0.02
"""Default alpha [1/fm] of itrinimode 09: v_r = tanh(alpha r) on top of the IC's velocity."""
RAPFACTOR = 0.02
"""Default rapfactor [1/fm] of itrinimode 11: transverse rapidity y_T = rapfactor * r."""
ITRINIMODES = {0: "pure NeXus initial transverse velocity", 9: "NeXus + tanh() initial transverse boost",
               11: "transverse boost using rapfactor", 15: "Mach cone IC (machconeini)"}
"""The itrinimode codes settrinimode() knows."""


def radial_boost(state: SPHState, slope: float, *, keep_transverse: bool = True) -> SPHState:
    """The particles boosted radially by the transverse rapidity Y = slope * r (r = sqrt(x^2 + y^2), slope [1/fm]).

    keep_transverse: compose with the particles' velocity (itrinimode 09), else drop their transverse velocity
    first (11). nu, nb, ns, nq are scaled by gamma'/gamma (the rest-frame densities are kept). Returns a new state.
    """
    if not math.isfinite(slope):
        raise ValueError(f"radial boost: the slope must be finite, not {slope}")
    x, y = state.pos[:, 0], state.pos[:, 1]
    r = np.hypot(x, y)
    with np.errstate(invalid="ignore", divide="ignore"):
        nx = np.where(r > 0.0, x / r, 0.0)
        ny = np.where(r > 0.0, y / r, 0.0)
    u = state.u.copy()
    if not keep_transverse:
        u[:, :2] = 0.0
    gamma0 = state.gamma
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    Y = slope * r
    gb, ub = np.cosh(Y), np.sinh(Y)  # gamma_b and gamma_b beta of the boost along r_hat
    ur = u[:, 0] * nx + u[:, 1] * ny  # component of u along r_hat
    du = (gb - 1.0) * ur + ub * gamma  # u' = u + [(gamma_b - 1)(r_hat.u) + gamma_b beta gamma] r_hat
    u[:, 0] += du * nx
    u[:, 1] += du * ny
    gamma_new = gb * gamma + ub * ur
    ratio = gamma_new / gamma0
    return SPHState(tau=state.tau, pos=state.pos.copy(), u=u, nu=state.nu * ratio, nb=state.nb * ratio,
                    ns=state.ns * ratio, nq=state.nq * ratio, dim=state.dim, hxy=state.hxy, het=state.het,
                    ident=state.ident.copy())


@dataclass(frozen=True)
class MachCone:
    """The extra SPH particle of machconeini() (itrinimode 15).

    x, y [fm], eta: its position; v: its velocity (v_x, v_y, tau v_eta) in the local frame, |v| < 1; nu: its entropy
    (per unit eta in 2+1D); nb, ns, nq: its baryon number, strangeness and charge. Defaults in the module docstring.
    """

    x: float = -4.0
    y: float = 0.0
    eta: float = 0.0
    v: tuple[float, float, float] = (0.9, 0.0, 0.0)
    nu: float = 300.0
    nb: float = 0.0
    ns: float = 0.0
    nq: float = 0.0

    def __post_init__(self) -> None:
        v2 = sum(float(c) ** 2 for c in self.v)
        if len(self.v) != 3 or not v2 < 1.0:
            raise ValueError(f"machconeini: the velocity must be three components with |v| < 1, not {self.v}")
        if not self.nu > 0.0:
            raise ValueError(f"machconeini: the entropy nu must be > 0, not {self.nu}")


def machconeini(state: SPHState, cone: MachCone | None = None) -> SPHState:
    """machconeini(): the state with one heavy SPH particle (:class:`MachCone`) added on top, as the last particle
    (ident one above the largest). In 2+1D its eta and v_eta must be 0."""
    cone = cone or MachCone()
    if state.dim == 2 and (cone.eta != 0.0 or cone.v[2] != 0.0):
        raise ValueError("machconeini: a 2+1D state needs the Mach-cone particle at eta = 0 with v_eta = 0")
    v = np.asarray(cone.v, dtype=np.float64)
    u = v / math.sqrt(1.0 - float(v @ v))
    ident = int(state.ident.max()) + 1 if len(state) else 0
    return SPHState(tau=state.tau, pos=np.vstack([state.pos, [[cone.x, cone.y, cone.eta]]]),
                    u=np.vstack([state.u, u[None, :]]), nu=np.append(state.nu, cone.nu),
                    nb=np.append(state.nb, cone.nb), ns=np.append(state.ns, cone.ns), nq=np.append(state.nq, cone.nq),
                    dim=state.dim, hxy=state.hxy, het=state.het, ident=np.append(state.ident, ident))


def settrinimode(state: SPHState, itrinimode: int, *, alpha: float = ALPHA_TANH, rapfactor: float = RAPFACTOR,
                 machcone: MachCone | None = None) -> SPHState:
    """settrinimode(): apply ``set itrinimode NN`` to the particles of the IC (module docstring).

    00: unchanged; 09: :func:`radial_boost` by Y = alpha r on top of the IC's velocity; 11: transverse velocity
    replaced by Y = rapfactor r; 15: :func:`machconeini` with ``machcone``. Any other code is a ValueError.
    """
    if itrinimode == 0:
        return state
    if itrinimode == 9:
        return radial_boost(state, alpha, keep_transverse=True)
    if itrinimode == 11:
        return radial_boost(state, rapfactor, keep_transverse=False)
    if itrinimode == 15:
        return machconeini(state, machcone)
    valid = ", ".join(f"{k:02d} ({v})" for k, v in ITRINIMODES.items())
    raise ValueError(f"unknown itrinimode {itrinimode:02d}; valid: {valid}")
