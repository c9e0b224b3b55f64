"""The text files of SPheRIO's EOS tables (manual, section III): their layout as data, reading and writing.

This module only reads and writes; which EOS fills the tables is decided elsewhere. Every file is one
:class:`Schema` in :data:`SCHEMAS`, named by its file name (both in :mod:`.files_schemas`, with the layouts of
the files and where they are spherio's decisions). A file is

* a header line: the row count, one positive integer ``n`` for the 1-d files, two ``n_outer n_inner`` for the
  2-d files, whose rows are the ``n_outer * n_inner`` grid points with the inner index running fastest (the
  manual's Fortran loops: ``do i_outer; do i_inner; read``), so row ``i_outer * n_inner + i_inner`` is
  grid point ``[i_outer, i_inner]``;
* for the bdy files only, a comment line, kept unchanged ("the subroutine to read the file is not very smart");
* the rows, one a line, the columns in the manual's order separated by blanks; trailing blank lines are allowed.

Numbers are written as ``% .16e`` (17 significant digits: a read gives back the same double bit for bit), which
Fortran list-directed input reads; on reading, Fortran ``D`` exponents (``1.0D+00``) are accepted too. NaN and
infinite values are refused both ways. Reading is strict: every problem is a :class:`~spherio_cli.errors.UserError`
at the file, line and column of the offending spot.

The tables ``spherio eos build`` writes (``eos/tablebuild.py``) also fix what the manual leaves to the reader:

* bdy-qgp.dat, bdy-hrg.dat: the rows in the order of increasing T (decreasing mu_B), along the part of the
  boundary where T_c(mu_B) falls; bdy-qgp0.dat, bdy-hrg0.dat: the rows at T = 0.01 GeV in the order of increasing
  baryon density, the table's variable.
* The 2-d files: the outer variable (n_B) is the same in every file; the inner variable (e or s) has values of its
  own in each row, spanning the phase's extent at that n_B, ends included (eos-*r.dat from T = 0.01 GeV to the
  mixed phase, mix-*.dat across the mixed phase, eos-*q.dat from the mixed phase up), so a reader takes it from
  the rows, not from a formula.

:func:`reference` renders all of this as Markdown for the docs.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import Position, UserError
from ..output.atomic import write_text
from .files_schemas import SCHEMAS, Schema, schema

# ------------------------------------------------------------------------------------------------------------
# The table in memory
# ------------------------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Table:
    """The contents of one EOS file.

    name: the file name (a key of :data:`SCHEMAS`).
    shape: the header counts, ``(n,)`` or ``(n_outer, n_inner)``.
    comment: the comment line (without its line end) for the files that have one (None: the default), else None.
    data: (rows, columns) float64, read-only, the columns in the schema's order; rows = prod(shape).
    """

    name: str
    shape: tuple[int, ...]
    comment: str | None
    data: np.ndarray

    def __post_init__(self) -> None:
        sch = schema(self.name)
        data, shape = _checked(sch, self.data, self.shape)
        _check_comment(sch, self.comment)
        data = np.array(data, dtype=np.float64)  # a private copy
        data.setflags(write=False)
        object.__setattr__(self, "shape", shape)
        object.__setattr__(self, "data", data)

    @property
    def schema(self) -> Schema:
        return SCHEMAS[self.name]

    def column(self, name: str) -> np.ndarray:
        """One column, shape (rows,)."""
        return self.data[:, self.schema.position(name)]

    def grid(self, name: str) -> np.ndarray:
        """One column of a 2-d file as its grid, shape (n_outer, n_inner): ``grid[i, j]`` is row ``i*n_inner + j``."""
        if len(self.shape) != 2:
            raise ValueError(f"{self.name} is a 1-d table; use column('{name}')")
        return self.column(name).reshape(self.shape)


# ------------------------------------------------------------------------------------------------------------
# Writing
# ------------------------------------------------------------------------------------------------------------


def _checked(sch: Schema, data: object, shape: Sequence[int] | None) -> tuple[np.ndarray, tuple[int, ...]]:
    """data as a finite (rows, columns) float array and the header counts, or a ValueError."""
    arr = np.asarray(data, dtype=np.float64)
    ncol = len(sch.columns)
    if arr.ndim != 2 or arr.shape[1] != ncol:
        raise ValueError(f"{sch.name}: data of shape {arr.shape}; expected (rows, {ncol}) ({' '.join(sch.names)})")
    if shape is None:
        if sch.ndim == 2:
            raise ValueError(f"{sch.name} is a 2-d table: give shape=({sch.header[0]}, {sch.header[1]})")
        shape = (arr.shape[0],)
    shape = tuple(int(n) for n in shape)
    if len(shape) != sch.ndim or any(n < 1 for n in shape):
        raise ValueError(f"{sch.name}: shape {shape}; expected {sch.ndim} positive counts ({' '.join(sch.header)})")
    if int(np.prod(shape)) != arr.shape[0]:
        raise ValueError(f"{sch.name}: {arr.shape[0]} rows for shape {shape}; expected {int(np.prod(shape))}")
    bad = ~np.isfinite(arr)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise ValueError(f"{sch.name}: {arr[row, col]} in row {row} column {sch.names[col]}; expected finite values")
    return arr, shape


def _check_comment(sch: Schema, comment: str | None) -> None:
    if comment is None:
        return
    if not sch.comment:
        raise ValueError(f"{sch.name} has no comment line")
    if "\n" in comment or "\r" in comment:
        raise ValueError(f"the comment line {comment!r} has a line break; expected one line")
    if _row_re(len(sch.columns)).match(comment):
        raise ValueError(f"the comment line {comment!r} reads as a data row; expected text")


def format_table(name: str, data: object, shape: Sequence[int] | None = None, comment: str | None = None) -> str:
    """The text of an EOS file (what :func:`write_table` writes)."""
    sch = schema(name)
    arr, counts = _checked(sch, data, shape)
    _check_comment(sch, comment)
    lines = [" ".join(str(n) for n in counts)]
    if sch.comment:
        lines.append(sch.default_comment if comment is None else comment)
    row = " ".join(["% .16e"] * len(sch.columns))  # 17 significant digits: bit-exact round trip
    lines.extend(row % tuple(r) for r in arr.tolist())
    return "\n".join(lines) + "\n"


def write_table(path: str | os.PathLike[str], name: str, data: object, shape: Sequence[int] | None = None,
                comment: str | None = None) -> Path:
    """Write one EOS file atomically.

    data: (rows, columns) floats in the schema's column order; shape: the header counts, needed for the 2-d files
    ``(n_outer, n_inner)`` with rows = n_outer * n_inner, the inner index running fastest; comment: the comment
    line of the bdy files (default: the column names). NaN, infinities and wrong shapes are a ValueError.
    """
    return write_text(path, format_table(name, data, shape, comment))


def write_all(folder: str | os.PathLike[str], tables: Mapping[str, Table | tuple[object, Sequence[int] | None]]
              ) -> list[Path]:
    """Write a set of EOS files into ``folder``, each under its name; values are Tables or (data, shape) pairs.

    Every table is checked before the first file is written, so a bad entry leaves the folder untouched.
    """
    texts = []
    for name, value in tables.items():
        if isinstance(value, Table):
            if value.name != name:
                raise ValueError(f"the table for {name} is a {value.name} table")
            texts.append((name, format_table(name, value.data, value.shape, value.comment)))
        else:
            data, shape = value
            texts.append((name, format_table(name, data, shape)))
    return [write_text(Path(folder) / name, text) for name, text in texts]


# ------------------------------------------------------------------------------------------------------------
# Reading
# ------------------------------------------------------------------------------------------------------------

_NUM = r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eEdD][+-]?[0-9]+)?"
_NUM_RE = re.compile(_NUM + r"\Z")
_INT_RE = re.compile(r"[+-]?[0-9]{1,18}\Z")
_FIELD_RE = re.compile(r"[^ \t]+")
_NONFINITE = ("nan", "inf", "infinity")
_TO_E = str.maketrans("dD", "ee")
_ROW_RES: dict[int, re.Pattern[str]] = {}


def _row_re(ncol: int) -> re.Pattern[str]:
    """A whole well-formed row of ``ncol`` numbers (the fast path; :func:`_row_error` explains a failure)."""
    if ncol not in _ROW_RES:
        _ROW_RES[ncol] = re.compile(rf"[ \t]*{_NUM}(?:[ \t]+{_NUM}){{{ncol - 1}}}[ \t]*\Z")
    return _ROW_RES[ncol]


def _fields(line: str) -> list[tuple[int, str]]:
    """The blank-separated fields of a line with their 1-based columns."""
    return [(m.start() + 1, m.group()) for m in _FIELD_RE.finditer(line)]


def _not_a_number(where: Position, token: str, expected: str, what: str = "a number") -> UserError:
    if token.lower().lstrip("+-") in _NONFINITE or token.lower().lstrip("+-").startswith("nan("):
        return UserError(where, f"'{token}' is not a finite number", expected)
    return UserError(where, f"'{token}' is not {what}", expected)


def _header(sch: Schema, file: str, line: str) -> tuple[int, ...]:
    """readtb()'s first read: the header counts."""
    fields = _fields(line)
    expected = sch.expected_header
    for col, token in fields[: sch.ndim]:
        if not _INT_RE.match(token):
            raise _not_a_number(Position(file, 1, col), token, expected, "an integer")
        if int(token) < 1:
            raise UserError(Position(file, 1, col), f"header count {token} is not positive", expected)
    if len(fields) > sch.ndim:
        col, token = fields[sch.ndim]
        raise UserError(Position(file, 1, col), f"extra field '{token}' on the header line", expected)
    if len(fields) < sch.ndim:
        col = fields[-1][0] + len(fields[-1][1]) if fields else 1
        raise UserError(Position(file, 1, col), f"the header has {len(fields)} of {sch.ndim} counts", expected)
    return tuple(int(t) for _, t in fields)


def _row_error(sch: Schema, file: str, lineno: int, line: str, row: int, nrows: int) -> UserError:
    """Why a line is not a well-formed row."""
    ncol = len(sch.columns)
    expected = sch.expected_row
    fields = _fields(line)
    hint = f"{sch.name} has no comment line after the header" if row == 0 and not sch.comment else ""
    for i, (col, token) in enumerate(fields[:ncol]):
        if not _NUM_RE.match(token):
            err = _not_a_number(Position(file, lineno, col), token, f"a number for {sch.names[i]}")
            return UserError(err.where, err.problem, err.expected, hint)
    if len(fields) > ncol:
        col, token = fields[ncol]
        return UserError(Position(file, lineno, col), f"extra field '{token}' in row {row + 1} of {nrows}", expected)
    col = fields[-1][0] + len(fields[-1][1]) if fields else 1
    what = "blank line" if not fields else f"{len(fields)} numbers"
    return UserError(Position(file, lineno, col), f"{what} in row {row + 1} of {nrows}", expected)


def read_table(path: str | os.PathLike[str], name: str) -> Table:
    """Read one EOS file (bdyread(), bdy0read(), esxread(), mixread(), readstb(), thrread()), strictly.

    Any problem is a :class:`UserError` at its file, line and column: a missing or empty file, a bad header, a
    missing comment line, too few or too many rows, a row with the wrong number of fields, a field that is not a
    finite number. Fortran ``D`` exponents and trailing blank lines are accepted.
    """
    sch = schema(name)
    file = str(path)
    try:
        with open(path, encoding="utf-8", errors="replace", newline="") as handle:
            text = handle.read()
    except FileNotFoundError:
        raise UserError(Position(file), "no such file", f"the EOS table {name} ({sch.doc})") from None
    except OSError as exc:
        raise UserError(Position(file), f"cannot read the file ({exc.strerror or exc})", f"a readable {name}") from None
    if not text.strip():
        raise UserError(Position(file), "the file is empty", f"a header line: {sch.expected_header}")
    lines = text.split("\n")
    if lines[-1] == "":
        lines.pop()  # the line end of the last line
    lines = [ln[:-1] if ln.endswith("\r") else ln for ln in lines]

    shape = _header(sch, file, lines[0])
    comment = None
    start = 1
    if sch.comment:
        if len(lines) < 2:
            raise UserError(Position(file, 2, 1), "the file ends after the header: the comment line is missing",
                            "a comment line (any text; SPheRIO's reader skips it) after the header")
        comment = lines[1]
        if _row_re(len(sch.columns)).match(comment):
            raise UserError(Position(file, 2, 1), "line 2 is a data row where the comment line should be",
                            "a comment line (any text; SPheRIO's reader skips it) between the header and the rows")
        start = 2

    nrows = int(np.prod(shape))
    end = len(lines)  # one past the last non-blank line
    while end > start and not lines[end - 1].strip(" \t"):
        end -= 1
    body = lines[start: min(start + nrows, end)]
    good = _row_re(len(sch.columns))
    for i, line in enumerate(body):
        if not good.match(line):
            raise _row_error(sch, file, start + i + 1, line, i, nrows)
    if len(body) < nrows:
        raise UserError(Position(file, start + len(body) + 1, 1),
                        f"the file ends after {len(body)} of the {nrows} rows the header gives",
                        f"{nrows} rows of {sch.expected_row}")
    if end > start + nrows:
        extra = next(i for i in range(start + nrows, end) if lines[i].strip(" \t"))
        col = len(lines[extra]) - len(lines[extra].lstrip(" \t")) + 1
        raise UserError(Position(file, extra + 1, col), f"extra line after the {nrows} rows the header gives",
                        "the end of the file (or blank lines)")

    tokens = " ".join(body).translate(_TO_E).split()
    data = np.array([float(t) for t in tokens], dtype=np.float64).reshape(nrows, len(sch.columns))
    _check_values(sch, file, start, body, tokens, data)
    return Table(name, shape, comment, data)


def _check_values(sch: Schema, file: str, start: int, body: list[str], tokens: list[str], data: np.ndarray) -> None:
    """Numbers that overflow (1e999) or underflow (1e-999, read as 0) a double."""
    ncol = len(sch.columns)
    overflow = ~np.isfinite(data.ravel())
    for k in np.flatnonzero(overflow | (data.ravel() == 0.0)):
        if not overflow[k] and not re.search("[1-9]", tokens[k].split("e")[0]):
            continue  # a true zero
        row, col = divmod(int(k), ncol)
        pos, token = _fields(body[row])[col]
        where = Position(file, start + row + 1, pos)
        if overflow[k]:
            raise UserError(where, f"'{token}' overflows a double", f"a finite number for {sch.names[col]}")
        raise UserError(where, f"'{token}' underflows a double",
                        f"a number for {sch.names[col]} that a double holds (|x| > 1e-308, or 0)")


def read_all(folder: str | os.PathLike[str], names: Iterable[str] | None = None) -> dict[str, Table]:
    """loadeos()'s reading step: the EOS files ``names`` (default: all, in :data:`SCHEMAS` order) from ``folder``.

    The first problem, in the order of ``names``, is raised as a :class:`UserError`.
    """
    names = list(SCHEMAS) if names is None else list(names)
    for name in names:
        schema(name)
    return {name: read_table(Path(folder) / name, name) for name in names}


# ------------------------------------------------------------------------------------------------------------
# Reference
# ------------------------------------------------------------------------------------------------------------


def reference() -> str:
    """The Markdown reference of the EOS files: the common format, then a table of columns per file."""
    out = [
        "# EOS data files",
        "",
        "SPheRIO's EOS tables (manual, section III), as spherio reads and writes them (`spherio_cli/eos/files.py`).",
        "",
        "- Line 1, the header: the row count, `n` for the 1-d files, `n_outer n_inner` for the 2-d files, whose",
        "  rows are the grid points with the inner index running fastest: row `i_outer * n_inner + i_inner`.",
        "- Line 2, for the bdy files only: a comment line, kept unchanged.",
        "- Then one row a line, the columns below separated by blanks. spherio writes `% .16e` (a read gives back",
        "  the same double); Fortran `D` exponents are read too. NaN and infinite values are refused.",
        "",
        "- Order of the rows in the files `spherio eos build` writes: bdy-qgp/bdy-hrg by increasing T (along the",
        "  part of the boundary where T_c(mu_B) falls), bdy-qgp0/bdy-hrg0 by increasing baryon density; in the 2-d",
        "  files the outer variable (n_B) is the same in every file, and the inner one (e or s) has values of its own",
        "  in each row, spanning the phase at that n_B: read it from the rows (`spherio_cli/eos/tablebuild.py`).",
        "",
        "Units: GeV, fm; \"-\" is dimensionless.",
    ]
    for sch in SCHEMAS.values():
        header = " ".join(sch.header)
        out += ["", f"## {sch.name}", "", sch.doc[0].upper() + sch.doc[1:] + ".", ""]
        out.append(f"- header: `{header}`" + (f" (outer loop: `{sch.index[0]}`, inner loop: `{sch.index[1]}`)"
                                               if sch.index else ""))
        out.append("- comment line: " + ("yes, kept unchanged" if sch.comment else "none"))
        out.append(f"- SPheRIO routine: {sch.routine}")
        if sch.decided:
            out.append("- layout: spherio's decision (the manual does not give it)")
        out += ["", "| # | column | unit | meaning |", "|---|---|---|---|"]
        out += [f"| {i} | `{c.name}` | {c.unit or '-'} | {c.doc} |" for i, c in enumerate(sch.columns, 1)]
    return "\n".join(out) + "\n"


__all__ = ["Table", "format_table", "read_all", "read_table", "reference", "write_all", "write_table"]
