"""What a job asks of each stage and what this version of spherio has built (the plan of ``pipeline``).

The manual's blocks are *stages* (:data:`STAGES`, in the order a full event runs them). A stage that is built
declares, in :data:`BUILT`, the features it provides (``ieos 04``, ``idimension 03``, ...). :func:`requests` lists
what the configuration asks of each stage. A job that asks for a feature no stage provides stops before anything is
computed (:func:`plan`), with :class:`NotAvailableError` (exit status 3) and the list of what is missing, in ztr.data
and on the console; no event is recorded. Two kinds: a feature spherio deliberately does not provide
(:data:`UNSUPPORTED`, with the reason), and one not built yet (absent from :data:`BUILT`). For development,
``Batch(allow_partial=True)`` (``spherio run --allow-partial``) runs the stages before the first one not built
instead and marks each event ``partial`` (never ``ok``) in spherio.h5.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from . import eos as eos_block
from .errors import NotAvailableError
from .options import keywords as kw
from .options.config import Config
from .options.presets import GAUSSIAN_IC, ORIGINAL_EOM, RFACTOR_FROM_B, TF_FROM_B, YIELDS_X10, Feature

log = logging.getLogger("spherio")


@dataclass(frozen=True)
class Stage:
    name: str
    title: str


STAGES: tuple[Stage, ...] = (
    Stage("eos", "equation of state (loadeos, eosph)"),
    Stage("ic", "initial conditions (config, latt, setin)"),
    Stage("hydro", "hydrodynamic evolution (solvediff, rung, dqfn)"),
    Stage("freezeout", "freeze-out (lssf, checkce, checkxn)"),
    Stage("emission", "hadron emission (setevg, evgen, xellwrite)"),
    Stage("hbt", "HBT radius (evghbt, corr)"),
)

def mode_feature(name: str, value: int) -> str:
    """The feature name of a mode keyword's value, e.g. ``ieos 04: massless pion gas (debugging)``."""
    k = kw.BY_FIELD[name]
    assert k.choices is not None
    return f"{name} {kw.format_code(value)}: {k.choices[value]}"


SHEAR_DELTAF = "viscous Cooper-Frye: the Grad shear delta f in the hadrons"
BULK_DELTAF = "viscous Cooper-Frye: the bulk delta f in the hadrons"
WIDTHS = "widths: resonance yields averaged over their Breit-Wigner masses (setevg)"
WIDTHS_PCE = "widths with the chemical freeze-out (quimfz): its hadron gas and partial equilibrium over the widths"
WIDTHS_EOS = ("widths with the hadron-gas EOS (ieos 01/02): the EOS's hadron phase of resonances over their "
              "Breit-Wigner masses")
VISCOUS_HBT = "HBT of a viscous surface (its delta f in the emission function)"


BUILT: dict[str, frozenset[str]] = {
    "eos": frozenset(mode_feature("ieos", n) for n in eos_block.FAMILIES),
    "ic": frozenset([*(mode_feature("icomode", n) for n in range(7)),
                     *(mode_feature("itrinimode", n) for n in (0, 9, 11, 15)),
                     GAUSSIAN_IC.name, RFACTOR_FROM_B.name]),
    "hydro": frozenset([*(mode_feature("idimension", n) for n in (2, 3)),
                        *(mode_feature("iviscosity", n) for n in (0, 1)),
                        *(f"{mode_feature('iviscosity', n)}, {d}" for n in (2, 3) for d in ("2+1D", "3+1D")),
                        *(mode_feature("ihydromode", n) for n in (0, 1)),
                        *(mode_feature("itrobmode", n) for n in (1, 2, 8, 9, 12, 13, 14, 15)),
                        "sphsplit: SPH particle splitting (dectrl, decay)"]),
    "freezeout": frozenset(["thermal Cooper-Frye freeze-out at tempfzout (lssf)",
                            *(f"emcontinua: continuous emission, {mode_feature('idecomode', n)}" for n in (1, 2)),
                            *(f"quimfz: chemical freeze-out, {mode_feature('iquimmode', n)}" for n in range(1, 7)),
                            "write fzoutTable: the freeze-out surface to a file",
                            "read fzoutTable: the freeze-out surface from a file", TF_FROM_B.name]),
    "emission": frozenset(["Monte Carlo hadrons from the surface (setevg, evgen)", SHEAR_DELTAF, BULK_DELTAF, WIDTHS,
                           WIDTHS_PCE, WIDTHS_EOS,
                           *(f"xell: hadron list, {mode_feature('ifzlistfmt', n)}" for n in range(1, 6))]),
    "hbt": frozenset(["ihbt: two-pion correlations and HBT radii (evghbt)", VISCOUS_HBT]),
}
"""Stage name -> the features it provides. A stage missing here is not built in this version of spherio."""

UNSUPPORTED: dict[Feature, str] = {
    YIELDS_X10: "multiplying some yields by 10 would bias every spectrum, multiplicity and hadron list spherio "
                "writes; for the statistics of v2 use ibugflg 20 with a larger nfreeze (each Monte Carlo freeze-out "
                "reuses the surface)",
    ORIGINAL_EOM: "the equation of motion and kernel of SPheRIO before v4 are not described in the manual or its "
                  "references, so they cannot be rebuilt faithfully; ibugflg 01 runs ieos 01 with the corrected EOM",
}
"""Features spherio deliberately does not provide, with the reason."""




def viscous(config: Config) -> bool:
    """iviscosity 02 or 03: the viscous EOM."""
    return int(config.hydro.iviscosity) in (2, 3)


def _mode(config: Config, name: str) -> str:
    return mode_feature(name, int(config.value(name)))


def requests(config: Config) -> list[Feature]:
    """Every feature the configuration asks for, stage by stage, in pipeline order."""
    asked: list[Feature] = [Feature("eos", _mode(config, "ieos"))]
    if not config.freezeout.read_fzouttable:
        asked.append(Feature("ic", _mode(config, "icomode")))
        if config.ic.itrinimode:
            asked.append(Feature("ic", _mode(config, "itrinimode")))
        asked += [Feature("hydro", _mode(config, f)) for f in ("idimension", "ihydromode")]
        visc = _mode(config, "iviscosity")
        if viscous(config):
            visc += ", 2+1D" if int(config.hydro.idimension) == 2 else ", 3+1D"
        asked.append(Feature("hydro", visc))
        if config.hydro.sphsplit:
            asked.append(Feature("hydro", "sphsplit: SPH particle splitting (dectrl, decay)"))
        if config.hydro.itrobmode:
            asked.append(Feature("hydro", _mode(config, "itrobmode")))
    fo = config.freezeout
    if fo.read_fzouttable:
        asked.append(Feature("freezeout", "read fzoutTable: the freeze-out surface from a file"))
    elif fo.freezeout:
        if fo.emcontinua:
            asked.append(Feature("freezeout", "emcontinua: continuous emission, " + _mode(config, "idecomode")))
        else:
            asked.append(Feature("freezeout", "thermal Cooper-Frye freeze-out at tempfzout (lssf)"))
        if fo.quimfz:
            asked.append(Feature("freezeout", "quimfz: chemical freeze-out, " + _mode(config, "iquimmode")))
        if fo.write_fzouttable:
            asked.append(Feature("freezeout", "write fzoutTable: the freeze-out surface to a file"))
    if not (fo.freezeout or fo.read_fzouttable):
        pass  # 'switch freezeout off': the hydro only, no surface to emit hadrons from
    elif config.hbt.ihbt:
        asked.append(Feature("hbt", "ihbt: two-pion correlations and HBT radii (evghbt)"))
        if viscous(config):
            asked.append(Feature("hbt", VISCOUS_HBT))
    else:
        asked.append(Feature("emission", "Monte Carlo hadrons from the surface (setevg, evgen)"))
        if viscous(config):
            if int(config.hydro.iviscosity) == 3:
                asked.append(Feature("emission", SHEAR_DELTAF))
            if int(config.hydro.zetaskind) != 0:
                asked.append(Feature("emission", BULK_DELTAF))
        if config.emission.xell:
            asked.append(Feature("emission", "xell: hadron list, " + _mode(config, "ifzlistfmt")))
        if config.emission.widths:
            asked.append(Feature("emission", WIDTHS))
            if fo.quimfz:
                asked.append(Feature("emission", WIDTHS_PCE))
            if int(config.eos.ieos) in (1, 2) and not fo.read_fzouttable:
                asked.append(Feature("emission", WIDTHS_EOS))
    asked += config.preset.features
    order = [s.name for s in STAGES]
    return sorted(asked, key=lambda f: order.index(f.stage))


def unavailable(config: Config) -> list[Feature]:
    """The requests spherio deliberately does not provide (see :data:`UNSUPPORTED`)."""
    return [f for f in requests(config) if f in UNSUPPORTED]


def not_built(config: Config) -> list[Feature]:
    """The requests that this version of spherio has not built yet, in pipeline order."""
    return [f for f in requests(config) if f.name not in BUILT.get(f.stage, ())]


def plan(config: Config, allow_partial: bool = False) -> tuple[list[str], list[Feature]]:
    """Before anything is computed: the stages this job runs, in order, and the features it asks for that are not
    built. A feature spherio does not provide, or one not built yet (unless ``allow_partial``: then the stages
    before the first of them run), raises :class:`NotAvailableError` (exit status 3), logged into ztr.data."""
    missing = unavailable(config)
    if missing:
        text = "; ".join(f"{f} ({UNSUPPORTED[f]})" for f in missing)
        log.error("not available in spherio: %s", text)
        raise NotAvailableError(f"{config.source}: asks for physics spherio does not provide: {text}")
    pending = not_built(config)
    if pending and not allow_partial:
        text = "; ".join(str(f) for f in pending)
        log.error("not built in this version of spherio: %s; nothing was computed", text)
        raise NotAvailableError(f"{config.source}: asks for physics this version of spherio has not built: {text}. "
                                "Nothing was computed ('spherio check' lists what each stage is asked for; "
                                "--allow-partial runs the stages before the first of them, for development)")
    names = [s.name for s in STAGES]
    return (names[: names.index(pending[0].stage)] if pending else names), pending
