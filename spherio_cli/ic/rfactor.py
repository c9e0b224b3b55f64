"""rfactor() / rfactorset() / rfactorprint(): the longitudinal energy rescaling factor R(eta) of setin().

The manual (section IV): "rfactor() is an energy rescaling factor as a function of spatial coordinate eta. The
function calls one of different implementations rfactor_*() according to the value of index variable irft. When
irft does not match any value in a pre-defined list, an error echos and the program halts." rfactorset() "assign[s]
a correct value to irft according to collision energy, impact parameters, tau0, freeze-out scenarios and ibugflg
... obviously, it didn't work out very well. rfactorset() and rfactor() look fat and they are difficult to
maintain." setin() multiplies the rest-frame energy density of each site by R(eta) (:mod:`.lattice`).

Here the zoo of rfactor_*() routines is a small table, :data:`RFACTORS`: each row names a factor, the conditions
under which rfactorset() picks it by itself (ranges of sqrt(s_NN), of the impact parameter and of tau0, and a set
of ibugflg modes; None means any) and a parametrised function of eta (:data:`FORMS`).

**The manual gives no numbers** for any rfactor_*() (it names one, rfactor_bug20_t1a0_mus_js1(): ibugflg 20, tau0
= 1, the EOS with strangeness, the first STAR centrality window 0-5%, without its values), so the table holds:

* ``unit`` -- rfactor_unit(), R = 1: the default, picked for every collision (the last row, a catch-all).
* ``bug20`` -- the ibugflg 20/21 scenario ("energy rescaling from the centrality", rfactor_bug20_*()): R = 1 too,
  for want of the manual's numbers; rfactorset() picks it for ibugflg 20 and 21 and says so in its note.
* ``plateau_gaussian`` -- R(eta) = norm for |eta| <= eta_flat, norm exp(-(|eta| - eta_flat)^2/(2 sigma_eta^2))
  beyond: a documented parametric form a user selects by name (never picked automatically), e.g. to shape a
  boost-invariant IC into a rapidity plateau. Defaults norm = 1, eta_flat = 2.95, sigma_eta = 0.4 (the MUSIC Au+Au
  200 GeV profile of Schenke, Jeon, Gale, Phys. Rev. C 82 (2010) 014903, the same as :mod:`.glauber`'s
  longitudinal profile); any parameter may be overridden.
* ``gaussian`` -- R(eta) = norm exp(-eta^2/(2 sigma_eta^2)), by name only; defaults norm = 1, sigma_eta = 2.0.

An unknown name or parameter is a ValueError listing the valid ones (the manual's halt).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["FORMS", "RFACTORS", "RFactor", "RFactorRow", "rfactor", "rfactorprint", "rfactorset"]


def _constant(eta: np.ndarray, c: float) -> np.ndarray:
    return np.full(eta.shape, float(c))


def _plateau_gaussian(eta: np.ndarray, norm: float, eta_flat: float, sigma_eta: float) -> np.ndarray:
    d = np.maximum(np.abs(eta) - eta_flat, 0.0)
    return norm * np.exp(-0.5 * (d / sigma_eta) ** 2)


def _gaussian(eta: np.ndarray, norm: float, sigma_eta: float) -> np.ndarray:
    return norm * np.exp(-0.5 * (eta / sigma_eta) ** 2)


def _check_plateau(p: Mapping[str, float]) -> None:
    if not (p["norm"] >= 0.0 and p["eta_flat"] >= 0.0 and p["sigma_eta"] > 0.0):
        raise ValueError(f"plateau_gaussian needs norm >= 0, eta_flat >= 0, sigma_eta > 0, not {dict(p)}")


def _check_gaussian(p: Mapping[str, float]) -> None:
    if not (p["norm"] >= 0.0 and p["sigma_eta"] > 0.0):
        raise ValueError(f"gaussian needs norm >= 0, sigma_eta > 0, not {dict(p)}")


def _check_constant(p: Mapping[str, float]) -> None:
    if not (p["c"] >= 0.0 and math.isfinite(p["c"])):
        raise ValueError(f"constant needs a finite c >= 0, not {p['c']}")


@dataclass(frozen=True)
class _Form:
    function: Callable[..., np.ndarray]
    check: Callable[[Mapping[str, float]], None]
    formula: str


FORMS: Mapping[str, _Form] = MappingProxyType({
    "constant": _Form(_constant, _check_constant, "R = c"),
    "plateau_gaussian": _Form(_plateau_gaussian, _check_plateau,
                              "R = norm exp(-max(|eta| - eta_flat, 0)^2 / (2 sigma_eta^2))"),
    "gaussian": _Form(_gaussian, _check_gaussian, "R = norm exp(-eta^2 / (2 sigma_eta^2))"),
})
"""The parametrised functions of eta a row may use, by name."""


@dataclass(frozen=True)
class RFactorRow:
    """One row of :data:`RFACTORS`: a named factor, when rfactorset() picks it, and its form of eta.

    engy, b, tau0: closed ranges (lo, hi) of sqrt(s_NN) [GeV], the impact parameter [fm] and tau0 [fm/c]; ibugflg:
    the modes it serves; a condition left None holds always, one that is set holds only for a value that is given
    and inside it. auto: whether rfactorset() may pick the row by itself (False: only
    by name). form, params: the entry of :data:`FORMS` and its default parameters. note: said in ztr.data.
    """

    name: str
    form: str
    params: Mapping[str, float]
    engy: tuple[float, float] | None = None
    b: tuple[float, float] | None = None
    tau0: tuple[float, float] | None = None
    ibugflg: frozenset[int] | None = None
    auto: bool = True
    note: str = ""

    def matches(self, engy: float | None, b: float | None, tau0: float | None, ibugflg: int | None) -> bool:
        def inside(r: tuple[float, float] | None, x: float | None) -> bool:
            return r is None or (x is not None and r[0] <= x <= r[1])

        return (self.auto and inside(self.engy, engy) and inside(self.b, b) and inside(self.tau0, tau0)
                and (self.ibugflg is None or (ibugflg is not None and ibugflg in self.ibugflg)))


_NO_NUMBERS = "the manual gives no numbers for its rfactor_*() routines"

RFACTORS: tuple[RFactorRow, ...] = (
    RFactorRow("bug20", "constant", MappingProxyType({"c": 1.0}), ibugflg=frozenset({20, 21}),
               note=f"ibugflg 20/21 asks for a centrality-dependent rfactor (rfactor_bug20_*()); {_NO_NUMBERS}: "
                    "rfactor_unit() (R = 1)"),
    RFactorRow("plateau_gaussian", "plateau_gaussian",
               MappingProxyType({"norm": 1.0, "eta_flat": 2.95, "sigma_eta": 0.4}), auto=False,
               note="plateau with Gaussian tails (Schenke, Jeon, Gale 2010 defaults)"),
    RFactorRow("gaussian", "gaussian", MappingProxyType({"norm": 1.0, "sigma_eta": 2.0}), auto=False,
               note="Gaussian in eta"),
    RFactorRow("unit", "constant", MappingProxyType({"c": 1.0}), note="rfactor_unit() (R = 1)"),
)
"""The rfactor table, searched in order by :func:`rfactorset`; the last row (unit, matching anything) is the
default. A name may appear on several rows (different conditions); by name, the first row of that name is used."""


@dataclass(frozen=True)
class RFactor:
    """A selected rescaling factor: callable, ``R(eta)`` -> array of eta's shape.

    name: its row's name; form: the entry of :data:`FORMS`; params: the parameters in force; note: what
    rfactorset() says about the choice (for ztr.data).
    """

    name: str
    form: str
    params: Mapping[str, float] = field(default_factory=dict)
    note: str = ""

    def __post_init__(self) -> None:
        if self.form not in FORMS:
            raise ValueError(f"unknown rfactor form {self.form!r}; valid: {', '.join(FORMS)}")
        object.__setattr__(self, "params", MappingProxyType({k: float(v) for k, v in self.params.items()}))
        FORMS[self.form].check(self.params)

    def __call__(self, eta: ArrayLike) -> np.ndarray:
        return FORMS[self.form].function(np.asarray(eta, dtype=np.float64), **self.params)

    @property
    def is_unit(self) -> bool:
        """True for R = 1 everywhere."""
        return self.form == "constant" and self.params["c"] == 1.0

    @property
    def label(self) -> str:
        """``name: formula (parameters)``."""
        pars = ", ".join(f"{k} = {v:g}" for k, v in self.params.items())
        return f"{self.name}: {FORMS[self.form].formula} ({pars})"


def _names() -> list[str]:
    return list(dict.fromkeys(r.name for r in RFACTORS))


def rfactorset(name: str | None = None, *, engy: float | None = None, b: float | None = None,
               tau0: float | None = None, ibugflg: int | None = None,
               params: Mapping[str, float] | None = None) -> RFactor:
    """rfactorset(): the rescaling factor for a run.

    By ``name`` (a row of :data:`RFACTORS`; unknown: ValueError listing the valid names), else the first row whose
    conditions hold for sqrt(s_NN) ``engy`` [GeV], impact parameter ``b`` [fm], ``tau0`` [fm/c] and ``ibugflg``
    (see :class:`RFactorRow` for how a condition holds) among the automatic rows (the unit factor, unless a row
    says otherwise).
    ``params`` override the row's parameters by name (an unknown one is a ValueError).
    """
    if name is not None:
        rows = [r for r in RFACTORS if r.name == name]
        if not rows:
            raise ValueError(f"unknown rescaling factor {name!r} (rfactor irft); valid: {', '.join(_names())}")
        row = rows[0]
    else:
        row = next(r for r in RFACTORS if r.matches(engy, b, tau0, ibugflg))
    values = dict(row.params)
    for k, v in (params or {}).items():
        if k not in values:
            raise ValueError(f"rfactor {row.name!r} ({row.form}) has no parameter {k!r}; valid: {', '.join(values)}")
        values[k] = float(v)
    return RFactor(row.name, row.form, values, row.note)


def rfactor(eta: ArrayLike, factor: RFactor | None = None) -> np.ndarray:
    """rfactor(): R(eta) of ``factor`` (None: rfactor_unit(), R = 1)."""
    return (factor or rfactorset("unit"))(eta)


def rfactorprint(factor: RFactor | None = None, eta: ArrayLike | None = None) -> list[str]:
    """rfactorprint(): the factor vs eta as lines for ztr.data (default eta = -6, -5.5, ..., 6)."""
    factor = factor or rfactorset("unit")
    eta = np.linspace(-6.0, 6.0, 25) if eta is None else np.asarray(eta, dtype=np.float64).ravel()
    out = [f"rfactor {factor.label}"]
    if factor.note:
        out.append(f"  {factor.note}")
    out.append(f"  {'eta':>8s} {'R(eta)':>14s}")
    out.extend(f"  {x:8.3f} {r:14.7e}" for x, r in zip(eta, factor(eta), strict=True))
    return out
