"""The species table as struct-of-arrays (:class:`SpeciesTable`), what its readers share: the packaged and shared
format (:mod:`.species`) and SMASH's files (:mod:`.smash`) both build one."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

PHOTON = 22
MAX_DAUGHTERS = 5
BW_WIDTHS = 4.0
"""A resonance's Breit-Wigner mass distribution spans m0 -+ BW_WIDTHS widths (frzout's), cut below at its threshold:
the sampler (thermal.bw_nodes), the decays' daughters (emission/decays.py) and :attr:`SpeciesTable.threshold`."""


def frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class SpeciesTable:
    """The species table as struct-of-arrays (index ``i`` = species, ``j`` = decay channel); read-only numpy arrays.

    Per species (shape ``(n,)``): ``pdg`` (int64, PDG Monte Carlo code), ``names`` (tuple of str), ``mass`` and
    ``width`` [GeV] (float64), ``g`` (int64, spin degeneracy 2J+1 as read; the degeneracy to use in
    thermodynamics, isospin members being separate species), ``g_isospin`` (2I+1 as read, informative only), ``B``,
    ``S``, ``C``, ``bottom``, ``Q`` (int64 charges; see :mod:`.species` on ``bottom``), ``stat`` (int64, +1 boson,
    -1 fermion, from 2J+1 odd/even), ``threshold`` [GeV] (float64, the lowest mass a resonance can decay at, see
    :func:`read_species`), ``decay_start`` and ``decay_count`` (int64, CSR offsets into the channel arrays).

    Per decay channel (shape ``(n_channels,)``): ``branching`` (float64), ``n_body`` (int64, number of daughters,
    1..5), ``below_threshold`` (bool, ``n_body = -2`` in the file), ``daughters`` (int64, shape ``(n_channels, 5)``,
    PDG codes, 0 for unused). Channel ``j`` of species ``i`` is ``decay_start[i] + j`` for ``j < decay_count[i]``,
    the layout numba kernels take as plain arrays.

    Derived masks (bool, ``(n,)``): :attr:`is_baryon`, :attr:`stable` (one 1-body decay to itself), :attr:`hadron`
    (the mesons and baryons: the hadron resonance gas sums over these), :attr:`is_antibaryon` (built by the reader);
    and :attr:`lowest` (float64), the lowest mass a hadron of each species is given.
    """

    pdg: np.ndarray
    names: tuple[str, ...]
    mass: np.ndarray
    width: np.ndarray
    g: np.ndarray
    g_isospin: np.ndarray
    B: np.ndarray
    S: np.ndarray
    C: np.ndarray
    bottom: np.ndarray
    Q: np.ndarray
    stat: np.ndarray
    threshold: np.ndarray
    decay_start: np.ndarray
    decay_count: np.ndarray
    branching: np.ndarray
    n_body: np.ndarray
    below_threshold: np.ndarray
    daughters: np.ndarray
    source: str = ""
    _index: dict[int, int] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        index = {int(p): i for i, p in enumerate(self.pdg)}
        if len(index) != len(self.pdg):
            raise ValueError("duplicate pdg codes in a species table")
        object.__setattr__(self, "_index", index)

    def __len__(self) -> int:
        return len(self.pdg)

    def __repr__(self) -> str:
        return f"SpeciesTable({len(self)} species, {len(self.branching)} decay channels, source={self.source!r})"

    def __contains__(self, pdg: object) -> bool:
        return isinstance(pdg, (int, np.integer)) and int(pdg) in self._index

    def index(self, pdg: int) -> int:
        """The row of PDG code ``pdg``; ``KeyError`` if the table has no such species."""
        try:
            return self._index[int(pdg)]
        except KeyError:
            raise KeyError(f"no species with pdg code {pdg} in {self.source or 'the table'}") from None

    def channels(self, i: int) -> slice:
        """The decay channels of species row ``i``, as a slice of the channel arrays."""
        start = int(self.decay_start[i])
        return slice(start, start + int(self.decay_count[i]))

    @property
    def is_baryon(self) -> np.ndarray:
        """Baryons and antibaryons (B != 0)."""
        return self.B != 0

    @property
    def is_antibaryon(self) -> np.ndarray:
        """Antibaryons (B < 0), the rows the reader built."""
        return self.B < 0

    @property
    def hadron(self) -> np.ndarray:
        """The mesons and baryons (codes of three digits or more): every species but the photon in the packaged
        table, and not the leptons of SMASH's (:mod:`.smash`). The hadron resonance gas (thermal.hrg) and the
        emission sum over these only."""
        return np.abs(self.pdg) >= 100

    @property
    def stable(self) -> np.ndarray:
        """Species whose only "decay" is the 1-body decay to themselves."""
        first = self.decay_start
        return (self.decay_count == 1) & (self.n_body[first] == 1) & (self.daughters[first, 0] == self.pdg)

    @property
    def lowest(self) -> np.ndarray:
        """The lower end of each species' Breit-Wigner, max(threshold, m0 - BW_WIDTHS width); the pole mass where
        the threshold is not below it (zero width, stable): the lowest mass the sampler and the decays give it."""
        return lowest_mass(self.mass, self.width, self.threshold)


def lowest_mass(mass: ArrayLike, width: ArrayLike, threshold: ArrayLike) -> np.ndarray:
    """The lower end of a Breit-Wigner, max(threshold, m0 - BW_WIDTHS width), or the pole mass where the threshold
    is not below it: :attr:`SpeciesTable.lowest` and :func:`thresholds`'s daughters."""
    m, w, t = (np.asarray(a, dtype=np.float64) for a in (mass, width, threshold))
    return np.where(t >= m, m, np.maximum(t, m - BW_WIDTHS * w))


def thresholds(pdg: np.ndarray, mass: np.ndarray, width: np.ndarray, start: np.ndarray, count: np.ndarray,
                n_body: np.ndarray, daughters: np.ndarray) -> np.ndarray:
    """min over channels of the sum of the daughters' lowest masses (:func:`.species.read_species`); a species of zero
    width counts its pole mass."""
    index = {int(p): i for i, p in enumerate(pdg)}
    out = np.full(len(pdg), np.nan)
    visiting: set[int] = set()

    def thr(i: int) -> float:
        if not np.isnan(out[i]):
            return float(out[i])
        if width[i] == 0.0 or i in visiting:
            out[i] = mass[i]
            return float(mass[i])
        visiting.add(i)
        best = np.inf
        for j in range(start[i], start[i] + count[i]):
            best = min(best, sum(lowest(index[int(d)]) for d in daughters[j, : n_body[j]]))
        visiting.discard(i)
        out[i] = min(best, mass[i])
        return float(out[i])

    def lowest(i: int) -> float:
        """The lowest mass the decays give a daughter: its Breit-Wigner's lower end."""
        return float(lowest_mass(mass[i], width[i], thr(i)))

    for i in range(len(pdg)):
        thr(i)
    return out
