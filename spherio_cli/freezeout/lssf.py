"""lssf(), flintp(): thermal (Cooper-Frye) freeze-out hand in hand with the hydro (manual, section IV "Freeze-out";
PHYSICS.md 1.9).

:class:`Lssf` is the freeze-out hook of ``solvediff()``: after every step it sees the last three time levels
(``state.Particles``: every particle's position, flow and thermodynamics, labelled by ``ident``) and

1. freezes out the particles that have stayed below ``tempfzout`` for two successive levels (the manual's criterion):
   their crossing T = T_f lies between the two levels before the present one, and flintp() finds it by three-point
   interpolation: the quadratic in tau through the particle's T at the three levels, solved for T = T_f in that
   interval (linear interpolation where the quadratic has no root there), then every quantity interpolated to that
   instant with the same Lagrange weights (position, flow, s, e, P, mu_B, mu_S, n_B; T is then T_f by construction);
2. gives each element its covariant normal from the SPH gradient of T (at the two levels around the crossing, linear
   in between) and its time derivative (the quadratic's; normal(), ``normal.py``) and its surface element
   dSigma_mu = (nu/s) n_mu/(n.u);
3. records the particles already below T_f at tau0 (the first level) on the initial surface: n = (1, 0, 0, 0);
4. with ``ihydromode 01`` returns the particles it froze, which leave the EOM (they keep their velocity); with
   ``00`` they stay in the fluid until tempfinal;
5. continuous emission (``switch emcontinua on``) and chemical freeze-out (``switch quimfz on``) are the
   :class:`~spherio_cli.freezeout.continuous.Emission` and :class:`~spherio_cli.freezeout.chemical.Chemical`
   parts it calls (checkce(), checkxn()).

A particle that leaves the fluid above T_f (solvediff takes out particles that have no SPH neighbour left) is
recorded where it left, with the time-like normal (kind 4).

Each element's particle brings the longitudinal work it did until it froze (``Particles.work`` at the crossing, with the
same interpolation; ``work``, the sum): the energy balance of the surface, :func:`..freezeout.stage.energy_balance`.

``finish(levels)`` records the particles that never froze (the evolution ended at taumax with them still above
T_f) at their last level with the time-like normal (kind 3), and returns the :class:`FreezeoutSurface` of the event,
elements in the order they froze. A particle is frozen once: the labels of the frozen are kept (``is_frozen``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..state import FreezeoutSurface, Particles
from . import normal

THERMAL, INITIAL, CONTINUOUS, END, ISOLATED = 0, 1, 2, 3, 4


def lagrange(t: np.ndarray, t0: np.ndarray, t1: np.ndarray, t2: np.ndarray) -> tuple[np.ndarray, ...]:
    """The quadratic Lagrange weights (w0, w1, w2) at t of the nodes t0, t1, t2, and their t-derivatives."""
    w0 = (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2))
    w1 = (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2))
    w2 = (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1))
    d0 = ((t - t1) + (t - t2)) / ((t0 - t1) * (t0 - t2))
    d1 = ((t - t0) + (t - t2)) / ((t1 - t0) * (t1 - t2))
    d2 = ((t - t0) + (t - t1)) / ((t2 - t0) * (t2 - t1))
    return w0, w1, w2, d0, d1, d2


def flintp(taus: tuple[float, float, float], values: tuple[np.ndarray, np.ndarray, np.ndarray],
           target: float) -> tuple[np.ndarray, np.ndarray]:
    """flintp(): the instants tau in [taus[0], taus[1]] where the quadratic through (taus[k], values[k]) equals
    ``target`` (values (K,) per particle, values[0] >= target > values[1]); the root of the quadratic in that interval,
    or of the straight line between the first two where it has none. Returns (tau_f (K,), the linear-fallback flag)."""
    t0, t1, t2 = taus
    y0, y1, y2 = (np.asarray(v, dtype=np.float64) - target for v in values)
    # y(t) = a (t - t0)^2 + b (t - t0) + y0 through the three points
    h1, h2 = t1 - t0, t2 - t0
    s1, s2 = (y1 - y0) / h1, (y2 - y0) / h2
    a = (s2 - s1) / (h2 - h1)
    b = s1 - a * h1
    with np.errstate(invalid="ignore", divide="ignore"):
        disc = b * b - 4.0 * a * y0
        sq = np.sqrt(np.maximum(disc, 0.0))
        # the root nearer t0 (the quadratic falls through target first there), in the stable form
        q = -0.5 * (b + np.copysign(sq, b))
        r1 = np.where(q != 0.0, y0 / q, np.inf)
        r2 = np.where(a != 0.0, q / a, np.inf)
    cand = np.where((r1 >= 0.0) & (r1 <= h1), r1, np.where((r2 >= 0.0) & (r2 <= h1), r2, np.nan))
    cand = np.where((np.abs(a) < 1e-300) & (b != 0.0), -y0 / np.where(b != 0.0, b, 1.0), cand)
    fallback = ~((cand >= 0.0) & (cand <= h1)) | (disc < 0.0)
    lin = np.where(y0 != y1, y0 / np.where(y0 != y1, y0 - y1, 1.0), 0.0) * h1
    dt = np.where(fallback, np.clip(lin, 0.0, h1), cand)
    return t0 + dt, fallback


FIELDS = ("x", "y", "eta", "ux", "uy", "ueta", "s", "e", "P", "T", "mu_B", "mu_S", "sigma", "work", "bulk", "pi0",
          "pi1", "pi2", "pi3", "pi4")
"""What the freeze-out interpolates onto an element (pi0 .. pi4: the shear stress's five columns)."""


def _level_fields(level: Particles, idx: np.ndarray) -> dict[str, np.ndarray]:
    lv = level
    return {"x": lv.pos[idx, 0], "y": lv.pos[idx, 1], "eta": lv.pos[idx, 2], "ux": lv.u[idx, 0],
            "uy": lv.u[idx, 1], "ueta": lv.u[idx, 2], "s": lv.s[idx], "e": lv.e[idx], "P": lv.P[idx],
            "T": lv.T[idx], "mu_B": lv.mu_B[idx], "mu_S": lv.mu_S[idx], "sigma": lv.sigma[idx],
            "work": lv.work[idx], "bulk": lv.bulk[idx], **{f"pi{k}": lv.shear[idx, k] for k in range(5)}}


def stresses(q: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The viscous stresses of the elements from their interpolated fields: ``bulkfz``, ``pifz`` (K, 5)."""
    return {"bulkfz": q["bulk"], "pifz": np.column_stack([q[f"pi{k}"] for k in range(5)])}


@dataclass
class Lssf:
    """The freeze-out hook of one event (module docstring). ``tempfzout`` [GeV]; ``leave``: ihydromode 01;
    hxy [fm], het, dim: the SPH geometry; ``extra``: the continuous-emission and chemical parts (objects with
    ``step(levels, frozen) -> (FreezeoutSurface | None, idents to leave)`` and ``finish(...)``)."""

    tempfzout: float
    hxy: float
    het: float
    dim: int
    leave: bool = False
    extra: list = field(default_factory=list)
    parts: list[FreezeoutSurface] = field(default_factory=list)
    _mask: np.ndarray = field(default_factory=lambda: np.zeros(1024, dtype=bool))  # frozen, by label
    fallbacks: int = 0
    spacelike: int = 0
    calls: int = 0
    work: float = 0.0  # sum over the elements of their particle's longitudinal work until it froze [GeV]

    def is_frozen(self, ident: np.ndarray) -> np.ndarray:
        """Which of the labels ``ident`` have frozen out."""
        mask = self._mask
        inside = ident < mask.size
        out = np.zeros(ident.shape, dtype=bool)
        out[inside] = mask[ident[inside]]
        return out

    def __call__(self, levels: Sequence[Particles]) -> np.ndarray | None:
        self.calls += 1
        now = levels[-1]
        if self.calls == 1:
            self._initial(levels[0])
        sent = np.zeros(len(now.T), dtype=bool)
        free = ~self.is_frozen(now.ident)
        for part in self.extra:  # continuous emission (removes from the candidates) and chemical freeze-out
            got = part.step(levels, free)
            if got is not None:
                self._add(got, now.ident)
                hit = np.isin(now.ident, got.ident)
                self.work += float(now.work[hit].sum())  # emitted at the present level
                free &= ~hit
                sent |= hit & bool(self.leave)
        if len(levels) >= 3:
            sent |= self._thermal(levels, free)
        # out of the fluid above T_f (no neighbour left): frozen where it left, with the time-like normal
        lone = np.nonzero(~now.active & ~self.is_frozen(now.ident) & (now.T >= self.tempfzout))[0]
        if lone.size:
            self._add(self._surface(now.tau, _level_fields(now, lone), now.nu[lone], now.nb[lone],
                                    now.ident[lone], None, ISOLATED), now.ident)
        return sent if (self.leave and sent.any()) else None

    def _add(self, part: FreezeoutSurface, ident: np.ndarray) -> None:
        if len(part):
            self.parts.append(part)
            top = int(part.ident.max()) + 1
            if top > self._mask.size:
                self._mask = np.concatenate([self._mask, np.zeros(max(top - self._mask.size, self._mask.size),
                                                                  dtype=bool)])
            self._mask[part.ident] = True

    def _initial(self, first: Particles) -> None:
        """Particles below T_f at tau0: the initial surface, n = (1, 0, 0, 0)."""
        idx = np.nonzero(first.T < self.tempfzout)[0]
        if idx.size:
            self._add(self._surface(first.tau, _level_fields(first, idx), first.nu[idx], first.nb[idx],
                                    first.ident[idx], None, INITIAL), first.ident)

    def _thermal(self, levels: Sequence[Particles], free: np.ndarray) -> np.ndarray:
        a, b, c = levels[-3], levels[-2], levels[-1]
        # the same particles at the three levels: labels of the present level, found in the older ones
        ia, ib = _align(a.ident, c.ident), _align(b.ident, c.ident)
        cand = free & (ib >= 0) & (ia >= 0)
        cand[cand] &= (b.T[ib[cand]] < self.tempfzout) & (c.T[cand] < self.tempfzout)
        idx = np.nonzero(cand)[0]
        if idx.size == 0:
            return np.zeros(len(c.T), dtype=bool)
        fa, fb, fc = _level_fields(a, ia[idx]), _level_fields(b, ib[idx]), _level_fields(c, idx)
        above = fa["T"] >= self.tempfzout
        taus = (a.tau, b.tau, c.tau)
        tau_f, fallback = flintp(taus, (fa["T"], fb["T"], fc["T"]), self.tempfzout)
        # a particle below T_f at all three levels (it reached tau0's second level below it after reheating, or
        # a split son): frozen at the oldest level
        tau_f = np.where(above, tau_f, a.tau)
        self.fallbacks += int(np.sum(fallback & above))
        w0, w1, w2, d0, d1, d2 = lagrange(tau_f, *(np.full(idx.size, t) for t in taus))
        q = {k: w0 * fa[k] + w1 * fb[k] + w2 * fc[k] for k in FIELDS}
        q["T"] = np.where(above, self.tempfzout, fa["T"])
        dT_path = d0 * fa["T"] + d1 * fb["T"] + d2 * fc["T"]
        # the spatial gradient linear between the two levels around the crossing (second order, as the steps)
        wb = (tau_f - a.tau) / (b.tau - a.tau)
        grad = (1.0 - wb)[:, None] * self._grad(a, ia[idx]) + wb[:, None] * self._grad(b, ib[idx])
        self._add(self._surface(tau_f, q, c.nu[idx], c.nb[idx], c.ident[idx], (dT_path, grad), THERMAL), c.ident)
        out = np.zeros(len(c.T), dtype=bool)
        out[idx] = True
        return out

    def _grad(self, level: Particles, idx: np.ndarray) -> np.ndarray:
        """grad T at the particles idx of a level, over the particles in the fluid there."""
        return normal.level_gradient(level, idx, level.T, self.hxy, self.het, self.dim)

    def _surface(self, tau: float | np.ndarray, q: dict[str, np.ndarray], nu: np.ndarray, nb: np.ndarray,
                 ident: np.ndarray, gradient: tuple[np.ndarray, np.ndarray] | None, kind: int) -> FreezeoutSurface:
        k = nu.shape[0]
        taus = np.broadcast_to(np.asarray(tau, dtype=np.float64), (k,)).copy()
        u = np.column_stack([q["ux"], q["uy"], q["ueta"]])
        if gradient is None:
            n = np.zeros((k, 4))
            n[:, 0] = 1.0
        else:
            n, timelike = normal.covariant_normal(gradient[0], gradient[1], u, taus, self.dim)
            self.spacelike += int(np.sum(~timelike))
        dsig = normal.element(nu, q["s"], n, u, taus)
        self.work += float(np.sum(q["work"]))
        return FreezeoutSurface.of(
            self.dim, self.tempfzout, xfrs=np.column_stack([taus, q["x"], q["y"], q["eta"]]), ufrs=u, snfz=nu,
            bnfz=nb, ssfz=q["s"], bbfz=q["s"] * nb / nu, edfz=q["e"], prfz=q["P"], tempfz=q["T"], mfrs=q["mu_B"],
            msfrs=q["mu_S"], nrfz=n, sfrs=dsig, kind=np.full(k, kind, dtype=np.int8), ident=ident, **stresses(q))

    def finish(self, levels: Sequence[Particles]) -> FreezeoutSurface:
        """The event's surface: the elements frozen so far, then the particles that never froze at their last
        level (kind 3, time-like normal)."""
        last = levels[-1]
        idx = np.nonzero(~self.is_frozen(last.ident))[0]
        if idx.size:
            self._add(self._surface(last.tau, _level_fields(last, idx), last.nu[idx], last.nb[idx],
                                    last.ident[idx], None, END), last.ident)
        if not self.parts:
            return FreezeoutSurface.empty(self.dim, self.tempfzout)
        surface = FreezeoutSurface.concatenate(self.parts)
        for part in self.extra:
            surface = part.finish(surface, levels)
        return surface


def _align(older: np.ndarray, now: np.ndarray) -> np.ndarray:
    """For each label of ``now``, its index in ``older`` (-1 where absent: a son born since)."""
    if older.shape == now.shape and np.array_equal(older, now):  # no split since: the same order
        return np.arange(now.shape[0])
    order = np.argsort(older, kind="stable")
    pos = np.searchsorted(older[order], now)
    pos = np.minimum(pos, max(len(older) - 1, 0))
    found = (len(older) > 0) & (older[order][pos] == now) if len(older) else np.zeros(len(now), dtype=bool)
    return np.where(found, order[pos], -1)
