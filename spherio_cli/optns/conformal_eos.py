"""An example user EOS for ``set ieos 99`` and ``set usereos conformal_eos:ConformalEOS``.

A conformal gas P = c T^4 with c = pi^2 [2 (N_c^2 - 1) + (7/2) N_c N_f]/90 = 4.63323 for N_c = 3, N_f = 2.5
(the EOS of Gubser-flow tests; T = 153.334 MeV gives e = 1.000 GeV/fm^3). A user EOS provides at_s(s, nB) and,
optionally, at_T(T, muB, muS), title and has_baryon; spherio tabulates at_s for the hydro.
"""

from __future__ import annotations

import numpy as np

from spherio_cli.eos import HADRONIC, State
from spherio_cli.units import HBARC3

C = np.pi**2 * (2 * (3**2 - 1) + 3.5 * 3 * 2.5) / 90


class ConformalEOS:
    title = "conformal gas P = c T^4, c = 4.63323 (N_c = 3, N_f = 2.5)"
    has_baryon = False

    def __init__(self, c: float = C):
        self.a = c / HBARC3  # P [GeV/fm^3] = a T^4 with T in GeV

    def at_T(self, T, muB=0.0, muS=0.0) -> State:
        t = np.asarray(T, dtype=float)
        p = self.a * t**4
        return self._state(t, p)

    def at_s(self, s, nB=0.0) -> State:
        t = np.cbrt(np.asarray(s, dtype=float) / (4 * self.a))
        return self._state(t, self.a * t**4)

    @staticmethod
    def _state(t: np.ndarray, p: np.ndarray) -> State:
        z = np.zeros_like(t)
        return State(T=t, muB=z, muS=z, e=3 * p, P=p, s=4 * p / np.where(t > 0, t, 1.0), nB=z, nS=z,
                     cs2=np.full_like(t, 1 / 3), phase=np.full(t.shape, HADRONIC, dtype=np.int8))
