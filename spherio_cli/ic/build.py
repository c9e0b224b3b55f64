"""The IC stage of a full event: where the initial conditions come from (icomode), then config() / latt() /
setin() onto SPH particles, the transverse boost (settrinimode) and the Mach cone (machconeini).

``icomode`` (docs/ic.md):

* 00: the .ico file named by ``fname ico`` (:func:`.ico.read_ico`);
* 01: an :class:`.ICGrid` handed over in memory, ``spherio_cli.run(config, out, ic=grid)`` (the manual's
  COMMON-block route, for event generators that call spherio directly);
* 02: config_override(): ``set userico module:function``, a function ``f(config, eos, rng)`` returning an
  :class:`~spherio_cli.state.SPHState` (SPH particles, not necessarily on a lattice) or an :class:`.ICGrid`;
* 03: spherio's Monte Carlo Glauber generator (:func:`.generators.glauber_grid_from_config`);
* 04: a TRENTo event grid named by ``fname ico`` (:func:`.trento.read_trento`; ``gridmax``, ``gridstep``,
  ``trentonorm``): one event, or an event set (an HDF5 file of many, a folder of .dat files) of which full event k
  reads initial state ``trentofirst + k`` (:func:`trento_event`);
* 05: the ideal Gubser flow at tau0 (:func:`.generators.gubser_grid`, q = 1/fm, on the option file's lattice);
* 06: a uniform Bjorken slab on the lattice (:func:`.generators.bjorken_slab`, e = 10 GeV/fm^3);
* ibugflg 09/11 replace any of these by the Gaussian-like IC (:func:`.generators.gaussian_grid`).

A lattice IC then goes through :func:`.lattice.to_particles` with the rescaling factor of
:func:`.rfactor.rfactorset` (by collision energy, b, tau0 and ibugflg), and the boost of ``itrinimode``.
"""

from __future__ import annotations

import importlib
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import Position, UserError, interruption
from ..state import SPHState, datasets
from .grid import ICGrid

__all__ = ["Initial", "grid_for", "initial_state", "preflight", "trento_event"]


@dataclass
class Initial:
    """What the IC stage made: the fluid at tau0, the particles kept aside (colder than tempfinal), the lattice
    (None for icomode 02 returning particles), the lines for ztr.data and the event's attributes."""

    state: SPHState
    aside: SPHState
    grid: ICGrid | None
    report: list[str]
    attrs: dict[str, object] = field(default_factory=dict)
    rfactor: list[str] = field(default_factory=list)  # rfactorprint(): the same for every event, logged once

    def arrays(self) -> dict[str, np.ndarray]:
        """The SPH particles at tau0 under the manual's names (``state.VOCABULARY``), for spherio.h5: ``xx yy et``,
        ``ux uy ue`` (u^x, u^y, tau u^eta), ``sn`` entropy, ``br sr qr`` baryon number, strangeness, charge per
        particle, ``ident``; ``aside_sn`` the entropy of the particles kept aside."""
        return {**datasets(self.state), "aside_sn": self.aside.nu}


def _at(config: Any, name: str) -> Position:
    where = config.settings[name].where
    return where if where is not None else Position(config.source)


def _lattice(config: Any) -> dict[str, Any]:
    ic = config.ic
    nz = 1 if int(config.hydro.idimension) == 2 else int(ic.nzico)
    return dict(nx=ic.nxico, ny=ic.nyico, nz=nz, xmin=ic.xminico, xmax=ic.xmaxico, ymin=ic.yminico,
                ymax=ic.ymaxico, zmin=ic.zminico, zmax=ic.zmaxico)


def _ico_path(config: Any, what: str) -> Path:
    path = config.ic.ico
    if path is None or config.ic.skip_icotable:
        raise UserError(_at(config, "icomode"), f"icomode {int(config.ic.icomode):02d} reads {what}, but no file is "
                        "named", "'fname ico FILE' (and no 'skip icotable')", "or choose a generator: icomode 03")
    return Path(path)


def _user(config: Any, eos: Any, rng: np.random.Generator) -> SPHState | ICGrid:
    """config_override(): the user's function named by ``userico`` (module next to the option file, or on the
    path), called as f(config, eos, rng)."""
    where = _at(config, "userico")
    spec = str(config.ic.userico)
    module, _, attr = spec.partition(":")
    folder = Path(where.file).parent if not where.file.startswith("<") else Path.cwd()
    sys.path.insert(0, str(folder))
    try:
        sys.modules.pop(module, None)
        mod = importlib.import_module(module)
        func = getattr(mod, attr)
        made = func(config, eos, rng)
    except UserError:
        raise
    except SystemExit as exc:  # sys.exit() in the user's code ends its function, not the run
        raise UserError(where, f"the user IC '{spec}' called sys.exit({exc.code!r})",
                        "a function f(config, eos, rng) that returns an SPHState or an ICGrid",
                        "return the IC, or raise an exception to say why there is none") from None
    except Exception as exc:  # the user's code: any failure is theirs, reported at the statement
        if (second := interruption(exc)) is not None:  # a second signal, inside a C extension's callback
            raise second from None
        raise UserError(where, f"the user IC '{spec}' failed: {type(exc).__name__}: {exc}",
                        "a function f(config, eos, rng) returning an SPHState or an ICGrid", "see docs/ic.md") from None
    finally:
        sys.path.remove(str(folder))
    if not isinstance(made, (SPHState, ICGrid)):
        raise UserError(where, f"the user IC '{spec}' returned {type(made).__name__}",
                        "an SPHState (SPH particles) or an ICGrid (a lattice)")
    if isinstance(made, SPHState):
        if len(made) == 0:
            raise UserError(where, f"{spec} returned no SPH particle", "initial conditions with fluid",
                            "check the function's output")
        columns = {"positions": made.pos, "flow": made.u, "entropies": made.nu}
        for name, values in columns.items():
            if not np.all(np.isfinite(values)):
                raise UserError(where, f"the user IC '{spec}' returned {name} that are not finite",
                                "finite positions, flow and entropies of its SPH particles")
        if np.any(made.nu < 0):
            raise UserError(where, f"the user IC '{spec}' returned a negative entropy",
                            "SPH particles with entropy >= 0")
    return made


def preflight(config: Any) -> None:
    """Checks that need no computation, made by ``spherio check`` and before a run builds anything (an EOS table may
    take seconds): the file icomode 00 / 04 reads is named; the Glauber generator (icomode 03) has a cross-section
    at ecms (:data:`.glauber_nuclei.SQRT_S_RANGE`)."""
    from .glauber_nuclei import SQRT_S_RANGE

    mode = int(config.ic.icomode)
    if int(config.run.ibugflg) in (9, 11):  # the preset's own IC
        return
    if mode == 0:
        _ico_path(config, "the .ico file")
    if mode == 4:
        trento_event(config, int(config.run.nfull) - 1)  # the set holds an initial state for every full event
    ecms, (lo, hi) = float(config.collision.ecms), SQRT_S_RANGE
    if mode == 3 and not lo <= ecms <= hi:
        raise UserError(_at(config, "ecms"), f"ecms {ecms:g} GeV is outside {lo:g}-{hi:g} GeV, where the Glauber "
                        "generator's inelastic nucleon-nucleon cross-section is parametrised",
                        f"ecms in {lo:g}-{hi:g} GeV for icomode 03", "or an IC from a file (icomode 00, 04)")


def trento_event(config: Any, index: int) -> tuple[str, str | None]:
    """The TRENTo initial state full event ``index`` reads (icomode 04): the file and dataset of entry
    ``trentofirst + index`` of the event set ``fname ico`` names; a UserError at the statement when the set is
    shorter."""
    from .trento import event_set

    source = _ico_path(config, "a TRENTo event or event set")
    events = event_set(source)
    k = int(config.ic.trentofirst) + int(index)
    if k >= len(events):
        first = int(config.ic.trentofirst)
        raise UserError(_at(config, "ico"), f"full event {index} reads TRENTo initial state {k} (trentofirst "
                        f"{first} + {index}), and '{source}' holds {len(events)}",
                        f"an event set of at least {first + int(config.run.nfull)} initial states for nfull "
                        f"{int(config.run.nfull)} (trentofirst {first})",
                        "lower nfull or trentofirst, or generate more TRENTo events; for more samplings of one "
                        "event raise nfreeze")
    return events[k]


def grid_for(config: Any, eos: Any, rng: np.random.Generator, ic: ICGrid | None = None,
             index: int = 0) -> ICGrid | SPHState:
    """Full event ``index``'s IC as the configuration asks (module docstring): a lattice, or particles for
    icomode 02."""
    from . import generators
    from .ico import read_ico
    from .trento import read_trento

    mode = int(config.ic.icomode)
    if int(config.run.ibugflg) in (9, 11):  # the preset's Gaussian-like IC
        return generators.gaussian_grid(tau0=config.ic.tempoico, **_lattice(config))
    if mode == 0:
        return read_ico(_ico_path(config, "the .ico file"))
    if mode == 1:
        if not isinstance(ic, ICGrid):
            raise UserError(_at(config, "icomode"), "icomode 01 takes the IC handed over in memory, and none was",
                            "spherio_cli.run(config, out, ic=ICGrid(...))", "or read a file: icomode 00")
        return ic
    if mode == 2:
        return _user(config, eos, rng)
    if mode == 3:
        return generators.glauber_grid_from_config(config, rng)
    if mode == 4:
        file, name = trento_event(config, index)
        return read_trento(file, grid_max=config.ic.gridmax, grid_step=config.ic.gridstep, tau0=config.ic.tempoico,
                           norm=config.ic.trentonorm / config.ic.tempoico, event=name)
    if mode == 5:
        lat = _lattice(config)
        if lat["nz"] > 1 and lat["zmin"] >= lat["zmax"]:
            lat["zmin"], lat["zmax"] = -1.0, 1.0
        return generators.gubser_grid(config.ic.tempoico, **lat)
    if mode == 6:
        return generators.bjorken_slab(tau0=config.ic.tempoico, **_lattice(config))
    raise UserError(_at(config, "icomode"), f"icomode {mode:02d} is not known", "00 to 06")


def initial_state(config: Any, eos: Any, rng: np.random.Generator, ic: ICGrid | None = None,
                  index: int = 0) -> Initial:
    """config() / latt() / setin() for full event ``index`` (module docstring)."""
    from ..numerics.sph import resolution_warning
    from .boost import settrinimode
    from .lattice import to_particles
    from .rfactor import rfactorprint, rfactorset

    made = grid_for(config, eos, rng, ic, index)
    hydro = config.hydro
    dim = int(hydro.idimension)
    if isinstance(made, SPHState):
        empty = made.take(np.zeros(0, dtype=np.int64))
        state = settrinimode(made, int(config.ic.itrinimode))
        return Initial(state, empty, None, [f"config_override: {len(state)} SPH particles from "
                                            f"{config.ic.userico} at tau0 = {state.tau:g} fm/c"],
                       {"tau0": state.tau, "n_sph": len(state)})
    grid = made
    factor = rfactorset(engy=config.collision.ecms, b=grid.bminim if grid.bminim == grid.bmaxim else None,
                        tau0=grid.tau0, ibugflg=int(config.run.ibugflg))
    try:
        # R = 1 skips the s -> e -> R e -> s round trip of an entropy grid (the same particles, 5x faster)
        fluid, aside, report = to_particles(grid, eos, tempfinal=hydro.tempfinal,
                                            rfactor=None if factor.is_unit else factor, hxy=hydro.hxy,
                                            het=hydro.het, dim=dim)
    except ValueError as exc:  # a lattice that does not fit the run (a 3D IC for idimension 2, ...)
        raise UserError(_at(config, "idimension"), str(exc), "an IC of the run's dimension",
                        "set idimension to the IC's, or nzico") from None
    if len(fluid) == 0:
        mode = int(config.ic.icomode)
        where = Position(str(_ico_path(config, "the IC file"))) if mode in (0, 4) else _at(config, "icomode")
        raise UserError(where, f"the initial conditions have no fluid: none of the {grid.nx * grid.ny * grid.nz} "
                        f"lattice sites is hotter than tempfinal {hydro.tempfinal:g} GeV at tau0 "
                        f"{grid.tau0:g} fm/c ({len(aside)} particles colder)",
                        "an IC with matter above tempfinal",
                        "check the IC's normalisation (glbnorm, the file's entropy or energy) and tempoico")
    fluid = settrinimode(fluid, int(config.ic.itrinimode))
    lines = report.lines()
    coarse = resolution_warning(hydro.hxy, grid.spacing[:2], (grid.nx, grid.ny)) \
        if int(config.ic.icomode) in (0, 4) else None  # a generated lattice is the option file's: config() says so
    if coarse:
        lines.append(f"  WARNING: {coarse}")
    # one count: n_sph and entropy are those of every SPH particle the hydro evolves (the aside ones included; the
    # hydro's S), n_aside and entropy_aside the part colder than tempfinal at their lattice site
    attrs: dict[str, object] = {"tau0": grid.tau0, "n_sph": len(fluid) + len(aside), "n_aside": len(aside),
                                "entropy": report.entropy + report.entropy_aside, "entropy_aside": report.entropy_aside,
                                "energy": report.energy + report.energy_aside}
    for key in ("b", "npart", "ncoll", "eps2", "eps3"):
        if key in grid.meta:
            attrs[key] = grid.meta[key]
    if {"b", "npart", "ncoll", "eps2"} <= set(attrs):
        lines.insert(0, f"Glauber: b = {attrs['b']:.4g} fm, N_part = {attrs['npart']}, N_coll = {attrs['ncoll']}, "
                        f"eps2 = {attrs['eps2']:.4f}")
    elif "b" in attrs:
        lines.insert(0, f"b = {attrs['b']:.4g} fm" + (f", N_part = {attrs['npart']}" if "npart" in attrs else ""))
    return Initial(fluid, aside, grid, lines, attrs, rfactorprint(factor))
