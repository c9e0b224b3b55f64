"""The exceptions spherio raises on purpose.

Three families, each with its own exit status on the command line:

* :class:`UserError` (exit 2): the input is wrong (option file, command-line override, .ico or EOS file).
  The message names the file, line and column, what is wrong, what was expected, and a suggestion.
* :class:`NotAvailableError` (exit 3): the input is valid but asks for physics this build of spherio does not have
  (a preset of ``ibugflg`` that names a scenario not built, an EOS number with no module, ...).
* :class:`OutputError` (exit 4): the output folder cannot take what the run writes (no space left, a quota, a
  folder made read-only). The events finished before are in spherio.h5; the same command resumes the rest.
* :class:`NumericalError` (counted per event, see the batch layer): a numerical failure inside an event.

Anything else that escapes is a bug in spherio, and the command line shows it as one.
"""

from __future__ import annotations

import errno
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass


class SpherioError(Exception):
    """Base class of every error spherio raises deliberately."""

    exit_status = 1


class Interrupted(KeyboardInterrupt):
    """A second SIGTERM or SIGINT: the run stops at once (a KeyboardInterrupt, so that no ``except Exception`` in the
    code on the way catches it). The events finished are in spherio.h5; the one in flight is dropped."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def interruption(exc: BaseException) -> Interrupted | None:
    """The :class:`Interrupted` that ``exc`` stands for, or None. A signal's handler runs in whatever Python code is
    executing; when that is a callback of a C extension, the extension may report the failure as an exception of its
    own, caused by the Interrupted: numba's dispatcher, boxing a kernel's arrays through ``_numba_unpickle``, raises
    ``SystemError: CPUDispatcher(...) returned a result with an exception set``. Follows ``__cause__`` and
    ``__context__``."""
    seen: set[int] = set()
    link: BaseException | None = exc
    while link is not None and id(link) not in seen:
        if isinstance(link, Interrupted):
            return link
        seen.add(id(link))
        link = link.__cause__ or link.__context__
    return None


@dataclass(frozen=True)
class Position:
    """A place in an input: file (or pseudo-file such as ``<--set>``), 1-based line and column."""

    file: str
    line: int = 1
    col: int = 1

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


class UserError(SpherioError):
    """Bad input. ``str(err)`` is the one-line message ``FILE:LINE:COL: what is wrong; expected ...``."""

    exit_status = 2

    def __init__(self, where: Position, problem: str, expected: str = "", suggestion: str = ""):
        self.where = where
        self.problem = problem
        self.expected = expected
        self.suggestion = suggestion
        super().__init__(self.message)

    @property
    def message(self) -> str:
        text = f"{self.where}: {self.problem}"
        if self.expected:
            text += f"; expected {self.expected}"
        if self.suggestion:
            text += f" ({self.suggestion})"
        return text

    def __str__(self) -> str:
        return self.message


class OptionsError(UserError):
    """A mistake in an option file (``*.optns``) or in a ``--set`` override."""


class NotAvailableError(SpherioError):
    """A valid request for physics that this build of spherio does not provide."""

    exit_status = 3


class OutputError(SpherioError):
    """The output cannot be written: ``str(err)`` names the file, the system's reason and what to do."""

    exit_status = 4

    def __init__(self, path: str, reason: str):
        self.path = path
        self.reason = reason
        super().__init__(f"cannot write '{path}': {reason}; the events finished before are in spherio.h5 "
                         "(free space, or make the folder writable, and rerun the same command to resume)")


WRITE_ERRNOS = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.EFBIG,
                          errno.EIO})
"""The errors of a write that the output folder, not spherio, causes: an OSError with one of them is an
:class:`OutputError`."""


def output_error(exc: OSError) -> OutputError | None:
    """The :class:`OutputError` for a failed write ``exc``, or None when it is not one of :data:`WRITE_ERRNOS`."""
    if exc.errno not in WRITE_ERRNOS:
        return None
    return OutputError(str(exc.filename or "the output folder"), exc.strerror or str(exc))


@contextmanager
def writing() -> Iterator[None]:
    """A failed write inside the block (an OSError of :data:`WRITE_ERRNOS`) becomes an :class:`OutputError`."""
    try:
        yield
    except OSError as exc:
        error = output_error(exc)
        if error is None:
            raise
        raise error from None


class NumericalError(SpherioError):
    """A numerical failure inside one event (NaN, |v| >= 1, a root without a bracket)."""

    exit_status = 1
