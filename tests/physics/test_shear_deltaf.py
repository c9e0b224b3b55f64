"""The Grad shear delta f of the emission (evgen step e) on a static element (PHYSICS-viscous V4.1, V4.2's set-up):
T = 0.150 GeV, e + P of the massive pion gas 0.076203 GeV/fm^3, pi^xx = -pi^yy = 0.01 GeV/fm^3 (pi/(e + P) = 0.13,
far from small) and 0.002. The sampled pions' momentum anisotropy <px^2 - py^2>/<px^2 + py^2> against the same
ratio of the distribution evgen samples, f0 clip(1 + delta f/f0, 0, 2) with delta f/f0 = (1 + f0) p^i p^j
pi_ij/(2 (e + P) T^2), integrated by quadrature here; within 5 sigma of the batch-to-batch spread. Measured (200
samples of 12 elements of 400 fm^3): 0.4410 +- 0.0027 against 0.4459 at 0.01 (0.4464 +- 0.0010 with ten times
the elements), 0.1493 +- 0.0055 against 0.1553 at 0.002; the share of candidates clipped 16% and 0.6%. The yields
are setevg()'s either way (a traceless stress changes none unless clipped).
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.emission.evgen import STATS, evgen
from spherio_cli.emission.setevg import setevg
from spherio_cli.hadrons.species import load_species
from spherio_cli.state import FreezeoutSurface

T, E, P, M = 0.150, 0.058738, 0.017465, 0.13957


def static(pixx: float, n: int = 12) -> FreezeoutSurface:
    """n static elements of 400 fm^3 each (dSigma = (V, 0, 0, 0)) in 3+1D, at eta_s = 0."""
    pifz = np.zeros((n, 5))
    pifz[:, 0], pifz[:, 2] = pixx, -pixx
    return FreezeoutSurface.of(3, T, xfrs=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)), ufrs=np.zeros((n, 3)),
                               snfz=np.ones(n), ssfz=np.ones(n), edfz=np.full(n, E), prfz=np.full(n, P),
                               tempfz=np.full(n, T), nrfz=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)),
                               sfrs=np.tile([400.0, 0.0, 0.0, 0.0], (n, 1)), pifz=pifz)


def reference(pixx: float) -> float:
    """<px^2 - py^2>/<px^2 + py^2> of Bose pions under f0 clip(1 + delta f/f0, 0, 2), by quadrature (Gauss-Legendre
    in p on [0, 3] GeV and cos theta, uniform in phi)."""
    xp, wp = np.polynomial.legendre.leggauss(200)
    p, wpp = 1.5 * (xp + 1.0), 1.5 * wp
    xc, wc = np.polynomial.legendre.leggauss(64)
    phi = (np.arange(256) + 0.5) * 2.0 * np.pi / 256
    pp, cc, ff = np.meshgrid(p, xc, phi, indexing="ij")
    w = wpp[:, None, None] * wc[None, :, None] * pp**2
    en = np.sqrt(pp**2 + M**2)
    f0 = 1.0 / np.expm1(en / T)
    s2 = 1.0 - cc**2
    px2, py2 = pp**2 * s2 * np.cos(ff) ** 2, pp**2 * s2 * np.sin(ff) ** 2
    df = (1.0 + f0) * pixx * (px2 - py2) / (2.0 * (E + P) * T * T)
    f = f0 * np.clip(1.0 + df, 0.0, 2.0) * w
    return float(np.sum(f * (px2 - py2)) / np.sum(f * (px2 + py2)))


@pytest.mark.parametrize(("pixx", "clipped"), [(0.01, (0.1, 0.25)), (0.002, (0.0, 0.02))])
def test_the_pion_momentum_anisotropy_is_the_clipped_grad_distribution(pixx, clipped):
    species = load_species()
    surface = static(pixx)
    yields = setevg(surface, species)
    assert np.allclose(yields.total, setevg(static(0.0), species).total)  # the yields do not see the stress
    pion = int(np.flatnonzero(np.asarray(species.pdg) == 211)[0])
    rng = np.random.default_rng(11)
    ratios, stats = [], {k: 0 for k in STATS}
    for _ in range(20):  # 20 batches of 10 samples
        px2 = py2 = 0.0
        for _ in range(10):
            got: dict[str, int] = {}
            h = evgen(surface, species, yields, rng, stats=got)
            for k in STATS:
                stats[k] += got[k]
            sel = h.pdg == species.pdg[pion]
            px2 += float(np.sum(h.p[sel, 1] ** 2))
            py2 += float(np.sum(h.p[sel, 2] ** 2))
        ratios.append((px2 - py2) / (px2 + py2))
    mean, err = float(np.mean(ratios)), float(np.std(ratios, ddof=1) / np.sqrt(len(ratios)))
    ref = reference(pixx)
    assert abs(mean - ref) < 5.0 * err, (mean, ref, err)
    assert err < 0.05 * abs(ref)  # the test resolves the anisotropy
    share = stats["deltaf_clipped"] / stats["deltaf_candidates"]
    assert clipped[0] <= share <= clipped[1], share
    assert stats["deltaf_candidates"] >= stats["hadrons"]


def test_an_ideal_surface_draws_no_delta_f():
    """No stress on the surface: step e is skipped, no random number drawn for it (the ideal runs' hadrons are
    what they were)."""
    species = load_species()
    surface = static(0.0)
    got: dict[str, int] = {}
    evgen(surface, species, setevg(surface, species), np.random.default_rng(3), stats=got)
    assert got["deltaf_candidates"] == 0 and got["hadrons"] > 0
