"""Typed containers passed between the stages (DESIGN.md): struct-of-arrays, float64, indexed by SPH particle.

- ``particles``: the SPH particles, :class:`SPHState` (one instant) and :class:`Particles` (a time level of the
  evolution), the column machinery of :class:`ParticleSet`, and the one table of their names, ``VOCABULARY``;
- ``surface``: the freeze-out surface, :class:`FreezeoutSurface`;
- ``hadrons``: the hadrons of one Monte Carlo freeze-out, :class:`HadronList`.
"""

from .hadrons import HadronList
from .particles import VOCABULARY, Particles, ParticleSet, SPHState, Term, column, datasets, meta, vocabulary_markdown
from .surface import SURFACE_KINDS, XN_SCENARIOS, FreezeoutSurface, inverse_reynolds, shear_tensor

__all__ = [
           "SURFACE_KINDS",
           "VOCABULARY",
           "XN_SCENARIOS",
           "FreezeoutSurface",
           "HadronList",
           "ParticleSet",
           "Particles",
           "SPHState",
           "Term",
           "column",
           "datasets",
           "inverse_reynolds",
           "meta",
           "shear_tensor",
           "vocabulary_markdown",
]
