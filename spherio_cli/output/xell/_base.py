"""What the hadron-list writers share: the atomic file (temporary file in OUT, renamed into place at close), the
block number of a Monte Carlo freeze-out and the ancestry columns."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import IO, Any

import numpy as np

from ...state import HadronList
from ..atomic import _umask


def block_number(event: int, freeze: int, nfreeze: int) -> int:
    """The running number of Monte Carlo freeze-out ``freeze`` (0-based) of full event ``event`` (0-based):
    ``event * nfreeze + freeze`` (the manual's double loop flattened, 0-based as SMASH >= 2.0 numbers events)."""
    if not 0 <= freeze < nfreeze or event < 0:
        raise ValueError(f"freeze-out {freeze} of event {event}: expected 0 <= freeze < nfreeze = {nfreeze}, "
                         "event >= 0")
    return event * nfreeze + freeze


def roots(parent: np.ndarray) -> np.ndarray:
    """The row of each hadron's primordial ancestor (itself when ``parent`` is -1)."""
    root = np.arange(parent.size, dtype=np.int64)
    up = parent.astype(np.int64)
    for _ in range(parent.size + 1):
        step = up[root]
        moving = step >= 0
        if not moving.any():
            return root
        root = np.where(moving, step, root)
    raise ValueError("HadronList.parent has a cycle")


class ListWriter:
    """One hadron-list file of a run (the interface of every ``ifzlistfmt`` writer).

    ``Writer(path, meta)`` opens a temporary file beside ``path``; :meth:`add` appends the hadrons of one Monte
    Carlo freeze-out; :meth:`close` renames the file into place (atomic: a reader sees no file or a whole one).
    As a context manager an exception inside the block discards the temporary file and leaves ``path`` as it was.
    ``meta``: the run's provenance (``spherio_version``, ``option_file``, ``seed``, ``nfull``, ``nfreeze``; all
    optional, ``nfreeze`` defaults to 1).
    """

    binary = False
    hadron_bytes = 256
    """An upper bound of the bytes one hadron takes in the file (its line; tests/unit/output check it on real
    lists): the batch keeps that much room for an event's hadrons before it writes them (output/atomic.reserve)."""

    def __init__(self, path: str | os.PathLike[str], meta: dict[str, Any] | None = None):
        self.path = Path(path)
        self.meta = dict(meta or {})
        self.nfreeze = int(self.meta.get("nfreeze", 1))
        fd, tmp = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=".part", dir=self.path.parent)
        os.fchmod(fd, 0o666 & ~_umask())
        os.close(fd)
        self._tmp: Path | None = Path(tmp)
        self.blocks = 0
        try:
            self._open(self._tmp)
        except BaseException:
            self.discard()
            raise

    # --- the per-format part ------------------------------------------------------------------------------
    def _open(self, tmp: Path) -> None:
        self._fh: IO[str] = open(tmp, "w", encoding="utf-8")  # closed in _finish or _drop
        self._fh.write(self.header())

    def header(self) -> str:
        return ""

    def block(self, number: int, event: int, freeze: int, hadrons: HadronList, attrs: dict[str, Any]) -> str:
        raise NotImplementedError

    def footer(self) -> str:
        return ""

    def _write(self, number: int, event: int, freeze: int, hadrons: HadronList, attrs: dict[str, Any]) -> None:
        self._fh.write(self.block(number, event, freeze, hadrons, attrs))

    def _finish(self) -> None:
        self._fh.write(self.footer())
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self._fh.close()

    def _drop(self) -> None:
        fh = getattr(self, "_fh", None)
        if fh is not None and not fh.closed:
            fh.close()

    # --- the interface --------------------------------------------------------------------------------------
    def add(self, event: int, freeze: int, hadrons: HadronList, attrs: dict[str, Any] | None = None) -> None:
        """Append the hadrons of Monte Carlo freeze-out ``freeze`` of full event ``event`` (both 0-based);
        ``attrs``: the event's attributes (``b`` [fm], the impact parameter, is written where the format has it)."""
        if self._tmp is None:
            raise ValueError(f"{self.path}: the hadron list is closed")
        number = block_number(int(event), int(freeze), self.nfreeze)
        self._write(number, int(event), int(freeze), hadrons, dict(attrs or {}))
        self.blocks += 1

    def close(self) -> Path:
        """Finish the file and rename it into place (a second call does nothing)."""
        if self._tmp is not None:
            tmp, self._tmp = self._tmp, None
            try:
                self._finish()
                os.replace(tmp, self.path)
            except BaseException:
                self._drop()
                tmp.unlink(missing_ok=True)
                raise
        return self.path

    def discard(self) -> None:
        """Drop the temporary file; ``path`` stays as it was."""
        if self._tmp is not None:
            tmp, self._tmp = self._tmp, None
            self._drop()
            tmp.unlink(missing_ok=True)

    def __enter__(self) -> ListWriter:
        return self

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        if exc_type is None:
            self.close()
        else:
            self.discard()


def provenance(meta: dict[str, Any], prefix: str = "# ") -> str:
    """Comment lines ``key: value`` of the run's provenance (the option file's path, seed, nfull, nfreeze)."""
    keys = ("spherio_version", "option_file", "seed", "nfull", "nfreeze")
    return "".join(f"{prefix}{k}: {meta[k]}\n" for k in keys if k in meta)


def impact(attrs: dict[str, Any]) -> float:
    """The impact parameter [fm] of the event, 0 where the IC has none (as SMASH writes for a list modus)."""
    b = attrs.get("b", 0.0)
    return float(b) if b is not None else 0.0
