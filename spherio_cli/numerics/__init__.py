"""Physics-agnostic numerical kernels (@njit, arrays and scalars only; no Config, logging or I/O inside).

- ``kernel``: krln(), the cubic-spline SPH kernel W(r; h) and its gradient, isotropic in 1, 2, 3 dimensions and
  factorised W_2D(|r_perp|; hxy) W_1D(|d eta|; het) for the 3+1D (tau, x, y, eta) geometry (PHYSICS.md 1.1).
- ``linklist``: mklt() / prcn(), the cell list (SPheRIO's link list): particles sorted by cell, each cell knowing
  the contiguous ranges of sorted particles in its neighbour cells; and the brute-force O(N^2) reference.
- ``sph``: the SPH sums over neighbours, sum_b m_b W_ab (the reference density sigma*, PHYSICS.md 1.2) and
  sum_b m_b f_b grad_a W_ab (the shape of the pressure-gradient sum, PHYSICS.md 1.5), parallel over particles.

The modules import numba; import them where they are used (``from spherio_cli.numerics import sph``), not here.
"""
