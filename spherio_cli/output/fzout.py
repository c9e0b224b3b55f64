"""The freeze-out table (manual: ``write fzoutTable`` / ``read fzoutTable``, file name ``fname fzout FILE``).

One text line per frozen-out SPH particle: the :class:`~spherio_cli.state.FreezeoutSurface` of an event, written
so that a later run can read it back (``read fzoutTable`` skips the hydrodynamic evolution) and so that any tool
that skips ``#`` lines (``numpy.loadtxt(comments="#")``, awk, gnuplot) reads the numeric block.

Format 2::

    # spherio fzout table, format 2
    # spherio 0.1.0                        <- provenance lines, as many as the caller gives (free text)
    # options run.optns
    # dim 3                                <- FreezeoutSurface.dim: 2 boost invariant (per unit eta), 3
    # tempfzout 0.135                      <- FreezeoutSurface.tempfzout [GeV]
    # columns: ident[1] kind[1] hasxn[1] xfrs_tau[fm/c] ...   <- name[unit] of every column, in file order
    17 0 1 9.8765432101234567 ...          <- one row per element, fields separated by blanks

- Line 1 names the format and its version; a reader reads formats 1 and 2 and refuses another. Format 2 added the
  viscous stresses (``bulkfz``, ``pifz_*``); a format-1 table (spherio 0.1 before the viscous hydro) has none of
  those columns and reads with them 0.
- The keyed header lines ``# dim N``, ``# tempfzout X`` and ``# columns: ...`` appear once each, in any order,
  before the first row; every other ``#`` line of the header is provenance (free text, ignored on reading).
- The columns may come in any order in the file (a reader follows the ``# columns:`` line), but every column of
  the table below must be there, once, with the unit of the table.
- Floats are written with ``repr`` (the shortest decimal that reads back as the same double): write -> read is
  exact, bit for bit. Integers (``ident``, ``kind``) and booleans (``hasxn``: 0 or 1) as decimal integers.
- Every float must be finite, except in the chemical freeze-out columns (``*xn``), where ``nan`` marks a value
  not set (elements with ``hasxn`` 0).
- A table with zero rows is valid (an event where nothing froze out), if its header is complete.

Columns (four-vectors in Milne coordinates, components tau, x, y, eta; covariant ones have the eta component
in a unit of its own; "1" is dimensionless; in 2+1D the extensive quantities are per unit eta_s):

===================  =========  ===============================================================================
column               unit       meaning
===================  =========  ===============================================================================
ident                1          the SPH particle's label
kind                 1          how it froze out (``SURFACE_KINDS``: 0 thermal, 1 initial surface, 2 continuous
                                emission, 3 end of the evolution, 4 isolated)
hasxn                1          1 if the chemical freeze-out columns (``*xn``) are set (``switch quimfz on``)
xfrs_tau .. _eta     fm/c, fm,  the freeze-out point x^mu = (tau, x, y, eta_s)
                     fm, 1
ufrs_x, _y, _taueta  1          the flow u^x, u^y, tau u^eta (u^tau = sqrt(1 + |u|^2))
snfz, bnfz           1          the SPH particle's entropy nu and baryon number
ssfz, bbfz           fm^-3      entropy density s, baryon density n_B
edfz, prfz           GeV/fm^3   energy density e, pressure P
tempfz, mfrs, msfrs  GeV        T, mu_B, mu_S
nrfz_tau .. _eta     1,1,1,fm   the unit normal n_mu (covariant; time-like when n_tau > 0)
sfrs_tau .. _eta     fm^3 (eta  dSigma_mu = (nu/s) n_mu/(n.u), covariant
                     fm^4)
ppfz                 1          escape probability of continuous emission (0 otherwise)
xfrsxn_*, ufrsxn_*   as above   chemical freeze-out point and flow
tempfrsxn, mfrsxn,   GeV        T, mu_B, mu_S at the chemical freeze-out
msfrsxn
nrfzxn_*, sfrsxn_*   as above   normal and surface element at the chemical freeze-out
bulkfz               GeV/fm^3   the bulk pressure Pi (``iviscosity 02, 03``; 0 in ideal hydro) (format 2)
pifz_xx .. _yeta     GeV/fm^3   the shear stress pi^xx, pi^xy, pi^yy, tau pi^x eta, tau pi^y eta (format 2)
===================  =========  ===============================================================================

:func:`reference` gives the same as Markdown, one row per column.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import Position, UserError
from ..state import SURFACE_KINDS, FreezeoutSurface
from .atomic import write_text

FORMAT_VERSION = 2
READABLE = ("1", "2")
FORMAT_LINE = f"# spherio fzout table, format {FORMAT_VERSION}"
_FORMAT_RE = re.compile(r"#\s*spherio fzout table, format\s+(\S+)\s*\Z")
_FLOAT_RE = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?\Z")
_INT_RE = re.compile(r"[+-]?\d+\Z")
_FIELD_RE = re.compile(r"\S+")
_COLUMN_RE = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\[([^\]\s]*)\]\Z")
_KEYS = ("dim", "tempfzout", "columns:")

_X4 = (("tau", "fm/c"), ("x", "fm"), ("y", "fm"), ("eta", "1"))
_N4 = (("tau", "1"), ("x", "1"), ("y", "1"), ("eta", "fm"))
_S4 = (("tau", "fm^3"), ("x", "fm^3"), ("y", "fm^3"), ("eta", "fm^4"))
_U3 = (("x", "1"), ("y", "1"), ("taueta", "1"))
_PI5 = (("xx", "GeV/fm^3"), ("xy", "GeV/fm^3"), ("yy", "GeV/fm^3"), ("xeta", "GeV/fm^3"), ("yeta", "GeV/fm^3"))
FORMAT2_FIELDS = ("bulkfz", "pifz")
"""The columns format 2 added (the viscous stresses); a format-1 table reads with them 0."""


@dataclass(frozen=True)
class Column:
    """One column of the table: ``name[unit]``, the surface field it fills, and which component (None: a 1-d one)."""

    name: str
    field: str
    index: int | None
    unit: str
    meaning: str
    kind: str = "float"  # "float", "int" or "bool"

    @property
    def header(self) -> str:
        return f"{self.name}[{self.unit}]"


def _columns() -> tuple[Column, ...]:
    cols: list[Column] = []

    def vec(field: str, comps: tuple[tuple[str, str], ...], meaning: str) -> None:
        for i, (comp, unit) in enumerate(comps):
            cols.append(Column(f"{field}_{comp}", field, i, unit, f"{meaning}, component {comp}"))

    def one(field: str, unit: str, meaning: str, kind: str = "float") -> None:
        cols.append(Column(field, field, None, unit, meaning, kind))

    kinds = ", ".join(f"{k} {v}" for k, v in SURFACE_KINDS.items())
    one("ident", "1", "the SPH particle's label (int64)", "int")
    one("kind", "1", f"how the particle froze out (int8): {kinds}", "int")
    one("hasxn", "1", "1 if the chemical freeze-out columns (*xn) are set (switch quimfz on), else 0", "bool")
    vec("xfrs", _X4, "the freeze-out point x^mu = (tau, x, y, eta_s)")
    vec("ufrs", _U3, "the flow (u^x, u^y, tau u^eta); u^tau = sqrt(1 + |u|^2)")
    one("snfz", "1", "the SPH particle's entropy nu (per unit eta_s in 2+1D)")
    one("bnfz", "1", "the SPH particle's baryon number (per unit eta_s in 2+1D)")
    one("ssfz", "fm^-3", "entropy density s")
    one("bbfz", "fm^-3", "baryon density n_B")
    one("edfz", "GeV/fm^3", "energy density e")
    one("prfz", "GeV/fm^3", "pressure P")
    one("tempfz", "GeV", "temperature T")
    one("mfrs", "GeV", "baryon chemical potential mu_B")
    one("msfrs", "GeV", "strangeness chemical potential mu_S")
    vec("nrfz", _N4, "the unit normal n_mu (covariant; time-like when n_tau > 0)")
    vec("sfrs", _S4, "the surface element dSigma_mu = (nu/s) n_mu/(n.u) (covariant)")
    one("ppfz", "1", "escape probability of continuous emission when the element was emitted (0 otherwise)")
    vec("xfrsxn", _X4, "the chemical freeze-out point")
    vec("ufrsxn", _U3, "the flow at the chemical freeze-out")
    one("tempfrsxn", "GeV", "T at the chemical freeze-out")
    one("mfrsxn", "GeV", "mu_B at the chemical freeze-out")
    one("msfrsxn", "GeV", "mu_S at the chemical freeze-out")
    vec("nrfzxn", _N4, "the unit normal at the chemical freeze-out")
    vec("sfrsxn", _S4, "the surface element at the chemical freeze-out")
    one("bulkfz", "GeV/fm^3", "the bulk pressure Pi (iviscosity 02, 03; 0 in ideal hydro; format 2)")
    vec("pifz", _PI5, "the shear stress pi^xx, pi^xy, pi^yy, tau pi^x eta, tau pi^y eta (iviscosity 03; format 2)")
    return tuple(cols)


COLUMNS: tuple[Column, ...] = _columns()
"""Every column, in the order :func:`write_fzout` writes them."""
_BY_NAME = {c.name: c for c in COLUMNS}


def _nan_ok(col: Column) -> bool:
    """The chemical freeze-out columns may hold nan (not set)."""
    return col.field.endswith("xn") and col.kind == "float"


def _column_data(surface: FreezeoutSurface, col: Column) -> np.ndarray:
    arr = getattr(surface, col.field)
    return arr if col.index is None else arr[:, col.index]


# ------------------------------------------------------------------------------------------------------- writing


def write_fzout(path: str | os.PathLike[str], surface: FreezeoutSurface, provenance: Iterable[str] = ()) -> None:
    """Write ``surface`` to ``path`` as a freeze-out table (format 2, see the module docstring), atomically.

    ``provenance``: free-text header lines (spherio version, option file, seed, ...), one line each, written as
    ``# LINE``. ValueError (a bug of the caller) for a provenance line with a line break or starting with a
    reserved key (dim, tempfzout, columns:), a kind not in ``SURFACE_KINDS``, or a value the reader would refuse
    (a non-finite float outside the chemical freeze-out columns). UserError if the file cannot be written.
    """
    lines = [FORMAT_LINE]
    for text in provenance:
        text = str(text)
        if "\n" in text or "\r" in text:
            raise ValueError(f"write_fzout: provenance line {text!r} has a line break")
        words = text.split()
        if (words and words[0] in _KEYS) or _FORMAT_RE.match("# " + text.strip()):
            raise ValueError(f"write_fzout: provenance line {text!r} starts like a header line of the format")
        lines.append(f"# {text}".rstrip())
    if not math.isfinite(surface.tempfzout):
        raise ValueError(f"write_fzout: tempfzout is {surface.tempfzout}")
    lines.append(f"# dim {int(surface.dim)}")
    lines.append(f"# tempfzout {float(surface.tempfzout)!r}")
    lines.append("# columns: " + " ".join(c.header for c in COLUMNS))

    fields: list[list[str]] = []
    for col in COLUMNS:
        data = _column_data(surface, col)
        if col.kind == "float":
            bad = ~np.isfinite(data) & ~(np.isnan(data) if _nan_ok(col) else False)
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                raise ValueError(f"write_fzout: {col.name} of element {i} is {data[i]}")
            fields.append([repr(x) for x in data.tolist()])
        else:
            if col.name == "kind" and not np.isin(data, list(SURFACE_KINDS)).all():
                raise ValueError(f"write_fzout: kinds {sorted(set(data.tolist()) - set(SURFACE_KINDS))} unknown")
            fields.append([str(int(x)) for x in data.tolist()])
    lines.extend(" ".join(row) for row in zip(*fields, strict=True))
    try:
        write_text(path, "\n".join(lines) + "\n")
    except OSError as exc:
        raise UserError(Position(str(path)), f"cannot write the freeze-out table: {exc.strerror or exc}",
                        "a file in a folder you can write", "name another one with 'fname fzout FILE'") from None


# ------------------------------------------------------------------------------------------------------- reading


def _expected_header(key: str) -> str:
    return {"dim": "a line '# dim N' with N = 2 (boost invariant) or 3 (1 for 1+1D)",
            "tempfzout": "a line '# tempfzout T' with the freeze-out temperature T [GeV]",
            "columns:": "a line '# columns: name[unit] ...' naming every column (see 'spherio docs fzout')"}[key]


def _rest(line: str, key: str) -> tuple[str, int]:
    """The text after ``key`` on a header line and its 1-based column."""
    start = line.index(key) + len(key)
    body = line[start:]
    stripped = body.lstrip()
    return stripped.rstrip(), start + (len(body) - len(stripped)) + 1


def read_fzout(path: str | os.PathLike[str]) -> FreezeoutSurface:
    """Read a freeze-out table written by :func:`write_fzout` (or by hand, following the format).

    Strict: any departure from the format is a UserError naming the file, line and column, what was expected
    and how to fix it. The text (:func:`_text_lines`), the header (:func:`_header`), the rows (:func:`_rows`), then
    the columns converted one by one.
    """
    file = str(path)
    lines, version = _text_lines(path)
    dim, tempfzout, order, start, columns_line = _header(file, lines, version)
    rows = _rows(file, lines, start, order, columns_line)
    nrows = len(rows)
    arrays: dict[str, np.ndarray] = {}
    for name in FreezeoutSurface.names():
        dtype = FreezeoutSurface.INTS.get(name, np.float64)
        arrays[name] = np.zeros((nrows, *FreezeoutSurface.width(name)), dtype=dtype)
    seen_ident: dict[int, int] = {}
    for j, col in enumerate(order):
        values = _convert(file, lines, start, j, col, [row[j] for row in rows])
        _physical(file, lines, start, j, col, values, dim, [row[j] for row in rows])
        if col.name == "ident":
            for i, v in enumerate(values.tolist()):
                if v in seen_ident:
                    raise _field_error(file, lines, start + i, j, col, rows[i][j],
                                       f"a second time (first on line {seen_ident[v] + 1})")
                seen_ident[v] = start + i
        target = arrays[col.field]
        if col.index is None:
            target[:] = values
        else:
            target[:, col.index] = values
    return FreezeoutSurface(dim, tempfzout, **arrays)


def _text_lines(path: str | os.PathLike[str]) -> tuple[list[str], int]:
    """The file's lines (UTF-8, not empty, without the last newline) and the format its first line names (1 or 2)."""
    file = str(path)
    try:
        raw = Path(path).read_bytes()
    except FileNotFoundError:
        raise UserError(Position(file), "no such file", "a freeze-out table (write one with 'write fzoutTable')",
                        "check 'fname fzout FILE' in the option file") from None
    except OSError as exc:
        raise UserError(Position(file), f"cannot read the file ({exc.strerror or exc})",
                        "a readable freeze-out table", "check the name and the permissions") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise UserError(Position(file, line, col), "a byte that is not UTF-8 text",
                        "a text file (a freeze-out table)", "is this the right file?") from None
    if not text.strip():
        raise UserError(Position(file), "the file is empty", f"the first line '{FORMAT_LINE}'",
                        "write the table again with 'write fzoutTable'")
    lines = text.split("\n")
    if lines[-1] == "":
        lines.pop()
    first = lines[0].rstrip("\r")
    m = _FORMAT_RE.match(first.strip())
    if not m:
        raise UserError(Position(file, 1, 1), "not a spherio freeze-out table", f"the first line '{FORMAT_LINE}'",
                        "is this the right file?")
    if m.group(1) not in READABLE:
        raise UserError(Position(file, 1, first.index(m.group(1)) + 1),
                        f"format {m.group(1)} of the freeze-out table is not supported",
                        f"format {' or '.join(READABLE)}", "write the table again with this version of spherio")
    return lines, int(m.group(1))


def _header(file: str, lines: list[str], version: int) -> tuple[int, float, list[Column], int, int]:
    """The keyed header lines after the first: dim, tempfzout, the columns in file order, the index of the first
    row and the line number of the '# columns:' line."""
    found: dict[str, int] = {}
    dim = tempfzout = None
    order: list[Column] = []
    n = 1
    while n < len(lines) and lines[n].lstrip().startswith("#"):
        line = lines[n].rstrip("\r")
        lineno = n + 1
        words = line.lstrip()[1:].split()
        key = words[0] if words else ""
        if key in _KEYS:
            if key in found:
                raise UserError(Position(file, lineno, line.index(key) + 1),
                                f"a second '# {key}' line (the first is line {found[key]})",
                                "each of '# dim', '# tempfzout', '# columns:' once", "delete one of them")
            found[key] = lineno
            value, col = _rest(line, key)
            if key == "dim":
                dim = _header_dim(file, lineno, col, value)
            elif key == "tempfzout":
                tempfzout = _header_float(file, lineno, col, value)
            else:
                order = _header_columns(file, lineno, line, col, version)
        n += 1
    for key in _KEYS:
        if key not in found:
            raise UserError(Position(file, n + 1, 1),
                            f"the header has no '# {key}' line" + (" (end of the file)" if n == len(lines) else ""),
                            _expected_header(key), "add it to the header, before the first row")
    assert dim is not None and tempfzout is not None
    return dim, tempfzout, order, n, found["columns:"]


def _rows(file: str, lines: list[str], start: int, order: list[Column], columns_line: int) -> list[list[str]]:
    """The rows from line index ``start`` on, split into their fields, one per column of ``order``."""
    rows: list[list[str]] = []
    ncol = len(order)
    for n in range(start, len(lines)):
        line = lines[n].rstrip("\r")
        fields = line.split()
        if len(fields) == ncol and not fields[0].startswith("#"):
            rows.append(fields)
            continue
        lineno = n + 1
        spans = [(mm.start() + 1, mm.group()) for mm in _FIELD_RE.finditer(line)]
        if not spans:
            raise UserError(Position(file, lineno, 1), "a blank line among the rows",
                            f"a row of {ncol} fields, one per column of the '# columns:' line (line {columns_line})",
                            "delete the blank line")
        if spans[0][1].startswith("#"):
            raise UserError(Position(file, lineno, spans[0][0]), "a '#' line after the first row",
                            "header lines only before the first row, then rows", "move it into the header")
        if len(spans) > ncol:
            col, token = spans[ncol]
            raise UserError(Position(file, lineno, col),
                            f"extra field '{token}' after the {ncol} columns of the '# columns:' line",
                            f"{ncol} fields, the last one {order[-1].header}", "delete the extra field")
        col = spans[-1][0] + len(spans[-1][1])
        missing = order[len(spans)]
        raise UserError(Position(file, lineno, col),
                        f"the row has {len(spans)} of {ncol} fields: column {missing.name} is missing",
                        f"{missing.name}[{missing.unit}] ({missing.meaning}) after field {len(spans)}",
                        "each row gives every column of the '# columns:' line")
    return rows


def _header_dim(file: str, lineno: int, col: int, value: str) -> int:
    if not _INT_RE.match(value) or int(value) not in (1, 2, 3):
        raise UserError(Position(file, lineno, col), f"'{value}' is not a dimension", _expected_header("dim"),
                        "write '# dim 2' or '# dim 3'")
    return int(value)


def _header_float(file: str, lineno: int, col: int, value: str) -> float:
    if not _FLOAT_RE.match(value) or not math.isfinite(float(value)):
        raise UserError(Position(file, lineno, col), f"'{value}' is not a finite number",
                        _expected_header("tempfzout"), "write e.g. '# tempfzout 0.135'")
    return float(value)


def _header_columns(file: str, lineno: int, line: str, col0: int, version: int) -> list[Column]:
    order: list[Column] = []
    seen: dict[str, int] = {}
    start = col0 - 1
    for mm in _FIELD_RE.finditer(line, start):
        token, col = mm.group(), mm.start() + 1
        where = Position(file, lineno, col)
        m = _COLUMN_RE.match(token)
        if not m:
            raise UserError(where, f"'{token}' is not a column name[unit]", "name[unit], e.g. xfrs_tau[fm/c]",
                            "see 'spherio docs fzout' for the columns")
        name, unit = m.groups()
        if name not in _BY_NAME:
            raise UserError(where, f"unknown column '{name}'", "one of " + ", ".join(c.name for c in COLUMNS),
                            "see 'spherio docs fzout' for the columns")
        if name in seen:
            raise UserError(where, f"column {name} a second time (first at column {seen[name]})",
                            "each column once", "delete one of them")
        c = _BY_NAME[name]
        if unit != c.unit:
            raise UserError(Position(file, lineno, col + len(name) + 1), f"column {name} in [{unit}]",
                            f"{c.header} ({c.meaning})", f"write the column in {c.unit}")
        seen[name] = col
        order.append(c)
    missing = [c.name for c in COLUMNS if c.name not in seen and (version >= 2 or c.field not in FORMAT2_FIELDS)]
    if missing:
        raise UserError(Position(file, lineno, len(line.rstrip()) + 1),
                        f"the '# columns:' line lacks column{'s' if len(missing) > 1 else ''} {', '.join(missing)}",
                        "every column of the freeze-out table: " + " ".join(c.header for c in COLUMNS),
                        "write the table again with 'write fzoutTable'")
    return order


def _convert(file: str, lines: list[str], start: int, j: int, col: Column, tokens: list[str]) -> np.ndarray:
    """The values of column ``col`` (field ``j`` of every row), or a UserError at the first bad field."""
    match = _FLOAT_RE.match if col.kind == "float" else _INT_RE.match
    nan_ok = _nan_ok(col)
    for i, token in enumerate(tokens):
        if not match(token) and not (nan_ok and token == "nan"):
            raise _field_error(file, lines, start + i, j, col, token, "not a number" if col.kind == "float"
                               else "not an integer")
    if col.kind == "float":
        values = np.array([float(t) for t in tokens], dtype=np.float64)
        bad = np.isinf(values)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise _field_error(file, lines, start + i, j, col, tokens[i], "overflows a double")
        return values
    ints = [int(t) for t in tokens]
    if col.name == "kind":
        allowed: Iterable[int] = SURFACE_KINDS
    elif col.name == "hasxn":
        allowed = (0, 1)
    else:
        allowed = range(-(2**63), 2**63)
    allowed = set(allowed) if not isinstance(allowed, range) else allowed
    for i, v in enumerate(ints):
        if v not in allowed:
            raise _field_error(file, lines, start + i, j, col, tokens[i], "out of range")
    return np.array(ints, dtype=FreezeoutSurface.INTS[col.field])


PHYSICAL: dict[str, tuple[float, float, bool]] = {
    "tempfz": (0.0, 1.0, True), "mfrs": (-2.0, 2.0, False), "msfrs": (-1.5, 1.5, False),
    "snfz": (0.0, math.inf, False), "ssfz": (0.0, math.inf, False), "edfz": (0.0, math.inf, False),
    "xfrs_tau": (0.0, math.inf, True), "ppfz": (0.0, 1.0, False),
    **{f"ufrs_{c}": (-1e4, 1e4, False) for c, _ in _U3}, **{f"sfrs_{c}": (-1e6, 1e6, False) for c, _ in _S4},
}
"""Column -> (low, high, low excluded): the physical range of a value read from a table. T in (0, 1] GeV,
|mu_B| <= 2 GeV, |mu_S| <= 1.5 GeV, the entropy, densities and e >= 0, tau > 0, an escape probability in [0, 1],
|u| <= 1e4 (gamma 1e4: v within 5e-9 of c), |dSigma_mu| <= 1e6 fm^3 (a million times a cell's). The chemical
freeze-out columns (*xn) are not checked: they hold 0 or nan where an element has no chemical point."""
FLAT_IN_2D = ("xfrs_eta", "ufrs_taueta", "nrfz_eta", "sfrs_eta")
"""Columns that are 0 in a 2+1D table (every element stands for the whole eta axis)."""


def _physical(file: str, lines: list[str], start: int, j: int, col: Column, values: np.ndarray, dim: int,
              tokens: list[str]) -> None:
    """A UserError at the first value of column ``col`` out of its physical range (:data:`PHYSICAL`), or nonzero
    where ``# dim 2`` says it is 0 (:data:`FLAT_IN_2D`); nan (a chemical column not set) passes."""
    if col.name in PHYSICAL:
        lo, hi, open_low = PHYSICAL[col.name]
        with np.errstate(invalid="ignore"):
            bad = ((values <= lo) if open_low else (values < lo)) | (values > hi)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            rng = f"{lo:g} {'<' if open_low else '<='} {col.name} <= {hi:g}"
            raise _field_error(file, lines, start + i, j, col, tokens[i], f"outside its physical range ({rng})")
    if dim == 2 and col.name in FLAT_IN_2D and np.any(values != 0.0):
        i = int(np.flatnonzero(values != 0.0)[0])
        raise _field_error(file, lines, start + i, j, col, tokens[i],
                           "nonzero in a 2+1D table ('# dim 2': every element stands for the whole eta axis)")


def _expected_value(col: Column) -> str:
    if col.name == "kind":
        return "a kind code: " + ", ".join(f"{k} ({v})" for k, v in SURFACE_KINDS.items())
    if col.name == "hasxn":
        return "0 or 1 (1 if the chemical freeze-out columns are set)"
    if col.kind == "int":
        return f"an integer for {col.name} ({col.meaning})"
    extra = " (or nan: not set)" if _nan_ok(col) else ""
    return f"a finite decimal number for {col.header}{extra} ({col.meaning})"


def _field_error(file: str, lines: list[str], n: int, j: int, col: Column, token: str, what: str) -> UserError:
    spans = list(_FIELD_RE.finditer(lines[n]))
    return UserError(Position(file, n + 1, spans[j].start() + 1), f"'{token}' in column {col.name} is {what}",
                     _expected_value(col), "write the table again with 'write fzoutTable', or fix this field")


# ------------------------------------------------------------------------------------------------------ reference


def reference() -> str:
    """The Markdown reference of the freeze-out table: the format, then a table of its columns."""
    out = [
        "# Freeze-out table (fzout)",
        "",
        "The freeze-out surface of an event, one line per frozen-out SPH particle (manual: `write fzoutTable`,",
        "`read fzoutTable`, `fname fzout FILE`), as spherio writes and reads it (`spherio_cli/output/fzout.py`).",
        "",
        f"- Line 1: `{FORMAT_LINE}` (a reader refuses another format version).",
        "- Then header lines starting with `#`: provenance (spherio version, option file, seed; free text), and",
        "  once each, in any order: `# dim N` (2: boost invariant, every element stands for the whole eta axis and",
        "  extensive quantities are per unit eta_s; 3), `# tempfzout T` [GeV], and `# columns: name[unit] ...`.",
        "- Then one row per element, fields separated by blanks, in the order of the `# columns:` line. The",
        "  columns may come in any order, but every column below must be there once, with the unit below.",
        "- Floats are written with Python's `repr` (shortest decimal that reads back as the same double): a",
        "  write then read is exact. `ident`, `kind` as integers, `hasxn` as 0 or 1. Floats must be finite,",
        "  except in the chemical freeze-out columns (`*xn`), where `nan` marks a value not set.",
        "- Zero rows is a valid table (nothing froze out) if the header is complete.",
        "- Any departure from the format stops the run with `FILE:LINE:COL: problem; expected ...` (exit 2).",
        "- `numpy.loadtxt(FILE, comments=\"#\")` gives the numeric block.",
        "",
        "Four-vectors are in Milne coordinates (tau, x, y, eta_s); `nrfz`, `sfrs` are covariant. Unit `1`:",
        "dimensionless.",
        "",
        "| # | column | unit | meaning |",
        "|---|--------|------|---------|",
    ]
    for i, c in enumerate(COLUMNS, 1):
        out.append(f"| {i} | `{c.name}` | {c.unit} | {c.meaning} |")
    return "\n".join(out) + "\n"
