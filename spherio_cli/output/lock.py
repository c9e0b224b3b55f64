"""One writer per output folder: ``OUT/.spherio.lock``, taken before anything in OUT is read or written.

The lock is an advisory ``flock`` on the lock file (fcntl; on NFS the kernel maps it to a POSIX lock): the kernel
releases it when the holding process ends, however it ends (kill -9 included), so a lock can never outlive its
holder. The file records who holds it (pid, host, command, start time, in UTC) for the message a second writer
gets: "OUT is in use by pid N on HOST since ..." (a UserError, exit 2, before anything in OUT changed).

A lock file that is there but not held was left by a process that ended without removing it (killed): it is taken
over, with a warning that names the process it came from. The holder removes the file when it is done. Between
opening the file and locking it another process may have removed it, so after locking, the path must still name
the file that was locked; otherwise the lock is taken again on the new file.
"""

from __future__ import annotations

import fcntl
import logging
import os
import socket
import sys
import time
from pathlib import Path
from types import TracebackType

from ..errors import Position, UserError

log = logging.getLogger("spherio")

NAME = ".spherio.lock"
"""The lock file's name inside the output folder."""


def _holder(text: str) -> str:
    """'pid N on HOST since TIME (COMMAND)' from a lock file's text (what is there of it)."""
    fields = dict(line.split("=", 1) for line in text.splitlines() if "=" in line)
    who = f"pid {fields.get('pid', '?')}"
    if fields.get("host"):
        who += f" on {fields['host']}"
    if fields.get("since"):
        who += f" since {fields['since']}"
    if fields.get("command"):
        who += f" ({fields['command']})"
    return who


class OutputLock:
    """``with OutputLock(folder, command):`` holds ``folder/.spherio.lock`` (module docstring). ``command`` is what
    a second writer is told holds the folder; ``where`` the position its UserError names (default the folder)."""

    def __init__(self, folder: str | os.PathLike[str], command: str = "spherio", where: Position | None = None):
        self.folder = Path(folder)
        self.path = self.folder / NAME
        self.command = command
        self.where = where if where is not None else Position(str(self.folder))
        self._fd: int | None = None
        self.took_over = ""
        """Who had left the lock file behind (a process that ended without removing it), or ''."""
        self.unlocked = ""
        """Why the folder could not be locked (a file system without locks), or ''."""

    def warn(self) -> None:
        """Log (once the run's log is open) that a left-behind lock was taken over."""
        if self.took_over:
            log.warning("%s: took over the lock left by %s, which is no longer running", self.path, self.took_over)
        if self.unlocked:
            log.warning("%s", self.unlocked)

    def acquire(self) -> None:
        for _ in range(10):
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
            except OSError as exc:
                raise UserError(self.where, f"cannot take the lock {self.path}: {exc.strerror or exc}",
                                "an output folder spherio can write", "name another one with -o OUT") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                text = os.read(fd, 4096).decode("utf-8", "replace")
                os.close(fd)
                raise UserError(self.where, f"the output folder is in use by {_holder(text)}",
                                "an output folder no other spherio command is writing",
                                "wait for it to finish, or name another one with -o OUT") from None
            except OSError as exc:  # a file system without locks (ENOLCK, EOPNOTSUPP): go on, unlocked, and say so
                if os.fstat(fd).st_size == 0:
                    self.path.unlink(missing_ok=True)  # the empty file this open made
                os.close(fd)
                self.unlocked = f"{self.path}: the file system does not support locks ({exc.strerror or exc}); " \
                    "this command runs without the one-writer guard"
                return
            try:
                same = os.stat(self.path, follow_symlinks=False).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if not same:  # removed (and maybe re-created) by its holder between our open and our lock: again
                os.close(fd)
                continue
            left = os.read(fd, 4096).decode("utf-8", "replace").strip()
            self.took_over = _holder(left) if left else ""
            stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
            text = (f"pid={os.getpid()}\nhost={socket.gethostname()}\nsince={stamp}\n"
                    f"command={self.command} {' '.join(sys.argv[1:])}".rstrip() + "\n")
            os.ftruncate(fd, 0)
            os.pwrite(fd, text.encode("utf-8", "backslashreplace"), 0)
            self._fd = fd
            return
        raise UserError(self.where, f"could not take the lock {self.path} (it kept being replaced)",
                        "an output folder no other spherio command is writing", "name another one with -o OUT")

    def release(self) -> None:
        if self._fd is None:
            return
        try:
            self.path.unlink(missing_ok=True)  # while still locked: a newcomer re-checks the path after locking
        except OSError:
            pass  # a folder made read-only: the file stays, and the next command takes it over (unlocked by then)
        finally:
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> OutputLock:
        self.acquire()
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.release()


def in_use_by(folder: str | os.PathLike[str]) -> str:
    """Who holds ``folder``'s lock ('pid N on HOST since ...'), or '' when no spherio command is writing there:
    for the readers (analyze, compare), which cannot read a spherio.h5 its run still has open."""
    try:
        fd = os.open(Path(folder) / NAME, os.O_RDONLY | os.O_NOFOLLOW)
    except OSError:
        return ""
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        return _holder(os.read(fd, 4096).decode("utf-8", "replace"))
    finally:
        os.close(fd)  # closing releases a shared lock taken above
    return ""
