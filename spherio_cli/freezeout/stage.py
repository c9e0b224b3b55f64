"""The freeze-out stage of one full event: the lssf() hook handed to solvediff(), and the event's surface after it.

``hook_for(config, state, rng, b)`` builds the :class:`~spherio_cli.freezeout.lssf.Lssf` of the option file
(tempfzout, ihydromode 01 = frozen particles leave the EOM, continuous emission and chemical freeze-out when they are
switched on) for the SPH particles ``state``; ``surface_of(hook, evolution)`` closes it after the hydro.
``surface_attrs(surface, hook)`` are the attributes of ``/events/N/freezeout`` in spherio.h5.
"""

from __future__ import annotations

import numpy as np

from ..state import SURFACE_KINDS, FreezeoutSurface, SPHState
from .lssf import Lssf


def hook_for(config: object, state: SPHState, rng: np.random.Generator, b: float | None = None,
             kernel: object = None) -> tuple[Lssf, str]:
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


def summary(surface: FreezeoutSurface) -> str:
    """One line for ztr.data: elements by kind, the entropy through the surface, tau range."""
    kinds = np.bincount(surface.kind, minlength=len(SURFACE_KINDS))
    by = ", ".join(f"{int(kinds[k])} {name.split(' (')[0]}" for k, name in SURFACE_KINDS.items() if kinds[k])
    if not len(surface):
        return "no element"
    u = surface.u_contravariant
    flux = float(np.sum(surface.ssfz * np.einsum("ij,ij->i", u, surface.sfrs)))
    return (f"{len(surface)} elements ({by}); entropy through the surface {flux:.10e} (of {surface.snfz.sum():.10e}); "
            f"tau {surface.xfrs[:, 0].min():.4g} .. {surface.xfrs[:, 0].max():.4g} fm")
