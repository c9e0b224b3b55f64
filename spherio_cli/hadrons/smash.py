"""SMASH's hadron list as spherio's species table (pdtable() from SMASH's ``particles.txt`` and ``decaymodes.txt``).

``fname hadrons`` may name SMASH's input folder, or its ``particles.txt`` (``decaymodes.txt`` is read from the same
folder), so that the hadrons spherio emits at the freeze-out are the species SMASH propagates, with SMASH's masses,
widths, codes and branching ratios: a hydro + SMASH hybrid then samples and decays one hadron gas. The files are
read as SMASH reads them (``ParticleType::create_type_list`` and ``DecayModes::load_decaymodes``):

``particles.txt``: ``NAME MASS[GeV] WIDTH[GeV] PARITY PDG [PDG ...]``, one line per isospin multiplet, ``#`` to the end
of a line a comment. Each code is a state; a multiplet of more than one code names its states by their charge
(``ρ⁰ ρ⁺``); a code with an antiparticle (:func:`.pdgcode.has_antiparticle`) adds it, named with the charge reversed
and, for a baryon, strange or charmed state, a bar (``K̅⁰``, ``N̅⁻``, ``Λ̅``; ``π⁻`` is the antiparticle of ``π⁺``).
An isospin multiplet is the set of states whose names are equal without the charge (``π``: ``π⁰ π⁺ π⁻``; ``K̅``:
``K̅⁰ K̅⁻``), its isospin ``(number of states - 1)/2``. Charges, B, S, C, bottom, 2J+1 and I_3 come from the codes
(:mod:`.pdgcode`).

``decaymodes.txt``: a line with one name opens the decays of that multiplet; each line after it is
``RATIO L NAME NAME [NAME]``. Where every daughter names a hadron multiplet, the line stands for every charge
combination, each mother state getting ``RATIO`` times the squared isospin Clebsch-Gordan coefficient (two daughters:
``<I1 I3_1 I2 I3_2|I I3>^2``; three: the pair coupled first to the one isospin that can reach the mother's, as in
SMASH's ``isospin_clebsch_gordan_sqr_3to1``). Where a daughter names one state (``K⁺``, ``π⁰``, ``γ``), the line
is given as it is to each mother state of the daughters' charge. Identical channels of a state are added; each
state's ratios are then renormalised to 1; the anti-multiplet gets the conjugate channels (a daughter replaced by its
antiparticle where it has one). Refused as SMASH refuses them: an unknown name, a line forbidden by isospin or
charge, a multiplet listed twice, an unstable state without decays, a channel whose daughters' lowest masses are not
below the mother's pole mass (SMASH's Manley-Saleski condition). Not checked: the angular momentum L and the parity
(spherio's decays are isotropic and do not use them).

Stable: a state of width below 1e-5 GeV (SMASH's ``width_cutoff``: pi, K, eta, N, Lambda, Sigma, Xi, Omega, the
charm and bottom ground states) is stable, at its pole mass (width 0 in the table), its listed decays (the
electromagnetic and weak ones SMASH disables) not used. The photon and the leptons are species but no hadrons: the
emission samples hadrons only (:attr:`~.species.SpeciesTable.hadron`). Light nuclei (codes ``10LZZZAAAI``, commented
out in SMASH's default file) are refused: spherio samples none.

What differs from SMASH itself: SMASH gives a resonance mass-dependent partial widths (Manley-Saleski); spherio's
decays use the pole branching ratios, as for its packaged table (emission/decays.py).
"""

from __future__ import annotations

import logging
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import Position, UserError
from . import pdgcode
from .table import BW_WIDTHS, MAX_DAUGHTERS, PHOTON, SpeciesTable, frozen, thresholds

log = logging.getLogger("spherio")

PARTICLES = "particles.txt"
DECAYMODES = "decaymodes.txt"
WIDTH_CUTOFF = 1e-5
"""GeV: a state of smaller width is stable (SMASH's ``ParticleType::width_cutoff``)."""
RENORMALIZE_BELOW = 1e-6
"""Ratios of a state adding up to within this of 1 are kept as they are (SMASH's ``really_small``)."""

_CHARGE = {2: "⁺⁺", 1: "⁺", 0: "⁰", -1: "⁻", -2: "⁻⁻"}
_SUFFIXES = ("⁺⁺", "⁺", "⁻⁻", "⁻", "⁰")  # in SMASH's order of testing
_REVERSED = {"⁺⁺": "⁻⁻", "⁺": "⁻", "⁻⁻": "⁺⁺", "⁻": "⁺", "⁰": "⁰"}
_BAR = "\u0305"
_TOKEN = re.compile(r"\S+")
_INT = re.compile(r"[+-]?[0-9]+")
_FLOAT = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?")


@dataclass
class _State:
    name: str
    pdg: int
    mass: float
    width: float
    line: int
    col: int
    modes: dict[tuple[int, ...], float] = field(default_factory=dict)
    mode_lines: dict[tuple[int, ...], int] = field(default_factory=dict)

    @property
    def stable(self) -> bool:
        return self.width < WIDTH_CUTOFF


def _error(file: str, line: int, col: int, problem: str, expected: str = "", suggestion: str = "") -> UserError:
    return UserError(Position(file, line, col), problem, expected, suggestion)


def _lines(text: str) -> Iterator[tuple[int, list[tuple[str, int]]]]:
    """SMASH's line_parser: the line number and the tokens (with 1-based columns) of each line that is not empty
    once a ``#`` and what follows it are removed."""
    for number, raw in enumerate(text.splitlines(), start=1):
        body = raw.split("#", 1)[0]
        toks = [(m.group(), m.start() + 1) for m in _TOKEN.finditer(body)]
        if toks:
            yield number, toks


def multiplet_name(name: str) -> str:
    """The isospin multiplet of a state: its name without the charge (SMASH's ``multiplet_name``)."""
    for suffix in _SUFFIXES:
        if suffix in name:
            return name[: -len(suffix)]
    return name


def antiname(name: str, code: int) -> str:
    """The antiparticle's name: the charge reversed, a bar on the first letter of a baryon, strange or charmed
    state and of a neutrino (SMASH's ``antiname``)."""
    base, charge = name, ""
    for suffix in _SUFFIXES:
        if suffix in name:
            base, charge = name[: -len(suffix)], _REVERSED[suffix]
            break
    if pdgcode.baryon_number(code) or pdgcode.strangeness(code) or pdgcode.charm(code) or (
            pdgcode.is_lepton(code) and abs(code) % 2 == 0):
        base = base[:1] + _BAR + base[1:]
    return base + charge


def clebsch_gordan_sqr(j1: int, j2: int, j: int, m1: int, m2: int, m: int) -> float:
    """<j1 m1 j2 m2 | j m>^2, every argument twice its value (integers), by Racah's formula; 0 where the coupling
    is not allowed."""
    if m1 + m2 != m or not abs(j1 - j2) <= j <= j1 + j2 or any(abs(x) > y for x, y in ((m1, j1), (m2, j2), (m, j))):
        return 0.0
    if any((a + b) % 2 for a, b in ((j1, m1), (j2, m2), (j, m), (j1 + j2, j))):
        return 0.0
    f = math.factorial
    h = lambda x: x // 2  # noqa: E731  (x is even here)
    pre = ((j + 1) * f(h(j + j1 - j2)) * f(h(j - j1 + j2)) * f(h(j1 + j2 - j)) / f(h(j1 + j2 + j) + 1)
           * f(h(j + m)) * f(h(j - m)) * f(h(j1 - m1)) * f(h(j1 + m1)) * f(h(j2 - m2)) * f(h(j2 + m2)))
    total = 0.0
    for k in range(h(j1 + j2 - j) + 1):
        args = (h(j1 + j2 - j) - k, h(j1 - m1) - k, h(j2 + m2) - k, h(j - j2 + m1) + k, h(j - j1 - m2) + k)
        if min(args) < 0:
            continue
        total += (-1) ** k / (f(k) * math.prod(f(a) for a in args))
    return pre * total * total


class _Table:
    """The states of particles.txt and their isospin multiplets, as SMASH builds them."""

    def __init__(self, text: str, file: str):
        self.file = file
        self.states: list[_State] = []
        self.by_pdg: dict[int, _State] = {}
        self.multiplets: dict[str, list[_State]] = {}
        for line, toks in _lines(text):
            self._line(line, toks)
        if not self.states:
            raise _error(file, 1, 1, "no particle in the file", "lines 'NAME MASS WIDTH PARITY PDG...'")
        for s in self.states:
            self.multiplets.setdefault(multiplet_name(s.name), []).append(s)

    def _line(self, line: int, toks: list[tuple[str, int]]) -> None:
        file = self.file
        if len(toks) < 5:
            col = toks[-1][1] + len(toks[-1][0])
            raise _error(file, line, col, f"a particle line has {len(toks)} fields",
                         "NAME MASS[GeV] WIDTH[GeV] PARITY PDG [PDG ...] (SMASH's particles.txt)")
        name = toks[0][0]
        values = []
        for (text, col), what in ((toks[1], "mass"), (toks[2], "width")):
            if not _FLOAT.fullmatch(text) or float(text) < 0:
                raise _error(file, line, col, f"the {what} {text!r} is not a number >= 0", f"the {what} [GeV]")
            values.append(float(text))
        if toks[3][0] not in "+-" or len(toks[3][0]) != 1:
            raise _error(file, line, toks[3][1], f"the parity {toks[3][0]!r}", "+ or -")
        codes = []
        for text, col in toks[4:]:
            if not _INT.fullmatch(text) or int(text) == 0:
                raise _error(file, line, col, f"{text!r} is not a PDG code", "a nonzero PDG Monte Carlo code")
            code = int(text)
            if pdgcode.is_nucleus(code):
                raise _error(file, line, col, f"{name} ({code}) is a nucleus", "hadrons, leptons and the photon",
                             "spherio samples no nuclei: comment the line out, as SMASH's default file does")
            if not (pdgcode.is_hadron(code) or pdgcode.is_lepton(code) or abs(code) == 22):
                raise _error(file, line, col, f"{code} is no hadron, lepton or photon code",
                             "a hadron, lepton or photon PDG code")
            codes.append((code, col))
        for code, col in codes:
            q = pdgcode.charge(code)
            if len(codes) > 1 and q not in _CHARGE:
                raise _error(file, line, col, f"charge {q} of {code}", "a charge from -2 to 2 in a multiplet")
            full = name + _CHARGE[q] if len(codes) > 1 else name
            self._add(_State(full, code, values[0], values[1], line, col))
            if pdgcode.has_antiparticle(code):
                self._add(_State(antiname(full, code), -code, values[0], values[1], line, col))

    def _add(self, s: _State) -> None:
        if s.pdg in self.by_pdg:
            first = self.by_pdg[s.pdg]
            raise _error(self.file, s.line, s.col, f"PDG code {s.pdg} listed twice (first on line {first.line})",
                         "each state once")
        self.states.append(s)
        self.by_pdg[s.pdg] = s

    def isospin(self, s: _State) -> int:
        """Twice the isospin of a hadron's multiplet; 0 for the photon and the leptons."""
        return len(self.multiplets[multiplet_name(s.name)]) - 1 if pdgcode.is_hadron(s.pdg) else 0

    def anti(self, s: _State) -> _State:
        return self.by_pdg.get(-s.pdg, s)

    def anti_multiplet(self, states: list[_State]) -> list[_State] | None:
        """The multiplet of the antiparticles where it is another one (K: K̅; N: N̅), else None (pi, rho, eta)."""
        first = states[0]
        if not pdgcode.has_antiparticle(first.pdg):
            return None
        anti = self.anti(first)
        return [self.anti(s) for s in states] if multiplet_name(anti.name) != multiplet_name(first.name) else None

    def state(self, name: str) -> _State | None:
        for s in self.multiplets.get(multiplet_name(name), ()):
            if s.name == name:
                return s
        return None


def _decays(table: _Table, text: str, file: str) -> None:
    """Read decaymodes.txt into the states' ``modes`` (module notes)."""
    mothers: list[_State] | None = None
    opened: dict[str, int] = {}

    def close() -> None:
        if mothers is None:
            return
        for m in mothers:
            total = sum(m.modes.values())
            if m.modes and abs(total - 1.0) >= RENORMALIZE_BELOW:
                m.modes = {k: v / total for k, v in m.modes.items()}
        anti = table.anti_multiplet(mothers)
        if anti is not None:
            for m, a in zip(mothers, anti, strict=True):
                for key, w in m.modes.items():
                    conj = tuple(sorted(-d if -d in table.by_pdg else d for d in key))
                    a.modes[conj] = a.modes.get(conj, 0.0) + w
                    a.mode_lines[conj] = m.mode_lines[key]

    def add(m: _State, daughters: tuple[int, ...], weight: float, line: int) -> None:
        key = tuple(sorted(daughters))
        m.modes[key] = m.modes.get(key, 0.0) + weight
        m.mode_lines.setdefault(key, line)

    for line, toks in _lines(text):
        if len(toks) == 1:
            close()
            name = toks[0][0]
            if name not in table.multiplets:
                hint = table.state(name)
                raise _error(file, line, toks[0][1], f"{name!r} is not an isospin multiplet of {table.file}",
                             "the name of a multiplet (as in particles.txt, without the charge)",
                             f"the multiplet of the state {name} is {multiplet_name(name)!r}" if hint else "")
            if name in opened:
                raise _error(file, line, toks[0][1], f"the decays of {name} are listed twice (first on line "
                             f"{opened[name]})", "each multiplet once")
            opened[name] = line
            mothers = table.multiplets[name]
            continue
        if mothers is None:
            raise _error(file, line, toks[0][1], "a decay line before the first multiplet's name",
                         "the name of the decaying multiplet on a line of its own first")
        if len(toks) < 3:
            raise _error(file, line, toks[-1][1] + len(toks[-1][0]), f"a decay line has {len(toks)} fields",
                         "RATIO L NAME NAME [NAME]")
        ratio_text, col = toks[0]
        if not _FLOAT.fullmatch(ratio_text) or float(ratio_text) < 0:
            raise _error(file, line, col, f"the ratio {ratio_text!r} is not a number >= 0", "a branching ratio")
        ratio = float(ratio_text)
        if not _INT.fullmatch(toks[1][0]) or int(toks[1][0]) < 0:
            raise _error(file, line, toks[1][1], f"the angular momentum {toks[1][0]!r}", "an integer L >= 0")
        names = toks[2:]
        multi = True
        for nm, c in names:
            group = table.multiplets.get(nm)
            if group is None and table.state(nm) is None:
                raise _error(file, line, c, f"{nm!r} is neither an isospin multiplet nor a state of {table.file}",
                             "the name of a multiplet or of one of its states")
            multi &= group is not None and pdgcode.is_hadron(group[0].pdg)
        if multi and len(names) in (2, 3):
            groups = [table.multiplets[nm] for nm, _ in names]
            found = False
            for m in mothers:
                i0, z0 = table.isospin(m), pdgcode.isospin3_twice(m.pdg)
                for combo in _product(groups):
                    cg = _cg_sqr(table, combo, i0, z0, file, line, toks[0][1], m)
                    if cg > 0.0:
                        add(m, tuple(s.pdg for s in combo), ratio * cg, line)
                        found = True
            if not found:
                raise _error(file, line, toks[0][1], f"{multiplet_name(mothers[0].name)} -> "
                             f"{' '.join(n for n, _ in names)} is forbidden by isospin",
                             "daughters whose isospins can couple to the mother's")
        elif multi:
            raise _error(file, line, toks[0][1], f"{len(names)} daughter multiplets",
                         "two or three (SMASH expands multiplets in two- and three-body decays only)")
        else:
            if len(names) not in (2, 3):
                raise _error(file, line, toks[0][1], f"{len(names)} daughters", "two or three")
            states = []
            for nm, c in names:
                s = table.state(nm)
                if s is None:
                    raise _error(file, line, c, f"{nm!r} is a multiplet in a line that names states",
                                 "the name of one state (with its charge) where a daughter names one state")
                states.append(s)
            q = sum(pdgcode.charge(s.pdg) for s in states)
            hits = [m for m in mothers if pdgcode.charge(m.pdg) == q]
            if not hits:
                raise _error(file, line, toks[0][1], f"no state of {multiplet_name(mothers[0].name)} has the "
                             f"daughters' charge {q}", "a decay that conserves charge")
            for m in hits:
                add(m, tuple(s.pdg for s in states), ratio, line)
    close()
    for s in table.states:
        if not s.modes and not s.stable:
            raise _error(table.file, s.line, s.col, f"{s.name} has a width of {s.width:g} GeV and no decay modes in "
                         f"{file}", f"its decays in {file} (or a width below {WIDTH_CUTOFF:g} GeV: stable)")


def _product(groups: list[list[_State]]) -> Iterator[tuple[_State, ...]]:
    if not groups:
        yield ()
        return
    for s in groups[0]:
        for rest in _product(groups[1:]):
            yield (s, *rest)


def _cg_sqr(table: _Table, combo: tuple[_State, ...], i0: int, z0: int, file: str, line: int, col: int,
            mother: _State) -> float:
    iso = [table.isospin(s) for s in combo]
    z = [pdgcode.isospin3_twice(s.pdg) for s in combo]
    if len(combo) == 2:
        return clebsch_gordan_sqr(iso[0], iso[1], i0, z[0], z[1], z0)
    allowed = [iab for iab in range(abs(iso[0] - iso[1]), iso[0] + iso[1] + 1, 2)
               if abs(iab - iso[2]) <= i0 <= iab + iso[2]]
    if len(allowed) != 1:
        raise _error(file, line, col, f"the isospin of {mother.name} -> {' '.join(s.name for s in combo)} is not "
                     "uniquely defined", "three daughters whose first pair couples to one isospin only")
    iab = allowed[0]
    return (clebsch_gordan_sqr(iab, iso[2], i0, z[0] + z[1], z[2], z0)
            * clebsch_gordan_sqr(iso[0], iso[1], iab, z[0], z[1], z[0] + z[1]))


def read_smash(particles: str, decaymodes: str, particles_file: str = PARTICLES,
               decaymodes_file: str = DECAYMODES) -> SpeciesTable:
    """The species table of SMASH's two files (their texts; the names are for error messages): module notes.

    States in the order of particles.txt, each antiparticle after its particle. Raises
    :class:`~spherio_cli.errors.UserError` with the file, line and column of what SMASH would refuse. A state none
    of whose channels opens at its pole mass in spherio's decays, which cut a daughter's Breit-Wigner 4 widths below
    its pole (SMASH's h_c -> eta_c omega needs omega 0.24 GeV below its pole), is kept stable, with a warning."""
    table = _Table(particles, particles_file)
    _decays(table, decaymodes, decaymodes_file)
    _manley_saleski(table, decaymodes_file)
    species = _species(table)
    closed = [s for s in table.states if not s.stable and not _opens(species, species.index(s.pdg))]
    if closed:
        log.warning("%s: %s: no decay channel opens at the pole mass with spherio's Breit-Wigner cuts (%g widths "
                    "below a daughter's pole): kept stable", particles_file, ", ".join(s.name for s in closed),
                    BW_WIDTHS)
        for s in closed:
            s.width = 0.0
        species = _species(table)
    return species


def _manley_saleski(table: _Table, file: str) -> None:
    """SMASH's condition: each channel of an unstable state opens below its pole mass, every daughter at its
    kinematic minimum (a stable one at its pole, an unstable one at the least of its channels' sums)."""
    low: dict[int, float] = {}

    def kinematic(s: _State) -> float:
        if s.pdg not in low:
            low[s.pdg] = s.mass  # also what a cycle of decays gives
            if not s.stable and s.modes:
                low[s.pdg] = min(sum(kinematic(table.by_pdg[d]) for d in key) for key in s.modes)
        return low[s.pdg]

    for s in table.states:
        for key in s.modes if not s.stable else ():
            need = sum(kinematic(table.by_pdg[d]) for d in key)
            if need >= s.mass:
                names = " ".join(table.by_pdg[d].name for d in key)
                raise _error(file, s.mode_lines.get(key, 1), 1, f"{s.name} -> {names}: the daughters' lowest "
                             f"masses add up to {need:.4g} GeV, not below the pole mass {s.mass:.4g} GeV",
                             "channels that open below the mother's pole mass (SMASH's Manley-Saleski condition)")


def _opens(t: SpeciesTable, i: int) -> bool:
    """A channel of row ``i`` is open at its pole mass in spherio's decays (each daughter at its lowest mass)."""
    sl, lowest = t.channels(i), t.lowest
    for j in range(sl.start, sl.stop):
        if sum(lowest[t.index(int(d))] for d in t.daughters[j, : t.n_body[j]]) < t.mass[i]:
            return True
    return False


def _species(table: _Table) -> SpeciesTable:
    states = table.states
    n = len(states)
    index = {s.pdg: i for i, s in enumerate(states)}
    pdg = np.array([s.pdg for s in states], dtype=np.int64)
    mass = np.array([s.mass for s in states])
    width = np.array([0.0 if s.stable else s.width for s in states])
    channels: list[list[tuple[float, tuple[int, ...]]]] = []
    for s in states:
        if s.stable:
            channels.append([(1.0, (s.pdg,))])
        else:
            channels.append([(w, key) for key, w in s.modes.items()])
    count = np.array([len(c) for c in channels], dtype=np.int64)
    start = np.concatenate(([0], np.cumsum(count)[:-1])).astype(np.int64)
    nch = int(count.sum())
    branching = np.empty(nch)
    n_body = np.empty(nch, dtype=np.int64)
    daughters = np.zeros((nch, MAX_DAUGHTERS), dtype=np.int64)
    for i, chans in enumerate(channels):
        for k, (w, key) in enumerate(chans):
            j = start[i] + k
            branching[j], n_body[j] = w, len(key)
            daughters[j, : len(key)] = key
    below = np.array([mass[i] < sum(mass[index[int(d)]] for d in daughters[j, : n_body[j]])
                      for i in range(n) for j in range(start[i], start[i] + count[i])], dtype=bool)
    threshold = thresholds(pdg, mass, width, start, count, n_body, daughters)
    g = np.array([pdgcode.spin_degeneracy(c) for c in pdg.tolist()], dtype=np.int64)
    stat = np.where(g % 2 == 0, -1, 1).astype(np.int64)
    stat[pdg == PHOTON] = 1
    ints = {key: np.array([fn(c) for c in pdg.tolist()], dtype=np.int64) for key, fn in (
        ("B", pdgcode.baryon_number), ("S", pdgcode.strangeness), ("C", pdgcode.charm),
        ("bottom", pdgcode.bottomness), ("Q", pdgcode.charge))}
    g_isospin = np.array([table.isospin(s) + 1 for s in states], dtype=np.int64)
    return SpeciesTable(
        pdg=frozen(pdg), names=tuple(s.name for s in states), mass=frozen(mass), width=frozen(width),
        g=frozen(g), g_isospin=frozen(g_isospin), B=frozen(ints["B"]), S=frozen(ints["S"]),
        C=frozen(ints["C"]), bottom=frozen(ints["bottom"]), Q=frozen(ints["Q"]), stat=frozen(stat),
        threshold=frozen(threshold), decay_start=frozen(start), decay_count=frozen(count),
        branching=frozen(branching), n_body=frozen(n_body), below_threshold=frozen(below),
        daughters=frozen(daughters), source=table.file)


def smash_files(path: Path) -> tuple[Path, Path]:
    """particles.txt and decaymodes.txt of ``path``: SMASH's input folder, or its particles.txt."""
    folder = path if path.is_dir() else path.parent
    return (folder / PARTICLES if path.is_dir() else path), folder / DECAYMODES


def is_smash(path: Path) -> bool:
    """``path`` is SMASH's hadron list: a folder, or a file whose first field is a name, not a PDG code (the
    shared format of :mod:`.species` begins each species line with its code)."""
    if path.is_dir():
        return True
    try:
        with path.open(encoding="utf-8") as fh:
            for raw in fh:
                toks = raw.split("#", 1)[0].split()
                if toks:
                    return not _INT.fullmatch(toks[0])
    except (OSError, UnicodeDecodeError):
        return False
    return False


def load_smash(path: Path) -> SpeciesTable:
    """The species table of SMASH's files at ``path`` (:func:`smash_files`)."""
    particles, decaymodes = smash_files(path)
    texts = []
    for p in (particles, decaymodes):
        try:
            texts.append(p.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError) as err:
            raise _error(str(p), 1, 1, f"cannot read SMASH's {p.name}: {getattr(err, 'strerror', None) or err}",
                         "SMASH's particles.txt and decaymodes.txt in one folder") from None
    return read_smash(texts[0], texts[1], str(particles), str(decaymodes))
