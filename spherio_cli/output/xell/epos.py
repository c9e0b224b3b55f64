"""ifzlistfmt 02: NEXUS/EPOS ids and list layout (``hadrons.epos``).

The particle variables and their order are those of EPOS's particle list as its ROOT tree ``teposevent``
documents them (``px py pz e x y z t id ist ity ior jor zus``, EPOS4 documentation, "ROOT tree output"), written
as text with the particle's index ``n`` first and its mass added::

    # NEXUS/EPOS hadron list (ifzlistfmt 02)
    # spherio_version: ...                     (provenance, ``# key: value``)
    # event line: event nevt nfreeze np bim
    # particle line: n id ist ity ior jor zus px py pz e mass x y z t
    # units: ...
    event 0 0 1234 5.123000
       1   120 0 60    0 0   -2  1.2345670e-01 ...

``nevt``/``nfreeze``: full event and freeze-out (0-based); ``np``: particles that follow; ``bim``: impact
parameter [fm] (0 if the IC has none). ``n``: 1-based index in the event (Fortran ``ptl`` numbering); ``id``: the
NEXUS id (:func:`.ids.nexus_id`, many-to-one for resonances); ``ist``: 0 last generation (not decayed), 1 decayed
(EPOS's ``istptl``); ``ity``: 60, "from fluid" (EPOS's ``ityptl`` for hadrons of the hydro freeze-out);
``ior``: ``n`` of the father (0 none); ``jor``: 0; ``zus``: ``n`` of the mother, -2 no mother (EPOS's ``zus``
for hadrons). Momenta, energy and mass [GeV], x y z [fm], t [fm/c], printed ``%.7e``. The emitting SPH particle
(``HadronList.source``) has no EPOS variable and is not written.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...state import HadronList
from ._base import ListWriter, impact, provenance
from .ids import to_nexus

COLUMNS = ("n", "id", "ist", "ity", "ior", "jor", "zus", "px", "py", "pz", "e", "mass", "x", "y", "z", "t")
ITY_FLUID = 60
FLOAT = "%.7e"


class EposWriter(ListWriter):
    """ifzlistfmt 02 (see the module notes)."""

    hadron_bytes = 160

    def header(self) -> str:
        return ("# NEXUS/EPOS hadron list (ifzlistfmt 02)\n" + provenance(self.meta)
                + "# event line: event nevt nfreeze np bim\n"
                + "# particle line: " + " ".join(COLUMNS) + "\n"
                + "# units: px py pz e mass GeV; x y z fm; t fm/c; id NEXUS/EPOS; ist 0 final 1 decayed; "
                  "ity 60 fluid; ior father n (0 none); zus mother n (-2 none)\n")

    def block(self, number: int, event: int, freeze: int, hadrons: HadronList, attrs: dict[str, Any]) -> str:
        n = len(hadrons)
        head = f"event {event} {freeze} {n} {impact(attrs):.6f}\n"
        if n == 0:
            return head
        nxs = to_nexus(hadrons.pdg)
        ior = np.where(hadrons.parent >= 0, hadrons.parent + 1, 0)
        zus = np.where(hadrons.parent >= 0, hadrons.parent + 1, -2)
        fmt = "%d %d %d %d %d %d %d " + " ".join([FLOAT] * 9)
        cols = np.column_stack([np.arange(1, n + 1), nxs, hadrons.decayed.astype(np.int64),
                                np.full(n, ITY_FLUID), ior, np.zeros(n, np.int64), zus,
                                hadrons.p[:, 1:4], hadrons.p[:, 0], hadrons.mass, hadrons.x[:, 1:4],
                                hadrons.x[:, 0]]).astype(object)
        return head + "\n".join(fmt % tuple(row) for row in cols) + "\n"
