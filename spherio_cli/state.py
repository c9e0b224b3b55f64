"""Typed containers passed between the stages (DESIGN.md): struct-of-arrays, float64, indexed by SPH particle.

:class:`SPHState` is the fluid as SPH particles at one instant tau: what the initialisation block (config, latt,
setin) hands to the hydrodynamic evolution (solvediff), and what the evolution keeps from step to step.

Coordinates are Milne (tau, x, y, eta_s). A particle's position is ``pos[i] = (x, y, eta)`` [fm, fm, 1]; in a
boost-invariant 2+1D state (``dim == 2``) eta is 0 for every particle and stands for the whole rapidity axis,
every extensive quantity then being per unit eta. The flow is ``u[i] = (u^x, u^y, tau u^eta)``: the spatial
components of the four-velocity in the local orthonormal frame (dimensionless; the third is 0 in Bjorken flow),
so gamma = sqrt(1 + |u|^2) = u^tau.

SPH (PHYSICS.md 1.2): each particle carries a fixed entropy ``nu[i]`` (SPheRIO's nu, "the SPH mass" of the
entropy representation), and fixed baryon, strangeness and electric charge ``nb, ns, nq`` (per particle, not
densities). The reference density is sigma* = tau gamma s: sum_b nu_b W(r_ab; h) = sigma*_a, so the entropy
density is s = sigma*/(gamma tau) and the baryon density n_B = s nb/nu. The smoothing lengths are ``hxy``
(transverse, fm) and ``het`` (in eta; unused in 2+1D).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import ClassVar

import numpy as np


def _vec(a: object, n: int | None, name: str, width: int | None = None) -> np.ndarray:
    arr = np.ascontiguousarray(a, dtype=np.float64)
    want = (n,) if width is None else (n, width)
    if arr.ndim != len(want) or (n is not None and arr.shape[0] != n) or (width is not None and arr.shape[1] != width):
        raise ValueError(f"SPHState.{name} has shape {arr.shape}; expected {want}")
    return arr


@dataclass
class SPHState:
    """SPH particles at proper time ``tau`` [fm/c] (module docstring for the conventions and units).

    pos (N, 3): x, y [fm], eta_s; u (N, 3): u^x, u^y, tau u^eta; nu (N,): entropy per particle; nb, ns, nq (N,):
    baryon number, strangeness and electric charge per particle; dim: 2 (boost invariant, tau x y) or 3;
    hxy, het: smoothing lengths (fm, and units of eta). ``ident`` (N,) int64 labels particles across splits
    and removals (the index at creation).
    """

    tau: float
    pos: np.ndarray
    u: np.ndarray
    nu: np.ndarray
    nb: np.ndarray
    ns: np.ndarray
    nq: np.ndarray
    dim: int
    hxy: float
    het: float
    ident: np.ndarray = field(default=None)  # type: ignore[arg-type]  # None: 0 .. N-1

    def __post_init__(self) -> None:
        n = np.asarray(self.nu).shape[0] if np.ndim(self.nu) == 1 else None
        self.nu = _vec(self.nu, n, "nu")
        n = self.nu.shape[0]
        self.pos, self.u = _vec(self.pos, n, "pos", 3), _vec(self.u, n, "u", 3)
        self.nb, self.ns, self.nq = _vec(self.nb, n, "nb"), _vec(self.ns, n, "ns"), _vec(self.nq, n, "nq")
        if self.ident is None:
            self.ident = np.arange(n, dtype=np.int64)
        self.ident = np.ascontiguousarray(self.ident, dtype=np.int64)
        if self.ident.shape != (n,):
            raise ValueError(f"SPHState.ident has shape {self.ident.shape}; expected ({n},)")
        if self.dim not in (1, 2, 3):
            raise ValueError(f"SPHState.dim is {self.dim}; expected 2 or 3 (1: the Cartesian test mode)")

    def __len__(self) -> int:
        return int(self.nu.shape[0])

    @property
    def gamma(self) -> np.ndarray:
        """u^tau = sqrt(1 + |u|^2)."""
        return np.sqrt(1.0 + np.einsum("ij,ij->i", self.u, self.u))

    def take(self, which: np.ndarray) -> SPHState:
        """The particles selected by an index or boolean array (copies)."""
        return SPHState(self.tau, self.pos[which], self.u[which], self.nu[which], self.nb[which], self.ns[which],
                        self.nq[which], self.dim, self.hxy, self.het, self.ident[which])

    def join(self, other: SPHState) -> SPHState:
        """These particles, then ``other``'s (the same tau, dim and smoothing lengths: this state's)."""
        pos, u, nu, nb, ns, nq = (np.concatenate([getattr(self, k), getattr(other, k)])
                                  for k in ("pos", "u", "nu", "nb", "ns", "nq"))
        return SPHState(self.tau, pos, u, nu, nb, ns, nq, self.dim, self.hxy, self.het,
                        np.concatenate([self.ident, other.ident]))

    @property
    def total_entropy(self) -> float:
        """sum_i nu_i (per unit eta in 2+1D): conserved exactly by ideal SPH."""
        return float(np.sum(self.nu))


SURFACE_KINDS = {0: "thermal (Cooper-Frye at tempfzout)", 1: "initial surface (below tempfzout at tau0)",
                 2: "continuous emission", 3: "end of the evolution (still in the fluid)",
                 4: "isolated (no SPH neighbour left: out of the fluid above tempfzout)"}
"""``FreezeoutSurface.kind`` codes: how each SPH particle froze out."""

XN_SCENARIOS = {1: ("hadron boundary", "hyperons", "surface"), 2: ("QGP boundary", "hyperons", "surface"),
                3: ("tempqmout", "hyperons", "surface"), 4: ("tempqmout", "hyperons", "chemistry"),
                5: ("tempqmout", "Omega", "chemistry"), 6: ("tempqmout", "all", "chemistry")}
"""iquimmode -> (where the chemical freeze-out point of each SPH particle is, which hadrons it is for, its role:
"surface", they are emitted from it, or "chemistry", it fixes their abundances and they are emitted from the
thermal surface). freezeout/chemical.py records the points, emission/chemistry.py reads them."""


@dataclass
class FreezeoutSurface:
    """The freeze-out surface, one element per frozen-out SPH particle (lssf(); the manual's freeze-out arrays).

    Milne coordinates, covariant four-vectors in the order (tau, x, y, eta). Per element:

    - ``xfrs`` (N, 4): the freeze-out point tau [fm/c], x, y [fm], eta_s;
    - ``ufrs`` (N, 3): the flow u^x, u^y, tau u^eta there (``rfrs`` (N, 3) = beta, phi, alpha derives from it);
    - ``snfz``, ``bnfz`` (N,): the SPH particle's entropy and baryon number (per unit eta in 2+1D);
    - ``ssfz``, ``bbfz``, ``edfz``, ``prfz`` (N,): s, n_B [fm^-3], e, P [GeV/fm^3];
    - ``tempfz``, ``mfrs``, ``msfrs`` (N,): T, mu_B, mu_S [GeV];
    - ``nrfz`` (N, 4): the unit normal n_mu (covariant; time-like when n_tau > 0);
    - ``sfrs`` (N, 4): dSigma_mu = (nu/s) n_mu/(n.u) [fm^3], so that s u^mu dSigma_mu = nu (PHYSICS.md 1.9);
    - ``ppfz`` (N,): the escape probability of continuous emission when the element was emitted (0 otherwise);
    - ``kind`` (N,) int8 (``SURFACE_KINDS``), ``ident`` (N,) int64 the SPH particle's label;
    - chemical freeze-out (``switch quimfz on``), where ``hasxn``: ``xfrsxn`` (N, 4), ``ufrsxn`` (N, 3),
      ``tempfrsxn``, ``mfrsxn``, ``msfrsxn`` (N,), ``nrfzxn``, ``sfrsxn`` (N, 4) at the chemical freeze-out point.

    ``dim`` (2: boost invariant, every element stands for the whole eta axis; 3) and ``tempfzout`` [GeV] describe the
    surface as a whole.
    """

    dim: int
    tempfzout: float
    xfrs: np.ndarray
    ufrs: np.ndarray
    snfz: np.ndarray
    bnfz: np.ndarray
    ssfz: np.ndarray
    bbfz: np.ndarray
    edfz: np.ndarray
    prfz: np.ndarray
    tempfz: np.ndarray
    mfrs: np.ndarray
    msfrs: np.ndarray
    nrfz: np.ndarray
    sfrs: np.ndarray
    ppfz: np.ndarray
    kind: np.ndarray
    ident: np.ndarray
    hasxn: np.ndarray
    xfrsxn: np.ndarray
    ufrsxn: np.ndarray
    tempfrsxn: np.ndarray
    mfrsxn: np.ndarray
    msfrsxn: np.ndarray
    nrfzxn: np.ndarray
    sfrsxn: np.ndarray

    VECTORS4 = ("xfrs", "nrfz", "sfrs", "xfrsxn", "nrfzxn", "sfrsxn")
    VECTORS3 = ("ufrs", "ufrsxn")
    INTS: ClassVar[dict[str, type]] = {"kind": np.int8, "ident": np.int64, "hasxn": np.bool_}

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The per-element arrays, in the order of the fields."""
        return tuple(f.name for f in fields(cls) if f.name not in ("dim", "tempfzout"))

    def __post_init__(self) -> None:
        n = int(np.asarray(self.snfz).shape[0])
        for name in self.names():
            dtype = self.INTS.get(name, np.float64)
            width = 4 if name in self.VECTORS4 else 3 if name in self.VECTORS3 else None
            arr: np.ndarray = np.ascontiguousarray(getattr(self, name), dtype=dtype)
            want = (n,) if width is None else (n, width)
            if arr.shape != want:
                raise ValueError(f"FreezeoutSurface.{name} has shape {arr.shape}; expected {want}")
            setattr(self, name, arr)
        if self.dim not in (1, 2, 3):
            raise ValueError(f"FreezeoutSurface.dim is {self.dim}; expected 2 or 3")

    def __len__(self) -> int:
        return int(self.snfz.shape[0])

    OPTIONAL: ClassVar[tuple[str, ...]] = ("bnfz", "bbfz", "mfrs", "msfrs", "ppfz", "kind", "ident", "hasxn", "xfrsxn",
                                           "ufrsxn", "tempfrsxn", "mfrsxn", "msfrsxn", "nrfzxn", "sfrsxn")
    """The arrays :meth:`of` fills in when they are not given: zero charges and chemical potentials, no escape
    probability, kind 0 (thermal), ident 0..N-1, and no chemical freeze-out point."""

    @classmethod
    def of(cls, dim: int, tempfzout: float, **arrays: np.ndarray) -> FreezeoutSurface:
        """A surface from the arrays that describe it (``xfrs ufrs snfz ssfz edfz prfz tempfz nrfz sfrs``), the
        :data:`OPTIONAL` ones defaulted; a name that is not a field is a TypeError."""
        unknown = set(arrays) - set(cls.names())
        if unknown:
            raise TypeError(f"FreezeoutSurface.of: no array {', '.join(sorted(unknown))}")
        missing = [name for name in cls.names() if name not in arrays and name not in cls.OPTIONAL]
        if missing:
            raise TypeError(f"FreezeoutSurface.of: {', '.join(missing)} must be given")
        n = int(np.asarray(arrays["snfz"]).shape[0])
        for name in cls.OPTIONAL:
            if name not in arrays:
                width = (4,) if name in cls.VECTORS4 else (3,) if name in cls.VECTORS3 else ()
                arrays[name] = np.arange(n) if name == "ident" else np.zeros((n, *width), cls.INTS.get(name, float))
        return cls(dim, tempfzout, **arrays)

    @classmethod
    def empty(cls, dim: int, tempfzout: float) -> FreezeoutSurface:
        z: dict[str, np.ndarray] = {
            name: np.zeros((0, 4) if name in cls.VECTORS4 else (0, 3) if name in cls.VECTORS3 else (0,),
                           dtype=cls.INTS.get(name, np.float64)) for name in cls.names()}
        return cls(dim, tempfzout, **z)

    @classmethod
    def concatenate(cls, parts: list[FreezeoutSurface]) -> FreezeoutSurface:
        """The elements of several surfaces of the same dim and tempfzout, in order."""
        if not parts:
            raise ValueError("FreezeoutSurface.concatenate: no surface given")
        first = parts[0]
        arrays = {name: np.concatenate([getattr(p, name) for p in parts]) for name in cls.names()}
        return cls(first.dim, first.tempfzout, **arrays)

    def arrays(self) -> dict[str, np.ndarray]:
        """The per-element arrays by name (the HDF5 datasets of ``/events/N/freezeout``)."""
        return {name: getattr(self, name) for name in self.names()}

    @property
    def rfrs(self) -> np.ndarray:
        """(N, 3): beta = asinh(u_T) (transverse fluid rapidity), phi = atan2(u^y, u^x), alpha = eta_s +
        atanh(tau u^eta/u^tau) (longitudinal fluid rapidity), the manual's velocity variables."""
        ut = np.hypot(self.ufrs[:, 0], self.ufrs[:, 1])
        gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", self.ufrs, self.ufrs))
        return np.column_stack([np.arcsinh(ut), np.arctan2(self.ufrs[:, 1], self.ufrs[:, 0]),
                                self.xfrs[:, 3] + np.arctanh(self.ufrs[:, 2] / gamma)])

    @property
    def u_contravariant(self) -> np.ndarray:
        """(N, 4): u^mu = (gamma, u^x, u^y, u^eta) with u^eta = (tau u^eta)/tau [1, 1, 1, fm^-1]."""
        gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", self.ufrs, self.ufrs))
        return np.column_stack([gamma, self.ufrs[:, 0], self.ufrs[:, 1], self.ufrs[:, 2] / self.xfrs[:, 0]])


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
