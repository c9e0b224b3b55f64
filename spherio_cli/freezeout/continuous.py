"""checkce(), probce(), normal_ce(): continuous emission (``switch emcontinua on``; PHYSICS.md 2.3).

In the continuous-emission picture of Grassi, Hama and Kodama a fluid element emits particles all along its history,
with the probability P of escaping without further collisions. The manual's probce() uses the momentum-independent
approximation of its Eq. (123): with s falling linearly at its present rate until it reaches 0, the opacity integral
is (1/2) <sigma v> (n/s) s^2/|ds/dtau|, so

    P = exp(-kappa s^2 / |ds/dtau|),       kappa = <sigma v> n/(2 s)  [fm^2] (``set kappa``, 0.3 in the manual),

with ds/dtau along the particle's path (the last two time levels: its own history, the Lagrangian rate). checkce()
then decides, per SPH particle and per step, by a Monte Carlo draw whether it is emitted now: the share of the free
particles that escape between the previous level and this one is dP/(1 - P_previous) (the manual's factor
1/(1 - pp): only particles still in the fluid can be selected), with P_previous = 0 before the particle's first
draw: the first draw is at the second level (ds/dtau needs two), recorded there, with the probability P itself.
An emitted particle becomes a surface element at the present level (kind 2, ``ppfz`` = P) with normal_ce(): the
normal of the isentropic surface, n_mu ~ -d_mu s (``normal.py`` with s for T), and dSigma = (nu/s) n/(n.u).
Particles in the QGP phase are not emitted (the manual: "in QGP phase the SPH particles do not suffer freeze-out in
the continuous emission scenario"). Those still in the fluid when they reach tempfzout
freeze out there as in the sharp scenario, so kappa -> infinity (P -> 0) gives back the sharp Cooper-Frye surface.

``idecomode`` (01 isotropic, 02 anisotropic momentum dependent) is how the hadron emission block distributes the
hadrons of an emitted element (evgen(), ``emission/evgen.py``: in 02 their momenta are weighted by the momentum-
dependent escape probability P0^(1/rho) built from this P0): the freeze-out records P and the element for both alike.

The draws come from the event's generator, one uniform number per candidate particle per step in increasing label
order, so an event's surface is reproducible.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..eos.base import QGP
from ..state import FreezeoutSurface, Particles, SPHState
from . import normal


@dataclass
class Emission:
    """checkce() of one event: kappa [fm^2], the SPH geometry, the event's generator; ``p_last`` the escape
    probability of each label at its previous draw (indexed by label, 0 before the first draw; it grows with the
    labels that splitting makes)."""

    kappa: float
    hxy: float
    het: float
    dim: int
    rng: np.random.Generator
    tempfzout: float = 0.0
    p_last: np.ndarray = field(default_factory=lambda: np.zeros(1024))
    emitted: int = 0

    @classmethod
    def from_config(cls, config: object, state: SPHState, rng: np.random.Generator, tf: float) -> Emission:
        return cls(float(config.freezeout.kappa), state.hxy, state.het, state.dim, rng, tf)  # type: ignore

    def probability(self, s: np.ndarray, dsdtau: np.ndarray) -> np.ndarray:
        """probce(): P = exp(-kappa s^2/|ds/dtau|) (0 where s does not fall)."""
        with np.errstate(divide="ignore", over="ignore"):
            x = np.where(dsdtau < 0.0, self.kappa * s * s / np.abs(np.where(dsdtau < 0.0, dsdtau, -1.0)), np.inf)
        return np.exp(-x)

    def step(self, levels: Sequence[Particles], free: np.ndarray) -> FreezeoutSurface | None:
        """checkce() at the present level: the particles emitted now, as surface elements."""
        if len(levels) < 2:
            return None
        from .lssf import CONTINUOUS, _align, _level_fields, stresses

        prev, now = levels[-2], levels[-1]
        ip = _align(prev.ident, now.ident)
        cand = np.nonzero(free & now.active & (ip >= 0) & (now.phase != QGP))[0]
        if cand.size == 0:
            return None
        cand = cand[np.argsort(now.ident[cand], kind="stable")]
        dt = now.tau - prev.tau
        dsdtau = (now.s[cand] - prev.s[ip[cand]]) / dt
        p = self.probability(now.s[cand], dsdtau)
        labels = now.ident[cand]
        if labels.max() >= self.p_last.size:
            grown = np.zeros(max(int(labels.max()) + 1, 2 * self.p_last.size))
            grown[: self.p_last.size] = self.p_last
            self.p_last = grown
        before = self.p_last[labels]
        share = np.clip((p - before) / np.maximum(1.0 - before, 1e-300), 0.0, 1.0)
        hit = self.rng.random(cand.size) < share
        self.p_last[labels] = p
        idx = cand[hit]
        if idx.size == 0:
            return None
        self.emitted += int(idx.size)
        q = _level_fields(now, idx)
        grad = normal.level_gradient(now, idx, now.s, self.hxy, self.het, self.dim)
        u = now.u[idx]
        tau = np.full(idx.size, now.tau)
        n, _ = normal.covariant_normal(dsdtau[hit], grad, u, tau, self.dim)
        dsig = normal.element(now.nu[idx], q["s"], n, u, tau)
        return FreezeoutSurface.of(
            self.dim, self.tempfzout, xfrs=np.column_stack([tau, q["x"], q["y"], q["eta"]]), ufrs=u, snfz=now.nu[idx],
            bnfz=now.nb[idx], ssfz=q["s"], bbfz=q["s"] * now.nb[idx] / now.nu[idx], edfz=q["e"], prfz=q["P"],
            tempfz=q["T"], mfrs=q["mu_B"], msfrs=q["mu_S"], nrfz=n, sfrs=dsig, ppfz=p[hit],
            kind=np.full(idx.size, CONTINUOUS, dtype=np.int8), ident=now.ident[idx], **stresses(q))

    def finish(self, surface: FreezeoutSurface, levels: Sequence[Particles]) -> FreezeoutSurface:
        return surface
