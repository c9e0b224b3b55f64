"""The exceptions spherio raises on purpose.

Three families, each with its own exit status on the command line:

* :class:`UserError` (exit 2): the input is wrong (option file, command-line override, .ico or EOS file).
  The message names the file, line and column, what is wrong, what was expected, and a suggestion.
* :class:`NotAvailableError` (exit 3): the input is valid but asks for physics this build of spherio does not have
  (a preset of ``ibugflg`` that names a scenario not built, an EOS number with no module, ...).
* :class:`NumericalError` (counted per event, see the batch layer): a numerical failure inside an event.

Anything else that escapes is a bug in spherio, and the command line shows it as one.
"""

from __future__ import annotations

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


class NumericalError(SpherioError):
    """A numerical failure inside one event (NaN, |v| >= 1, a root without a bracket)."""

    exit_status = 1
