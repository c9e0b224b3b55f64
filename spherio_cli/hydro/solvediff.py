"""solvediff(), firststep(), rung(): the time loop of the hydrodynamic evolution and its bookkeeping (manual,
section IV "Hydrodynamic evolution"; PHYSICS.md 1.7, 1.8).

``solvediff(state, kernel, settings, hook=None, observer=None)`` integrates an EOM (``eom.Ideal``) from
``state.tau`` with steps ``dtau`` and does what the manual's solvediff() does around it:

- **steppers** (``METHODS``): ``"rung"``, the manual's second-order Adams-Moulton predictor-corrector (trapezoidal
  corrector on an Euler predictor: y* = y0 + dt f(y0), y1 = y0 + dt/2 (f(y0) + f(y*)); rung() evaluates the right-hand
  side at tau and at tau + dtau, oflg 1 and 2), ``"rk2"``, the midpoint method of v-USPhydro and CCAKE, and
  ``"rk4"``, classical fourth order. The steppers see the variables as a tuple of arrays and only add and scale
  them, so an EOM with more variables (viscosity) uses them unchanged.
- **the particles in the EOM**: particles colder than ``tempfinal`` leave the EOM (the manual: "low temperature
  (T < T fin) SPH particles are cut away from the EOM"; also at tau0), and so do those the freeze-out hook sends
  away (``ihydromode 01``), and those left with no SPH neighbour within the kernel's reach (sigma* is their own
  term: they no longer interact, and such a lone particle would only cool by its longitudinal expansion, T ~
  tau^(-1/3), for hundreds of fm; CCAKE freezes such particles too, PHYSICS.md 1.9). A particle out of the EOM
  keeps its flow and moves with it (x += u^x/gamma dtau, eta += u^eta/gamma dtau, the velocity frozen at the
  instant it left). The temperature order of the manual (indexx(), decreasing T) is kept as an index on each time
  level (``Particles.by_temperature``), not as a permutation of the arrays: the SPH sums already sort the particles
  by cell for memory locality, and a permutation would only shuffle the labels the freeze-out needs.
- **splitting** (``switch sphsplit on``, dectrl()/decay() in ``split.py``), before each step, of the particles in
  the EOM that too few neighbours surround; the father-son links are kept in the result.
- **time levels**: the last three (``state.Particles``: tau, positions, flow and thermodynamics of every particle, in
  or out of the EOM), kept for the three-point freeze-out interpolation (the manual's oflg -2, -1 and the present).
  A step makes the next level from new arrays and never writes an old one (``_step``, ``_absorb``), so a level is
  kept by reference, not copied; the columns a step does not change (nu, charges, labels) are shared.
- **the loop** reads in one screen: firststep(), then split (optional), step, the hook and the removals
  (``_leaving``, ``_leave``), the log; ``InEom`` holds the EOM of the particles in it (its variables y, dy/dtau and
  the Fluid), rebuilt when the membership changes.
- **the freeze-out hook** (the coupling of solvediff() and lssf()): after every step ``hook(levels)`` sees the last
  three levels and returns a boolean mask over the current particles that must leave the EOM, or None.
- **end**: at ``taumax`` when it is set (an extension keyword), otherwise when no particle is left in the EOM;
  ``max_steps`` guards against an evolution that never cools (a NumericalError).
- **snapshot instants** (``itrobmode``): a step is shortened to land exactly on each instant; ``observer(tau, level)``
  is called there.
- **surveillance** (``StepLog``, into ztr.data by the caller): tau, particles in the EOM, total entropy, E and the
  longitudinal work (E + E_z, PHYSICS.md 1.8), max T, one entry at the start and after every step.

``evolve(state, kernel, dtau, tau_end, method)`` is the bare loop of the validation tests (no removal, ends at tau_end).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..eos.base import Kernel
from ..errors import NumericalError
from ..options.config import Config
from ..state import Particles, SPHState
from . import eom
from .transport import Transport
from .viscous import Viscous

Vars = tuple[np.ndarray, ...]
Rhs = Callable[[float, Vars], tuple[Vars, eom.Fluid]]


def _axpy(y: Vars, a: float, dy: Vars) -> Vars:
    return tuple(v + a * d for v, d in zip(y, dy, strict=True))


def rung(tau: float, dt: float, y: Vars, k1: Vars, f: Rhs) -> Vars:
    """rung(): the manual's 2nd-order Adams-Moulton predictor-corrector (Heun); k1 = f(tau, y)."""
    k2, _ = f(tau + dt, _axpy(y, dt, k1))
    return tuple(v + 0.5 * dt * (a + b) for v, a, b in zip(y, k1, k2, strict=True))


def midpoint(tau: float, dt: float, y: Vars, k1: Vars, f: Rhs) -> Vars:
    """RK2, the midpoint method (PHYSICS.md 1.7)."""
    k2, _ = f(tau + 0.5 * dt, _axpy(y, 0.5 * dt, k1))
    return _axpy(y, dt, k2)


def rk4(tau: float, dt: float, y: Vars, k1: Vars, f: Rhs) -> Vars:
    """Classical fourth-order Runge-Kutta."""
    k2, _ = f(tau + 0.5 * dt, _axpy(y, 0.5 * dt, k1))
    k3, _ = f(tau + 0.5 * dt, _axpy(y, 0.5 * dt, k2))
    k4, _ = f(tau + dt, _axpy(y, dt, k3))
    return tuple(v + dt / 6.0 * (a + 2.0 * b + 2.0 * c + d) for v, a, b, c, d in zip(y, k1, k2, k3, k4, strict=True))


Stepper = Callable[[float, float, Vars, Vars, Rhs], Vars]
METHODS: dict[str, Stepper] = {"rung": rung, "rk2": midpoint, "rk4": rk4}
"""Stepper name -> function (the ``istepmode`` codes 00, 01, 02)."""
STEPMODES = ("rung", "rk2", "rk4")


@dataclass(frozen=True)
class Settings:
    """What the loop needs from the configuration: dtau [fm/c], stepper, findbt algorithm (``iviscosity``),
    tempfinal [GeV] (0: nobody leaves for being cold), taumax [fm/c] (None: until no particle is left), the
    snapshot instants [fm/c], sphsplit, and the step limit."""

    dtau: float
    method: str = "rung"
    algorithm: int = 0
    tempfinal: float = 0.0
    taumax: float | None = None
    instants: tuple[float, ...] = ()
    sphsplit: bool = False
    max_steps: int = 100_000
    isolated: bool = True  # particles with no SPH neighbour leave the EOM (they no longer interact)
    s_cold: float = 0.0  # the bottom of the EOS's s range [fm^-3] (eom.Ideal.s_cold)
    viscous: Transport | None = None  # iviscosity 02, 03: the transport of the viscous EOM (None: ideal)
    viscbound: float = 1.0  # the regulation bound of the stresses (viscous.Viscous)
    visinit: int = 0  # the initial stresses: 0 zero, 1 Navier-Stokes

    @classmethod
    def from_config(cls, config: Config, instants: Sequence[float] = (), s_cold: float = 0.0) -> Settings:
        h = config.hydro
        taumax = float(h.taumax) if h.taumax > 0.0 else None
        code = int(h.iviscosity)
        viscous = Transport.from_config(config) if code in (2, 3) else None
        return cls(float(h.dtau), STEPMODES[int(h.istepmode)], eom.ALGORITHMS.get(code, eom.findbt.NEWTON),
                   float(h.tempfinal), taumax, tuple(instants), bool(h.sphsplit), s_cold=s_cold, viscous=viscous,
                   viscbound=float(h.viscbound), visinit=int(h.visinit))

    def model(self, state: SPHState, kernel: Kernel) -> eom.Ideal | Viscous:
        """The EOM of these settings for the particles of ``state``."""
        s_cold = self.s_cold if self.tempfinal > 0.0 else 0.0
        if self.viscous is not None:
            return Viscous(kernel, state.nu, state.nb, state.hxy, state.het, state.dim, self.viscous, self.viscbound,
                           state.ident, s_cold, start=self.visinit)
        return eom.Ideal(kernel, state.nu, state.nb, state.hxy, state.het, state.dim, self.algorithm, state.ident,
                         s_cold=s_cold)


@dataclass
class StepLog:
    """Per-step surveillance, one entry at the start and one after every step."""

    tau: list[float] = field(default_factory=list)
    n_eom: list[int] = field(default_factory=list)  # particles in the EOM
    entropy: list[float] = field(default_factory=list)  # sum nu of all particles (per unit eta in 2+1D)
    t_max: list[float] = field(default_factory=list)  # max T in the EOM [GeV]
    energy: list[float] = field(default_factory=list)  # E of the particles in the EOM [GeV]
    dez: list[float] = field(default_factory=list)  # dE_z/dtau [GeV/fm]
    ez: list[float] = field(default_factory=list)  # E_z: the trapezoidal integral of dE_z/dtau [GeV]
    e_out: list[float] = field(default_factory=list)  # energy the particles that left the EOM carried away [GeV]
    e_cut: list[float] = field(default_factory=list)  # energy the EOM lost to removals, beyond e_out [GeV]

    KEYS = ("tau", "n_eom", "entropy", "t_max", "energy", "dez", "ez", "e_out", "e_cut")

    extra: dict[str, list[float]] = field(default_factory=dict)  # what the EOM reports (viscous: regulated, ...)

    def record(self, tau: float, n_eom: int, entropy: float, t_max: float, energy: float, dez: float,
               e_out: float = 0.0, e_cut: float = 0.0, dez_arrival: float | None = None,
               extra: dict[str, float] | None = None) -> None:
        """One entry; ``dez_arrival``: dE_z/dtau at the end of the step before particles left (the trapezoid of
        the step uses it; ``dez``, of the particles still in the EOM, starts the next one); ``extra``: the EOM's
        own per-step numbers (the viscous EOM's regulated stresses and negative entropy production)."""
        end = dez if dez_arrival is None else dez_arrival
        ez = 0.0 if not self.tau else self.ez[-1] + 0.5 * (tau - self.tau[-1]) * (end + self.dez[-1])
        for k, v in zip(self.KEYS, (tau, n_eom, entropy, t_max, energy, dez, ez, e_out, e_cut), strict=True):
            getattr(self, k).append(v)
        for k, v in (extra or {}).items():
            self.extra.setdefault(k, [0.0] * (len(self.tau) - 1)).append(float(v))

    def arrays(self) -> dict[str, np.ndarray]:
        return {**{k: np.asarray(getattr(self, k)) for k in self.KEYS},
                **{k: np.asarray(v) for k, v in self.extra.items()}}

    def total(self, i: int = -1) -> float:
        """E + E_z + E_out + E_cut, constant in ideal hydro up to the time-step error. E_out is the energy the
        particles that left the EOM had then, E_cut what the others lost at that instant: a particle that leaves
        takes its share of their reference densities sigma* with it (the manual's "cut away"), a jump of their e
        and P that is not a flow of energy."""
        return self.energy[i] + self.ez[i] + self.e_out[i] + self.e_cut[i]

    def line(self, i: int = -1) -> str:
        """One line of ztr.data. S = sum nu is constant by construction in ideal SPH (an identity, logged as the
        manual's solvediff() does); E + E_z + E_out + E_cut checks the time stepping (E_cut is the bookkeeping of the
        removals' jumps, so it cannot see them); the checks that can fail are in the freeze-out's lines
        (``freezeout.stage.energy_balance``) and the EOS check at tau0 (``observe.eos_consistency``)."""
        extra = "".join(f"  {k} {v[i]:g}" for k, v in self.extra.items())
        return (f"tau {self.tau[i]:9.4f} fm  N_eom {self.n_eom[i]:7d}  S=sum(nu) {self.entropy[i]:.10e}  "
                f"E+Ez+Eout+Ecut {self.total(i):.8e} GeV  T_max {self.t_max[i]:.5f} GeV{extra}")


@dataclass
class HydroResult:
    """What solvediff() hands on: the final state of every particle, the last three levels, the log, the instant
    each particle left the EOM (NaN: never), the father-son links of splits (K, 2), and why the loop ended."""

    state: SPHState
    levels: list[Particles]
    log: StepLog
    left_at: np.ndarray
    links: np.ndarray
    reason: str
    warnings: list[str] = field(default_factory=list)


Hook = Callable[[Sequence[Particles]], "np.ndarray | None"]
Observer = Callable[[float, Particles], None]


@dataclass
class InEom:
    """The particles in the EOM at one instant: their equations (``eom.Ideal`` of that subset), the evolved
    variables y, dy/dtau and the Fluid there (None: no particle is left in the EOM)."""

    model: eom.Ideal | Viscous
    y: Vars
    k: Vars
    fluid: eom.Fluid | None
    regulated: int = 0  # particles whose stresses the last step scaled down (viscous)


def _in_eom(model: eom.Ideal | Viscous, p: Particles) -> InEom:
    """The EOM of the particles of ``p`` that are in it, and its right-hand side at p.tau."""
    a = p.active
    m = model.particles(p.mass[a], p.nb[a], p.ident[a])
    if not a.any():
        return InEom(m, (), (), None)
    y = tuple(getattr(p, name)[a] for name in m.names)  # the columns the EOM evolves
    k, fl = m.rhs(p.tau, y)
    return InEom(m, y, k, fl)


def _absorb(p: Particles, ev: InEom, pos: np.ndarray | None = None, **changes: Any) -> Particles:
    """The level ``p`` with its particles in the EOM at ``ev``'s variables (the columns ``ev.model.names``) and
    Fluid (new arrays: the level ``p`` is not written); ``pos``: the positions of the others, if they moved;
    ``changes``: other fields of the new level (tau)."""
    a, fl = p.active, ev.fluid
    assert fl is not None

    def col(old: np.ndarray, new: np.ndarray) -> np.ndarray:
        out = old.copy()
        out[a] = new
        return out

    base = {"pos": p.pos if pos is None else pos}
    evolved: dict[str, Any] = {name: col(base.get(name, getattr(p, name)), y)
                               for name, y in zip(ev.model.names, ev.y, strict=True)}
    eos = fl.eos
    return p.evolved(**evolved, **changes, u=col(p.u, fl.u), gamma=col(p.gamma, fl.gamma), sigma=col(p.sigma, fl.sigma),
                   s=col(p.s, fl.s), e=col(p.e, eos[:, 0]), P=col(p.P, eos[:, 1]), T=col(p.T, eos[:, 2]),
                   mu_B=col(p.mu_B, eos[:, 3]), mu_S=col(p.mu_S, eos[:, 4]), cs2=col(p.cs2, eos[:, 5]),
                   phase=col(p.phase, fl.phase))


def _leave(p: Particles, mask: np.ndarray, model: eom.Ideal | Viscous) -> tuple[Particles, InEom, float, float]:
    """The particles of ``mask`` leave the EOM at p.tau; the new set, the EOM of the rest, E_out (the energy they
    carried) and E_cut (what the rest lost beyond it: their sigma* lost the leavers' share)."""
    go = mask & p.active
    before, gone = model.energy(p, p.active), model.energy(p, go)
    p = p.evolved(active=p.active & ~go, left_at=np.where(go, p.tau, p.left_at))
    ev = _in_eom(model, p)
    if ev.fluid is None:
        return p.evolved(rate=model.work_rate(p)), ev, gone, before - gone
    p = _absorb(p, ev)
    p = p.evolved(rate=model.work_rate(p))  # the others' sigma* changed with the removal
    return p, ev, gone, before - gone - model.energy(p, p.active)


def firststep(state: SPHState, model: eom.Ideal | Viscous,
              tempfinal: float) -> tuple[Particles, InEom, float, float]:
    """firststep(): the flow and thermodynamics at tau0 (u from Pi through findbt, as at every step); particles
    already colder than ``tempfinal`` leave at once. Returns the first level, its EOM, E_out and E_cut."""
    stresses = {k: getattr(state, k).copy() for k in ("bulk", "shear") if isinstance(state, Particles)}
    p = Particles(state.tau, state.pos.copy(), state.u.copy(), state.nu.copy(), state.nb.copy(), state.ns.copy(),
                  state.nq.copy(), state.dim, state.hxy, state.het, state.ident.copy(), mass=state.nu.copy(),
                  **stresses)  # the stresses of a state that has them (the viscous EOM's start from the IC)
    m = model.particles(p.mass, p.nb, p.ident)
    y = m.initial(p)
    k, fl = m.rhs(p.tau, y)
    p = _absorb(p, InEom(m, y, k, fl))
    p = p.evolved(rate=model.work_rate(p))
    cold = p.T < tempfinal
    if cold.any():
        return _leave(p, cold, model)
    return p, InEom(m, y, k, fl), 0.0, 0.0


def _step(p: Particles, ev: InEom, dt: float, stepper: Stepper) -> tuple[Particles, InEom]:
    """One step of ``dt``: the particles in the EOM by the stepper, the others free streaming with the flow they
    left with (x += u^x/gamma dt, eta += u^eta/gamma dt); the new level and its EOM."""
    y = stepper(p.tau, dt, ev.y, ev.k, ev.model.rhs)
    out = ~p.active
    pos = p.pos.copy()
    if out.any():
        v = p.u[out] / p.gamma[out][:, None]
        if p.dim == 3:
            v[:, 2] /= p.tau + 0.5 * dt
        pos[out] += dt * v
    tau = p.tau + dt
    k, fl = ev.model.rhs(tau, y)
    y, regulated = ev.model.regulate(y, fl)
    if regulated:  # the stresses were scaled down: the derivatives at the regulated state
        k, fl = ev.model.rhs(tau, y)
    ev = InEom(ev.model, y, k, fl, regulated)
    new = _absorb(p, ev, pos, tau=tau)
    rate = ev.model.work_rate(new)
    # 0 for the particles out of the EOM (their rate is 0 at both ends)
    new = new.evolved(work=p.work + 0.5 * dt * (p.rate + rate), rate=rate)
    new.cache["active_cells"] = ev.model.last_cells[0] if ev.model.last_cells else None
    return new, ev


def _split(p: Particles, model: eom.Ideal | Viscous) -> tuple[Particles, InEom | None, np.ndarray]:
    """dectrl() and decay() on the particles in the EOM; the new set, its EOM (None: nothing split), the links."""
    from . import split

    want = np.zeros(len(p), dtype=bool)
    want[np.nonzero(p.active)[0][split.dectrl(p.pos[p.active], p.hxy, p.het, p.dim)]] = True
    if not want.any():
        return p, None, np.zeros((0, 2), dtype=np.int64)
    p, links = split.decay(p, want)
    return p, _in_eom(model, p), links


def solvediff(state: SPHState, kernel: Kernel, settings: Settings, hook: Hook | None = None,
              observer: Observer | None = None,
              on_step: Callable[[StepLog, Particles], None] | None = None) -> HydroResult:
    """Evolve ``state`` with the ideal EOM and the bookkeeping of the module docstring. ``on_step(log, level)`` is
    called at the start and after every step (surveillance)."""
    if settings.method not in METHODS:
        raise ValueError(f"solvediff: method {settings.method!r}; expected one of {tuple(METHODS)}")
    if not settings.dtau > 0.0:
        raise ValueError(f"solvediff: dtau = {settings.dtau}; expected > 0")
    from ..numerics.kernel import pair_w

    dim = state.dim
    lone = float(pair_w.py_func(0.0, 0.0, 0.0, state.hxy, state.het, dim))  # W(0): sigma* of a lone particle
    model = settings.model(state, kernel)
    log, links, end = StepLog(), np.zeros((0, 2), dtype=np.int64), settings.taumax
    instants = sorted(t for t in settings.instants if t >= state.tau - 1e-9)

    def record(p: Particles, ev: InEom, arrival: float | None = None) -> None:
        fl = ev.fluid
        e, dez = ev.model.energies(p.tau, ev.y, fl) if fl is not None else (0.0, 0.0)
        extra = ev.model.report(fl)
        if extra:
            extra["regulated"] = ev.regulated
        log.record(p.tau, int(p.active.sum()), float(np.sum(p.nu)), float(np.max(fl.T)) if fl is not None else 0.0,
                   e, dez, e_out, e_cut, arrival, extra)
        if on_step is not None:
            on_step(log, levels[-1])
        if observer is not None and instants and abs(instants[0] - p.tau) < 1e-9 * max(1.0, p.tau):
            observer(p.tau, levels[-1])
            instants.pop(0)

    p, ev, e_out, e_cut = firststep(state, model, settings.tempfinal)
    levels: deque[Particles] = deque([p], maxlen=3)
    record(p, ev)
    steps = 0
    while (reason := _finished(p, end, steps, settings, log)) is None:
        if settings.sphsplit:
            p, again, new_links = _split(p, model)
            ev, links = again or ev, np.concatenate([links, new_links])
        dt = min([settings.dtau, model.max_step(ev.fluid)]
                 + [t - p.tau for t in ([end] if end is not None else []) + instants[:1]])
        p, ev = _step(p, ev, dt, METHODS[settings.method])
        steps += 1
        levels.append(p)
        leaving = _leaving(p, settings, lone, hook, levels)
        arrival = None
        if leaving.any():  # the level keeps the state the step reached, with the new membership
            arrival = ev.model.energies(p.tau, ev.y, ev.fluid)[1] if ev.fluid is not None else None
            p, ev, gone, cut = _leave(p, leaving, model)
            e_out, e_cut = e_out + gone, e_cut + cut
            levels[-1] = levels[-1].evolved(active=p.active, left_at=p.left_at)
            levels[-1].cache["active_cells"] = ev.model.last_cells[0] if ev.model.last_cells else None
        record(p, ev, arrival)
    return HydroResult(p.state(), list(levels), log, p.left_at, links, reason)


def _finished(p: Particles, end: float | None, steps: int, settings: Settings, log: StepLog) -> str | None:
    """Why the evolution ends now (None: it goes on); a NumericalError past ``max_steps``."""
    if not p.active.any():
        return "no particle is left in the EOM"
    if end is not None and p.tau >= end - 1e-12 * max(1.0, end):
        return f"taumax = {end:g} fm reached"
    if steps >= settings.max_steps:
        raise NumericalError(f"solvediff: {steps} steps to tau = {p.tau:g} fm and {int(p.active.sum())} SPH particles "
                             f"still above tempfinal = {settings.tempfinal:g} GeV (T_max {log.t_max[-1]:.4g} GeV); "
                             "set taumax to end the evolution")
    return None


def _leaving(p: Particles, settings: Settings, lone: float, hook: Hook | None,
             levels: Sequence[Particles]) -> np.ndarray:
    """The particles that leave the EOM after this step: colder than tempfinal, isolated (no neighbour within the
    kernel's reach: sigma* is their own term, ``lone`` = W(0)), or sent away by the freeze-out hook."""
    a = p.active
    leaving = (p.T < settings.tempfinal) & a
    if settings.isolated:
        leaving |= a & (p.sigma <= p.nu * lone * (1.0 + 1e-9))
    if hook is not None:
        sent = hook(tuple(levels))
        if sent is not None:
            leaving |= np.asarray(sent, dtype=bool) & a
    return leaving


def evolve(state: SPHState, kernel: Kernel, dtau: float, tau_end: float, method: str = "rung",
           algorithm: int = 0) -> tuple[SPHState, StepLog]:
    """The bare loop: ``state`` from state.tau to ``tau_end`` in steps ``dtau`` (the last one shortened), every
    particle in the EOM throughout; returns the final state and the log."""
    res = solvediff(state, kernel, Settings(dtau, method, algorithm, taumax=tau_end, isolated=False))
    return res.state, res.log
