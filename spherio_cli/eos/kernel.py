"""What the @njit EOS lookups work on (a leaf of the eos block, below ``base`` and ``lookup``): the phase codes,
the kinds of :class:`Kernel`, the :class:`State` a lookup returns, and :func:`as_array`."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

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


def as_array(x: ArrayLike) -> np.ndarray:
    return np.asarray(x, dtype=np.float64)
