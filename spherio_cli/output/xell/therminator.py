"""ifzlistfmt 03: THERMINATOR 2 ids and layout (``hadrons.therminator``), the text event file THERMINATOR 2
writes (``event.txt``, ``EventGenerator::SaveAsText`` and ``Particle::MakeTEXTEntry`` of THERMINATOR 2.0.3)::

    # THERMINATOR 2 text output
    #<EVENT_ENTRY> EID fatherEID PID fatherPID rootPID decayed mass E p_x p_y p_z t x y z </EVENT_ENTRY>
    #<EVENT_ID> 0x1F </EVENT_ID>
    #<NO_OF_PARTICLES> 1234 </NO_OF_PARTICLES>
    0 -1 211 211 211 0 1.395700e-01 ...

Tab-separated (shown with spaces here). ``EID``: the row in the event (0-based); ``fatherEID``: the parent's EID,
-1 for a primordial; ``PID``, ``fatherPID``, ``rootPID``: PDG codes of the hadron, its parent and its primordial
ancestor (THERMINATOR sets both to the hadron's own PID for a primordial); ``decayed``: 1/0;
``mass E p_x p_y p_z`` [GeV];
``t x y z`` [fm/c, fm] (THERMINATOR prints ``t*kHbarC``, i.e. fm). Floats ``%.6e`` as THERMINATOR's
``precision(6)`` scientific. ``EVENT_ID``: THERMINATOR's is a random 32-bit number; spherio writes the block
number ``event * nfreeze + freeze`` in hex. Ids: those of THERMINATOR's own particle table (SHARE's
``particles.data``): the PDG code but for 158 states THERMINATOR numbers its own way (:func:`.ids.to_therminator`).
The SPH source particle is not written (no column).

The header is THERMINATOR's two lines and nothing else: its reader (``TextEventReader::SetupInput``) skips exactly
two lines, then reads each event as its two tag lines and NO_OF_PARTICLES rows. The run's provenance is in ztr.data
and spherio.h5 beside the list.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...state import HadronList
from ._base import ListWriter, roots
from .ids import to_therminator

HEADER = ("# THERMINATOR 2 text output\n"
          "#<EVENT_ENTRY>\tEID\tfatherEID\tPID\tfatherPID\trootPID\tdecayed\tmass\tE\tp_x\tp_y\tp_z\tt\tx\ty\tz"
          "\t</EVENT_ENTRY>\n")
FLOAT = "%.6e"


class TherminatorWriter(ListWriter):
    """ifzlistfmt 03 (see the module notes)."""

    hadron_bytes = 160

    def header(self) -> str:
        return HEADER

    def block(self, number: int, event: int, freeze: int, hadrons: HadronList, attrs: dict[str, Any]) -> str:
        n = len(hadrons)
        if number > 0xFFFFFFFF:
            raise ValueError(f"block {number} does not fit THERMINATOR's 32-bit EVENT_ID")
        head = f"#<EVENT_ID>\t0x{number:X}\t</EVENT_ID>\n#<NO_OF_PARTICLES>\t{n}\t</NO_OF_PARTICLES>\n"
        if n == 0:
            return head
        pid = to_therminator(hadrons.pdg)
        father = np.where(hadrons.parent >= 0, pid[np.maximum(hadrons.parent, 0)], pid)
        root = pid[roots(hadrons.parent)]
        fmt = "\t".join(["%d"] * 6 + [FLOAT] * 9)
        cols = np.column_stack([np.arange(n), hadrons.parent, pid, father, root, hadrons.decayed.astype(np.int64),
                                hadrons.mass, hadrons.p, hadrons.x]).astype(object)
        return head + "\n".join(fmt % tuple(row) for row in cols) + "\n"
