"""The equation-of-state block (loadeos, eosph, phsjdg1, phsjdg2): one module per family, registered by ieos.

``build(config)`` gives the EOS of a run; ``REGISTRY`` maps each ieos number to its class. The @njit lookups the
hydro uses are in ``lookup.py``.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import NotAvailableError
from . import bag, lattice_eos, massless, user  # noqa: F401  (importing a family registers it)
from .base import EOS, HADRONIC, MIXED, OUT_OF_RANGE, PHASES, QGP, REGISTRY, State, register

if TYPE_CHECKING:
    from ..options.config import Config


def build(config: Config) -> EOS:
    """loadeos(): the EOS that the EOS block of a configuration selects (ieos and its parameters)."""
    values = {k: getattr(config.eos, k) for k in config.eos.__dataclass_fields__}
    ieos = values.pop("ieos")
    if ieos not in REGISTRY:
        built = ", ".join(f"{n:02d}" for n in sorted(REGISTRY))
        raise NotAvailableError(f"ieos {ieos:02d} is not built in this version of spherio; built: {built}")
    if ieos == 99:
        # the user module is looked for next to the option file, also when usereos comes from --set
        where = config.settings["usereos"].where
        source = where.file if where is not None and not where.file.startswith("<") else config.source
        folder = Path(source).parent if not source.startswith("<") else Path.cwd()
        return REGISTRY[ieos](**values, where=where, folder=folder)
    eos = REGISTRY[ieos](**values)
    eos.ieos = ieos  # type: ignore[misc]  # one class may serve several numbers (00 and 03)
    return eos


__all__ = ["EOS", "HADRONIC", "MIXED", "OUT_OF_RANGE", "PHASES", "QGP", "REGISTRY", "State", "build", "register"]
