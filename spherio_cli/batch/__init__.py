"""The batch layer: the nfull loop of aamain() on one core, on many, on a Dask cluster or as a shard of a job array.

``run_events(config, context, stages, out, result)`` computes the full events of a run with the executor the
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
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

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


def _identity_matches(found: dict[str, object], config: object) -> str:
    """'' when spherio.h5's root attributes belong to this run, else what differs."""
    import json

    mine = json.loads(config.to_json())  # type: ignore[attr-defined]
    theirs = json.loads(str(found["configuration"]))
    for key in ("nfull", "seed"):
        mine.pop(key, None)
        theirs.pop(key, None)
    if found["option_file"] != "\n".join(config.texts.values()):  # type: ignore[attr-defined]
        return "another option file"
    if mine != theirs:
        diff = sorted(k for k in set(mine) | set(theirs) if mine.get(k) != theirs.get(k))
        return f"other settings ({', '.join(diff[:5])})"
    if int(config.run.seed) not in (-1, int(found["seed"])):  # type: ignore[attr-defined]
        return f"another seed ({found['seed']})"
    return ""


def prepare(config: object, out: Path, batch: Batch) -> tuple[object, bool]:
    """Before anything is written: (the config with the run's seed, whether OUT/spherio.h5 holds this run to
    resume). A file of another run is a UserError unless ``--fresh``; a seed of -1 takes the resumed run's, or is
    drawn."""
    from ..errors import Position, UserError
    from ..output.hdf5 import run_identity

    path = out / "spherio.h5"
    found = None if batch.fresh else run_identity(path)
    if found is not None:
        why = _identity_matches(found, config)
        if why:
            raise UserError(Position(str(path)), f"the output folder holds another run ({why})",
                            "an output folder of this run (to resume it) or a new one",
                            "choose another -o OUT, or add --fresh to start over")
        if int(config.run.seed) == -1:  # type: ignore[attr-defined]
            config = config.replace("the run being resumed", seed=int(found["seed"]))  # type: ignore
        return config, True
    if int(config.run.seed) == -1:  # type: ignore[attr-defined]
        import secrets

        config = config.replace("drawn from the system", seed=secrets.randbits(63))  # type: ignore[attr-defined]
    return config, False


def open_output(config: object, out: Path, resume: bool, partial: bool = False) -> tuple[object, dict[int, str]]:
    """The run's spherio.h5, new or resumed, and its finished events (a resumed run that is not ``partial``
    recomputes the events an --allow-partial run left ``partial``)."""
    from .. import __version__
    from ..output.hdf5 import RunFile

    text = "\n".join(config.texts.values())  # type: ignore[attr-defined]
    runfile = RunFile(out / "spherio.h5", __version__, text, config.to_json(), int(config.run.seed),  # type: ignore
                      resume=resume, source=str(config.source), keep_partial=partial)  # type: ignore[attr-defined]
    return runfile, (runfile.finished() if resume else {})


def replay(res: object, runfile: object, xell: object, partial: bool = False) -> None:
    """Write one computed event: its groups, then its status (last: ``partial`` instead of ``ok`` when the run
    stopped before a stage not built, --allow-partial), then its hadron list."""
    group = f"events/{res.index:06d}"  # type: ignore[attr-defined]
    runfile.event(res.index)  # type: ignore[attr-defined]
    for name, arrays, attrs in res.record.groups:  # type: ignore[attr-defined]
        runfile.write(name, arrays, attrs)  # type: ignore[attr-defined]
    if res.status == "failed":  # type: ignore[attr-defined]
        runfile.finish_event(group, "failed", diagnostic=res.diagnostic, **res.attrs)  # type: ignore
    else:
        runfile.finish_event(group, "partial" if partial else "ok", **res.attrs)  # type: ignore[attr-defined]
    if xell is not None:
        for freeze, hadrons, attrs in res.record.hadrons:  # type: ignore[attr-defined]
            xell.add(res.index, freeze, hadrons, {**res.attrs, **attrs})  # type: ignore[attr-defined]


def replay_hadrons(path: Path, index: int, xell: object) -> None:
    """The hadron list of an event already in spherio.h5 (resume, merge), from its hadron tables."""
    from ..output.hdf5 import read_hadrons
    from ..state import HadronList

    for freeze, arrays, attrs in read_hadrons(path, index):
        hadrons = HadronList(arrays["pdg"], arrays["x"], arrays["p"], arrays["mass"], arrays["source"],
                             arrays["parent"], arrays["decayed"])
        xell.add(index, freeze, hadrons, attrs)  # type: ignore[attr-defined]


def run_events(config: object, context: dict[str, object], stages: list[str], out: Path, result: object) -> None:
    """The events of the run (or of its shard) into OUT/spherio.h5 (module docstring)."""
    batch: Batch = context.get("batch") or Batch()  # type: ignore[assignment]
    partial = bool(context.get("partial"))
    runfile, finished = open_output(config, out, bool(context.get("resume")), partial)
    mine = batch.indices(int(config.run.nfull))  # type: ignore[attr-defined]
    todo = [i for i in mine if i not in finished]
    if finished:
        done = [i for i in mine if i in finished]
        log.info("resuming: %d of the %d events of this run are in spherio.h5 already (%d failed); %d to compute",
                 len(done), len(mine), sum(finished[i] == "failed" for i in done), len(todo))
        result.events_done += sum(finished[i] != "failed" for i in done)  # type: ignore[attr-defined]
        result.events_failed += sum(finished[i] == "failed" for i in done)  # type: ignore[attr-defined]
        xell = context.get("xell")
        if xell is not None:
            for i in sorted(done):
                replay_hadrons(out / "spherio.h5", i, xell)
    stop = Stop()
    previous = _install_signals(stop)
    pending: dict[int, object] = {}
    order = iter(todo)
    next_index = next(order, None)
    bar = _progress(batch, len(todo))
    started = time.perf_counter()
    try:
        with runfile:  # type: ignore[attr-defined]
            for res in _execute(config, context, stages, todo, batch, stop, out):
                _account(res, result)
                pending[res.index] = res
                # spherio.h5 as the events finish; the hadron list in event order (the same file as a serial run)
                while next_index is not None and next_index in pending:
                    replay(pending.pop(next_index), runfile, context.get("xell"), partial)
                    next_index = next(order, None)
                if bar is not None:
                    bar.update(1)
                    bar.set_postfix(failed=result.events_failed)  # type: ignore[attr-defined]
                if _too_many_failed(result):
                    stop.too_many_failed = True
                if stop.signal or stop.too_many_failed:
                    break
            for index in sorted(pending):  # finished out of order before a stop: still written
                replay(pending.pop(index), runfile, context.get("xell"), partial)
    finally:
        if bar is not None:
            bar.close()
        _restore_signals(previous)
    result.seconds_events = time.perf_counter() - started  # type: ignore[attr-defined]
    if stop.signal:
        result.interrupted = stop.signal  # type: ignore[attr-defined]
        log.warning("stopped by signal %d after %d finished events; rerun the same command to resume",
                    stop.signal, result.events_done + result.events_failed)  # type: ignore[attr-defined]
    if stop.too_many_failed:
        result.aborted = True  # type: ignore[attr-defined]
        log.error("stopped: %d of %d events failed, more than %.0f%% (see the diagnostics in ztr.data)",
                  result.events_failed, result.events_done + result.events_failed,  # type: ignore[attr-defined]
                  100 * MAX_FAILED_SHARE)


def _account(res: object, result: object) -> None:
    if res.status == "failed":  # type: ignore[attr-defined]
        result.events_failed += 1  # type: ignore[attr-defined]
        return
    result.events_done += 1  # type: ignore[attr-defined]
    result.n_hadrons += int(res.attrs.get("n_hadrons", 0))  # type: ignore[attr-defined]
    if "dndeta_charged_mid" in res.attrs:  # type: ignore[attr-defined]
        result.dndeta.append(float(res.attrs["dndeta_charged_mid"]))  # type: ignore[attr-defined]


def _too_many_failed(result: object) -> bool:
    failed, done = result.events_failed, result.events_done  # type: ignore[attr-defined]
    total = failed + done
    return total >= MIN_EVENTS_FOR_SHARE and failed > MAX_FAILED_SHARE * total


def _install_signals(stop: Stop) -> dict[int, object]:
    previous: dict[int, object] = {}

    def handler(signum: int, frame: object) -> None:
        if stop.signal:  # a second signal: stop now
            raise KeyboardInterrupt
        stop.signal = signum
        log.warning("signal %d: finishing the event(s) in flight, then stopping (again to stop at once)", signum)

    try:
        for sig in (signal.SIGTERM, signal.SIGINT):
            previous[sig] = signal.signal(sig, handler)
    except ValueError:  # not the main thread: no handlers
        pass
    return previous


def _restore_signals(previous: dict[int, object]) -> None:
    for sig, old in previous.items():
        signal.signal(sig, old)  # type: ignore[arg-type]


def _progress(batch: Batch, total: int) -> object:
    if not batch.progress or total <= 1:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="event", desc="spherio", dynamic_ncols=True, leave=True)


def _execute(config: object, context: dict[str, object], stages: list[str], todo: list[int], batch: Batch,
             stop: Stop, out: Path) -> Iterator[object]:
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
        from ..pipeline import compute_event

        for index in todo:
            yield compute_event(config, context, stages, index)  # type: ignore[arg-type]
            if stop.signal:
                return


def threads_per_worker(workers: int) -> int:
    """numba threads for each of ``workers`` processes: the cores shared out, at least 1."""
    return max(1, (os.cpu_count() or 1) // max(workers, 1))
