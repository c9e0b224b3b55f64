"""The equation-of-state block (loadeos, eosph, phsjdg1, phsjdg2): one module per family, registered by ieos.

``build(config)`` gives the EOS of a run; :data:`FAMILIES` says which module holds each ieos number, and
:func:`registry` imports them all and returns ``REGISTRY`` (ieos -> class, filled by the ``@register`` decorator).
Families are imported when first used, so that ``spherio check`` does not pay for numba and scipy. The @njit
lookups the hydro uses are in ``lookup.py``.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import NotAvailableError
from .base import EOS, HADRONIC, MIXED, OUT_OF_RANGE, PHASES, QGP, REGISTRY, State, register

FAMILIES: dict[int, str] = {0: "bag", 1: "hrgbag", 2: "hrgbag", 3: "bag", 4: "massless", 7: "lattice_eos",
                             8: "lattice_eos", 99: "user"}
"""ieos number -> the module of its family in this package (importing it registers the class)."""


def family(ieos: int) -> Callable[..., EOS]:
    """The class (factory) of ``set ieos N``, importing its module on first use."""
    importlib.import_module(f".{FAMILIES[ieos]}", __name__)
    return REGISTRY[ieos]


def registry() -> dict[int, Callable[..., EOS]]:
    """Every registered EOS, after importing all families."""
    for ieos in FAMILIES:
        family(ieos)
    return REGISTRY

if TYPE_CHECKING:
    from ..options.config import Config


def build(config: Config) -> EOS:
    """loadeos(): the EOS that the EOS block of a configuration selects (ieos and its parameters)."""
    values = {k: getattr(config.eos, k) for k in config.eos.__dataclass_fields__}
    ieos = values.pop("ieos")
    if ieos not in FAMILIES:
        built = ", ".join(f"{n:02d}" for n in sorted(FAMILIES))
        raise NotAvailableError(f"ieos {ieos:02d} is not built in this version of spherio; built: {built}")
    factory = family(ieos)
    if ieos == 99:
        # the user module is looked for next to the option file, also when usereos comes from --set
        where = config.settings["usereos"].where
        source = where.file if where is not None and not where.file.startswith("<") else config.source
        folder = Path(source).parent if not source.startswith("<") else Path.cwd()
        return factory(**values, where=where, folder=folder)
    if ieos in (1, 2):  # the hadron phase's resonances as the emission's (switch widths)
        values["widths"] = config.emission.widths
    eos = factory(**values)
    eos.ieos = ieos  # type: ignore[misc]  # one class may serve several numbers (00 and 03)
    return eos


__all__ = ["EOS", "FAMILIES", "HADRONIC", "MIXED", "OUT_OF_RANGE", "PHASES", "QGP", "REGISTRY", "State", "build",
           "family", "register", "registry"]
