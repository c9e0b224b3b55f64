"""ifzlistfmt 05: OSCAR2013 particle list (``hadrons.oscar``), the format SMASH writes as ``particle_lists.oscar``
and reads in its List modus (afterburner input)::

    #!OSCAR2013 particle_lists t x y z mass p0 px py pz pdg ID charge
    # Units: fm fm fm fm GeV GeV GeV GeV GeV none none e
    # spherio_cli-<version>
    # event 0 ensemble 0 out 1234
    10.5 1.2 -3.4 0.5 0.13957 0.5123 0.1 0.2 0.3 211 0 1
    ...
    # event 0 ensemble 0 end 0 impact   5.123 scattering_projectile_target yes

The first two lines are the OSCAR2013 standard's (SMASH's ``OscarOutput`` header); the third names the writer as
SMASH's ``# SMASH-<version>`` does. One event block per Monte Carlo freeze-out, numbered ``event * nfreeze +
freeze`` (0-based, as SMASH >= 2.0). The block lines are SMASH's of today (``OscarOutput::at_eventend``, SMASH
3.x): ``# event N ensemble 0 out M`` and ``# event N ensemble 0 end 0 impact %7.3f scattering_projectile_target
yes`` (one ensemble; ``yes``: the event is a collision). Readers that take the impact parameter as the third token
from the end (sparkx) read it; SMASH's List modus ends an event at the line holding " end ". The impact parameter is
in fm, 0 if the IC has none. ``pdg``: PDG code; ``ID``: the row in the event (unique in the event); ``charge`` [e]:
spherio's species table (:func:`.ids.charge`), which SMASH checks against the code's. Floats: t x y z
``%.9g``, mass and momenta ``%.12g`` (:data:`MOMENTUM`).

No parent column: with ``idecaymode 02`` the list holds both the resonances and their products. For SMASH's
afterburner use ``00`` (primordial: SMASH decays the resonances itself). SMASH's List modus also refuses an event
with more than two particles at one point, which the products of a three-body decay are (spherio warns).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...state import HadronList
from ._base import ListWriter, impact
from .ids import charge

HEADER = ("#!OSCAR2013 particle_lists t x y z mass p0 px py pz pdg ID charge\n"
          "# Units: fm fm fm fm GeV GeV GeV GeV GeV none none e\n")
POSITION, MOMENTUM = "%.9g", "%.12g"
"""Positions to 9 digits as SMASH writes its momenta; mass and momenta to 12, so that E^2 - p^2 - m^2 stays below
SMASH's 1e-6 GeV^2 (its List modus puts a particle beyond that back on the mass shell, with a warning) up to E of
some 1000 GeV (9 digits reach 30 GeV)."""


class OscarWriter(ListWriter):
    """ifzlistfmt 05 (see the module notes)."""

    hadron_bytes = 150

    def header(self) -> str:
        return HEADER + f"# spherio_cli-{self.meta.get('spherio_version', 'unknown')}\n"

    def block(self, number: int, event: int, freeze: int, hadrons: HadronList, attrs: dict[str, Any]) -> str:
        n = len(hadrons)
        out = [f"# event {number} ensemble 0 out {n}\n"]
        if n:
            fmt = " ".join([POSITION] * 4 + [MOMENTUM] * 5) + " %d %d %d"
            cols = np.column_stack([hadrons.x, hadrons.mass, hadrons.p, hadrons.pdg, np.arange(n),
                                    charge(hadrons.pdg)]).astype(object)
            out.append("\n".join(fmt % tuple(row) for row in cols) + "\n")
        out.append(f"# event {number} ensemble 0 end 0 impact {impact(attrs):7.3f} scattering_projectile_target yes\n")
        return "".join(out)
