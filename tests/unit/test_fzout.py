"""output/fzout.py: the freeze-out table round-trips exactly, and a malformed one is a UserError at FILE:LINE:COL."""

from __future__ import annotations

import os

import numpy as np
import pytest

from spherio_cli.errors import UserError
from spherio_cli.output.fzout import COLUMNS, FLAT_IN_2D, FORMAT_LINE, PHYSICAL, read_fzout, reference, write_fzout
from spherio_cli.state import SURFACE_KINDS, FreezeoutSurface

PROVENANCE = ["spherio 0.1.0", "options run.optns", "seed 12345"]


def _floats(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Doubles over many decades, with signs, zeros, -0.0 and a subnormal: the digits repr has to keep."""
    a = rng.standard_normal(shape) * 10.0 ** rng.integers(-30, 30, size=shape)
    flat = a.reshape(-1)
    if flat.size >= 4:
        flat[:4] = [0.0, -0.0, 5e-324, 1.7976931348623157e308]
    return a


def random_surface(n: int, dim: int, seed: int = 1) -> FreezeoutSurface:
    rng = np.random.default_rng(seed)
    arrays = {}
    for name in FreezeoutSurface.names():
        width = FreezeoutSurface.width(name)[0] if FreezeoutSurface.width(name) else None
        shape = (n,) if width is None else (n, width)
        arrays[name] = _floats(rng, shape)
    arrays["kind"] = rng.choice(list(SURFACE_KINDS), size=n).astype(np.int8)
    arrays["ident"] = rng.integers(-(2**63), 2**63 - 1, size=n, dtype=np.int64)
    arrays["hasxn"] = rng.random(n) < 0.5
    # the columns with a physical range (PHYSICAL) inside it; the other columns keep the extreme doubles
    for col in COLUMNS:
        if col.name in PHYSICAL or (dim == 2 and col.name in FLAT_IN_2D):
            lo, hi, _ = PHYSICAL.get(col.name, (0.0, 0.0, False))
            top, bottom = min(hi, 1e3), max(lo, -1e3)
            values = np.zeros(n) if col.name in FLAT_IN_2D and dim == 2 else \
                bottom + (top - bottom) * (0.01 + 0.98 * rng.random(n))
            if col.index is None:
                arrays[col.field] = values
            else:
                arrays[col.field][:, col.index] = values
    if n:
        arrays["ident"][0] = 2**63 - 1
        arrays["tempfrsxn"][~arrays["hasxn"]] = np.nan  # "not set" is allowed in the *xn columns
    return FreezeoutSurface(dim, 0.1 + rng.random() / 7, **arrays)


def assert_same(a: FreezeoutSurface, b: FreezeoutSurface) -> None:
    assert a.dim == b.dim
    assert np.float64(a.tempfzout).tobytes() == np.float64(b.tempfzout).tobytes()
    for name in FreezeoutSurface.names():
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape, name
        assert np.array_equal(x, y, equal_nan=True), name
        assert x.tobytes() == y.tobytes(), name  # bit for bit: -0.0 stays -0.0


@pytest.mark.parametrize("dim", [2, 3])
def test_a_random_surface_reads_back_bit_for_bit(tmp_path, dim):
    surface = random_surface(200, dim, seed=dim)
    path = tmp_path / "fzout.data"
    write_fzout(path, surface, PROVENANCE)
    assert_same(read_fzout(path), surface)
    assert [p.name for p in tmp_path.iterdir()] == ["fzout.data"]  # atomic: no temporary left


def test_the_header_names_the_format_provenance_scalars_and_every_column(tmp_path):
    path = tmp_path / "fzout.data"
    write_fzout(path, random_surface(3, 3), PROVENANCE)
    lines = path.read_text().splitlines()
    assert lines[0] == FORMAT_LINE == "# spherio fzout table, format 2"
    assert lines[1:4] == [f"# {p}" for p in PROVENANCE]
    assert lines[4] == "# dim 3"
    assert lines[5].startswith("# tempfzout ")
    assert lines[6].startswith("# columns: ident[1] kind[1] hasxn[1] xfrs_tau[fm/c] xfrs_x[fm] xfrs_y[fm] xfrs_eta[1]")
    names = [tok.split("[")[0] for tok in lines[6].split()[2:]]
    assert names == [c.name for c in COLUMNS]
    assert len(lines) == 7 + 3


def test_every_surface_field_and_component_has_a_column():
    covered = {(c.field, c.index) for c in COLUMNS}
    want = set()
    for name in FreezeoutSurface.names():
        width = FreezeoutSurface.width(name)[0] if FreezeoutSurface.width(name) else None
        want |= {(name, None)} if width is None else {(name, i) for i in range(width)}
    assert covered == want
    assert len({c.name for c in COLUMNS}) == len(COLUMNS)


def test_numpy_loadtxt_reads_the_numeric_block(tmp_path):
    surface = random_surface(17, 3)
    path = tmp_path / "fzout.data"
    write_fzout(path, surface, PROVENANCE)
    block = np.loadtxt(path, comments="#", ndmin=2)
    assert block.shape == (17, len(COLUMNS))
    j = [c.name for c in COLUMNS].index("xfrs_tau")
    assert np.array_equal(block[:, j], surface.xfrs[:, 0])


@pytest.mark.parametrize("dim", [2, 3])
def test_an_empty_surface_reads_back(tmp_path, dim):
    path = tmp_path / "fzout.data"
    write_fzout(path, FreezeoutSurface.empty(dim, 0.135), [])
    text = path.read_text()
    assert f"# dim {dim}\n# tempfzout 0.135\n" in text
    back = read_fzout(path)
    assert len(back) == 0 and back.dim == dim and back.tempfzout == 0.135
    assert_same(back, FreezeoutSurface.empty(dim, 0.135))


def test_a_reader_follows_the_column_order_of_the_header(tmp_path):
    surface = random_surface(5, 3)
    path = tmp_path / "fzout.data"
    write_fzout(path, surface, PROVENANCE)
    lines = path.read_text().splitlines()
    perm = np.random.default_rng(0).permutation(len(COLUMNS))
    head = lines[6].split()[2:]
    lines[6] = "# columns: " + " ".join(head[k] for k in perm)
    for i in range(7, len(lines)):
        fields = lines[i].split()
        lines[i] = "\t".join(fields[k] for k in perm)
    path.write_text("\n".join(lines) + "\n")
    assert_same(read_fzout(path), surface)


# ------------------------------------------------------------------------------------------- malformed tables


@pytest.fixture
def table(tmp_path):
    """A good table of 4 rows (header lines 1-7, rows on lines 8-11) and its lines."""
    path = tmp_path / "bad.fzo"
    write_fzout(path, random_surface(4, 3), PROVENANCE)
    return path, path.read_text().splitlines()


def _raises(path, lines: list[str]) -> UserError:
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(UserError) as info:
        read_fzout(path)
    err = info.value
    assert err.exit_status == 2
    assert err.expected and err.suggestion
    return err


def _field_col(line: str, j: int) -> int:
    """1-based column of field j of a line."""
    return sum(len(f) + 1 for f in line.split(" ")[:j]) + 1


def test_a_row_with_a_missing_column(table):
    path, lines = table
    lines[8] = " ".join(lines[8].split()[:-1])
    err = _raises(path, lines)
    assert f"{path}:9:{len(lines[8]) + 1}:" in str(err)
    assert COLUMNS[-1].name in str(err)  # the missing column, by name


def test_a_row_with_an_extra_field(table):
    path, lines = table
    extra_col = len(lines[9]) + 2
    lines[9] += " 1.5"
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:10:{extra_col}: extra field '1.5'")
    assert COLUMNS[-1].name in str(err)


@pytest.mark.parametrize("name", ["ssfz", "xfrs_eta", "ident", "kind", "hasxn"])
def test_text_in_a_number_field(table, name):
    path, lines = table
    j = [c.name for c in COLUMNS].index(name)
    fields = lines[7].split(" ")
    fields[j] = "abc"
    lines[7] = " ".join(fields)
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:8:{_field_col(lines[7], j)}: 'abc' in column {name} is not a")


@pytest.mark.parametrize(("name", "token"), [("kind", "7"), ("hasxn", "2"), ("kind", "1.0"), ("ident", "9" * 20),
                                             ("edfz", "nan"), ("edfz", "inf"), ("edfz", "1e999"), ("edfz", "1_0"),
                                             ("tempfrsxn", "inf")])
def test_a_value_out_of_range_or_not_finite(table, name, token):
    path, lines = table
    j = [c.name for c in COLUMNS].index(name)
    fields = lines[10].split(" ")
    fields[j] = token
    lines[10] = " ".join(fields)
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:11:{_field_col(lines[10], j)}: '{token}' in column {name}")


def test_no_columns_line(table):
    path, lines = table
    del lines[6]
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:7:1: the header has no '# columns:' line")


@pytest.mark.parametrize("key", ["dim", "tempfzout"])
def test_a_missing_scalar(table, key):
    path, lines = table
    lines = [ln for ln in lines if not ln.startswith(f"# {key} ")]
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:7:1: the header has no '# {key}' line")


def test_an_unknown_column(table):
    path, lines = table
    col = lines[6].index("snfz[1]") + 1
    lines[6] = lines[6].replace("snfz[1]", "snfzz[1]")
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:7:{col}: unknown column 'snfzz'")


def test_a_column_absent_from_the_header(table):
    path, lines = table
    lines[6] = lines[6].replace(" ppfz[1]", "")
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:7:{len(lines[6]) + 1}: the '# columns:' line lacks column ppfz")


def test_a_column_in_the_wrong_unit(table):
    path, lines = table
    col = lines[6].index("xfrs_tau[fm/c]") + len("xfrs_tau[") + 1
    lines[6] = lines[6].replace("xfrs_tau[fm/c]", "xfrs_tau[fm]")
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:7:{col}: column xfrs_tau in [fm]")


def test_a_duplicate_column(table):
    path, lines = table
    lines[6] = lines[6].replace("ppfz[1]", "snfz[1]")
    err = _raises(path, lines)
    assert f"{path}:7:" in str(err) and "column snfz a second time" in str(err)


@pytest.mark.parametrize(("first", "col", "problem"), [("# some other table", 1, "not a spherio freeze-out table"),
                                                       ("# spherio fzout table, format 3", 31, "format 3")])
def test_an_unknown_first_line(table, first, col, problem):
    path, lines = table
    lines[0] = first
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:1:{col}: {problem}")


def test_a_bad_header_value(table):
    path, lines = table
    lines[4] = "# dim three"
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:5:7: 'three' is not a dimension")
    lines[4], lines[5] = "# dim 3", "# tempfzout abc"
    err = _raises(path, lines)
    assert str(err).startswith(f"{path}:6:13: 'abc' is not a finite number")


def test_a_blank_line_and_a_comment_among_the_rows(table):
    path, lines = table
    err = _raises(path, [*lines[:8], "", *lines[8:]])
    assert str(err).startswith(f"{path}:9:1: a blank line among the rows")
    err = _raises(path, [*lines[:8], "# late", *lines[8:]])
    assert str(err).startswith(f"{path}:9:1: a '#' line after the first row")


def test_a_file_that_does_not_exist_or_cannot_be_read(tmp_path):
    with pytest.raises(UserError) as info:
        read_fzout(tmp_path / "nothere.fzo")
    assert str(info.value).startswith(f"{tmp_path / 'nothere.fzo'}:1:1: no such file")
    with pytest.raises(UserError) as info:
        read_fzout(tmp_path)  # a folder
    assert str(info.value).startswith(f"{tmp_path}:1:1: cannot read the file")
    if os.geteuid() != 0:
        locked = tmp_path / "locked.fzo"
        write_fzout(locked, FreezeoutSurface.empty(3, 0.135))
        locked.chmod(0)
        with pytest.raises(UserError, match="cannot read the file"):
            read_fzout(locked)


def test_an_empty_file_and_a_binary_file(tmp_path):
    path = tmp_path / "e.fzo"
    path.write_text("")
    with pytest.raises(UserError, match=r":1:1: the file is empty"):
        read_fzout(path)
    path.write_bytes(FORMAT_LINE.encode() + b"\n# dim \xff\n")
    with pytest.raises(UserError, match=r":2:7: a byte that is not UTF-8"):
        read_fzout(path)


def test_the_writer_refuses_what_the_reader_would(tmp_path):
    surface = random_surface(3, 3)
    with pytest.raises(ValueError, match="provenance"):
        write_fzout(tmp_path / "a", surface, ["two\nlines"])
    with pytest.raises(ValueError, match="provenance"):
        write_fzout(tmp_path / "a", surface, ["dim 2"])
    surface.edfz[1] = np.nan
    with pytest.raises(ValueError, match="edfz of element 1"):
        write_fzout(tmp_path / "a", surface)
    assert not (tmp_path / "a").exists()


def test_an_unwritable_place_is_a_user_error(tmp_path):
    with pytest.raises(UserError, match="cannot write the freeze-out table"):
        write_fzout(tmp_path / "no" / "such" / "folder.fzo", FreezeoutSurface.empty(3, 0.135))


def test_the_reference_lists_every_column_with_its_unit():
    text = reference()
    assert text.startswith("# Freeze-out table")
    for c in COLUMNS:
        assert f"| `{c.name}` | {c.unit} |" in text
