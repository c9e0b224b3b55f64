"""spherio: SPheRIO, the entropy-representation Smoothed Particle Hydrodynamics code for relativistic heavy-ion
collisions (São Paulo - Rio de Janeiro), rebuilt as a Python package.

The library API mirrors the command line::

    import spherio_cli
    config = spherio_cli.load_config("optns/auau.optns", overrides=["tempfzout=0.140"])
    result = spherio_cli.run(config, "auau")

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

__all__ = ["__version__", "load_config", "run"]

if TYPE_CHECKING:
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
    raise AttributeError(name)
