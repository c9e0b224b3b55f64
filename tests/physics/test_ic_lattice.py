"""config()/latt()/setin(), newvel() and settrinimode(): SPH particles from a lattice IC.

Checks: the SPH charges integrate the lattice (sum nu = sum s gamma tau0 dV, likewise n_B, n_S, n_Q, to 1e-12, with
s from the closed form of the massless pion gas, not from the code under test); the SPH-smoothed entropy density
(a brute-force numpy sum with the cubic spline of PHYSICS.md 1.1, independent of spherio_cli.numerics) reproduces
the lattice within the kernel's smoothing error (h^2/2) m2 lap s; newvel() recovers e and u of boosted tensors;
sites outside the EOS are thrown away and cold ones set aside; the rescaling factor multiplies the energy density;
the boosts of itrinimode 09/11 give their documented v(r) and 15 adds one particle.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from spherio_cli.eos import build
from spherio_cli.ic import ICGrid
from spherio_cli.ic.boost import ALPHA_TANH, RAPFACTOR, MachCone, machconeini, radial_boost, settrinimode
from spherio_cli.ic.generators import bjorken_slab, gaussian_grid, glauber_grid, gubser_grid
from spherio_cli.ic.lattice import grid_from_tmunu, newvel, perfect_fluid_tmunu, to_particles
from spherio_cli.ic.rfactor import rfactorset
from spherio_cli.options import loads

pytestmark = pytest.mark.physics

WIDE_LONG_DOUBLE = np.finfo(np.longdouble).eps < 1e-18


@pytest.fixture(scope="module")
def pions():
    return build(loads("set ieos 04", "x.optns"))


@pytest.fixture(scope="module")
def hrg():
    return build(loads("set ieos 02", "x.optns"))


def pion_entropy(eos, e: np.ndarray) -> np.ndarray:
    """s(e) of the massless pion gas P = A T^4 (e = 3 A T^4, s = 4 A T^3), A from the EOS's kernel."""
    A = float(eos.kernel().par[0])
    return 4.0 * A * (e / (3.0 * A)) ** 0.75


def flowing(grid: ICGrid, vmax: float = 0.6, veta: float = 0.0) -> ICGrid:
    """The grid with a radial flow v_r = vmax tanh(r/4 fm) and v_eta = veta eta / tau0 [1/fm]."""
    X, Y, Z = grid.site_coordinates(mesh=True)
    r = np.hypot(X, Y)
    vr = vmax * np.tanh(r / 4.0)
    with np.errstate(invalid="ignore"):
        v = np.stack([np.where(r > 0, vr * X / r, 0.0), np.where(r > 0, vr * Y / r, 0.0),
                      veta * np.tanh(Z) / grid.tau0 * (grid.nz > 1)])
    fields = {k: getattr(grid, k) for k in grid.__dataclass_fields__ if k != "v"}
    return ICGrid(v=v, **fields)


def gamma_of(grid: ICGrid) -> np.ndarray:
    vl = grid.v_local
    return 1.0 / np.sqrt(1.0 - (vl**2).sum(axis=0))


# --- conservation: SPH charges integrate the lattice -------------------------------------------------------------


@pytest.mark.parametrize("nz", [1, 9])
def test_total_entropy_is_the_lattice_integral_of_s_gamma_tau0(pions, nz):
    g = flowing(gaussian_grid(nx=21, ny=17, nz=nz, tau0=0.8, sigma_x=2.0, sigma_y=3.0), veta=0.3)
    fluid, aside, rep = to_particles(g, pions, tempfinal=0.0)
    dx, dy, deta = g.spacing
    dV = dx * dy * (deta if nz > 1 else 1.0)
    gam = gamma_of(g) if nz > 1 else 1.0 / np.sqrt(1.0 - g.v[0] ** 2 - g.v[1] ** 2)
    expected = np.sum(pion_entropy(pions, g.e) * gam) * g.tau0 * dV
    assert len(fluid) == g.e.size and len(aside) == 0 and rep.n_dropped == 0
    assert fluid.dim == (2 if nz == 1 else 3)
    assert fluid.total_entropy == pytest.approx(expected, rel=1e-12)
    assert rep.entropy == pytest.approx(expected, rel=1e-12)
    # per particle too: nu_i = s_i gamma_i tau0 dV at its own site, at its own position
    X, _, Z = g.site_coordinates(mesh=True)
    np.testing.assert_allclose(fluid.nu, (pion_entropy(pions, g.e) * gam).ravel() * g.tau0 * dV, rtol=1e-12)
    np.testing.assert_array_equal(fluid.pos[:, 0], X.ravel())
    np.testing.assert_array_equal(fluid.pos[:, 2], Z.ravel() if nz > 1 else 0.0)
    np.testing.assert_allclose(fluid.gamma, np.broadcast_to(gam, g.shape).ravel(), rtol=1e-14)


def test_baryon_strangeness_and_charge_totals(pions):
    g0 = flowing(gaussian_grid(nx=15, ny=15, nz=5, nb0=0.3), veta=0.2)
    f = np.stack([g0.f[0] * 1.1, g0.f[1] * 0.9, 0.2 * g0.f[0]])  # net u, d, s
    g = ICGrid(**{**{k: getattr(g0, k) for k in g0.__dataclass_fields__}, "f": f})
    fluid, _, rep = to_particles(g, pions, tempfinal=0.0)
    dx, dy, deta = g.spacing
    w = gamma_of(g) * g.tau0 * dx * dy * deta
    nB = (f[0] + f[1] + f[2]) / 3.0
    nS = -f[2]
    nQ = (2.0 * f[0] - f[1] - f[2]) / 3.0
    for got, dens in ((fluid.nb, nB), (fluid.ns, nS), (fluid.nq, nQ)):
        assert got.sum() == pytest.approx(np.sum(dens * w), rel=1e-12)
        np.testing.assert_allclose(got, (dens * w).ravel(), rtol=1e-12)
    assert rep.baryon == pytest.approx(np.sum(nB * w), rel=1e-12)
    assert rep.charge == pytest.approx(np.sum(nQ * w), rel=1e-12)


def test_glauber_3d_entropy_grid_total(pions):
    g = glauber_grid(np.random.default_rng(7), nx=25, ny=25, nz=25, bmaxim=8.0)
    fluid, _, rep = to_particles(g, pions, tempfinal=0.0)
    dx, dy, deta = g.spacing
    assert fluid.total_entropy == pytest.approx(np.sum(g.e) * g.tau0 * dx * dy * deta, rel=1e-12)
    assert rep.n_particles == np.count_nonzero(g.e) and rep.n_empty == g.e.size - rep.n_particles


# --- the SPH-smoothed density reproduces the lattice ----------------------------------------------------------------


def spline(q: np.ndarray) -> np.ndarray:
    return np.where(q < 1.0, 1.0 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2.0, 0.25 * (2.0 - q) ** 3, 0.0))


def sph_density_2d(targets: np.ndarray, pos: np.ndarray, nu: np.ndarray, h: float) -> np.ndarray:
    """sigma*(x_a) = sum_b nu_b W(x_a - x_b; h), 2D cubic spline N = 10/(7 pi h^2), brute force."""
    d = np.linalg.norm(targets[:, None, :2] - pos[None, :, :2], axis=2)
    return (10.0 / (7.0 * math.pi * h * h) * spline(d / h)) @ nu


# m2 = int x^2 W d^2x = (10/7) int_0^2 q^3 f(q) dq h^2 = 0.31633 h^2 (per axis), so the smoothed density is
# s + (m2/2) lap s + O(h^4). For s = s0 exp(-r^2/(2 R^2)), R = 3 fm, lap s = s (r^2/R^4 - 2/R^2): the correction is
# -3.5% of s0 at the centre for h = 1 fm and -0.88% for h = 0.5 fm. What is left after subtracting it: the O(h^4)
# term (~0.1% of s0 for h = 1 fm) and, for h = the lattice spacing, the lattice sum's partition-of-unity error
# (sum_b dx dy W(x_a - x_b) - 1, up to 0.39% when sites sit at cell centres a spacing h apart; 9e-5 for h = 2 dx).
@pytest.mark.parametrize(("h", "resid_tol"), [(1.0, 2.0e-3), (0.5, 5.0e-3)])
def test_sph_smoothed_entropy_density_matches_the_lattice(pions, h, resid_tol):
    R, s0, dx = 3.0, 20.0, 0.5
    n = 32
    x = -8.0 + (np.arange(n) + 0.5) * dx
    X, Y = np.meshgrid(x, x, indexing="ij")
    s = s0 * np.exp(-(X**2 + Y**2) / (2 * R * R))
    zeros = np.zeros((3, n, n, 1))
    g = ICGrid(e=s[:, :, None], v=zeros, f=zeros, tau0=1.0, xmin=-8, xmax=8, ymin=-8, ymax=8, zmin=0, zmax=0,
               kind="entropy")
    fluid, _, _ = to_particles(g, pions, tempfinal=0.0, hxy=h)
    assert fluid.hxy == h
    inner = np.all(np.abs(fluid.pos[:, :2]) < 4.0, axis=1)
    a = fluid.pos[inner]
    s_sph = sph_density_2d(a, fluid.pos, fluid.nu, h) / (fluid.tau * fluid.gamma[inner])
    m2 = 10.0 / 7.0 * integrate.quad(lambda q: q**3 * float(spline(np.array(q))), 0.0, 2.0, points=[1.0])[0]
    assert m2 == pytest.approx(0.3163265, rel=1e-6)
    r2 = (a[:, :2] ** 2).sum(axis=1)
    s_in = s0 * np.exp(-r2 / (2 * R * R))
    smoothing = 0.5 * m2 * h * h * s_in * (r2 / R**4 - 2.0 / R**2)
    # the sites nearest the centre sit at r = 0.35 fm: 1.4% below the central value m2 h^2/R^2 (3.5% / 0.88%)
    assert np.max(np.abs(smoothing)) / s0 == pytest.approx(m2 * h * h / R**2, rel=0.02)
    assert np.max(np.abs(s_sph - s_in - smoothing)) <= resid_tol * s0
    assert np.all(np.abs(s_sph - s_in) <= np.abs(smoothing) + resid_tol * s0)


# --- newvel(): Landau matching ---------------------------------------------------------------------------------------


def boosted_case(n: int, vmax: float, seed: int):
    rng = np.random.default_rng(seed)
    speed = rng.uniform(0.0, vmax, n)
    speed[:5], speed[5:10] = vmax, 0.0
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    gam = 1.0 / np.sqrt(1.0 - speed**2)
    u = (gam * speed)[:, None] * d
    e = rng.uniform(0.05, 50.0, n)
    P = e * rng.uniform(0.0, 1.0 / 3.0, n)
    return e, P, np.concatenate([gam[:, None], u], axis=1)


def test_newvel_recovers_e_and_u_of_boosted_perfect_fluids():
    # a tensor rounded to doubles fixes e and u only to ~ eps gamma^4 (2.6e-13 at |v| = 0.99, gamma = 7.1)
    e, P, U = boosted_case(3000, 0.99, 1)
    e_out, u_out = newvel(perfect_fluid_tmunu(e, P, U[:, 1:]))
    np.testing.assert_allclose(e_out, e, rtol=1e-12)
    assert np.max(np.abs(u_out - U) / U[:, :1]) < 1e-12


@pytest.mark.skipif(not WIDE_LONG_DOUBLE, reason="needs an 80-bit long double for eps gamma^2 accuracy at gamma = 23")
def test_newvel_to_1e_12_up_to_v_0999():
    # exactly representable tensors (integer u with 1 + |u|^2 a square, e = 3, P = 1): gamma = 23 is |v| = 0.99905
    u = np.array([[20.0, 8.0, 8.0], [8.0, 20.0, -8.0], [-8.0, -8.0, 20.0], [2.0, 2.0, 4.0], [-5.0, 7.0, 11.0],
                  [0.0, 0.0, 0.0]])
    gam = np.sqrt(1.0 + (u**2).sum(axis=1))
    assert np.all(gam == np.round(gam)) and gam.max() == 23.0 and math.sqrt(1 - 1 / 23**2) > 0.999
    e, P = np.full(6, 3.0), np.full(6, 1.0)
    T = perfect_fluid_tmunu(e, P, u)
    e_out, u_out = newvel(T)
    np.testing.assert_allclose(e_out, e, rtol=1e-12)
    np.testing.assert_allclose(u_out[:, 0], gam, rtol=1e-12)
    assert np.max(np.abs(u_out[:, 1:] - u) / gam[:, None]) < 1e-12


def test_newvel_of_a_viscous_tensor_finds_the_landau_frame():
    # T = perfect + pi, pi^{mu nu} u_nu = 0 (traceless, built in the rest frame and boosted): u and e unchanged
    e, P, U = boosted_case(500, 0.9, 2)
    rng = np.random.default_rng(3)
    a, b = rng.uniform(-0.2, 0.2, (2, U.shape[0])) * e
    pi_rest = np.zeros((U.shape[0], 4, 4))
    pi_rest[:, 1, 1], pi_rest[:, 2, 2], pi_rest[:, 3, 3] = a, b, -a - b
    pi_rest[:, 1, 2] = pi_rest[:, 2, 1] = 0.1 * e
    g, u = U[:, 0], U[:, 1:]
    L = np.zeros((U.shape[0], 4, 4))  # boost taking (1, 0, 0, 0) to U
    L[:, 0, 0] = g
    L[:, 0, 1:] = L[:, 1:, 0] = u
    L[:, 1:, 1:] = np.eye(3) + u[:, :, None] * u[:, None, :] / (g + 1.0)[:, None, None]
    T = perfect_fluid_tmunu(e, P, u) + L @ pi_rest @ np.swapaxes(L, 1, 2)
    e_out, u_out = newvel(T)
    np.testing.assert_allclose(e_out, e, rtol=1e-12)
    assert np.max(np.abs(u_out - U) / g[:, None]) < 1e-12


def test_newvel_zero_and_non_fluid_tensors():
    T = np.zeros((3, 4, 4))
    T[1, 0, 1] = T[1, 1, 0] = 1.0  # pure momentum flux, no timelike eigenvector
    T[2] = perfect_fluid_tmunu(2.0, 0.5, [0.1, 0.2, 0.3])
    e, u = newvel(T)
    assert e[0] == 0.0 and np.array_equal(u[0], [1.0, 0.0, 0.0, 0.0])
    assert np.isnan(e[1]) and np.all(np.isnan(u[1]))
    assert e[2] == pytest.approx(2.0, rel=1e-14)
    with pytest.raises(ValueError, match="shape"):
        newvel(np.zeros((3, 3)))


def test_grid_from_tmunu_gives_back_the_gubser_grid():
    g = gubser_grid(nx=21, ny=21, xmin=-5.25, xmax=5.25, ymin=-5.25, ymax=5.25)
    u = np.moveaxis(g.v_local, 0, -1) * gamma_of(g)[..., None]
    T = perfect_fluid_tmunu(g.e, g.e / 3.0, u)
    back = grid_from_tmunu(T, tau0=g.tau0, xmin=g.xmin, xmax=g.xmax, ymin=g.ymin, ymax=g.ymax, zmin=0, zmax=0)
    np.testing.assert_allclose(back.e, g.e, rtol=1e-12)
    np.testing.assert_allclose(back.v, g.v, rtol=0, atol=1e-13)
    T[3, 4, 0] = 0.0
    T[3, 4, 0, 0, 1] = T[3, 4, 0, 1, 0] = 1.0
    with pytest.raises(ValueError, match=r"\[3, 4, 0\]"):
        grid_from_tmunu(T, tau0=1.0, xmin=-1, xmax=1, ymin=-1, ymax=1, zmin=0, zmax=0)


# --- the EOS boundaries: dropped and cold sites --------------------------------------------------------------------


def test_out_of_range_sites_dropped_and_cold_ones_set_aside(hrg):
    # ieos 02: e = 5e-4 is below the table (phase OUT_OF_RANGE), so is n_B = 1 at e = 1; e = 1e-3..5e-3 lie at
    # T = 0.060..0.082 GeV < tempfinal = 0.09; e = 1e-2 is at T = 0.093
    e = np.array([5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 1.0, 1.0, 10.0, 0.0])
    nb = np.array([0.0, 0, 0, 0, 0, 0, 1.0, 0, 0])
    f = np.zeros((3, e.size, 1, 1))
    f[0, :, 0, 0] = f[1, :, 0, 0] = 1.5 * nb
    g = ICGrid(e=e[:, None, None], v=np.zeros((3, e.size, 1, 1)), f=f, tau0=1.0, xmin=0, xmax=9, ymin=0, ymax=1,
               zmin=0, zmax=0)
    fluid, aside, rep = to_particles(g, hrg, tempfinal=0.09)
    assert (rep.n_sites, rep.n_empty, rep.n_dropped, rep.n_aside, rep.n_particles) == (9, 1, 2, 3, 3)
    np.testing.assert_array_equal(rep.sites, [4, 5, 7])
    np.testing.assert_array_equal(rep.sites_aside, [1, 2, 3])
    np.testing.assert_array_equal(fluid.pos[:, 0], [4.5, 5.5, 7.5])
    np.testing.assert_array_equal(aside.pos[:, 0], [1.5, 2.5, 3.5])
    np.testing.assert_array_equal(np.concatenate([fluid.ident, aside.ident]), np.arange(6))
    st = hrg.at_e(e, nb)
    np.testing.assert_allclose(aside.nu, st.s[[1, 2, 3]], rtol=1e-14)
    assert np.all(st.T[[1, 2, 3]] < 0.09) and np.all(st.T[[4, 5, 7]] >= 0.09)
    assert rep.entropy_aside == pytest.approx(st.s[[1, 2, 3]].sum(), rel=1e-14)
    assert rep.dropped_max == 1.0
    assert any("thrown away" in line for line in rep.lines())


def test_dimension_checks_and_2d_v_eta(pions):
    g2 = bjorken_slab(nx=4, ny=4)
    with pytest.raises(ValueError, match="3\\+1D"):
        to_particles(g2, pions, tempfinal=0.0, dim=3)
    with pytest.raises(ValueError, match="2-dimensional IC"):
        to_particles(bjorken_slab(nx=4, ny=4, nz=3), pions, tempfinal=0.0, dim=2)
    v = np.zeros((3, 4, 4, 1))
    v[2, 0, 0, 0] = 0.5
    fields = {k: getattr(g2, k) for k in g2.__dataclass_fields__ if k != "v"}
    fluid, _, rep = to_particles(ICGrid(v=v, **fields), pions, tempfinal=0.0)
    assert rep.n_veta_ignored == 1 and np.all(fluid.u == 0.0) and np.all(fluid.pos[:, 2] == 0.0)


# --- rfactor() in setin() ------------------------------------------------------------------------------------------


def test_rfactor_multiplies_the_energy_density(pions):
    rf = rfactorset("plateau_gaussian", params={"eta_flat": 1.0, "sigma_eta": 0.5})
    g = bjorken_slab(5.0, nx=3, ny=3, nz=12)
    fluid, _, rep = to_particles(g, pions, tempfinal=0.0, rfactor=rf)
    dx, dy, deta = g.spacing
    R = rf(fluid.pos[:, 2])
    assert R.min() < 0.01 and R.max() == 1.0
    np.testing.assert_allclose(fluid.nu, pion_entropy(pions, 5.0 * R) * dx * dy * deta, rtol=1e-12)
    assert "plateau_gaussian" in rep.rfactor
    # on an entropy grid the factor still rescales the energy: s -> s(R e(s))
    gs = bjorken_slab(5.0, kind="entropy", nx=3, ny=3, nz=12)
    fs, _, _ = to_particles(gs, pions, tempfinal=0.0, rfactor=rf)
    e_of_s = float(pions.at_s(5.0).e)
    np.testing.assert_allclose(fs.nu, pion_entropy(pions, e_of_s * R) * dx * dy * deta, rtol=1e-12)
    # a factor of 0 empties the site
    zero = rfactorset("gaussian", params={"norm": 0.0})
    f0, a0, r0 = to_particles(g, pions, tempfinal=0.0, rfactor=zero)
    assert len(f0) == len(a0) == 0 and r0.n_empty == g.e.size
    unit, _, _ = to_particles(g, pions, tempfinal=0.0, rfactor=rfactorset())
    plain, _, _ = to_particles(g, pions, tempfinal=0.0)
    np.testing.assert_array_equal(unit.nu, plain.nu)


# --- settrinimode(): transverse boosts and the Mach-cone particle -----------------------------------------------------


@pytest.fixture(scope="module")
def at_rest(pions):
    fluid, _, _ = to_particles(gaussian_grid(nx=16, ny=16, nz=3), pions, tempfinal=0.0)
    return fluid


def radial_speed(state):
    r = np.hypot(state.pos[:, 0], state.pos[:, 1])
    v = state.u[:, :2] / state.gamma[:, None]
    return r, (v[:, 0] * state.pos[:, 0] + v[:, 1] * state.pos[:, 1]) / r, (
        v[:, 1] * state.pos[:, 0] - v[:, 0] * state.pos[:, 1]) / r


@pytest.mark.parametrize("mode", [9, 11])
def test_tanh_and_rapfactor_boosts_of_an_ic_at_rest(at_rest, mode):
    out = settrinimode(at_rest, mode)
    r, vr, vphi = radial_speed(out)
    slope = ALPHA_TANH if mode == 9 else RAPFACTOR
    np.testing.assert_allclose(vr, np.tanh(slope * r), rtol=1e-13)
    np.testing.assert_allclose(vphi, 0.0, atol=1e-16)
    # rest-frame densities kept: nu / gamma unchanged
    np.testing.assert_allclose(out.nu / out.gamma, at_rest.nu / at_rest.gamma, rtol=1e-14)
    fast = settrinimode(at_rest, mode, **({"alpha": 0.3} if mode == 9 else {"rapfactor": 0.3}))
    np.testing.assert_allclose(radial_speed(fast)[1], np.tanh(0.3 * r), rtol=1e-13)


def test_09_composes_with_the_ic_flow_and_11_replaces_it(at_rest):
    r = np.hypot(at_rest.pos[:, 0], at_rest.pos[:, 1])
    # the IC's own flow: transverse rapidity y0 = 0.05 r on top of a longitudinal motion tau u^eta = 0.4, i.e.
    # u = gamma_L (cosh y0, sinh y0 r_hat, 0) + (0, 0, 0, 0.4) with gamma_L = sqrt(1 + 0.4^2)
    y0, gl = 0.05 * r, math.sqrt(1.0 + 0.4**2)
    u = at_rest.u.copy()
    u[:, 0] = gl * np.sinh(y0) * at_rest.pos[:, 0] / r
    u[:, 1] = gl * np.sinh(y0) * at_rest.pos[:, 1] / r
    u[:, 2] = 0.4
    ic = type(at_rest)(**{**at_rest.__dict__, "u": u})
    out9 = settrinimode(ic, 9, alpha=0.1)
    out11 = settrinimode(ic, 11, rapfactor=0.1)
    # collinear boosts add rapidities; the longitudinal u is transverse to the boost and is kept
    np.testing.assert_allclose(radial_speed(out9)[1], np.tanh(y0 + 0.1 * r), rtol=1e-12)
    np.testing.assert_allclose(radial_speed(out11)[1], np.tanh(0.1 * r), rtol=1e-12)
    np.testing.assert_allclose(out9.u[:, 2], 0.4, rtol=1e-15)
    np.testing.assert_allclose(out11.u[:, 2], 0.4, rtol=1e-15)
    np.testing.assert_allclose(out9.gamma, gl * np.cosh(y0 + 0.1 * r), rtol=1e-13)
    assert settrinimode(ic, 0) is ic


def test_machcone_adds_exactly_one_particle(at_rest):
    cone = MachCone(x=-3.0, y=1.0, eta=0.2, v=(0.8, 0.1, 0.0), nu=250.0, nb=2.0)
    out = settrinimode(at_rest, 15, machcone=cone)
    assert len(out) == len(at_rest) + 1
    assert out.total_entropy == pytest.approx(at_rest.total_entropy + 250.0, rel=1e-15)
    assert out.nu[-1] == 250.0 and out.nb[-1] == 2.0
    np.testing.assert_array_equal(out.pos[-1], [-3.0, 1.0, 0.2])
    np.testing.assert_allclose(out.u[-1] / out.gamma[-1], [0.8, 0.1, 0.0], rtol=1e-15)
    assert len(set(out.ident)) == len(out)
    np.testing.assert_array_equal(out.nu[:-1], at_rest.nu)
    default = machconeini(at_rest)
    assert default.nu[-1] == MachCone().nu and len(default) == len(at_rest) + 1
    flat = radial_boost(at_rest, 0.0)
    np.testing.assert_array_equal(flat.u, at_rest.u)


def test_boost_errors(pions, at_rest):
    with pytest.raises(ValueError, match="itrinimode 07"):
        settrinimode(at_rest, 7)
    with pytest.raises(ValueError, match=r"\|v\| < 1"):
        MachCone(v=(0.9, 0.5, 0.0))
    two_d, _, _ = to_particles(bjorken_slab(nx=3, ny=3), pions, tempfinal=0.0)
    with pytest.raises(ValueError, match="2\\+1D"):
        machconeini(two_d, MachCone(eta=0.5))
