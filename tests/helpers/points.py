"""Particle positions for the neighbour search and the SPH sums (uniform, clustered, far-outlying) in 1, 2 and 3
dimensions, and the smoothing lengths HXY (transverse) and HET (eta) they are scaled by."""

from __future__ import annotations

import numpy as np

HXY, HET = 0.3, 0.15


def embed(points: np.ndarray, dim: int, rng: np.random.Generator) -> np.ndarray:
    """(N, 3) positions from the first dim columns of points; the unused columns get junk the geometry ignores."""
    pos = rng.normal(0.0, 50.0, (points.shape[0], 3))
    pos[:, :dim] = points[:, :dim]
    return np.ascontiguousarray(pos)


def scale(dim: int) -> np.ndarray:
    return np.array([HXY, HXY, HET])


def uniform(rng: np.random.Generator, dim: int, n: int = 700) -> np.ndarray:
    return embed(rng.uniform(-8.0, 8.0, (n, 3)) * scale(dim), dim, rng)


def clustered(rng: np.random.Generator, dim: int) -> np.ndarray:
    """Tight clumps (widths 0.02 h to 3 h, some on top of each other) over a sparse background."""
    parts = [rng.uniform(-10.0, 10.0, (150, 3))]
    for width, count in ((0.02, 120), (0.3, 150), (1.0, 150), (3.0, 100)):
        centre = rng.uniform(-4.0, 4.0, 3)
        parts.append(centre + rng.normal(0.0, width, (count, 3)))
    parts.append(np.repeat(parts[1][:5], 3, axis=0))  # coincident particles
    return embed(np.concatenate(parts) * scale(dim), dim, rng)


def outliers(rng: np.random.Generator, dim: int) -> np.ndarray:
    """A bulk plus particles far outside it, in pairs (so that they have neighbours), up to 1e12 fm away."""
    bulk = rng.uniform(-5.0, 5.0, (400, 3)) * scale(dim)
    far = []
    for d in (1e2, 1e4, -3e5, 1e8, -1e12):
        p = np.full(3, d) * rng.uniform(0.5, 1.0, 3)
        far += [p, p + 0.5 * scale(dim) * rng.uniform(-1, 1, 3)]
    return embed(np.concatenate([bulk, np.array(far)]), dim, rng)
