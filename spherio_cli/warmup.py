"""``spherio warmup``: compile and cache spherio's kernels once, before the first run.

numba compiles each kernel at its first call and caches it on disk (next to the package, or under the user's cache
folder: ``NUMBA_CACHE_DIR`` wins). The first run after an installation therefore spends about a minute compiling
(the tiny default job: 39-50 s on one core of the 2-core reference machine, 3.5 s once cached), in numba's own
passes more than in LLVM (12 s of it): about 30 kernels of 0.5-5 s each, findbt's the largest (numerics/jit_cache.py
says how it went from 14 to 6 s). ``spherio warmup`` runs tiny versions of the
packaged example jobs (an 8 x 8 x 4 lattice to tau = 1.6 fm, one Monte Carlo freeze-out; :data:`JOBS`) in a temporary
folder, so that the kernels of the default job in 3+1D and 2+1D, of the viscous hydro and of the Pb+Pb job are
compiled and cached for every later run (61-62 s on 2 cores); ``make run`` calls it. A second warmup finds them cached
and takes seconds.

It first byte-compiles spherio's Python modules (:func:`bytecode`), as pip does when it installs a wheel: an
editable install, or an interpreter that may not write bytecode (PYTHONDONTWRITEBYTECODE), would otherwise compile
them from source at every start, 0.2-0.4 s of a one-step run's 1.5-2 s (measured in pairs on the 2-core machine).
"""

from __future__ import annotations

import logging
import tempfile
import time
from collections.abc import Callable
from importlib.resources import files
from pathlib import Path

TINY = ("set nxico 8 set nyico 8 set nzico 4 set xminico -6 set xmaxico 6 set yminico -6 set ymaxico 6 "
        "set zminico -2 set zmaxico 2 set taumax 1.6 set nfreeze 1 set nfull 1 set seed 1\n")
"""The lattice and the length of every warm-up job (the kernels are the same at any size)."""

JOBS: dict[str, tuple[str, str]] = {
    "Au+Au 3+1D, the default job": ("auau.optns", ""),
    "Au+Au viscous 2+1D": ("auau-visc.optns", ""),
    "Au+Au 2+1D": ("auau.optns", "set idimension 2 set nzico 1\n"),
    "Pb+Pb 3+1D": ("pbpb2760.optns", ""),
}
"""Name -> (packaged example option file, the statements added after it and :data:`TINY`). The first two compile
different kernels (the ideal and the viscous hydro): with two cores or more they run side by side, in processes of
their own; the others reuse what those cached."""
SIDE_BY_SIDE = 2


def bytecode() -> bool:
    """Byte-compile every module of the package into its __pycache__ folders (skipping those up to date); False where
    some could not be written (a read-only installation: the interpreter then compiles them at each start)."""
    import compileall

    return bool(compileall.compile_dir(str(Path(__file__).parent), quiet=2))


def job(name: str, folder: str) -> float:
    """Run the warm-up job ``name`` into a subfolder of ``folder``; its wall time [s]."""
    from .batch import run
    from .options import loads

    optns, extra = JOBS[name]
    text = (files("spherio_cli") / "optns" / optns).read_text(encoding="utf-8") + "\n" + TINY + extra
    where = Path(folder)
    config = loads(text, str(where / optns), where)
    quiet = logging.getLogger("spherio")
    level = quiet.level
    quiet.setLevel(logging.WARNING)
    t0 = time.perf_counter()
    try:
        result = run(config, where / f"out-{list(JOBS).index(name)}")
    finally:
        quiet.setLevel(level)
    if not result.complete:
        raise RuntimeError(f"spherio warmup: the job '{name}' did not finish")
    return time.perf_counter() - t0


def warmup(report: Callable[[str, float], None] | None = None) -> list[tuple[str, float]]:
    """Run every job of :data:`JOBS` in a temporary folder (outputs discarded), the first :data:`SIDE_BY_SIDE` in
    parallel processes where the machine has the cores; (name, seconds) of each, also handed to ``report`` as each
    ends. Raises what a run raises (a job that fails is a bug of spherio)."""
    import os
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    names = list(JOBS)
    done: list[tuple[str, float]] = []

    def note(name: str, seconds: float) -> None:
        done.append((name, seconds))
        if report is not None:
            report(name, seconds)

    with tempfile.TemporaryDirectory(prefix="spherio-warmup-") as tmp:
        first = names[:SIDE_BY_SIDE] if (os.cpu_count() or 1) >= 2 else []
        if first:
            with ProcessPoolExecutor(len(first), mp_context=get_context("spawn")) as pool:
                for name, seconds in zip(first, pool.map(job, first, [tmp] * len(first)), strict=True):
                    note(name, seconds)
        for name in names[len(first):]:
            note(name, job(name, tmp))
    return done
