"""spherio: SPheRIO, the entropy-representation Smoothed Particle Hydrodynamics code for relativistic heavy-ion
collisions (São Paulo - Rio de Janeiro), rebuilt as a Python package.

The library API mirrors the command line (docs/api.md)::

    import spherio_cli
    config = spherio_cli.load_config("optns/auau.optns", overrides=["tempfzout=0.140"])
    result = spherio_cli.run(config, "auau")          # a run into the folder auau/, as 'spherio run'
    event = spherio_cli.run_event(config, 0)          # one full event in memory: IC, surface, hadrons, observables
    run = spherio_cli.open_run("auau")                # spherio.h5 read back: run.event(0) is the same kind of object

The blocks of the SPheRIO v4.01 manual are the sub-packages: ``options`` (aread), ``eos``, ``ic``, ``hydro``,
``freezeout``, ``emission``, ``hbt``, ``output``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .version import __version__


def _numba_cache_dir() -> None:
    """numba caches compiled kernels next to their modules, or else under the user's cache folder; where neither
    can be written (a read-only install run by a user without a writable HOME) it fails. Point it, in that case
    only, at a folder of this user under the temporary directory. NUMBA_CACHE_DIR set by the user wins."""
    import os
    import tempfile
    from pathlib import Path

    if "NUMBA_CACHE_DIR" in os.environ or os.access(Path(__file__).parent, os.W_OK):
        return
    home = os.environ.get("HOME", "")
    if home and os.access(home, os.W_OK):
        return
    os.environ["NUMBA_CACHE_DIR"] = str(Path(tempfile.gettempdir()) / f"spherio-numba-{os.getuid()}")


_numba_cache_dir()

__all__ = ["EventData", "RunData", "__version__", "load_config", "open_run", "run", "run_event"]

if TYPE_CHECKING:
    from .api import EventData, RunData, open_run, run_event
    from .batch import run
    from .options.config import load as load_config


def __getattr__(name: str) -> Any:
    # Lazy: `spherio --help` must not pay for the physics modules.
    if name == "load_config":
        from .options.config import load

        return load
    if name == "run":
        from .batch import run

        return run
    if name in ("run_event", "open_run", "EventData", "RunData"):
        from . import api

        return getattr(api, name)
    raise AttributeError(name)
