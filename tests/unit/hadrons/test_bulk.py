"""The momentum integrals of the bulk correction (spherio_cli/hadrons/bulk.py) against scipy quad, and its
bookkeeping: no bulk pressure, no correction; the yields' factors are what setevg() applies."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy import integrate

from spherio_cli.emission.setevg import setevg
from spherio_cli.hadrons import bulk
from spherio_cli.hadrons.species import load_species
from spherio_cli.state import FreezeoutSurface
from spherio_cli.units import HBARC3

CASES = [  # (m, stat, mu, T): light Bose near condensation, Fermi degenerate-ish, heavy m/T = 20, Boltzmann
    (0.13957, 1, 0.0, 0.150), (0.13957, 1, 0.9 * 0.13957, 0.120), (0.49368, 1, 0.1, 0.135),
    (0.93827, -1, 0.3, 0.150), (0.93827, -1, 0.0, 0.100), (2.4, -1, 0.0, 0.120), (0.5, 0, 0.2, 0.160),
]


def reference(m: float, stat: int, mu: float, T: float) -> np.ndarray:
    weights = (lambda p, E: 1.0, lambda p, E: E, lambda p, E: E * E, lambda p, E: E**3,
               lambda p, E: p * p / (3.0 * E), lambda p, E: p * p / 3.0, lambda p, E: E * p * p / 3.0)
    out = []
    for n0 in (False, True):
        for h in weights[:1] if n0 else weights:
            def f(p: float, h=h, n0=n0) -> float:
                E = np.sqrt(p * p + m * m)
                f0 = 1.0 / (np.exp((E - mu) / T) - stat)
                return p * p * f0 * (1.0 if n0 else 1.0 + stat * f0) * h(p, E)
            out.append(integrate.quad(f, 0.0, 100.0 * T + 10.0 * m, limit=500, epsabs=0.0, epsrel=1e-12)[0])
    return np.array(out) / (2.0 * np.pi**2 * HBARC3)


@pytest.mark.parametrize(("m", "stat", "mu", "T"), CASES)
def test_the_moments_are_the_quadrature_of_the_distribution(m, stat, mu, T):
    got = bulk.species_moments(T, mu, m, stat, bulk.T_NODES, bulk.T_WEIGHTS)
    assert np.allclose(got, reference(m, stat, mu, T), rtol=1e-10, atol=0.0)


def test_species_of_one_mass_statistics_and_chemical_potential_are_one_group():
    tab = load_species()
    gas = bulk.Gas.of(tab, np.zeros((2, len(tab))))
    i, j = tab.index(211), tab.index(-211)
    same = (tab.mass == tab.mass[i]) & (tab.stat == tab.stat[i]) & tab.hadron
    assert gas.group[i] == gas.group[j] and gas.g[gas.group[i]] == float(tab.g[same].sum())
    assert gas.group[tab.index(22)] == -1  # the photon is not a hadron
    mu = np.zeros((2, len(tab)))
    mu[1, j] = 0.01  # pi- with its own chemical potential at one element: its own group
    assert bulk.Gas.of(tab, mu).group[j] != bulk.Gas.of(tab, mu).group[i]


def test_a_surface_without_bulk_pressure_has_no_correction():
    tab = load_species()
    n = 3
    s = FreezeoutSurface.of(3, 0.15, xfrs=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)), ufrs=np.zeros((n, 3)),
                            snfz=np.ones(n), ssfz=np.ones(n), edfz=np.full(n, 0.3), prfz=np.full(n, 0.07),
                            tempfz=np.full(n, 0.15), nrfz=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)),
                            sfrs=np.tile([10.0, 0.0, 0.0, 0.0], (n, 1)))
    for kind in (bulk.MOMENT14, bulk.RESCALING):
        assert setevg(s, tab, bulkdf=kind).bulk is None
    with_pi = dataclasses.replace(s, bulkfz=np.array([-0.002, 0.0, 0.001]))
    for kind in (bulk.MOMENT14, bulk.RESCALING):
        y = setevg(with_pi, tab, bulkdf=kind)
        assert y.bulk is not None
        plain = setevg(with_pi, tab)
        for i in (tab.index(211), tab.index(2212)):
            assert np.allclose(y.element_yields(i), plain.element_yields(i) * y.bulk.yield_factor(i), rtol=1e-12)
        assert all(np.isclose(y.bulk.yield_factor(i)[1], 1.0) for i in range(len(tab)))  # no Pi, no change
    with pytest.raises(ValueError, match="kind"):
        bulk.bulk_correction(with_pi, tab, 7, np.zeros((n, len(tab))))


def test_pi_beyond_the_rescaling_range_is_clipped_and_counted():
    tab = load_species()
    n = 2
    P0 = 0.07
    s = FreezeoutSurface.of(3, 0.15, xfrs=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)), ufrs=np.zeros((n, 3)),
                            snfz=np.ones(n), ssfz=np.ones(n), edfz=np.full(n, 0.3), prfz=np.full(n, P0),
                            tempfz=np.full(n, 0.15), nrfz=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)),
                            sfrs=np.tile([10.0, 0.0, 0.0, 0.0], (n, 1)), bulkfz=np.array([-1.0, 1.0]))
    got = bulk.bulk_correction(s, tab, bulk.RESCALING, np.zeros((n, len(tab))))
    assert got.clipped == 2
    assert got.pscale[0] == 0.0 and got.pscale[1] == bulk.LAMBDA_MAX
    assert np.all(np.isfinite(got.nscale)) and np.all(got.nscale > 0)


def test_a_singular_moment_matrix_stops_with_a_diagnostic():
    """The 14-moment system is solved by Cramer's rule: a gas with no hadron (every moment 0) has no solution, and
    the event stops with a NumericalError naming the element, not with NaN coefficients."""
    from spherio_cli.errors import NumericalError

    tab = load_species()
    n = 2
    s = FreezeoutSurface.of(3, 0.15, xfrs=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)), ufrs=np.zeros((n, 3)),
                            snfz=np.ones(n), ssfz=np.ones(n), edfz=np.full(n, 0.3), prfz=np.full(n, 0.07),
                            tempfz=np.full(n, 0.15), nrfz=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)),
                            sfrs=np.tile([10.0, 0.0, 0.0, 0.0], (n, 1)), bulkfz=np.array([-0.002, 0.001]))
    mu = np.zeros((n, len(tab)))
    good = bulk.bulk_correction(s, tab, bulk.MOMENT14, mu)
    assert np.isfinite(good.coefficients).all()
    with pytest.raises(NumericalError, match=r"element 0 .*moment matrix is singular"):
        bulk.bulk_correction(s, tab, bulk.MOMENT14, mu, use=np.zeros(len(tab), bool))
