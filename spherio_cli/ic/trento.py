"""TRENTo events as an :class:`~spherio_cli.ic.grid.ICGrid`: a boost-invariant entropy-density IC.

TRENTo (Moreland, Bernhard, Bass, Phys. Rev. C 92, 011901 (2015); github.com/Duke-QCD/trento) writes one event's
reduced thickness ``T_R(x, y)`` on a square grid, the transverse profile of the entropy deposited at midrapidity
(``s ~ T_R``, in units of TRENTo's ``--normalization``, which the file already contains). Its two outputs, both
read here (the layout is TRENTo's ``src/output.cxx``):

* a text file per event (``--output DIR``: ``DIR/NN.dat``): a commented header, ``# event N``, ``# b     = ...``,
  ``# npart = ...``, ``# mult  = ...``, ``# e2    = ...`` up to ``e5``, then the grid as a block of numbers, one
  grid row a line;
* an HDF5 file (``--output FILE.h5``): one 2-D dataset per event, ``event_0``, ``event_1``, ..., with the scalar
  attributes ``b npart mult e2 e3 e4 e5``.

A run takes a whole event set (:func:`event_set`: an HDF5 file of many events, or the folder of text files TRENTo
wrote): full event k reads initial state ``first + k``.

Grid geometry (TRENTo's ``src/event.cxx``, ``Event::Event`` and ``compute_nuclear_thickness``): with the run's
``--grid-max`` and ``--grid-step``, the grid has ``n = ceil(2 grid_max / grid_step)`` cells a side and spans
``[-xymax, xymax]`` with ``xymax = n grid_step / 2`` (a little more than grid-max when the step does not divide
it); element ``[iy][ix]`` is the cell centred at ``x = (ix + 1/2) grid_step - xymax``, ``y`` likewise, so a row of
the text block (or the first index of the dataset) is one ``y``. Neither file records grid-max and grid-step, so
the reader takes them as arguments and refuses a grid whose size does not match them.

The ICGrid: ``kind="entropy"``, ``e[ix, iy, 0] = norm * T_R[iy][ix]``, one eta site (``nz == 1``,
``zmin = zmax = 0``), zero velocity and zero flavour densities, ``tau0`` as given, ``bminim = bmaxim = b``, and
the header values in ``meta`` (``event b npart mult e2 e3 e4 e5``). ``norm`` is the factor that turns T_R into
the entropy density at ``tau0`` [1/fm^3] the hydro wants: for a Bjorken start, ``s(x, y, tau0) = (dS/deta d^2x_T)
/ tau0``, so if T_R is dS/deta d^2x_T [1/fm^2], pass ``norm = 1/tau0``.

Any problem with the file is a :class:`~spherio_cli.errors.UserError` (file, line and column for a text file;
the dataset and cell for HDF5). Bad arguments (``grid_step <= 0``, ...) are ValueErrors: the caller validates
its options.
"""

from __future__ import annotations

import math
import os
import re

import numpy as np

from ..errors import Position, UserError
from .grid import ICGrid
from .ico import _number, _read_text, _show, _Source

HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
_EVENT_RE = re.compile(r"#\s*event\s+(\S+)\s*\Z")
_KEY_RE = re.compile(r"#\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(\S+)\s*\Z")
_FIELD_RE = re.compile(r"[^ \t\r]+")
_PLAIN_RE = re.compile(r"[^0-9eE+\-. \t\r\n]")
_DATASET_RE = re.compile(r"event_([0-9]+)\Z")


def trento_cells(grid_max: float, grid_step: float) -> int:
    """TRENTo's cells per side: ``ceil(2 grid_max / grid_step)``, in the same double arithmetic as event.cxx."""
    if not (math.isfinite(grid_max) and grid_max > 0.0):
        raise ValueError(f"grid_max is {grid_max}; expected a positive number [fm]")
    if not (math.isfinite(grid_step) and grid_step > 0.0):
        raise ValueError(f"grid_step is {grid_step}; expected a positive number [fm]")
    return math.ceil(2.0 * grid_max / grid_step)


def is_hdf5(path: str | os.PathLike[str]) -> bool:
    """True when the file starts with the HDF5 signature (False for a missing or unreadable file)."""
    try:
        with open(path, "rb") as handle:
            return handle.read(len(HDF5_SIGNATURE)) == HDF5_SIGNATURE
    except OSError:
        return False


def read_trento(path: str | os.PathLike[str], *, grid_max: float, grid_step: float, tau0: float,
                norm: float = 1.0, event: int | str | None = None) -> ICGrid:
    """One TRENTo event as an entropy-density ICGrid (module docstring): a text ``.dat`` or an HDF5 file.

    ``grid_max`` and ``grid_step`` [fm] are the TRENTo run's ``--grid-max`` and ``--grid-step``; ``tau0`` [fm/c]
    is the initial time of the hydro; the stored density is ``norm * T_R``. ``event`` picks the dataset of an
    HDF5 file: a number ``n`` (``event_n``) or a dataset name; it may be left out when the file holds one event.
    A text file holds one event, and ``event`` must then be None. The file's kind is told by its first bytes.
    """
    n = trento_cells(grid_max, grid_step)
    if not (math.isfinite(tau0) and tau0 > 0.0):
        raise ValueError(f"tau0 is {tau0}; expected a positive number [fm/c]")
    if not (math.isfinite(norm) and norm > 0.0):
        raise ValueError(f"norm is {norm}; expected a positive number")
    if is_hdf5(path):
        thickness, meta = _read_hdf5(str(path), event, n, grid_max, grid_step)
    else:
        if event is not None:
            raise ValueError("a TRENTo text file holds one event; event must be None")
        thickness, meta = _read_dat(str(path), n, grid_max, grid_step)
    half = 0.5 * n * grid_step
    b = meta.get("b")
    b = float(b) if isinstance(b, (int, float)) and math.isfinite(b) else 0.0  # the header's b, if any
    e = (norm * thickness.T)[:, :, np.newaxis]
    zeros = np.zeros((3, *e.shape))
    return ICGrid(e=e, v=zeros, f=zeros, tau0=tau0, xmin=-half, xmax=half, ymin=-half, ymax=half, zmin=0.0,
                  zmax=0.0, kind="entropy", bminim=b, bmaxim=b, meta=meta)


def _size_error(where: Position, shape: tuple[int, int], n: int, grid_max: float, grid_step: float,
                what: str) -> UserError:
    return UserError(where, f"{what} is {shape[0]} x {shape[1]} cells, but grid-max {grid_max!r} and grid-step "
                     f"{grid_step!r} give ceil(2*grid_max/grid_step) = {n} cells a side",
                     f"a {n} x {n} grid", "pass the --grid-max and --grid-step of the TRENTo run that wrote the file "
                     "(it does not record them)")


def _meta_value(text: str) -> float | int | str:
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def _read_dat(file: str, n: int, grid_max: float, grid_step: float) -> tuple[np.ndarray, dict[str, float | int | str]]:
    """A TRENTo text event: ``#`` header lines into meta, then the grid rows (rows are y, columns x)."""
    text = _read_text(file, "a TRENTo event file (.dat)")
    src = _Source(text, file)
    meta: dict[str, float | int | str] = {}
    rows: list[tuple[int, str]] = []  # (offset of the line, the line)
    offset = 0
    for line in text.split("\n"):
        stripped = line.strip()
        if stripped.startswith("#"):
            m = _EVENT_RE.match(stripped) or _KEY_RE.match(stripped)
            if m is not None:
                key, value = ("event", m.group(1)) if m.re is _EVENT_RE else m.groups()
                meta[key] = _meta_value(value)
        elif stripped:
            rows.append((offset, line))
        offset += len(line) + 1
    if not rows:
        raise UserError(src.end(), "no grid in the file, only comment lines", f"{n} rows of {n} numbers after "
                        "the '#' header")
    width = len(_FIELD_RE.findall(rows[0][1]))
    for start, line in rows:
        fields = list(_FIELD_RE.finditer(line))
        if len(fields) != width:
            col = fields[min(len(fields), width) - 1].end() if len(fields) < width else fields[width].start()
            raise UserError(src.where(start + col), f"a grid row of {len(fields)} numbers after a first row of "
                            f"{width}", f"{width} numbers a row, as in the first row")
    if (len(rows), width) != (n, n):
        raise _size_error(src.where(rows[0][0]), (len(rows), width), n, grid_max, grid_step, "the grid")
    block = "\n".join(line for _, line in rows)
    data = None
    if _PLAIN_RE.search(block) is None:
        try:
            data = np.array(block.split(), dtype=np.float64)
        except ValueError:
            data = None
    if data is None or not np.isfinite(data).all():
        values = []
        for start, line in rows:
            for m in _FIELD_RE.finditer(line):
                values.append(_number(src, m.group(), start + m.start(), "r", "a finite real number (T_R)"))
        data = np.array(values, dtype=np.float64)
    grid = data.reshape(n, n)
    if (grid < 0.0).any():
        iy, ix = (int(i) for i in np.argwhere(grid < 0.0)[0])
        start, line = rows[iy]
        token = list(_FIELD_RE.finditer(line))[ix]
        raise UserError(src.where(start + token.start()), f"negative reduced thickness {_show(token.group())} "
                        f"(row {iy + 1}, column {ix + 1})", "T_R >= 0 everywhere")
    return grid, meta


def _dataset_key(name: str) -> tuple[int, str]:
    m = _DATASET_RE.match(name)
    return (int(m.group(1)), name) if m else (-1, name)


def _listing(names: list[str]) -> str:
    if not names:
        return "none"
    return ", ".join(names) if len(names) <= 6 else f"{', '.join(names[:3])}, ..., {', '.join(names[-2:])}"


def trento_events(path: str | os.PathLike[str]) -> list[str]:
    """The event datasets of a TRENTo HDF5 file, in event order (``event_0, event_1, ..., event_10``)."""
    from ..output.hdf5 import datasets

    file = str(path)
    try:
        return sorted(datasets(file), key=_dataset_key)
    except FileNotFoundError:
        raise UserError(Position(file), "no such file", "a TRENTo HDF5 file") from None
    except OSError as exc:
        raise UserError(Position(file), f"cannot read the HDF5 file ({exc})", "a TRENTo HDF5 file") from None


def event_set(path: str | os.PathLike[str]) -> list[tuple[str, str | None]]:
    """The initial states a TRENTo output holds, in event order, as (file, dataset or None) for :func:`read_trento`:

    * an HDF5 file (``--output FILE.h5``): its datasets ``event_0, event_1, ...``;
    * a folder (``--output DIR``): its text files ``NN.dat``, by the number NN (``0.dat, 1.dat, ..., 10.dat``;
      TRENTo pads the numbers with zeros to one width); other files in the folder are not looked at;
    * a text file: that one event.

    A folder with no ``.dat`` file, or an HDF5 file with no event dataset, is a UserError."""
    file = str(path)
    if os.path.isdir(file):
        found = sorted((int(m.group(1)), name) for name in os.listdir(file)
                       if (m := re.fullmatch(r"([0-9]+)\.dat", name)) and os.path.isfile(os.path.join(file, name)))
        if not found:
            raise UserError(Position(file), "the folder holds no TRENTo event file (NN.dat)",
                            "a folder TRENTo wrote with --output DIR, or a TRENTo .dat or HDF5 file")
        return [(os.path.join(file, name), None) for _, name in found]
    if is_hdf5(file):
        names = trento_events(file)
        if not names:
            raise UserError(Position(file), "the HDF5 file holds no event dataset",
                            "a TRENTo HDF5 file (datasets event_0, event_1, ...)")
        return [(file, name) for name in names]
    return [(file, None)]


def _read_hdf5(file: str, event: int | str | None, n: int, grid_max: float,
               grid_step: float) -> tuple[np.ndarray, dict[str, float | int | str]]:
    """One dataset of a TRENTo HDF5 file and its attributes."""
    from ..output.hdf5 import read_dataset

    names = trento_events(file)
    if event is None:
        if len(names) != 1:
            raise UserError(Position(file), f"the file holds {len(names)} events ({_listing(names)})",
                            "one event, or the event to read", "pass event=N for dataset event_N")
        name = names[0]
    else:
        name = f"event_{event}" if isinstance(event, int) else str(event)
    if name not in names:
        raise UserError(Position(file), f"no event dataset '{name}' in the file", f"one of {_listing(names)}")
    where = Position(f"{file}[{name}]")
    raw, attrs = read_dataset(file, name)
    if raw.ndim != 2 or raw.dtype.kind not in "fiu":
        raise UserError(where, f"the dataset is {raw.ndim}-D of type {raw.dtype}", "a 2-D grid of reals (T_R)")
    grid = raw.astype(np.float64)
    meta = {key: _attr(value) for key, value in attrs.items()}
    if grid.shape != (n, n):
        raise _size_error(where, grid.shape, n, grid_max, grid_step, "the dataset")
    for bad, problem in ((~np.isfinite(grid), "a value that is not a finite number"),
                         (grid < 0.0, "a negative reduced thickness")):
        if bad.any():
            iy, ix = (int(i) for i in np.argwhere(bad)[0])
            raise UserError(where, f"{problem}, {float(grid[iy, ix])!r}, at [{iy}, {ix}] (row iy, column ix)",
                            "finite T_R >= 0 everywhere")
    return grid, meta


def _attr(value: object) -> float | int | str:
    """An HDF5 attribute as a plain Python value."""
    if isinstance(value, bytes):
        return value.decode("utf-8", errors="replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        value = value[()]
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, (int, float, str)):
        return value
    return str(value)

