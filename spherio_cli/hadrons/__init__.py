"""Hadrons: the species table with decays (pdtable()) and ideal-gas thermodynamics (density(), peso()).

Public API (imported lazily, so that ``import spherio_cli.hadrons`` does not load scipy):

* :func:`load_species` (pdtable), :func:`read_species`, :class:`SpeciesTable` -- from :mod:`.species`;
* :func:`ideal_gas` (density/peso), :func:`hrg` (hadron resonance gas, hadrons only, no photon), :class:`Thermo`,
  :class:`HRGThermo`, ``BOSE``, ``FERMI``, ``BOLTZMANN`` -- from :mod:`.thermal`.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "load_species": "species",
    "read_species": "species",
    "SpeciesTable": "species",
    "ideal_gas": "thermal",
    "hrg": "thermal",
    "Thermo": "thermal",
    "HRGThermo": "thermal",
    "BOSE": "thermal",
    "FERMI": "thermal",
    "BOLTZMANN": "thermal",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
