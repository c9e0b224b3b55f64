"""Typed containers passed between the stages (DESIGN.md): struct-of-arrays, float64, indexed by SPH particle.

:class:`SPHState` is the fluid as SPH particles at one instant tau: what the initialisation block (config, latt,
setin) hands to the hydrodynamic evolution (solvediff), and what the evolution hands on at its end.
:class:`Particles` is the same particles at one time level of the evolution (the manual's EOM arrays at one oflg):
the SPHState columns, the EOM's evolved variables and the thermodynamics found on the way.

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

**The particle set.** Every per-particle array is a *column*: a dataclass field declared with :func:`column`
(its width, dtype, whether a split shares it among the sons, the value it starts with). :class:`ParticleSet`
gives every such class the operations the blocks need, over all its columns at once: ``take`` (a subset: removals,
the particles in the EOM), ``join`` (two sets one after the other: the IC's particles set aside below T_f),
``repeat`` (each selected row k times, the shared columns divided by k: splitting's sons, ``hydro.split``). A new
per-particle quantity (a bulk pressure, a shear tensor) is one more ``column`` field, and every operation carries
it; ``VOCABULARY`` gives each column's name in the manual, in spherio.h5 and in the fzout table.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from typing import Any, TypeVar

import numpy as np

from ._arrays import _vec


def meta(doc: str, *, width: int | None = None, dtype: type = np.float64, share: bool = False,
         fill: float | None = 0.0) -> dict[str, Any]:
    """The metadata that makes a dataclass field a per-particle array of a :class:`ParticleSet`, shape (N,) or
    (N, width), ``dtype``; ``share``: extensive, a split divides it among the sons (nu, charges, work), otherwise
    the sons copy it (intensive: u, T); ``fill``: its value where it is not given (None: the row index, for labels).
    A column that must be given: ``field(metadata=meta(...))``."""
    return {"doc": doc, "width": width, "dtype": dtype, "share": share, "fill": fill}


def column(doc: str, **kw: Any) -> Any:
    """A column that may be omitted (filled, :func:`meta`): ``name: np.ndarray = column("doc", width=3)``."""
    return field(default=None, metadata=meta(doc, **kw))


S = TypeVar("S", bound="ParticleSet")


@dataclass
class ParticleSet:
    """The operations of a struct-of-arrays set of SPH particles, over every :func:`column` field of the dataclass
    (module docstring). The other fields (tau, dim, smoothing lengths) describe the set as a whole."""

    @classmethod
    def columns(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls) if "share" in f.metadata)

    def _fix_columns(self) -> int:
        """Check and fill every column (contiguous, its dtype and shape; a missing one filled); returns N."""
        meta = {f.name: f.metadata for f in fields(self) if "share" in f.metadata}
        first = next(name for name in meta if getattr(self, name) is not None)
        n = int(np.shape(getattr(self, first))[0]) if np.ndim(getattr(self, first)) else -1
        for name, m in meta.items():
            want = (n,) if m["width"] is None else (n, m["width"])
            value = getattr(self, name)
            if value is None:
                value = np.arange(n) if m["fill"] is None else np.full(want, m["fill"])
            arr = np.ascontiguousarray(value, dtype=m["dtype"])
            if arr.shape != want:
                raise ValueError(f"{type(self).__name__}.{name} has shape {arr.shape}; expected {want}")
            setattr(self, name, arr)
        return n

    def __len__(self) -> int:
        return int(getattr(self, self.columns()[0]).shape[0])

    def take(self: S, which: np.ndarray) -> S:
        """The particles selected by an index or boolean array (copies), every column."""
        return replace(self, **{c: getattr(self, c)[which] for c in self.columns()})

    def join(self: S, other: S) -> S:
        """These particles, then ``other``'s (the set-wide fields: this set's)."""
        return replace(self, **{c: np.concatenate([getattr(self, c), getattr(other, c)])
                                for c in self.columns()})

    def evolved(self: S, **changes: Any) -> S:
        """The same set with the given fields replaced, unchecked: the evolution's hot path (a few per step), whose
        new columns are arrays it made itself with the right shapes; ``dataclasses.replace`` checks every column
        (about 50 us a call). A Particles level gets a new, empty ``cache``."""
        new = object.__new__(type(self))
        new.__dict__.update(self.__dict__)
        new.__dict__.update(changes)
        if "cache" in new.__dict__:
            new.__dict__["cache"] = {}
        return new

    def repeat(self: S, rows: np.ndarray, k: int) -> S:
        """Each of ``rows`` (indices) k times in a row, the shared columns divided by k (exactly, k a power of two:
        splitting) and the others copied."""
        inv = 1.0 / k
        out = {}
        for f in fields(self):
            if "share" in f.metadata:
                a = np.repeat(getattr(self, f.name)[rows], k, axis=0)
                out[f.name] = a * inv if f.metadata["share"] else a
        return replace(self, **out)


@dataclass
class SPHState(ParticleSet):
    """SPH particles at proper time ``tau`` [fm/c] (module docstring for the conventions and units).

    pos (N, 3): x, y [fm], eta_s; u (N, 3): u^x, u^y, tau u^eta; nu (N,): entropy per particle; nb, ns, nq (N,):
    baryon number, strangeness and electric charge per particle; dim: 2 (boost invariant, tau x y) or 3;
    hxy, het: smoothing lengths (fm, and units of eta). ``ident`` (N,) int64 labels particles across splits
    and removals (the index at creation).
    """

    tau: float
    pos: np.ndarray = field(metadata=meta("x, y [fm], eta_s", width=3))
    u: np.ndarray = field(metadata=meta("u^x, u^y, tau u^eta", width=3))
    nu: np.ndarray = field(metadata=meta("entropy per particle (per unit eta in 2+1D)", share=True))
    nb: np.ndarray = field(metadata=meta("baryon number per particle", share=True))
    ns: np.ndarray = field(metadata=meta("strangeness per particle", share=True))
    nq: np.ndarray = field(metadata=meta("electric charge per particle", share=True))
    dim: int
    hxy: float
    het: float
    ident: np.ndarray = column("label across splits and removals", dtype=np.int64, fill=None)

    def __post_init__(self) -> None:
        if self.nu is None or np.ndim(self.nu) != 1:
            raise ValueError(f"SPHState.nu has shape {np.shape(self.nu)}; expected (N,)")
        self.nu = _vec(self.nu, None, "nu")
        self._fix_columns()
        if self.dim not in (1, 2, 3):
            raise ValueError(f"SPHState.dim is {self.dim}; expected 2 or 3 (1: the Cartesian test mode)")

    @property
    def gamma(self) -> np.ndarray:
        """u^tau = sqrt(1 + |u|^2)."""
        return np.sqrt(1.0 + np.einsum("ij,ij->i", self.u, self.u))

    @property
    def total_entropy(self) -> float:
        """sum_i nu_i (per unit eta in 2+1D): conserved exactly by ideal SPH."""
        return float(np.sum(self.nu))

    def state(self) -> SPHState:
        """The SPHState columns alone (a Particles set's conserved part, shared, not copied)."""
        return SPHState(self.tau, self.pos, self.u, self.nu, self.nb, self.ns, self.nq, self.dim, self.hxy,
                        self.het, self.ident)


@dataclass
class Particles(SPHState):
    """The SPH particles at one time level of the evolution (solvediff(); the manual's EOM arrays at one oflg):
    every particle, in the EOM or not, its SPHState columns and

    mom (N, 3): the canonical momentum per unit entropy Pi = (w/s)(u^x, u^y, tau^2 u^eta) [GeV] (the manual's q);
    gamma, sigma* (N,); s [fm^-3]; e, P [GeV/fm^3]; T, mu_B, mu_S [GeV] (mu_S 0 where the EOS has no strangeness);
    cs2; phase (N,) int8; active (N,) bool, in the EOM; left_at [fm/c], the instant it left the EOM (NaN: not
    yet); work [GeV], its longitudinal work since tau0, W_i = int nu_i (w (tau u^eta)^2 + P)/sigma*_i dtau (the
    trapezoid of the steps; E + sum_i W_i is conserved, PHYSICS.md 1.8), frozen when it leaves the EOM, and rate,
    its integrand at this level (0 out of the EOM); mass, the SPH mass, the entropy at tau0 (it stays nu in ideal
    hydro; the viscous EOM makes entropy, nu grows, and the SPH sums keep the mass); bulk Pi and shear (pi^xx, pi^xy,
    pi^yy, tau pi^x eta, tau pi^y eta) [GeV/fm^3], 0 in ideal hydro.

    A particle out of the EOM carries its thermodynamics from the instant it left. A level is never written
    after it is made: a step makes the next level from new arrays (the columns it does not change are shared),
    so the three levels the freeze-out interpolates are the evolution's own objects, not copies. ``cache`` holds
    what readers derive from a level once (its cell list)."""

    mom: np.ndarray = column("canonical momentum per unit entropy Pi [GeV]", width=3)
    gamma: np.ndarray = column("u^tau", fill=1.0)
    sigma: np.ndarray = column("sigma* = tau gamma s [fm^-3]")
    s: np.ndarray = column("entropy density [fm^-3]")
    e: np.ndarray = column("energy density [GeV/fm^3]")
    P: np.ndarray = column("pressure [GeV/fm^3]")
    T: np.ndarray = column("temperature [GeV]")
    mu_B: np.ndarray = column("baryon chemical potential [GeV]")
    mu_S: np.ndarray = column("strangeness chemical potential [GeV]")
    cs2: np.ndarray = column("speed of sound squared")
    phase: np.ndarray = column("EOS phase code", dtype=np.int8)
    active: np.ndarray = column("in the EOM", dtype=np.bool_, fill=True)
    left_at: np.ndarray = column("instant it left the EOM [fm/c]", fill=np.nan)
    work: np.ndarray = column("longitudinal work since tau0 [GeV]", share=True)
    rate: np.ndarray = column("d work/d tau at this level [GeV/fm]", share=True)
    mass: np.ndarray = column("the SPH mass: the particle's entropy at tau0 (nu in ideal hydro)", share=True)
    bulk: np.ndarray = column("bulk pressure Pi [GeV/fm^3]")
    shear: np.ndarray = column("shear stress pi^xx, pi^xy, pi^yy, tau pi^x eta, tau pi^y eta [GeV/fm^3]", width=5)
    cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def by_temperature(self) -> np.ndarray:
        """Indices in decreasing temperature (indexx() of the manual)."""
        return np.argsort(-self.T, kind="stable")


@dataclass(frozen=True)
class Term:
    """One per-particle quantity under its names: the ParticleSet ``column`` (and its ``component``, None: the
    whole (N,) column), the ``manual``'s EOM array name, which is its dataset name in spherio.h5 (``ic/``,
    ``hydro/``), its ``profile`` name in the trobsrv profiles and ``evolution/`` snapshots ("": not profiled), the
    ``unit`` and the meaning."""

    column: str
    component: int | None
    manual: str
    profile: str
    unit: str
    meaning: str

    def of(self, particles: ParticleSet) -> np.ndarray:
        """Its values in a particle set, (N,)."""
        a = getattr(particles, self.column)
        return a if self.component is None else a[:, self.component]


VOCABULARY: tuple[Term, ...] = (
    Term("pos", 0, "xx", "x", "fm", "x"),
    Term("pos", 1, "yy", "y", "fm", "y"),
    Term("pos", 2, "et", "eta", "1", "space-time rapidity eta_s"),
    Term("u", 0, "ux", "ux", "1", "u^x"),
    Term("u", 1, "uy", "uy", "1", "u^y"),
    Term("u", 2, "ue", "ueta", "1", "tau u^eta"),
    Term("nu", None, "sn", "nu", "1", "entropy of the particle (per unit eta in 2+1D)"),
    Term("nb", None, "br", "", "1", "baryon number of the particle"),
    Term("ns", None, "sr", "", "1", "strangeness of the particle"),
    Term("nq", None, "qr", "", "1", "electric charge of the particle"),
    Term("ident", None, "ident", "", "1", "label across splits and removals"),
    Term("gamma", None, "gamma", "gamma", "1", "u^tau"),
    Term("sigma", None, "sigma", "sigma", "fm^-2", "SPH reference density sigma* = tau gamma s"),
    Term("s", None, "ss", "s", "fm^-3", "proper entropy density"),
    Term("e", None, "ed", "e", "GeV/fm^3", "energy density"),
    Term("P", None, "pr", "P", "GeV/fm^3", "pressure"),
    Term("T", None, "temp", "T", "GeV", "temperature"),
    Term("mu_B", None, "mb", "mub", "GeV", "baryon chemical potential"),
    Term("mu_S", None, "ms", "mus", "GeV", "strangeness chemical potential"),
    Term("cs2", None, "cs2", "cs2", "1", "speed of sound squared"),
    Term("left_at", None, "left_at", "", "fm/c", "the instant the particle left the EOM (NaN: it did not)"),
    Term("mass", None, "mass", "", "1", "the SPH mass: the entropy at tau0 (sn in ideal hydro)"),
    Term("bulk", None, "bulk", "bulk", "GeV/fm^3", "bulk pressure Pi"),
    Term("shear", 0, "pixx", "pixx", "GeV/fm^3", "shear stress pi^xx"),
    Term("shear", 1, "pixy", "pixy", "GeV/fm^3", "shear stress pi^xy"),
    Term("shear", 2, "piyy", "piyy", "GeV/fm^3", "shear stress pi^yy"),
    Term("shear", 3, "pixe", "pixe", "GeV/fm^3", "shear stress tau pi^x eta"),
    Term("shear", 4, "piye", "piye", "GeV/fm^3", "shear stress tau pi^y eta"),
)
"""The one table of particle names (docs/architecture.md, "Names"): the code's columns, the manual's EOM arrays
(xx, yy, et, sn, br, sr, qr, ss; the others in the manual's style where it has none: its freeze-out arrays say
tempfz, edfz, prfz, mfrs, msfrs for T, e, P, mu_B, mu_S) as spherio.h5 names them, and the profile names.
The freeze-out surface has its own, the manual's freeze-out arrays (:class:`FreezeoutSurface`), the same in
spherio.h5 and the fzout table."""


def datasets(particles: ParticleSet, names: tuple[str, ...] | None = None) -> dict[str, np.ndarray]:
    """The columns of a particle set under their spherio.h5 names (``VOCABULARY``'s manual names), in the table's
    order; ``names``: only these columns (default: every one the set has)."""
    have = set(particles.columns()) if names is None else set(names) & set(particles.columns())
    return {t.manual: np.ascontiguousarray(t.of(particles)) for t in VOCABULARY if t.column in have}


def vocabulary_markdown() -> str:
    """``VOCABULARY`` as the Markdown table of docs/architecture.md."""
    rows = ["| column | manual / spherio.h5 | profile | unit | meaning |", "|---|---|---|---|---|"]
    for t in VOCABULARY:
        col = t.column if t.component is None else f"{t.column}[:, {t.component}]"
        rows.append(f"| `{col}` | `{t.manual}` | {f'`{t.profile}`' if t.profile else ''} | {t.unit} | {t.meaning} |")
    return "\n".join(rows) + "\n"
