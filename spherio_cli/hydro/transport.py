"""Transport coefficients of the viscous EOM (``iviscosity 02``, ``03``; PHYSICS-viscous V1, V5).

eta/s and zeta/s as functions of T, and the second-order coefficients of the relaxation equations

    tau_Pi D Pi + Pi = -zeta theta - delta_PiPi Pi theta + lambda_Pipi pi:sigma
    tau_pi <D pi> + pi = 2 eta sigma - delta_pipi pi theta - tau_pipi pi.sigma + phi7 pi.pi + lambda_piPi Pi sigma

from the local T, s, w = e + P, P and c_s^2. :class:`Transport` is what the option file asks for;
``Transport.par`` packs it into one float64 array for the compiled kernels, and :func:`coefficients` (``@njit``)
evaluates it per particle.

eta/s (``etaskind``):

- 00 constant ``etas``;
- 01 Duke/Bernhard (MUSIC mode 2): etas + etaslope (T - etast) (T/etast)^etascrv above etast, etas below;
- 02 JETSCAPE kinked (MUSIC mode 3): etas + etaslow (T - etast) below the kink etast, etas + etaslope (T - etast)
  above, floored at 1e-6;
- 03 the user's ``eta_over_s(T)`` of ``usertransport`` (below).

zeta/s (``zetaskind``):

- 00 none; 01 constant ``zetas``;
- 02 a Gaussian peak zetas exp(-(T - zetatp)^2/(2 zetaw^2)) (the peak at T_c of v-USPhydro's bulk runs);
- 03 Duke/Bernhard Lorentzian zetas/(1 + ((T - zetatp)/zetaw)^2);
- 04 JETSCAPE asymmetric Lorentzian zetas/(1 + ((T - zetatp)/(zetaw (1 + zetalam sign(T - zetatp))))^2);
- 05 the user's ``zeta_over_s(T)`` of ``usertransport``.

A user module (``set usertransport module:attribute``, found as ``usereos`` is: next to the option file, then on
the Python path; a class or function is called without arguments) provides ``eta_over_s(T)`` and/or
``zeta_over_s(T)`` on numpy arrays of T [GeV]. spherio tabulates them on T_TABLE (5 MeV to 1 GeV, every MeV) and the
kernels interpolate linearly (clamped outside), after checking that they return finite values >= 0 of the right
shape and that the table reproduces the function half-way between its points to 1e-4 (absolute; eta/s is
dimensionless). A failure stops the run at the ``usertransport`` statement (exit status 2).

Relaxation times: tau_pi = bpi eta/w (b_pi = 5 for the 14-moment massless gas); tau_Pi = zeta/(bbulk
(1/3 - c_s^2)^2 w), MUSIC's default form with bbulk = 14.55 (tau_Pi = 1e10 fm, a frozen Pi, where 1/3 - c_s^2 <
1e-6: the conformal limit, CCAKE's choice). Both are floored at ``taurmin`` dtau (default 2 dtau; MUSIC floors
them at 3 dtau): a relaxation time shorter than the step, where the viscosity is small (zeta/s in the tails of its
peak, where tau_Pi ~ zeta -> 0) or the stress near its Navier-Stokes value, would otherwise shorten the step of every
particle (the explicit steppers need dtau < 2 tau_R); ``taurmin 0`` keeps the relaxation times exact and shortens
the step to half the shortest gamma tau_R instead.

Second-order sets (``iviscset``):

- 00 Israel-Stewart as MUSIC runs by default: delta_pipi = (4/3) tau_pi, delta_PiPi = (2/3) tau_Pi, and
  tau_pipi = phi7 = lambda_piPi = lambda_Pipi = 0;
- 01 DNMR 14-moment (massless Boltzmann gas): additionally tau_pipi = (10/7) tau_pi, phi7 = 9/(70 P),
  lambda_piPi = (6/5) tau_pi, lambda_Pipi = (8/5)(1/3 - c_s^2) tau_Pi.

Units: T [GeV]; eta, zeta [GeV/fm^2] = (eta/s) s hbar c with s in fm^-3 (eta/s is dimensionless where hbar = 1);
relaxation times [fm/c] from eta/w [GeV fm^-2 / (GeV fm^-3)] = fm; phi7 [fm^3/GeV].
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..options.config import Config
from ..units import HBARC

ETA_KINDS = {0: "constant", 1: "Duke/Bernhard", 2: "JETSCAPE kinked", 3: "user"}
ZETA_KINDS = {0: "none", 1: "constant", 2: "Gaussian peak", 3: "Duke/Bernhard Lorentzian",
              4: "JETSCAPE asymmetric Lorentzian", 5: "user"}
ETA_USER, ZETA_USER = 3, 5
T_TABLE = np.linspace(0.005, 1.0, 996)
"""The temperatures [GeV] of the user's eta/s, zeta/s tables (every MeV)."""
NT = T_TABLE.size
TABLE_ATOL = 1e-4
SETS = {0: "Israel-Stewart (MUSIC's default)", 1: "DNMR 14-moment"}

# the layout of Transport.par
(P_ETAKIND, P_ETAS, P_ETASLOPE, P_ETASLOW, P_ETASCRV, P_ETAST, P_ZETAKIND, P_ZETAS, P_ZETATP, P_ZETAW, P_ZETALAM,
 P_SET, P_BPI, P_BBULK, P_SHEAR, P_TAUMIN) = range(16)
P_TABLE = 16  # then the user's eta/s and zeta/s on T_TABLE (NT values each)
N_PAR = P_TABLE + 2 * NT


@dataclass(frozen=True)
class Transport:
    """The viscous transport of one run (module docstring). ``shear``: False for ``iviscosity 02`` (bulk only)."""

    etaskind: int = 0
    etas: float = 0.08
    etaslope: float = 0.0
    etaslow: float = 0.0
    etascrv: float = 0.0
    etast: float = 0.154
    zetaskind: int = 0
    zetas: float = 0.0
    zetatp: float = 0.160
    zetaw: float = 0.02
    zetalam: float = 0.0
    iviscset: int = 0
    bpi: float = 5.0
    bbulk: float = 14.55
    shear: bool = True
    taumin: float = 0.0
    eta_table: np.ndarray | None = field(default=None, compare=False)  # the user's eta/s on T_TABLE (etaskind 03)
    zeta_table: np.ndarray | None = field(default=None, compare=False)  # the user's zeta/s on T_TABLE (zetaskind 05)

    def __post_init__(self) -> None:
        if self.etaskind not in ETA_KINDS or self.zetaskind not in ZETA_KINDS or self.iviscset not in SETS:
            raise ValueError(f"Transport: etaskind {self.etaskind}, zetaskind {self.zetaskind}, iviscset "
                             f"{self.iviscset}; expected one of {tuple(ETA_KINDS)}, {tuple(ZETA_KINDS)}, {tuple(SETS)}")
        for kind, user, table, name in ((self.etaskind, ETA_USER, self.eta_table, "eta"),
                                        (self.zetaskind, ZETA_USER, self.zeta_table, "zeta")):
            if kind == user and (table is None or np.shape(table) != (NT,)):
                raise ValueError(f"Transport: {name}kind {user} needs {name}_table on T_TABLE ({NT} values)")

    @classmethod
    def from_config(cls, config: Config) -> Transport:
        h = config.hydro
        eta_table = zeta_table = None
        if int(h.etaskind) == ETA_USER or int(h.zetaskind) == ZETA_USER:
            eta_table, zeta_table = user_tables(config)
        return cls(int(h.etaskind), float(h.etas), float(h.etaslope), float(h.etaslow), float(h.etascrv),
                   float(h.etast), int(h.zetaskind), float(h.zetas), float(h.zetatp), float(h.zetaw),
                   float(h.zetalam), int(h.iviscset), float(h.bpi), float(h.bbulk), int(h.iviscosity) == 3,
                   float(h.taurmin) * float(h.dtau), eta_table, zeta_table)

    @property
    def par(self) -> np.ndarray:
        out = np.zeros(N_PAR)
        if self.eta_table is not None:
            out[P_TABLE:P_TABLE + NT] = self.eta_table
        if self.zeta_table is not None:
            out[P_TABLE + NT:] = self.zeta_table
        out[:P_TABLE] = (self.etaskind, self.etas, self.etaslope, self.etaslow, self.etascrv, self.etast,
                         self.zetaskind, self.zetas, self.zetatp, self.zetaw, self.zetalam, self.iviscset, self.bpi,
                         self.bbulk, 1.0 if self.shear else 0.0, self.taumin)
        return out

    def describe(self) -> str:
        eta = "no shear" if not self.shear else f"eta/s {ETA_KINDS[self.etaskind]} ({self.etas:g} ...)"
        return (f"{eta}; zeta/s {ZETA_KINDS[self.zetaskind]} ({self.zetas:g}); {SETS[self.iviscset]}, b_pi "
                f"{self.bpi:g}, tau_Pi = zeta/({self.bbulk:g} (1/3 - c_s^2)^2 w)"
                + (f", relaxation times >= {self.taumin:g} fm" if self.taumin > 0.0 else ""))


def user_tables(config: Config) -> tuple[np.ndarray | None, np.ndarray | None]:
    """The user's eta/s and zeta/s on T_TABLE (module docstring) for etaskind 03, zetaskind 05; a UserError at the
    ``usertransport`` statement when the module or its values fail."""
    from pathlib import Path

    from ..eos.user import guard, load_object
    from ..errors import Position, UserError

    setting = config.settings["usertransport"]
    where = setting.where or Position(str(config.source))
    spec = config.hydro.usertransport
    if spec is None:
        raise UserError(where, "etaskind 03 and zetaskind 05 need the user's transport coefficients",
                        "'set usertransport module:attribute' (docs/viscous.md)")
    source = where.file if not where.file.startswith("<") else str(config.source)
    folder = Path(source).parent if not source.startswith("<") else Path.cwd()
    obj = load_object(str(spec), where, folder)
    if isinstance(obj, type) or (callable(obj) and not (hasattr(obj, "eta_over_s") or hasattr(obj, "zeta_over_s"))):
        obj = guard(where, f"calling '{spec}' failed", "a class or function that takes no arguments", obj)
    mid = 0.5 * (T_TABLE[1:] + T_TABLE[:-1])

    def table(name: str, wanted: bool) -> np.ndarray | None:
        if not wanted:
            return None
        fn = getattr(obj, name, None)
        if not callable(fn):
            raise UserError(where, f"'{spec}' has no {name}(T)", f"an object with {name}(T) on numpy arrays of T [GeV]")
        values = []

        def evaluate(grid: np.ndarray) -> np.ndarray:
            return np.asarray(fn(grid.copy()), dtype=float)

        for grid in (T_TABLE, mid):
            got = guard(where, f"{spec}.{name}(T) failed", "a function of numpy arrays of T [GeV]",
                         functools.partial(evaluate, grid))
            if got.shape != grid.shape or not np.all(np.isfinite(got)) or np.any(got < 0):
                what = f"shape {got.shape}" if got.shape != grid.shape else "values < 0 or not finite"
                raise UserError(where, f"{spec}.{name}(T) on {grid.size} temperatures gave {what}",
                                "finite values >= 0, one per temperature")
            values.append(got)
        off = float(np.max(np.abs(0.5 * (values[0][1:] + values[0][:-1]) - values[1])))
        if off > TABLE_ATOL:
            raise UserError(where, f"{spec}.{name}(T) is not reproduced by its table (off by {off:.1e} half-way "
                            f"between the MeV points)", f"a function smooth on the scale of 1 MeV (to {TABLE_ATOL:g})")
        return values[0]

    h = config.hydro
    return table("eta_over_s", int(h.etaskind) == ETA_USER), table("zeta_over_s", int(h.zetaskind) == ZETA_USER)


@njit(cache=True)
def _table(par: np.ndarray, offset: int, T: float) -> float:
    """Linear interpolation of the user's table at par[offset:offset + NT] on T_TABLE (clamped at its ends)."""
    x = (T - 0.005) / 0.001
    if x <= 0.0:
        return par[offset]
    if x >= NT - 1:
        return par[offset + NT - 1]
    i = int(x)
    f = x - i
    return (1.0 - f) * par[offset + i] + f * par[offset + i + 1]


@njit(cache=True)
def eta_over_s(par: np.ndarray, T: float) -> float:
    """eta/s at T [GeV] (module docstring); 0 without shear."""
    if par[P_SHEAR] == 0.0:
        return 0.0
    kind = int(par[P_ETAKIND])
    base, tk = par[P_ETAS], par[P_ETAST]
    if kind == 0:
        return base
    if kind == 1:
        return base + par[P_ETASLOPE] * (T - tk) * (T / tk) ** par[P_ETASCRV] if T > tk else base
    if kind == ETA_USER:
        return _table(par, P_TABLE, T)
    slope = par[P_ETASLOW] if T < tk else par[P_ETASLOPE]
    return max(base + slope * (T - tk), 1e-6)


@njit(cache=True)
def zeta_over_s(par: np.ndarray, T: float) -> float:
    """zeta/s at T [GeV] (module docstring)."""
    kind = int(par[P_ZETAKIND])
    peak, tp, w = par[P_ZETAS], par[P_ZETATP], par[P_ZETAW]
    if kind == 0:
        return 0.0
    if kind == 1:
        return peak
    if kind == 2:
        return peak * np.exp(-0.5 * ((T - tp) / w) ** 2)
    if kind == 3:
        return peak / (1.0 + ((T - tp) / w) ** 2)
    if kind == ZETA_USER:
        return _table(par, P_TABLE + NT, T)
    width = w * (1.0 + par[P_ZETALAM] * np.sign(T - tp))
    return peak / (1.0 + ((T - tp) / width) ** 2)


@njit(cache=True)
def coefficients(par: np.ndarray, T: float, s: float, w: float, P: float, cs2: float) -> tuple[float, ...]:
    """(eta, tau_pi, delta_pipi, tau_pipi, phi7, lambda_piPi, zeta, tau_Pi, delta_PiPi, lambda_Pipi) at one point:
    T [GeV], s [fm^-3], w = e + P and P [GeV/fm^3], c_s^2. A relaxation time is 1 fm where its viscosity is 0
    (the stress then relaxes to 0 and stays there); both are at least ``taumin`` (the floor of ``taurmin``)."""
    eta = eta_over_s(par, T) * s * HBARC  # eta/s is dimensionless with hbar = 1: eta = (eta/s) s hbar c
    zeta = zeta_over_s(par, T) * s * HBARC
    tau_pi = par[P_BPI] * eta / w if eta > 0.0 else 1.0
    gap = 1.0 / 3.0 - cs2
    if zeta <= 0.0:
        tau_bulk = 1.0
    elif gap < 1e-6:
        tau_bulk = 1e10
    else:
        tau_bulk = zeta / (par[P_BBULK] * gap * gap * w)
    tau_pi = max(tau_pi, par[P_TAUMIN])
    tau_bulk = max(tau_bulk, par[P_TAUMIN])
    dnmr = par[P_SET] == 1.0
    return (eta, tau_pi, 4.0 / 3.0 * tau_pi, 10.0 / 7.0 * tau_pi if dnmr else 0.0,
            9.0 / (70.0 * P) if (dnmr and P > 0.0) else 0.0, 6.0 / 5.0 * tau_pi if dnmr else 0.0,
            zeta, tau_bulk, 2.0 / 3.0 * tau_bulk, 8.0 / 5.0 * gap * tau_bulk if dnmr else 0.0)
