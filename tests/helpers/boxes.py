"""Uniform boxes of fluid at rest as initial conditions (icomode 01, handed to ``spherio_cli.run``), for the tests that
follow a box through the whole pipeline to its hadrons."""

from __future__ import annotations

import numpy as np

from spherio_cli.ic import ICGrid


def box(e0: float, nb: float = 0.0, n: int = 16, half: float = 4.0) -> ICGrid:
    """A uniform box [-half, half]^2 (n x n sites, boost invariant) at rest at tau0 = 1 fm: e0 [GeV/fm^3], net u and
    d quark densities 1.5 nb each (n_B = nb [fm^-3]), no net s."""
    f = np.zeros((3, n, n, 1))
    f[0] = f[1] = 1.5 * nb
    return ICGrid(e=np.full((n, n, 1), e0), v=np.zeros((3, n, n, 1)), f=f, tau0=1.0, xmin=-half, xmax=half,
                  ymin=-half, ymax=half, zmin=0, zmax=0)
