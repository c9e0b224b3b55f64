"""Atomic file writes: a reader sees the old file or the new one, never half of one."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from ..errors import OutputError, Position, UserError, output_error


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file in the same folder, flushed and renamed into place."""
    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    try:
        os.fchmod(fd, 0o666 & ~_umask())  # what open() would give, not mkstemp's private 0600
        with os.fdopen(fd, "w", encoding="utf-8", errors="backslashreplace") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return target


def _umask() -> int:
    """The process's umask (read by setting it and putting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def writable_folder(folder: str | os.PathLike[str], where: Position, option: str = "-o OUT") -> Path:
    """Create ``folder`` (and its parents) and check that a file can be written there; else a UserError at
    ``where`` suggesting another ``option``."""
    out = Path(folder)
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".spherio-write-test"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise UserError(where, f"cannot write into '{out}': {exc.strerror or exc}",
                        "a folder you can create and write", f"name another one with {option}") from None
    return out


def refuse_links_out(folder: Path, names: list[str], where: Position) -> None:
    """A UserError at ``where`` when one of ``names`` in ``folder`` is a symbolic link whose target lies outside
    ``folder``: writing there would follow it and overwrite a file that is not the run's."""
    root = folder.resolve()
    for name in names:
        path = folder / name
        if path.is_symlink():
            target = path.resolve()
            if root not in target.parents and target != root:
                raise UserError(where, f"'{path}' is a link to '{target}', outside the output folder",
                                "the run's own files in the output folder", "remove the link, or name another -o OUT")


def remove_stale_parts(folder: Path) -> list[str]:
    """Remove the partial files (``*.part``, ``.*.part``) a killed command left in ``folder``; their names. Call it
    with the folder's lock held (output/lock.py): no other spherio command is writing one then."""
    gone = []
    for path in sorted({*folder.glob("*.part"), *folder.glob(".*.part")}):
        if path.is_file() or path.is_symlink():
            path.unlink(missing_ok=True)
            gone.append(path.name)
    return gone


SPACE_MARGIN = 4 * 2**20
"""Bytes :func:`reserve` keeps free beyond what is asked: ztr.data's lines, HDF5's metadata, the hadron list's end."""


def reserve(folder: Path, nbytes: int) -> None:
    """Check that ``folder`` can take ``nbytes`` more (and :data:`SPACE_MARGIN`) before they are written; else an
    :class:`OutputError` with the figures.

    spherio.h5 is written only through this check: HDF5 does not recover from a failed write (the library crashes
    in its next flush), so a full disk must be seen before the write, not by it. The free space of the file system
    (statvfs) is checked first; then the space is taken for a moment by a file of that size (``posix_fallocate``),
    which fails under a user quota that statvfs does not show, or in a folder that was made read-only."""
    need = int(nbytes) + SPACE_MARGIN
    stat = os.statvfs(folder)
    free = stat.f_bavail * stat.f_frsize
    if free < need:
        raise OutputError(str(folder), f"no space left for the next event: it needs about {need / 1e6:.1f} MB and "
                          f"{free / 1e6:.1f} MB are free")
    allocate = getattr(os, "posix_fallocate", None)
    if allocate is None:  # macOS: the free space is all there is to check
        return
    probe = folder / ".spherio-space.part"
    try:
        fd = os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    except OSError as exc:
        error = output_error(exc)
        raise (error or exc) from None
    try:
        allocate(fd, 0, need)
    except OSError as exc:
        error = output_error(exc)
        if error is not None:
            raise error from None
        # a file system that cannot allocate ahead (EOPNOTSUPP, EINVAL): the free space checked above stands
    finally:
        os.close(fd)
        probe.unlink(missing_ok=True)
