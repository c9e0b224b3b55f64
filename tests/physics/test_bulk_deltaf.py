"""The bulk viscous correction of the emission (``bulkdf``, spherio_cli/hadrons/bulk.py; PHYSICS-viscous V4.1, V4.2).

- The pion-only gas of V4.2 (three pions of 0.13957 GeV, T = 0.150 GeV): the 14-moment coefficients B = 2.915e5,
  D = -2.338e4, F = 1.862e4 (fm^3/GeV^3, fm^3/GeV^2, fm^3/GeV^3) and the rescaling's lambda = 0.23388, z = 2.6523 at
  Pi = -0.01 and 0.78271, 1.2369 at Pi = -0.001 GeV/fm^3, to V4.2's digits.
- spherio's hadron gas: with the coefficients the code finds, delta n, delta e and the pressure change integrated by
  scipy quad over every hadron of the table are 0, 0 and Pi (an independent quadrature of the conditions).
- In the hadrons: a static element with Pi = -0.003 GeV/fm^3 (-4% of P): per stable species (pi+, K+, p) the number
  and the mean energy of the sampled hadrons against the distribution each method defines, integrated by quad here
  (14-moment: the number V (n + delta n), the shape f0 clip(1 + delta f/f0, 0, 2); rescaling: V z n, the momenta
  lambda p of f0), within 5 sigma of the sample. The bulk effect on each mean energy is several sigma of the sample
  (the test resolves it).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy import integrate

from spherio_cli.emission.evgen import evgen
from spherio_cli.emission.setevg import setevg
from spherio_cli.hadrons import bulk
from spherio_cli.hadrons.species import load_species
from spherio_cli.hadrons.thermal import hrg
from spherio_cli.state import FreezeoutSurface
from spherio_cli.units import HBARC3

T = 0.150


def pions() -> tuple:
    """V4.2's gas: the table's three pions at the charged pion mass."""
    tab = load_species()
    use = np.isin(np.abs(tab.pdg), [211, 111])
    mass = np.where(use, 0.13957, tab.mass)
    return dataclasses.replace(tab, mass=mass), use


def test_the_pion_gas_has_the_coefficients_of_the_reference():
    tab, use = pions()
    B, D, F = bulk.coefficients(T, np.zeros(len(tab)), tab, use)
    n0 = 3.0 * bulk.species_moments(T, 0.0, 0.13957, 1, bulk.T_NODES, bulk.T_WEIGHTS)[7]
    assert n0 == pytest.approx(0.12242, abs=5e-6)  # V4.2's n of the gas
    assert B == pytest.approx(2.915e5, abs=0.0005e5)
    assert D == pytest.approx(-2.338e4, abs=0.0005e4)
    assert F == pytest.approx(1.862e4, abs=0.0005e4)


@pytest.mark.parametrize(("Pi", "lam", "z"), [(-0.01, 0.23388, 2.6523), (-0.001, 0.78271, 1.2369)])
def test_the_pion_gas_is_rescaled_as_the_reference(Pi, lam, z):
    tab, use = pions()
    got = bulk.bulk_correction(static(Pi, n=1), tab, bulk.RESCALING, np.zeros((1, len(tab))), use=use)
    assert got.pscale[0] == pytest.approx(lam, abs=5e-6)
    assert got.nscale[0] == pytest.approx(z, abs=5e-5)
    assert got.clipped == 0
    whole = bulk.bulk_correction(static(Pi, n=1), tab, bulk.RESCALING, np.zeros((1, len(tab))))
    assert lam < whole.pscale[0] < 1.0  # the hadron gas has the larger pressure: a smaller change for the same Pi


def quad(m: float, stat: int, mu: float, Tk: float, h) -> float:
    """int_0^inf p^2 f0 h(p, E, f0) dp / (2 pi^2 hbarc^3) by scipy quad."""
    def f(p: float) -> float:
        E = np.sqrt(p * p + m * m)
        f0 = 1.0 / (np.exp((E - mu) / Tk) - stat)
        return p * p * f0 * h(p, E, f0)
    return integrate.quad(f, 0.0, 80.0 * Tk + 10.0 * m, limit=400, epsabs=0.0, epsrel=1e-11)[0] / (
        2.0 * np.pi**2 * HBARC3)


@pytest.mark.parametrize(("Tk", "muB"), [(0.150, 0.0), (0.135, 0.03)])
def test_the_coefficients_match_the_hadron_gas(Tk, muB):
    """delta n = 0, delta e = 0 and the pressure change Pi of the 14-moment delta f with the coefficients of the
    code, every hadron of the table integrated by scipy quad."""
    tab = load_species()
    use = np.asarray(tab.hadron)
    mu = (muB * np.asarray(tab.B, float))[None, :]
    B, D, F = bulk.coefficients(Tk, mu[0], tab)
    sums = np.zeros(3)
    scale = np.zeros(3)
    for i in np.flatnonzero(use):
        m, st, g = float(tab.mass[i]), int(tab.stat[i]), float(tab.g[i])

        def w(p, E, f0, m=m, st=st):
            return -(1.0 + st * f0) * (B * m * m + D * E + F * E * E)  # delta f/f0 per unit Pi

        for k, h in enumerate((lambda p, E, f0: w(p, E, f0), lambda p, E, f0: E * w(p, E, f0),
                               lambda p, E, f0: p * p / (3.0 * E) * w(p, E, f0))):
            sums[k] += g * quad(m, st, float(mu[0, i]), Tk, h)
            scale[k] += g * quad(m, st, float(mu[0, i]), Tk, lambda p, E, f0, h=h: abs(h(p, E, f0)))
    assert abs(sums[0]) < 1e-9 * scale[0]
    assert abs(sums[1]) < 1e-9 * scale[1]
    assert sums[2] == pytest.approx(1.0, rel=1e-9)


def static(Pi: float, tempfz: float = T, n: int = 12, volume: float = 400.0) -> FreezeoutSurface:
    """n static elements of ``volume`` fm^3 (dSigma = (V, 0, 0, 0)) in 3+1D at eta_s = 0 with the bulk pressure Pi."""
    g = hrg(tempfz)
    return FreezeoutSurface.of(3, tempfz, xfrs=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)), ufrs=np.zeros((n, 3)),
                               snfz=np.ones(n), ssfz=np.ones(n), edfz=np.full(n, float(g.e)),
                               prfz=np.full(n, float(g.P)), tempfz=np.full(n, tempfz),
                               nrfz=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)),
                               sfrs=np.tile([volume, 0.0, 0.0, 0.0], (n, 1)), bulkfz=np.full(n, Pi))


def expected(kind: int, corr: bulk.BulkCorrection, pdg: int, Pi: float, volume: float) -> tuple[float, float]:
    """(number, mean energy) of species pdg from a static element of the volume, by quad (module docstring)."""
    tab = load_species()
    i = tab.index(pdg)
    m, st, g = float(tab.mass[i]), int(tab.stat[i]), float(tab.g[i])
    if kind == bulk.MOMENT14:
        B, D, F = corr.coefficients[0]

        def dfr(p, E, f0):
            return -(1.0 + st * f0) * Pi * (B * m * m + D * E + F * E * E)

        number = g * volume * quad(m, st, 0.0, T, lambda p, E, f0: 1.0 + dfr(p, E, f0))
        shape = quad(m, st, 0.0, T, lambda p, E, f0: np.clip(1.0 + dfr(p, E, f0), 0.0, 2.0))
        energy = quad(m, st, 0.0, T, lambda p, E, f0: E * np.clip(1.0 + dfr(p, E, f0), 0.0, 2.0)) / shape
        return number, energy
    lam, z = float(corr.pscale[0]), float(corr.nscale[0])
    number = z * g * volume * quad(m, st, 0.0, T, lambda p, E, f0: 1.0)
    energy = quad(m, st, 0.0, T, lambda p, E, f0: np.sqrt(m * m + lam * lam * p * p)) / quad(
        m, st, 0.0, T, lambda p, E, f0: 1.0)
    return number, energy


@pytest.mark.slow
@pytest.mark.parametrize("kind", [bulk.MOMENT14, bulk.RESCALING])
def test_the_sampled_hadrons_follow_the_bulk_corrected_distribution(kind):
    Pi, volume, n, samples = -0.003, 2000.0, 12, 30
    species = load_species()
    surface = static(Pi, n=n, volume=volume)
    yields = setevg(surface, species, bulkdf=kind)
    assert yields.bulk is not None and yields.bulk.kind == kind
    rng = np.random.default_rng(2026)
    codes = (211, 321, 2212)
    counts = dict.fromkeys(codes, 0)
    energies: dict[int, list[float]] = {c: [] for c in codes}
    clipped = candidates = 0
    for _ in range(samples):
        got: dict[str, int] = {}
        h = evgen(surface, species, yields, rng, stats=got)
        clipped += got["deltaf_clipped"]
        candidates += got["deltaf_candidates"]
        for c in codes:
            sel = h.pdg == c
            counts[c] += int(sel.sum())
            energies[c].extend(h.p[sel, 0].tolist())
    for c in codes:
        number, energy = expected(kind, yields.bulk, c, Pi, volume)
        i = species.index(c)
        assert yields.total[i] == pytest.approx(n * number, rel=1e-8)  # setevg's yield is the method's number
        assert abs(counts[c] - samples * n * number) < 5.0 * np.sqrt(samples * n * number), (c, counts[c])
        e = np.asarray(energies[c])
        err = e.std(ddof=1) / np.sqrt(e.size)
        assert abs(e.mean() - energy) < 5.0 * err, (c, e.mean(), energy, err)
        m, st = float(species.mass[i]), int(species.stat[i])
        ideal_energy = quad(m, st, 0.0, T, lambda p, E, f0: E) / quad(m, st, 0.0, T, lambda p, E, f0: 1.0)
        if c != 2212 or kind == bulk.RESCALING:  # the proton's 14-moment shift is small: the others resolve it
            assert abs(energy - ideal_energy) > 5.0 * err, (c, energy, ideal_energy, err)
    if kind == bulk.MOMENT14:
        assert 0 < clipped < 0.01 * candidates  # f0 + delta f < 0 only far in the tails of the heavy species
    else:
        assert candidates == 0  # the rescaling needs no weight
