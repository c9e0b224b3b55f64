"""``--scheduler ADDRESS``: full events on a running dask.distributed cluster (a ``dask scheduler`` and its workers,
or a LocalCluster's address), streamed back as they finish.

The workers need spherio installed in the same version (the Config travels pickled; the worker rebuilds the EOS once
per run). Results come back with their log records; at most twice the cluster's thread count of events are in
flight. Each event runs with the numba threads its host can give (its cores over the Dask threads on it).
"""

from __future__ import annotations

import logging
from collections.abc import Iterator
from pathlib import Path

from ..errors import Position, UserError
from ..options.config import Config
from ..pipeline import EventResult, RunContext
from . import Batch, Stop, stream
from .worker import compute

log = logging.getLogger("spherio")


def execute(config: Config, context: RunContext, stages: list[str], todo: list[int], batch: Batch,
            stop: Stop, out: Path) -> Iterator[EventResult]:
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise UserError(Position("<--scheduler>"), "dask.distributed is not installed",
                        "pip install 'spherio[dask]' (or dask[distributed])") from None
    try:
        client = Client(batch.scheduler, timeout="20s")
    except (OSError, TimeoutError) as exc:
        raise UserError(Position(f"<--scheduler {batch.scheduler}>"), f"cannot reach the Dask scheduler: {exc}",
                        "the address of a running scheduler, e.g. tcp://host:8786") from None
    with client:
        nthreads = client.nthreads()
        slots = max(2, 2 * sum(nthreads.values()))
        threads = _numba_threads(client, nthreads)
        log.info("batch: Dask scheduler %s, %d worker thread(s), %d numba thread(s) per event", batch.scheduler,
                 slots // 2, threads)
        queue = iter(todo)
        futures = as_completed()

        def submit() -> bool:
            index = next(queue, None)
            if index is None:
                return False
            futures.add(client.submit(compute, config, stages, index, str(out), context.ic_arrays, threads,
                                      pure=False, key=f"spherio-event-{index}-{id(config)}"))
            return True

        for _ in range(slots):
            if not submit():
                break
        yield from stream((fut.result() for fut in futures), stop, submit)


def _host() -> tuple[str, int]:
    import os
    import socket

    return socket.gethostname(), os.cpu_count() or 1


def _numba_threads(client: object, nthreads: dict[str, int]) -> int:
    """numba threads per event: on each host its cores over the Dask threads of its workers (the smallest share
    of all hosts), at least 1."""
    hosts = client.run(_host)  # type: ignore[attr-defined]
    load: dict[str, int] = {}
    cores: dict[str, int] = {}
    for addr, (host, cpus) in hosts.items():
        load[host] = load.get(host, 0) + int(nthreads.get(addr, 1))
        cores[host] = cpus
    return max(1, min(cores[h] // max(load[h], 1) for h in load)) if load else 1
