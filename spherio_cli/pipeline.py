"""spherio(): one full event of the code, the manual's blocks in order (spherio() of the manual; the nfull loop of
aamain() and the run around it are the batch layer's, ``batch.run``).

The manual's blocks run in this order for each full event: EOS tables (loadeos), initial conditions (config,
latt, setin), hydrodynamic evolution with the freeze-out beside it (solvediff + lssf), hadron emission
(setevg, evgen) ``nfreeze`` times, and HBT (evghbt) when asked for.

Each block is a *stage*; what a job asks of each stage and what is built, and the exit 3 before anything runs,
are :mod:`spherio_cli.plan`'s.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

import numpy as np

from . import eos as eos_block
from .errors import SpherioError
from .options.config import Config
from .plan import requests

if TYPE_CHECKING:
    from .emission.observables import Observables
    from .eos.base import EOS
    from .freezeout.lssf import Lssf
    from .hadrons.species import SpeciesTable
    from .hbt.fit import HBTResult
    from .hydro.stage import Evolution
    from .ic.build import Initial
    from .ic.grid import ICGrid
    from .output.xell import ListWriter
    from .state import FreezeoutSurface, HadronList

log = logging.getLogger("spherio")

T = TypeVar("T")


@dataclass
class RunContext:
    """What the stages of one run share, built once per run (``batch.run``) or once per worker process
    (``batch.worker``). The set-up stage loadeos fills ``eos``; the emission loads ``species`` on first use."""

    out: Path | None = None  # the output folder (the hbt tables go beside spherio.h5)
    ic_arrays: ICGrid | None = None  # icomode 01: the initial conditions handed over in memory
    resume: bool = False  # the run resumes an earlier one in the same folder
    partial: bool = False  # --allow-partial: the events stop before a stage that is not built
    step_progress: bool = False  # one long event in this process: the hydro shows a bar of its steps
    per_event: list[str] = field(default_factory=list)  # the per-event stages of the run, in order
    eos: EOS | None = None
    species: SpeciesTable | None = None
    xell: ListWriter | None = None  # switch xell on: the run's hadron list


@dataclass
class EventProducts:
    """What the stages of one full event hand on, in stage order (None: that stage has not run in this event)."""

    ic: Initial | None = None  # config/latt/setin: the SPH particles at tau0 and those kept aside
    lssf: Lssf | None = None  # the freeze-out hook that ran beside solvediff()
    hydro: Evolution | None = None  # solvediff(): its result, log and snapshots
    freezeout: FreezeoutSurface | None = None
    hadrons: list[HadronList] = field(default_factory=list)  # per Monte Carlo freeze-out, as idecaymode keeps them
    observables: Observables | None = None
    hbt: HBTResult | None = None


def required(value: T | None, what: str) -> T:
    """``value``, which an earlier stage must have made (a stage run out of order is a bug, not a user error)."""
    if value is None:
        raise RuntimeError(f"pipeline: {what} is needed here and no earlier stage made it")
    return value


def load_eos(config: Config, context: RunContext) -> None:
    """The EOS stage: loadeos() and its checks into ztr.data."""
    eos = eos_block.build(config)
    for line in eos.checks():
        log.info("loadeos: %s", line)
    context.eos = eos


def build_ic(config: Config, context: RunContext, event: Event) -> None:
    """The IC stage of one full event: config(), latt(), setin() (ic/build.py), into the event's products and the
    event's group of spherio.h5."""
    from .ic.build import initial_state

    made = initial_state(config, required(context.eos, "the EOS"), event.rng, ic=context.ic_arrays, index=event.index)
    event.products.ic = made
    for line in made.report + (made.rfactor if event.index == 0 else []):
        log.info("event %d: setin: %s", event.index, line)
    if event.record is not None:
        st = made.state
        event.record.write(f"{event.group}/ic", made.arrays(), {"tau": st.tau, "n_sph": len(st) + len(made.aside),
                                                                 "n_aside": len(made.aside)})
        event.attrs.update(made.attrs)


def run_hydro(config: Config, context: RunContext, event: Event) -> None:
    """The hydro stage of one full event: solvediff() (hydro/stage.py) on the IC's SPH particles, its step log,
    final state and itrobmode snapshots into the event's group of spherio.h5."""
    from .hydro.stage import evolve_event

    out = context.out
    made = required(event.products.ic, "the initial state")
    # the particles the IC kept aside (colder than tempfinal) go in too: solvediff() takes them out of the EOM at
    # once, and the freeze-out records them on the initial surface
    state = made.state.join(made.aside) if len(made.aside) else made.state
    hook = None
    if "freezeout" in context.per_event and not config.freezeout.read_fzouttable:
        from .freezeout.stage import hook_for

        b = made.attrs.get("b")
        hook, line = hook_for(config, state, event.rng, float(b) if isinstance(b, (int, float)) else None,
                              required(context.eos, "the EOS").kernel())
        log.info("event %d: %s", event.index, line)
        event.products.lssf = hook
    progress = context.step_progress  # one long event in this process: a bar of its steps
    evo = evolve_event(config, required(context.eos, "the EOS"), state, out,
                       f"event{event.index:06d}", hook=hook, progress=progress)
    event.products.hydro = evo
    lg = evo.result.log
    log.info("event %d: solvediff: %d SPH particles at tau0 = %.4g fm = %d in the EOM + %d colder than tempfinal "
             "by their SPH density (out of the EOM at once; recorded on the initial surface)", event.index,
             len(state), lg.tau[0], lg.n_eom[0], len(state) - lg.n_eom[0])
    log.info("event %d: solvediff: %d steps, tau %.4g -> %.4g fm (%s); S %.10e -> %.10e; E + E_z + E_out %.6e -> "
             "%.6e GeV; %.2f s", event.index, len(lg.tau) - 1, lg.tau[0], lg.tau[-1], evo.result.reason,
             lg.entropy[0], lg.entropy[-1], lg.total(0), lg.total(), evo.seconds)
    for w in evo.result.warnings:
        log.warning("event %d: solvediff: %s", event.index, w)
    if event.record is not None:
        event.record.write(f"{event.group}/hydro", evo.arrays(), evo.attrs())
        for k, (tau, snap) in enumerate(evo.snapshots):
            event.record.write(f"{event.group}/evolution/{k:04d}", {}, {"tau": tau})
            for name, arrays in snap.items():
                event.record.write(f"{event.group}/evolution/{k:04d}/{name}", arrays)


def run_freezeout(config: Config, context: RunContext, event: Event) -> None:
    """The freeze-out stage of one full event: the surface lssf() built beside the hydro (or the fzout table that
    ``read fzoutTable`` names), into the event's products, spherio.h5 ``/events/N/freezeout`` and, with ``write
    fzoutTable``, the fzout file."""
    from .freezeout.stage import summary, surface_attrs, surface_of
    from .output import fzout

    fo = config.freezeout
    hook = event.products.lssf
    if fo.read_fzouttable:
        surface = fzout.read_fzout(fzout_path(config, event.index, reading=True))
    else:
        surface = surface_of(required(hook, "the lssf hook"), required(event.products.hydro, "the hydro").result.levels)
    event.products.freezeout = surface
    log.info("event %d: lssf: %s", event.index, summary(surface))
    if hook is not None and hook.fallbacks:
        log.info("event %d: lssf: %d crossings by linear interpolation (the three-point quadratic had no root in "
                 "the step)", event.index, hook.fallbacks)
    if hook is not None:  # the checks that can fail (freezeout/stage.py)
        from .freezeout.stage import surface_checks

        attrs, lines = surface_checks(surface, hook, required(event.products.hydro, "the hydro").result.log,
                                      config, required(context.eos, "the EOS"))
        event.attrs.update(attrs)
        for line in lines:
            log.info("event %d: lssf: %s", event.index, line)
    if fo.write_fzouttable and not fo.read_fzouttable:
        from .version import __version__

        path = fzout_path(config, event.index)
        fzout.write_fzout(path, surface, [f"spherio {__version__}", f"option file {config.source}",
                                          f"seed {config.run.seed}, full event {event.index}"])
        log.info("event %d: wrote the freeze-out table %s", event.index, path)
    if event.record is not None:
        event.record.write(f"{event.group}/freezeout", surface.arrays(), surface_attrs(surface, hook))


def fzout_path(config: Config, index: int, reading: bool = False) -> Path:
    """The fzout file of full event ``index``: ``fname fzout FILE`` itself for event 0, FILE with ``-NNNNNN``
    before its suffix for the others (one table per full event)."""
    base = Path(config.freezeout.fzout)
    if index == 0:
        return base
    return base.with_name(f"{base.stem}-{index:06d}{base.suffix}")


EMISSION_BYTES_PER_HADRON = 400
"""An upper bound of the memory one sampled (primordial) hadron takes until its event is written: its rows in the
hadron tables, its decay products, its record for the hadron list (measured: 290 bytes per primordial hadron with
the decays and the list)."""
EMISSION_MEMORY_SHARE = 0.5
"""An event whose emission would hold more than this share of the machine's memory fails before it samples."""


def emission_fits(expected: float, nfreeze: int) -> None:
    """A :class:`NumericalError` (the event fails with it as its diagnostic) when ``nfreeze`` samples of ``expected``
    hadrons each would hold more than :data:`EMISSION_MEMORY_SHARE` of the machine's memory: a runaway (an
    initial state normalised far too high) must not take the machine's memory for minutes before it is seen."""
    from .errors import NumericalError
    from .options.validation import physical_memory

    need = expected * nfreeze * EMISSION_BYTES_PER_HADRON
    memory = physical_memory()
    if memory and need > EMISSION_MEMORY_SHARE * memory:
        raise NumericalError(f"evgen: the emission would hold about {expected * nfreeze:.3g} hadrons ({nfreeze} "
                             f"Monte Carlo freeze-outs of {expected:.3g}): {need / 1e9:.1f} GB, more than "
                             f"{EMISSION_MEMORY_SHARE:.0%} of this machine's memory ({memory / 1e9:.1f} GB); lower "
                             "nfreeze, or check the normalisation of the initial conditions")


def run_emission(config: Config, context: RunContext, event: Event) -> None:
    """The hadron emission of one full event (setevg once, then evgen and the resonance decays ``nfreeze`` times
    from the same surface: the manual's inner loop), into spherio.h5 ``/events/N/hadrons/FFF`` (the hadrons that
    ``idecaymode`` asks for), the xell list, and the event's observables (``/events/N/observables``)."""
    from .emission.chemistry import describe, sources
    from .emission.decays import decay_all
    from .emission.evgen import evgen
    from .emission.observables import Observables
    from .emission.setevg import Yields, setevg
    from .state import HadronList

    if context.species is None:
        context.species = hadron_table(config)
    species = context.species
    surface = required(event.products.freezeout, "the freeze-out surface")
    em = config.emission
    window = float(em.ywindow)
    # the hadron gas of the EOS at the surface: the excluded volume of ieos 01/02 (setfac(); 0 for point hadrons)
    v = float(getattr(context.eos, "v", 0.0) or 0.0)
    # elements that left the fluid above tempfzout (continuous emission, isolated particles, the end at taumax):
    # their hadrons carry their entropy (setevg's "not in the hadronic phase" correction; 1 where the EOS is the
    # sampled hadron gas)
    t_hadronic = float(surface.tempfzout) * (1.0 + 1e-9)
    # the chemical freeze-out: which species come from the chemical freeze-out points, which have their yields fixed
    # there (emission/chemistry.py)
    fo = config.freezeout
    parts = sources(surface, species, int(fo.iquimmode) if fo.quimfz else None, v=v,
                    neutral=bool(getattr(context.eos, "neutral", False)), t_hadronic=t_hadronic, widths=bool(em.widths))
    plan = [(p.surface, setevg(p.surface, species, ywindow=window, v=v, t_hadronic=t_hadronic, rows=p.rows,
                               pce=p.pce, bulkdf=int(em.bulkdf), widths=bool(em.widths))) for p in parts]
    for _, y in plan:
        if y.bulk is not None:
            log.info("event %d: setevg: %s", event.index, y.bulk.line())
    emission_fits(float(sum(y.total.sum() for _, y in plan)), int(config.run.nfreeze))
    if fo.quimfz:
        log.info("event %d: chemical freeze-out: %s", event.index,
                 describe(parts, [y for _, y in plan], species))
    anisotropic = bool(fo.emcontinua) and int(fo.idecomode) == 2  # continuous emission's momenta (evgen, step d)
    mode = int(em.idecaymode)
    finals = []
    n_out = 0
    counts: dict[str, int] = {}

    def sampled(s: FreezeoutSurface, y: Yields) -> HadronList:
        got: dict[str, int] = {}
        out = evgen(s, species, y, event.rng, window, stats=got, anisotropic=anisotropic)
        for key, n in got.items():
            counts[key] = counts.get(key, 0) + n
        return out

    for f in range(int(config.run.nfreeze)):
        primordial = HadronList.concatenate([sampled(s, y) for s, y in plan])
        full = decay_all(primordial, species, event.rng) if mode != 0 else primordial
        final = full.final
        kept = {0: primordial, 1: final, 2: full}[mode]
        finals.append(final)
        event.products.hadrons.append(kept)
        n_out += len(kept)
        attrs: dict[str, object] = {"freeze": f, "n_primordial": len(primordial), "n_final": len(finals[-1]),
                                    "idecaymode": mode}
        if event.record is not None:
            event.record.write(f"{event.group}/hadrons/{f:03d}", kept.arrays(), attrs)
        if event.record is not None and config.emission.xell:
            event.record.hadrons.append((f, kept, attrs))
    obs = Observables.of(finals, species, window if surface.dim == 2 else None)
    event.products.observables = obs
    event.attrs["n_hadrons"] = n_out
    event.attrs["dndeta_charged_mid"] = obs.mid["charged dN/deta |eta|<0.5"]
    log.info("event %d: evgen: %d Monte Carlo freeze-outs, %d hadrons written (%s); %s", event.index,
             int(config.run.nfreeze), n_out, ("primordial", "final", "primordial and final")[mode], obs.line())
    if counts.get("deltaf_candidates"):  # the viscous surface's delta f (evgen step e)
        share = counts["deltaf_clipped"] / counts["deltaf_candidates"]
        event.attrs["deltaf_clipped_share"] = share
        log.info("event %d: evgen: viscous delta f on %d momentum candidates, %.2f%% of them with 1 + delta f/f0 "
                 "outside [0, 2], clipped", event.index, counts["deltaf_candidates"], 100.0 * share)
    if event.record is not None:
        event.record.write(f"{event.group}/observables", obs.arrays(), obs.attrs())


def run_hbt(config: Config, context: RunContext, event: Event) -> None:
    """The HBT block of one full event (``switch ihbt on``; evghbt, corr, fndk, raplist): two-pion correlations
    and Gaussian radii against K_T from the freeze-out surface, into spherio.h5 ``/events/N/hbt`` and the text table
    OUT/hbt/eventNNNNNN.dat."""
    from .hbt import evghbt
    from .output.atomic import write_text

    surface = required(event.products.freezeout, "the freeze-out surface")
    bulk = None
    if surface.bulkfz.any():  # the viscous emission function: the bulk correction of the whole hadron gas
        from .hadrons.bulk import bulk_correction, element_mu

        if context.species is None:
            context.species = hadron_table(config)
        bulk = bulk_correction(surface, context.species, int(config.emission.bulkdf),
                               element_mu(surface, context.species, np.zeros(len(surface))))
        log.info("event %d: evghbt: %s", event.index, bulk.line())
    result = evghbt(surface, bulk=bulk)
    event.products.hbt = result
    a = result.arrays()
    log.info("event %d: evghbt: K_T %s GeV: R_out %s, R_side %s, R_long %s fm", event.index,
             " ".join(f"{k:.2f}" for k in a["kt"]), " ".join(f"{r:.2f}" for r in a["r_out"]),
             " ".join(f"{r:.2f}" for r in a["r_side"]), " ".join(f"{r:.2f}" for r in a["r_long"]))
    if event.record is not None:
        event.record.write(f"{event.group}/hbt", a, result.attributes())
    out = context.out
    if out is not None:
        (out / "hbt").mkdir(exist_ok=True)
        write_text(out / "hbt" / f"event{event.index:06d}.dat", result.table())


def open_xell(config: Config, out: Path, context: RunContext) -> None:
    """The hadron list of ``switch xell on`` in the format ``ifzlistfmt`` selects: one file for the run in OUT."""
    from .output.xell import FILENAMES, WRITERS

    code = int(config.emission.ifzlistfmt)
    from .version import __version__

    meta = {"spherio_version": __version__, "option_file": str(config.source),
            "seed": int(config.run.seed), "nfull": int(config.run.nfull), "nfreeze": int(config.run.nfreeze)}
    context.xell = WRITERS[code](out / FILENAMES[code], meta)
    log.info("xellwrite: the hadron list goes to %s (ifzlistfmt %02d)", out / FILENAMES[code], code)


RUNNERS = {"eos": load_eos}
"""Set-up stage name -> the function that runs it once per run, ``(config, context)``; it leaves its products in
``context``."""

EVENT_RUNNERS = {"ic": build_ic, "hydro": run_hydro, "freezeout": run_freezeout, "emission": run_emission,
                 "hbt": run_hbt}
"""Per-event stage name -> the function that runs it for each full event, ``(config, context, event)``."""


@dataclass
class Recorder:
    """What a full event writes, kept until the event is finished: groups of spherio.h5 ``(group, arrays, attrs)``
    and the hadron lists of its Monte Carlo freeze-outs ``(freeze, HadronList, attrs)``. The process that owns the
    output files replays it (``batch.replay``), the same whether the event ran there, in a worker process or on a
    Dask worker, so an event's output never depends on where it ran and a failed event writes nothing but its
    status and diagnostic."""

    groups: list[tuple[str, dict[str, np.ndarray], dict[str, object]]] = field(default_factory=list)
    hadrons: list[tuple[int, HadronList, dict[str, object]]] = field(default_factory=list)

    def write(self, group: str, arrays: dict[str, np.ndarray], attrs: Mapping[str, object] | None = None) -> None:
        self.groups.append((group, arrays, dict(attrs or {})))


@dataclass
class Event:
    """One full event: its index, random numbers (SeedSequence(seed, spawn_key=(index,))), products and output."""

    index: int
    rng: np.random.Generator
    record: Recorder | None = None
    products: EventProducts = field(default_factory=EventProducts)
    attrs: dict[str, object] = field(default_factory=dict)

    @property
    def group(self) -> str:
        return f"events/{self.index:06d}"


def event_rng(seed: int, index: int) -> np.random.Generator:
    """The random numbers of full event ``index``: independent of the number of events, workers and order."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))


def set_up(config: Config, context: RunContext, runnable: list[str]) -> list[str]:
    """The once-per-run part of aamain(): the IC's and the tftable's checks, the set-up stages (loadeos) into
    ``context``, and the hadron-list writer of ``switch xell on``; returns the per-event stages, in order."""
    asked = {f.stage for f in requests(config)}
    if "ic" in runnable and "ic" in asked:
        from .ic.build import preflight

        _guarded("ic", preflight, config)
    if {"emission", "hbt"} & set(runnable) & asked:
        _guarded("emission", load_hadrons, config, context)
    if "freezeout" in runnable and config.freezeout.tftable is not None and config.run.ibugflg in (20, 21):
        from .freezeout.settemp import read_tftable

        _guarded("freezeout", read_tftable, config.freezeout.tftable)
    for name in runnable:
        if name in RUNNERS and name in asked:
            _guarded(name, RUNNERS[name], config, context)
    per_event = [n for n in runnable if n in EVENT_RUNNERS and n in asked]
    context.per_event = per_event
    if "emission" in per_event and config.emission.xell:
        open_xell(config, required(context.out, "the output folder"), context)
    return per_event


def hadron_table(config: Config) -> SpeciesTable:
    """pdtable(): the species table of the run, ``fname hadrons`` (spherio's, MUSIC's and iSS's format, or SMASH's
    hadron list: :func:`~spherio_cli.hadrons.species.load_species`), else the packaged one. With a table of the
    user's and ``ifzlistfmt 02``, every hadron of it must have a NEXUS/EPOS id: checked here, before anything is
    computed, as a UserError at the statement."""
    from .errors import Position, UserError
    from .hadrons.species import load_species

    path = config.emission.hadrons
    table = load_species(path)
    if path is not None and config.emission.xell and int(config.emission.ifzlistfmt) == 2:
        from .output.xell.ids import UnknownId, name, nexus_id

        for code in table.pdg[table.hadron].tolist():
            try:
                nexus_id(int(code))
            except UnknownId:
                where = config.settings["hadrons"].where or Position(config.source)
                raise UserError(where, f"{table.names[table.index(code)]} (PDG {code}, {name(code)}) of the hadron "
                                f"table {path} has no NEXUS/EPOS id, which ifzlistfmt 02 writes",
                                "a table whose hadrons EPOS's idtrafo knows",
                                "ifzlistfmt 05 (OSCAR, PDG codes), 01 or 04, which write any PDG code") from None
    return table


def load_hadrons(config: Config, context: RunContext) -> None:
    """The set-up of the emission: the run's species table into ``context.species`` (:func:`hadron_table`), read
    before the EOS is built so that a malformed table stops the run at once."""
    context.species = hadron_table(config)
    if config.emission.hadrons is not None:
        t = context.species
        log.info("pdtable: %d species (%d hadrons), %d decay channels from %s", len(t), int(t.hadron.sum()),
                 len(t.branching), t.source)


def _guarded(name: str, runner: Callable[..., object], *args: object) -> None:
    try:
        runner(*args)
    except SpherioError as exc:  # into ztr.data too, then to the caller
        log.error("stage '%s' failed: %s", name, exc, extra={"console": False})
        raise


@dataclass
class EventResult:
    """What computing one full event gives back to the process that writes the outputs: status ``ok`` or
    ``failed`` (with the numerical ``diagnostic``), the event's attributes, its :class:`Recorder`, the log records
    it made (replayed into ztr.data when it ran elsewhere) and its wall time [s]."""

    index: int
    status: str
    attrs: dict[str, object]
    record: Recorder
    diagnostic: str = ""
    logs: list = field(default_factory=list)
    seconds: float = 0.0


def compute_event(config: Config, context: RunContext, stages: list[str], index: int) -> EventResult:
    """One full event through the per-event ``stages``, its random numbers from (seed, index) alone. A numerical
    failure fails the event (its diagnostic in the result; nothing else of it is kept); other errors propagate."""
    import time

    from .errors import NumericalError

    started = time.perf_counter()
    record = Recorder()
    event = Event(index, event_rng(int(config.run.seed), index), record)
    try:
        for name in stages:
            _guarded(name, EVENT_RUNNERS[name], config, context, event)
    except NumericalError as exc:
        log.error("event %d failed: %s", index, exc)
        return EventResult(index, "failed", event.attrs, Recorder(), str(exc), seconds=time.perf_counter() - started)
    return EventResult(index, "ok", event.attrs, record, seconds=time.perf_counter() - started)
