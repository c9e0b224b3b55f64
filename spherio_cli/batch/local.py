"""``--workers N``: full events in N spawned worker processes on this machine (concurrent.futures).

Each worker runs with cores // N numba threads (``threads_per_worker``), builds the EOS once, and computes the events
it is given; at most 2N events are in flight, so memory stays bounded; results come back as they finish, with the
worker's log records, which go into ztr.data here. After a stop (signal, too many failures) the events in flight are
finished and written, and no new one is started.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
from collections.abc import Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path

from ..options.config import Config
from ..pipeline import EventResult, RunContext
from . import Batch, Stop, stream, threads_per_worker
from .worker import compute, init

log = logging.getLogger("spherio")


def execute(config: Config, context: RunContext, stages: list[str], todo: list[int], batch: Batch,
            stop: Stop, out: Path) -> Iterator[EventResult]:
    ctx = multiprocessing.get_context("spawn")
    threads = threads_per_worker(batch.workers)
    log.info("batch: %d worker processes, %d numba thread(s) each", batch.workers, threads)
    pool = ProcessPoolExecutor(batch.workers, mp_context=ctx, initializer=init, initargs=(threads, os.getpid()))
    try:
        yield from _events(pool, config, context, stages, todo, batch, stop, out)
    except BaseException:  # a second signal (Interrupted), or a failure here: the workers' events are dropped
        for proc in list(getattr(pool, "_processes", {}).values()):
            proc.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def _events(pool: ProcessPoolExecutor, config: Config, context: RunContext, stages: list[str], todo: list[int],
            batch: Batch, stop: Stop, out: Path) -> Iterator[EventResult]:
    """The results of the pool's events, in the order they finish, at most 2 per worker in flight."""
    queue = iter(todo)
    running: set = set()

    def submit() -> bool:
        index = next(queue, None)
        if index is None:
            return False
        running.add(pool.submit(compute, config, stages, index, str(out), context.ic_arrays))
        return True

    for _ in range(2 * batch.workers):
        if not submit():
            break

    def finished() -> Iterator[EventResult]:
        while running:
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for fut in done:
                running.discard(fut)
                yield fut.result()

    yield from stream(finished(), stop, submit)
