"""The hadrons of one Monte Carlo freeze-out (evgen()), struct-of-arrays."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._arrays import _vec


@dataclass
class HadronList:
    """The hadrons of one Monte Carlo freeze-out (evgen(); DESIGN.md), struct-of-arrays, one row per hadron.

    - ``pdg`` (N,) int64: PDG Monte Carlo code (writers translate to their format's ids);
    - ``x`` (N, 4): t, x, y, z [fm/c, fm] of the production point (Cartesian; from Milne t = tau cosh eta_s,
      z = tau sinh eta_s), the emitting SPH particle's freeze-out point, or the decay point;
    - ``p`` (N, 4): E, px, py, pz [GeV];
    - ``mass`` (N,) [GeV]: the hadron's mass (a resonance's drawn from its Breit-Wigner);
    - ``source`` (N,) int64: the label (``ident``) of the emitting SPH particle;
    - ``parent`` (N,) int64: the row of the resonance it comes from, -1 for a primordial hadron;
    - ``decayed`` (N,) bool: the row decayed (a resonance): the final state is the rows with ``~decayed``.
    """

    pdg: np.ndarray
    x: np.ndarray
    p: np.ndarray
    mass: np.ndarray
    source: np.ndarray
    parent: np.ndarray
    decayed: np.ndarray

    def __post_init__(self) -> None:
        n = int(np.asarray(self.pdg).shape[0])
        self.pdg = np.ascontiguousarray(self.pdg, dtype=np.int64)
        self.x, self.p = _vec(self.x, n, "x", 4), _vec(self.p, n, "p", 4)
        self.mass = _vec(self.mass, n, "mass")
        self.source = np.ascontiguousarray(self.source, dtype=np.int64)
        self.parent = np.ascontiguousarray(self.parent, dtype=np.int64)
        self.decayed = np.ascontiguousarray(self.decayed, dtype=bool)
        for name in ("pdg", "source", "parent", "decayed"):
            if getattr(self, name).shape != (n,):
                raise ValueError(f"HadronList.{name} has shape {getattr(self, name).shape}; expected ({n},)")

    def __len__(self) -> int:
        return int(self.pdg.shape[0])

    @classmethod
    def empty(cls) -> HadronList:
        return cls(np.zeros(0, np.int64), np.zeros((0, 4)), np.zeros((0, 4)), np.zeros(0), np.zeros(0, np.int64),
                   np.zeros(0, np.int64), np.zeros(0, bool))

    def take(self, which: np.ndarray) -> HadronList:
        """The rows selected (boolean mask or indices); parent links into rows not taken become -1 (kept rows
        renumbered)."""
        idx = np.nonzero(which)[0] if np.asarray(which).dtype == bool else np.asarray(which, dtype=np.int64)
        new = np.full(len(self), -1, dtype=np.int64)
        new[idx] = np.arange(idx.size)
        parent = np.where(self.parent[idx] >= 0, new[np.maximum(self.parent[idx], 0)], -1)
        return HadronList(self.pdg[idx], self.x[idx], self.p[idx], self.mass[idx], self.source[idx], parent,
                          self.decayed[idx])

    @property
    def final(self) -> HadronList:
        """The hadrons that did not decay."""
        return self.take(~self.decayed)

    @property
    def primordial(self) -> HadronList:
        """The hadrons of the freeze-out surface itself (parent -1)."""
        return self.take(self.parent < 0)

    def arrays(self) -> dict[str, np.ndarray]:
        """The HDF5 datasets of ``/events/N/hadrons/FFF`` (DESIGN.md)."""
        return {"pdg": self.pdg, "x": self.x, "p": self.p, "mass": self.mass, "source": self.source,
                "parent": self.parent, "decayed": self.decayed}

    @property
    def pt(self) -> np.ndarray:
        return np.hypot(self.p[:, 1], self.p[:, 2])

    @property
    def rapidity(self) -> np.ndarray:
        return 0.5 * np.log((self.p[:, 0] + self.p[:, 3]) / (self.p[:, 0] - self.p[:, 3]))

    @property
    def pseudorapidity(self) -> np.ndarray:
        pabs = np.sqrt(self.p[:, 1] ** 2 + self.p[:, 2] ** 2 + self.p[:, 3] ** 2)
        return np.arctanh(np.clip(self.p[:, 3] / np.where(pabs > 0, pabs, 1.0), -1 + 1e-16, 1 - 1e-16))

    @classmethod
    def concatenate(cls, parts: list[HadronList]) -> HadronList:
        """Lists one after the other, parent links shifted with their rows."""
        if not parts:
            return cls.empty()
        offsets = np.cumsum([0] + [len(p) for p in parts[:-1]])
        parent = np.concatenate([np.where(p.parent >= 0, p.parent + o, -1) for p, o in zip(parts, offsets,
                                                                                             strict=True)])
        return cls(np.concatenate([p.pdg for p in parts]), np.concatenate([p.x for p in parts]),
                   np.concatenate([p.p for p in parts]), np.concatenate([p.mass for p in parts]),
                   np.concatenate([p.source for p in parts]), parent, np.concatenate([p.decayed for p in parts]))
