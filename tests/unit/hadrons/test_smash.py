"""SMASH's hadron list read as spherio's species table (hadrons/smash.py), on SMASH's own default files.

References: the conservation laws (every channel SMASH's isospin expansion makes must conserve B, S, C and Q,
which the Clebsch-Gordan coefficients alone do not impose), textbook isospin coefficients, SMASH's charge rule as
the List-modus test helper writes it independently (tests/helpers/consumers.py), and the ``particle`` package.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from spherio_cli.errors import UserError
from spherio_cli.hadrons import pdgcode
from spherio_cli.hadrons.smash import clebsch_gordan_sqr, read_smash
from spherio_cli.hadrons.species import load_species
from tests.helpers.consumers import smash_charge, smash_codes
from tests.helpers.paths import ROOT

SMASH = ROOT / "tests" / "data" / "smash"
PARTICLES = (SMASH / "particles.txt").read_text(encoding="utf-8")
DECAYS = (SMASH / "decaymodes.txt").read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def table():
    return load_species(SMASH)


def channels(t, name: str) -> dict[tuple[str, ...], float]:
    i = t.names.index(name)
    sl = t.channels(i)
    return {tuple(sorted(t.names[t.index(d)] for d in t.daughters[j, : t.n_body[j]])): float(t.branching[j])
            for j in range(sl.start, sl.stop)}


def test_the_states_are_smash_s(table):
    """Every code of particles.txt and its antiparticle, once; the hadrons are exactly SMASH's List-modus codes."""
    codes = set(table.pdg[table.hadron].tolist())
    assert codes <= smash_codes()  # which add -c for every code, pi0 and eta too
    assert {c for c in codes if c > 0} == {c for c in smash_codes() if c > 0 and pdgcode.is_hadron(c)}
    assert {-111, -221, -113, -333, -22} & set(table.pdg.tolist()) == set()  # self-conjugate: no antiparticle
    assert set(table.pdg[~table.hadron].tolist()) == {11, -11, 12, -12, 13, -13, 15, -15, 22}
    names = dict(zip(table.pdg.tolist(), table.names, strict=True))
    assert [names[c] for c in (211, -211, 111, 311, -311, -321, 2212, -2212, 3122, -3122, 3334, -3334)] == [
        "π⁺", "π⁻", "π⁰", "K⁰", "K̅⁰", "K̅⁻", "N⁺", "N̅⁻", "Λ", "Λ̅", "Ω⁻", "Ω̅⁺"]
    i = table.index(113)
    assert (table.mass[i], table.width[i], table.g[i], table.g_isospin[i]) == (0.776, 0.149, 3, 3)
    assert table.g[table.index(2224)] == 4 and table.g_isospin[table.index(2224)] == 4  # Delta: J 3/2, I 3/2


def test_quantum_numbers_against_smash_rule_and_particle(table):
    """Q from spherio's digits equals SMASH's rule (the independent test helper) for every hadron, and the
    particle package's Q, B and 2J+1 for every code it knows."""
    from particle import Particle
    from particle.pdgid import is_baryon

    known = 0
    for k in np.flatnonzero(table.hadron):
        code = int(table.pdg[k])
        assert table.Q[k] == smash_charge(code), code
        try:
            p = Particle.from_pdgid(code)
        except Exception:  # SMASH's own codes of unmeasured states (99...)
            continue
        known += 1
        assert round(p.charge) == table.Q[k] and int(is_baryon(code)) * np.sign(code) == table.B[k], code
        if p.J is not None:
            assert round(2 * p.J + 1) == table.g[k], code
    assert known > 450  # 473 of the 633


def test_every_channel_conserves_the_charges(table):
    """Each unstable state decays by channels of the same B, S, C and Q, their ratios adding up to 1."""
    index = {int(p): i for i, p in enumerate(table.pdg)}
    unstable = 0
    for i in range(len(table)):
        sl = table.channels(i)
        assert math.isclose(table.branching[sl].sum(), 1.0, abs_tol=1e-12), table.names[i]
        if table.stable[i]:
            continue
        unstable += 1
        for j in range(sl.start, sl.stop):
            kids = [index[int(d)] for d in table.daughters[j, : table.n_body[j]]]
            for q in (table.B, table.S, table.C, table.Q):
                assert q[i] == sum(q[k] for k in kids), (table.names[i], [table.names[k] for k in kids])
        assert table.threshold[i] < table.mass[i] or table.width[i] == 0.0, table.names[i]
    assert unstable > 400


def test_a_state_no_channel_of_which_opens_is_kept_stable(table, caplog):
    """SMASH's h_c decays only to eta_c omega, 0.24 GeV above its pole mass but for omega's tail (which SMASH's
    mass-dependent widths reach, spherio's decays, cut 4 widths below omega's pole, not): kept stable, said."""
    import logging

    assert table.stable[table.index(10443)] and table.width[table.index(10443)] == 0.0
    with caplog.at_level(logging.WARNING, logger="spherio"):
        read_smash(PARTICLES, DECAYS)
    assert "hc: no decay channel opens at the pole mass" in caplog.text


def test_isospin_coefficients():
    """Textbook squared Clebsch-Gordan coefficients (arguments doubled), and the expansions SMASH makes of them."""
    assert clebsch_gordan_sqr(2, 1, 3, 0, 1, 1) == pytest.approx(2 / 3)  # Delta+ -> p pi0
    assert clebsch_gordan_sqr(2, 1, 3, 2, -1, 1) == pytest.approx(1 / 3)  # Delta+ -> n pi+
    assert clebsch_gordan_sqr(2, 2, 0, 2, -2, 0) == pytest.approx(1 / 3)
    assert clebsch_gordan_sqr(2, 2, 2, 0, 0, 0) == 0.0  # rho0 -/-> pi0 pi0
    assert clebsch_gordan_sqr(2, 2, 4, 0, 0, 0) == pytest.approx(2 / 3)
    assert clebsch_gordan_sqr(1, 1, 2, 1, 1, 0) == 0.0  # m1 + m2 != m


def test_expansions(table):
    assert channels(table, "ρ⁰") == {("π⁺", "π⁻"): 1.0}
    delta = channels(table, "Δ⁺")
    assert delta == pytest.approx({("N⁺", "π⁰"): 2 / 3, ("N⁰", "π⁺"): 1 / 3})
    kstar = channels(table, "K̅*(892)⁻")  # the anti-multiplet: the conjugate channels
    assert kstar == pytest.approx({("K̅⁰", "π⁻"): 2 / 3, ("K̅⁻", "π⁰"): 1 / 3})
    # phi: named states (K+ K-, K0 K0bar) as they are, pi rho expanded (I = 0: a third each), renormalised
    phi = channels(table, "φ")
    total = 0.492 + 0.340 + 0.152 + 0.013 + 0.00127
    assert phi[("K̅⁻", "K⁺")] == pytest.approx(0.492 / total)
    assert phi[("π⁰", "ρ⁰")] == phi[("π⁺", "ρ⁻")] == pytest.approx(0.152 / 3 / total)
    # SMASH's default files have no three-body line of multiplets for an unstable state: the three-body coupling
    # on a table of its own. omega (I = 0) -> pi pi pi: the pair couples to I_ab = 1 only; <1 0 1 0 | 1 0> = 0
    # leaves no pi0 pi0 pi0, and the orderings of pi+ pi- pi0 add up to the whole (completeness)
    small = read_smash("π 0.138 7.7e-9 - 111 211\nω 0.783 8.49e-3 - 223\n", "ω\n1. 1 π π π\n")
    assert channels(small, "ω") == pytest.approx({("π⁰", "π⁺", "π⁻"): 1.0})


def test_stable_by_smash_s_cutoff(table):
    """Widths below 1e-5 GeV are stable at the pole mass: Sigma0 (8.9e-6 GeV) stays, which the packaged table
    decays to Lambda gamma; omega and the K*(892) decay."""
    for code in (211, 111, 321, 221, 2212, 3122, 3212, -3212, 3312, 3334, 411):
        i = table.index(code)
        assert table.stable[i] and table.width[i] == 0.0, code
    assert not load_species().stable[load_species().index(3212)]
    for code in (223, 323, 2224, 113):
        assert not table.stable[table.index(code)]


@pytest.mark.parametrize(("particles", "decays", "where", "words"), [
    ("ρ 0.776 0.149 - 113 213\nπ 0.138 0 - 111 211\n", "ρ\n1. 1 π pion\n", "decaymodes.txt:2:8",
     "'pion' is neither an isospin multiplet nor a state"),
    ("ρ 0.776 0.149 - 113 213\nπ 0.138 0 - 111 211\n", "ρ\n1. 1 π π\nρ\n1. 1 π π\n", "decaymodes.txt:3:1",
     "listed twice"),
    ("ρ 0.776 0.149 - 113 213\nπ 0.138 0 - 111 211\n", "ρ⁰\n1. 1 π π\n", "decaymodes.txt:1:1",
     "not an isospin multiplet"),
    ("ρ 0.776 0.149 - 113 213\nπ 0.138 0 - 111 211\n", "1. 1 π π\n", "decaymodes.txt:1:1", "before the first"),
    ("σ 0.8 0.4 + 9000221\nπ 0.138 0 - 111 211\nη 0.548 0 - 221\n", "σ\n1. 0 π η\n", "decaymodes.txt:2:1",
     "forbidden by isospin"),
    ("ρ 0.776 0.149 - 113 213\nπ 0.138 0 - 111 211\n", "", "particles.txt:1:17",
     "ρ⁰ has a width of 0.149 GeV and no decay modes"),
    ("ρ 0.776 0.149 - 113 213\nπ 0.138 0 - 111 211\n", "ρ\n1. 1 π⁺ π⁺\n", "decaymodes.txt:2:1",
     "daughters' charge 2"),
    ("ρ 0.2 0.149 - 113 213\nπ 0.138 0 - 111 211\n", "ρ\n1. 1 π π\n", "decaymodes.txt:2:1", "Manley-Saleski"),
    ("d 1.8756 0 + 1000010020\n", "", "particles.txt:1:14", "is a nucleus"),
    ("ρ 0.776 -0.1 - 113\n", "", "particles.txt:1:9", "not a number >= 0"),
    ("ρ 0.776 0.149 x 113\n", "", "particles.txt:1:15", "the parity"),
    ("ρ 0.776 0.149 -\n", "", "particles.txt:1:16", "4 fields"),
    ("π 0.138 0 - 211 211\n", "", "particles.txt:1:17", "listed twice"),
])
def test_errors_name_file_line_and_column(particles, decays, where, words):
    with pytest.raises(UserError) as err:
        read_smash(particles, decays)
    assert str(err.value).startswith(where) and words in str(err.value), str(err.value)


def test_a_folder_or_particles_txt(tmp_path: Path, table):
    """fname hadrons may name the folder or particles.txt; decaymodes.txt is read beside it; the shared format
    is still read as before (its first field a code)."""
    assert load_species(SMASH / "particles.txt").pdg.tolist() == table.pdg.tolist()
    (tmp_path / "particles.txt").write_text(PARTICLES, encoding="utf-8")
    with pytest.raises(UserError, match=r"decaymodes\.txt:1:1: cannot read SMASH's decaymodes\.txt"):
        load_species(tmp_path / "particles.txt")
    from importlib import resources

    shared = tmp_path / "mine.dat"
    shared.write_text(resources.files("spherio_cli.hadrons").joinpath("pdg-urqmd_v3.3+.dat").read_text())
    mine = load_species(shared)
    assert len(mine) == len(load_species()) and 10221 in mine  # read with its own (UrQMD-era) codes
