"""checkxn(), recordxn(): chemical freeze-out (``switch quimfz on``, ``set iquimmode``, ``set tempqmout``).

Beside the thermal surface, each SPH particle gets a second point, where it freezes out chemically: recordxn() copies
its state there into the surface's ``xn`` arrays (``xfrsxn ufrsxn tempfrsxn mfrsxn msfrsxn nrfzxn sfrsxn``, and
``hasxn``). The manual's scenarios (``XN_SCENARIOS``) say where that point is and which hadrons it is for:

| iquimmode | chemical freeze-out point | for | the xn point is their |
|---|---|---|---|
| 01 | the hadron phase boundary (leaving the mixed phase) | hyperons | chemical and thermal freeze-out |
| 02 | the QGP phase boundary (leaving the QGP) | hyperons | chemical and thermal freeze-out |
| 03 | T = tempqmout | hyperons | chemical and thermal freeze-out |
| 04 | T = tempqmout | hyperons | chemical freeze-out (thermal at tempfzout) |
| 05 | T = tempqmout | the Omega | chemical freeze-out (thermal at tempfzout) |
| 06 | T = tempqmout | all hadrons | chemical freeze-out (thermal at tempfzout) |

The hadron emission block reads the role (``emission/chemistry.py``): "surface" (those hadrons are emitted from the
xn elements by Cooper-Frye) or "chemistry" (the xn state fixes their abundances, partial chemical equilibrium,
PHYSICS.md 2.4, and they are emitted from the thermal surface).

Interpolation, as the manual's recordxn(): at a fixed temperature the three-point flintp() of the thermal freeze-out
(the particle below tempqmout at two successive levels; normal of the isotherm, normal()); on a phase boundary two
points: the crossing lies on the straight line between the particle's (s, n_B) at the last two levels, where the
EOS's phase label changes, found by bisection (40 halvings), position and flow linear in between, the thermodynamics
(T = T_c, mu_B, mu_S, e, P) from the EOS at the interpolated (s, n_B), and the normal of the isentropic surface
(normal_ce()): in the mixed phase T is the same on both sides and gives no direction. A particle already beyond the
point at tau0 records its initial state, with n = (1, 0, 0, 0) (with the pion gas, which has no phase transition,
every particle is hadronic at tau0: all record tau0 in modes 01/02). A particle that never reaches its point has
``hasxn`` False, and its thermal point stands for it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..eos.base import HADRONIC, MIXED, QGP, Kernel
from ..eos.lookup import fill
from ..state import XN_SCENARIOS, FreezeoutSurface, Particles, SPHState
from . import normal


@dataclass
class Chemical:
    """checkxn()/recordxn() of one event (module docstring): the scenario, tempqmout [GeV], the SPH geometry, the
    EOS kernel (for the phase boundaries); ``records`` label -> the xn state."""

    mode: int
    tch: float
    hxy: float
    het: float
    dim: int
    kernel: Kernel | None = None
    records: list[dict[str, np.ndarray]] = field(default_factory=list)  # per call of _record: ident and xn arrays
    seen: np.ndarray = field(default_factory=lambda: np.zeros(1024, dtype=bool))  # recorded, by label
    calls: int = 0

    @classmethod
    def from_config(cls, config: object, state: SPHState, tch: float, kernel: Kernel | None = None) -> Chemical:
        return cls(int(config.freezeout.iquimmode), float(tch), state.hxy, state.het, state.dim,  # type: ignore
                   kernel)

    @property
    def where(self) -> str:
        return XN_SCENARIOS[self.mode][0]

    def step(self, levels: Sequence[Particles], free: np.ndarray) -> None:
        """checkxn(): record the particles that reached their chemical freeze-out point; never removes any."""
        self.calls += 1
        now = levels[-1]
        if self.calls == 1:
            self._initial(levels[0])
        top = int(now.ident.max()) + 1 if now.ident.size else 0
        if top > self.seen.size:
            self.seen = np.concatenate([self.seen, np.zeros(max(top - self.seen.size, self.seen.size), dtype=bool)])
        todo = ~self.seen[now.ident]
        if self.where == "tempqmout":
            if len(levels) >= 3:
                self._isotherm(levels, todo)
        elif len(levels) >= 2 and self.kernel is not None:
            self._boundary(levels, todo)
        return None

    def _initial(self, first: Particles) -> None:
        if self.where == "tempqmout":
            idx = np.nonzero(first.T < self.tch)[0]
        elif self.where == "hadron boundary":
            idx = np.nonzero(first.phase == HADRONIC)[0]
        else:
            idx = np.nonzero((first.phase == HADRONIC) | (first.phase == MIXED))[0]
        if idx.size:
            from .lssf import _level_fields

            q = _level_fields(first, idx)
            n = np.zeros((idx.size, 4))
            n[:, 0] = 1.0
            self._record(first.tau, q, first.nu[idx], first.ident[idx], n)

    def _record(self, tau: float | np.ndarray, q: dict[str, np.ndarray], nu: np.ndarray, ident: np.ndarray,
                n: np.ndarray) -> None:
        k = ident.size
        taus = np.broadcast_to(np.asarray(tau, dtype=np.float64), (k,)).copy()
        u = np.column_stack([q["ux"], q["uy"], q["ueta"]])
        self.records.append({"ident": np.asarray(ident, dtype=np.int64).copy(),
                             "xfrsxn": np.column_stack([taus, q["x"], q["y"], q["eta"]]), "ufrsxn": u,
                             "tempfrsxn": q["T"], "mfrsxn": q["mu_B"], "msfrsxn": q["mu_S"], "nrfzxn": n,
                             "sfrsxn": normal.element(nu, q["s"], n, u, taus)})
        top = int(ident.max()) + 1 if ident.size else 0
        if top > self.seen.size:
            self.seen = np.concatenate([self.seen, np.zeros(top, dtype=bool)])
        self.seen[ident] = True

    def _isotherm(self, levels: Sequence[Particles], todo: np.ndarray) -> None:
        from .lssf import FIELDS, _align, _level_fields, flintp, lagrange

        a, b, c = levels[-3], levels[-2], levels[-1]
        ia, ib = _align(a.ident, c.ident), _align(b.ident, c.ident)
        cand = todo & (ia >= 0) & (ib >= 0)
        cand[cand] &= (b.T[ib[cand]] < self.tch) & (c.T[cand] < self.tch)
        idx = np.nonzero(cand)[0]
        if idx.size == 0:
            return
        fa, fb, fc = _level_fields(a, ia[idx]), _level_fields(b, ib[idx]), _level_fields(c, idx)
        taus = (a.tau, b.tau, c.tau)
        above = fa["T"] >= self.tch
        tau_x, _ = flintp(taus, (fa["T"], fb["T"], fc["T"]), self.tch)
        tau_x = np.where(above, tau_x, a.tau)
        w0, w1, w2, d0, d1, d2 = lagrange(tau_x, *(np.full(idx.size, t) for t in taus))
        q = {key: w0 * fa[key] + w1 * fb[key] + w2 * fc[key] for key in FIELDS}
        q["T"] = np.where(above, self.tch, fa["T"])
        wb = (tau_x - a.tau) / (b.tau - a.tau)  # the gradient linear between the levels around the crossing
        grad = (1.0 - wb)[:, None] * _grad_T(a, ia[idx], self) + wb[:, None] * _grad_T(b, ib[idx], self)
        u = np.column_stack([q["ux"], q["uy"], q["ueta"]])
        n, _ = normal.covariant_normal(d0 * fa["T"] + d1 * fb["T"] + d2 * fc["T"], grad, u, tau_x, self.dim)
        self._record(tau_x, q, c.nu[idx], c.ident[idx], n)

    def _boundary(self, levels: Sequence[Particles], todo: np.ndarray) -> None:
        from .lssf import FIELDS, _align, _level_fields

        kernel = self.kernel
        assert kernel is not None  # step() comes here only with the EOS kernel
        b, c = levels[-2], levels[-1]
        ib = _align(b.ident, c.ident)
        if self.where == "hadron boundary":  # leaving the mixed phase (or the QGP) into the hadron gas
            crossed = (c.phase == HADRONIC)
            before = lambda ph: ph != HADRONIC  # noqa: E731
        else:  # leaving the QGP
            crossed = (c.phase != QGP)
            before = lambda ph: ph == QGP  # noqa: E731
        cand = todo & (ib >= 0) & crossed
        cand[cand] &= before(b.phase[ib[cand]])
        idx = np.nonzero(cand)[0]
        if idx.size == 0:
            return
        fb, fc = _level_fields(b, ib[idx]), _level_fields(c, idx)
        nbr = c.nb[idx] / c.nu[idx]
        lo, hi = np.zeros(idx.size), np.ones(idx.size)  # weight of the present level: 0 (before), 1 (crossed)
        out, phase = np.empty((idx.size, 6)), np.empty(idx.size, dtype=np.int8)
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            s = (1.0 - mid) * fb["s"] + mid * fc["s"]
            fill(kernel, np.ascontiguousarray(s), np.ascontiguousarray(s * nbr), True, out, phase)
            past = ~before(phase)
            hi = np.where(past, mid, hi)
            lo = np.where(past, lo, mid)
        w = 0.5 * (lo + hi)
        q = {key: (1.0 - w) * fb[key] + w * fc[key] for key in FIELDS}
        # the thermodynamics on the boundary from the EOS at the interpolated (s, n_B) (T = T_c there), not linear
        fill(kernel, np.ascontiguousarray(q["s"]), np.ascontiguousarray(q["s"] * nbr), True, out, phase)
        q["e"], q["P"], q["T"], q["mu_B"], q["mu_S"] = (out[:, j].copy() for j in range(5))
        tau = (1.0 - w) * b.tau + w * c.tau
        grad = (1.0 - w)[:, None] * _grad_s(b, ib[idx], self) + w[:, None] * _grad_s(c, idx, self)
        u = np.column_stack([q["ux"], q["uy"], q["ueta"]])
        n, _ = normal.covariant_normal((fc["s"] - fb["s"]) / (c.tau - b.tau), grad, u, tau, self.dim)
        self._record(tau, q, c.nu[idx], c.ident[idx], n)

    def finish(self, surface: FreezeoutSurface, levels: Sequence[Particles]) -> FreezeoutSurface:
        """recordxn(): the xn arrays of the surface from the records (hasxn where there is one)."""
        arrays = surface.arrays()
        if not self.records:
            return surface
        rec = {key: np.concatenate([r[key] for r in self.records]) for key in self.records[0]}
        order = np.argsort(rec["ident"], kind="stable")
        at = np.searchsorted(rec["ident"][order], surface.ident)
        at = np.minimum(at, order.size - 1)
        has = rec["ident"][order][at] == surface.ident
        src = order[at[has]]
        arrays["hasxn"] = has
        for key in ("xfrsxn", "ufrsxn", "tempfrsxn", "mfrsxn", "msfrsxn", "nrfzxn", "sfrsxn"):
            arrays[key] = arrays[key].copy()
            arrays[key][has] = rec[key][src]
        return FreezeoutSurface(surface.dim, surface.tempfzout, **arrays)


def _grad(level: Particles, idx: np.ndarray, geo: Chemical, phi: np.ndarray) -> np.ndarray:
    return normal.level_gradient(level, idx, phi, geo.hxy, geo.het, geo.dim)


def _grad_T(level: Particles, idx: np.ndarray, geo: Chemical) -> np.ndarray:
    return _grad(level, idx, geo, level.T)


def _grad_s(level: Particles, idx: np.ndarray, geo: Chemical) -> np.ndarray:
    return _grad(level, idx, geo, level.s)
