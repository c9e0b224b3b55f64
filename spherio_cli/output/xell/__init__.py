"""The hadron lists of ``switch xell on`` (xellwrite), one writer per ``set ifzlistfmt`` code.

Every writer has one interface (:class:`~._base.ListWriter`): ``Writer(path, meta)``, ``.add(event, freeze,
hadrons, attrs)`` once per Monte Carlo freeze-out (event and freeze 0-based, ``hadrons`` a
:class:`~spherio_cli.state.HadronList`), ``.close()``; written to a temporary file beside ``path`` and renamed into
place at close; a context manager (an exception inside discards the file). The formats, their columns, ids and
units: docs/xell.md and each module's notes.
"""

from __future__ import annotations

from ._base import ListWriter, block_number
from .epos import EposWriter
from .ids import UnknownId
from .oscar import OscarWriter
from .root import RootWriter
from .spherio import SpherioWriter
from .therminator import TherminatorWriter

WRITERS: dict[int, type[ListWriter]] = {
    1: SpherioWriter,
    2: EposWriter,
    3: TherminatorWriter,
    4: RootWriter,
    5: OscarWriter,
}
"""ifzlistfmt code -> writer class."""

FILENAMES: dict[int, str] = {
    1: "hadrons.list",
    2: "hadrons.epos",
    3: "hadrons.therminator",
    4: "hadrons.root",
    5: "hadrons.oscar",
}
"""ifzlistfmt code -> the file's name in OUT."""


def writer(code: int) -> type[ListWriter]:
    """The writer class of ifzlistfmt ``code``; an unknown code is a ValueError listing the valid ones."""
    try:
        return WRITERS[int(code)]
    except KeyError:
        raise ValueError(f"ifzlistfmt {code}: no such hadron-list format; valid: "
                         + ", ".join(f"{c:02d}" for c in WRITERS)) from None


__all__ = ["FILENAMES", "WRITERS", "ListWriter", "UnknownId", "block_number", "writer"]
