"""The hydrodynamic evolution (SPheRIO's solvediff block): ideal entropy-SPH equations of motion and time stepping.

- ``eom``: the right-hand side of the ideal 2+1D (boost-invariant) entropy-SPH equations, PHYSICS.md 1.3(b).
- ``solvediff``: the time loop (RK2 midpoint, Heun, RK4; PHYSICS.md 1.7) from an :class:`SPHState` to tau_end.

The modules import numba through ``numerics.sph``; import them where they are used.
"""
