"""The hydrodynamic-evolution stage of one full event: solvediff() with its surveillance and observations.

``evolve_event(config, eos, state, folder, label)`` runs :func:`~spherio_cli.hydro.solvediff.solvediff` on the
SPH particles of the IC with the settings of the option file and gathers what the manual's hydro block reports:

- per step (ztr.data and ``steps``): tau, particles in the EOM, total entropy, E + E_z, max T (``StepLog``), and the
  momentum anisotropy epsilon_p(tau) of the particles in the EOM (tranisotropy());
- at the itrobmode instants (trobsrv()): the profiles of ``observe.profiles`` (x and y axes, transverse plane,
  raw particles, as the mode asks), also written as text files into ``folder/trobsrv/<label>/``;
- a check that can fail, at tau0 and at every itrobmode instant: the EOS at the SPH-interpolated fields against the
  interpolated particles' values (``observe.eos_consistency``; ``eos_check`` in spherio.h5: tau, relative L1, points);
- fldobsrv()/fldobsrv_fin(): the entropy-weighted distribution of the longitudinal fluid rapidity alpha at the
  start and at the end (text files beside the profiles when itrobmode is on);
- warnings: a step on which total entropy moved by more than 1e-10 (it is exact in ideal hydro), or E + E_z + E_out
  (E_out: the energy carried out of the EOM by particles that left it) by more than 1e-2 of its start, is logged as
  a warning.

``Evolution.arrays()`` gives the datasets of ``/events/N/hydro`` in spherio.h5 (the particles under the manual's
names, ``state.VOCABULARY``), ``Evolution.snapshots`` those of
``/events/N/evolution/KKKK``.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..eos.base import EOS
from ..options.config import Config
from ..output import trobsrv
from ..state import VOCABULARY, Particles, SPHState, datasets
from . import observe
from .solvediff import Hook, HydroResult, Settings, StepLog, solvediff

log = logging.getLogger("spherio")

TAU_HORIZON = 100.0
"""fm/c: the last instant an open-ended itrobmode list (1, 2, 3, ...) reaches when taumax is not set."""
ENTROPY_WARN, ENERGY_WARN = 1e-10, 1e-2


@dataclass
class Evolution:
    """One event's hydro: the solvediff() result, snapshots (instant -> profile -> arrays), epsilon_p per step,
    the alpha distributions at the start and end, warnings, and the wall time [s]."""

    result: HydroResult = field(init=False)  # set when solvediff() ends
    snapshots: list[tuple[float, dict[str, dict[str, np.ndarray]]]] = field(default_factory=list)
    eos_check: list[tuple[float, float, int]] = field(default_factory=list)  # (tau, relative L1, points)
    eps_p: list[float] = field(default_factory=list)  # 0 at a step with no particle left in the EOM
    alpha: dict[str, np.ndarray] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    seconds: float = 0.0
    viscous: bool = False  # iviscosity 02, 03

    def arrays(self) -> dict[str, np.ndarray]:
        """``/events/N/hydro``: the step log (``steps_*``), epsilon_p, and the final state of every particle with
        the instant it left the EOM."""
        st = self.result.state
        out = {f"steps_{k}": v for k, v in self.result.log.arrays().items()}
        out["steps_eps_p"] = np.asarray(self.eps_p)
        out["eos_check"] = np.asarray(self.eos_check, dtype=float).reshape(-1, 3)  # tau, relative L1, points
        out.update(datasets(st), left_at=self.result.left_at, links=self.result.links)  # the manual's names
        if self.viscous:  # the SPH masses and the stresses of the viscous EOM at the end
            out.update(datasets(self.result.levels[-1], ("mass", "bulk", "shear")))
        out.update({f"fldobsrv_{k}": v for k, v in self.alpha.items()})
        return out

    def attrs(self) -> dict[str, object]:
        lg = self.result.log
        return {"tau_end": lg.tau[-1], "steps": len(lg.tau) - 1, "end": self.result.reason,
                "n_sph_end": len(self.result.state), "seconds": self.seconds}


PROFILED = ("s", "e", "P", "T", "u", "gamma")
"""The Particles columns the trobsrv profiles hold (under their ``VOCABULARY`` profile names), with mu_B and mu_S
where the particles carry baryon number, and the stresses (bulk, pixx ... piye) in a viscous run."""


def _fields(level: Particles, which: np.ndarray, viscous: bool = False) -> dict[str, np.ndarray]:
    cols = PROFILED + (("mu_B", "mu_S") if np.any(level.nb != 0.0) else ()) + (("bulk", "shear") if viscous else ())
    return {t.profile: np.ascontiguousarray(t.of(level)[which]) for c in cols for t in VOCABULARY if t.column == c}


def evolve_event(config: Config, eos: EOS, state: SPHState, folder: Path | None = None,
                 label: str = "event000000", hook: Hook | None = None, progress: bool = False) -> Evolution:
    """Run the hydro of one event (module docstring). ``folder``: where the trobsrv text profiles go (None: not
    written); ``hook``: the freeze-out's (solvediff's ``hook``); ``progress``: a progress bar of the steps (tau,
    particles in the EOM, max T) on the terminal, for a single long event."""
    h = config.hydro
    mode = int(h.itrobmode)
    horizon = float(h.taumax) if h.taumax > 0.0 else TAU_HORIZON
    instants = observe.instants(mode, state.tau, horizon) if mode else []
    settings = Settings.from_config(config, instants, s_cold=float(eos.s_range()[0]))
    profiles_dir = folder / "trobsrv" / label if (folder is not None and mode) else None
    evo = Evolution(viscous=settings.viscous is not None)
    dim = state.dim

    def on_step(steps: StepLog, level: Particles) -> None:
        a = level.active
        # each particle's volume is mass/sigma* (the SPH mass: nu in ideal hydro; the viscous EOM's nu grows)
        evo.eps_p.append(observe.momentum_anisotropy(level.e[a], level.P[a], level.u[a], level.gamma[a],
                                                     level.mass[a], level.sigma[a]) if a.any() else 0.0)
        log.info("solvediff: %s  eps_p %.5f", steps.line(), evo.eps_p[-1], extra={"console": False})
        if len(steps.tau) > 1:
            ds = abs(steps.entropy[-1] / steps.entropy[0] - 1.0)
            total0 = steps.total(0)
            de = abs(steps.total() / total0 - 1.0) if total0 else 0.0
            if settings.viscous is not None:  # viscosity makes entropy: it must not fall
                if steps.entropy[-1] < steps.entropy[-2] * (1.0 - ENTROPY_WARN):
                    evo.warnings.append(f"tau {steps.tau[-1]:.4f} fm: total entropy fell by "
                                        f"{1.0 - steps.entropy[-1] / steps.entropy[-2]:.2e}")
            elif ds > ENTROPY_WARN:
                evo.warnings.append(f"tau {steps.tau[-1]:.4f} fm: total entropy moved by {ds:.2e}")
            if de > ENERGY_WARN and not any("E + E_z" in w for w in evo.warnings):
                evo.warnings.append(f"tau {steps.tau[-1]:.4f} fm: E + E_z + E_out off its start by {de:.2e} "
                                    "(reported once)")

    def eos_check(level: Particles) -> None:
        a = level.active
        off, points = observe.eos_consistency(level.tau, level.pos[a], level.nu[a], level.nb[a], level.sigma[a],
                                              level.s[a], level.e[a], level.gamma[a], eos.kernel(), state.hxy,
                                              state.het, dim)
        evo.eos_check.append((level.tau, off, points))
        log.info("solvediff: at tau %.4f fm the EOS at the SPH-interpolated s, n_B on %d points inside the fluid "
                 "against the interpolated e: off by %.2e (relative L1; the smoothing error of e(s))", level.tau,
                 points, off, extra={"console": False})

    def observer(tau: float, level: Particles) -> None:
        a = level.active
        eos_check(level)
        snap = observe.profiles(mode, tau, level.pos[a], level.nu[a], level.sigma[a], _fields(level, a, evo.viscous),
                                state.hxy, state.het, dim)
        evo.snapshots.append((tau, snap))
        if profiles_dir is not None:
            trobsrv.write_profiles(profiles_dir, tau, snap)

    def alpha(level: Particles, tag: str) -> None:
        edges, weights = observe.alpha_distribution(level.u, level.gamma, level.pos, level.nu, level.tau, dim)
        evo.alpha[f"{tag}_edges"], evo.alpha[tag] = edges, weights
        if profiles_dir is not None:
            trobsrv.write_alpha_distribution(profiles_dir, level.tau, edges, weights,
                                             "fldobsrv" if tag == "start" else "fldobsrv_fin")

    first: list[Particles] = []

    bar = None
    if progress:
        from ..progress import bar as progress_bar

        bar = progress_bar(unit="step", desc="hydro", leave=False)

    def on_step_first(steps: StepLog, level: Particles) -> None:
        if not first:
            first.append(level)
            alpha(level, "start")
            if not instants or abs(instants[0] - level.tau) > 1e-9:  # (an instant at tau0: the observer checks)
                eos_check(level)
        on_step(steps, level)
        if bar is not None:
            bar.update(1)
            bar.set_postfix(tau=f"{steps.tau[-1]:.2f} fm", N_eom=steps.n_eom[-1], T_max=f"{steps.t_max[-1]:.3f}")

    t0 = time.perf_counter()
    try:
        evo.result = solvediff(state, eos.kernel(), settings, hook=hook, observer=observer,
                               on_step=on_step_first)
    finally:
        if bar is not None:
            bar.close()
    evo.seconds = time.perf_counter() - t0
    alpha(evo.result.levels[-1], "end")
    evo.result.warnings.extend(evo.warnings)
    return evo
