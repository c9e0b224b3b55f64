"""The keyword table: every keyword of the SPheRIO v4.01 option file (manual, section II), and spherio's extensions.

This table is the single source of truth for the option language (aread() in SPheRIO): the statement that sets
a keyword, its type, default, unit, allowed values and a one-line description taken from the manual. The
configuration (``config.py``), the printout of modeprint() and the reference ``docs/options.md`` are all built
from it; a test fails when ``docs/options.md`` is stale (regenerate it with ``make docs``).

Defaults are the values of the manual's example option file where it shows one, except ``ibugflg`` (00, the
normal mode in which the option file decides everything) and the keywords the example leaves out.
Keywords marked as extensions are spherio's own; the rest are the manual's.
"""

from __future__ import annotations

import enum
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType


class Kind(enum.Enum):
    """How a keyword's value is written and what Python type it becomes."""

    INT = "integer"  # set KEY 25
    FLOAT = "number"  # set KEY 0.135 (Fortran exponents 1.0d-3 accepted)
    CODE = "code"  # set KEY 02: one of a listed set of mode numbers, printed with two digits
    SWITCH = "switch"  # switch KEY on|off -> bool
    PATH = "path"  # fname KEY PATH -> pathlib.Path, relative to the option file
    FLAG = "flag"  # read/write/skip WORD -> True when the statement is present
    OBJECT = "object"  # set KEY module:attribute -> the str, a Python object to be imported (user EOS, user IC)


BLOCKS = {
    "run": "Run control and event loop (aamain, spherio)",
    "collision": "Collision system",
    "ic": "Initialization (config, latt, setin)",
    "eos": "Equation of state (loadeos, eosph)",
    "hydro": "Hydrodynamic evolution (solvediff, rung, dqfn)",
    "freezeout": "Freeze-out (lssf, checkce, checkxn)",
    "emission": "Hadron emission and freeze-out information output (setevg, evgen, xellwrite)",
    "hbt": "HBT radius (evghbt, corr)",
}

_INT_RE = re.compile(r"[+-]?[0-9]{1,18}\Z")  # ASCII digits only; 18 digits fit an int64
_CODE_RE = re.compile(r"[0-9]{1,2}\Z")  # mode numbers: 0 to 99, written 2 or 02
_OBJECT_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*:[A-Za-z_][A-Za-z0-9_]*\Z")
_FLOAT_RE = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eEdD][+-]?[0-9]{1,4})?\Z")


class BadValue(ValueError):
    """A token that is not a valid value for a keyword; ``expected`` says what would be."""

    def __init__(self, problem: str, expected: str):
        super().__init__(problem)
        self.problem = problem
        self.expected = expected


@dataclass(frozen=True)
class Keyword:
    """One keyword of the option language.

    name: the word after the statement (``tempfzout`` in ``set tempfzout 0.135``).
    statement: ``set``, ``switch``, ``fname``, ``read``, ``write`` or ``skip``.
    block: the manual's block the keyword belongs to (a key of :data:`BLOCKS`); the configuration has one
        frozen dataclass per block.
    choices: for CODE keywords, the allowed mode numbers and what each means.
    low, high: inclusive bounds (``low_open``/``high_open`` make them exclusive), for INT and FLOAT.
    inert: for a keyword spherio accepts without effect (the manual's, kept so that its option files read), why;
        ``spherio check`` and ``spherio run`` warn by name when it is given a value other than its default. Every
        other keyword is read by some stage of some run (tests/integration/test_every_option_acts.py).
    """

    name: str
    statement: str
    kind: Kind
    default: object
    block: str
    doc: str
    unit: str = ""
    choices: Mapping[int, str] | None = None
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    extension: bool = False
    routine: str = ""
    inert: str = ""

    @property
    def field(self) -> str:
        """The attribute name in the configuration (``read fzoutTable`` -> ``read_fzouttable``)."""
        if self.kind is Kind.FLAG:
            return f"{self.statement}_{self.name.lower()}"
        return self.name

    @property
    def usage(self) -> str:
        """The statement as a user writes it, e.g. ``set tempfzout VALUE``."""
        if self.kind is Kind.FLAG:
            return f"{self.statement} {self.name}"
        arg = {Kind.SWITCH: "on|off", Kind.PATH: "PATH"}.get(self.kind, "VALUE")
        return f"{self.statement} {self.name} {arg}"

    @property
    def expected(self) -> str:
        """What a valid value looks like, for error messages and the reference."""
        unit = f" [{self.unit}]" if self.unit else ""
        if self.kind is Kind.CODE:
            assert self.choices is not None
            return "one of " + ", ".join(format_code(c) for c, doc in self.choices.items() if doc != "reserved")
        if self.kind is Kind.SWITCH:
            return "on or off"
        if self.kind is Kind.PATH:
            return "a file path (relative to the option file)"
        if self.kind is Kind.FLAG:
            return "no value"
        if self.kind is Kind.OBJECT:
            return "module:attribute (a Python module on the path or next to the option file)"
        noun = "an integer" if self.kind is Kind.INT else "a number"
        return noun + self._range_text() + unit

    def _range_text(self) -> str:
        lo, hi = self.low, self.high
        if lo is not None and hi is not None:
            left = "(" if self.low_open else "["
            right = ")" if self.high_open else "]"
            return f" in {left}{_num(lo)}, {_num(hi)}{right}"
        if lo is not None:
            return f" {'>' if self.low_open else '>='} {_num(lo)}"
        if hi is not None:
            return f" {'<' if self.high_open else '<='} {_num(hi)}"
        return ""

    def convert(self, token: str, base: Path | None = None) -> object:
        """Turn the text of a value into its Python value, or raise :class:`BadValue`.

        ``base`` is the folder relative paths are resolved against (the option file's folder).
        Numbers are ASCII (``[0-9]``), at most 18 digits for integers, finite and not underflowing for floats.
        """
        kind = self.kind
        if kind is Kind.SWITCH:
            if token in ("on", "off"):
                return token == "on"
            raise BadValue(f"switch '{self.name}' takes on or off, not '{token}'", "on or off")
        if kind is Kind.PATH:
            return _path(token, base)
        if kind is Kind.FLAG:
            return True
        if kind is Kind.OBJECT:
            if not _OBJECT_RE.match(token):
                raise BadValue(f"'{token}' is not module:attribute (value of '{self.name}')", self.expected)
            return token
        if token.lower().lstrip("+-") in ("nan", "inf", "infinity"):
            raise BadValue(f"'{token}' is not a finite number (value of '{self.name}')", self.expected)
        if kind is Kind.CODE:
            if not _CODE_RE.match(token):
                raise BadValue(f"'{token}' is not a mode number (value of '{self.name}')", self.expected)
            value: float = int(token)
        elif kind is Kind.INT:
            if not _INT_RE.match(token):
                raise BadValue(f"'{token}' is not an integer (value of '{self.name}')", self.expected)
            value = int(token)
        else:
            match = _FLOAT_RE.match(token)
            if not match:
                raise BadValue(f"'{token}' is not a number (value of '{self.name}')", self.expected)
            value = float(token.replace("d", "e").replace("D", "e"))
            if not math.isfinite(value):
                raise BadValue(f"'{token}' overflows a double (value of '{self.name}')", self.expected)
            if value == 0.0 and re.search("[1-9]", match.group(1)):
                raise BadValue(f"'{token}' underflows a double (value of '{self.name}')", self.expected)
        self.check(value)
        return value

    def check(self, value: float) -> None:
        """Raise :class:`BadValue` when a number is outside the allowed values of this keyword."""
        if self.kind is Kind.CODE:
            assert self.choices is not None
            if value not in self.choices:
                raise BadValue(f"{self.name} {format_code(int(value))} is not a mode of '{self.name}'", self.expected)
            return
        lo, hi = self.low, self.high
        below = lo is not None and (value <= lo if self.low_open else value < lo)
        above = hi is not None and (value >= hi if self.high_open else value > hi)
        if below or above:
            raise BadValue(f"{self.name} = {_num(value)} is out of range", self.expected)

    def show(self, value: object) -> str:
        """The value as modeprint() prints it (and as it would be written in an option file)."""
        return show_value(self.kind, value)


def _path(token: str, base: Path | None) -> Path:
    try:
        path = Path(token).expanduser()
    except RuntimeError:  # ~user of an unknown user
        raise BadValue(f"cannot expand '{token.split('/')[0]}' in '{token}'", "a path; '~' means your home") from None
    return path if path.is_absolute() or base is None else base / path


def show_value(kind: Kind, value: object) -> str:
    """Format a value of the given kind as it would be written in an option file."""
    if value is None:
        return "-"
    if kind is Kind.CODE:
        return format_code(int(value))  # type: ignore[call-overload]
    if kind in (Kind.SWITCH, Kind.FLAG):
        return "on" if value else "off"
    if kind is Kind.FLOAT:
        return _num(float(value))  # type: ignore[arg-type]
    return str(value)


def format_code(code: int) -> str:
    """Mode numbers are written with two digits, as in the manual (``ieos 02``)."""
    return f"{code:02d}"


def _num(x: float) -> str:
    return str(x) if isinstance(x, int) else f"{x:g}"


def _codes(**modes: str) -> Mapping[int, str]:
    """Build a choices table from keyword arguments named ``m00``, ``m01``, ..."""
    return MappingProxyType({int(k[1:]): v for k, v in modes.items()})


IBUGFLG_MODES = _codes(
    m00="normal mode: the option file determines all parameters",
    m01="original EOS without strangeness (ieos 01) and corrected equation of motion",
    m02="new EOS with strangeness (ieos 02) and corrected equation of motion",
    m03="reserved",
    m07="reserved",
    m08="massless pions (ieos 04), EOM on the x-y plane with Bjorken scaling in eta (2+1D), profiles at "
        "tau = 1, 3, 5, 10",
    m09="massless pions + bag model with a first-order transition (ieos 03), Gaussian-like IC",
    m10="massless pions + bag model with a first-order transition (ieos 03), NEXUS IC",
    m11="new EOS with strangeness (ieos 02), Gaussian-like IC",
    m12="new EOS with strangeness (ieos 02), NEXUS IC, some output on the fluid evolution",
    m13="new EOS with strangeness (ieos 02), NEXUS IC, more output on the fluid evolution",
    m15="massless pions (ieos 04), EOM solved in two dimensions",
    m20="new EOS with strangeness (ieos 02), NEXUS IC, freeze-out temperatures chosen from the impact parameter",
    m21="as 20, for v2: the yields of some particles multiplied by 10",
    m30="original EOS without strangeness (ieos 01), original equation of motion and kernel function",
)

_K = Keyword
_F, _I, _C, _S, _P, _G = Kind.FLOAT, Kind.INT, Kind.CODE, Kind.SWITCH, Kind.PATH, Kind.FLAG

TABLE: tuple[Keyword, ...] = (
    # --- run control --------------------------------------------------------------------------------------
    _K("nfull", "set", _I, 1, "run", "number of full events (hydrodynamic evolutions), the outer loop of aamain()",
       low=1, high=10**9, routine="aamain"),
    _K("nfreeze", "set", _I, 10, "run", "number of Monte Carlo freeze-outs per full hydrodynamic evolution "
       "(inner loop)", low=1, high=10**6, routine="aamain"),
    _K("ibugflg", "set", _C, 0, "run", "debugging/run-time mode; a preset with the highest priority, it may override "
       "any other parameter (see presets)", choices=IBUGFLG_MODES, routine="spherio, settempsphdenovo"),
    _K("iprtflg", "set", _I, 0, "run", "debugging message output level; a bigger number gives more detailed output "
       "in ztr.data", low=0, high=9),
    _K("mprcsion", "switch", _S, False, "run", "run with the highest possible precision (very, very slow)",
       inert="spherio always computes in double precision with its root finding and quadratures converged to "
             "round-off; there is no slower, more precise mode to switch on"),
    _K("seed", "set", _I, -1, "run", "seed of the random numbers; every full event draws from SeedSequence(seed) "
       "spawned by its index; -1 draws a seed from the system and records it in ztr.data", low=-1, high=2**63 - 1,
       extension=True),
    # --- collision system ---------------------------------------------------------------------------------
    _K("laproj", "set", _I, 79, "collision", "number of projectile protons (Z)", low=1, high=120),
    _K("maproj", "set", _I, 197, "collision", "number of projectile nucleons (A)", low=1, high=300),
    _K("latarg", "set", _I, 79, "collision", "number of target protons (Z)", low=1, high=120),
    _K("matarg", "set", _I, 197, "collision", "number of target nucleons (A)", low=1, high=300),
    _K("ecms", "set", _F, 200.0, "collision", "centre-of-mass collision energy per nucleon pair", unit="GeV",
       low=0.0, low_open=True),
    _K("bminim", "set", _F, 0.0, "collision", "minimum impact parameter (the bim macros select centrality)",
       unit="fm", low=0.0, high=40.0),
    _K("bmaxim", "set", _F, 0.0, "collision", "maximum impact parameter (the bim macros select centrality)",
       unit="fm", low=0.0, high=40.0),
    # --- initialization -----------------------------------------------------------------------------------
    _K("icomode", "set", _C, 0, "ic", "where the initial conditions come from",
       choices=_codes(m00="the .ico file named by 'fname ico' (IcoE, IcoV, IcoF on a lattice)",
                      m01="arrays handed over in memory (the COMMON-block route; Python API)",
                      m02="a user function overriding config_override(), named as module:function",
                      m03="spherio's Monte Carlo Glauber generator (extension)",
                      m04="a TRENTo event grid named by 'fname ico', text or HDF5, or an event set (an HDF5 file of "
                          "many events, a folder of .dat files) (extension)",
                      m05="the ideal Gubser flow profile at tempoico, for validation (extension)",
                      m06="a uniform Bjorken slab on the lattice, for validation (extension)"),
       routine="config, latt, setin"),
    _K("userico", "set", Kind.OBJECT, None, "ic", "icomode 02 (config_override): a function returning the SPH "
       "particles, imported from module:function", extension=True, routine="config_override"),
    _K("glbnorm", "set", _F, 16.6, "ic", "icomode 03: entropy per unit eta deposited per wounded-nucleon weight "
       "(tau0 s = glbnorm sum w G); tune it to the measured multiplicity", low=0.0, low_open=True, extension=True),
    _K("glbalpha", "set", _F, 0.14, "ic", "icomode 03: binary-collision fraction alpha of the two-component "
       "entropy deposition ((1 - alpha)/2 per participant, alpha per collision)", low=0.0, high=1.0, extension=True),
    _K("glbwidth", "set", _F, 0.5, "ic", "icomode 03: Gaussian width of each nucleon's entropy (at least 0.1 fm: "
       "a nucleon is about 0.8 fm across)", unit="fm", low=0.1, high=3.0, extension=True),
    _K("etaflat", "set", _F, 2.95, "ic", "icomode 03 in 3D: half-width of the plateau of the entropy in eta",
       low=0.0, high=10.0, extension=True),
    _K("sigeta", "set", _F, 0.4, "ic", "icomode 03 in 3D: width of the Gaussian tails of the entropy in eta",
       low=0.0, low_open=True, high=10.0, extension=True),
    _K("gridmax", "set", _F, 10.0, "ic", "icomode 04: TRENTo's --grid-max (the grid spans [-gridmax, gridmax])",
       unit="fm", low=0.0, low_open=True, extension=True),
    _K("gridstep", "set", _F, 0.2, "ic", "icomode 04: TRENTo's --grid-step", unit="fm", low=0.0, low_open=True,
       extension=True),
    _K("trentofirst", "set", _I, 0, "ic", "icomode 04 with an event set (a TRENTo HDF5 file of many events, or "
       "the folder of its .dat files): full event k reads the set's initial state trentofirst + k", low=0,
       high=10**9, extension=True),
    _K("trentonorm", "set", _F, 1.0, "ic", "icomode 04: the factor on TRENTo's reduced thickness (the entropy "
       "density at tau0 is trentonorm T_R / tempoico; T_R already holds TRENTo's --normalization)", low=0.0,
       low_open=True, high=1e6, extension=True),
    _K("ico", "fname", _P, None, "ic", "the .ico file to read as the initial conditions (icomode 00); the TRENTo "
       "event, HDF5 event set or folder of event files (icomode 04)", routine="setin"),
    _K("icotable", "skip", _G, False, "ic", "do not read the .ico table (ibugflg 08, which needs a 2-dimensional IC)"),
    _K("tempoico", "set", _F, 1.0, "ic", "initial time tau0 of the IC, when hydro takes over", unit="fm/c",
       low=0.0, low_open=True, routine="settautrans"),
    _K("nxico", "set", _I, 25, "ic", "number of lattice sites in x (one SPH particle each; hxy should span 3 "
       "spacings or more, else spherio warns: docs/hydro.md, Resolution)", low=1, high=4096, routine="config"),
    _K("nyico", "set", _I, 25, "ic", "number of lattice sites in y", low=1, high=4096, routine="config"),
    _K("nzico", "set", _I, 25, "ic", "number of lattice sites in eta (1: a boost-invariant 2+1D IC)", low=1,
       high=4096, routine="config"),
    _K("xminico", "set", _F, -8.0, "ic", "lower boundary of the initial system in x", unit="fm"),
    _K("xmaxico", "set", _F, 8.0, "ic", "upper boundary of the initial system in x", unit="fm"),
    _K("yminico", "set", _F, -8.0, "ic", "lower boundary of the initial system in y", unit="fm"),
    _K("ymaxico", "set", _F, 8.0, "ic", "upper boundary of the initial system in y", unit="fm"),
    _K("zminico", "set", _F, -6.0, "ic", "lower boundary of the initial system in eta (space-time rapidity)"),
    _K("zmaxico", "set", _F, 6.0, "ic", "upper boundary of the initial system in eta (space-time rapidity)"),
    _K("itrinimode", "set", _C, 0, "ic", "predefined initial transverse boost or IC",
       choices=_codes(m00="pure NEXUS initial transverse velocity", m09="NEXUS + tanh() initial transverse boost",
                      m11="transverse boost using rapfactor", m15="Mach cone IC (machconeini)"),
       routine="settrinimode"),
    # --- equation of state --------------------------------------------------------------------------------
    _K("ieos", "set", _C, 2, "eos", "which equation of state is used; it can be overridden by ibugflg",
       choices=_codes(m00="MIT bag + massless pion gas (analytic, the same as 03)",
                      m01="MIT bag + hadron resonance gas without strangeness",
                      m02="MIT bag + hadron resonance gas with local strangeness neutrality",
                      m03="MIT bag + massless pion gas", m04="massless pion gas (debugging)",
                      m07="lattice-QCD inspired EOS", m08="lattice-QCD inspired EOS with strangeness neutrality",
                      m99="user EOS overriding eosph/phsjdg1/phsjdg2"),
       routine="loadeos, seteosmode"),
    _K("usereos", "set", Kind.OBJECT, None, "eos", "the user EOS of ieos 99 (eosph_override, phsjdg1_override, "
       "phsjdg2_override): an object with at_s(s, nB) -> State, imported from module:attribute", extension=True,
       routine="eosph_override"),
    _K("bagconst", "set", _F, 0.220, "eos", "bag constant B^(1/4) of the MIT bag QGP (ieos 00-03); with N_f = 2 and "
       "the massless pion gas, T_c = [90 B/(34 pi^2)]^(1/4) = 158.3 MeV for 0.220 GeV", unit="GeV", low=0.1,
       high=0.5, extension=True, routine="eosph_pion_bag1"),
    _K("rhadron", "set", _F, 0.3, "eos", "hard-sphere radius r of every hadron in the excluded-volume hadron gas "
       "(ieos 01, 02): excluded volume v = 16 pi r^3/3", unit="fm", low=0.0, high=1.0, extension=True,
       routine="eosph_original"),
    # --- hydrodynamic evolution ---------------------------------------------------------------------------
    _K("hxy", "set", _F, 1.0, "hydro", "transverse size h of the SPH particles (smoothing length)", unit="fm",
       low=0.0, low_open=True, routine="krln"),
    _K("het", "set", _F, 1.0, "hydro", "longitudinal size h of the SPH particles, in eta", low=0.0, low_open=True,
       routine="krln"),
    _K("dtau", "set", _F, 0.25, "hydro", "time step interval", unit="fm/c", low=0.0, low_open=True,
       routine="solvediff"),
    _K("idimension", "set", _C, 3, "hydro", "3D calculation or the 2D limit with a specified IC",
       choices=_codes(m02="2+1D: boost-invariant, EOM on the x-y plane with Bjorken scaling in eta",
                      m03="3+1D in (tau, x, y, eta)"), routine="dqfn, dqfn_xy"),
    _K("iviscosity", "set", _C, 1, "hydro", "ideal-hydro algorithm, or viscosity",
       choices=_codes(m00="ideal hydro, algorithm 1: non-linear equation", m01="ideal hydro, algorithm 2: iteration",
                      m02="bulk viscosity", m03="shear viscosity and bulk viscosity"), routine="rung, findbt"),
    _K("etaskind", "set", _C, 0, "hydro", "eta/s of iviscosity 03 as a function of T (docs/viscous.md)",
       choices=_codes(m00="constant etas", m01="Duke/Bernhard: etas + etaslope (T - etast) (T/etast)^etascrv "
                      "above etast", m02="JETSCAPE kinked: etas + etaslow (T - etast) below the kink etast, "
                      "+ etaslope (T - etast) above", m03="the user's eta_over_s(T) of usertransport"),
       extension=True, routine="dqfn"),
    _K("etas", "set", _F, 0.08, "hydro", "eta/s: the constant, or the minimum (01) or the kink value (02)", low=0.0,
       high=10.0, extension=True, routine="dqfn"),
    _K("etaslope", "set", _F, 0.0, "hydro", "d(eta/s)/dT above etast (etaskind 01, 02)", unit="GeV^-1", low=-100.0,
       high=100.0, extension=True, routine="dqfn"),
    _K("etaslow", "set", _F, 0.0, "hydro", "d(eta/s)/dT below etast (etaskind 02)", unit="GeV^-1", low=-100.0,
       high=100.0, extension=True, routine="dqfn"),
    _K("etascrv", "set", _F, 0.0, "hydro", "the curvature exponent of etaskind 01", low=-10.0, high=10.0,
       extension=True, routine="dqfn"),
    _K("etast", "set", _F, 0.154, "hydro", "the temperature of the minimum (01) or kink (02) of eta/s", unit="GeV",
       low=0.0, low_open=True, high=1.0, extension=True, routine="dqfn"),
    _K("zetaskind", "set", _C, 0, "hydro", "zeta/s of iviscosity 02, 03 as a function of T (docs/viscous.md)",
       choices=_codes(m00="none", m01="constant zetas", m02="Gaussian peak zetas exp(-(T - zetatp)^2/(2 zetaw^2))",
                      m03="Duke/Bernhard Lorentzian zetas/(1 + ((T - zetatp)/zetaw)^2)",
                      m04="JETSCAPE asymmetric Lorentzian (width zetaw (1 + zetalam sign(T - zetatp)))",
                      m05="the user's zeta_over_s(T) of usertransport"),
       extension=True, routine="dqfn"),
    _K("zetas", "set", _F, 0.0, "hydro", "zeta/s: the constant or the peak value", low=0.0, high=10.0,
       extension=True, routine="dqfn"),
    _K("zetatp", "set", _F, 0.160, "hydro", "the temperature of the zeta/s peak", unit="GeV", low=0.0,
       low_open=True, high=1.0, extension=True, routine="dqfn"),
    _K("zetaw", "set", _F, 0.02, "hydro", "the width of the zeta/s peak", unit="GeV", low=0.0, low_open=True,
       high=1.0, extension=True, routine="dqfn"),
    _K("zetalam", "set", _F, 0.0, "hydro", "the asymmetry of zetaskind 04", low=-0.99, high=0.99, extension=True,
       routine="dqfn"),
    _K("usertransport", "set", Kind.OBJECT, None, "hydro", "the eta/s and zeta/s of etaskind 03, zetaskind 05: an "
       "object with eta_over_s(T), zeta_over_s(T) on numpy arrays of T [GeV], imported from module:attribute",
       extension=True, routine="dqfn"),
    _K("iviscset", "set", _C, 0, "hydro", "the second-order coefficients of the relaxation equations",
       choices=_codes(m00="Israel-Stewart as MUSIC's default: delta_pipi = 4/3 tau_pi, delta_PiPi = 2/3 tau_Pi, "
                      "no other second-order term", m01="DNMR 14-moment: also tau_pipi = 10/7 tau_pi, phi7 = "
                      "9/(70 P), lambda_piPi = 6/5 tau_pi, lambda_Pipi = 8/5 (1/3 - c_s^2) tau_Pi"),
       extension=True, routine="dqfn"),
    _K("bpi", "set", _F, 5.0, "hydro", "b_pi: tau_pi = bpi eta/(e + P)", low=0.0, low_open=True, high=100.0,
       extension=True, routine="dqfn"),
    _K("bbulk", "set", _F, 14.55, "hydro", "tau_Pi = zeta/(bbulk (1/3 - c_s^2)^2 (e + P)) (MUSIC's form)", low=0.0,
       low_open=True, high=1000.0, extension=True, routine="dqfn"),
    _K("taurmin", "set", _F, 2.0, "hydro", "the relaxation times tau_pi, tau_Pi are at least taurmin dtau (MUSIC: "
       "3 dtau); 0: exact, the step shortened to half the shortest instead", low=0.0, high=100.0, extension=True,
       routine="dqfn"),
    _K("visinit", "set", _C, 0, "hydro", "the viscous stresses at tau0",
       choices=_codes(m00="zero", m01="Navier-Stokes: pi = 2 eta sigma, Pi = -zeta theta of the initial flow"),
       extension=True, routine="firststep"),
    _K("viscbound", "set", _F, 1.0, "hydro", "regulation: a stress larger than viscbound sqrt(e^2 + 3 P^2) is "
       "scaled down to it (counted in ztr.data)", low=0.0, low_open=True, high=100.0, extension=True,
       routine="rung"),
    _K("ihydromode", "set", _C, 0, "hydro", "what becomes of frozen-out SPH particles in the EOM",
       choices=_codes(m00="original mode: SPH particles keep interacting after freeze-out, decouple at tempfzout",
                      m01="violent mode: frozen-out SPH particles leave the EOM and keep their velocity"),
       routine="settrinimode, lssf"),
    _K("taumax", "set", _F, 0.0, "hydro", "end the evolution at tau = taumax (0: when no SPH particle is left in the "
       "EOM)", unit="fm/c", low=0.0, extension=True, routine="solvediff"),
    _K("istepmode", "set", _C, 0, "hydro", "time stepper of the EOM",
       choices=_codes(m00="rung: the manual's 2nd-order Adams-Moulton predictor-corrector (Heun)",
                      m01="RK2, the midpoint method", m02="RK4, classical fourth order"),
       extension=True, routine="rung"),
    _K("tempfinal", "set", _F, 0.090, "hydro", "lowest temperature the fluid can reach; colder SPH particles are "
       "removed from the EOM", unit="GeV", low=0.0, low_open=True, routine="solvediff, settempsph"),
    _K("sphsplit", "switch", _S, False, "hydro", "SPH particle splitting (dectrl/decay) where too few neighbours "
       "surround a particle", routine="dectrl, decay"),
    _K("itrobmode", "set", _C, 0, "hydro", "level of output on the evolution of the system (trobsrv)",
       choices=_codes(m00="no output", m01="standard output at tau = 1, 3, 5, 10 on the x and y axes",
                      m02="standard output at tau = 1, 2, 3, ... on the x and y axes",
                      m08="massless pion gas: output and raw output on the transverse plane (ibugflg 08)",
                      m09="output at tau = 1, 4, 7, 10, raw output along x, y and r (ibugflg 09)",
                      m12="output at tau = 1, 3, 5, 10 on the transverse plane (ibugflg 12)",
                      m13="output at tau = 1, 2, 3, ... on the x and y axes and raw output of each SPH particle "
                          "(ibugflg 13)",
                      m14="output at tau = 1, 2, 3, ... on the transverse plane",
                      m15="massless pion gas output (ibugflg 15)"), routine="trobsrv"),
    # --- freeze-out ---------------------------------------------------------------------------------------
    _K("freezeout", "switch", _S, True, "freezeout", "run the freeze-out process, or skip it", routine="lssf"),
    _K("tempfzout", "set", _F, 0.135, "freezeout", "temperature of thermal freeze-out (may be overridden by ibugflg)",
       unit="GeV", low=0.0, low_open=True, routine="lssf, settempsph"),
    _K("tempqmout", "set", _F, 0.145, "freezeout", "temperature of chemical freeze-out", unit="GeV", low=0.0,
       low_open=True, routine="checkxn, settempsph"),
    _K("emcontinua", "switch", _S, False, "freezeout", "continuous emission instead of the sharp thermal "
       "(Cooper-Frye) freeze-out", routine="checkce, probce"),
    _K("kappa", "set", _F, 0.30, "freezeout", "how easily a particle escapes from the fluid in continuous emission, "
       "Eq. (123) of Braz. J. Phys. 35 (2005) 24", unit="fm^2", low=0.0, low_open=True, routine="setkappa, probce"),
    _K("idecomode", "set", _C, 1, "freezeout", "how hadrons are emitted in continuous emission",
       choices=_codes(m01="isotropic original formulae, Eq. (111)",
                      m02="anisotropic momentum-dependent formulae, f_free = C P/(1-P) f_int"),
       routine="probce, evgen"),
    _K("quimfz", "switch", _S, True, "freezeout", "chemical freeze-out, in the scenario iquimmode selects",
       routine="checkxn, recordxn"),
    _K("iquimmode", "set", _C, 6, "freezeout", "chemical freeze-out scenario",
       choices=_codes(m01="chemical and thermal freeze-out of hyperons at the hadron phase boundary",
                      m02="chemical and thermal freeze-out of hyperons at the QGP phase boundary",
                      m03="chemical and thermal freeze-out of hyperons at tempqmout",
                      m04="chemical freeze-out of hyperons at tempqmout, thermal at tempfzout",
                      m05="scenario specifically for the Omega: its yield fixed at tempqmout, thermal at tempfzout",
                      m06="as 04, for all particles (partial chemical equilibrium)"), routine="checkxn, setevg"),
    _K("fzout", "fname", _P, None, "freezeout", "the freeze-out table file (SPH degrees of freedom) that "
       "'read fzoutTable' reads or 'write fzoutTable' writes"),
    _K("fzoutTable", "read", _G, False, "freezeout", "read the freeze-out surface from the fzout file and skip the "
       "hydrodynamic evolution"),
    _K("fzoutTable", "write", _G, False, "freezeout", "write the freeze-out surface to the fzout file"),
    _K("tftable", "fname", _P, None, "freezeout", "the table of freeze-out temperatures against the impact "
       "parameter that ibugflg 20/21 interpolate (settempsphdenovo): lines 'b[fm] tempfzout[GeV] tempqmout[GeV]', "
       "b ascending; without it the option file's tempfzout and tempqmout hold at every b", extension=True,
       routine="settempsphdenovo"),
    # --- hadron emission and output -----------------------------------------------------------------------
    _K("xell", "switch", _S, False, "emission", "write the list of emitted hadrons, in the format ifzlistfmt selects",
       routine="xellwrite"),
    _K("ifzlistfmt", "set", _C, 1, "emission", "particle-id convention and layout of the hadron list",
       choices=_codes(m01="spherio particle table convention", m02="NEXUS/EPOS ids and list layout",
                      m03="THERMINATOR/SHARE ids and layout", m04="ROOT TTree",
                      m05="OSCAR2013 particle list, which SMASH's list modus reads as afterburner input (extension)"),
       routine="xellwrite"),
    _K("idecaymode", "set", _C, 1, "emission", "which hadrons the outputs hold",
       choices=_codes(m00="primordial: the hadrons of the freeze-out surface, resonances undecayed",
                      m01="final: after the resonance decays, stable hadrons only",
                      m02="both: every hadron, primordial and decay products, with parent links"),
       extension=True, routine="evgen"),
    _K("ywindow", "set", _F, 1.0, "emission", "half-width in rapidity of the window in which hadrons are sampled "
       "from a boost-invariant (2+1D) surface: |y| < ywindow", low=0.0, low_open=True, high=20.0, extension=True,
       routine="evgen"),
    _K("bulkdf", "set", _C, 1, "emission", "the bulk viscous correction of the hadrons from a surface with a bulk "
       "pressure (zeta/s > 0; docs/viscous.md)",
       choices=_codes(m01="14-moment delta f, its coefficients from spherio's hadron gas at each element (iSS's "
                      "form)", m02="momentum rescaling p -> lambda p with the density factor z (frzout's form)"),
       extension=True, routine="setevg, evgen"),
    _K("widths", "switch", _S, False, "emission", "resonance yields averaged over their Breit-Wigner mass "
       "distributions (frzout's, cut at the decay threshold and 4 widths) instead of their pole masses; evgen draws "
       "the masses from the same distribution either way; the chemical freeze-out and the hadron phase of ieos "
       "01/02 use the same gas (docs/emission.md)", extension=True, routine="setevg"),
    # --- HBT ----------------------------------------------------------------------------------------------
    _K("hadrons", "fname", _P, None, "emission", "the hadron table of the emission and the decays instead of "
       "spherio's packaged one (pdg-urqmd_v3.3+.dat): a file in the same format (MUSIC's and iSS's), or SMASH's "
       "hadron list, its input folder or its particles.txt with decaymodes.txt beside it, so that a hydro + SMASH "
       "hybrid samples the species, masses, widths and decays SMASH propagates (docs/emission.md, Hadron table); "
       "the EOS keeps spherio's hadron gas", extension=True, routine="pdtable"),
    _K("ihbt", "switch", _S, False, "hbt", "compute HBT radii from the freeze-out surface (evgen is skipped)",
       routine="evghbt, corr"),
)

STATEMENTS: tuple[str, ...] = ("set", "switch", "fname", "#define", "read", "write", "skip", "input")
"""The statements of the option language; ``input`` (include another option file) is an extension."""

BY_STATEMENT: Mapping[str, Mapping[str, Keyword]] = MappingProxyType({
    stmt: MappingProxyType({k.name: k for k in TABLE if k.statement == stmt})
    for stmt in ("set", "switch", "fname", "read", "write", "skip")
})
BY_FIELD: Mapping[str, Keyword] = MappingProxyType({k.field: k for k in TABLE})


def lookup(statement: str, name: str) -> Keyword | None:
    """The keyword a statement names, or None."""
    return BY_STATEMENT.get(statement, {}).get(name)
