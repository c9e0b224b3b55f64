"""The .ico file of the manual's first IC method (``fname ico FILE``, ``set icomode 00``): reading and writing.

The file is what SPheRIO's Fortran transcript (manual, section I, "Initialization") reads with list-directed
input, one ``read(97,*)`` per record:

====  =====================================================  ============================================
read  values                                                 meaning
====  =====================================================  ============================================
1     ``iversn``                                             file version (irrelevant to SPheRIO)
2     ``laproj maproj latarg matarg``                        charge and mass numbers, projectile and target
3     ``engy``                                               incident energy [GeV]
4     ``bminim bmaxim ikolmx ikolmxx``                       impact parameter range [fm], collision counts
5     ``tauico``                                             initial time tau0 [fm/c]
6     ``ninicon``                                            EPOS events averaged (for EPOS compatibility)
7     ``nxico nyico nzico``                                  lattice sites along x, y, eta
8     ``xminico xmaxico yminico ymaxico zminico zmaxico``    the box [fm, fm, eta]
9     IcoE, then IcoV, then IcoF                             ``7 nxico nyico nzico`` reals
====  =====================================================  ============================================

Read 9 is one list: ``(((IcoE(ix,iy,iz),ix=1,nx),iy=1,ny),iz=1,nz)`` (ix fastest), then
``((((IcoV(i,ix,iy,iz),i=1,3),ix=...)...)`` (i fastest), then IcoF likewise. What the arrays hold, and where a
site sits in the box, is in :mod:`spherio_cli.ic.grid`.

Reading follows Fortran list-directed input: values are separated by blanks (spaces, tabs, line ends) or commas
and a read may run over several lines; each read starts on a new line; integers are plain (``+12``), reals may
use ``E`` or ``D`` exponents, or a signed exponent without a letter (``1.0+05``), and ``r*value`` repeats a value
``r`` times (as Intel Fortran writes runs of zeros). Reading is strict where Fortran is lax, since a lax read of a
wrong file gives a wrong IC without a word: every problem is a :class:`~spherio_cli.errors.UserError` at the file,
line and column of the offending value (exit status 2):

* a missing, unreadable or empty file;
* too few numbers (the record or array element where the file ends, and how many of how many were read);
* too many: anything after the end of a header record on its last line (Fortran would skip it silently), or
  after the IcoF block;
* a value that is not a number, a real where an integer is needed, NaN or infinity, a number that overflows a
  double; a null value (``,,`` or ``r*``) or a ``/``, which would leave Fortran variables unset;
* ``nxico``, ``nyico`` or ``nzico`` below 1, a box with ``max <= min`` (``zmaxico == zminico`` is allowed when
  ``nzico == 1``), ``tauico <= 0``;
* a negative energy density, or a flow velocity ``|v_local| >= 1`` (named by its site ``ix, iy, iz``).

Writing gives back the same file layout with every real as ``% .16e`` (17 significant digits), so that
``read_ico(write_ico(grid))`` equals ``grid`` bit for bit; the write is atomic.
"""

from __future__ import annotations

import functools
import itertools
import math
import os
import re
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from ..errors import Position, UserError
from ..output.atomic import write_text
from .grid import ICGrid, first_bad_site, speed

#: The header reads 1-8: (name, "i" for integer or "r" for real) per value.
RECORDS: tuple[tuple[tuple[str, str], ...], ...] = (
    (("iversn", "i"),),
    (("laproj", "i"), ("maproj", "i"), ("latarg", "i"), ("matarg", "i")),
    (("engy", "r"),),
    (("bminim", "r"), ("bmaxim", "r"), ("ikolmx", "i"), ("ikolmxx", "i")),
    (("tauico", "r"),),
    (("ninicon", "i"),),
    (("nxico", "i"), ("nyico", "i"), ("nzico", "i")),
    (("xminico", "r"), ("xmaxico", "r"), ("yminico", "r"), ("ymaxico", "r"), ("zminico", "r"), ("zmaxico", "r")),
)
#: ICGrid's name for each header value the file names differently.
_FIELD = {"tauico": "tau0", "nxico": "", "nyico": "", "nzico": "", "xminico": "xmin", "xmaxico": "xmax",
          "yminico": "ymin", "ymaxico": "ymax", "zminico": "zmin", "zmaxico": "zmax"}

_TOKEN_RE = re.compile(r"/|[^\s,/]+", re.ASCII)
_NULL_RE = re.compile(r",\s*,", re.ASCII)
_BLANKS_RE = re.compile(r"\s*", re.ASCII)
_INT_RE = re.compile(r"[+-]?[0-9]+\Z")
_REAL_RE = re.compile(r"([+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+))(?:[eEdD]([+-]?[0-9]+)|([+-][0-9]+))?\Z")
_REPEAT_RE = re.compile(r"([0-9]+)\*")
_NONFINITE_RE = re.compile(r"[+-]?(?:nan(?:\(.*\))?|inf(?:inity)?)\Z", re.IGNORECASE)
_FAST_BAD_RE = re.compile(r"[^0-9eEdD+\-.,*\s]", re.ASCII)  # a character no plain real uses: take the slow path
_FAST_TABLE = str.maketrans({"d": "e", "D": "e", ",": " "})
_INT_LIMIT = 2**31  # a default Fortran integer
_ICO = "an initial-condition file (.ico): reads 1-8, the header (iversn on line 1), then IcoE, IcoV, IcoF"


def _show(token: str) -> str:
    """A token as the message quotes it: as written when it is printable ASCII, else escaped."""
    return f"'{token}'" if token.isascii() and token.isprintable() else ascii(token)


class _Source:
    """The text of one .ico file, with the positions of its offsets computed when an error needs them."""

    def __init__(self, text: str, file: str):
        self.text = text
        self.file = file

    def where(self, offset: int) -> Position:
        line = self.text.count("\n", 0, offset) + 1
        return Position(self.file, line, offset - (self.text.rfind("\n", 0, offset) + 1) + 1)

    def end(self) -> Position:
        """Just after the last non-blank character: where a missing value would have been."""
        return self.where(len(self.text.rstrip()))

    def values(self, pos: int, limit: int | None = None) -> Iterator[tuple[str, int, int, int]]:
        """The values from offset ``pos`` on: ``(text, offset, token end, copies left)``, ``r*value`` expanded.

        ``limit`` caps one repeat count (the values still wanted plus one), so a huge ``r`` costs nothing.
        """
        for m in _TOKEN_RE.finditer(self.text, pos):
            token, start = m.group(), m.start()
            if token == "/":
                raise UserError(self.where(start), "a '/' ends Fortran's list-directed read here and leaves the "
                                "values after it unset", "a number", "remove the '/'")
            rep = _REPEAT_RE.match(token)
            if rep is None:
                yield token, start, m.end(), 0
                continue
            count, value = int(rep.group(1)), token[rep.end():]
            if count == 0:
                raise UserError(self.where(start), f"repeat count 0 in {_show(token)}", "r*value with r >= 1")
            if not value:
                raise UserError(self.where(start), f"{_show(token)} is a Fortran null value, which leaves "
                                f"{count} values unset", "r*value with a value after the '*'")
            copies = count if limit is None else min(count, limit)
            for i in range(copies):
                yield value, start, m.end(), count - 1 - i

    def null_check(self) -> None:
        """Refuse Fortran null values between commas (``1.0,,2.0``)."""
        m = _NULL_RE.search(self.text)
        if m is not None:
            raise UserError(self.where(m.end() - 1), "an empty value between two commas: a Fortran null value, "
                            "which leaves its variable unset", "a number between the commas")

    def lead_check(self, pos: int, what: str) -> None:
        """A read starting with a comma starts with a null value."""
        off = _BLANKS_RE.match(self.text, pos).end()  # type: ignore[union-attr]
        if self.text.startswith(",", off):
            raise UserError(self.where(off), f"a comma before the first value of {what}: a Fortran null value",
                            f"a number for {what}")


def _number(src: _Source, token: str, offset: int, kind: str, expected: str | Callable[[], str]) -> int | float:
    """One value: an integer (``kind == "i"``) or a finite real (``"r"``), else a UserError at its position.

    ``expected`` may be a function giving the text, so that read 9 names its array element only for an error.
    """
    if kind == "i":
        if _INT_RE.match(token):
            digits = token.lstrip("+-").lstrip("0")
            if len(digits) <= 10 and abs(int(token)) < _INT_LIMIT:
                return int(token)
            problem, hint = f"{_show(token)} does not fit a Fortran integer", ""
        elif _REAL_RE.match(token):
            problem, hint = f"{_show(token)} is not an integer", "write it without a decimal point or exponent"
        else:
            problem, hint = _bad_number(token), ""
    else:
        m = _REAL_RE.match(token)
        if m:
            mantissa, exp1, exp2 = m.groups()
            exponent = exp1 or exp2
            real = float(f"{mantissa}e{exponent}" if exponent else mantissa)
            if math.isfinite(real):
                return real
            problem, hint = f"{_show(token)} overflows a double", ""
        else:
            problem, hint = _bad_number(token), ""
    raise UserError(src.where(offset), problem, expected if isinstance(expected, str) else expected(), hint)


def _bad_number(token: str) -> str:
    if _NONFINITE_RE.match(token):
        return f"{_show(token)} is not a finite number"
    return f"{_show(token)} is not a number"


def _names(record: tuple[tuple[str, str], ...]) -> str:
    return " ".join(name for name, _ in record)


def _header(src: _Source) -> tuple[dict[str, int | float], dict[str, int], int]:
    """Reads 1-8: the values by name, their offsets, and the offset where read 9 starts."""
    text = src.text
    pos = 0
    values: dict[str, int | float] = {}
    offsets: dict[str, int] = {}
    for number, record in enumerate(RECORDS, start=1):
        what = f"read {number} ({_names(record)})"
        src.lead_check(pos, what)
        got = 0
        for token, offset, token_end, left in src.values(pos):
            name, kind = record[got]
            values[name] = _number(src, token, offset, kind, f"{'an integer' if kind == 'i' else 'a real number'} "
                                   f"for {name}, value {got + 1} of {what}")
            offsets[name] = offset
            got += 1
            if got == len(record):
                if left:
                    raise UserError(src.where(offset), f"the repeat count gives {left} more values than {what} "
                                    "takes", f"{len(record)} values: {_names(record)}")
                eol = text.find("\n", token_end)
                eol = len(text) if eol < 0 else eol
                extra = _TOKEN_RE.search(text, token_end, eol)
                if extra is not None:
                    raise UserError(src.where(extra.start()), f"extra value {_show(extra.group())} after {what}",
                                    f"the end of the line (read {number + 1} starts on the next line)",
                                    "SPheRIO's Fortran read would skip it silently; remove it")
                pos = min(eol + 1, len(text))
                break
        if got < len(record):
            raise UserError(src.end(), f"the file ends in {what}: {got} of {len(record)} values read",
                            f"{len(record)} values: {_names(record)}")
    _check_header(src, values, offsets)
    return values, offsets, pos


def _check_header(src: _Source, values: dict[str, int | float], offsets: dict[str, int]) -> None:
    """The header values SPheRIO cannot work with: no sites, an empty box, tau0 <= 0."""
    for name, axis in (("nxico", "x"), ("nyico", "y"), ("nzico", "eta")):
        if values[name] < 1:
            raise UserError(src.where(offsets[name]), f"{name} = {values[name]} is not positive",
                            f"{name} >= 1, the number of lattice sites along {axis}")
    if not values["tauico"] > 0.0:
        raise UserError(src.where(offsets["tauico"]), f"tauico = {values['tauico']!r} is not positive",
                        "tauico > 0, the initial time tau0 [fm/c]")
    sites = int(values["nxico"]) * int(values["nyico"]) * int(values["nzico"])
    if 5 * sites > len(src.text) // 2 + 1:  # IcoE, IcoV (3), IcoF per site, each a value and a separator
        raise UserError(src.where(offsets["nzico"]), f"the header's lattice of {sites:,} sites needs {5 * sites:,} "
                        f"values, more than a file of {len(src.text):,} characters can hold",
                        "nxico, nyico, nzico that the file's blocks fill",
                        "check the header against the file (or write it again with 'spherio ic generate')")
    for axis in "xyz":
        lo, hi = values[f"{axis}minico"], values[f"{axis}maxico"]
        if hi > lo or (axis == "z" and hi == lo and values["nzico"] == 1):
            continue
        raise UserError(src.where(offsets[f"{axis}maxico"]), f"{axis}maxico = {hi!r} is not above "
                        f"{axis}minico = {lo!r}", f"{axis}minico < {axis}maxico"
                        + (" (or equal when nzico = 1)" if axis == "z" else ""))


def _element(k: int, shape: tuple[int, int, int]) -> str:
    """The array element that value ``k`` (0-based) of read 9 fills, in Fortran notation: ``IcoV(2,1,3,1)``."""
    nx, ny, nz = shape
    m = nx * ny * nz
    if k < m:
        ix, iy, iz = np.unravel_index(k, shape, order="F")
        return f"IcoE({ix + 1},{iy + 1},{iz + 1})"
    name, k = ("IcoV", k - m) if k < 4 * m else ("IcoF", k - 4 * m)
    i, ix, iy, iz = np.unravel_index(k, (3, *shape), order="F")
    return f"{name}({i + 1},{ix + 1},{iy + 1},{iz + 1})"


def _block(src: _Source, pos: int, shape: tuple[int, int, int]) -> np.ndarray:
    """Read 9: the ``7 nx ny nz`` reals of IcoE, IcoV and IcoF, in the file's order."""
    n = 7 * shape[0] * shape[1] * shape[2]
    src.lead_check(pos, "read 9")
    body = src.text[pos:]
    if _FAST_BAD_RE.search(body) is None:  # plain reals only: numpy parses them all at once
        tokens: list[str] | None = body.translate(_FAST_TABLE).split()
        if tokens is not None and "*" in body:
            tokens = _expand(tokens, n)
        if tokens is not None:
            try:
                data = np.array(tokens[:n], dtype=np.float64)
            except ValueError:
                pass
            else:
                if np.isfinite(data).all():
                    if len(tokens) > n:
                        raise _too_many(src, pos, shape, n)
                    if len(tokens) < n:
                        raise _too_few(src, shape, n, len(tokens))
                    return data
    return _block_slowly(src, pos, shape, n)


def _expand(tokens: list[str], n: int) -> list[str] | None:
    """Tokens with the repeat counts ``r*value`` written out (up to ``n + 1`` of them); None if one is malformed."""
    out: list[str] = []
    for token in tokens:
        if "*" not in token:
            out.append(token)
        else:
            count, _, value = token.partition("*")
            if not count.isdigit() or not value or "*" in value or int(count) == 0:
                return None
            out.extend([value] * min(int(count), n + 1 - len(out)))
        if len(out) > n:
            break
    return out


def _too_many(src: _Source, pos: int, shape: tuple[int, int, int], n: int) -> UserError:
    token, offset, _, _ = next(itertools.islice(src.values(pos, limit=n + 1), n, None))
    return UserError(src.where(offset), f"extra value {_show(token)} after the last IcoF value",
                     f"the end of the file after the {n} values that nxico nyico nzico = "
                     f"{' '.join(map(str, shape))} give", "check nxico, nyico and nzico")


def _too_few(src: _Source, shape: tuple[int, int, int], n: int, got: int) -> UserError:
    return UserError(src.end(), f"the file ends after {got} of the {n} values of read 9; "
                     f"{_element(got, shape)} is the first one missing",
                     f"{n} values: IcoE, IcoV and IcoF for nxico nyico nzico = {' '.join(map(str, shape))}")


def _real_for(k: int, shape: tuple[int, int, int]) -> str:
    return f"a real number for {_element(k, shape)}"


def _block_slowly(src: _Source, pos: int, shape: tuple[int, int, int], n: int) -> np.ndarray:
    """Read 9 value by value, for letterless exponents, or to find what is wrong."""
    out: list[float] = []
    for token, offset, _, _ in src.values(pos, limit=n + 1):
        if len(out) == n:
            raise _too_many(src, pos, shape, n)
        out.append(float(_number(src, token, offset, "r", functools.partial(_real_for, len(out), shape))))
    if len(out) < n:
        raise _too_few(src, shape, n, len(out))
    return np.array(out, dtype=np.float64)


def _offset_of(src: _Source, pos: int, k: int) -> int:
    """The offset of value ``k`` (0-based) of read 9."""
    for i, (_, offset, _, _) in enumerate(src.values(pos, limit=k + 1)):
        if i == k:
            return offset
    raise AssertionError("value not found")  # pragma: no cover - the block has been read in full


def _read_text(path: str | os.PathLike[str], what: str = _ICO) -> str:
    """The text of a file (UTF-8, a leading BOM dropped); a missing, unreadable or empty file is a UserError."""
    file = str(path)
    try:
        with open(path, encoding="utf-8", errors="replace", newline="") as handle:
            text = handle.read()
    except FileNotFoundError:
        raise UserError(Position(file), "no such file", what) from None
    except OSError as exc:
        raise UserError(Position(file), f"cannot read the file ({exc.strerror or exc})", what) from None
    text = text.removeprefix("\ufeff")
    if not text.strip():
        raise UserError(Position(file), "the file is empty", what)
    return text


def read_ico(path: str | os.PathLike[str]) -> ICGrid:
    """Read a .ico file as the manual's transcript does (reads 1-9), strictly; see the module docstring."""
    src = _Source(_read_text(path), str(path))
    src.null_check()
    values, _, pos = _header(src)
    shape = (int(values["nxico"]), int(values["nyico"]), int(values["nzico"]))
    data = _block(src, pos, shape)
    m = shape[0] * shape[1] * shape[2]
    e = data[:m].reshape(shape, order="F")
    v = data[m:4 * m].reshape((3, *shape), order="F")
    f = data[4 * m:].reshape((3, *shape), order="F")
    tau0 = float(values["tauico"])
    bad = first_bad_site(e, v, tau0)
    if bad is not None:
        what, (ix, iy, iz) = bad
        site = ix + shape[0] * (iy + shape[1] * iz)
        if what == "e":
            raise UserError(src.where(_offset_of(src, pos, site)),
                            f"negative energy density IcoE({ix + 1},{iy + 1},{iz + 1}) = {float(e[ix, iy, iz])!r}",
                            "IcoE >= 0 at every site (the energy density in the fluid's rest frame, GeV/fm^3)")
        vx, vy, veta = (float(c) for c in v[:, ix, iy, iz])
        raise UserError(src.where(_offset_of(src, pos, m + 3 * site)),
                        f"flow velocity |v| = {float(speed(v[:, ix, iy, iz], tau0)):.17g} >= 1 at site ix,iy,iz = "
                        f"{ix + 1},{iy + 1},{iz + 1}: IcoV = ({vx!r}, {vy!r}, {veta!r}) with tauico = {tau0!r}",
                        "v_x^2 + v_y^2 + (tauico * v_eta)^2 < 1 (IcoV(3) is v_eta = v_z/tau, 1/fm, as EPOS writes it)")
    header = {_FIELD.get(name, name): value for name, value in values.items()}
    header = {name: value for name, value in header.items() if name}
    return ICGrid(e=e, v=v, f=f, kind="energy", **header)  # type: ignore[arg-type]


def _reals(values: np.ndarray, per_line: int) -> str:
    """``% .16e`` reals, ``per_line`` to a line (the last line may be shorter)."""
    flat = np.asarray(values, dtype=np.float64).ravel()
    full = len(flat) - len(flat) % per_line
    line = " ".join(["% .16e"] * per_line) + "\n"
    out = [line % tuple(row) for row in flat[:full].reshape(-1, per_line).tolist()]
    if full < len(flat):
        out.append(" ".join(f"{x: .16e}" for x in flat[full:].tolist()) + "\n")
    return "".join(out)


def format_ico(grid: ICGrid) -> str:
    """The text of ``grid`` as a .ico file: reads 1-7 one a line, read 8 one axis a line, then IcoE three values a
    line, IcoV and IcoF one site (three values) a line, so no line is longer than 80 characters; every real is
    ``% .16e``, so that reading it back gives the same doubles."""
    if grid.kind != "energy":
        raise ValueError(f"a .ico file holds an energy density; this grid holds an {grid.kind} density "
                         "(convert it with the EOS first)")

    def r(x: float) -> str:
        return f"{x: .16e}"

    head = [
        f"{grid.iversn}",
        f"{grid.laproj} {grid.maproj} {grid.latarg} {grid.matarg}",
        r(grid.engy),
        f"{r(grid.bminim)} {r(grid.bmaxim)} {grid.ikolmx} {grid.ikolmxx}",
        r(grid.tau0),
        f"{grid.ninicon}",
        f"{grid.nx} {grid.ny} {grid.nz}",
        f"{r(grid.xmin)} {r(grid.xmax)}",  # read 8, one axis a line: lines stay within 80 characters
        f"{r(grid.ymin)} {r(grid.ymax)}",
        f"{r(grid.zmin)} {r(grid.zmax)}",
    ]
    return ("\n".join(head) + "\n" + _reals(grid.e.ravel(order="F"), 3)
            + _reals(grid.v.ravel(order="F"), 3) + _reals(grid.f.ravel(order="F"), 3))


def write_ico(grid: ICGrid, path: str | os.PathLike[str]) -> Path:
    """Write ``grid`` as a .ico file (:func:`format_ico`), atomically; returns the path."""
    return write_text(path, format_ico(grid))
