"""The equation-of-state block (loadeos, eosph, phsjdg1, phsjdg2): one module per family, registered by ieos.

``build(config)`` gives the EOS of a run; ``REGISTRY`` maps each ieos number to its class. The @njit lookups the
hydro uses are in ``lookup.py``.
"""

from __future__ import annotations

from typing import Any

from ..errors import NotAvailableError
from . import bag, massless  # noqa: F401  (importing a family registers it)
from .base import EOS, HADRONIC, MIXED, OUT_OF_RANGE, PHASES, QGP, REGISTRY, State, register


def build(eos_options: Any) -> EOS:
    """loadeos(): the EOS that the EOS block of a configuration selects (``config.eos``)."""
    values = {k: getattr(eos_options, k) for k in eos_options.__dataclass_fields__}
    ieos = values.pop("ieos")
    if ieos not in REGISTRY:
        built = ", ".join(f"{n:02d}" for n in sorted(REGISTRY))
        raise NotAvailableError(f"ieos {ieos:02d} is not built in this version of spherio; built: {built}")
    return REGISTRY[ieos](**values)


__all__ = ["EOS", "HADRONIC", "MIXED", "OUT_OF_RANGE", "PHASES", "QGP", "REGISTRY", "State", "build", "register"]
