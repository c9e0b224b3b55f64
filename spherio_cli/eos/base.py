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
from typing import ClassVar

import numpy as np

from .kernel import (
    BAG,
    HADRONIC,
    MASSLESS,
    MIXED,
    NO_TABLE,
    OUT_OF_RANGE,
    PHASES,
    QGP,
    TABLE,
    ArrayLike,
    Kernel,
    State,
    as_array,
)
from .lookup import state_from

__all__ = ["BAG", "EOS", "HADRONIC", "MASSLESS", "MIXED", "NO_TABLE", "OUT_OF_RANGE", "PHASES", "QGP", "TABLE",
           "ArrayLike", "Kernel", "State", "as_array", "register"]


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
        return state_from(self.kernel(), s, nB, by_entropy=True)

    def at_e(self, e: ArrayLike, nB: ArrayLike = 0.0) -> State:
        """The state at energy density e [GeV/fm^3] and baryon density n_B [fm^-3] (the @njit lookup)."""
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
