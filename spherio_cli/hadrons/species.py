"""The hadron species table with decays: pdtable() of SPheRIO, read from the shared hadron file.

File format (the one MUSIC, iSS, VISHNU and CLVisc share; ``pdg-urqmd_v3.3+.dat`` is shipped with the package):
a species line ::

    pdg  name  mass[GeV]  width[GeV]  g_spin(2J+1)  B  S  C  bottom  g_isospin(2I+1)  Q  n_decays

then ``n_decays`` decay lines ``pdg n_body branching_ratio d1 d2 d3 d4 d5`` (unused daughters 0). A stable species
has one 1-body "decay" to itself. Isospin members and antimesons are listed one by one, so ``g`` below is the whole
per-species degeneracy of thermodynamics (``g_isospin`` is informative only and must not be multiplied in).
Antibaryons are not listed: :func:`load_species` builds them (pdg, B, S, C, bottom and Q negated, the name prefixed
``Anti-`` as the file does for antimesons, daughters conjugated: a daughter's antiparticle is ``-pdg`` where the table
has ``-pdg``, else the daughter itself, e.g. pi0, gamma, eta). The file's species come first in file order, then the
antibaryons in the same order.

Quirks of ``pdg-urqmd_v3.3+.dat`` (read faithfully, documented here and pinned by the tests):

* ``omega`` (223) has ``bottom = 3`` (a typo for 0; it decays to 3 pions). ``bottom`` is kept as read: do not use it
  as a conserved charge.
* ``Gamma`` (22) has ``g_spin = 2`` (its two helicities, not 2J+1): the rule "2J+1 even -> fermion" would make it a
  fermion, so :attr:`SpeciesTable.stat` sets it to a boson by hand. The photon is no hadron; the hadron resonance
  gas sums over :attr:`SpeciesTable.hadron` only.
* 45 two-body channels (b1(1235), K1(1270), h1'(1380), N(1520), ...) have ``n_body = -2``: exactly those whose
  daughters' pole masses add up to more than the parent's pole mass (they open through the widths). The reader stores
  ``n_body = 2`` and flags them in :attr:`SpeciesTable.below_threshold`.
* eta (221) and Sigma0 (3212) have width 0.00000 but real (electromagnetic) decays: "stable" below means "decays only
  to itself" (1-body self-decay), not "zero width".
* Branching ratios are written with 3 decimals and add up to exactly 1 in decimal for every species.

Counts: 197 species in the file (the photon, 71 mesons, 125 baryons), 322 after adding the 125 antibaryons, 321 of
them hadrons.

Codes. The file numbers its states as UrQMD v3.3 does, and 30 of its codes (60 with the antiparticles) are not the
PDG's for the state they name: 10211/10111 is a0(980) there but a0(1450) for the PDG and SMASH, 10221 f0(980)
there but f0(1370), 30323/30313 K*(1410) there but K*(1680); others are no PDG code at all (rho(1450) 40213, the
N(1900)-N(2250), the Xi(1690)-Xi(2030)), two are not valid codes (N(2250): 12210, 12110). The packaged table is
read with :data:`URQMD_CODES` (``urqmd-pdg-codes.csv``), which gives each of them its PDG Monte Carlo code, or
SMASH's where the PDG has none, so every list spherio writes means what its reader means. A hadron file a user
names is read with its own codes.
"""

from __future__ import annotations

import functools
import os
import re
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import Position, UserError
from .table import MAX_DAUGHTERS, PHOTON, SpeciesTable, frozen, thresholds

DATA_FILE = "pdg-urqmd_v3.3+.dat"
"""The packaged hadron table (inside ``spherio_cli/hadrons``)."""
CODES_FILE = "urqmd-pdg-codes.csv"
"""The packaged table's codes that are not the PDG's for their state, and the PDG (or SMASH) code spherio uses."""


def _urqmd_codes() -> dict[int, int]:
    import csv

    text = resources.files(__package__).joinpath(CODES_FILE).read_text(encoding="utf-8")
    rows = csv.DictReader(line for line in text.splitlines() if not line.startswith("#"))
    table = {int(r["urqmd"]): int(r["pdg"]) for r in rows}
    return {**table, **{-k: -v for k, v in table.items()}}


URQMD_CODES: dict[int, int] = _urqmd_codes()
"""UrQMD-era code of ``pdg-urqmd_v3.3+.dat`` -> the code spherio gives the state (``urqmd-pdg-codes.csv``: the PDG
Monte Carlo code, or SMASH's where the PDG has none; antiparticles negated). :func:`load_species` applies it to the
packaged table once, as it reads it: every code spherio writes means what it means to the PDG and to SMASH."""
TABLE_CODES: dict[int, int] = {v: k for k, v in URQMD_CODES.items()}
"""The inverse: spherio's code -> the packaged file's (EPOS's idtrafo tables are in that numbering)."""


_SPECIES_FIELDS = ("pdg", "name", "mass", "width", "g_spin", "B", "S", "C", "bottom", "g_isospin", "Q", "n_decays")
_DECAY_FIELDS = ("pdg", "n_body", "branching_ratio", "d1", "d2", "d3", "d4", "d5")
_SPECIES_EXPECTED = "12 fields: " + " ".join(_SPECIES_FIELDS)
_DECAY_EXPECTED = "8 fields: " + " ".join(_DECAY_FIELDS)
_TOKEN = re.compile(r"\S+")
_INT = re.compile(r"[+-]?[0-9]+")  # ASCII only: no Unicode digits, no underscores
_FLOAT = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?")



def _error(file: str, line: int, col: int, problem: str, expected: str = "") -> UserError:
    return UserError(Position(file, line, col), problem, expected)


def _tokens(text: str) -> list[tuple[str, int]]:
    """The whitespace-separated fields of a line with their 1-based columns."""
    return [(m.group(), m.start() + 1) for m in _TOKEN.finditer(text)]


def _int(tok: tuple[str, int], what: str, file: str, line: int) -> int:
    if not _INT.fullmatch(tok[0]):
        raise _error(file, line, tok[1], f"field '{what}' is not an integer: {tok[0]!r}", "an integer")
    return int(tok[0])


def _float(tok: tuple[str, int], what: str, unit: str, file: str, line: int) -> float:
    value = float(tok[0]) if _FLOAT.fullmatch(tok[0]) else float("nan")
    if not np.isfinite(value):
        raise _error(file, line, tok[1], f"field '{what}' is not a number: {tok[0]!r}", f"a finite number{unit}")
    return value


def _parse(text: str, file: str) -> tuple[list[dict], list[tuple[int, int, float, list[int], int, list[int]]]]:
    """Species records and decay records ``(parent pdg, n_body (signed), branching, daughters, line, columns)``."""
    lines = text.splitlines()
    species: list[dict] = []
    decays: list[tuple[int, int, float, list[int], int, list[int]]] = []
    seen: dict[int, int] = {}
    i = 0
    while i < len(lines):
        toks = _tokens(lines[i])
        lineno = i + 1
        i += 1
        if not toks:
            continue
        if len(toks) != len(_SPECIES_FIELDS):
            col = toks[-1][1] + len(toks[-1][0]) if len(toks) < len(_SPECIES_FIELDS) else toks[12][1]
            what = "too few" if len(toks) < len(_SPECIES_FIELDS) else "too many"
            hint = " (a decay line? check n_decays of the species above)" if len(toks) == len(_DECAY_FIELDS) else ""
            raise _error(file, lineno, col, f"species line has {what} fields ({len(toks)}){hint}", _SPECIES_EXPECTED)
        rec: dict = {"line": lineno, "name": toks[1][0]}
        rec["pdg"] = pdg = _int(toks[0], "pdg", file, lineno)
        rec["mass"] = _float(toks[2], "mass", " [GeV]", file, lineno)
        rec["width"] = _float(toks[3], "width", " [GeV]", file, lineno)
        for k in (4, 5, 6, 7, 8, 9, 10, 11):
            rec[_SPECIES_FIELDS[k]] = _int(toks[k], _SPECIES_FIELDS[k], file, lineno)
        if pdg == 0:
            raise _error(file, lineno, toks[0][1], "pdg code 0", "a nonzero PDG Monte Carlo code")
        if pdg in seen:
            raise _error(file, lineno, toks[0][1], f"pdg code {pdg} listed twice (first on line {seen[pdg]})",
                         "each species once")
        if pdg < 0 and rec["B"] != 0:
            raise _error(file, lineno, toks[0][1], f"antibaryon {pdg} listed",
                         "baryons only (the reader builds the antibaryons)")
        for k, what in ((2, "mass"), (3, "width")):
            if rec[what] < 0:
                raise _error(file, lineno, toks[k][1], f"negative {what} {rec[what]}", f"a {what} >= 0 [GeV]")
        if rec["g_spin"] < 1:
            raise _error(file, lineno, toks[4][1], f"spin degeneracy {rec['g_spin']}", "2J+1 >= 1")
        if rec["n_decays"] < 1:
            raise _error(file, lineno, toks[11][1], f"n_decays is {rec['n_decays']}",
                         "at least 1 (a stable species has one 1-body decay to itself)")
        seen[pdg] = lineno
        rec["first_decay"] = len(decays)
        for k in range(rec["n_decays"]):
            if i >= len(lines) or not lines[i].strip():
                at = min(i + 1, len(lines) + 1)
                raise _error(file, at, 1, f"{'file ends' if i >= len(lines) else 'blank line'} after {k} of "
                             f"{rec['n_decays']} decay lines of pdg {pdg} (line {lineno})",
                             f"{rec['n_decays']} decay lines ({_DECAY_EXPECTED})")
            dt = _tokens(lines[i])
            dline = i + 1
            i += 1
            if len(dt) != len(_DECAY_FIELDS):
                raise _error(file, dline, dt[0][1], f"decay line {k + 1} of {rec['n_decays']} of pdg {pdg} (line "
                             f"{lineno}) has {len(dt)} fields", _DECAY_EXPECTED + " (is n_decays right?)")
            parent = _int(dt[0], "pdg", file, dline)
            if parent != pdg:
                raise _error(file, dline, dt[0][1], f"decay line {k + 1} of {rec['n_decays']} of pdg {pdg} (line "
                             f"{lineno}) names parent {parent}", f"pdg {pdg} (is n_decays right?)")
            nb = _int(dt[1], "n_body", file, dline)
            br = _float(dt[2], "branching_ratio", "", file, dline)
            dau = [_int(dt[3 + d], f"d{d + 1}", file, dline) for d in range(MAX_DAUGHTERS)]
            if not (1 <= abs(nb) <= MAX_DAUGHTERS) or nb == -1:
                raise _error(file, dline, dt[1][1], f"n_body is {nb}", "1..5 daughters (or -2)")
            if not 0.0 <= br <= 1.0:
                raise _error(file, dline, dt[2][1], f"branching ratio {br}", "a number in [0, 1]")
            bad = [d for d in range(MAX_DAUGHTERS) if (dau[d] == 0) != (d >= abs(nb))]
            if bad:
                d = bad[0]
                raise _error(file, dline, dt[3 + d][1], f"daughter d{d + 1} is {dau[d]} for n_body = {nb}",
                             f"{abs(nb)} nonzero daughters, then zeros")
            decays.append((pdg, nb, br, dau, dline, [dt[3 + d][1] for d in range(MAX_DAUGHTERS)]))
        species.append(rec)
    if not species:
        raise _error(file, 1, 1, "no species in the file", _SPECIES_EXPECTED)
    return species, decays


def read_species(text: str, file: str = "<hadrons>", codes: dict[int, int] | None = None) -> SpeciesTable:
    """Build the table from the text of a hadron file (``file`` names it in error messages); ``codes``: old code ->
    code, applied to the species and their daughters (:data:`URQMD_CODES` for the packaged file).

    Adds the antibaryons, checks that every daughter is in the table, and computes ``threshold``: for a species of
    nonzero width, the minimum over its channels of the sum of its daughters' lowest masses, capped at the pole
    mass; the pole mass for zero width. A daughter's lowest mass is the lower end of its own Breit-Wigner,
    max(threshold, m0 - BW_WIDTHS width) (its pole mass for zero width), the lowest mass the decays give it: so
    every mass drawn above ``threshold`` has a channel open (emission/decays.py). This is the lower end of the
    Breit-Wigner mass distribution (frzout's "total mass of lightest decay products", with the daughters' widths
    cut where the decays cut them).
    Raises :class:`~spherio_cli.errors.UserError` with file, line and column for a malformed file.
    """
    species, decays = _parse(text, file)
    if codes:
        for r in species:
            r["pdg"] = codes.get(r["pdg"], r["pdg"])
        decays = [(codes.get(p, p), nb, br, [codes.get(d, d) for d in ds], line, cols)
                  for p, nb, br, ds, line, cols in decays]
    baryons = [r for r in species if r["B"] != 0]
    rows = species + baryons
    anti = [False] * len(species) + [True] * len(baryons)
    sign = np.array([-1 if a else 1 for a in anti], dtype=np.int64)

    def col(key: str, dtype: type) -> np.ndarray:
        return np.array([r[key] for r in rows], dtype=dtype)

    pdg = col("pdg", np.int64) * sign
    names = tuple(("Anti-" + r["name"]) if a else r["name"] for r, a in zip(rows, anti, strict=True))
    g = col("g_spin", np.int64)
    stat = np.where(g % 2 == 0, -1, 1).astype(np.int64)
    stat[pdg == PHOTON] = 1  # g_spin = 2 counts the photon's helicities; it is a boson (module notes)

    known = set(pdg.tolist())
    count = col("n_decays", np.int64)
    start = np.concatenate(([0], np.cumsum(count)[:-1])).astype(np.int64)
    nch = int(count.sum())
    branching = np.empty(nch)
    n_body = np.empty(nch, dtype=np.int64)
    below = np.empty(nch, dtype=bool)
    dau = np.zeros((nch, MAX_DAUGHTERS), dtype=np.int64)
    for i, (r, a) in enumerate(zip(rows, anti, strict=True)):
        for k in range(r["n_decays"]):
            _, nb, br, ds, line, dcols = decays[r["first_decay"] + k]
            j = start[i] + k
            branching[j], n_body[j], below[j] = br, abs(nb), nb < 0
            for d in range(abs(nb)):
                p = ds[d]
                if p not in known and -p not in known:
                    raise _error(file, line, dcols[d], f"daughter {p} of pdg {r['pdg']} is not in the table",
                                 "daughters that are listed species (or antibaryons of listed baryons)")
                if a:  # conjugate: -p where the table has it, else p itself (self-conjugate)
                    p = -p if -p in known else p
                dau[j, d] = p
    width = col("width", np.float64)
    mass = col("mass", np.float64)
    return SpeciesTable(
        pdg=frozen(pdg),
        names=names,
        mass=frozen(mass),
        width=frozen(width),
        g=frozen(g),
        g_isospin=frozen(col("g_isospin", np.int64)),
        B=frozen(col("B", np.int64) * sign),
        S=frozen(col("S", np.int64) * sign),
        C=frozen(col("C", np.int64) * sign),
        bottom=frozen(col("bottom", np.int64) * sign),
        Q=frozen(col("Q", np.int64) * sign),
        stat=frozen(stat),
        threshold=frozen(thresholds(pdg, mass, width, start, count, n_body, dau)),
        decay_start=frozen(start),
        decay_count=frozen(count),
        branching=frozen(branching),
        n_body=frozen(n_body),
        below_threshold=frozen(below),
        daughters=frozen(dau),
        source=file,
    )


@functools.lru_cache(maxsize=8)
def _load(path: str | None) -> SpeciesTable:
    if path is None:
        ref = resources.files(__package__).joinpath(DATA_FILE)
        return read_species(ref.read_text(encoding="utf-8"), DATA_FILE, URQMD_CODES)
    p = Path(path)
    from .smash import is_smash, load_smash

    if is_smash(p):
        return load_smash(p)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise _error(str(p), 1, 1, f"cannot read the hadron file: {err}", "a readable text file") from None
    return read_species(text, str(p))


def load_species(path: str | os.PathLike[str] | None = None) -> SpeciesTable:
    """pdtable(): the species table of the hadron file ``path`` (default: the packaged ``pdg-urqmd_v3.3+.dat``): a
    file in the shared format above, or SMASH's hadron list (its input folder, or its particles.txt with
    decaymodes.txt beside it: :mod:`.smash`), told apart by the first field of the first line (a code, or a name).

    Cached per path: repeated calls return the same (immutable) table. See :func:`read_species` for what is built.
    """
    return _load(None if path is None else os.fspath(path))
