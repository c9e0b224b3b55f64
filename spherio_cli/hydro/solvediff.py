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
  instant it left). The temperature order of the manual
  (indexx(), decreasing T) is kept as an index on each time level (``Level.by_temperature``), not as a permutation of
  the arrays: the SPH sums already sort the particles by cell for memory locality, and a permutation would only
  shuffle the labels the freeze-out needs.
- **splitting** (``switch sphsplit on``, dectrl()/decay() in ``split.py``), before each step, of the particles in
  the EOM that too few neighbours surround; the father-son links are kept in the result.
- **time levels**: the last three (``Level``: tau, positions, flow and thermodynamics of every particle, in or out
  of the EOM), kept for the three-point freeze-out interpolation (the manual's oflg -2, -1 and the present).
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

import numpy as np

from ..eos.base import Kernel
from ..errors import NumericalError
from ..state import SPHState
from . import eom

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


METHODS: dict[str, Callable[[float, float, Vars, Vars, Rhs], Vars]] = {"rung": rung, "rk2": midpoint, "rk4": rk4}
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

    @classmethod
    def from_config(cls, config: object, instants: Sequence[float] = (), s_cold: float = 0.0) -> Settings:
        h = config.hydro  # type: ignore[attr-defined]
        taumax = float(h.taumax) if h.taumax > 0.0 else None
        return cls(float(h.dtau), STEPMODES[int(h.istepmode)], eom.ALGORITHMS[int(h.iviscosity)],
                   float(h.tempfinal), taumax, tuple(instants), bool(h.sphsplit), s_cold=s_cold)


@dataclass
class Level:
    """Every particle at one instant (in the EOM or not): tau; pos (N, 3); u (N, 3) = u^x, u^y, tau u^eta; gamma,
    sigma*, s [fm^-3], e, P [GeV/fm^3], T, mu_B [GeV], c_s^2 (N,); phase (N,); ident (N,); active (N,) in the EOM;
    nu, nb (N,) entropy and baryon number per particle; mu_S [GeV] (N,) (0 where the EOS has no strangeness);
    work (N,) [GeV]: each particle's longitudinal work since tau0, W_i = int nu_i (w (tau u^eta)^2 + P)/sigma*_i
    dtau (the trapezoid of the steps; E + sum_i W_i is conserved, PHYSICS.md 1.8), frozen when it leaves the EOM.
    Particles out of the EOM carry their thermodynamics from the instant they left."""

    tau: float
    pos: np.ndarray
    u: np.ndarray
    gamma: np.ndarray
    sigma: np.ndarray
    s: np.ndarray
    e: np.ndarray
    P: np.ndarray
    T: np.ndarray
    mu_B: np.ndarray
    cs2: np.ndarray
    phase: np.ndarray
    ident: np.ndarray
    active: np.ndarray
    nu: np.ndarray
    nb: np.ndarray
    mu_S: np.ndarray = field(default=None)  # type: ignore[assignment]
    work: np.ndarray = field(default=None)  # type: ignore[assignment]
    cache: dict = field(default_factory=dict, repr=False, compare=False)  # what readers derive once (cell list)

    def __post_init__(self) -> None:
        if self.mu_S is None:
            self.mu_S = np.zeros(len(self.T))
        if self.work is None:
            self.work = np.zeros(len(self.T))

    @property
    def by_temperature(self) -> np.ndarray:
        """Indices in decreasing temperature (indexx() of the manual)."""
        return np.argsort(-self.T, kind="stable")

    def fields(self) -> dict[str, np.ndarray]:
        return {"x": self.pos[:, 0], "y": self.pos[:, 1], "eta": self.pos[:, 2], "ux": self.u[:, 0],
                "uy": self.u[:, 1], "tau_ueta": self.u[:, 2], "gamma": self.gamma, "sigma": self.sigma, "s": self.s,
                "e": self.e, "P": self.P, "T": self.T, "mu_B": self.mu_B, "mu_S": self.mu_S,
                "cs2": self.cs2}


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

    def record(self, tau: float, n_eom: int, entropy: float, t_max: float, energy: float, dez: float,
               e_out: float = 0.0, e_cut: float = 0.0, dez_arrival: float | None = None) -> None:
        """One entry; ``dez_arrival``: dE_z/dtau at the end of the step before particles left (the trapezoid of
        the step uses it; ``dez``, of the particles still in the EOM, starts the next one)."""
        end = dez if dez_arrival is None else dez_arrival
        ez = 0.0 if not self.tau else self.ez[-1] + 0.5 * (tau - self.tau[-1]) * (end + self.dez[-1])
        for k, v in zip(self.KEYS, (tau, n_eom, entropy, t_max, energy, dez, ez, e_out, e_cut), strict=True):
            getattr(self, k).append(v)

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(getattr(self, k)) for k in self.KEYS}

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
        return (f"tau {self.tau[i]:9.4f} fm  N_eom {self.n_eom[i]:7d}  S=sum(nu) {self.entropy[i]:.10e}  "
                f"E+Ez+Eout+Ecut {self.total(i):.8e} GeV  T_max {self.t_max[i]:.5f} GeV")


@dataclass
class HydroResult:
    """What solvediff() hands on: the final state of every particle, the last three levels, the log, the instant
    each particle left the EOM (NaN: never), the father-son links of splits (K, 2), and why the loop ended."""

    state: SPHState
    levels: list[Level]
    log: StepLog
    left_at: np.ndarray
    links: np.ndarray
    reason: str
    warnings: list[str] = field(default_factory=list)


Hook = Callable[[Sequence[Level]], "np.ndarray | None"]
Observer = Callable[[float, Level], None]


def solvediff(state: SPHState, kernel: Kernel, settings: Settings, hook: Hook | None = None,
              observer: Observer | None = None,
              on_step: Callable[[StepLog, Level], None] | None = None) -> HydroResult:
    """Evolve ``state`` with the ideal EOM and the bookkeeping of the module docstring. ``on_step(log, level)`` is
    called at the start and after every step (surveillance)."""
    if settings.method not in METHODS:
        raise ValueError(f"solvediff: method {settings.method!r}; expected one of {tuple(METHODS)}")
    if not settings.dtau > 0.0:
        raise ValueError(f"solvediff: dtau = {settings.dtau}; expected > 0")
    step = METHODS[settings.method]
    dim = state.dim
    tau = float(state.tau)
    pos, u = state.pos.copy(), state.u.copy()
    nu, nb, ns, nq, ident = state.nu.copy(), state.nb.copy(), state.ns.copy(), state.nq.copy(), state.ident.copy()
    n = len(state)
    thermo = np.zeros((n, 6))  # e, P, T, mu_B, mu_S, c_s^2 of the last instant in the EOM
    gamma, sigma, s = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u)), np.zeros(n), np.zeros(n)
    phase = np.zeros(n, dtype=np.int8)
    active = np.ones(n, dtype=bool)
    left_at = np.full(n, np.nan)
    links = np.zeros((0, 2), dtype=np.int64)
    from ..numerics.kernel import pair_w

    self_weight = float(pair_w.py_func(0.0, 0.0, 0.0, state.hxy, state.het, dim))  # W(0): sigma* of a lone particle
    model = eom.Ideal(kernel, nu, nb, state.hxy, state.het, dim, settings.algorithm, ident,
                      s_cold=settings.s_cold if settings.tempfinal > 0.0 else 0.0)
    levels: deque[Level] = deque(maxlen=3)
    log = StepLog()
    instants = sorted(t for t in settings.instants if t >= tau - 1e-9)
    end = settings.taumax

    def sub(which: np.ndarray) -> eom.Ideal:
        return model.particles(nu[which], nb[which], ident[which])

    def absorb(which: np.ndarray, y: Vars, fl: eom.Fluid) -> None:
        pos[which], u[which], gamma[which] = y[0], fl.u, fl.gamma
        sigma[which], s[which], thermo[which], phase[which] = fl.sigma, fl.s, fl.eos, fl.phase

    def work_rate(which: np.ndarray) -> np.ndarray:
        """nu (w (tau u^eta)^2 + P)/sigma* of the particles ``which`` [GeV/fm], 0 in the Cartesian mode."""
        if dim == 1:
            return np.zeros(int(np.count_nonzero(which)))
        w = thermo[which, 0] + thermo[which, 1]
        return nu[which] * (w * u[which, 2] ** 2 + thermo[which, 1]) / sigma[which]

    def level() -> Level:
        return Level(tau, pos.copy(), u.copy(), gamma.copy(), sigma.copy(), s.copy(), thermo[:, 0].copy(),
                     thermo[:, 1].copy(), thermo[:, 2].copy(), thermo[:, 3].copy(), thermo[:, 5].copy(),
                     phase.copy(), ident.copy(), active.copy(), nu, nb, thermo[:, 4].copy(), work.copy())

    def record(fl: eom.Fluid | None, m: eom.Ideal, dez_arrival: float | None = None) -> None:
        e, dez = eom.energies(tau, m.nu, fl, dim) if fl is not None else (0.0, 0.0)
        log.record(tau, int(active.sum()), float(np.sum(nu)), float(np.max(fl.T)) if fl is not None else 0.0, e, dez,
                   e_out[0], e_cut[0], dez_arrival)
        if on_step is not None:
            on_step(log, levels[-1])

    e_out, e_cut = [0.0], [0.0]

    def energy(which: np.ndarray) -> float:
        w = thermo[which, 0] + thermo[which, 1]
        return float(np.sum(nu[which] * eom.time_factor(tau, dim) * (w * gamma[which] ** 2 - thermo[which, 1])
                            / sigma[which]))

    def leave(mask: np.ndarray) -> tuple[eom.Ideal, Vars, Vars, eom.Fluid | None]:
        """Take the particles of ``mask`` out of the EOM (E_out, E_cut); the EOM, y, dy/dtau and Fluid of the rest."""
        go = mask & active
        before, gone = energy(active), energy(go)
        active[go] = False
        left_at[go] = tau
        e_out[0] += gone
        m = sub(active)
        if not active.any():
            e_cut[0] += before - gone
            return m, (), (), None
        y = (pos[active], mom[active])
        k, fl = m.rhs(tau, y)
        absorb(active, y, fl)
        e_cut[0] += before - gone - energy(active)
        return m, y, k, fl

    # firststep(): the flow and thermodynamics at tau0; particles already colder than tempfinal leave at once
    m = sub(active)
    y = m.variables(tau, pos, u)
    k, fl = m.rhs(tau, y)
    absorb(active, y, fl)
    mom = np.zeros((n, 3))
    mom[active] = y[1]
    work, rate = np.zeros(n), np.zeros(n)
    rate[active] = work_rate(active)
    cold = thermo[:, 2] < settings.tempfinal
    if cold.any():
        m, y, k, fl = leave(cold)
        rate = np.where(active, rate, 0.0)
        if active.any():
            rate[active] = work_rate(active)
    levels.append(level())
    record(fl, m)
    if observer is not None and instants and abs(instants[0] - tau) < 1e-9:
        observer(tau, levels[-1])
        instants.pop(0)
    steps = 0
    while True:
        if not active.any():
            reason = "no particle is left in the EOM"
            break
        if end is not None and tau >= end - 1e-12 * max(1.0, end):
            reason = f"taumax = {end:g} fm reached"
            break
        if steps >= settings.max_steps:
            raise NumericalError(f"solvediff: {steps} steps to tau = {tau:g} fm and {int(active.sum())} SPH particles "
                                 f"still above tempfinal = {settings.tempfinal:g} GeV (T_max {log.t_max[-1]:.4g} "
                                 "GeV); set taumax to end the evolution")
        if settings.sphsplit:
            from . import split

            full = SPHState(tau, pos, u, nu, nb, ns, nq, dim, state.hxy, state.het, ident)
            want = np.zeros(len(full), dtype=bool)
            want[np.nonzero(active)[0][split.dectrl(pos[active], state.hxy, state.het, dim)]] = True
            if want.any():
                full, mom, new_links = split.decay(full, mom, want)
                grow = len(full) - len(nu)
                pos, u, nu, nb, ns, nq, ident = full.pos, full.u, full.nu, full.nb, full.ns, full.nq, full.ident
                keep = ~want
                thermo = np.concatenate([thermo[keep], np.repeat(thermo[want], 2**dim, axis=0)])
                gamma, sigma, s = (np.concatenate([a[keep], np.repeat(a[want], 2**dim)]) for a in (gamma, sigma, s))
                # the sons share the father's work as they share its entropy; the rate follows at the next step
                work, rate = (np.concatenate([a[keep], np.repeat(a[want] / 2**dim, 2**dim)]) for a in (work, rate))
                phase = np.concatenate([phase[keep], np.repeat(phase[want], 2**dim)])
                active = np.concatenate([active[keep], np.ones(grow + int(want.sum()), dtype=bool)])
                left_at = np.concatenate([left_at[keep], np.full(grow + int(want.sum()), np.nan)])
                links = np.concatenate([links, new_links])
                m = sub(active)
                y = (pos[active], mom[active])
                k, fl = m.rhs(tau, y)
        dt = settings.dtau
        for t_next in ([end] if end is not None else []) + instants[:1]:
            dt = min(dt, t_next - tau)
        y = step(tau, dt, y, k, m.rhs)
        out = ~active
        if out.any():  # free streaming with the flow at the instant of leaving
            v = u[out] / gamma[out][:, None]
            if dim == 3:
                v[:, 2] /= tau + 0.5 * dt
            pos[out] += dt * v
        tau += dt
        steps += 1
        k, fl = m.rhs(tau, y)
        absorb(active, y, fl)
        mom[active] = y[1]
        new_rate = np.zeros(len(nu))
        new_rate[active] = work_rate(active)
        work += 0.5 * dt * (rate + new_rate)  # 0 for the particles out of the EOM (their rate is 0 at both ends)
        rate = new_rate
        levels.append(level())
        levels[-1].cache["active_cells"] = m.last_cells[0] if m.last_cells else None
        leaving = (thermo[:, 2] < settings.tempfinal) & active
        if settings.isolated:  # no neighbour within the kernel's reach: sigma* is the particle's own term
            leaving |= active & (sigma <= nu * self_weight * (1.0 + 1e-9))
        if hook is not None:
            sent = hook(tuple(levels))
            if sent is not None:
                leaving |= np.asarray(sent, dtype=bool) & active
        arrival = None
        if leaving.any():  # the level keeps the state the step reached, with the new membership
            arrival = eom.energies(tau, m.nu, fl, dim)[1]
            m, y, k, fl = leave(leaving)
            rate = np.where(active, rate, 0.0)
            if active.any():
                rate[active] = work_rate(active)  # the others' sigma* changed with the removal
            levels[-1].active = active.copy()
            levels[-1].cache.clear()
            levels[-1].cache["active_cells"] = m.last_cells[0] if (m.last_cells and active.any()) else None
        record(fl, m, arrival)
        if observer is not None and instants and abs(instants[0] - tau) < 1e-9 * max(1.0, tau):
            observer(tau, levels[-1])
            instants.pop(0)
    final = SPHState(tau, pos, u, nu, nb, ns, nq, dim, state.hxy, state.het, ident)
    return HydroResult(final, list(levels), log, left_at, links, reason)


def evolve(state: SPHState, kernel: Kernel, dtau: float, tau_end: float, method: str = "rung",
           algorithm: int = 0) -> tuple[SPHState, StepLog]:
    """The bare loop: ``state`` from state.tau to ``tau_end`` in steps ``dtau`` (the last one shortened), every
    particle in the EOM throughout; returns the final state and the log."""
    res = solvediff(state, kernel, Settings(dtau, method, algorithm, taumax=tau_end, isolated=False))
    return res.state, res.log
