"""ic/generators.py: the built-in lattice ICs (Glauber, Gaussian-like, Bjorken slab, Gubser) as ICGrids."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spherio_cli.eos import build
from spherio_cli.ic import ICGrid, read_ico, write_ico
from spherio_cli.ic import glauber as gl
from spherio_cli.ic.generators import (
    GAUSS_E0,
    GAUSS_SIGMA,
    bjorken_slab,
    entropy_to_energy,
    gaussian_grid,
    glauber_grid,
    glauber_grid_from_config,
    gubser_energy_density,
    gubser_grid,
    gubser_velocity,
)
from spherio_cli.ic.lattice import to_particles
from spherio_cli.options import loads
from spherio_cli.units import HBARC


@pytest.fixture(scope="module")
def pions():
    return build(loads("set ieos 04", "x.optns"))


# --- Gubser ----------------------------------------------------------------------------------------------------------


def test_gubser_grid_against_the_analytic_formula():
    tau0, q, e0 = 0.7, 1.3, 2.5
    g = gubser_grid(tau0, q, e0, nx=31, ny=25, xmin=-4.0, xmax=5.0, ymin=-3.0, ymax=3.5)
    X, Y, _ = g.site_coordinates(mesh=True)
    r = np.hypot(X, Y)
    # PHYSICS.md 4.2 written out again: e = hbar c e0 (2q)^(8/3) / (tau^(4/3) D^(4/3)), v_r = 2 q^2 tau r / (...)
    D = 1 + 2 * q**2 * (tau0**2 + r**2) + q**4 * (tau0**2 - r**2) ** 2
    e = HBARC * e0 * (2 * q) ** (8 / 3) / (tau0 ** (4 / 3) * D ** (4 / 3))
    vr = 2 * q**2 * tau0 * r / (1 + q**2 * tau0**2 + q**2 * r**2)
    np.testing.assert_allclose(g.e, e, rtol=1e-14)
    np.testing.assert_allclose(g.v[0], vr * X / r, rtol=1e-14)
    np.testing.assert_allclose(g.v[1], vr * Y / r, rtol=1e-14)
    assert np.all(g.v[2] == 0.0) and g.kind == "energy" and g.tau0 == tau0 and g.boost_invariant
    # tau = q = e0 = 1 at r = 0: D = 4 and (2q)^(8/3) = 4^(4/3), so e = hbar c exactly
    assert gubser_energy_density(1.0, 0.0) == pytest.approx(HBARC, rel=1e-15)
    assert gubser_velocity(1.0, 1.0) == pytest.approx(2.0 / 3.0, rel=1e-15)


def test_gubser_grid_to_particles_carries_the_flow(pions):
    g = gubser_grid(nx=20, ny=20, xmin=-4, xmax=4, ymin=-4, ymax=4)
    fluid, aside, rep = to_particles(g, pions, tempfinal=0.0)
    r = np.hypot(fluid.pos[:, 0], fluid.pos[:, 1])
    ur = (fluid.u[:, 0] * fluid.pos[:, 0] + fluid.u[:, 1] * fluid.pos[:, 1]) / r
    kappa = np.arctanh(gubser_velocity(1.0, r))
    np.testing.assert_allclose(ur, np.sinh(kappa), rtol=1e-12)  # u^r = sinh kappa
    assert len(fluid) == 400 and fluid.dim == 2 and len(aside) == 0 and rep.n_dropped == 0
    with pytest.raises(ValueError):
        gubser_grid(q=0.0)


def test_gubser_grid_3d_is_boost_invariant():
    g = gubser_grid(nx=5, ny=5, nz=4, xmin=-1, xmax=1, ymin=-1, ymax=1, zmin=-2.0, zmax=2.0)
    assert g.shape == (5, 5, 4)
    assert np.all(g.e == g.e[:, :, :1]) and np.all(g.v[:2] == g.v[:2, :, :, :1]) and np.all(g.v[2] == 0)


# --- Glauber ---------------------------------------------------------------------------------------------------------


def test_glauber_grid_total_entropy_and_header():
    g = glauber_grid(np.random.default_rng(11), bminim=0.0, bmaxim=3.0, tau0=0.6)
    dx, dy, _ = g.spacing
    m = g.meta
    alpha, norm = m["alpha"], m["norm"]
    expected = norm * ((1 - alpha) / 2 * m["npart"] + alpha * m["ncoll"])
    # .glauber: dx dy sum s tau0 = norm (...) to the Gaussian cut (1e-6) and grid error (6e-5 on this lattice),
    # for sources inside the lattice (sources near the edge of [-8, 8] fm lose some of their tails)
    assert dx * dy * g.e.sum() * g.tau0 == pytest.approx(expected, rel=2e-4)
    assert g.kind == "entropy" and g.shape == (25, 25, 1) and g.tau0 == 0.6
    assert (g.laproj, g.maproj, g.latarg, g.matarg, g.engy) == (79, 197, 79, 197, 200.0)
    assert g.bminim == g.bmaxim == m["b"] <= 3.0 and g.ikolmx == m["ncoll"]
    assert np.all(g.v == 0.0) and np.all(g.f == 0.0)


def test_glauber_grid_3d_uses_the_longitudinal_profile():
    # a box wider than the nuclei (the manual's [-8, 8] fm cuts the tails of sources near its edge)
    g = glauber_grid(np.random.default_rng(5), nz=13, bmaxim=2.0, eta_flat=1.0, sigma_eta=0.5, nx=33, ny=33,
                     xmin=-11.0, xmax=11.0, ymin=-11.0, ymax=11.0)
    _, _, z = g.site_coordinates()
    H = gl.longitudinal_profile(z, eta_flat=1.0, sigma_eta=0.5)
    np.testing.assert_allclose(g.e, g.e[:, :, 6:7] * H[None, None, :] / H[6], rtol=1e-14)
    dx, dy, deta = g.spacing
    m = g.meta
    total = m["norm"] * ((1 - m["alpha"]) / 2 * m["npart"] + m["alpha"] * m["ncoll"]) * deta * H.sum()
    assert dx * dy * deta * g.e.sum() * g.tau0 == pytest.approx(total, rel=1e-4)


def test_glauber_grid_is_reproducible_with_a_seed():
    a = glauber_grid(np.random.default_rng(42), bmaxim=10.0)
    b = glauber_grid(np.random.default_rng(42), bmaxim=10.0)
    c = glauber_grid(np.random.default_rng(43), bmaxim=10.0)
    assert a == b and a != c


def test_glauber_grid_from_config():
    cfg = loads("set idimension 2\nset bmaxim 5.0\nset tempoico 0.8\nset nxico 20\nset glbnorm 10.0\nset ecms 2760\n"
                "set laproj 82\nset maproj 208\nset latarg 82\nset matarg 208", "x.optns")
    a = glauber_grid_from_config(cfg, np.random.default_rng(3))
    b = glauber_grid(np.random.default_rng(3), laproj=82, maproj=208, latarg=82, matarg=208, engy=2760.0,
                     bmaxim=5.0, tau0=0.8, nx=20, norm=10.0)
    assert a == b and a.nz == 1 and a.nx == 20


# --- Gaussian-like IC and the Bjorken slab ----------------------------------------------------------------------------


def test_gaussian_grid_profile_and_defaults():
    g = gaussian_grid(nx=33, ny=33)  # a site at the origin
    X, Y, _ = g.site_coordinates(mesh=True)
    assert g.e[16, 16, 0] == GAUSS_E0 == 10.0 and GAUSS_SIGMA == 2.5
    np.testing.assert_allclose(g.e, GAUSS_E0 * np.exp(-(X**2 + Y**2) / (2 * GAUSS_SIGMA**2)), rtol=1e-14)
    assert np.all(g.v == 0) and np.all(g.f == 0) and g.kind == "energy"
    g3 = gaussian_grid(e0=4.0, sigma_x=2.0, sigma_y=3.0, sigma_eta=1.5, x0=1.0, nb0=0.2, nx=8, ny=9, nz=7)
    X, Y, Z = g3.site_coordinates(mesh=True)
    prof = np.exp(-((X - 1.0) ** 2) / 8.0 - Y**2 / 18.0 - Z**2 / 4.5)
    np.testing.assert_allclose(g3.e, 4.0 * prof, rtol=1e-14)
    np.testing.assert_allclose(g3.baryon, 0.2 * prof, rtol=1e-14)
    np.testing.assert_allclose(g3.charge, 0.1 * prof, rtol=1e-14)
    assert np.all(g3.strangeness == 0)
    with pytest.raises(ValueError):
        gaussian_grid(sigma_x=0.0)


def test_bjorken_slab(pions):
    g = bjorken_slab(8.0)
    assert g.shape == (20, 20, 1) and np.all(g.e == 8.0) and g.spacing[:2] == (0.5, 0.5)
    fluid, _, _ = to_particles(g, pions, tempfinal=0.0)
    assert np.all(fluid.nu == fluid.nu[0]) and np.all(fluid.u == 0.0)
    box = bjorken_slab(8.0, half_width=(2.0, 1.0), kind="entropy", nz=3)
    X, Y, _ = box.site_coordinates(mesh=True)
    np.testing.assert_array_equal(box.e > 0, (np.abs(X) <= 2.0) & (np.abs(Y) <= 1.0))
    assert box.kind == "entropy" and box.nz == 3
    with pytest.raises(ValueError):
        bjorken_slab(0.0)


# --- entropy -> energy, writable as .ico ------------------------------------------------------------------------------


def test_entropy_to_energy_writes_a_glauber_event_as_ico(pions, tmp_path):
    g = glauber_grid(np.random.default_rng(1), bmaxim=6.0)
    ge = entropy_to_energy(g, pions)
    assert ge.kind == "energy" and ge.meta["eos_dropped"] == 0
    A = float(pions.kernel().par[0])
    np.testing.assert_allclose(ge.e, 3 * A * (g.e / (4 * A)) ** (4 / 3), rtol=1e-12)  # e(s) of P = A T^4
    path = write_ico(ge, tmp_path / "glauber.ico")
    back = read_ico(path)
    np.testing.assert_array_equal(back.e, ge.e)
    assert back.maproj == 197 and back.tau0 == g.tau0
    assert entropy_to_energy(ge, pions) is ge


def test_entropy_to_energy_empties_sites_outside_the_eos():
    hrg = build(loads("set ieos 02", "x.optns"))
    zeros = np.zeros((3, 3, 1, 1))
    g = ICGrid(e=np.array([1e-4, 1.0, 0.0])[:, None, None], v=zeros, f=zeros, tau0=1.0, xmin=0, xmax=3, ymin=0,
               ymax=1, zmin=0, zmax=0, kind="entropy")
    ge = entropy_to_energy(g, hrg)
    assert ge.e[0, 0, 0] == 0.0 and ge.e[2, 0, 0] == 0.0 and ge.meta["eos_dropped"] == 1
    assert float(ge.e[1, 0, 0]) == pytest.approx(float(hrg.at_s(1.0).e), rel=1e-14)
    assert math.isfinite(float(ge.e.sum()))
