"""eos/files.py: the EOS text files (manual, section III): layout, bit-exact round trip, strict reading."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from spherio_cli.eos.files import (
    Table,
    format_table,
    read_all,
    read_table,
    reference,
    write_all,
    write_table,
)
from spherio_cli.eos.files_schemas import SCHEMAS, schema
from spherio_cli.errors import Position, UserError

MANUAL_FILES = ("bdy-hrg0.dat", "bdy-qgp0.dat", "bdy-hrg.dat", "bdy-qgp.dat", "eos-eq.dat", "eos-er.dat",
                "eos-sq.dat", "eos-sr.dat", "mix-ee.dat", "mix-tp.dat", "stabl1.dat", "stabl2.dat", "stabl3.dat")
SPECIALS = [5e-324, -0.0, 0.0, np.finfo(float).max, -np.finfo(float).tiny, 0.1, 1 / 3, -2.0 / 3e-300, 1e22, 2.0**-1074]


def random_data(name: str, seed: int, shape: tuple[int, ...] | None = None) -> tuple[np.ndarray, tuple[int, ...]]:
    """Doubles spread over the whole exponent range, with the awkward ones (subnormals, -0, max) up front."""
    sch = SCHEMAS[name]
    shape = shape or ((7,) if sch.ndim == 1 else (3, 4))
    rng = np.random.default_rng(seed)
    n = int(np.prod(shape)) * len(sch.columns)
    flat = rng.uniform(-1, 1, n) * 10.0 ** rng.integers(-300, 300, n)
    flat[: len(SPECIALS)] = SPECIALS
    return flat.reshape(-1, len(sch.columns)), shape


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


# --- the schemas -------------------------------------------------------------------------------------------------


def test_the_schemas_are_the_manuals_files_with_their_columns():
    assert set(SCHEMAS) == set(MANUAL_FILES)
    assert SCHEMAS["bdy-qgp.dat"].names == (
        "xtm", "xmub", "xmus", "eedstqgp", "tpdstqgp", "bbdstqgp", "ssdstqgp", "xfsqgp", "ppdstqgp",
        "eedsthrg", "tpdsthrg", "bbdsthrg", "ssdsthrg", "xfshrg", "ppdsthrg")
    assert SCHEMAS["bdy-hrg.dat"].names == SCHEMAS["bdy-qgp.dat"].names
    assert SCHEMAS["bdy-qgp0.dat"].names == ("xtm", "xmub", "xmus", "eedstqgp", "tpdstqgp", "bbdstqgp", "ppdstqgp")
    assert SCHEMAS["eos-eq.dat"].names == ("edeq", "sdeq", "rhobeq", "ppeq", "tteq", "mubeq", "museq")
    assert SCHEMAS["eos-sq.dat"].names == ("edsq", "sdsq", "rhobsq", "ppsq", "ttsq", "mubsq", "mussq")
    assert SCHEMAS["eos-eq.dat"].header == ("n_rhob", "n_e") and SCHEMAS["eos-sr.dat"].header == ("n_rhob", "n_s")
    assert SCHEMAS["eos-eq.dat"].index == ("rhobeq", "edeq") and SCHEMAS["eos-sq.dat"].index == ("rhobsq", "sdsq")
    assert len(SCHEMAS["mix-ee.dat"].columns) == 8 and SCHEMAS["mix-tp.dat"].names[-1] == "xlamtp"
    assert SCHEMAS["stabl1.dat"].names == ("temp", "chemb", "utb", "utab", "denom")
    assert SCHEMAS["stabl2.dat"].names == ("ut", "mt", "xintg")
    assert SCHEMAS["stabl3.dat"].names == ("xx_T", "xx_ub", "xx_P")
    for sch in SCHEMAS.values():
        assert sch.comment == sch.name.startswith("bdy")  # only the bdy files keep a comment line
        assert sch.ndim == (1 if sch.name.startswith("bdy") else 2)
        assert sch.decided == sch.name.startswith(("mix", "stabl"))


def test_an_unknown_file_or_column_lists_the_valid_ones():
    with pytest.raises(ValueError, match=r"eos-eq\.dat"):
        schema("eos-xx.dat")
    with pytest.raises(KeyError, match="edeq sdeq"):
        SCHEMAS["eos-eq.dat"].position("rho")


def test_the_reference_documents_every_file_and_column():
    text = reference()
    for sch in SCHEMAS.values():
        assert f"## {sch.name}" in text and f"`{' '.join(sch.header)}`" in text
        section = text.split(f"## {sch.name}\n")[1].split("\n## ")[0]
        for i, col in enumerate(sch.columns, 1):
            assert f"| {i} | `{col.name}` | {col.unit or '-'} |" in section
        assert ("spherio's decision" in section) == sch.decided


# --- writing and the round trip --------------------------------------------------------------------------------


@pytest.mark.parametrize("name", MANUAL_FILES)
def test_the_round_trip_is_bit_exact(tmp_path: Path, name: str):
    data, shape = random_data(name, seed=sum(map(ord, name)))
    path = write_table(tmp_path / name, name, data, shape if SCHEMAS[name].ndim == 2 else None)
    table = read_table(path, name)
    assert table.name == name and table.shape == shape and table.data.dtype == np.float64
    assert np.array_equal(bits(table.data), bits(data))
    assert table.comment == (SCHEMAS[name].default_comment if SCHEMAS[name].comment else None)
    for j, col in enumerate(SCHEMAS[name].names):
        assert np.array_equal(bits(table.column(col)), bits(data[:, j]))
    assert list(tmp_path.iterdir()) == [path]  # atomic: no temporary file left behind


def test_the_text_is_header_comment_and_blank_separated_numbers(tmp_path: Path):
    data = np.arange(14.0).reshape(2, 7)
    text = format_table("bdy-qgp0.dat", data, comment="  T  muB ... (kept as is) ")
    lines = text.split("\n")
    assert lines[0] == "2" and lines[1] == "  T  muB ... (kept as is) " and lines[-1] == ""
    fortran_real = re.compile(r"[+-]?[0-9]\.[0-9]{16}e[+-][0-9]{2,3}\Z")
    assert all(fortran_real.match(tok) for line in lines[2:] for tok in line.split())
    assert format_table("stabl2.dat", np.zeros((6, 3)), (2, 3)).split("\n")[0] == "2 3"
    assert format_table("eos-eq.dat", np.ones((1, 7)), (1, 1)).count("\n") == 2  # no comment line
    path = tmp_path / "bdy-qgp0.dat"
    path.write_text(text)
    assert read_table(path, "bdy-qgp0.dat").comment == "  T  muB ... (kept as is) "


def test_a_large_grid_reads_back_exactly(tmp_path: Path):
    data, shape = random_data("eos-eq.dat", seed=150, shape=(50, 150))
    table = read_table(write_table(tmp_path / "eos-eq.dat", "eos-eq.dat", data, shape), "eos-eq.dat")
    assert table.shape == (50, 150) and np.array_equal(bits(table.data), bits(data))


def test_grid_follows_the_fortran_loop_order(tmp_path: Path):
    n_outer, n_inner = 3, 5
    i, j = np.meshgrid(np.arange(n_outer), np.arange(n_inner), indexing="ij")
    data = np.zeros((n_outer * n_inner, 7))
    data[:, 0] = (10 * i + j).ravel()  # edeq: the inner loop
    data[:, 2] = i.ravel()  # rhobeq: the outer loop
    path = write_table(tmp_path / "eos-eq.dat", "eos-eq.dat", data, (n_outer, n_inner))
    lines = path.read_text().splitlines()
    assert lines[0].split() == ["3", "5"]
    table = read_table(path, "eos-eq.dat")
    for a in range(n_outer):
        for b in range(n_inner):
            row = a * n_inner + b
            assert table.grid("edeq")[a, b] == 10 * a + b == float(lines[1 + row].split()[0])
            assert table.grid("rhobeq")[a, b] == a
    assert table.grid("edeq").shape == (n_outer, n_inner)
    with pytest.raises(ValueError, match="1-d"):
        Table("bdy-qgp0.dat", (1,), "c", np.ones((1, 7))).grid("xtm")


@pytest.mark.parametrize(("name", "data", "shape", "comment", "match"), [
    ("eos-eq.dat", np.ones((4, 7)), None, None, "give shape"),
    ("eos-eq.dat", np.ones((4, 7)), (2, 3), None, "4 rows for shape"),
    ("eos-eq.dat", np.ones((4, 7)), (4,), None, "2 positive counts"),
    ("eos-eq.dat", np.ones((0, 7)), (0, 4), None, "positive counts"),
    ("eos-eq.dat", np.ones((4, 6)), (2, 2), None, r"expected \(rows, 7\)"),
    ("eos-eq.dat", np.ones(7), (1, 1), None, r"expected \(rows, 7\)"),
    ("eos-eq.dat", np.ones((1, 7)), (1, 1), "a comment", "no comment line"),
    ("bdy-qgp0.dat", np.ones((2, 7)), (3,), None, "2 rows for shape"),
    ("bdy-qgp0.dat", np.ones((2, 7)), None, "two\nlines", "line break"),
    ("bdy-qgp0.dat", np.ones((2, 7)), None, " 1 2 3 4 5 6 7", "reads as a data row"),
    ("bdy-qgp0.dat", np.array([[1, 2, 3, np.nan, 5, 6, 7.0]]), None, None, "nan in row 0 column eedstqgp"),
    ("stabl3.dat", np.array([[1, 2, -np.inf]]), (1, 1), None, "-inf in row 0 column xx_P"),
    ("no-such.dat", np.ones((1, 7)), None, None, "not an EOS file"),
])
def test_bad_data_is_refused(tmp_path: Path, name, data, shape, comment, match):
    with pytest.raises(ValueError, match=match):
        write_table(tmp_path / "out.dat", name, data, shape, comment)
    assert not list(tmp_path.iterdir())


def test_a_table_is_frozen_and_checked():
    table = Table("stabl2.dat", (1, 2), None, [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    with pytest.raises(ValueError):
        table.data[0, 0] = 9.0
    with pytest.raises(ValueError, match="has no comment"):
        Table("stabl2.dat", (1, 1), "c", np.ones((1, 3)))
    with pytest.raises(ValueError, match="rows for shape"):
        Table("stabl2.dat", (2, 2), None, np.ones((3, 3)))


# --- reading: the Fortran conventions spherio accepts ----------------------------------------------------------


def test_fortran_d_exponents_tabs_crlf_and_trailing_blank_lines_are_read(tmp_path: Path):
    path = tmp_path / "stabl3.dat"
    path.write_bytes(b"  1   2\r\n1.0D+00\t2.5d-3 -3D2\r\n.5 +4. 0e-999\r\n\r\n   \n\t\n")
    table = read_table(path, "stabl3.dat")
    assert table.shape == (1, 2)
    assert table.data.tolist() == [[1.0, 0.0025, -300.0], [0.5, 4.0, 0.0]]


# --- reading: every error with its position --------------------------------------------------------------------

R7 = "1 2 3 4 5 6 7"
ERRORS = [
    # (file, text, line, col, words in the message)
    ("stabl3.dat", "", 1, 1, "the file is empty; expected a header line: two positive integers (ntb3x ntb3y"),
    ("stabl3.dat", "\n   \n", 1, 1, "the file is empty"),
    ("stabl3.dat", "2.0 1\n1 2 3\n4 5 6\n", 1, 1, "'2.0' is not an integer"),
    ("stabl3.dat", "2 x\n1 2 3\n4 5 6\n", 1, 3, "'x' is not an integer"),
    ("stabl3.dat", "2\n1 2 3\n4 5 6\n", 1, 2, "the header has 1 of 2 counts"),
    ("stabl3.dat", "2 1 5\n1 2 3\n4 5 6\n", 1, 5, "extra field '5' on the header line"),
    ("stabl3.dat", "0 1\n", 1, 1, "header count 0 is not positive"),
    ("stabl3.dat", " 2 -1\n", 1, 4, "header count -1 is not positive"),
    ("bdy-qgp0.dat", "2 3\ncomment\n", 1, 3, "extra field '3' on the header line; expected one positive integer (n,"),
    ("bdy-qgp0.dat", "2\n", 2, 1, "the comment line is missing"),
    ("bdy-qgp0.dat", f"2\n{R7}\n{R7}\n", 2, 1, "line 2 is a data row where the comment line should be"),
    ("bdy-qgp0.dat", f"3\nxtm ...\n{R7}\n{R7}\n", 5, 1, "ends after 2 of the 3 rows the header gives"),
    ("stabl3.dat", "2 2\n1 2 3\n4 5 6\n7 8 9\n\n  \n", 5, 1,
     "ends after 3 of the 4 rows the header gives; expected 4 rows of 3"),
    ("stabl3.dat", "2 1\n1 2 3\n4 5 6\n\n   7 8 9\n\n", 5, 4, "extra line after the 2 rows the header gives"),
    ("stabl3.dat", "1 1\n1 2 3 4\n", 2, 7, "extra field '4' in row 1 of 1"),
    ("stabl3.dat", "1 1\n1.5  2.25\n", 2, 10, "2 numbers in row 1 of 1; expected 3 numbers (xx_T xx_ub xx_P)"),
    ("stabl3.dat", "2 1\n1 2 3\n\n4 5 6\n", 3, 1, "blank line in row 2 of 2"),
    ("bdy-qgp0.dat", f"2\nc\n{R7}\n1 2 3 4 5 6\n", 4, 12, "6 numbers in row 2 of 2; expected 7 numbers (xtm"),
    ("stabl3.dat", "1 1\n1 abc 3\n", 2, 3, "'abc' is not a number; expected a number for xx_ub"),
    ("stabl3.dat", "1 1\n1 2,5 3\n", 2, 3, "'2,5' is not a number"),
    ("stabl3.dat", "1 1\n1 1_0 3\n", 2, 3, "'1_0' is not a number"),
    ("stabl3.dat", "1 1\n1 2 3x\n", 2, 5, "'3x' is not a number; expected a number for xx_P"),
    ("stabl3.dat", "1 1\nxx_T xx_ub xx_P\n1 2 3\n", 2, 1, "is not a number; expected a number for xx_T "
                                                           "(stabl3.dat has no comment line after the header)"),
    ("stabl3.dat", "1 1\n1 NaN 3\n", 2, 3, "'NaN' is not a finite number"),
    ("stabl3.dat", "1 1\n1 2 -Infinity\n", 2, 5, "'-Infinity' is not a finite number"),
    ("stabl3.dat", "1 1\n1 2 1.0D999\n", 2, 5, "'1.0D999' overflows a double; expected a finite number for xx_P"),
    ("stabl3.dat", "1 1\n1 -1e-999 3\n", 2, 3, "'-1e-999' underflows a double"),
]


@pytest.mark.parametrize(("name", "text", "line", "col", "words"), ERRORS)
def test_each_problem_is_reported_at_its_line_and_column(tmp_path: Path, name, text, line, col, words):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    with pytest.raises(UserError) as info:
        read_table(path, name)
    assert info.value.where == Position(str(path), line, col)
    assert str(info.value).startswith(f"{path}:{line}:{col}: ")
    assert words in str(info.value)


def test_a_missing_or_unreadable_file_is_a_user_error(tmp_path: Path):
    with pytest.raises(UserError, match=r"eos-eq.dat:1:1: no such file; expected the EOS table eos-eq.dat"):
        read_table(tmp_path / "eos-eq.dat", "eos-eq.dat")
    with pytest.raises(UserError, match="cannot read the file"):
        read_table(tmp_path, "eos-eq.dat")


# --- whole sets -------------------------------------------------------------------------------------------------


def test_write_all_and_read_all_round_trip_the_whole_set(tmp_path: Path):
    given = {}
    for k, name in enumerate(MANUAL_FILES):
        data, shape = random_data(name, seed=k)
        given[name] = Table(name, shape, "my comment", data) if k % 2 and SCHEMAS[name].comment else (data, shape)
    paths = write_all(tmp_path, given)
    assert sorted(p.name for p in paths) == sorted(MANUAL_FILES)
    tables = read_all(tmp_path)
    assert list(tables) == list(SCHEMAS)
    for name, value in given.items():
        data = value.data if isinstance(value, Table) else value[0]
        assert np.array_equal(bits(tables[name].data), bits(data))
    assert tables["bdy-qgp0.dat"].comment == "my comment"
    assert tables["bdy-hrg0.dat"].comment == SCHEMAS["bdy-hrg0.dat"].default_comment
    assert list(read_all(tmp_path, ["stabl2.dat", "eos-eq.dat"])) == ["stabl2.dat", "eos-eq.dat"]


def test_write_all_writes_nothing_when_one_table_is_bad(tmp_path: Path):
    good = random_data("stabl2.dat", seed=1)
    with pytest.raises(ValueError, match="nan"):
        write_all(tmp_path, {"stabl2.dat": good, "stabl3.dat": (np.full((1, 3), np.nan), (1, 1))})
    with pytest.raises(ValueError, match=r"is a stabl2\.dat table"):
        write_all(tmp_path, {"stabl3.dat": Table("stabl2.dat", good[1], None, good[0])})
    assert not list(tmp_path.iterdir())


def test_read_all_reports_the_first_problem(tmp_path: Path):
    names = ["stabl1.dat", "stabl2.dat", "stabl3.dat"]
    write_all(tmp_path, {n: random_data(n, seed=2) for n in names})
    (tmp_path / "stabl3.dat").write_text("1 1\n1 2\n")
    (tmp_path / "stabl2.dat").write_text("1 1\n1 x 3\n")
    with pytest.raises(UserError) as info:
        read_all(tmp_path, names)
    assert info.value.where == Position(str(tmp_path / "stabl2.dat"), 2, 3)
    (tmp_path / "stabl2.dat").unlink()
    with pytest.raises(UserError, match=r"stabl2.dat:1:1: no such file"):
        read_all(tmp_path, names)
    with pytest.raises(ValueError, match="not an EOS file"):
        read_all(tmp_path, ["stabl1.dat", "eos.dat"])


def test_docs_eos_tables_md_is_generated_from_the_schemas():
    from spherio_cli.eos.files import reference

    from ..helpers.paths import ROOT

    path = ROOT / "docs" / "eos-tables.md"
    assert path.read_text(encoding="utf-8") == reference(), "docs/eos-tables.md is stale: run 'make docs'"
