"""The equation-of-state protocol (eosph(), phsjdg1(), phsjdg2() of SPheRIO) and the registry by ieos number.

Every EOS answers three questions, on numpy arrays of any (broadcast) shape:

* :meth:`EOS.at_T` -- the grand-canonical state at temperature T and chemical potentials (mu_B, mu_S);
* :meth:`EOS.at_s` -- the entropy representation the SPH needs: the state at entropy density s and baryon density
  n_B (eosph() with gf = 2), through the mixed phase of a first-order transition;
* :meth:`EOS.at_e` -- the same from the energy density e (eosph() with gf = 1; the initial conditions give e).

The hydro calls the same lookups inside its @njit kernels through :meth:`EOS.kernel` (see ``lookup.py``).
The phase of a state (phsjdg1/phsjdg2) is :data:`HADRONIC`, :data:`MIXED` or :data:`QGP`; a state outside the
EOS's domain (s < 0, NaN) is :data:`OUT_OF_RANGE`, with zeros in its other fields rather than NaN.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar, NamedTuple

import numpy as np

HADRONIC, MIXED, QGP, OUT_OF_RANGE = 0, 1, 2, -1
PHASES = {HADRONIC: "hadronic", MIXED: "mixed", QGP: "QGP", OUT_OF_RANGE: "out of range"}

ArrayLike = Any

MASSLESS, BAG, TABLE = 1, 2, 3
"""Kinds of :class:`Kernel`. MASSLESS: par = [A], P = A T^4. BAG: par = [A_H, A_Q, B, T_c], P_Q = A_Q T^4 - B.
TABLE: a grid in (ln s, n_B/s), see ``table.py``."""

NO_TABLE = np.zeros((0, 0, 0))


class Kernel(NamedTuple):
    """What the @njit lookups of ``lookup.py`` need: ``kind``, ``par`` (a float64 array, meaning per kind) and
    ``table`` (a float64 array (channels, n_r, n_x) for TABLE kernels, empty otherwise).

    Coefficients are in spherio units: A [GeV/fm^3/GeV^4] so that P [GeV/fm^3] = A T^4 with T in GeV.
    """

    kind: int
    par: np.ndarray
    table: np.ndarray = NO_TABLE


@dataclass(frozen=True)
class State:
    """A thermodynamic state, each field an array of the same shape.

    T, muB, muS [GeV]; e, P [GeV/fm^3]; s, nB, nS [fm^-3]; cs2 = dP/de at fixed s/n_B (dimensionless);
    phase: HADRONIC, MIXED, QGP or OUT_OF_RANGE (int8).
    """

    T: np.ndarray
    muB: np.ndarray
    muS: np.ndarray
    e: np.ndarray
    P: np.ndarray
    s: np.ndarray
    nB: np.ndarray
    nS: np.ndarray
    cs2: np.ndarray
    phase: np.ndarray


class EOS(ABC):
    """An equation of state selected by ``set ieos N``. Subclasses register with :func:`register`."""

    ieos: ClassVar[int]
    title: ClassVar[str]
    has_baryon: ClassVar[bool] = False  # False: n_B is carried by the hydro but does not change the state
    lookup_rtol: ClassVar[float] = 1e-12  # how closely at_s/at_e reproduce the exact EOS (closed forms: round-off)
    cs2_atol: ClassVar[float] = 0.0  # how far the lookups' c_s^2 may be from their own dP/de (tables: grid error)
    # the relative round-off of at_T's P (closed forms and their tables: a few ulp; an iterated P: its tolerance)
    pressure_rtol: ClassVar[float] = 1e-15

    @abstractmethod
    def at_T(self, T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0) -> State:
        """The grand-canonical state of the stable phase at (T, mu_B, mu_S)."""

    def at_s(self, s: ArrayLike, nB: ArrayLike = 0.0) -> State:
        """The state at entropy density s [fm^-3] and baryon density n_B [fm^-3] (the @njit lookup)."""
        from .lookup import state_from

        return state_from(self.kernel(), s, nB, by_entropy=True)

    def at_e(self, e: ArrayLike, nB: ArrayLike = 0.0) -> State:
        """The state at energy density e [GeV/fm^3] and baryon density n_B [fm^-3] (the @njit lookup)."""
        from .lookup import state_from

        return state_from(self.kernel(), e, nB, by_entropy=False)

    @abstractmethod
    def kernel(self) -> Kernel:
        """The data the @njit lookups of ``lookup.py`` need."""

    def s_range(self) -> tuple[float, float]:
        """The entropy densities [fm^-3] the lookups cover (at n_B = 0): a table's ends, else (0, inf); outside,
        the lookups answer with the phase OUT_OF_RANGE."""
        k = self.kernel()
        if k.kind != TABLE:
            return 0.0, float("inf")
        x0, dx = float(k.par[0]), float(k.par[1])
        return float(np.exp(x0)), float(np.exp(x0 + dx * (k.table.shape[2] - 1)))

    def checks(self) -> list[str]:
        """Lines for ztr.data when the EOS is loaded (loadeos): its parameters and derived landmarks."""
        return [f"ieos {self.ieos:02d}: {self.title}"]


REGISTRY: dict[int, Callable[..., EOS]] = {}
"""ieos number -> a factory taking the EOS block of the configuration (keyword values) and returning an EOS."""


def register(*numbers: int) -> Callable[[Callable[..., EOS]], Callable[..., EOS]]:
    """Class or factory decorator: ``@register(3, 0)`` makes it the EOS of ``set ieos 03`` and ``00``."""

    def add(factory: Callable[..., EOS]) -> Callable[..., EOS]:
        for n in numbers:
            if n in REGISTRY:
                raise ValueError(f"ieos {n:02d} registered twice")
            REGISTRY[n] = factory
        return factory

    return add


def as_array(x: ArrayLike) -> np.ndarray:
    return np.asarray(x, dtype=np.float64)
