"""The batch layer: the nfull loop of aamain() on one core, on many, on a Dask cluster or as a shard of a job array.

``run(config, out)`` is one run of the code (spherio() of the manual): ztr.data, the checks of what the job asks
for (``plan.plan``), the set-up stages (``pipeline.set_up``), then the full events. ``run_events(config,
context, stages, out, result, batch)`` computes the full events of a run with the executor the
run-time options choose (``Batch``: ``--workers N``, ``--scheduler ADDRESS``, ``--shard K/N``; kept apart from the
physics in the option file) and writes each into OUT/spherio.h5 as it finishes:

- **Reproducible**: event k's random numbers come from SeedSequence(seed, spawn_key=(k,)) alone, and an event's
  output is recorded while it runs and replayed here (``pipeline.Recorder``), so event k is the same, byte for byte
  in every dataset, whether it ran alone, in a pool of workers, on Dask, in shard 3 of 10, or after a resume.
- **Executors**: ``serial`` (here, live log), ``processes`` (``--workers N``: spawned worker processes, numba threads
  per worker = cores // N so the machine is not oversubscribed, at most 2N events in flight; each worker builds the
  EOS once), ``dask`` (``--scheduler ADDRESS``: events submitted to a running dask.distributed cluster, results
  streamed back as they finish). A worker's log records come back with its event and go into ztr.data.
- **Resume**: each finished event is in spherio.h5 (flushed) before the next is written. Rerunning the same command
  finds the file, checks that it holds the same run (option file text, configuration but nfull, seed), drops the
  groups a killed run left without a status, and computes the events that are not there; the hadron list of
  ``switch xell on`` is rebuilt from the file's hadron tables, so it too equals an uninterrupted run's. ``--fresh``
  starts over.
- **Signals**: SIGTERM and SIGINT stop the batch after the event in flight (serial) or after the events in flight
  (workers; nothing half-written), with a message; the exit status is 128 + the signal.
- **Failures**: a numerical failure fails its event (status ``failed`` and the diagnostic in spherio.h5 and
  ztr.data) and the batch goes on; it stops when more than ``MAX_FAILED_SHARE`` of the events done so far failed
  (after at least ``MIN_EVENTS_FOR_SHARE``). The exit status says how many failed (cli: 64 + min(failed, 63)).
- **Progress**: one bar for the batch (done, failed, rate, time left; tqdm), quiet under ``--quiet`` and when the
  output is not a terminal.
"""

from __future__ import annotations

import logging
import os
import signal
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .. import pipeline
from ..errors import Interrupted, OutputError, Position, writing
from ..options.config import Config
from ..options.presets import Feature
from ..output.atomic import remove_stale_parts, reserve, writable_folder
from ..output.lock import OutputLock
from ..output.ztr import Ztr
from ..pipeline import EventResult
from ..plan import STAGES, Stage, plan

if TYPE_CHECKING:
    from tqdm import tqdm

    from ..ic.grid import ICGrid
    from ..output.hdf5 import RunFile
    from ..output.xell import ListWriter

log = logging.getLogger("spherio")

MAX_FAILED_SHARE = 0.25
"""The batch stops when more than this share of the events done so far failed ..."""
MIN_EVENTS_FOR_SHARE = 4
"""... once at least this many are done (a single failed event of three does not stop a batch)."""


@dataclass(frozen=True)
class Batch:
    """Run-time options of the batch (not physics): worker processes, a Dask scheduler address, the shard (K, N)
    (1-based K), whether to start over, whether to show progress, and whether a job that asks for a stage not built
    runs the stages before it (``allow_partial``, for development: events marked ``partial``)."""

    workers: int = 1
    scheduler: str | None = None
    shard: tuple[int, int] = (1, 1)
    fresh: bool = False
    progress: bool = False
    allow_partial: bool = False

    def indices(self, nfull: int) -> list[int]:
        """The events of this shard: k with k mod N = K - 1."""
        k, n = self.shard
        return [i for i in range(nfull) if i % n == k - 1]


@dataclass
class Stop:
    """Why the batch stopped early: a signal number, or too many failures."""

    signal: int = 0
    too_many_failed: bool = False


@dataclass
class RunResult:
    """What :func:`run` did: the output folder, events finished and failed, and the stage it stopped before."""

    out: Path
    config: Config
    events_done: int = 0
    events_failed: int = 0
    stopped_before: Stage | None = None
    not_built: list[Feature] = field(default_factory=list)
    n_hadrons: int = 0  # hadrons written, all events
    dndeta: list[float] = field(default_factory=list)  # dN_ch/deta at |eta| < 0.5 per event
    seconds: float = 0.0
    seconds_events: float = 0.0
    interrupted: int = 0  # the signal that stopped the batch
    aborted: bool = False  # stopped: too many events failed

    @property
    def complete(self) -> bool:
        return self.stopped_before is None


def run(config: Config, out: str | Path, command: str = "spherio", ic: ICGrid | None = None,
        batch: Batch | None = None) -> RunResult:
    """Run the job the configuration describes into the folder ``out`` (created if needed).

    Writes ``out/ztr.data`` first (header and modeprint), then runs the built set-up stages once and the built
    per-event stages for each of the ``nfull`` full events, writing ``out/spherio.h5``. ``ic``: the initial
    conditions handed over in memory (``icomode 01``, an :class:`~spherio_cli.ic.ICGrid`); ``batch``: the run-time
    options (workers, shard, resume, ...). Raises :class:`NotAvailableError` when the configuration asks for a
    feature that is not built, before anything is computed.
    """
    started = time.perf_counter()
    batch = batch if batch is not None else Batch()
    folder = writable_folder(out, Position(f"<output folder {out}>"))
    with OutputLock(folder, command, Position(f"<output folder {out}>")) as lock:
        return _run_locked(config, folder, command, ic, batch, lock, started)


def _run_locked(config: Config, folder: Path, command: str, ic: ICGrid | None, batch: Batch, lock: OutputLock,
                started: float) -> RunResult:
    """:func:`run` once the output folder's lock is held."""
    config, resume = prepare(config, folder, batch)
    level = logging.DEBUG if config.run.iprtflg > 0 else logging.INFO
    result = RunResult(out=folder, config=config)
    stale = remove_stale_parts(folder)
    with Ztr(folder, config, command, level=level, append=resume):
        lock.warn()
        if stale:
            log.warning("removed %d partial file%s a killed run left in %s: %s", len(stale), "s" * (len(stale) > 1),
                        folder, ", ".join(stale))
        for warning in config.warnings:
            log.warning(warning)
        log.info("seed %d; %d full events x %d Monte Carlo freeze-outs", config.run.seed, config.run.nfull,
                 config.run.nfreeze)
        runnable, result.not_built = plan(config, batch.allow_partial)
        # one long event in this process: the hydro shows a bar of its steps
        step_progress = batch.progress and batch.workers == 1 and not batch.scheduler and int(config.run.nfull) == 1
        context = pipeline.RunContext(out=folder, ic_arrays=ic, resume=resume, partial=bool(result.not_built),
                                      step_progress=step_progress)
        per_event = pipeline.set_up(config, context, runnable)
        try:
            if per_event:
                run_events(config, context, per_event, folder, result, batch)
        except OutputError as exc:
            log.error("%s", exc, extra={"console": False})  # (the command line says it)
            raise
        finally:
            if context.xell is not None:
                with writing():
                    context.xell.close()
                context.xell = None
        if result.not_built:
            first = next(s for s in STAGES if s.name == result.not_built[0].stage)
            result.stopped_before = first
            done = (f"{result.events_done} full events computed up to it (in spherio.h5)" if result.events_done
                    else "no event was computed")
            log.info("--allow-partial: the run stops before the stage '%s' (%s): it is not built in this version of "
                     "spherio for this job; %s, marked 'partial'", first.name, first.title, done)
            for f in result.not_built:
                log.info("not built yet: %s", f)
        result.seconds = time.perf_counter() - started
    return result


def _identity_matches(found: dict[str, object], config: Config) -> str:
    """'' when spherio.h5's root attributes belong to this run, else what differs."""
    import json

    mine = json.loads(config.to_json())
    theirs = json.loads(str(found["configuration"]))
    for key in ("nfull", "seed"):
        mine.pop(key, None)
        theirs.pop(key, None)
    if found["option_file"] != "\n".join(config.texts.values()):
        return "another option file"
    if mine != theirs:
        diff = sorted(k for k in set(mine) | set(theirs) if mine.get(k) != theirs.get(k))
        return f"other settings ({', '.join(diff[:5])})"
    if int(config.run.seed) not in (-1, int(cast(int, found["seed"]))):
        return f"another seed ({found['seed']})"
    return ""


def output_names() -> list[str]:
    """The files and folders a run (or a merge) writes in OUT: those that must not be links out of it."""
    from ..output.xell import FILENAMES

    return ["spherio.h5", "spherio.h5.part", "ztr.data", "hbt", *FILENAMES.values()]


def prepare(config: Config, out: Path, batch: Batch) -> tuple[Config, bool]:
    """Before anything is written: (the config with the run's seed, whether OUT/spherio.h5 holds this run to
    resume). A file of another run is a UserError unless ``--fresh``; a seed of -1 takes the resumed run's, or is
    drawn."""
    from ..errors import Position, UserError
    from ..output.atomic import refuse_links_out
    from ..output.hdf5 import run_identity

    path = out / "spherio.h5"
    where = Position(str(path))
    refuse_links_out(out, output_names(), where)
    found = None if batch.fresh else run_identity(path)
    if found is None and not batch.fresh and (path.exists() or path.is_symlink()):
        raise UserError(where, "there is a spherio.h5 here that cannot be read as a run's (cut short, or another "
                        "file)", "a spherio.h5 of this run (to resume it) or none",
                        "add --fresh to start over (it is replaced), or choose another -o OUT")
    if found is not None:
        why = _identity_matches(found, config)
        if why:
            raise UserError(Position(str(path)), f"the output folder holds another run ({why})",
                            "an output folder of this run (to resume it) or a new one",
                            "choose another -o OUT, or add --fresh to start over")
        if int(config.run.seed) == -1:
            config = config.replace("the run being resumed", seed=int(cast(int, found["seed"])))
        return config, True
    if int(config.run.seed) == -1:
        import secrets

        config = config.replace("drawn from the system", seed=secrets.randbits(63))
    return config, False


def open_output(config: Config, out: Path, resume: bool, partial: bool = False) -> tuple[RunFile, dict[int, str]]:
    """The run's spherio.h5, new or resumed, and its finished events (a resumed run that is not ``partial``
    recomputes the events an --allow-partial run left ``partial``)."""
    from ..output.hdf5 import RunFile
    from ..version import __version__

    text = "\n".join(config.texts.values())
    runfile = RunFile(out / "spherio.h5", __version__, text, config.to_json(), int(config.run.seed),
                      resume=resume, source=str(config.source), keep_partial=partial)
    return runfile, (runfile.finished() if resume else {})


BYTES_PER_DATASET = 4096
"""An upper bound of HDF5's metadata for one dataset of spherio.h5 (header, chunk index)."""


def event_bytes(res: EventResult, xell: ListWriter | None) -> int:
    """An upper bound of the bytes one computed event adds to OUT: its datasets uncompressed, and its hadrons in
    the hadron list ``xell`` (its format's ``hadron_bytes`` each)."""
    data = sum(np.asarray(a).nbytes + BYTES_PER_DATASET for _, arrays, _ in res.record.groups for a in arrays.values())
    hadrons = sum(len(h) for _, h, _ in res.record.hadrons) if xell is not None else 0
    return data + hadrons * (xell.hadron_bytes if xell is not None else 0)


def replay(res: EventResult, runfile: RunFile, xell: ListWriter | None, partial: bool = False) -> None:
    """Write one computed event: its groups, then its status (last: ``partial`` instead of ``ok`` when the run
    stopped before a stage not built, --allow-partial), then its hadron list.

    Nothing is written unless the folder has room for all of it (``output.atomic.reserve``: an
    :class:`~spherio_cli.errors.OutputError`; the events before stay whole, the hadron list included). A failed
    write of the hadron list is an OutputError too, and the list is dropped (a resumed run rebuilds it)."""
    reserve(Path(runfile.path).parent, event_bytes(res, xell))
    group = f"events/{res.index:06d}"
    runfile.event(res.index)
    for name, arrays, attrs in res.record.groups:
        runfile.write(name, arrays, attrs)
    if res.status == "failed":
        runfile.finish_event(group, "failed", diagnostic=res.diagnostic, **res.attrs)
    else:
        runfile.finish_event(group, "partial" if partial else "ok", **res.attrs)
    if xell is not None:
        with writing():
            try:
                for freeze, hadrons, attrs in res.record.hadrons:
                    xell.add(res.index, freeze, hadrons, {**res.attrs, **attrs})
            except OSError:
                xell.discard()  # its last block may be cut: the resumed run rebuilds the list from spherio.h5
                raise


def replay_hadrons(path: Path, index: int, xell: ListWriter) -> None:
    """The hadron list of an event already in spherio.h5 (resume, merge), from its hadron tables and the event's
    attributes (b, ...: the event header is the one the event was first written with)."""
    from ..output.hdf5 import event_record, read_hadrons
    from ..state import HadronList

    event = event_record(path, index)
    for freeze, arrays, attrs in read_hadrons(path, index):
        hadrons = HadronList(arrays["pdg"], arrays["x"], arrays["p"], arrays["mass"], arrays["source"],
                             arrays["parent"], arrays["decayed"])
        xell.add(index, freeze, hadrons, {**event, **attrs})


def run_events(config: Config, context: pipeline.RunContext, stages: list[str], out: Path, result: RunResult,
               batch: Batch) -> None:
    """The events of the run (or of its shard) into OUT/spherio.h5 (module docstring)."""
    partial = context.partial
    runfile, finished = open_output(config, out, context.resume, partial)
    mine = batch.indices(int(config.run.nfull))
    todo = [i for i in mine if i not in finished]
    if finished:
        done = [i for i in mine if i in finished]
        log.info("resuming: %d of the %d events of this run are in spherio.h5 already (%d failed); %d to compute",
                 len(done), len(mine), sum(finished[i] == "failed" for i in done), len(todo))
        result.events_done += sum(finished[i] != "failed" for i in done)
        result.events_failed += sum(finished[i] == "failed" for i in done)
        xell = context.xell
        if xell is not None:
            for i in sorted(done):
                replay_hadrons(out / "spherio.h5", i, xell)
    stop = Stop()
    previous = _install_signals(stop)
    pending: dict[int, EventResult] = {}
    order = iter(todo)
    next_index = next(order, None)
    bar = _progress(batch, len(todo))
    started = time.perf_counter()
    try:
        with runfile:
            for res in _execute(config, context, stages, todo, batch, stop, out):
                _account(res, result)
                pending[res.index] = res
                # spherio.h5 as the events finish; the hadron list in event order (the same file as a serial run)
                while next_index is not None and next_index in pending:
                    replay(pending.pop(next_index), runfile, context.xell, partial)
                    next_index = next(order, None)
                if bar is not None:
                    bar.update(1)
                    bar.set_postfix(failed=result.events_failed)
                if _too_many_failed(result):
                    stop.too_many_failed = True
                if stop.too_many_failed:
                    break  # (a signal: the executors start no new event and the ones in flight are written)
            for index in sorted(pending):  # finished out of order before a stop: still written
                replay(pending.pop(index), runfile, context.xell, partial)
    finally:
        if bar is not None:
            bar.close()
        _restore_signals(previous, stop)
    result.seconds_events = time.perf_counter() - started
    if stop.signal:
        result.interrupted = stop.signal
        log.warning("stopped by signal %d after %d finished events; rerun the same command to resume",
                    stop.signal, result.events_done + result.events_failed)
    if stop.too_many_failed:
        result.aborted = True
        log.error("stopped: %d of %d events failed, more than %.0f%% (see the diagnostics in ztr.data)",
                  result.events_failed, result.events_done + result.events_failed,
                  100 * MAX_FAILED_SHARE)


def _account(res: EventResult, result: RunResult) -> None:
    if res.status == "failed":
        result.events_failed += 1
        return
    result.events_done += 1
    result.n_hadrons += int(cast(int, res.attrs.get("n_hadrons", 0)))
    if "dndeta_charged_mid" in res.attrs:
        result.dndeta.append(float(cast(float, res.attrs["dndeta_charged_mid"])))


def _too_many_failed(result: RunResult) -> bool:
    failed, done = result.events_failed, result.events_done
    total = failed + done
    return total >= MIN_EVENTS_FOR_SHARE and failed > MAX_FAILED_SHARE * total


def _install_signals(stop: Stop) -> dict[int, Any]:
    previous: dict[int, Any] = {}

    def handler(signum: int, frame: object) -> None:
        if stop.signal:  # a second signal: stop now
            raise Interrupted(signum)
        stop.signal = signum
        log.warning("signal %d: finishing the event(s) in flight, then stopping (again to stop at once)", signum)

    try:
        for sig in (signal.SIGTERM, signal.SIGINT):
            previous[sig] = signal.signal(sig, handler)
    except ValueError:  # not the main thread: no handlers
        pass
    return previous


def _restore_signals(previous: dict[int, Any], stop: Stop) -> None:
    """The handlers from before the batch; after a first signal, one that stops at once (the second signal of a
    run that is finishing up still ends it with its message and exit status)."""

    def at_once(signum: int, frame: object) -> None:
        raise Interrupted(signum)

    for sig, old in previous.items():
        signal.signal(sig, at_once if stop.signal else old)


def _progress(batch: Batch, total: int) -> tqdm | None:
    if not batch.progress or total <= 1:
        return None
    from ..progress import bar

    return bar(total=total, unit="event", desc="spherio", leave=True)


def _execute(config: Config, context: pipeline.RunContext, stages: list[str], todo: list[int], batch: Batch,
             stop: Stop, out: Path) -> Iterator[EventResult]:
    """The computed events, as they finish."""
    if not todo:
        return
    if batch.scheduler:
        from .dask import execute as dask_execute

        yield from dask_execute(config, context, stages, todo, batch, stop, out)
    elif batch.workers > 1:
        from .local import execute as pool_execute

        yield from pool_execute(config, context, stages, todo, batch, stop, out)
    else:
        for index in todo:
            yield pipeline.compute_event(config, context, stages, index)
            if stop.signal:
                return


def stream(finished: Iterable[EventResult], stop: Stop, submit: Callable[[], bool]) -> Iterator[EventResult]:
    """The results of an executor (worker processes, Dask) as they finish: each one's log records into ztr.data
    here, then the result, then a new event submitted in its place unless the batch is stopping (a signal, too many
    failures: the events in flight are still finished and written)."""
    for res in finished:
        for record in res.logs:
            log.handle(record)
        yield res
        if not (stop.signal or stop.too_many_failed):
            submit()


def threads_per_worker(workers: int) -> int:
    """numba threads for each of ``workers`` processes: the cores shared out, at least 1."""
    return max(1, (os.cpu_count() or 1) // max(workers, 1))
