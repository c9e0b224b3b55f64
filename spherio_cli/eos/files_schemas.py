"""The layouts of the text files of SPheRIO's EOS tables (manual, section III) as data: every file is one
:class:`Schema` in :data:`SCHEMAS`, named by its file name (:mod:`.files` reads and writes them).

Files and columns are the manual's (bdyread(), bdy0read(), esxread(), mixread(), readtb(), readstb(),
thrread(); the manual does not say which routine reads which file, the ``routine`` of each schema is spherio's
reading of their names), except where the manual is silent, where these are spherio's decisions:

* ``mix-ee.dat`` and ``mix-tp.dat`` (the mixed phase "in terms of energy density/baryon density or entropy
  density/baryon density"): the layout of ``eos-eq.dat`` (mix-ee: energy density inner loop, baryon density
  outer) and of ``eos-sq.dat`` (mix-tp: entropy density inner loop; ``tpdst`` is SPheRIO's name for the entropy
  density), plus an 8th column, the QGP volume fraction lambda (0 hadronic, 1 QGP). Column names follow the
  manual's rule for eos-*.dat: the stem (ed sd rhob pp tt mub mus, and xlam for lambda) and the file's two letters.
* ``stabl1.dat``: header ``ntb1x ntb1y``, rows ``temp chemb utb utab denom`` on a T (outer) x mu_B (inner) grid.
* ``stabl2.dat``: header ``ntb2x ntb2y``, rows ``ut mt xintg`` on a mu/T (outer) x m/T (inner) grid.
* ``stabl3.dat``: header ``ntb3x ntb3y``, rows ``xx_T xx_ub xx_P`` on a T (outer) x mu_B (inner) grid: the
  pressure is a function of both, and the manual's "dimensions ntb1x and ntb1y" follow this table.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType


@dataclass(frozen=True)
class Column:
    """One column of an EOS file: its name in SPheRIO (``eedstqgp``), unit ("" if dimensionless), meaning."""

    name: str
    unit: str
    doc: str


@dataclass(frozen=True)
class Schema:
    """The layout of one EOS file.

    name: the file name (``eos-eq.dat``).
    header: the names of the counts on the first line, ``("n",)`` (1-d) or ``(n_outer, n_inner)`` (2-d).
    comment: whether a comment line follows the header.
    columns: the columns of each row, in the file's order.
    index: for 2-d files, the columns that hold the outer and the inner grid variable.
    decided: True where the manual leaves the layout open and it is spherio's decision.
    """

    name: str
    header: tuple[str, ...]
    comment: bool
    columns: tuple[Column, ...]
    doc: str
    routine: str
    index: tuple[str, str] | None = None
    decided: bool = False
    _where: Mapping[str, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        names = [c.name for c in self.columns]
        assert len(set(names)) == len(names), f"{self.name}: duplicate column names"
        assert len(self.header) in (1, 2) and (self.index is None) == (len(self.header) == 1), self.name
        assert self.index is None or set(self.index) <= set(names), self.name
        object.__setattr__(self, "_where", MappingProxyType({n: i for i, n in enumerate(names)}))

    @property
    def ndim(self) -> int:
        """1 for the 1-d files (header ``n``), 2 for the grids (header ``n_outer n_inner``)."""
        return len(self.header)

    @property
    def names(self) -> tuple[str, ...]:
        """The column names in the file's order."""
        return tuple(c.name for c in self.columns)

    def position(self, column: str) -> int:
        """The 0-based index of a column; an unknown name is a KeyError listing the valid ones."""
        try:
            return self._where[column]
        except KeyError:
            raise KeyError(f"{self.name} has no column '{column}'; its columns: {' '.join(self.names)}") from None

    @property
    def default_comment(self) -> str:
        """The comment line spherio writes when none is given: the column names."""
        return " ".join(self.names)

    @property
    def expected_header(self) -> str:
        if self.ndim == 1:
            return f"one positive integer ({self.header[0]}, the number of rows)"
        return f"two positive integers ({self.header[0]} {self.header[1]}, the outer and inner grid sizes)"

    @property
    def expected_row(self) -> str:
        return f"{len(self.columns)} numbers ({' '.join(self.names)})"


# ------------------------------------------------------------------------------------------------------------
# The schemas
# ------------------------------------------------------------------------------------------------------------

_E, _N, _T = "GeV/fm^3", "fm^-3", "GeV"  # energy density and pressure; number densities; temperature and mu


def _side(phase: str, long: str) -> tuple[Column, ...]:
    """The six boundary columns of one side (``qgp`` or ``hrg``) of bdy-qgp.dat / bdy-hrg.dat."""
    return (
        Column(f"eedst{phase}", _E, f"energy density on the {long} side"),
        Column(f"tpdst{phase}", _N, f"entropy density on the {long} side"),
        Column(f"bbdst{phase}", _N, f"baryon density on the {long} side"),
        Column(f"ssdst{phase}", _N, f"strangeness density on the {long} side"),
        Column(f"xfs{phase}", "", f"strangeness fraction (strangeness density / baryon density) on the {long} side"),
        Column(f"ppdst{phase}", _E, f"pressure on the {long} side" + (" (= ppdstqgp)" if phase == "hrg" else "")),
    )


_BDY_T = (
    Column("xtm", _T, "temperature, the variable of the 1-d table"),
    Column("xmub", _T, "baryon chemical potential"),
    Column("xmus", _T, "strangeness chemical potential"),
)

_BDY = (*_BDY_T, *_side("qgp", "QGP"), *_side("hrg", "hadronic"))

_BDY0 = (
    Column("xtm", _T, "temperature (0.01 GeV in SPheRIO's tables, for T = 0, which is numerically hard)"),
    Column("xmub", _T, "baryon chemical potential"),
    Column("xmus", _T, "strangeness chemical potential"),
    Column("eedstqgp", _E, "energy density"),
    Column("tpdstqgp", _N, "entropy density"),
    Column("bbdstqgp", _N, "baryon density"),
    Column("ppdstqgp", _E, "pressure"),
)


def _grid(tag: str, inner: str, lam: bool = False) -> tuple[Column, ...]:
    """The columns of eos-*.dat and mix-*.dat: the manual's stems followed by the file's two letters."""
    cols = [
        Column(f"ed{tag}", _E, "energy density" + (" (inner loop)" if inner == "e" else "")),
        Column(f"sd{tag}", _N, "entropy density" + (" (inner loop)" if inner == "s" else "")),
        Column(f"rhob{tag}", _N, "baryon density (outer loop)"),
        Column(f"pp{tag}", _E, "pressure"),
        Column(f"tt{tag}", _T, "temperature"),
        Column(f"mub{tag}", _T, "baryon chemical potential"),
        Column(f"mus{tag}", _T, "strangeness chemical potential"),
    ]
    if lam:
        cols.append(Column(f"xlam{tag}", "", "QGP volume fraction lambda (0 hadronic, 1 QGP)"))
    return tuple(cols)


def _eos(name: str, tag: str, inner: str, phase: str, routine: str, lam: bool = False) -> Schema:
    var = {"e": "energy density", "s": "entropy density"}[inner]
    doc = (f"{phase} in terms of {var} (inner loop) and baryon density (outer loop); SPheRIO's tables run the "
           "baryon density from 1e-5 to 2.5 fm^-3, not equally spaced" + (", and e from 1.6 to 21 GeV/fm^3"
                                                                          if name == "eos-eq.dat" else ""))
    return Schema(name, ("n_rhob", f"n_{inner}"), False, _grid(tag, inner, lam), doc, routine,
                  index=(f"rhob{tag}", f"{'ed' if inner == 'e' else 'sd'}{tag}"), decided=lam)


_SCHEMAS = (
    Schema("bdy-qgp.dat", ("n",), True, _BDY,
           "the boundary between the QGP phase and the mixed phase, as a function of temperature", "bdyread()"),
    Schema("bdy-hrg.dat", ("n",), True, _BDY,
           "the boundary between the hadronic phase and the mixed phase, as a function of temperature "
           "(the same data as bdy-qgp.dat when strangeness is not considered)", "bdyread()"),
    Schema("bdy-qgp0.dat", ("n",), True, _BDY0,
           "the QGP phase at T = 0 (taken as 0.01 GeV); the baryon density starts a little below the deconfinement "
           "transition (0.001 fm^-3)", "bdy0read()"),
    Schema("bdy-hrg0.dat", ("n",), True, _BDY0, "the hadronic phase at T = 0 (taken as 0.01 GeV)", "bdy0read()"),
    _eos("eos-eq.dat", "eq", "e", "the QGP phase", "esxread()"),
    _eos("eos-er.dat", "er", "e", "the hadronic (resonance gas) phase", "esxread()"),
    _eos("eos-sq.dat", "sq", "s", "the QGP phase", "esxread()"),
    _eos("eos-sr.dat", "sr", "s", "the hadronic (resonance gas) phase", "esxread()"),
    _eos("mix-ee.dat", "ee", "e", "the mixed phase", "mixread()", lam=True),
    _eos("mix-tp.dat", "tp", "s", "the mixed phase", "mixread()", lam=True),
    Schema("stabl1.dat", ("ntb1x", "ntb1y"), False, (
        Column("temp", _T, "temperature (outer loop)"),
        Column("chemb", _T, "baryon chemical potential (inner loop)"),
        Column("utb", "", "chemical potential of the proton divided by temperature"),
        Column("utab", "", "chemical potential of the antiproton divided by temperature (with the finite-volume "
               "correction, utb != -utab)"),
        Column("denom", "", "finite-volume correction factor of the denominator (Braz. J. Phys. 35, 24 (2005), "
               "eqs. 28-29)"),
    ), "particle emission: proton and antiproton chemical potentials with the finite-volume correction",
        "readtb(), readstb()", index=("temp", "chemb"), decided=True),
    Schema("stabl2.dat", ("ntb2x", "ntb2y"), False, (
        Column("ut", "", "chemical potential divided by temperature (outer loop)"),
        Column("mt", "", "mass divided by temperature (inner loop)"),
        Column("xintg", "", "baryon number density divided by temperature cubed (fixed by ut and mt)"),
    ), "particle emission: a table of the density integral, to save time", "readtb(), readstb()",
        index=("ut", "mt"), decided=True),
    Schema("stabl3.dat", ("ntb3x", "ntb3y"), False, (
        Column("xx_T", _T, "temperature (outer loop)"),
        Column("xx_ub", _T, "baryon chemical potential (inner loop)"),
        Column("xx_P", _E, "pressure"),
    ), "particle emission: the pressure as a function of temperature and baryon chemical potential",
        "readtb(), thrread()", index=("xx_T", "xx_ub"), decided=True),
)

SCHEMAS: Mapping[str, Schema] = MappingProxyType({s.name: s for s in _SCHEMAS})
"""Every EOS file, by file name, in the manual's order (the order :func:`.files.read_all` reads them)."""


def schema(name: str) -> Schema:
    """The schema of an EOS file by name; an unknown name is a ValueError listing the valid ones."""
    try:
        return SCHEMAS[name]
    except KeyError:
        raise ValueError(f"'{name}' is not an EOS file; the EOS files: {', '.join(SCHEMAS)}") from None


__all__ = ["SCHEMAS", "Column", "Schema", "schema"]
