"""The time loop of the ideal 2+1D entropy-SPH evolution (SPheRIO's solvediff; PHYSICS.md 1.7).

``evolve(state, eos_kernel, dtau, tau_end, method)`` integrates ``eom.rhs`` for the positions and the canonical
momenta Pi = (w/s) u with fixed steps ``dtau`` from ``state.tau`` to ``tau_end`` (the last step shortened to land
on it) and returns the final :class:`SPHState` and a :class:`StepLog` (tau, total entropy, max T, E and the
longitudinal work rate dE_z/dtau of PHYSICS.md 1.8, at the start and after every step). Methods:

- ``"rk2"``: the midpoint method of v-USPhydro and CCAKE (PHYSICS.md 1.7): y* = y0 + dt/2 f(y0), y1 = y0 + dt f(y*);
- ``"heun"``: the predictor-corrector y* = y0 + dt f(y0), y1 = y0 + dt/2 (f(y0) + f(y*));
- ``"rk4"``: classical fourth order.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..eos.base import Kernel
from ..numerics import sph
from ..state import SPHState
from . import eom

METHODS = ("rk2", "heun", "rk4")


@dataclass
class StepLog:
    """Per-step diagnostics, one entry at the initial time and one after every step."""

    tau: list[float] = field(default_factory=list)
    entropy: list[float] = field(default_factory=list)  # sum nu (per unit eta)
    t_max: list[float] = field(default_factory=list)  # max T [GeV]
    energy: list[float] = field(default_factory=list)  # E (PHYSICS.md 1.8) [GeV per unit eta]
    dez: list[float] = field(default_factory=list)  # dE_z/dtau [GeV/fm per unit eta]

    def record(self, tau: float, nu: np.ndarray, fl: eom.Fluid) -> None:
        e, dez = eom.energies(tau, nu, fl)
        self.tau.append(float(tau))
        self.entropy.append(float(np.sum(nu)))
        self.t_max.append(float(np.max(fl.T)))
        self.energy.append(e)
        self.dez.append(dez)

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(getattr(self, k)) for k in ("tau", "entropy", "t_max", "energy", "dez")}


def _step(method: str, tau: float, dt: float, pos: np.ndarray, mom: np.ndarray, k1: tuple, args: tuple) -> tuple:
    """One step from (pos, mom) at tau, ``k1`` = (dpos, dmom) the right-hand side there."""
    f = eom.rhs
    dx1, dp1 = k1
    if method == "rk2":
        dx2, dp2, _ = f(tau + 0.5 * dt, pos + 0.5 * dt * dx1, mom + 0.5 * dt * dp1, *args)
        return pos + dt * dx2, mom + dt * dp2
    if method == "heun":
        dx2, dp2, _ = f(tau + dt, pos + dt * dx1, mom + dt * dp1, *args)
        return pos + 0.5 * dt * (dx1 + dx2), mom + 0.5 * dt * (dp1 + dp2)
    dx2, dp2, _ = f(tau + 0.5 * dt, pos + 0.5 * dt * dx1, mom + 0.5 * dt * dp1, *args)
    dx3, dp3, _ = f(tau + 0.5 * dt, pos + 0.5 * dt * dx2, mom + 0.5 * dt * dp2, *args)
    dx4, dp4, _ = f(tau + dt, pos + dt * dx3, mom + dt * dp3, *args)
    return (pos + dt / 6.0 * (dx1 + 2.0 * dx2 + 2.0 * dx3 + dx4),
            mom + dt / 6.0 * (dp1 + 2.0 * dp2 + 2.0 * dp3 + dp4))


def evolve(state: SPHState, kernel: Kernel, dtau: float, tau_end: float,
           method: str = "rk2") -> tuple[SPHState, StepLog]:
    """Evolve ``state`` (dim 2) with the ideal EOM from state.tau to ``tau_end`` in steps ``dtau`` [fm/c]."""
    if method not in METHODS:
        raise ValueError(f"solvediff.evolve: method {method!r}; expected one of {METHODS}")
    if state.dim != 2:
        raise NotImplementedError(f"solvediff.evolve: dim {state.dim}; only dim 2 is implemented")
    if not dtau > 0.0:
        raise ValueError(f"solvediff.evolve: dtau = {dtau}; expected > 0")
    nu, nb, h, het, dim = state.nu, state.nb, state.hxy, state.het, state.dim
    args = (nu, nb, kernel, h, het, dim)
    tau = float(state.tau)
    pos = state.pos.copy()
    sigma = sph.density(pos, nu, h, het, dim, np.empty(len(state)))
    mom = eom.momentum_from_u(tau, sigma, state.u, nu, nb, kernel)
    log = StepLog()
    # the right-hand side at the start of each step also gives the log's state there (the one at tau_end is
    # evaluated once more, for the log and the final u)
    dpos, dmom, fl = eom.rhs(tau, pos, mom, *args)
    log.record(tau, nu, fl)
    while tau < tau_end - 1e-12 * max(1.0, abs(tau_end)):
        dt = min(dtau, tau_end - tau)
        pos, mom = _step(method, tau, dt, pos, mom, (dpos, dmom), args)
        tau += dt
        dpos, dmom, fl = eom.rhs(tau, pos, mom, *args)
        log.record(tau, nu, fl)
    final = SPHState(tau, pos, fl.u, nu.copy(), nb.copy(), state.ns.copy(), state.nq.copy(), dim, h, het,
                     state.ident.copy())
    return final, log
