"""ifzlistfmt 04: ROOT file (``hadrons.root``) written with uproot, readable by ROOT and uproot.

* one TTree per Monte Carlo freeze-out, named ``event{E:06d}_freeze{F:03d}`` (E, F 0-based), one entry per hadron,
  branches ``pdg`` (int64, PDG code), ``t x y z`` (float64, [fm/c, fm]), ``E px py pz`` (float64, [GeV]),
  ``mass`` (float64, [GeV]), ``source`` (int64, the emitting SPH particle's label), ``parent`` (int64, the entry of
  the resonance it comes from in the same tree, -1 primordial), ``decayed`` (bool);
* ``blocks``: a TTree with one entry per freeze-out, branches ``event freeze block n`` (int64) and ``b``
  (float64, impact parameter [fm], 0 if the IC has none), in the order they were written;
* ``provenance``: a TObjString, the run's ``meta`` as JSON.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from ...state import HadronList
from ._base import ListWriter, impact

BRANCHES = ("pdg", "t", "x", "y", "z", "E", "px", "py", "pz", "mass", "source", "parent", "decayed")


def tree_name(event: int, freeze: int) -> str:
    return f"event{event:06d}_freeze{freeze:03d}"


class RootWriter(ListWriter):
    """ifzlistfmt 04 (see the module notes)."""

    binary = True
    hadron_bytes = 96

    def _open(self, tmp: Path) -> None:
        import uproot  # lazily: only runs asking for ifzlistfmt 04 need it

        self._root_path = str(tmp)
        self._file = uproot.recreate(self._root_path)
        self._index: dict[str, list[float]] = {"event": [], "freeze": [], "block": [], "n": [], "b": []}

    def _write(self, number: int, event: int, freeze: int, hadrons: HadronList, attrs: dict[str, Any]) -> None:
        h = hadrons
        data = {"pdg": h.pdg, "t": h.x[:, 0], "x": h.x[:, 1], "y": h.x[:, 2], "z": h.x[:, 3], "E": h.p[:, 0],
                "px": h.p[:, 1], "py": h.p[:, 2], "pz": h.p[:, 3], "mass": h.mass, "source": h.source,
                "parent": h.parent, "decayed": h.decayed}
        data = {k: np.ascontiguousarray(v) for k, v in data.items()}
        tree = self._file.mktree(tree_name(event, freeze), {k: v.dtype for k, v in data.items()},
                                 title=f"spherio hadrons: event {event}, freeze-out {freeze}, block {number}")
        if len(h):
            tree.extend(data)
        for key, value in (("event", event), ("freeze", freeze), ("block", number), ("n", len(h)),
                           ("b", impact(attrs))):
            self._index[key].append(value)

    def _finish(self) -> None:
        index = {k: np.asarray(v, dtype=np.float64 if k == "b" else np.int64) for k, v in self._index.items()}
        tree = self._file.mktree("blocks", {k: v.dtype for k, v in index.items()},
                                 title="spherio hadron list: one entry per Monte Carlo freeze-out")
        if index["n"].size:
            tree.extend(index)
        self._file["provenance"] = json.dumps(self.meta, sort_keys=True, default=str)
        self._file.close()
        fd = os.open(self._root_path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)

    def _drop(self) -> None:
        f = getattr(self, "_file", None)
        if f is not None and not f.closed:
            f.close()
