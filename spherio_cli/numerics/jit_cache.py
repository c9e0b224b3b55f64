"""Numba caches that heal: a compiled kernel whose cache files cannot be loaded is recompiled, not fatal.

Numba keeps each ``@njit(cache=True)`` kernel in an index (``.nbi``) and data files (``.nbc``) beside its module
(or under ``NUMBA_CACHE_DIR``). A file cut short or overwritten makes numba's loader raise (an UnpicklingError,
EOFError, ...) on the kernel's first call, in every run, until the file is deleted. :func:`damaged_entries` finds
the files of the kernel whose loading raised, from the traceback (numba's cache object in the frame that failed);
the command line (cli.py) deletes them, warns, and runs the same command once more, which compiles that kernel
afresh and caches it again.

It also holds :data:`BLOCK`, the block of the parallel kernels whose loop body is large: such a kernel is a serial
kernel over the indices of one block (``_*_block``) and a parallel loop over blocks that calls it, because numba
compiles a large body inside a parallel loop several times more slowly than the same body in a serial kernel (its
parallel passes analyse the whole inlined body, and the outlined parallel function is typed and lowered again):
findbt's ``solve`` compiled in 14 s as one parallel kernel and in 5 + 1 s as a block kernel and its loop, at the
same speed (A/B, the Pb+Pb event, 1 thread). Each index is computed as before, so the results do not depend on the
blocks or the threads. Only a large body gains: the parallel loop alone compiles in 1-2 s (more with many array
arguments), and the point interpolation of hydro/observe.py and the viscous sources compiled no faster in blocks
(A/B on cold caches).
"""

from __future__ import annotations

from pathlib import Path

BLOCK = 256
"""Indices per task of a parallel kernel run in blocks (module docstring): enough to make the call per block
negligible, few enough to share 10^3-10^5 particles among the threads."""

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
