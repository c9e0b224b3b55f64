"""The side of the batch that runs in a worker process or on a Dask worker: one full event from the Config alone.

``compute(config, stages, index, out, ic)`` builds the set-up stages (the EOS) once per process and per run (keyed by
the resolved configuration), runs the event with ``pipeline.compute_event`` and returns its result with the log
records it made, formatted (a LogRecord's arguments may not pickle), for the owner of ztr.data to replay.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..ic.grid import ICGrid
    from ..options.config import Config
    from ..pipeline import EventResult

_CONTEXT: dict[str, object] = {}


class _Collect(logging.Handler):
    def __init__(self) -> None:
        super().__init__(logging.DEBUG)
        self.records: list[logging.LogRecord] = []

    def emit(self, record: logging.LogRecord) -> None:
        copy = logging.makeLogRecord(record.__dict__)
        copy.msg, copy.args, copy.exc_info = record.getMessage(), None, None
        self.records.append(copy)


PARENT_POLL_S = 1.0
"""How often a worker looks whether the process that started it is still there [s]."""


def init(threads: int, parent: int | None = None) -> None:
    """Process initializer: numba's threads for this worker (set before numba is imported by the first event), and,
    given the ``parent``'s pid, a watcher that ends the worker when its parent is gone (killed, even by kill -9: the
    worker is then re-parented), so that no orphan computes on for minutes. The watcher runs between the compiled
    kernels' calls, which hold the interpreter: within a step of the hydro."""
    import os
    import threading
    import time

    os.environ["NUMBA_NUM_THREADS"] = str(max(1, threads))
    from ..numerics.jit_cache import without_numba_extensions

    without_numba_extensions()
    if parent is None:
        return

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL_S)
        os._exit(1)  # no cleanup to do: the parent wrote every result it received

    threading.Thread(target=watch, name="spherio-parent-watch", daemon=True).start()


def compute(config: Config, stages: list[str], index: int, out: str, ic: ICGrid | None = None,
            threads: int = 0) -> EventResult:
    """One full event (module docstring); ``threads`` > 0: numba threads for it (Dask workers, which share a host's
    cores: oversubscribed numba threads spin and slow every event down several times)."""
    from .. import pipeline

    if threads > 0:
        import numba

        numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))  # type: ignore[attr-defined]

    key = config.to_json()
    if _CONTEXT.get("key") != key:
        _CONTEXT.clear()
        context = pipeline.RunContext(out=Path(out), ic_arrays=ic, per_event=list(stages))
        for runner in pipeline.RUNNERS.values():
            runner(config, context)
        _CONTEXT.update(key=key, context=context)
    context = _CONTEXT["context"]  # type: ignore[assignment]
    logger = logging.getLogger("spherio")
    handler = _Collect()
    logger.addHandler(handler)
    level = logger.level
    logger.setLevel(logging.DEBUG if int(config.run.iprtflg) > 0 else logging.INFO)
    try:
        res = pipeline.compute_event(config, context, stages, index)
    finally:
        logger.removeHandler(handler)
        logger.setLevel(level)
    res.logs = handler.records
    return res
