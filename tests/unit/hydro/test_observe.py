"""hydro/observe.py: itrobmode's instants and kinds, the SPH interpolation at points against its O(M N) reference and
on a lattice (partition of unity, linear fields), the snapshot profiles and their text files, tranisotropy()'s
momentum anisotropy and fldobsrv()'s alpha distribution."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.hydro import observe
from spherio_cli.numerics import sph
from spherio_cli.output import trobsrv

HXY, HET = 0.5, 0.4


def test_the_instants_of_each_mode():
    assert observe.instants(0, 0.6, 20.0) == []
    for mode in (1, 8, 12, 15):
        assert observe.instants(mode, 0.6, 20.0) == [1.0, 3.0, 5.0, 10.0]
    for mode in (2, 13, 14):
        assert observe.instants(mode, 0.6, 6.5) == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        assert observe.instants(mode, 1.0, 6.0) == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    assert observe.instants(9, 0.6, 20.0) == [1.0, 4.0, 7.0, 10.0]
    # only the instants inside [tau0, tau_end]
    assert observe.instants(1, 2.0, 6.0) == [3.0, 5.0]
    assert observe.instants(9, 1.5, 7.0) == [4.0, 7.0]
    assert observe.instants(2, 7.2, 7.9) == []
    assert observe.instants(1, 11.0, 20.0) == []
    with pytest.raises(ValueError, match="itrobmode 05"):
        observe.instants(5, 0.6, 10.0)


def test_the_kinds_of_each_mode():
    assert set(observe.KIND) == {0, 1, 2, 8, 9, 12, 13, 14, 15}
    assert observe.KIND[0] == ()
    assert observe.KIND[1] == observe.KIND[2] == ("axes",)
    assert observe.KIND[8] == observe.KIND[15] == ("plane", "particles")
    assert observe.KIND[9] == ("particles",)
    assert observe.KIND[12] == observe.KIND[14] == ("plane",)
    assert observe.KIND[13] == ("axes", "particles")


def cloud(rng: np.random.Generator, n: int, dim: int, outlier: bool = False) -> np.ndarray:
    """Clustered particles: two Gaussian blobs and a uniform background (and a far outlier)."""
    pos = np.concatenate([rng.normal([0.0, 0.0, 0.0], [1.0, 0.7, 0.8], (n // 2, 3)),
                          rng.normal([1.5, -1.0, 0.5], [0.3, 0.3, 0.2], (n // 4, 3)),
                          rng.uniform(-3.0, 3.0, (n - n // 2 - n // 4, 3))])
    if outlier:
        pos[-1] = [1e6, -3e5, 40.0]
    pos[:, dim:] = 0.0
    return pos


def state(rng: np.random.Generator, pos: np.ndarray, dim: int) -> tuple[np.ndarray, np.ndarray, dict]:
    n = pos.shape[0]
    nu = rng.uniform(0.1, 2.0, n)
    sigma = np.empty(n)
    sph.density(pos, nu, HXY, HET, dim, sigma)
    fields = {"s": rng.uniform(1.0, 20.0, n), "T": rng.uniform(0.1, 0.4, n), "ux": rng.normal(0.0, 0.5, n)}
    return nu, sigma, fields


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("outlier", [False, True])
def test_interpolation_equals_the_brute_force_sum(dim, outlier):
    rng = np.random.default_rng(10 * dim + outlier)
    pos = cloud(rng, 1500, dim, outlier)
    nu, sigma, fields = state(rng, pos, dim)
    # points inside, at the particles themselves, outside the particles' box, and far away
    pts = np.concatenate([rng.uniform(-3.5, 3.5, (400, 3)), pos[:50], [[50.0, 0.0, 0.0], [0.0, -1e7, 3.0],
                                                                     [1e6, -3e5, 40.0], [1e300, 0.0, -1e300]]])
    got = observe.interpolate(pts, pos, nu, sigma, fields, HXY, HET, dim)
    ref = observe.interpolate_reference(pts, pos, nu, sigma, fields, HXY, HET, dim)
    assert list(got) == ["sigma", "s", "T", "ux"]
    for name in got:
        assert got[name].shape == (pts.shape[0],)
        np.testing.assert_allclose(got[name], ref[name], rtol=1e-12, atol=1e-12 * np.abs(ref[name]).max())
    assert got["s"][-1] == 0.0 and got["sigma"][-4] == 0.0
    assert np.abs(got["sigma"]).max() > 0.0
    # at a particle, sigma is the SPH density sum (its self term included)
    np.testing.assert_allclose(got["sigma"][400:450], sigma[:50], rtol=1e-12)


def test_in_two_dimensions_the_eta_coordinates_are_ignored():
    rng = np.random.default_rng(3)
    pos = cloud(rng, 600, 2)
    nu, sigma, fields = state(rng, pos, 2)
    pts = rng.uniform(-3.0, 3.0, (100, 3))
    flat = pts.copy()
    flat[:, 2] = 0.0
    moved = pos.copy()
    moved[:, 2] = rng.normal(0.0, 5.0, pos.shape[0])
    a = observe.interpolate(pts, moved, nu, sigma, fields, HXY, HET, 2)
    b = observe.interpolate(flat, pos, nu, sigma, fields, HXY, HET, 2)
    for name in a:
        np.testing.assert_array_equal(a[name], b[name])


def test_no_particles_or_no_points():
    empty = observe.interpolate(np.zeros((3, 3)), np.zeros((0, 3)), np.zeros(0), np.zeros(0), {"T": np.zeros(0)},
                                HXY, HET, 2)
    assert set(empty) == {"sigma", "T"} and np.all(empty["T"] == 0.0) and empty["T"].shape == (3,)
    none = observe.interpolate(np.zeros((0, 3)), np.zeros((2, 3)), np.ones(2), np.ones(2), {}, HXY, HET, 3)
    assert none["sigma"].shape == (0,)
    with pytest.raises(ValueError, match="sigma"):
        observe.interpolate(np.zeros((1, 3)), np.zeros((2, 3)), np.ones(2), np.ones(2), {"sigma": np.ones(2)},
                            HXY, HET, 2)
    with pytest.raises(ValueError, match="shape"):
        observe.interpolate(np.zeros((1, 3)), np.zeros((2, 3)), np.ones(2), np.ones(2), {"T": np.ones(3)},
                            HXY, HET, 2)


def lattice(dim: int, n: int = 16) -> np.ndarray:
    """A uniform lattice of spacing h/2 (hxy/2 across, het/2 along eta)."""
    g = np.arange(-n, n + 1) * HXY / 2
    if dim == 2:
        x, y = np.meshgrid(g, g, indexing="ij")
        return np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    ge = np.arange(-n, n + 1) * HET / 2
    x, y, e = np.meshgrid(g, g, ge, indexing="ij")
    return np.column_stack([x.ravel(), y.ravel(), e.ravel()])


@pytest.mark.parametrize("dim", [2, 3])
def test_a_constant_and_a_linear_field_are_reproduced_on_a_lattice(dim):
    pos = lattice(dim)
    n = pos.shape[0]
    nu = np.full(n, 0.37)
    sigma = np.empty(n)
    sph.density(pos, nu, HXY, HET, dim, sigma)
    rng = np.random.default_rng(7)
    m = 300
    # 4h inside the lattice's edge, where the particles' sigma* have all their neighbours
    pts = np.column_stack([rng.uniform(-2.0, 2.0, m), rng.uniform(-2.0, 2.0, m),
                           rng.uniform(-1.6, 1.6, m) if dim == 3 else np.zeros(m)])
    got = observe.interpolate(pts, pos, nu, sigma, {"one": np.ones(n), "x": pos[:, 0], "y": pos[:, 1]},
                              HXY, HET, dim)
    assert np.abs(got["one"] - 1.0).max() < 1e-3  # partition of unity, cubic spline at h/dx = 2
    assert np.abs(got["x"] - pts[:, 0]).max() < 1e-3  # fm
    assert np.abs(got["y"] - pts[:, 1]).max() < 1e-3
    # sigma at a point is the particle density times nu: nu / (dx dy [deta])
    cell = (HXY / 2) ** 2 * (HET / 2 if dim == 3 else 1.0)
    np.testing.assert_allclose(got["sigma"], 0.37 / cell, rtol=1e-3)


def test_the_axes_profiles():
    rng = np.random.default_rng(11)
    pos = cloud(rng, 800, 2)
    nu, sigma, fields = state(rng, pos, 2)
    snap = observe.profiles(1, 1.0, pos, nu, sigma, fields, HXY, HET, 2)
    assert list(snap) == ["x_axis", "y_axis"]
    step = HXY / 2
    top = np.ceil(np.abs(pos[:, :2]).max() / step) * step
    x = snap["x_axis"]["x"]
    np.testing.assert_allclose(x[[0, -1]], [-top, top])
    np.testing.assert_allclose(np.diff(x), step)
    assert np.any(x == 0.0)
    assert list(snap["x_axis"]) == ["x", "sigma", "s", "T", "ux"]
    assert list(snap["y_axis"]) == ["y", "sigma", "s", "T", "ux"]
    pts = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    ref = observe.interpolate(pts, pos, nu, sigma, fields, HXY, HET, 2)
    for name in ref:
        np.testing.assert_array_equal(snap["x_axis"][name], ref[name])
    pts = np.column_stack([np.zeros_like(x), x, np.zeros_like(x)])
    ref = observe.interpolate(pts, pos, nu, sigma, fields, HXY, HET, 2)
    np.testing.assert_array_equal(snap["y_axis"]["T"], ref["T"])
    # explicit extent and step
    snap = observe.profiles(2, 2.0, pos, nu, sigma, fields, HXY, HET, 2, extent=1.0, step=0.5)
    np.testing.assert_allclose(snap["y_axis"]["y"], [-1.0, -0.5, 0.0, 0.5, 1.0])
    assert observe.profiles(0, 1.0, pos, nu, sigma, fields, HXY, HET, 2) == {}


def test_the_plane_and_particle_profiles():
    rng = np.random.default_rng(12)
    pos = cloud(rng, 800, 3)
    nu, sigma, fields = state(rng, pos, 3)
    snap = observe.profiles(8, 1.0, pos, nu, sigma, fields, HXY, HET, 3, extent=2.0, step=0.4)
    assert list(snap) == ["plane", "particles"]
    plane = snap["plane"]
    assert plane["x"].shape == plane["y"].shape == (11,)
    assert plane["T"].shape == plane["sigma"].shape == (11, 11)
    i, j = 3, 8
    one = observe.interpolate(np.array([[plane["x"][i], plane["y"][j], 0.0]]), pos, nu, sigma, fields, HXY, HET, 3)
    assert plane["T"][i, j] == pytest.approx(one["T"][0], rel=1e-13)
    raw = snap["particles"]
    assert list(raw) == ["x", "y", "eta", "r", "nu", "sigma", "s", "T", "ux"]
    np.testing.assert_array_equal(raw["eta"], pos[:, 2])
    np.testing.assert_allclose(raw["r"], np.hypot(pos[:, 0], pos[:, 1]))
    np.testing.assert_array_equal(raw["T"], fields["T"])
    assert raw["T"] is not fields["T"]
    assert list(observe.profiles(9, 1.0, pos, nu, sigma, fields, HXY, HET, 3)) == ["particles"]
    assert list(observe.profiles(13, 1.0, pos, nu, sigma, fields, HXY, HET, 3)) == ["x_axis", "y_axis", "particles"]


def test_the_profile_files(tmp_path):
    rng = np.random.default_rng(13)
    pos = cloud(rng, 400, 2)
    nu, sigma, fields = state(rng, pos, 2)
    fields = {"T": fields["T"], "e": rng.uniform(0.5, 5.0, 400), "custom": np.ones(400)}
    snap = observe.profiles(13, 1.0, pos, nu, sigma, fields, HXY, HET, 2, extent=2.0, step=0.5)
    folder = tmp_path / "out" / "trobsrv"
    paths = trobsrv.write_profiles(folder, 1.0, snap)
    assert [p.name for p in paths] == ["trobsrv-tau01.000-x_axis.dat", "trobsrv-tau01.000-y_axis.dat",
                                       "trobsrv-tau01.000-particles.dat"]
    lines = paths[0].read_text().splitlines()
    assert lines[0] == "# x[fm] sigma[fm^-2] T[GeV] e[GeV/fm^3] custom"
    data = np.loadtxt(paths[0])
    assert data.shape == (9, 5)
    np.testing.assert_allclose(data[:, 0], snap["x_axis"]["x"])
    np.testing.assert_allclose(data[:, 2], snap["x_axis"]["T"], rtol=1e-10)
    raw = np.loadtxt(paths[2])
    assert raw.shape == (400, 9)
    np.testing.assert_allclose(raw[:, 7], fields["e"], rtol=1e-10)
    assert trobsrv.write_profiles(folder, 10.0, {"x_axis": snap["x_axis"]})[0].name == "trobsrv-tau10.000-x_axis.dat"
    assert not list(folder.glob(".*part"))
    # the plane: rows x y fields, x outer, a blank line after each x
    plane = observe.profiles(12, 3.0, pos, nu, sigma, fields, HXY, HET, 2, extent=1.0, step=0.5)
    (path,) = trobsrv.write_profiles(folder, 3.0, plane)
    assert path.name == "trobsrv-tau03.000-plane.dat"
    text = path.read_text()
    assert text.splitlines()[0] == "# x[fm] y[fm] sigma[fm^-2] T[GeV] e[GeV/fm^3] custom"
    assert text.count("\n\n") == 4
    data = np.loadtxt(path)
    assert data.shape == (25, 6)
    np.testing.assert_allclose(data[:, 0], np.repeat(plane["plane"]["x"], 5))
    np.testing.assert_allclose(data[:, 1], np.tile(plane["plane"]["y"], 5))
    np.testing.assert_allclose(data[:, 3], plane["plane"]["T"].ravel(), rtol=1e-10)


def test_momentum_anisotropy():
    rng = np.random.default_rng(14)
    n = 200
    e, P = rng.uniform(1.0, 10.0, n), rng.uniform(0.3, 3.0, n)
    nu, sigma = rng.uniform(0.1, 1.0, n), rng.uniform(1.0, 5.0, n)
    u = np.zeros((n, 3))
    g = np.ones(n)
    assert observe.momentum_anisotropy(e, P, u, g, nu, sigma) == 0.0  # at rest
    # isotropic flow: every particle paired with a copy whose u^x and u^y are swapped
    u[:, 0], u[:, 1], u[:, 2] = rng.normal(0.0, 0.6, n), rng.normal(0.0, 0.6, n), rng.normal(0.0, 0.3, n)
    u2 = np.concatenate([u, u[:, [1, 0, 2]]])
    g2 = np.sqrt(1.0 + np.sum(u2**2, axis=1))
    two = np.concatenate
    eps = observe.momentum_anisotropy(two([e, e]), two([P, P]), u2, g2, two([nu, nu]), two([sigma, sigma]))
    assert abs(eps) < 1e-15
    # only u^x: by hand, T^xx - T^yy = (e + P) ux^2, T^xx + T^yy = (e + P) ux^2 + 2 P
    ux = np.array([0.5, 1.0])
    uu = np.column_stack([ux, np.zeros(2), np.zeros(2)])
    ee, pp, vnu, vsig = np.array([3.0, 6.0]), np.array([1.0, 2.0]), np.array([1.0, 2.0]), np.array([2.0, 4.0])
    v = vnu / vsig
    want = np.sum(v * (ee + pp) * ux**2) / np.sum(v * ((ee + pp) * ux**2 + 2 * pp))
    got = observe.momentum_anisotropy(ee, pp, uu, np.sqrt(1 + ux**2), vnu, vsig)
    assert got > 0.0
    assert got == pytest.approx(want, rel=1e-14)
    assert got == pytest.approx((0.5 * 4 * 0.25 + 0.5 * 8) / (0.5 * (4 * 0.25 + 2) + 0.5 * (8 + 4)), rel=1e-14)


def test_the_alpha_distribution():
    rng = np.random.default_rng(15)
    n = 1000
    eta = rng.uniform(-2.0, 2.0, n)
    alpha = rng.normal(0.0, 1.5, n)
    beta, phi = rng.uniform(0.0, 1.0, n), rng.uniform(0.0, 2 * np.pi, n)
    # u^tau = cosh(alpha - eta) cosh(beta), tau u^eta = sinh(alpha - eta) cosh(beta), u_T = sinh(beta)
    u = np.column_stack([np.sinh(beta) * np.cos(phi), np.sinh(beta) * np.sin(phi),
                         np.sinh(alpha - eta) * np.cosh(beta)])
    gamma = np.cosh(alpha - eta) * np.cosh(beta)
    pos = np.column_stack([rng.normal(0.0, 1.0, n), rng.normal(0.0, 1.0, n), eta])
    nu = rng.uniform(0.1, 1.0, n)
    np.testing.assert_allclose(observe.fluid_rapidity(u, gamma, pos, 3), alpha, atol=1e-12)
    edges, weights = observe.alpha_distribution(u, gamma, pos, nu, 2.0, 3, bins=np.linspace(-6.0, 6.0, 25))
    want, _ = np.histogram(alpha, bins=edges, weights=nu)
    np.testing.assert_allclose(weights, want, rtol=1e-12)
    assert weights.sum() == pytest.approx(nu.sum(), rel=1e-12)
    # Bjorken flow in 3+1D: alpha = eta_s
    u0 = u.copy()
    u0[:, 2] = 0.0
    g0 = np.sqrt(1.0 + np.sum(u0**2, axis=1))
    edges, weights = observe.alpha_distribution(u0, g0, pos, nu, 2.0, 3, bins=8, span=(-2.0, 2.0))
    np.testing.assert_allclose(weights, np.histogram(eta, bins=8, range=(-2.0, 2.0), weights=nu)[0], rtol=1e-12)
    # 2+1D: a single bin at 0 holding the whole entropy (per unit eta)
    pos2 = pos.copy()
    pos2[:, 2] = 0.0
    edges, weights = observe.alpha_distribution(u0, g0, pos2, nu, 2.0, 2)
    np.testing.assert_array_equal(edges, [-0.5, 0.5])
    assert weights == pytest.approx([nu.sum()], rel=1e-14)
    edges, weights = observe.alpha_distribution(u0, g0, pos2, nu, 2.0, 2, bins=np.array([-1.0, -0.1, 0.1, 1.0]))
    assert weights == pytest.approx([0.0, nu.sum(), 0.0], rel=1e-14)


def test_the_alpha_distribution_file(tmp_path):
    edges, weights = np.array([-1.0, 0.0, 2.0]), np.array([3.0, 4.0])
    path = trobsrv.write_alpha_distribution(tmp_path, 0.6, edges, weights, tag="fldobsrv_fin")
    assert path.name == "fldobsrv_fin-tau00.600.dat"
    assert path.read_text().splitlines()[0] == "# alpha_lo[1] alpha_hi[1] nu[1] dnu/dalpha[1]"
    np.testing.assert_allclose(np.loadtxt(path), [[-1.0, 0.0, 3.0, 3.0], [0.0, 2.0, 4.0, 2.0]])
