"""The freeze-out stage of one full event: the lssf() hook handed to solvediff(), and the event's surface after it.

``hook_for(config, state, rng, b)`` builds the :class:`~spherio_cli.freezeout.lssf.Lssf` of the option file
(tempfzout, ihydromode 01 = frozen particles leave the EOM, continuous emission and chemical freeze-out when they are
switched on) for the SPH particles ``state``; ``surface_of(hook, evolution)`` closes it after the hydro.
``surface_attrs(surface, hook)`` are the attributes of ``/events/N/freezeout`` in spherio.h5.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..state import SURFACE_KINDS, FreezeoutSurface, SPHState
from .lssf import Lssf

if TYPE_CHECKING:
    from ..eos.base import EOS, Kernel
    from ..hydro.solvediff import StepLog
    from ..options.config import Config


def hook_for(config: object, state: SPHState, rng: np.random.Generator, b: float | None = None,
             kernel: Kernel | None = None) -> tuple[Lssf, str]:
    """The freeze-out hook of one event of impact parameter ``b`` [fm] (the configuration's freeze-out and
    ihydromode settings, the temperatures of settempsph()), and the settempsph() line for ztr.data. ``kernel``:
    the EOS kernel (the chemical freeze-out's phase boundaries)."""
    from .settemp import settempsph

    fo, h = config.freezeout, config.hydro  # type: ignore[attr-defined]
    tf, tch, line = settempsph(config, b)
    extra: list = []
    if fo.emcontinua:
        from .continuous import Emission

        extra.append(Emission.from_config(config, state, rng, tf))
    if fo.quimfz:
        from .chemical import Chemical

        extra.append(Chemical.from_config(config, state, tch, kernel))
    return Lssf(tf, state.hxy, state.het, state.dim, leave=int(h.ihydromode) == 1, extra=extra), line


def surface_of(hook: Lssf, levels: list) -> FreezeoutSurface:
    """The event's freeze-out surface once solvediff() has ended (``HydroResult.levels``)."""
    return hook.finish(levels)


def surface_attrs(surface: FreezeoutSurface, hook: Lssf | None = None) -> dict[str, object]:
    kinds = np.bincount(surface.kind, minlength=len(SURFACE_KINDS))
    attrs: dict[str, object] = {"dim": surface.dim, "tempfzout": surface.tempfzout, "n_elements": len(surface),
                                **{f"n_{name.split(' ')[0]}": int(kinds[k]) for k, name in SURFACE_KINDS.items()}}
    if hook is not None:
        attrs.update(n_linear_fallback=hook.fallbacks, n_spacelike=hook.spacelike)
    return attrs


def energy_through(surface: FreezeoutSurface) -> float:
    """The energy that crosses the surface [GeV; per unit eta in 2+1D]: sum_e T^{tau nu} dSigma_nu = sum_e ((w + Pi)
    gamma u.dSigma - (P + Pi) dSigma_tau + pi^{tau nu} dSigma_nu), u.dSigma = nu/s (the flux of the Milne energy
    current tau T^{mu tau}; the stresses 0 in ideal hydro)."""
    if not len(surface):
        return 0.0
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", surface.ufrs, surface.ufrs))
    w = surface.edfz + surface.prfz
    ideal = w * gamma * surface.snfz / surface.ssfz - surface.prfz * surface.sfrs[:, 0]
    if not (surface.bulkfz.any() or surface.pifz.any()):
        return float(np.sum(ideal))
    pi = surface.shear_tensor()[:, 0, :]  # pi^{tau nu}, nu in (tau, x, y, eta-hat)
    ds = surface.sfrs
    flux = pi[:, 0] * ds[:, 0] + pi[:, 1] * ds[:, 1] + pi[:, 2] * ds[:, 2] + pi[:, 3] * ds[:, 3] / surface.xfrs[:, 0]
    bulk = surface.bulkfz * (gamma * surface.snfz / surface.ssfz - ds[:, 0])
    return float(np.sum(ideal + bulk + flux))


def energy_balance(surface: FreezeoutSurface, work: float, e0: float) -> tuple[float, float]:
    """A check that can fail: the energy through the surface E_Sigma against the energy the fluid lost, E(tau0) - W,
    W the longitudinal work done inside the surface (sum over the elements of their particle's work until it froze,
    Lssf.work). From d_mu(tau T^{mu tau}) = -tau^2 T^{eta eta} over the space-time inside the surface, E(tau0) =
    E_Sigma + W exactly in the continuum; the SPH surface misses it by its discretisation (normals, the interpolation
    to the crossing, time steps) and by the removals' jumps E_cut. Returns (E_Sigma, (E_Sigma + W - E0)/E0), E0 =
    E(tau0)."""
    e_sigma = energy_through(surface)
    return e_sigma, (e_sigma + work - e0) / e0 if e0 else 0.0


def gubser_isotherm(surface: FreezeoutSurface, tau0: float, e_f: float) -> tuple[float, float]:
    """A check that can fail, for the ideal Gubser flow of ``icomode 05`` (q = 1/fm, e0hat = 1, 2+1D): the sum of
    dSigma_tau over the elements that froze after tau0 (all but the initial surface) against the same sum over the
    analytic isotherm e = e_f (:func:`spherio_cli.analytic.gubser_isotherm_dsigma_tau`). Returns (SPH, analytic)
    [fm^3 per unit eta]; they differ by the surface's discretisation, O(h^2) in the normals."""
    from ..analytic import gubser_isotherm_dsigma_tau
    from .lssf import INITIAL

    sph = float(np.sum(surface.sfrs[surface.kind != INITIAL, 0]))
    return sph, gubser_isotherm_dsigma_tau(tau0, e_f, 1.0, 1.0)


def surface_checks(surface: FreezeoutSurface, hook: Lssf, steps: StepLog, config: Config,
                   eos: EOS) -> tuple[dict[str, float], list[str]]:
    """The checks that can fail of one event's surface, as event attributes and lines for ztr.data: the energy
    balance (:func:`energy_balance`; ``steps`` the hydro's StepLog), and for the ideal Gubser flow of icomode 05 in
    2+1D the analytic isotherm (:func:`gubser_isotherm`; ``eos`` gives e at tempfzout)."""
    e0 = steps.total(0)
    e_sigma, off = energy_balance(surface, hook.work, e0)
    attrs = {"energy_balance": off}
    lines = [f"energy through the surface {e_sigma:.6e} GeV + longitudinal work inside {hook.work:.6e} GeV against "
             f"E(tau0) {e0:.6e} GeV: off by {off:.2e} (the removals moved E_cut "
             f"{steps.e_cut[-1]:.3e} GeV)"]
    if int(config.ic.icomode) == 5 and surface.dim == 2 and int(config.run.ibugflg) not in (9, 11):
        e_f = float(np.asarray(eos.at_T(float(surface.tempfzout)).e))
        sph, exact = gubser_isotherm(surface, float(config.ic.tempoico), e_f)
        attrs["gubser_isotherm"] = sph / exact - 1.0
        lines.append(f"Gubser isotherm T = {surface.tempfzout:.4g} GeV: sum dSigma_tau {sph:.6e} fm^3 against the "
                     f"analytic isotherm's {exact:.6e} fm^3: off by {sph / exact - 1.0:.2e}")
    return attrs, lines


def summary(surface: FreezeoutSurface) -> str:
    """One line for ztr.data: elements by kind, the entropy through the surface, tau range."""
    kinds = np.bincount(surface.kind, minlength=len(SURFACE_KINDS))
    by = ", ".join(f"{int(kinds[k])} {name.split(' (')[0]}" for k, name in SURFACE_KINDS.items() if kinds[k])
    if not len(surface):
        return "no element"
    u = surface.u_contravariant
    flux = float(np.sum(surface.ssfz * np.einsum("ij,ij->i", u, surface.sfrs)))
    return (f"{len(surface)} elements ({by}); entropy through the surface {flux:.10e} (= sum nu "
            f"{surface.snfz.sum():.10e} by construction of dSigma: an identity); "
            f"tau {surface.xfrs[:, 0].min():.4g} .. {surface.xfrs[:, 0].max():.4g} fm")
