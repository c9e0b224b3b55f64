"""ifzlistfmt 04: ROOT file (``hadrons.root``) written with uproot, readable by ROOT and uproot.

The layout ROOT users expect of an event generator (as SMASH's and EPOS's ROOT outputs): one TTree ``particles``
with one entry per Monte Carlo freeze-out of a full event, and the hadrons of the entry as arrays:

* scalars ``event`` (full event, 0-based), ``freeze`` (Monte Carlo freeze-out, 0-based), ``block`` (``event *
  nfreeze + freeze``), ``b`` (impact parameter [fm], 0 if the IC has none), ``n`` (the hadrons in the entry, the
  arrays' counter);
* arrays of ``n``: ``pdg`` (int32, PDG code), ``charge`` (int32, [e]), ``E px py pz mass`` (float64, [GeV]),
  ``t x y z`` (float64, [fm/c, fm]), ``source`` (int64, the emitting SPH particle's label), ``parent`` (int32, the
  index in the entry of the resonance it comes from, -1 primordial), ``decayed`` (bool);
* ``provenance``: a TObjString, the run's ``meta`` as JSON.

In ROOT: ``particles->Draw("px", "pdg == 211")``, or ``TTreeReaderArray<double> px(reader, "px")``; in uproot:
``uproot.open("hadrons.root")["particles"].arrays()``, one awkward record per entry. Entries go in blocks of about
:data:`BASKET_HADRONS` hadrons (one basket each), in the order they were written.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from ...state import HadronList
from ._base import ListWriter, impact
from .ids import charge

SCALARS = ("event", "freeze", "block", "b")
ARRAYS = {"pdg": np.int32, "charge": np.int32, "E": np.float64, "px": np.float64, "py": np.float64,
          "pz": np.float64, "mass": np.float64, "t": np.float64, "x": np.float64, "y": np.float64, "z": np.float64,
          "source": np.int64, "parent": np.int32, "decayed": np.bool_}
BASKET_HADRONS = 200_000
"""The hadrons gathered before they are written as one basket of the ``particles`` tree."""


class RootWriter(ListWriter):
    """ifzlistfmt 04 (see the module notes)."""

    binary = True
    hadron_bytes = 96

    def _open(self, tmp: Path) -> None:
        import uproot  # lazily: only runs asking for ifzlistfmt 04 need it

        self._root_path = str(tmp)
        self._file = uproot.recreate(self._root_path)
        self._tree: Any = None
        self._pending: list[tuple[dict[str, Any], dict[str, np.ndarray]]] = []
        self._pending_hadrons = 0

    def _write(self, number: int, event: int, freeze: int, hadrons: HadronList, attrs: dict[str, Any]) -> None:
        h = hadrons
        arrays = {"pdg": h.pdg, "charge": charge(h.pdg), "E": h.p[:, 0], "px": h.p[:, 1], "py": h.p[:, 2],
                  "pz": h.p[:, 3], "mass": h.mass, "t": h.x[:, 0], "x": h.x[:, 1], "y": h.x[:, 2], "z": h.x[:, 3],
                  "source": h.source, "parent": h.parent, "decayed": h.decayed}
        scalars = {"event": event, "freeze": freeze, "block": number, "b": impact(attrs)}
        self._pending.append((scalars, {k: np.ascontiguousarray(v, dtype=ARRAYS[k]) for k, v in arrays.items()}))
        self._pending_hadrons += len(h)
        if self._pending_hadrons >= BASKET_HADRONS:
            self._flush()

    def _flush(self) -> None:
        """The entries gathered so far into the ``particles`` tree (one basket; the tree is made at the first call,
        with no entry when there is none)."""
        import awkward as ak

        if not self._pending and self._tree is not None:
            return
        counts = np.array([len(a["pdg"]) for _, a in self._pending], dtype=np.int64)
        flat = {k: np.concatenate([np.zeros(0, t)] + [a[k] for _, a in self._pending]) for k, t in ARRAYS.items()}
        hadrons = ak.unflatten(ak.zip(flat), counts)
        data: dict[str, Any] = {k: np.array([sc[k] for sc, _ in self._pending],
                                            dtype=np.float64 if k == "b" else np.int64) for k in SCALARS}
        data["hadron"] = hadrons
        if self._tree is None:
            self._tree = self._file.mktree(
                "particles", {k: v.dtype if isinstance(v, np.ndarray) else v.type for k, v in data.items()},
                title="spherio hadrons: one entry per Monte Carlo freeze-out of a full event",
                counter_name=lambda counted: "n", field_name=lambda outer, inner: inner)
        if self._pending:
            self._tree.extend(data)
        self._pending, self._pending_hadrons = [], 0

    def _finish(self) -> None:
        self._flush()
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
