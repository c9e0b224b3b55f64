"""ifzlistfmt 05: OSCAR2013 particle list (``hadrons.oscar``), the format SMASH writes as ``particle_lists.oscar``
and reads in its List modus (afterburner input)::

    #!OSCAR2013 particle_lists t x y z mass p0 px py pz pdg ID charge
    # Units: fm fm fm fm GeV GeV GeV GeV GeV none none e
    # spherio_cli-<version>
    # event 0 out 1234
    10.5 1.2 -3.4 0.5 0.13957 0.5123 0.1 0.2 0.3 211 0 1
    ...
    # event 0 end 0 impact   5.123

The first two lines are the OSCAR2013 standard's (SMASH's ``OscarOutput`` header); the third names the writer as
SMASH's ``# SMASH-<version>`` does. One event block per Monte Carlo freeze-out, numbered ``event * nfreeze +
freeze`` (0-based, as SMASH >= 2.0); the end line carries the impact parameter ``%7.3f`` [fm] (0 if the IC has
none), as SMASH's ``# event N end 0 impact %7.3f``. ``pdg``: PDG code; ``ID``: the row in the event (unique in the
event); ``charge`` [e]: spherio's species table (:func:`.ids.charge`). Floats ``%.9g``. No parent column: with
``idecaymode 02`` the list holds both the resonances and their products; for SMASH's afterburner use ``00``
(primordial, SMASH decays the resonances itself).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...state import HadronList
from ._base import ListWriter, impact
from .ids import charge

HEADER = ("#!OSCAR2013 particle_lists t x y z mass p0 px py pz pdg ID charge\n"
          "# Units: fm fm fm fm GeV GeV GeV GeV GeV none none e\n")
FLOAT = "%.9g"


class OscarWriter(ListWriter):
    """ifzlistfmt 05 (see the module notes)."""

    hadron_bytes = 130

    def header(self) -> str:
        return HEADER + f"# spherio_cli-{self.meta.get('spherio_version', 'unknown')}\n"

    def block(self, number: int, event: int, freeze: int, hadrons: HadronList, attrs: dict[str, Any]) -> str:
        n = len(hadrons)
        out = [f"# event {number} out {n}\n"]
        if n:
            fmt = " ".join([FLOAT] * 9) + " %d %d %d"
            cols = np.column_stack([hadrons.x, hadrons.mass, hadrons.p, hadrons.pdg, np.arange(n),
                                    charge(hadrons.pdg)]).astype(object)
            out.append("\n".join(fmt % tuple(row) for row in cols) + "\n")
        out.append(f"# event {number} end 0 impact {impact(attrs):7.3f}\n")
        return "".join(out)
