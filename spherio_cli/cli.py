"""The ``spherio`` command: click commands only, no physics.

Exit status: 0 success; 2 a mistake in the input (the message names FILE:LINE:COL); 3 the input asks for physics
this build does not have (nothing is computed); 4 the output folder cannot take the output (no space left, a quota,
made read-only: the finished events are kept); 64 + min(n, 63) when n events failed; 128 + the signal that stopped
the batch; 1 an internal error.
"""

from __future__ import annotations

import dataclasses
import functools
import logging
import shlex
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar, cast

import click

from .version import __version__

F = TypeVar("F", bound=Callable[..., Any])

SET_HELP = ("Override a keyword, e.g. --set tempfzout=0.140 or --set xell=on; repeatable. Applied after the "
            "option file; an ibugflg preset still has the last word.")


def _errors_to_exit(func: F) -> F:
    """Turn spherio's deliberate errors into one message on stderr and their exit status: no traceback."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from .errors import Interrupted, SpherioError, interruption, output_error

        def stopped(exc: Interrupted) -> None:
            click.echo(f"spherio: stopped at once by signal {exc.signum}; the finished events are in spherio.h5, the "
                       "one in flight is dropped: rerun the same command to resume", err=True)
            sys.exit(128 + exc.signum)

        try:
            return func(*args, **kwargs)
        except SpherioError as exc:
            click.echo(str(exc), err=True)
            sys.exit(exc.exit_status)
        except Interrupted as exc:
            stopped(exc)
        except Exception as exc:
            second = interruption(exc)  # the second signal, wrapped by a C extension it interrupted
            if second is not None:
                stopped(second)
            # a write the output folder refused (disk full, read-only) where no stage caught it
            error = output_error(exc) if isinstance(exc, OSError) else None
            if error is None:
                _heal_and_rerun(exc)
                raise
            click.echo(str(error), err=True)
            sys.exit(error.exit_status)

    return wrapper  # type: ignore[return-value]


HEALED = "SPHERIO_NUMBA_CACHE_HEALED"
"""Set in the environment of the command that runs again after a damaged numba cache was deleted (once only)."""


def _heal_and_rerun(exc: Exception) -> None:
    """A compiled kernel's numba cache that cannot be loaded (numerics/jit_cache.py): delete its files, warn, and
    run the same command again (once; a resumed run goes on where it stopped). Returns when ``exc`` is not that."""
    import os

    from .numerics.jit_cache import damaged_entries

    files = damaged_entries(exc)
    if not files or os.environ.get(HEALED):
        return
    for path in files:
        path.unlink(missing_ok=True)
    click.echo(f"spherio: warning: the numba cache of a compiled kernel could not be loaded "
               f"({type(exc).__name__}: {exc}); removed {', '.join(p.name for p in files)} and running the command "
               "again (the kernel is compiled afresh)", err=True)
    os.environ[HEALED] = "1"
    sys.stdout.flush()
    sys.stderr.flush()
    os.execv(sys.executable, list(sys.orig_argv))


def _console_logging(quiet: bool) -> None:
    """The console shows warnings and errors of the ``spherio`` logger; everything goes to ztr.data."""
    logger = logging.getLogger("spherio")
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("spherio: %(levelname)s: %(message)s"))
    handler.setLevel(logging.ERROR if quiet else logging.WARNING)
    handler.addFilter(lambda record: getattr(record, "console", True))  # records meant for ztr.data only
    logger.addHandler(handler)
    logger.propagate = False


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "-V", "--version", prog_name="spherio")
def main() -> None:
    """spherio: SPheRIO entropy-SPH hydrodynamics for relativistic heavy-ion collisions.

    Driven by NEXUS-style option files (see optns/auau.optns and docs/options.md).
    """
    from .numerics.jit_cache import without_numba_extensions

    without_numba_extensions()  # 0.5 s of imports spherio's kernels do not need


@main.command()
@click.argument("optns", metavar="FILE.optns")
@click.option("-o", "--output", "out", metavar="OUT", help="Output folder [default: the option file's name, "
              "without .optns, in the working directory].")
@click.option("--set", "overrides", multiple=True, metavar="KEY=VALUE", help=SET_HELP)
@click.option("-q", "--quiet", is_flag=True, help="Print only errors.")
@click.option("--events", type=click.IntRange(1, None), metavar="N", help="Full events to compute (overrides nfull).")
@click.option("--centrality", metavar="A-B", help="A centrality class in percent (e.g. 0-5): sets bminim and bmaxim "
              "from the collision system's table (docs/cluster.md).")
@click.option("--workers", type=click.IntRange(1, None), default=1, show_default=True, metavar="N",
              help="Worker processes for the events (numba threads per worker: cores / N).")
@click.option("--scheduler", metavar="ADDRESS", help="Send the events to a running Dask cluster (tcp://host:8786).")
@click.option("--shard", metavar="K/N", help="Compute the K-th of N shares of the events into OUT-shardK-of-N "
              "(job arrays; 'auto' reads SLURM/LSF/PBS array variables, see docs/cluster.md).")
@click.option("--fresh", is_flag=True, help="Start over in an output folder that holds an earlier run (default: "
              "resume it after its last finished event).")
@click.option("--allow-partial", is_flag=True, help="For development: a job that asks for a stage not built runs "
              "the stages before it (events marked 'partial') instead of stopping with exit status 3.")
@_errors_to_exit
def run(optns: str, out: str | None, overrides: tuple[str, ...], quiet: bool, events: int | None,
        centrality: str | None, workers: int, scheduler: str | None, shard: str | None, fresh: bool,
        allow_partial: bool) -> None:
    """Run the job of an option file: writes OUT/ztr.data, then the outputs of each event. Rerunning the same
    command resumes after the last finished event. A job that asks for physics this build does not have stops
    before computing anything, with exit status 3 (see 'spherio check')."""
    from .batch import Batch
    from .batch import run as run_job
    from .batch.shards import folder as shard_folder
    from .batch.shards import parse as parse_shard
    from .errors import OptionsError, Position
    from .options.config import load
    from .options.reader import file_kind

    config = load(optns, overrides)
    if events is not None:
        config = config.replace("--events", nfull=events)
    if centrality is not None:
        from .options.centrality import window

        lo, hi = window(centrality, int(config.collision.maproj), int(config.collision.matarg))
        config = config.replace(f"--centrality {centrality}", bminim=lo, bmaxim=hi)
    if out is not None and not out.strip():
        raise OptionsError(Position("<-o>"), "the output folder name is empty", "-o OUT with a folder name")
    parts = parse_shard(shard)
    folder = shard_folder(Path(out) if out is not None else default_output(Path(optns)), parts)
    batch = Batch(workers=workers, scheduler=scheduler, shard=parts, fresh=fresh,
                  progress=not quiet and sys.stderr.isatty(), allow_partial=allow_partial)
    kind = file_kind(folder)
    if kind not in ("folder", "missing"):
        problem = "is a file" if kind in ("file", "special") else f"cannot be used: {kind}"
        raise OptionsError(Position(f"<output folder {folder}>"), f"'{folder}' {problem}", "an output folder",
                           "name another one with -o OUT")
    _console_logging(quiet)
    command = " ".join(shlex.quote(a) for a in ["spherio", *sys.argv[1:]])
    result = run_job(config, folder, command=command, batch=batch)
    config = result.config
    if not quiet:
        wrote = f"{folder / 'ztr.data'}" + (f" and {folder / 'spherio.h5'}" if result.events_done else "")
        click.echo(f"spherio: read {config.source} (ibugflg {config.run.ibugflg:02d}, nfull {config.run.nfull} "
                   f"x nfreeze {config.run.nfreeze}); wrote {wrote}")
        if result.stopped_before is not None:
            stage = result.stopped_before.name
            here = [f.name for f in result.not_built if f.stage == stage]
            done = (f"{result.events_done} full events computed up to it, marked 'partial'" if result.events_done
                    else "No event was computed")
            click.echo(f"spherio: --allow-partial: stopped before the stage '{stage}', not built yet for "
                       f"{'; '.join(here)}. {done} ({len(result.not_built)} features not built yet in all: see "
                       f"'spherio check {optns}').")
        if result.events_failed:
            click.echo(f"spherio: {result.events_failed} of {config.run.nfull} full events failed (see ztr.data)")
        if result.aborted:
            click.echo("spherio: stopped: too many events failed (see ztr.data)")
        if result.interrupted:
            click.echo(f"spherio: stopped by signal {result.interrupted}; rerun the same command to resume")
        if result.dndeta:
            import numpy as np

            d = np.asarray(result.dndeta)
            err = f" +- {d.std(ddof=1) / np.sqrt(d.size):.1f}" if d.size > 1 else ""
            click.echo(f"spherio: {result.events_done} full events x {config.run.nfreeze} Monte Carlo freeze-outs, "
                       f"{result.n_hadrons} hadrons; dN_ch/deta at |eta| < 0.5: {d.mean():.1f}{err} per event; "
                       f"{result.seconds:.1f} s")
    if result.interrupted:
        sys.exit(128 + int(result.interrupted))
    if result.events_failed:
        sys.exit(EXIT_FAILED + min(result.events_failed, 63))


EXIT_FAILED = 64
"""``spherio run`` exits with 64 + min(failed events, 63) when events failed (numerical failures: diagnostics in
ztr.data), 128 + the signal when a signal stopped it, 2 for bad input, 3 for physics spherio does not provide."""


@main.command()
@click.argument("sources", nargs=-1, required=True, metavar="OUT...")
@click.option("-o", "--output", "target", required=True, metavar="ALL", help="The merged output folder.")
@click.option("--allow-missing", is_flag=True, help="Merge even when events of the run are in none of the sources.")
@_errors_to_exit
def merge(sources: tuple[str, ...], target: str, allow_missing: bool) -> None:
    """Join the output folders of one run (its --shard K/N shares, or partial runs) into one; folders of different
    option files, settings or seeds are refused, and so are a target that holds another run and missing shards."""
    from .batch.merge import merge as do_merge

    out, events = do_merge(list(sources), target, allow_missing)
    click.echo(f"spherio: merged {len(sources)} folders into {out} ({len(events)} events)")


EXAMPLES = {
    "auau": (("auau.optns",), "Au+Au at 200 GeV, 0-6%: the default job (Monte Carlo Glauber IC, 3+1D, ieos 02)"),
    "auau-ico": (("auau-ico.optns", "auau-glauber.ico"), "the same collision from an .ico file (icomode 00), 2+1D"),
    "auau-visc": (("auau-visc.optns",), "the same collision with shear viscosity eta/s = 0.08, 2+1D (docs/viscous.md)"),
    "pbpb2760": (("pbpb2760.optns",), "Pb+Pb at 2.76 TeV, 0-5%: the LHC companion of auau (docs/calibration.md)"),
    "conformal_eos": (("conformal_eos.py",), "a user EOS for set ieos 99 (set usereos conformal_eos:ConformalEOS)"),
}
"""The example option files shipped with spherio (spherio_cli/optns/, also the repository's optns/): name -> (the
files it writes, what it is)."""


@main.command()
@click.argument("name", required=False, metavar="[NAME]")
@click.option("-o", "--output", "folder", default="optns", show_default=True, metavar="FOLDER",
              help="The folder to write the example into.")
@click.option("--force", is_flag=True, help="Overwrite files that exist.")
@_errors_to_exit
def example(name: str | None, folder: str, force: bool) -> None:
    """Write an example option file (and the files it reads) into FOLDER; without NAME, list the examples."""
    from importlib.resources import files

    from .errors import Position, UserError
    from .output.atomic import writable_folder, write_text

    if name is None:
        for key, (names, title) in EXAMPLES.items():
            click.echo(f"{key:14s} {title} ({', '.join(names)})")
        return
    if name not in EXAMPLES:
        raise UserError(Position(f"<spherio example {name}>"), f"there is no example '{name}'",
                        f"one of {', '.join(EXAMPLES)}", "spherio example (without a name) lists them")
    target = writable_folder(folder, Position(f"<spherio example -o {folder}>"), "-o FOLDER")
    names = EXAMPLES[name][0]
    existing = [n for n in names if (target / n).exists()]
    if existing and not force:
        raise UserError(Position(str(target / existing[0])), f"'{target / existing[0]}' exists",
                        "a folder without these files", "add --force to overwrite them, or choose -o FOLDER")
    source = files("spherio_cli") / "optns"
    for n in names:  # all text files (the .ico format is text)
        write_text(target / n, (source / n).read_text(encoding="utf-8"))
        click.echo(f"spherio: wrote {target / n}")


@main.command()
@_errors_to_exit
def warmup() -> None:
    """Compile and cache spherio's kernels once, before the first run: tiny versions of the example jobs in a
    temporary folder (about a minute the first time after an installation, seconds once cached)."""
    import time

    from .warmup import JOBS, bytecode
    from .warmup import warmup as run_warmup

    t0 = time.perf_counter()
    written = bytecode()
    click.echo(f"spherio warmup: the package's bytecode {'is written' if written else 'could not all be written'} "
               f"({time.perf_counter() - t0:.1f} s)", err=True)
    click.echo(f"spherio warmup: compiling the kernels of {len(JOBS)} example jobs (once per installation)", err=True)
    run_warmup(lambda name, seconds: click.echo(f"  {name}: {seconds:.1f} s", err=True))
    click.echo(f"spherio warmup: done in {time.perf_counter() - t0:.1f} s; later runs load the compiled kernels",
               err=True)


def default_output(optns: Path) -> Path:
    """The output folder when -o is not given: the option file's name without its extension, in the working
    directory (``auau.optns`` -> ``auau``; a name without extension gets ``.out``)."""
    stem = Path(optns.name).stem
    return Path(stem if stem != optns.name else f"{stem}.out")


@main.command()
@click.argument("optns", metavar="FILE.optns")
@click.option("--set", "overrides", multiple=True, metavar="KEY=VALUE", help=SET_HELP)
@click.option("--dump", metavar="FILE", help="Write the resolved options as an option file that runs to the same "
              "result: every keyword at its value, with where it came from ('-': to stdout, in place of the listing).")
@_errors_to_exit
def check(optns: str, overrides: tuple[str, ...], dump: str | None) -> None:
    """Validate an option file and print the resolved parameters, as modeprint() does, then what the job asks of
    each stage. Exit status 3 when it asks for physics this build does not have ('spherio run' would refuse it)."""
    from .options.config import load
    from .plan import BUILT, UNSUPPORTED, requests

    config = load(optns, overrides)
    _check_inputs(config)
    if config.eos.ieos == 99:  # user code: check that it loads and passes the user-EOS checks
        from .eos import build

        build(config)
    listing = dump != "-"  # with --dump -, stdout holds the option file alone
    if dump == "-":
        click.echo(config.option_file())
    elif dump is not None:
        from .errors import Position, UserError
        from .output.atomic import write_text

        try:
            write_text(dump, config.option_file())
        except OSError as exc:
            raise UserError(Position("<--dump>"), f"cannot write '{dump}': {exc.strerror or exc}",
                            "a file in an existing folder you can write") from None
    if listing:
        click.echo(config.modeprint())
    for warning in config.warnings:
        click.echo(f"warning: {warning}", err=True)
    click.echo("\nrequested physics (stage: feature):", err=not listing)
    missing = 0
    for feature in requests(config):
        state = "ok" if feature.name in BUILT.get(feature.stage, ()) else (
            "not provided" if feature in UNSUPPORTED else "not built yet")
        missing += state != "ok"
        click.echo(f"  [{state}] {feature}", err=not listing)
    if missing:
        click.echo(f"spherio: the job asks for {missing} feature{'s' * (missing > 1)} this build does not have: "
                   "'spherio run' stops with exit status 3 before computing anything", err=True)
        sys.exit(3)


def _check_inputs(config: Any) -> None:
    """``spherio check`` reads the files the run would read, with the run's readers and errors: the hadron table of
    'fname hadrons', the freeze-out table of 'read fzoutTable' (no IC stage then), else the run's pre-build checks
    of the IC (``preflight``: the file named, ecms for the Glauber generator) and the .ico file or TRENTo event of
    icomode 00 / 04."""
    if config.emission.hadrons is not None:
        from .pipeline import hadron_table

        hadron_table(config)
    if config.freezeout.read_fzouttable:
        from .output.fzout import read_fzout

        read_fzout(config.freezeout.fzout)
        return
    from .ic.build import grid_for, preflight

    preflight(config)
    if int(config.ic.icomode) in (0, 4):
        import numpy as np

        grid_for(config, None, np.random.default_rng(0))


@main.group()
def eos() -> None:
    """The equations of state (set ieos N): tables and plots."""


def _eos_from(optns: str | None, ieos: int | None, overrides: tuple[str, ...]) -> Any:
    from .eos import build
    from .options.config import load, loads

    extra = (*overrides, f"ieos={ieos}") if ieos is not None else overrides
    config = load(optns, extra) if optns else loads("", "<eos>", ".", extra)
    for warning in config.warnings:
        click.echo(f"warning: {warning}", err=True)
    return build(config)


_EOS_OPTIONS = [
    click.argument("optns", metavar="[FILE.optns]", required=False),
    click.option("--ieos", type=int, help="The EOS number (default: the option file's, or 02)."),
    click.option("--set", "overrides", multiple=True, metavar="KEY=VALUE", help="Override a keyword (bagconst=0.235)."),
]


def _eos_options(func: F) -> F:
    for decorate in reversed(_EOS_OPTIONS):
        func = decorate(func)
    return func


@eos.command()
@_eos_options
@click.option("--rows", default=24, show_default=True, type=click.IntRange(2, 10_000), help="Number of rows.")
@_errors_to_exit
def show(optns: str | None, ieos: int | None, overrides: tuple[str, ...], rows: int) -> None:
    """Print T, e, P, s, c_s^2 and the phase on a grid of entropy densities."""
    from .analysis.eos import table

    click.echo(table(_eos_from(optns, ieos, overrides), rows))


@eos.command()
@_eos_options
@click.option("-o", "--output", "out", required=True, metavar="FILE.png", help="The picture to write.")
@_errors_to_exit
def plot(optns: str | None, ieos: int | None, overrides: tuple[str, ...], out: str) -> None:
    """Draw P/T^4, e/T^4, s/T^3 and c_s^2 against T."""
    from .analysis.eos import plot as draw

    click.echo(f"spherio: wrote {draw(_eos_from(optns, ieos, overrides), out)}")


@main.group()
def ic() -> None:
    """Initial conditions: generate one event's lattice IC as an .ico file."""


@ic.command()
@click.argument("optns", metavar="FILE.optns")
@click.option("-o", "--output", "out", required=True, metavar="FILE.ico", help="The .ico file to write.")
@click.option("--set", "overrides", multiple=True, metavar="KEY=VALUE", help=SET_HELP)
@click.option("--event", default=0, show_default=True, type=click.IntRange(0, None),
              help="Which full event (its random numbers: the option file's seed and this index).")
@_errors_to_exit
def generate(optns: str, out: str, overrides: tuple[str, ...], event: int) -> None:
    """Write the IC the option file's icomode makes (03 Glauber, 05 Gubser, 06 Bjorken slab, the Gaussian of
    ibugflg 09/11, or a TRENTo event: 04) as an .ico file, entropy converted to energy density with its EOS."""
    from .eos import build
    from .errors import OptionsError, Position
    from .ic import ICGrid, write_ico
    from .ic.build import grid_for
    from .ic.generators import entropy_to_energy
    from .options.config import load
    from .pipeline import event_rng

    config = load(optns, overrides)
    if int(config.ic.icomode) in (0, 1, 2) and int(config.run.ibugflg) not in (9, 11):
        raise OptionsError(config.settings["icomode"].where or Position(config.source),
                           f"icomode {int(config.ic.icomode):02d} does not generate an IC",
                           "a generator: icomode 03 (Glauber), 04 (TRENTo), 05 (Gubser), 06 (Bjorken slab)",
                           "--set icomode=03")
    seed = int(config.run.seed)
    if seed == -1:
        import secrets

        seed = secrets.randbits(63)
        click.echo(f"spherio: seed {seed} drawn from the system", err=True)
    eos = build(config)
    grid = grid_for(config, eos, event_rng(seed, event), index=event)
    assert isinstance(grid, ICGrid)
    col = config.collision  # the header's collision system where the IC's source has none (TRENTo, Gubser, ...)
    system: dict[str, Any] = {"laproj": int(col.laproj), "maproj": int(col.maproj), "latarg": int(col.latarg),
                              "matarg": int(col.matarg), "engy": float(col.ecms)}
    grid = dataclasses.replace(grid, **{k: v for k, v in system.items() if not getattr(grid, k)})
    if grid.kind == "entropy":
        grid = entropy_to_energy(grid, eos)
    try:
        path = write_ico(grid, out)
    except OSError as exc:
        raise OptionsError(Position(f"<-o {out}>"), f"cannot write '{out}': {exc.strerror or exc}",
                           "a file in a folder you can write", "name another one with -o") from None
    click.echo(f"spherio: wrote {path} ({grid.nx} x {grid.ny} x {grid.nz} sites, tau0 = {grid.tau0:g} fm/c)")


@eos.command("build")
@_eos_options
@click.option("-o", "--output", "out", default="eos_tables", show_default=True, metavar="FOLDER",
              help="The folder to write the 13 files into (created if needed).")
@_errors_to_exit
def build_tables(optns: str | None, ieos: int | None, overrides: tuple[str, ...], out: str) -> None:
    """Write SPheRIO's 13 EOS data files (bdy-*.dat, eos-*.dat, mix-*.dat, stabl*.dat) for ieos 00-03."""
    from .eos import build as build_eos
    from .eos.tablebuild import build, check_supported, prepare_folder
    from .options.config import load, loads

    extra = (*overrides, f"ieos={ieos}") if ieos is not None else overrides
    config = load(optns, extra) if optns else loads("", "<eos>", ".", extra)
    for warning in config.warnings:
        click.echo(f"warning: {warning}", err=True)
    check_supported(config.eos.ieos)  # before the EOS is built (ieos 07/08 take seconds)
    folder = prepare_folder(out)
    paths = build(build_eos(config), folder)
    click.echo(f"spherio: wrote {len(paths)} EOS files (ieos {config.eos.ieos:02d}) into {folder}")


class _PlotGroup(click.Group):
    """``spherio plot OUT`` is ``spherio plot all OUT``: every picture the run's outputs allow."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        if args and args[0] not in self.commands and not args[0].startswith("-"):
            args = ["all", *args]
        return super().parse_args(ctx, args)


@main.group("plot", cls=_PlotGroup)
def plot_group() -> None:
    """Pictures of a run's results, read from OUT/spherio.h5."""


@plot_group.command("surface")
@click.argument("out", metavar="OUT")
@click.option("--event", default=0, show_default=True, type=click.IntRange(0, None),
              help="Which full event (0-based).")
@click.option("-o", "--output", "picture", metavar="FILE.png", help="The picture to write (.png, .pdf, ...) "
              "[default: OUT/surface-eventNNNNNN.png].")
@_errors_to_exit
def plot_surface(out: str, event: int, picture: str | None) -> None:
    """Draw the freeze-out surface of an event: tau against x (|y| < 0.5 fm, |eta_s| < 0.5 in 3+1D) and tau
    against r, coloured by the transverse flow u_T, marked by how each element froze out.

    OUT is the output folder of 'spherio run' (or its spherio.h5 itself)."""
    from .analysis.plots import ETA_CUT, SLAB
    from .analysis.plots import plot_surface as draw
    from .output.hdf5 import read_surface

    given = Path(out)
    h5 = given if given.is_file() else given / "spherio.h5"
    surface = read_surface(h5, event)
    target = Path(picture) if picture is not None else h5.parent / f"surface-event{event:06d}.png"
    path = draw(surface, target, title=f"{h5.parent.name or h5.parent} event {event}", slab=SLAB, eta_cut=ETA_CUT)
    click.echo(f"spherio: wrote {path} (event {event}, {len(surface)} freeze-out elements)")


@plot_group.command("spectra")
@click.argument("out", metavar="OUT")
@click.option("--event", default=0, show_default=True, type=click.IntRange(0, None),
              help="Which full event (0-based).")
@click.option("-o", "--output", "picture", metavar="FILE.png", help="The picture to write (.png, .pdf, ...) "
              "[default: OUT/spectra-eventNNNNNN.png].")
@_errors_to_exit
def plot_spectra(out: str, event: int, picture: str | None) -> None:
    """Draw an event's pT spectra of pi, K, p at |y| < 0.5 and its dN/deta of charged hadrons (averaged over its
    Monte Carlo freeze-outs). OUT is the output folder of 'spherio run' (or its spherio.h5 itself)."""
    from .analysis.plots import plot_spectra as draw
    from .emission.observables import IDENTIFIED
    from .output.hdf5 import read_event_group

    given = Path(out)
    h5 = given if given.is_file() else given / "spherio.h5"
    names = ("pt_edges", "eta_edges", "dndeta_charged", "dndeta_charged_err",
             *(f"spectrum_{k}" for k in IDENTIFIED))
    arrays, attrs, _ = read_event_group(h5, event, "observables", "observables", "emission", names)
    target = Path(picture) if picture is not None else h5.parent / f"spectra-event{event:06d}.png"
    path = draw(arrays, target, title=f"{h5.parent.name or h5.parent} event {event} "
                f"({int(cast(int, attrs.get('nsamplings', 0)))} Monte Carlo freeze-outs)")
    click.echo(f"spherio: wrote {path} (event {event})")


@plot_group.command("all")
@click.argument("out", metavar="OUT")
@click.option("--event", default=0, show_default=True, type=click.IntRange(0, None),
              help="Which full event (0-based).")
@click.option("--format", "fmt", default="png", show_default=True, type=click.Choice(["png", "pdf"]),
              help="Picture format.")
@_errors_to_exit
def plot_all(out: str, event: int, fmt: str) -> None:
    """Draw what the run's outputs allow into OUT/plots/: the temperature at the itrobmode instants (and the inverse
    Reynolds numbers of a viscous run), the freeze-out
    surface, the spectra, the flow harmonics v_n(pT) (after 'spherio analyze') and the HBT radii (switch ihbt on).
    'spherio plot OUT' does the same."""
    from .analysis import plots
    from .output.hdf5 import event_subgroups, read_event_group, read_snapshots, read_surface

    given = Path(out)
    h5 = given if given.is_file() else given / "spherio.h5"
    read_event_group(h5, event, "ic", "initial state", "IC", ())  # the file and the event exist (else exit 2)
    folder = h5.parent / "plots"
    folder.mkdir(exist_ok=True)
    groups = event_subgroups(h5, event)
    name = f"{h5.parent.name or h5.parent} event {event}"
    written: list[Path] = []
    snaps = read_snapshots(h5, event)
    if snaps:
        written.append(plots.plot_temperature(snaps, folder / f"temperature-event{event:06d}.{fmt}", name))
        if plots.viscous_snapshots(snaps):
            written.append(plots.plot_stresses(snaps, folder / f"stresses-event{event:06d}.{fmt}", name))
    if "freezeout" in groups:
        written.append(plots.plot_surface(read_surface(h5, event), folder / f"surface-event{event:06d}.{fmt}",
                                          title=name))
    if "observables" in groups:
        from .emission.observables import IDENTIFIED

        names = ("pt_edges", "eta_edges", "dndeta_charged", "dndeta_charged_err",
                 *(f"spectrum_{k}" for k in IDENTIFIED))
        arrays, _, _ = read_event_group(h5, event, "observables", "observables", "emission", names)
        written.append(plots.plot_spectra(arrays, folder / f"spectra-event{event:06d}.{fmt}", name))
    for extra in plots.EXTRA_PLOTS:
        written.extend(extra(h5, event, folder, fmt, name))
    if not written:
        click.echo(f"spherio: nothing to draw for event {event} of {h5} (no snapshots, surface or hadrons)")
        return
    for path in written:
        click.echo(f"spherio: wrote {path}")


@main.command("analyze")
@click.argument("out", metavar="OUT")
@click.option("--centrality-classes", "classes", metavar="A-B,C-D,...",
              help="Centrality classes in percent, e.g. 0-10,10-20,20-40 [default: one class with all events].")
@click.option("--centrality", "how", type=click.Choice(["glauber", "rank", "table", "percentile"]),
              default="glauber", show_default=True, help="An event's centrality from b: the share of the Glauber "
              "cross-section of the run's system below b, the rank of b among the run's events ('percentile' is "
              "its old name), or the manual's b table (docs/analysis.md).")
@click.option("--samplings", type=click.Choice(["merge", "sampling"]), default="merge", show_default=True,
              help="Merge the nfreeze samplings of a full event into one event for the flow, or treat each "
              "as an event.")
@click.option("--errors", type=click.Choice(["jackknife", "bootstrap"]), default="jackknife", show_default=True,
              help="Statistical errors: resampling over full events.")
@click.option("-o", "--output", "target", metavar="FOLDER", help="Where analysis.h5 and analysis/*.csv go "
              "[default: OUT].")
@_errors_to_exit
def analyze_command(out: str, classes: str | None, how: str, samplings: str, errors: str,
                    target: str | None) -> None:
    """Flow (v2, v3, v4 {2}, {4}, EP), spectra, dN/deta, dN/dy and <pT> of a run's OUT/spherio.h5, per centrality
    class, into OUT/analysis.h5 and OUT/analysis/*.csv (docs/analysis.md)."""
    from .analysis.analyze import analyze

    summary = analyze(out, classes, centrality=how, samplings=samplings, errors=errors, output=target)
    click.echo(f"spherio analyze: {summary['n_events']} events -> {summary['output']}/analysis.h5, analysis/*.csv")
    for c in cast(list, summary["classes"]):
        flows = ", ".join(f"v{n}{{2}} = {c[f'v{n}{{2}}'][0]:.4f} +- {c[f'v{n}{{2}}'][1]:.4f}" for n in (2, 3))
        click.echo(f"  {c['label']}: {c['n_events']} events, {flows}")


@main.command("compare")
@click.argument("outs", nargs=-1, required=True, metavar="OUT...")
@click.option("-o", "--output", "target", metavar="FOLDER", help="Where compare.csv and the pictures go "
              "[default: OUT/compare].")
@click.option("--centrality", metavar="A-B", help="The run's centrality class in percent, for events without an "
              "impact parameter (an IC read from a file) [default: from each event's b].")
@click.option("--no-plots", is_flag=True, help="Write the table only.")
@_errors_to_exit
def compare_command(outs: tuple[str, ...], target: str | None, centrality: str | None, no_plots: bool) -> None:
    """Compare a run's hadrons with the published data of its collision system (PHOBOS, PHENIX, STAR at RHIC;
    ALICE at the LHC; docs/compare.md): model, data, error and pull per point, into OUT/compare/compare.csv, with
    one overlay picture per data table. Several runs of one system (e.g. one per centrality class) are compared
    together (into the first one's OUT/compare unless -o says otherwise)."""
    from .analysis.compare import compare

    result = compare(list(outs), target, centrality=centrality, plots=not no_plots)
    windows = ", ".join(f"{lo:.1f}-{hi:.1f}%" for lo, hi in result.windows)
    click.echo(f"spherio compare: {result.n_events} events, centrality {windows}, "
               f"{len(result.points)} points of {len(result.tables)} tables")
    for line in result.lines():
        click.echo("  " + line)
    for line in result.skipped:
        click.echo(f"  not compared: {line}")
    if result.points:
        pulls = [abs(p.pull) for p in result.points]
        click.echo(f"  |pull| < 1: {sum(x < 1 for x in pulls)}, < 2: {sum(x < 2 for x in pulls)} "
                   f"of {len(pulls)} points")
    for f in result.files:
        click.echo(f"spherio: wrote {f}")
