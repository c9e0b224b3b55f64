"""numerics/sph.py: the density and gradient sums against the O(N^2) references, on a uniform lattice against the
kernel's smoothing error (Poisson summation), and independent of the thread count."""

from __future__ import annotations

import numba
import numpy as np
import pytest
from scipy.special import j0

from spherio_cli.numerics import linklist, sph

from ...helpers.points import HET, HXY, clustered, outliers, uniform


def sums(pos: np.ndarray, m: np.ndarray, fb: np.ndarray, dim: int, hxy: float = HXY,
         het: float = HET) -> tuple[np.ndarray, np.ndarray]:
    n = pos.shape[0]
    rho, grad = np.full(n, np.nan), np.full((n, 3), np.nan)
    sph.density(pos, m, hxy, het, dim, rho)
    sph.gradient_sum(pos, m, fb, hxy, het, dim, grad)
    return rho, grad


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("case", [uniform, clustered, outliers])
def test_the_sums_equal_the_brute_force_sums(dim, case):
    rng = np.random.default_rng(20 + dim)
    pos = case(rng, dim)
    n = pos.shape[0]
    m, fb = rng.uniform(0.1, 2.0, n), rng.normal(0.0, 1.0, n)
    rho, grad = sums(pos, m, fb, dim)
    ref_rho = sph.density_reference(pos, m, HXY, HET, dim)
    ref_grad = sph.gradient_sum_reference(pos, m, fb, HXY, HET, dim)
    np.testing.assert_allclose(rho, ref_rho, rtol=1e-12, atol=1e-12 * ref_rho.max())
    np.testing.assert_allclose(grad, ref_grad, rtol=1e-12, atol=1e-12 * np.abs(ref_grad).max())
    assert np.all(grad[:, dim:] == 0.0)
    # with a cell list built once, and with other cell sides
    for k in (1, 2, 3):
        cl = linklist.mklt(pos, HXY, HET, dim, k, False)
        np.testing.assert_allclose(sph.density_with(cl, pos, m, HXY, HET, dim, np.empty(n)), rho, rtol=1e-13)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_no_particle_one_particle_and_a_nan(dim):
    rho, grad = sums(np.zeros((0, 3)), np.zeros(0), np.zeros(0), dim)
    assert rho.size == 0 and grad.shape == (0, 3)
    rho, grad = sums(np.array([[0.3, -2.0, 1.0]]), np.array([2.0]), np.array([5.0]), dim)
    w0 = {1: 2 / 3 / HXY, 2: 10 / (7 * np.pi) / HXY**2, 3: 10 / (7 * np.pi) / HXY**2 * 2 / 3 / HET}[dim]
    assert rho[0] == pytest.approx(2.0 * w0, rel=1e-15) and np.all(grad == 0.0)  # the self term
    # fastmath keeps NaN semantics: a NaN mass spoils its neighbours' sums and nothing else
    pos = np.zeros((3, 3))
    pos[2, 0] = 10.0
    rho, grad = sums(pos, np.array([1.0, np.nan, 1.0]), np.ones(3), dim)
    assert np.isnan(rho[:2]).all() and np.isfinite(rho[2]) and np.isnan(grad[:2, 0]).all()


def test_the_drivers_are_python_functions():
    # a cached @njit driver calling the cached parallel kernels crashed when loaded back from the cache (numba
    # #8578): keep the drivers in Python
    for func in (sph.density, sph.gradient_sum, sph.density_with, sph.gradient_sum_with, sph.cells):
        assert not hasattr(func, "py_func")


def test_shapes_are_checked():
    pos, m = np.zeros((4, 3)), np.ones(4)
    with pytest.raises(ValueError, match="SPH sums"):
        sph.density(pos, m, HXY, HET, 2, np.empty(3))
    with pytest.raises(ValueError, match="SPH sums"):
        sph.gradient_sum(pos, m, np.ones(5), HXY, HET, 2, np.empty((4, 3)))
    with pytest.raises(ValueError, match="SPH sums"):
        sph.gradient_sum(pos, m, m, HXY, HET, 2, np.empty((4, 2)))
    with pytest.raises(ValueError, match="SPH sums"):
        sph.density_with(linklist.mklt(pos[:3], HXY, HET, 2, 2, False), pos, m, HXY, HET, 2, np.empty(4))
    with pytest.raises(ValueError, match="dim is 4"):
        sph.density(pos, m, HXY, HET, 4, np.empty(4))


def square_lattice(dim: int, dx: float, half_width: int) -> np.ndarray:
    axis = np.arange(-half_width, half_width + 1) * dx
    pts = np.stack(np.meshgrid(*([axis] * dim), indexing="ij"), axis=-1).reshape(-1, dim)
    return np.ascontiguousarray(np.column_stack([pts, np.zeros((pts.shape[0], 3 - dim))]))


def poisson_error(ratio: float, dim: int, shells: int = 20, nodes: int = 400) -> float:
    """sum_b dx^D W(x_a - x_b) - 1 on an infinite lattice with h = ratio dx, by Poisson summation: the sum over
    the reciprocal lattice vectors k = 2 pi n / dx, n != 0, of the Fourier transform of W. 1D: W^(k) =
    (sin(kh/2)/(kh/2))^4 (the spline is four unit boxes convolved), zero at every n for integer h/dx. 2D:
    W^(k) = (20/7) int_0^2 q f(q) J0(k h q) dq, by Gauss-Legendre, |n| <= shells (truncation < 1e-7)."""
    if dim == 1:
        n = np.arange(1, 200_001)
        return 2.0 * float(np.sum(np.sinc(n * ratio) ** 4))  # np.sinc(x) = sin(pi x)/(pi x)
    x, w = np.polynomial.legendre.leggauss(nodes)
    q = np.concatenate([(x + 1) / 2, (x + 1) / 2 + 1])
    wq = np.concatenate([w, w]) / 2
    fq = np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, 0.25 * (2 - q) ** 3)
    n1, n2 = np.meshgrid(np.arange(-shells, shells + 1), np.arange(-shells, shells + 1))
    m2 = (n1**2 + n2**2).ravel()
    m2, count = np.unique(m2[(m2 > 0) & (m2 <= shells**2)], return_counts=True)
    what = 20 / 7 * (j0(np.outer(2 * np.pi * ratio * np.sqrt(m2), q)) @ (wq * q * fq))
    return float(count @ what)


@pytest.mark.parametrize("dim", [1, 2])
@pytest.mark.parametrize("ratio", [1.0, 1.5, 2.0, 3.0])
def test_a_uniform_lattice_reproduces_its_density_to_the_kernels_smoothing_error(dim, ratio):
    # m = s0 dx^D on a lattice of spacing dx: sigma*_a = s0 (1 + eps) in the interior (2h from the edges), eps the
    # aliasing error of the lattice sum; 2D (the 2+1D geometry): eps = +8.6e-4, +3.4e-3, -4.2e-5, -2.7e-5 at
    # h/dx = 1, 1.5, 2, 3; 1D: 0 at integer h/dx (partition of unity of the B-spline), 4.1e-3 at 1.5
    dx, s0 = 0.1, 7.5
    h = ratio * dx
    half = int(np.ceil(2 * ratio)) + {1: 6, 2: 3}[dim]
    pos = square_lattice(dim, dx, half)
    n = pos.shape[0]
    rho = np.empty(n)
    sph.density(pos, np.full(n, s0 * dx**dim), h, h, dim, rho)
    interior = np.all(np.abs(pos[:, :dim]) <= (half - 2 * ratio) * dx + 1e-9, axis=1)
    eps = rho[interior] / s0 - 1
    assert interior.sum() >= 9 ** (dim - 1) and np.ptp(eps) < 1e-13  # every interior particle sees the same
    expected = poisson_error(ratio, dim)
    assert eps.mean() == pytest.approx(expected, abs=2e-7 if dim == 2 else 1e-14)
    assert abs(eps.mean()) < {1.0: 1e-3, 1.5: 5e-3, 2.0: 5e-5, 3.0: 3e-5}[ratio]


def test_the_3d_lattice_error_is_the_2d_one_when_het_is_a_multiple_of_the_eta_spacing():
    dx, de, s0 = 0.1, 0.05, 3.0
    axis, eaxis = np.arange(-9, 10) * dx, np.arange(-9, 10) * de
    x, y, e = np.meshgrid(axis, axis, eaxis, indexing="ij")
    pos = np.ascontiguousarray(np.column_stack([x.ravel(), y.ravel(), e.ravel()]))
    n = pos.shape[0]
    rho = np.empty(n)
    sph.density(pos, np.full(n, s0 * dx * dx * de), 0.2, 2 * de, 3, rho)
    inner = (np.abs(pos[:, :2]) <= 0.5 + 1e-9).all(axis=1) & (np.abs(pos[:, 2]) <= 0.25 + 1e-9)
    np.testing.assert_allclose(rho[inner] / s0 - 1, poisson_error(2.0, 2), atol=2e-7)


def test_the_gradient_of_a_linear_field_on_a_lattice():
    # (1/sigma*_a) sum_b m_b (x_b - x_a) grad_a W_ab = (1, 0) up to the lattice error, as int x dW/dx = -1
    dx, s0, h = 0.1, 2.0, 0.3
    pos = square_lattice(2, dx, 10)
    n = pos.shape[0]
    m = np.full(n, s0 * dx * dx)
    rho, g_one = sums(pos, m, np.ones(n), 2, hxy=h)
    _, g_x = sums(pos, m, pos[:, 0].copy(), 2, hxy=h)
    grad = (g_x - pos[:, :1] * g_one) / rho[:, None]
    interior = np.all(np.abs(pos[:, :2]) <= 0.4 + 1e-9, axis=1)
    np.testing.assert_allclose(grad[interior, 0], 1.0, atol=2e-4)  # measured: 1 - 1.2e-4 at h/dx = 3
    np.testing.assert_allclose(grad[interior, 1:], 0.0, atol=1e-12)


@pytest.mark.threads
@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="numba has one thread here (a one-core machine)")
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_one_thread_and_two_threads_agree(dim):
    rng = np.random.default_rng(9)
    pos = np.concatenate([clustered(rng, dim) for _ in range(4)])
    n = pos.shape[0]
    m, fb = rng.uniform(0.1, 2.0, n), rng.normal(0.0, 1.0, n)
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = sums(pos, m, fb, dim)
        numba.set_num_threads(2)
        two = sums(pos, m, fb, dim)
    finally:
        numba.set_num_threads(before)
    for a, b in zip(one, two, strict=True):
        # each particle's sum runs over its neighbours in one order whatever the threads: in fact bit for bit
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=0)


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("case", [uniform, clustered, outliers])
def test_the_symmetric_sum_equals_its_brute_force_form_and_is_antisymmetric(dim, case):
    """sum_b m_b (f_a + f_b) grad_a W_ab (one pass) = f_a gradient_sum(m, 1)_a + gradient_sum(m, f)_a by the O(N^2)
    references, and sum_a m_a out_a = 0 (the pairs cancel: momentum conservation of the EOM)."""
    rng = np.random.default_rng(40 + dim)
    pos = case(rng, dim)
    n = pos.shape[0]
    m, fb = rng.uniform(0.1, 2.0, n), rng.uniform(0.1, 2.0, n)
    cl = sph.cells(pos, HXY, HET, dim)
    got = sph.symmetric_gradient_sum_with(cl, pos, m, fb, HXY, HET, dim, np.full((n, 3), np.nan))
    ref = (fb[:, None] * sph.gradient_sum_reference(pos, m, np.ones(n), HXY, HET, dim)
           + sph.gradient_sum_reference(pos, m, fb, HXY, HET, dim))
    scale = np.abs(ref).max()
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * scale)
    assert np.all(got[:, dim:] == 0.0)
    assert np.all(np.abs(np.sum(m[:, None] * got, axis=0)) < 1e-12 * np.sum(m[:, None] * np.abs(got)))
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = sph.symmetric_gradient_sum_with(cl, pos, m, fb, HXY, HET, dim, np.empty((n, 3)))
    finally:
        numba.set_num_threads(before)
    assert np.array_equal(one, got)  # the same neighbour order whatever the threads


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_the_pairs_cover_every_particle_once_within_one_cell(dim):
    """The kernels run over _pairs(cell): (a, a + 1) of one cell, or (a, a) for the last of a cell with an odd
    count; every sorted index is in exactly one pair, so every particle's output is written once."""
    rng = np.random.default_rng(70 + dim)
    pos = np.concatenate([clustered(rng, dim), outliers(rng, dim)])
    cell = sph.cells(pos, HXY, HET, dim)[1]
    pairs = sph._pairs(cell)
    a, b = pairs[:, 0], pairs[:, 1]
    assert np.all(cell[a] == cell[b]) and np.all((b == a) | (b == a + 1))
    covered = np.concatenate([a, b[b != a]])
    assert np.array_equal(np.sort(covered), np.arange(pos.shape[0]))
    counts = np.bincount(cell)
    alone = a[b == a]
    assert np.array_equal(np.sort(cell[alone]), np.flatnonzero(counts % 2 == 1))  # one alone per odd cell


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("case", [uniform, clustered])
def test_the_viscous_sums_equal_their_pair_by_pair_forms(dim, case):
    """viscous_sums_with against the O(N^2) numpy forms of its docstring, from _pair_reference's grad_a W_ab:
    gradu = sum_b (m_b/sigma*_b) (u_b - u_a) grad_a W_ab, dsig = sum_b m_b (v_a - v_b) . grad_a W_ab and force_i =
    sum_b m_b (y_a^{ji} + y_b^{ji}) d_j W_ab; and force is antisymmetric (sum_a m_a force_a = 0)."""
    rng = np.random.default_rng(90 + dim)
    pos = case(rng, dim)
    n, tau = pos.shape[0], 1.7
    m, sigma = rng.uniform(0.1, 2.0, n), rng.uniform(0.5, 2.0, n)
    u = rng.normal(0.0, 0.5, (n, 3))
    if dim == 2:
        u[:, 2] = 0.0
    nc = dim  # velocity components and gradient directions: (x, y) or (x, y, eta)
    y = rng.normal(0.0, 1.0, (n, nc * nc))
    gradu, dsig, force = sph.viscous_sums_with(sph.cells(pos, HXY, HET, dim), pos, m, sigma, u, y, HXY, dim, HET,
                                               tau)
    gw = sph._pair_reference(pos, HXY, HET, dim)[1][..., :nc]  # (N, N, nc) grad_a W_ab
    v = u / np.sqrt(1.0 + np.sum(u**2, axis=1))[:, None]
    v[:, 2] /= tau
    du = u[None, :, :nc] - u[:, None, :nc]  # u_b - u_a, (a, b, component)
    want_gradu = np.einsum("b,abc,abj->acj", m / sigma, du, gw).reshape(n, nc * nc)
    want_dsig = np.einsum("b,abj,abj->a", m, v[:, None, :nc] - v[None, :, :nc], gw)
    yy = y.reshape(n, nc, nc)  # y^{ji} at nc j + i
    want_force = np.einsum("b,abji,abj->ai", m, yy[:, None] + yy[None, :], gw)
    for got, want in ((gradu, want_gradu), (dsig, want_dsig), (force[:, :nc], want_force)):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
    assert np.all(force[:, nc:] == 0.0)
    assert np.all(np.abs(np.sum(m[:, None] * force, axis=0)) < 1e-12 * np.sum(m[:, None] * np.abs(force)))
