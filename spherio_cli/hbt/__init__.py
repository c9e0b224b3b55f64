"""The HBT block: two-pion (Bose-Einstein) correlations and HBT radii from the freeze-out surface (PHYSICS.md 5).

SPheRIO's HBT block is the subroutines evghbt(), corr(), fndk() and raplist() (the manual's "HBT radius" section;
Eqs. 120 and 122 of hep-ph/0407264). Here:

- :func:`~spherio_cli.hbt.correlation.evghbt` is the driver: surface -> :class:`~spherio_cli.hbt.fit.HBTResult`;
- :func:`~spherio_cli.hbt.correlation.fndk` lays out the pair momenta K (K_T, pair azimuth, pair rapidity) of each
  K_T bin and their weights;
- :func:`~spherio_cli.hbt.correlation.raplist` is the link list in rapidity: for each K, the SPH elements whose fluid
  rapidity is close enough to the pair rapidity to emit there;
- :func:`~spherio_cli.hbt.correlation.corr` sums the emission function over the elements: C2(q, K) on a grid of
  q (out, side, long) in the LCMS, and the source moments;
- :func:`~spherio_cli.hbt.fit.fit_gaussian` fits the Gaussian (lambda, R_out, R_side, R_long, R_os^2).

``docs/hbt.md`` describes the conventions and the decisions.
"""

from .correlation import corr, evghbt, fndk, raplist
from .fit import HBTResult, fit_gaussian

__all__ = ["HBTResult", "corr", "evghbt", "fit_gaussian", "fndk", "raplist"]
