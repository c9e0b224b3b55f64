"""A disk cache of built tables: an EOS whose table takes seconds to build (ieos 01, 02) builds it once, and so does
the feed-down table of the packaged hadron species (emission/decays.py, 0.3 s in every run with a chemical
freeze-out).

A table is stored as a NumPy ``.npz`` file named by a hash of everything it depends on: the EOS's name and
parameters, spherio's version and the bytes of the source files and data that compute it. A change to any of them
gives a new name, so a stale table is never read. The folder is ``$SPHERIO_CACHE`` if set, else
``$XDG_CACHE_HOME/spherio/eos`` or ``~/.cache/spherio/eos``, else (no writable home) a folder of this user under
the temporary directory. Files are written atomically (a run killed while writing leaves no partial table), and a
folder that cannot be written only costs the rebuild: the cache is an optimisation, never a requirement.

Each file carries the SHA-256 of its arrays (names, dtypes, shapes and bytes) under ``CHECKSUM``. A file that does
not verify (cut short, bit-flipped, rewritten by hand) or cannot be read at all is not used: the table is rebuilt,
with a warning, and the new one replaces it.
"""

from __future__ import annotations

import hashlib
import logging
import os
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np

log = logging.getLogger("spherio.eos")

_PACKAGE = Path(__file__).resolve().parents[1]

CHECKSUM = "_sha256"
"""The entry of a cached file that holds the checksum of the others (:func:`checksum`)."""


def checksum(arrays: Mapping[str, np.ndarray]) -> str:
    """SHA-256 of the arrays: each one's name, dtype, shape and bytes, by name."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name} {a.dtype.str} {a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def folder() -> Path:
    """Where cached tables live (see the module docstring)."""
    if os.environ.get("SPHERIO_CACHE"):
        return Path(os.environ["SPHERIO_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or (str(Path.home() / ".cache") if os.environ.get("HOME") else "")
    if base and (os.access(base, os.W_OK) or (not Path(base).exists() and os.access(Path(base).parent, os.W_OK))):
        return Path(base) / "spherio" / "eos"
    return Path(tempfile.gettempdir()) / f"spherio-{os.getuid()}" / "eos"


def key(name: str, params: Mapping[str, float], sources: Iterable[str]) -> str:
    """The file name of a table: ``name-<hash>.npz``; sources are paths relative to the package."""
    from ..version import __version__

    h = hashlib.sha256(f"{name} {__version__} {sorted(params.items())!r}".encode())
    for rel in sorted(sources):
        h.update(rel.encode())
        h.update((_PACKAGE / rel).read_bytes())
    return f"{name}-{h.hexdigest()[:20]}.npz"


def load(name: str, params: Mapping[str, float], sources: Iterable[str]) -> dict[str, np.ndarray] | None:
    """The arrays of a cached table, or None (not cached, or unreadable: then it is rebuilt)."""
    path = folder() / key(name, params, sources)
    if not path.exists():
        return None
    try:
        with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as f:  # our handle: closed on any error
            arrays = {k: f[k] for k in f.files}
        stored = str(arrays.pop(CHECKSUM))
    except Exception as err:  # any unreadable file (BadZipFile, EOFError, ...) is rebuilt
        log.warning("cached table %s: the file %s cannot be read (%s); it is rebuilt", name, path,
                    type(err).__name__)
        return None
    if stored != checksum(arrays):
        log.warning("cached table %s: the file %s does not match its checksum (damaged); it is rebuilt", name,
                    path)
        return None
    return arrays


def store(name: str, params: Mapping[str, float], sources: Iterable[str], arrays: Mapping[str, np.ndarray]) -> None:
    """Write a table into the cache atomically; a failure is logged, not raised."""
    path = folder() / key(name, params, sources)
    tmp: str | None = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
        with os.fdopen(fd, "wb") as handle:
            entries = {**arrays, CHECKSUM: np.array(checksum(arrays))}
            np.savez(handle, **entries)  # type: ignore[arg-type]  # numpy's stub: the keywords as allow_pickle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
        tmp = None
        log.info("table %s cached in %s", name, path)
    except OSError as err:
        log.warning("EOS table %s not cached (%s); it will be rebuilt next time", name, err)
    finally:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
