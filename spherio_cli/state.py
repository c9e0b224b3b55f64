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

from dataclasses import dataclass, field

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
    ident: np.ndarray = field(default=None)  # type: ignore[assignment]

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

    @property
    def total_entropy(self) -> float:
        """sum_i nu_i (per unit eta in 2+1D): conserved exactly by ideal SPH."""
        return float(np.sum(self.nu))
