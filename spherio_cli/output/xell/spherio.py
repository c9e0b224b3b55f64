"""ifzlistfmt 01: spherio's own hadron list (``hadrons.list``), PDG codes, every column of the HadronList.

Layout (text, ``#`` comment lines, whitespace-separated columns)::

    # spherio hadron list (ifzlistfmt 01)
    # spherio_version: ... (the run's provenance, one ``# key: value`` line each)
    # columns: i pdg t x y z E px py pz mass source parent decayed
    # units: none PDG fm/c fm fm fm GeV GeV GeV GeV GeV none none none
    # event E freeze F block K n N b B          <- one per Monte Carlo freeze-out, then N particle lines
    0 211 1.0000000000e+01 ...

``i``: the row in the block (0-based); ``pdg``: PDG Monte Carlo code (spherio's species table,
hadrons/pdg-urqmd_v3.3+.dat with its UrQMD-era codes mapped to the PDG's, hadrons/urqmd-pdg-codes.csv; SMASH's
codes for the states the PDG does not number, e.g. 19922219 N(2220)+); ``t x y z``: production point
(Cartesian); ``E px py pz``: four-momentum; ``mass``: the hadron's
(Breit-Wigner) mass; ``source``: the emitting SPH particle's label; ``parent``: the row ``i`` of the resonance it
comes from in the same block, -1 for a primordial hadron; ``decayed``: 1 if the row decayed. ``E F K``: full event
and freeze-out (0-based) and block ``E * nfreeze + F``; ``B``: the impact parameter [fm] (0 if the IC has none).
Floats are printed ``%.10e`` (11 significant digits).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...state import HadronList
from ._base import ListWriter, impact, provenance

COLUMNS = ("i", "pdg", "t", "x", "y", "z", "E", "px", "py", "pz", "mass", "source", "parent", "decayed")
UNITS = ("none", "PDG", "fm/c", "fm", "fm", "fm", "GeV", "GeV", "GeV", "GeV", "GeV", "none", "none", "none")
FLOAT = "%.10e"


class SpherioWriter(ListWriter):
    """ifzlistfmt 01 (see the module notes)."""

    hadron_bytes = 190

    def header(self) -> str:
        return ("# spherio hadron list (ifzlistfmt 01)\n" + provenance(self.meta)
                + "# columns: " + " ".join(COLUMNS) + "\n# units: " + " ".join(UNITS) + "\n")

    def block(self, number: int, event: int, freeze: int, hadrons: HadronList, attrs: dict[str, Any]) -> str:
        n = len(hadrons)
        head = f"# event {event} freeze {freeze} block {number} n {n} b {impact(attrs):.6f}\n"
        if n == 0:
            return head
        fmt = "%d %d " + " ".join([FLOAT] * 9) + " %d %d %d"
        cols = np.column_stack([np.arange(n), hadrons.pdg, hadrons.x, hadrons.p, hadrons.mass, hadrons.source,
                                hadrons.parent, hadrons.decayed.astype(np.int64)]).astype(object)
        return head + "\n".join(fmt % tuple(row) for row in cols) + "\n"
