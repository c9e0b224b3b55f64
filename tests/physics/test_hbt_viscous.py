"""The HBT block on a viscous surface (spherio_cli/hbt/correlation.py, "Viscous surface"): its emission function is
the sampler's f0 clip(1 + delta f/f0, 0, 2), or the rescaled (z/lambda^3) f0(K/lambda).

A static Gaussian source at one time, every element at the same T with the same stress: the emission function is the
ideal one times a factor common to all elements, so the radii stay the source's (the moment radii R = 4 fm to the
ideal test's 1e-5), and the pion spectrum E dN/d^3K at K_T along x is the ideal one times f/f0, f the corrected
distribution at K = (m_T, K_T, 0, 0) in closed form: checked to 1e-10 for the shear (pi^xx = -pi^yy), the 14-moment
bulk and the rescaling. On a flowing Bjorken source the shear stress changes the radii (the emission function is no
longer the ideal one times a constant).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from spherio_cli.hadrons import bulk
from spherio_cli.hadrons.species import load_species
from spherio_cli.hbt import evghbt
from spherio_cli.hbt.sources import bjorken, static_gaussian

T, M, W = 0.12, 0.13957, 0.05  # the source's T, the pion mass, e + P [GeV/fm^3]
KT = (0.2, 0.5)


def viscous(surface, pixx=0.0, Pi=0.0):
    n = len(surface)
    pifz = np.zeros((n, 5))
    pifz[:, 0], pifz[:, 2] = pixx, -pixx
    return dataclasses.replace(surface, pifz=pifz, bulkfz=np.full(n, Pi), edfz=np.full(n, 0.75 * W),
                               prfz=np.full(n, 0.25 * W))


def factor(weight) -> np.ndarray:
    """The corrected distribution over f0 at K = (m_T, K_T, 0, 0) in the rest frame: for a static source at one T
    the ratio of its spectrum E dN/d^3K to the ideal one (the same factor at every element)."""
    out = []
    for kt in KT:
        mt = np.sqrt(M * M + kt * kt)
        out.append(weight(mt, kt) / bose(mt))
    return np.array(out)


def bose(E):
    return 1.0 / np.expm1(E / T)


@pytest.fixture(scope="module")
def source():
    return static_gaussian(R=4.0, T=T)


def test_the_shear_delta_f_of_a_homogeneous_source_keeps_its_radii_and_weighs_its_spectrum(source):
    pixx = 0.004
    got = evghbt(viscous(source, pixx=pixx), kt=KT, y_window=0.0, n_phi=1, n_q=2, fit=False)

    def weight(mt, kt):
        f = bose(mt)
        return f * np.clip(1.0 + (1.0 + f) * kt * kt * pixx / (2.0 * W * T * T), 0.0, 2.0)

    ideal = evghbt(source, kt=KT, y_window=0.0, n_phi=1, n_q=2, fit=False)
    assert np.allclose(got.spectrum / ideal.spectrum, factor(weight), rtol=1e-10, atol=0.0)
    assert np.all(got.spectrum > 1.1 * ideal.spectrum)  # K along x, pi^xx > 0: more pions
    for r in (got.mom_out, got.mom_side, got.mom_long):
        assert np.allclose(r, 4.0, rtol=1e-5, atol=0)


@pytest.mark.parametrize("kind", [bulk.MOMENT14, bulk.RESCALING])
def test_the_bulk_correction_weighs_the_spectrum_as_the_method_defines(source, kind):
    Pi = -0.003
    s = viscous(source, Pi=Pi)
    tab = load_species()
    corr = bulk.bulk_correction(s, tab, kind, np.zeros((len(s), len(tab))))
    got = evghbt(s, kt=KT, y_window=0.0, n_phi=1, n_q=2, fit=False, bulk=corr)
    if kind == bulk.MOMENT14:
        B, D, F = corr.coefficients[0]

        def weight(mt, kt):
            f = bose(mt)
            return f * np.clip(1.0 - (1.0 + f) * Pi * (B * M * M + D * mt + F * mt * mt), 0.0, 2.0)
    else:
        lam, z = float(corr.pscale[0]), float(corr.nscale[0])

        def weight(mt, kt):
            return z / lam**3 * bose(np.sqrt(M * M + kt * kt / lam**2))

    ideal = evghbt(source, kt=KT, y_window=0.0, n_phi=1, n_q=2, fit=False)
    assert np.allclose(got.spectrum / ideal.spectrum, factor(weight), rtol=1e-10, atol=0.0)
    assert np.all(np.abs(got.spectrum / ideal.spectrum - 1.0) > 0.01)
    for r in (got.mom_out, got.mom_side, got.mom_long):
        assert np.allclose(r, 4.0, rtol=1e-5, atol=0)


def test_a_shear_stress_on_a_flowing_source_changes_its_radii():
    ideal_surface = bjorken(R=4.0, tau=6.0, T=0.14, flow=0.6)
    ideal = evghbt(ideal_surface, kt=(0.3,), n_phi=1, n_q=2, fit=False)
    sheared = evghbt(viscous(ideal_surface, pixx=0.004), kt=(0.3,), n_phi=1, n_q=2, fit=False)
    assert abs(sheared.mom_out[0] / ideal.mom_out[0] - 1.0) > 1e-3
    assert np.all(np.isfinite(sheared.c2)) and np.all(sheared.c2 >= 1.0) and np.all(sheared.c2 <= 2.0 + 1e-12)
