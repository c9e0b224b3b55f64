"""keywords.py: the table holds every keyword of the manual, with valid defaults, and docs/options.md follows it."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from spherio_cli.options import keywords as kw
from spherio_cli.options.keywords import TABLE, BadValue, Kind
from spherio_cli.options.presets import PRESETS
from spherio_cli.options.reference import render

from ...helpers.paths import ROOT

# Every keyword the SPheRIO v4.01 manual names (sections I and II), with the statement that sets it.
MANUAL = {
    "set": "laproj maproj latarg matarg ecms nfreeze nfull tempoico nxico nyico nzico xminico xmaxico yminico "
           "ymaxico zminico zmaxico hxy het dtau ibugflg iprtflg tempqmout tempfzout tempfinal kappa idecomode "
           "itrinimode iquimmode ieos ihydromode itrobmode idimension iviscosity icomode ifzlistfmt bminim bmaxim",
    "switch": "mprcsion emcontinua sphsplit freezeout quimfz ihbt xell",
    "fname": "ico fzout",
    "read": "fzoutTable",
    "write": "fzoutTable",
    "skip": "icotable",
}

# The mode numbers the manual lists for each code keyword.
MANUAL_CODES = {
    "ibugflg": {0, 1, 2, 3, 7, 8, 9, 10, 11, 12, 13, 15, 20, 21, 30},
    "ieos": {0, 1, 2, 3, 4, 7, 8, 99},
    "icomode": {0, 1, 2},
    "itrinimode": {0, 9, 11, 15},
    "idecomode": {1, 2},
    "iquimmode": {1, 2, 3, 4, 5, 6},
    "ihydromode": {0, 1},
    "itrobmode": {0, 1, 2, 8, 9, 12, 13, 14, 15},
    "idimension": {2, 3},
    "iviscosity": {0, 1, 2, 3},
    "ifzlistfmt": {1, 2, 3, 4},
}


@pytest.mark.parametrize("statement", sorted(MANUAL))
def test_every_keyword_of_the_manual_is_in_the_table(statement):
    for name in MANUAL[statement].split():
        k = kw.lookup(statement, name)
        assert k is not None, f"{statement} {name}"
        assert not k.extension, f"{statement} {name} is the manual's, not an extension"


def test_keywords_not_in_the_manual_are_marked_as_extensions():
    manual = {(s, n) for s, names in MANUAL.items() for n in names.split()}
    extras = [k for k in TABLE if (k.statement, k.name) not in manual]
    assert extras, "spherio adds at least the seed"
    assert all(k.extension for k in extras)


@pytest.mark.parametrize("name", sorted(MANUAL_CODES))
def test_mode_numbers_are_the_manuals(name):
    choices = kw.BY_FIELD[name].choices
    assert set(choices) >= MANUAL_CODES[name]
    extra = set(choices) - MANUAL_CODES[name]  # spherio's own modes say so
    assert all(choices[c].endswith("(extension)") for c in extra), extra


def test_fields_are_unique_and_every_entry_is_complete():
    assert len({k.field for k in TABLE}) == len(TABLE)
    for k in TABLE:
        assert k.block in kw.BLOCKS and k.statement in kw.STATEMENTS and k.doc
        assert (k.kind is Kind.CODE) == (k.choices is not None), k.name


@pytest.mark.parametrize("k", TABLE, ids=lambda k: k.field)
def test_defaults_are_allowed_values(k):
    if k.kind in (Kind.INT, Kind.FLOAT, Kind.CODE):
        k.check(k.default)
        assert k.convert(k.show(k.default)) == k.default
    elif k.kind is Kind.SWITCH:
        assert k.convert(k.show(k.default)) is k.default


def test_numbers_accept_fortran_exponents_and_reject_the_rest():
    kappa = kw.BY_FIELD["kappa"]
    assert kappa.convert("3.0d-1") == pytest.approx(0.3)
    assert kappa.convert(".5E+1") == 5.0
    for bad in ("nan", "inf", "1e999", "0.3.1", "1,5", "", "0x10"):
        with pytest.raises(BadValue):
            kappa.convert(bad)
    with pytest.raises(BadValue, match="out of range"):
        kappa.convert("0")  # kappa > 0


def test_integers_and_codes():
    nx = kw.BY_FIELD["nxico"]
    assert nx.convert("25") == 25
    for bad in ("2.5", "25.0", "1e2", "0"):
        with pytest.raises(BadValue):
            nx.convert(bad)
    ieos = kw.BY_FIELD["ieos"]
    assert ieos.convert("02") == 2 and ieos.show(2) == "02"
    with pytest.raises(BadValue, match="not a mode"):
        ieos.convert("05")


def test_ranges_print_as_they_are_checked():
    assert kw.BY_FIELD["hxy"].expected == "a number > 0 [fm]"
    assert kw.BY_FIELD["laproj"].expected == "an integer in [1, 120]"
    assert kw.BY_FIELD["ieos"].expected.startswith("one of 00, 01, 02")
    assert math.isclose(kw.BY_FIELD["tempfzout"].default, 0.135)


def test_every_ibugflg_mode_has_a_preset_whose_overrides_are_valid():
    assert set(PRESETS) == set(kw.IBUGFLG_MODES)
    for preset in PRESETS.values():
        for field, value in preset.overrides.items():
            kw.BY_FIELD[field].check(value)
        assert not (preset.reserved and preset.overrides)


def test_docs_options_md_is_generated_from_the_table():
    path = ROOT / "docs" / "options.md"
    assert path.read_text(encoding="utf-8") == render(), "docs/options.md is stale: run 'make docs'"


def test_the_reference_lists_every_keyword():
    text = render()
    for k in TABLE:
        assert f"`{k.usage.replace('|', chr(92) + '|')}`" in text


def test_paths_resolve_against_the_base_folder(tmp_path: Path):
    ico = kw.BY_FIELD["ico"]
    assert ico.convert("a/b.ico", tmp_path) == tmp_path / "a" / "b.ico"
    assert ico.convert("/abs/b.ico", tmp_path) == Path("/abs/b.ico")
