"""The species table (pdtable): counts, known entries, decays, conservation laws, antibaryons, malformed files."""

from __future__ import annotations

import dataclasses
import re
from decimal import Decimal
from importlib import resources

import numpy as np
import pytest

from spherio_cli.errors import UserError
from spherio_cli.hadrons.species import DATA_FILE, PHOTON, SpeciesTable, load_species


@pytest.fixture(scope="module")
def table() -> SpeciesTable:
    return load_species()


def _file_species_lines() -> list[list[str]]:
    """Species lines of the packaged file as split text (independent of the reader)."""
    lines = resources.files("spherio_cli.hadrons").joinpath(DATA_FILE).read_text().splitlines()
    out, i = [], 0
    while i < len(lines):
        tok = lines[i].split()
        if not tok:
            i += 1
            continue
        out.append(tok + ["|"] + [x for k in range(int(tok[11])) for x in lines[i + 1 + k].split()])
        i += 1 + int(tok[11])
    return out


# ------------------------------------------------------------------------------------------------- counts, entries


def test_counts(table: SpeciesTable) -> None:
    # 197 species in the file (the photon, 71 mesons, 125 baryons); the reader adds 125 antibaryons: 322 in all,
    # 321 of them hadrons.
    assert len(_file_species_lines()) == 197
    assert len(table) == 322
    assert int(table.hadron.sum()) == 321
    assert int((table.B > 0).sum()) == 125 and int((table.B < 0).sum()) == 125
    assert int((table.B == 0).sum()) == 72  # 71 mesons (antimesons listed explicitly) and the photon
    assert list(table.pdg[~table.hadron]) == [PHOTON]
    assert len(set(table.pdg.tolist())) == len(table)
    for i in np.flatnonzero(table.B > 0):
        j = table.index(-table.pdg[i])
        assert table.names[j] == "Anti-" + table.names[i]
        assert (table.B[j], table.S[j], table.Q[j], table.C[j]) == (-table.B[i], -table.S[i], -table.Q[i], -table.C[i])
        assert (table.mass[j], table.width[j], table.g[j], table.stat[j]) == (
            table.mass[i], table.width[i], table.g[i], table.stat[i])
    assert table.is_antibaryon.sum() == 125 and np.all(table.is_baryon == (table.B != 0))


@pytest.mark.parametrize(
    ("pdg", "mass", "g", "Q", "B", "S", "stat"),
    [
        (211, 0.138, 1, 1, 0, 0, 1),  # pi+
        (2212, 0.938, 2, 1, 1, 0, -1),  # p
        (-2212, 0.938, 2, -1, -1, 0, -1),  # anti-p (built)
        (3122, 1.116, 2, 0, 1, -1, -1),  # Lambda
        (3334, 1.672, 4, -1, 1, -3, -1),  # Omega-
        (2224, 1.232, 4, 2, 1, 0, -1),  # Delta++
        (-321, 0.494, 1, -1, 0, -1, 1),  # K- (listed in the file)
    ],
)
def test_known_entries(table: SpeciesTable, pdg: int, mass: float, g: int, Q: int, B: int, S: int, stat: int) -> None:
    i = table.index(pdg)
    assert (table.mass[i], table.g[i], table.Q[i], table.B[i], table.S[i], table.stat[i]) == (mass, g, Q, B, S, stat)
    assert table.stable[i] == (pdg not in (2224,))


def test_delta_decay_and_lookup(table: SpeciesTable) -> None:
    i = table.index(2224)
    assert table.width[i] == 0.115 and table.names[i] == "Delta1232(++)"
    ch = table.channels(i)
    assert list(table.branching[ch]) == [1.0] and list(table.n_body[ch]) == [2]
    assert list(table.daughters[ch][0]) == [2212, 211, 0, 0, 0]
    assert list(table.daughters[table.channels(table.index(-2224))][0]) == [-2212, -211, 0, 0, 0]
    assert table.threshold[i] == pytest.approx(0.938 + 0.138, abs=1e-15)
    assert 2224 in table and 4 not in table and "p" not in table
    with pytest.raises(KeyError, match="no species with pdg code 4"):
        table.index(4)


def test_stable_and_statistics(table: SpeciesTable) -> None:
    stable = set(table.pdg[table.stable].tolist())
    assert stable == {22, 211, 111, -211, 321, -321, 311, -311, 2212, 2112, 3122, 3222, 3112, 3322, 3312, 3334} | {
        -p for p in (2212, 2112, 3122, 3222, 3112, 3322, 3312, 3334)}
    assert np.all(table.width[table.stable] == 0.0)
    # quirk: eta and Sigma0 have width 0.00000 but electromagnetic decays, so they are not "stable"
    zero_width_unstable = table.pdg[(table.width == 0) & ~table.stable]
    assert set(zero_width_unstable.tolist()) == {221, 3212, -3212}
    # hadrons: 2J+1 even <-> baryon; the photon (g_spin = 2, its helicities) is a boson by hand
    h = table.hadron
    assert np.all((table.stat[h] == -1) == table.is_baryon[h])
    assert table.g[table.index(PHOTON)] == 2 and table.stat[table.index(PHOTON)] == 1


def test_file_quirks_are_pinned(table: SpeciesTable) -> None:
    # omega(782) has bottom = 3 in the file: the only nonzero bottom (so bottom is never used as a charge)
    assert list(table.pdg[table.bottom != 0]) == [223] and table.bottom[table.index(223)] == 3
    assert np.all(table.C == 0)
    # n_body = -2 in the file flags exactly the 2-body channels whose daughters' pole masses exceed the parent's
    idx = {int(p): i for i, p in enumerate(table.pdg)}
    parent = np.repeat(np.arange(len(table)), table.decay_count)
    dmass = np.array([sum(table.mass[idx[int(d)]] for d in ds[:n]) for ds, n in zip(table.daughters, table.n_body,
                                                                                 strict=True)])
    heavier = dmass > table.mass[parent] + 1e-12
    assert np.array_equal(table.below_threshold, heavier)
    assert int(table.below_threshold[table.pdg[parent] > -100000].sum()) == 79  # 45 in the file, 34 antibaryon copies
    assert np.all(table.n_body[table.below_threshold] == 2)


# ------------------------------------------------------------------------------------------------------- decays


def test_branching_ratios_sum_to_one(table: SpeciesTable) -> None:
    # The file writes 3-decimal ratios that add up to exactly 1 in decimal for every species (checked on the text),
    # so a float sum can miss 1 only by rounding: each of the n <= 16 decimal -> binary conversions is off by at most
    # 2^-53 relative and each of the n additions by at most 2^-53 of the partial sum, hence the tolerance 2 n 2^-53
    # (3.6e-15 for the longest list). No species violates it.
    text_sums = {int(t[0]): sum(Decimal(t[13 + 8 * k + 2]) for k in range(int(t[11]))) for t in _file_species_lines()}
    assert [p for p, s in text_sums.items() if s != 1] == []
    eps = np.finfo(float).eps / 2
    violators = []
    for i in range(len(table)):
        ch = table.channels(i)
        n = table.decay_count[i]
        if abs(float(np.sum(table.branching[ch])) - 1.0) > 2 * n * eps:
            violators.append(table.names[i])
    assert violators == []
    assert np.all((table.branching > 0) & (table.branching <= 1))


def test_daughters_exist(table: SpeciesTable) -> None:
    n = table.n_body
    for j, ds in enumerate(table.daughters):
        assert all(int(d) in table for d in ds[: n[j]]), j
        assert np.all(ds[n[j]:] == 0)
    assert np.all((n >= 1) & (n <= 5))


@pytest.mark.parametrize("charge", ["Q", "B", "S", "C"])
def test_charges_conserved_in_every_channel(table: SpeciesTable, charge: str) -> None:
    c = getattr(table, charge)
    idx = {int(p): i for i, p in enumerate(table.pdg)}
    bad = []
    for i in range(len(table)):
        for j in range(table.channels(i).start, table.channels(i).stop):
            total = sum(int(c[idx[int(d)]]) for d in table.daughters[j, : table.n_body[j]])
            if total != c[i]:
                bad.append((table.names[i], list(table.daughters[j])))
    assert bad == []  # particles and antibaryons alike


def test_antibaryon_decays_are_conjugates(table: SpeciesTable) -> None:
    def conj(d: int) -> int:
        return -d if -d in table else d

    for i in np.flatnonzero(table.B > 0):
        j = table.index(-table.pdg[i])
        ci, cj = table.channels(i), table.channels(j)
        assert table.decay_count[i] == table.decay_count[j]
        assert np.array_equal(table.branching[ci], table.branching[cj])
        assert np.array_equal(table.n_body[ci], table.n_body[cj])
        assert np.array_equal(table.below_threshold[ci], table.below_threshold[cj])
        expect = [[conj(int(d)) if d else 0 for d in row] for row in table.daughters[ci]]
        assert table.daughters[cj].tolist() == expect
    # self-conjugate daughters stay: anti-Delta0 -> anti-p pi+, anti-n pi0, anti-n gamma
    d0 = table.daughters[table.channels(table.index(-2114))]
    assert {tuple(r[:2]) for r in d0.tolist()} == {(-2212, 211), (-2112, 111), (-2112, 22)}


def test_threshold(table: SpeciesTable) -> None:
    # h1'(1380): every channel (K* Kbar) is above the pole mass; it opens through the K*(892)'s width, the K* at
    # the lower end of its Breit-Wigner, where the decays cut it: max(m_K + m_pi, m_K* - 4 Gamma_K*) = 0.693 GeV
    i = table.index(10333)
    k = table.index(313)
    assert table.threshold[k] == pytest.approx(0.494 + 0.138, abs=1e-12)  # K*0 -> K pi, both stable
    assert table.mass[k] - 4 * table.width[k] == pytest.approx(0.693, abs=1e-12)
    assert table.threshold[i] == pytest.approx(0.494 + 0.693, abs=1e-12)
    assert np.all(table.threshold[table.width == 0] == table.mass[table.width == 0])
    assert np.all(table.threshold <= table.mass)


# ---------------------------------------------------------------------------------------- cross-check: particle


def test_charges_against_particle_package(table: SpeciesTable) -> None:
    from particle import Particle
    from particle.particle import InvalidParticle, ParticleNotFound

    known = 0
    for i, pdg in enumerate(table.pdg.tolist()):
        try:
            p = Particle.from_pdgid(pdg)
        except (ParticleNotFound, InvalidParticle):
            continue
        known += 1
        assert p.three_charge == 3 * table.Q[i], table.names[i]
        assert p.pdgid.is_baryon == (table.B[i] != 0), table.names[i]
        if table.B[i]:
            assert np.sign(pdg) == table.B[i], table.names[i]
        # the file's photon g_spin = 2 counts helicities; Xi(1950)'s J is not measured (PDG: J^P = ??): its code's
        # last digit, 6, is the PDG's convention, and the table keeps the file's g = 4 for the thermodynamics
        if pdg != PHOTON and abs(pdg) not in (103316, 103326):
            assert round(2 * p.J + 1) == table.g[i], table.names[i]
    # with the PDG codes of urqmd-pdg-codes.csv, all but the 10 N(1900)-N(2250) codes (SMASH's: no PDG code) and
    # their antiparticles are known to particle
    assert known >= len(table) - 20


# ------------------------------------------------------------------------------------------- container behaviour


def test_frozen_cached_and_read_only(table: SpeciesTable) -> None:
    assert load_species() is table
    with pytest.raises(dataclasses.FrozenInstanceError):
        table.mass = np.zeros(3)  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        table.mass[0] = 1.0
    for name in ("pdg", "g", "B", "S", "C", "Q", "stat", "decay_start", "decay_count", "n_body", "daughters"):
        assert getattr(table, name).dtype == np.int64, name
    assert table.daughters.shape == (int(table.decay_count.sum()), 5)
    assert np.array_equal(table.decay_start[1:], np.cumsum(table.decay_count)[:-1])


# ---------------------------------------------------------------------------------------------- malformed files

GOOD = """\
     211  Pion(+)   0.13800   0.00000  1  0  0  0  0  3  1  1
     211  1  1.000         211       0       0       0       0
    -211  Pion(-)   0.13800   0.00000  1  0  0  0  0  3 -1  1
    -211  1  1.000        -211       0       0       0       0
     111  Pion(0)   0.13800   0.00000  1  0  0  0  0  3  0  1
     111  1  1.000         111       0       0       0       0
    2212  p         0.93800   0.00000  2  1  0  0  0  2  1  1
    2212  1  1.000        2212       0       0       0       0
    2112  n         0.93800   0.00000  2  1  0  0  0  2  0  1
    2112  1  1.000        2112       0       0       0       0
    2224  Delta     1.23200   0.11500  4  1  0  0  0  4  2  1
    2224  2  1.000        2212     211       0       0       0
    2114  Delta0    1.23200   0.11500  4  1  0  0  0  4  0  2
    2114  2  0.667        2112     111       0       0       0
    2114  2  0.333        2212    -211       0       0       0
"""


def _write(tmp_path, text: str):  # type: ignore[no-untyped-def]
    path = tmp_path / "hadrons.dat"
    path.write_text(text)
    return path


def test_good_small_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    t = load_species(_write(tmp_path, GOOD))
    assert len(t) == 7 + 4
    assert t.daughters[t.channels(t.index(-2114))].tolist() == [[-2112, 111, 0, 0, 0], [-2212, 211, 0, 0, 0]]


_LINES = GOOD.splitlines()


def _tokcol(line: str, k: int) -> int:
    """1-based column of the k-th (0-based) field of a line."""
    return [m.start() + 1 for m in re.finditer(r"\S+", line)][k]


# (edits: (line index, old, new) replacements, or (line index, None, None) to delete), error line, column, words
_BAD = {
    "too few fields": ([(6, "  2  1  1", "")], 7, len(_LINES[6].replace("  2  1  1", "")) + 1,
                       ["species line has too few fields (9)", "expected 12 fields: pdg name mass"]),
    "non-numeric mass": ([(6, "0.93800", "0.9x800")], 7, _tokcol(_LINES[6], 2),
                         ["field 'mass' is not a number: '0.9x800'", "expected a finite number [GeV]"]),
    "non-integer charge": ([(0, "3  1  1", "3  +a  1")], 1, _tokcol(_LINES[0], 10), ["field 'Q' is not an integer"]),
    "n_decays too large": ([(0, "3  1  1", "3  1  2")], 3, 5,
                           ["decay line 2 of 2 of pdg 211 (line 1) has 12 fields", "is n_decays right?"]),
    "n_decays too small": ([(12, "4  0  2", "4  0  1")], 15, len(_LINES[14]) + 1,
                           ["too few fields (8) (a decay line? check n_decays", "expected 12 fields"]),
    "truncated": ([(14, None, None)], 15, 1, ["file ends after 1 of 2 decay lines of pdg 2114 (line 13)"]),
    "other parent": ([(11, "2224  2", "2214  2")], 12, 5, ["decay line 1 of 1 of pdg 2224 (line 11) names parent"]),
    "unknown daughter": ([(11, " 211 ", " 213 ")], 12, _tokcol(_LINES[11], 4),
                         ["daughter 213 of pdg 2224 is not in the table"]),
    "n_body mismatch": ([(11, "2224  2", "2224  3")], 12, _tokcol(_LINES[11], 5), ["daughter d3 is 0 for n_body = 3"]),
    "antibaryon listed": ([(6, "    2212", "   -2212")], 7, 4, ["antibaryon -2212 listed", "the reader builds"]),
    "listed twice": ([(8, "2112", "2212"), (9, "2112", "2212")], 9, 5,
                     ["pdg code 2212 listed twice (first on line 7)"]),
    "negative width": ([(10, "0.11500", "-0.1150")], 11, _tokcol(_LINES[10], 3), ["negative width"]),
    "bad n_body": ([(11, "2224  2", "2224  7")], 12, _tokcol(_LINES[11], 1), ["n_body is 7", "expected 1..5"]),
}


@pytest.mark.parametrize("case", list(_BAD))
def test_malformed_file_positions(tmp_path, case: str) -> None:  # type: ignore[no-untyped-def]
    edits, line, col, words = _BAD[case]
    lines = list(_LINES)
    for k, old, new in sorted(edits, reverse=True):
        if old is None:
            del lines[k]
        else:
            assert old in lines[k]
            lines[k] = lines[k].replace(old, new)
    path = _write(tmp_path, "\n".join(lines) + "\n")
    with pytest.raises(UserError) as err:
        load_species(path)
    assert (err.value.where.line, err.value.where.col) == (line, col), str(err.value)
    assert str(err.value).startswith(f"{path}:{line}:{col}: ")
    for w in words:
        assert w in str(err.value), str(err.value)


def test_missing_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(UserError, match=r"nope\.dat:1:1: cannot read the hadron file"):
        load_species(tmp_path / "nope.dat")


def test_the_codes_mean_what_the_pdg_and_smash_mean(table: SpeciesTable) -> None:
    """The UrQMD-era codes of the packaged file are mapped once (urqmd-pdg-codes.csv) to the state's PDG Monte Carlo
    code, checked with the particle package: same charge, baryon number and a pole mass within the state's range
    (the file's masses are UrQMD's: up to 0.13 GeV off the PDG's for the broad N*, Delta*); the codes the PDG does
    not give (N(1900)-N(2250)) are SMASH's (tests/data/smash), with the right quark content."""
    from particle import Particle
    from particle.pdgid import is_valid

    from spherio_cli.hadrons.species import URQMD_CODES

    from ...helpers.consumers import smash_charge, smash_codes

    smash = {abs(c) for c in smash_codes()}
    codes = set(table.pdg.tolist())
    assert not set(URQMD_CODES) & codes - set(URQMD_CODES.values())  # no old code is left in the table
    for old, new in URQMD_CODES.items():
        if new not in codes:  # the antiparticle of a self-conjugate meson
            continue
        i = int(np.flatnonzero(table.pdg == new)[0])
        if abs(new) > 9_000_000 and abs(new) not in (9000111, 9000211, 9010221):  # no PDG code: SMASH's
            assert abs(new) in smash and smash_charge(new) == table.Q[i], table.names[i]
            continue
        p = Particle.from_pdgid(new)
        assert is_valid(new) and p.three_charge == 3 * table.Q[i], (old, new, table.names[i])
        assert abs(p.mass / 1000 - table.mass[i]) < 0.14, (old, new, table.names[i], p.mass)
    # the states whose old code the PDG gives to another state now carry their own
    for name, code in (("a0(980)(+)", 9000211), ("f0(980)", 9010221), ("K*1410(+)", 100323), ("f0-1370", 10221),
                       ("K*1680(+)", 30323)):
        assert table.names[int(np.flatnonzero(table.pdg == code)[0])] == name
