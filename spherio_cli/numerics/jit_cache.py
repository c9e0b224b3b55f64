"""Numba caches that heal: a compiled kernel whose cache files cannot be loaded is recompiled, not fatal.

Numba keeps each ``@njit(cache=True)`` kernel in an index (``.nbi``) and data files (``.nbc``) beside its module
(or under ``NUMBA_CACHE_DIR``). A file cut short or overwritten makes numba's loader raise (an UnpicklingError,
EOFError, ...) on the kernel's first call, in every run, until the file is deleted. :func:`damaged_entries` finds
the files of the kernel whose loading raised, from the traceback (numba's cache object in the frame that failed);
the command line (cli.py) deletes them, warns, and runs the same command once more, which compiles that kernel
afresh and caches it again.
"""

from __future__ import annotations

from pathlib import Path

LOADER = ("numba", "core", "caching.py")
"""The module of numba's cache loader, whose frames :func:`damaged_entries` looks for."""


def damaged_entries(exc: BaseException) -> list[Path]:
    """The cache files (index and data) of the kernel whose loading raised ``exc``; [] when ``exc`` did not come
    from numba's cache loader."""
    found: list[Path] = []
    tb = exc.__traceback__
    while tb is not None:
        frame = tb.tb_frame
        if Path(frame.f_code.co_filename).parts[-3:] == LOADER:
            cache = frame.f_locals.get("self")
            index, pattern = getattr(cache, "_index_path", None), getattr(cache, "_data_name_pattern", None)
            if isinstance(index, str) and isinstance(pattern, str):
                folder = Path(index).parent
                stem = pattern.split("{", 1)[0]  # 'module.function-line.py311.'
                found = [Path(index), *sorted(folder.glob(f"{stem}*.nbc"))]
        tb = tb.tb_next
    return found


def without_numba_extensions() -> None:
    """Tell numba that its extensions are loaded, so that the first compiled call does not import them.

    numba imports every installed package that registers a ``numba_extensions`` entry point (awkward, vector: 0.5 s
    at the first call of any kernel, numba.core.entrypoints.init_all) so that their types work inside kernels.
    spherio's kernels take numpy arrays and numbers only. The ``spherio`` command and its worker processes call this
    before anything is compiled; the library does not, as a notebook may use those extensions itself."""
    from numba.core import entrypoints

    entrypoints._already_initialized = True
