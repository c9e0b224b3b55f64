"""numerics/kernel.py: krln(), the cubic spline W(r; h) and its gradient (PHYSICS.md 1.1), by quadrature (scipy)
and finite differences; the factorised 3+1D kernel W_2D(hxy) W_1D(het)."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from scipy.integrate import quad

from spherio_cli.numerics import kernel

SPHERE = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}  # area of the unit sphere in D dimensions


def radial(func, h: float, dim: int, power: int = 0) -> float:
    """int d^D r  r^power func(r) for a radial func, split at the joints r = h, 2h (polynomial pieces: the
    21-point Gauss-Kronrod rule of quad is exact on each)."""
    def integrand(r: float) -> float:
        return SPHERE[dim] * r ** (dim - 1 + power) * func(r)

    return sum(quad(integrand, a, b, epsabs=1e-14, epsrel=1e-12)[0] for a, b in ((0, h), (h, 2 * h)))


def gauss_grid(half: tuple[float, ...], nodes: int = 16) -> tuple[list[np.ndarray], np.ndarray]:
    """Tensor Gauss-Legendre nodes and weights on prod [-2 a, 2 a] (a in half), each axis split at -a, 0, a."""
    x, wq = np.polynomial.legendre.leggauss(nodes)
    axes, weights = [], []
    for a in half:
        pts = np.concatenate([lo + (x + 1) * a / 2 for lo in (-2 * a, -a, 0.0, a)])
        axes.append(pts)
        weights.append(np.tile(wq * a / 2, 4))
    mesh = np.meshgrid(*axes, indexing="ij")
    wt = np.ones_like(mesh[0])
    for k, wk in enumerate(weights):
        shape = [1] * len(half)
        shape[k] = -1
        wt = wt * wk.reshape(shape)
    return [m.ravel() for m in mesh], wt.ravel()


def test_values_are_pinned():
    assert [kernel.f(q) for q in (0.0, 0.5, 1.0, 1.5, 2.0, 2.5)] == [1.0, 0.71875, 0.25, 0.03125, 0.0, 0.0]
    assert kernel.dfdq(1.0) == -0.75 and kernel.g(0.0) == -3.0 and kernel.dfdq(2.0) == 0.0
    assert kernel.N1 == 2 / 3 and kernel.N2 == 10 / (7 * math.pi) and kernel.N3 == 1 / math.pi
    h = 0.3
    assert kernel.w(0.0, h, 2) == pytest.approx(10 / (7 * math.pi) / h**2, rel=1e-15)
    assert kernel.w(0.0, h, 3) == pytest.approx(1 / math.pi / h**3, rel=1e-15)
    assert kernel.pair_w(0.1, 0.2, 0.3, h, 0.5, 3) == pytest.approx(
        kernel.w(math.hypot(0.1, 0.2) / h, h, 2) * kernel.w(0.3 / 0.5, 0.5, 1), rel=1e-15)


def test_the_spline_is_twice_continuously_differentiable_at_its_joints():
    for q in (1.0, 2.0):
        for fn in (kernel.f, kernel.dfdq):
            assert fn(q - 1e-12) == pytest.approx(fn(q + 1e-12), abs=1e-11)
        second = [(kernel.dfdq(q + s + 1e-7) - kernel.dfdq(q + s - 1e-7)) / 2e-7 for s in (-1e-4, 1e-4)]
        assert second[0] == pytest.approx(second[1], abs=1e-3)  # f'' = -3 + 9q/2 = 1.5 at q = 1, 0 at q = 2


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_normalisation_second_moment_and_gradient_moment_by_radial_quadrature(dim):
    h = 0.37
    assert radial(lambda r: kernel.w(r / h, h, dim), h, dim) == pytest.approx(1.0, abs=1e-13)
    # int x^2 W d^D r = (1/D) int r^2 W: exactly h^2 (1/3, 31/98, 3/10), from the polynomial pieces by hand
    second = {1: Fraction(1, 3), 2: Fraction(31, 98), 3: Fraction(3, 10)}[dim]
    assert radial(lambda r: kernel.w(r / h, h, dim), h, dim, power=2) / dim == pytest.approx(
        float(second) * h**2, rel=1e-13)
    # int x dW/dx d^D r = (1/D) int r dW/dr = -1 (by parts, from the normalisation): grad W's normalisation
    assert radial(lambda r: kernel.dw(r / h, h, dim), h, dim, power=1) / dim == pytest.approx(-1.0, abs=1e-13)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_the_isotropic_kernel_and_its_gradient_on_a_cartesian_grid(dim):
    h = 0.37
    coords, wt = gauss_grid((h,) * dim, nodes=16 if dim < 3 else 12)
    r = np.sqrt(sum(c**2 for c in coords))
    wv = np.vectorize(lambda rr: kernel.w(rr / h, h, dim))(r)
    gr = np.vectorize(lambda rr: kernel.dwr(rr / h, h, dim))(r)
    # the joints are circles and spheres, not grid lines: the tensor rule is good to ~1e-7 (W), ~3e-6 (x dW/dx)
    assert wt @ wv == pytest.approx(1.0, abs={1: 1e-14, 2: 1e-6, 3: 1e-6}[dim])
    for c in coords:  # int grad W = 0, and int x_k dW/dx_k = -1
        assert abs(wt @ (gr * c)) < 1e-12
        assert wt @ (gr * c * c) == pytest.approx(-1.0, abs={1: 1e-13, 2: 5e-6, 3: 1e-5}[dim])


def test_the_factorised_3d_kernel_integrates_to_one_over_x_y_eta():
    hxy, het = 0.7, 0.2
    w2 = radial(lambda r: kernel.w(r / hxy, hxy, 2), hxy, 2)
    w1 = radial(lambda r: kernel.w(r / het, het, 1), het, 1)
    assert w2 * w1 == pytest.approx(1.0, abs=1e-13)
    (x, y, e), wt = gauss_grid((hxy, hxy, het), nodes=12)
    wv, gv = kernel.krln(np.column_stack([x, y, e]), hxy, het, 3)
    assert wt @ wv == pytest.approx(1.0, abs=1e-6)
    for k, c in enumerate((x, y, e)):
        assert abs(wt @ gv[:, k]) < 1e-12
        assert wt @ (gv[:, k] * c) == pytest.approx(-1.0, abs=3e-5)  # 1e-5 from the circles r_perp = hxy, 2 hxy
    # the support is the cylinder |r_perp| < 2 hxy, |d eta| < 2 het
    assert kernel.pair_w(0.0, 0.0, 2 * het, hxy, het, 3) == 0.0
    assert kernel.pair_w(2 * hxy, 0.0, 0.0, hxy, het, 3) == 0.0
    assert kernel.pair_w(1.99 * hxy, 0.0, 1.99 * het, hxy, het, 3) > 0.0


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_the_pair_gradient_is_the_finite_difference_of_the_pair_kernel(dim):
    rng = np.random.default_rng(7)
    hxy, het = 0.4, 0.25
    sep = rng.uniform(-2.2, 2.2, (400, 3)) * np.array([hxy, hxy, het])
    wv, gv = kernel.krln(sep, hxy, het, dim)
    eps = 1e-6 * np.array([hxy, hxy, het])
    fd = np.zeros_like(gv)
    for k in range({1: 1, 2: 2, 3: 3}[dim]):
        step = np.zeros(3)
        step[k] = eps[k]
        up, down = kernel.krln(sep + step, hxy, het, dim)[0], kernel.krln(sep - step, hxy, het, dim)[0]
        fd[:, k] = (up - down) / (2 * eps[k])
    scale = np.abs(gv).max()
    np.testing.assert_allclose(gv, fd, rtol=0, atol=1e-7 * scale)
    assert np.all(gv[:, dim:] == 0.0)  # components the geometry does not use
    np.testing.assert_array_equal(wv, [kernel.pair_w(*s, hxy, het, dim) for s in sep])
    # the self pair: W(0) and no gradient
    w0, g0 = kernel.krln(np.zeros((1, 3)), hxy, het, dim)
    assert w0[0] > 0 and np.all(g0 == 0.0)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_dw_is_the_radial_derivative_and_dwr_its_ratio_to_r(dim):
    h = 0.3
    for q in np.linspace(0.01, 2.1, 37):
        r = q * h
        fd = (kernel.w((r + 1e-7) / h, h, dim) - kernel.w((r - 1e-7) / h, h, dim)) / 2e-7
        assert kernel.dw(q, h, dim) == pytest.approx(fd, abs=1e-6 / h ** (dim + 1))
        assert kernel.dwr(q, h, dim) * r == pytest.approx(kernel.dw(q, h, dim), rel=1e-14, abs=1e-300)
