"""The freeze-out surface: one element per frozen-out SPH particle, under the manual's freeze-out arrays (lssf())."""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import ClassVar

import numpy as np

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


def shear_tensor(u: np.ndarray, pifz: np.ndarray) -> np.ndarray:
    """(N, 4, 4): pi^{mu nu} in the local frame (tau, x, y, eta-hat; eta-hat components tau times the Milne ones) from
    the five evolved components ``pifz`` (N, 5) = pi^xx, pi^xy, pi^yy, tau pi^x eta, tau pi^y eta and the flow u (N,
    3) = u^x, u^y, tau u^eta: tau^2 pi^{eta eta} from tracelessness, pi^{tau i} = pi^{ij} u^j/gamma, pi^{tau tau} =
    pi^{tau i} u^i/gamma (u_mu pi^{mu nu} = 0, pi^mu_mu = 0)."""
    u = np.asarray(u, dtype=float)
    pf = np.asarray(pifz, dtype=float)
    n = u.shape[0]
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    sp = np.zeros((n, 3, 3))
    for k, (i, j) in enumerate(((0, 0), (0, 1), (1, 1), (0, 2), (1, 2))):
        sp[:, i, j] = sp[:, j, i] = pf[:, k]
    # u.pi.u/gamma^2 = pi^xx + pi^yy + pi^ee, solved for pi^ee (its own term moved to the left)
    rest = np.einsum("ni,nij,nj->n", u, sp, u) / gamma**2 - pf[:, 0] - pf[:, 2]
    sp[:, 2, 2] = rest / (1.0 - u[:, 2] ** 2 / gamma**2)
    full = np.zeros((n, 4, 4))
    full[:, 1:, 1:] = sp
    p0 = np.einsum("nij,nj->ni", sp, u) / gamma[:, None]
    full[:, 0, 1:], full[:, 1:, 0] = p0, p0
    full[:, 0, 0] = np.einsum("ni,ni->n", p0, u) / gamma
    return full


def inverse_reynolds(e: np.ndarray, P: np.ndarray, u: np.ndarray, bulk: np.ndarray,
                     pifz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The inverse Reynolds numbers sqrt(pi_{mu nu} pi^{mu nu})/(e + P) and |Pi|/(e + P) (N,) of a viscous fluid:
    e, P, bulk [GeV/fm^3] (N,), u (N, 3) and pifz (N, 5) as in :func:`shear_tensor`; 0 where e + P = 0."""
    metric = np.array([1.0, -1.0, -1.0, -1.0])
    full = shear_tensor(u, pifz)
    square = np.einsum("nab,a,b,nab->n", full, metric, metric, full)
    w = np.asarray(e, dtype=float) + np.asarray(P, dtype=float)
    safe = np.where(w > 0, w, 1.0)
    return (np.where(w > 0, np.sqrt(np.maximum(square, 0.0)) / safe, 0.0),
            np.where(w > 0, np.abs(np.asarray(bulk, dtype=float)) / safe, 0.0))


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
      ``tempfrsxn``, ``mfrsxn``, ``msfrsxn`` (N,), ``nrfzxn``, ``sfrsxn`` (N, 4) at the chemical freeze-out point;
    - the viscous stresses there (``iviscosity 02/03``; 0 in ideal hydro): ``bulkfz`` (N,) the bulk pressure Pi and
      ``pifz`` (N, 5) the shear stress pi^xx, pi^xy, pi^yy, tau pi^x eta, tau pi^y eta [GeV/fm^3] (the other
      components from u_mu pi^{mu nu} = 0 and pi^mu_mu = 0).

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
    bulkfz: np.ndarray = field(default=None)  # type: ignore[arg-type]  # None: 0 (ideal hydro)
    pifz: np.ndarray = field(default=None)  # type: ignore[arg-type]

    VECTORS4 = ("xfrs", "nrfz", "sfrs", "xfrsxn", "nrfzxn", "sfrsxn")
    VECTORS3 = ("ufrs", "ufrsxn")
    VECTORS5 = ("pifz",)

    @classmethod
    def width(cls, name: str) -> tuple[int, ...]:
        """The shape of one element's value of the array ``name``: (), (3,), (4,) or (5,)."""
        return (4,) if name in cls.VECTORS4 else (3,) if name in cls.VECTORS3 else (5,) if name in cls.VECTORS5 \
            else ()
    INTS: ClassVar[dict[str, type]] = {"kind": np.int8, "ident": np.int64, "hasxn": np.bool_}

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The per-element arrays, in the order of the fields."""
        return tuple(f.name for f in fields(cls) if f.name not in ("dim", "tempfzout"))

    def __post_init__(self) -> None:
        n = int(np.asarray(self.snfz).shape[0])
        for name in ("bulkfz", "pifz"):  # the viscous stresses, 0 where not given
            if getattr(self, name) is None:
                setattr(self, name, np.zeros((n, *self.width(name))))
        for name in self.names():
            dtype = self.INTS.get(name, np.float64)
            arr: np.ndarray = np.ascontiguousarray(getattr(self, name), dtype=dtype)
            want = (n, *self.width(name))
            if arr.shape != want:
                raise ValueError(f"FreezeoutSurface.{name} has shape {arr.shape}; expected {want}")
            setattr(self, name, arr)
        if self.dim not in (1, 2, 3):
            raise ValueError(f"FreezeoutSurface.dim is {self.dim}; expected 2 or 3")

    def __len__(self) -> int:
        return int(self.snfz.shape[0])

    OPTIONAL: ClassVar[tuple[str, ...]] = ("bnfz", "bbfz", "mfrs", "msfrs", "ppfz", "kind", "ident", "hasxn", "xfrsxn",
                                           "ufrsxn", "tempfrsxn", "mfrsxn", "msfrsxn", "nrfzxn", "sfrsxn", "bulkfz",
                                           "pifz")
    """The arrays :meth:`of` fills in when they are not given: zero charges and chemical potentials, no escape
    probability, kind 0 (thermal), ident 0..N-1, no chemical freeze-out point, and no viscous stress."""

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
                arrays[name] = np.arange(n) if name == "ident" else np.zeros((n, *cls.width(name)),
                                                                             cls.INTS.get(name, float))
        return cls(dim, tempfzout, **arrays)

    @classmethod
    def empty(cls, dim: int, tempfzout: float) -> FreezeoutSurface:
        z: dict[str, np.ndarray] = {
            name: np.zeros((0, *cls.width(name)), dtype=cls.INTS.get(name, np.float64)) for name in cls.names()}
        return cls(dim, tempfzout, **z)

    @classmethod
    def concatenate(cls, parts: list[FreezeoutSurface]) -> FreezeoutSurface:
        """The elements of several surfaces of the same dim and tempfzout, in order."""
        if not parts:
            raise ValueError("FreezeoutSurface.concatenate: no surface given")
        first = parts[0]
        arrays = {name: np.concatenate([getattr(p, name) for p in parts]) for name in cls.names()}
        return cls(first.dim, first.tempfzout, **arrays)

    def shear_tensor(self) -> np.ndarray:
        """(N, 4, 4): pi^{mu nu} of each element in the local frame (:func:`shear_tensor`)."""
        return shear_tensor(self.ufrs, self.pifz)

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
