"""The Monte Carlo Glauber generator against quadrature, published Glauber tables, a brute-force reference and
the conservation of the deposited entropy.

Stochastic checks are seeded; their tolerances are Z_TOL = 5 standard errors of the sampled quantity, except the
comparisons with published tables, whose 3% (and 1 mb for the cross-sections) come from the issue and whose
statistical error is asserted to be well below that.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, special

from spherio_cli.errors import NotAvailableError
from spherio_cli.ic import glauber as g
from spherio_cli.ic import glauber_nuclei as gn

pytestmark = pytest.mark.physics

Z_TOL = 5.0


def rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


# --- cross-section ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("sqrt_s", "published"),
    [
        (200.0, 42.0),  # RHIC Glauber tables (Miller et al., Ann. Rev. Nucl. Part. Sci. 57 (2007) 205)
        (2760.0, 64.0),  # ALICE, Phys. Rev. C 88 (2013) 044909
        (5020.0, 70.0),  # ALICE, Phys. Rev. Lett. 116 (2016) 222302 (70 +- 5 mb): a check, not an input of the fit
    ],
)
def test_sigma_inel_matches_the_published_cross_sections(sqrt_s: float, published: float) -> None:
    assert gn.sigma_inel(sqrt_s) == pytest.approx(published, abs=1.0)


def test_sigma_inel_loizides2018_fit() -> None:
    # Loizides, Kamin, d'Enterria, PRC 97 (2018) 054910: 67.6 +- 0.6 mb at 5.02 TeV (TGlauberMC's default)
    assert gn.sigma_inel(5020.0, fit="loizides2018") == pytest.approx(67.6, abs=0.6)
    assert gn.sigma_inel(200.0, fit="loizides2018") < gn.sigma_inel(2760.0, fit="loizides2018")


def test_sigma_inel_refuses_unknown_fits_and_energies() -> None:
    with pytest.raises(ValueError, match="tables, loizides2018"):
        gn.sigma_inel(200.0, fit="pdg")
    with pytest.raises(ValueError, match="sigma_nn"):
        gn.sigma_inel(5.0)


# --- nuclei -------------------------------------------------------------------------------------------------------


def woods_saxon_moments(R: float, a: float) -> tuple[float, float]:
    """Normalisation int r^2 rho dr and mean r^2 of rho = 1/(1 + exp((r - R)/a)), by quadrature."""
    rho = lambda r: special.expit((R - r) / a)  # noqa: E731
    norm = integrate.quad(lambda r: r * r * rho(r), 0.0, R, epsabs=0)[0]
    norm += integrate.quad(lambda r: r * r * rho(r), R, np.inf, epsabs=0)[0]
    r2 = integrate.quad(lambda r: r**4 * rho(r), 0.0, R, epsabs=0)[0]
    r2 += integrate.quad(lambda r: r**4 * rho(r), R, np.inf, epsabs=0)[0]
    return norm, r2 / norm


@pytest.mark.parametrize("A", [197, 208, 63])
def test_woods_saxon_radii_match_the_density(A: int) -> None:
    R, a = gn.woods_saxon_parameters(A)
    n_nuclei = 200_000 // A
    r = rng(A)
    pos = np.concatenate([gn.sample_nucleus(A, r, d_min=0.0, recenter=False) for _ in range(n_nuclei)])
    radius2 = np.sum(pos**2, axis=1)
    n = radius2.size
    norm, mean_r2 = woods_saxon_moments(R, a)
    # mean r^2 against quadrature, to the standard error of the sample mean
    assert abs(radius2.mean() - mean_r2) < Z_TOL * radius2.std() / math.sqrt(n)
    # the cumulative distribution at radii through the surface and the tail (binomial errors)
    for rc in (R - 3 * a, R, R + 2 * a, R + 6 * a):
        p = integrate.quad(lambda t: t * t * special.expit((R - t) / a), 0.0, rc, epsabs=0)[0] / norm
        assert abs(np.mean(radius2 < rc * rc) - p) < Z_TOL * math.sqrt(p * (1 - p) / n), rc
    # isotropy: <z^2> = <r^2>/3 and <x> = 0
    assert abs(np.mean(pos[:, 2] ** 2) - mean_r2 / 3) < Z_TOL * np.std(pos[:, 2] ** 2) / math.sqrt(n)
    assert abs(np.mean(pos[:, 0])) < Z_TOL * np.std(pos[:, 0]) / math.sqrt(n)


def test_woods_saxon_parameters() -> None:
    assert gn.woods_saxon_parameters(197) == (6.38, 0.535)
    assert gn.woods_saxon_parameters(208) == (6.62, 0.546)
    R, a = gn.woods_saxon_parameters(63)
    assert R == pytest.approx(1.12 * 63 ** (1 / 3) - 0.86 * 63 ** (-1 / 3)) and a == 0.54
    with pytest.raises(NotAvailableError):
        gn.woods_saxon_parameters(4)
    assert gn.sample_nucleus(4, rng(), R=1.5, a=0.3).shape == (4, 3)


def test_minimum_distance_and_recentring() -> None:
    pos = gn.sample_nucleus(208, rng(3), d_min=0.4)
    d2 = np.sum((pos[:, None, :] - pos[None, :, :]) ** 2, axis=2)
    np.fill_diagonal(d2, np.inf)
    assert d2.min() >= 0.4**2
    assert np.abs(pos.mean(axis=0)).max() < 1e-12
    assert np.array_equal(gn.sample_nucleus(1, rng()), np.zeros((1, 3)))


# --- collisions ---------------------------------------------------------------------------------------------------


def brute_force(c: g.Collision) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The slow reference: every pair of the (A, B) distance matrix."""
    dx = c.nucleons_a[:, None, 0] - c.nucleons_b[None, :, 0]
    dy = c.nucleons_a[:, None, 1] - c.nucleons_b[None, :, 1]
    hit = dx**2 + dy**2 < 0.1 * c.sigma_nn / math.pi
    ia, ib = np.nonzero(hit)
    mid = 0.5 * (c.nucleons_a[ia, :2] + c.nucleons_b[ib, :2])
    return hit.sum(axis=1), hit.sum(axis=0), mid


@pytest.mark.parametrize("b", [0.0, 5.0, 11.0])
def test_collision_search_matches_brute_force(b: float) -> None:
    c = g.collide(197, 208, b, 64.0, rng(7))
    ncoll_a, ncoll_b, mid = brute_force(c)
    assert np.array_equal(c.ncoll_a, ncoll_a) and np.array_equal(c.ncoll_b, ncoll_b)
    assert np.array_equal(c.collisions, mid)  # same pair order: A outer, B inner
    assert c.n_part == np.count_nonzero(ncoll_a) + np.count_nonzero(ncoll_b) and c.n_coll == ncoll_a.sum()
    assert np.array_equal(c.participants, np.concatenate([c.nucleons_a[ncoll_a > 0, :2],
                                                          c.nucleons_b[ncoll_b > 0, :2]]))
    # A sits at x = -b/2, B at x = +b/2 (recentred nuclei)
    assert c.nucleons_a[:, 0].mean() == pytest.approx(-b / 2, abs=1e-12)
    assert c.nucleons_b[:, 0].mean() == pytest.approx(b / 2, abs=1e-12)


# Published Glauber values for the 0-5% class: Au+Au at 200 GeV (sigma_NN = 42 mb), PHENIX Glauber,
# <N_part> = 351.4 +- 2.9, <N_coll> = 1065.4 +- 105.3 (PHENIX, Adler et al., Phys. Rev. C 71 (2005) 034908,
# nucl-ex/0409015; STAR uses ~352/~1051); Pb+Pb at 2.76 TeV (64 mb), ALICE, Phys. Rev. C 88 (2013) 044909, Table
# (sharp b, 0-3.50 fm):
# <N_part> = 382.7, <N_coll> = 1685. The b edge of 0-5%: the manual's bim05 = 3.32 fm for Au+Au, ALICE's 3.50 fm.
PUBLISHED_0_5 = {
    "AuAu200": (197, 200.0, 351.4, 1065.4, 3.32),
    "PbPb2760": (208, 2760.0, 382.7, 1685.0, 3.50),
}


@pytest.mark.parametrize("system", list(PUBLISHED_0_5))
def test_npart_ncoll_of_the_0_5_percent_class(system: str) -> None:
    """0-5% by impact parameter: b < b_5%, the b below which lie 5% of this MC's inelastic cross-section
    (:func:`centrality_b`, 4000 events), then b drawn with dP ~ b db in [0, b_5%]."""
    A, sqrt_s, npart_pub, ncoll_pub, b5_pub = PUBLISHED_0_5[system]
    r = rng(11)
    b5 = gn.centrality_b(A, A, sqrt_s, 0.05, rng=r)
    assert b5 == pytest.approx(b5_pub, rel=0.03)
    n = 800
    events = [g.event(79, A, 79, A, sqrt_s, 0.0, b5, r) for _ in range(n)]
    npart = np.array([e.n_part for e in events])
    ncoll = np.array([e.n_coll for e in events])
    for values, published in ((npart, npart_pub), (ncoll, ncoll_pub)):
        error = values.std() / math.sqrt(n)
        assert error < 0.01 * published  # the comparison is not limited by statistics
        assert values.mean() == pytest.approx(published, rel=0.03)


def test_impact_parameter_distribution() -> None:
    """dP ~ b db on [2, 6] fm: b^2 uniform on [4, 36], mean 20, variance 32^2/12 (every event collides there)."""
    r = rng(5)
    n = 400
    b2 = np.array([g.event(79, 197, 79, 197, 200.0, 2.0, 6.0, r).b ** 2 for _ in range(n)])
    assert b2.min() >= 4.0 and b2.max() <= 36.0
    assert abs(b2.mean() - 20.0) < Z_TOL * math.sqrt(32.0**2 / 12 / n)
    assert g.event(29, 63, 29, 63, 200.0, 4.0, 4.0, r).b == 4.0


def test_event_refusals() -> None:
    with pytest.raises(ValueError, match="beyond the reach"):
        g.event(79, 197, 79, 197, 200.0, 30.0, 31.0, rng())
    with pytest.raises(ValueError, match="no collision in 3 events"):
        g.event(1, 1, 79, 197, 200.0, 12.5, 12.5, rng(), max_tries=3)  # p+Au: a nucleon beyond ~11.3 fm needed
    with pytest.raises(ValueError, match="Z <= A"):
        g.event(80, 79, 79, 197, 200.0, 0.0, 1.0, rng())
    with pytest.raises(TypeError, match="Generator"):
        g.event(79, 197, 79, 197, 200.0, 0.0, 1.0, 42)  # type: ignore[arg-type]


def test_seeded_events_are_reproducible() -> None:
    a = g.event(82, 208, 82, 208, 2760.0, 0.0, 10.0, rng(2024))
    b = g.event(82, 208, 82, 208, 2760.0, 0.0, 10.0, rng(2024))
    c = g.event(82, 208, 82, 208, 2760.0, 0.0, 10.0, rng(2025))
    assert a.b == b.b and a.eps2 == b.eps2 and a.psi3 == b.psi3
    for field in ("nucleons_a", "nucleons_b", "ncoll_a", "ncoll_b", "participants", "collisions"):
        assert np.array_equal(getattr(a, field), getattr(b, field)), field
    assert a.b != c.b
    x = np.linspace(-8.0, 8.0, 25)
    assert np.array_equal(g.entropy_density(a, x, x), g.entropy_density(b, x, x))


# --- eccentricities -----------------------------------------------------------------------------------------------


def test_eccentricity_of_simple_shapes() -> None:
    # an ellipse-like cross: eps_2 = (a^2 - c^2)/(a^2 + c^2), Psi_2 along the short axis y
    xy = np.array([[3.0, 0.0], [-3.0, 0.0], [0.0, 1.0], [0.0, -1.0]]) + np.array([0.7, -0.2])  # off the origin
    eps2, psi2 = g.eccentricity(xy, np.ones(4), 2)
    assert eps2 == pytest.approx(8.0 / 10.0, rel=1e-14)
    assert abs(psi2) == pytest.approx(math.pi / 2, rel=1e-14)  # +-pi/2: Psi_2 is defined modulo pi
    # an equilateral triangle: eps_3 = 1, eps_2 = 0
    phi = 2 * math.pi * np.arange(3) / 3
    tri = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    assert g.eccentricity(tri, np.ones(3), 3)[0] == pytest.approx(1.0, rel=1e-14)
    assert g.eccentricity(tri, np.ones(3), 2)[0] == pytest.approx(0.0, abs=1e-14)


def test_eps2_grows_with_b() -> None:
    """Mean eps_2 over 150 Au+Au events at b = 2, 6, 10 fm: strictly increasing, each step beyond 5 standard errors."""
    r = rng(9)
    means, errors = [], []
    for b in (2.0, 6.0, 10.0):
        eps2 = np.array([g.event(79, 197, 79, 197, 200.0, b, b, r).eps2 for _ in range(150)])
        means.append(eps2.mean())
        errors.append(eps2.std() / math.sqrt(eps2.size))
    for k in range(2):
        assert means[k + 1] - means[k] > Z_TOL * math.hypot(errors[k], errors[k + 1]), (means, errors)


# --- entropy density ----------------------------------------------------------------------------------------------


def grid_sum_bound(h: float, width: float, cutoff: float) -> float:
    """Bound on |h_x h_y sum G - 1| for one normalised Gaussian cut at cutoff widths on a uniform grid of spacing h
    covering it: per axis 2 sum_k q^(k^2), q = exp(-2 pi^2 w^2/h^2) (Poisson summation), plus the cut tails,
    erfc(cutoff/sqrt 2) + 2 h g(cutoff w) (g the 1-d Gaussian); (1 + e)^2 - 1 for the product."""
    q = math.exp(-2 * math.pi**2 * width**2 / h**2)
    g1 = math.exp(-0.5 * cutoff**2) / (math.sqrt(2 * math.pi) * width)
    e = 2 * sum(q ** (k * k) for k in range(1, 6)) + special.erfc(cutoff / math.sqrt(2)) + 2 * h * g1
    return (1 + e) ** 2 - 1


@pytest.mark.parametrize("n", [37, 49])  # h = 2/3 fm (the manual's spacing of 25 sites on [-8, 8]) and 0.5 fm
def test_deposited_entropy_is_conserved(n: int) -> None:
    """dx dy sum tau0 s = norm ((1 - alpha)/2 N_part + alpha N_coll) to the grid and cut bound (grid [-12, 12] fm
    holds every source with its 5 widths)."""
    c = g.event(79, 197, 79, 197, 200.0, 0.0, 3.3, rng(1))
    x = np.linspace(-12.0, 12.0, n)
    h = x[1] - x[0]
    xy, _ = g.entropy_sources(c)
    assert np.abs(xy).max() + g.CUTOFF * g.WIDTH < 12.0
    tau0, norm, alpha = 0.6, 20.0, 0.2
    s = g.entropy_density(c, x, x, norm=norm, alpha=alpha, tau0=tau0)
    expected = norm * ((1 - alpha) / 2 * c.n_part + alpha * c.n_coll)
    assert abs(s.sum() * h * h * tau0 / expected - 1) < grid_sum_bound(h, g.WIDTH, g.CUTOFF)


@pytest.mark.parametrize("uniform", [True, False])
def test_deposition_matches_the_dense_sum(uniform: bool) -> None:
    """Both kernels (uniform axes, any increasing axes), cut and windowed, against the full numpy sum over every
    grid point and source; a point misses at most sum_k w_k e^(-cutoff^2/2)/(2 pi w^2) (times norm/tau0)."""
    c = g.event(79, 197, 79, 197, 200.0, 8.0, 8.0, rng(4))
    x = np.linspace(-9.0, 9.0, 31)
    y = np.linspace(-7.0, 7.0, 23)  # the grid need not be square, nor hold every source
    if not uniform:
        x, y = 9.0 * np.sinh(x / 9.0) / math.sinh(1.0), y + 0.1 * np.sin(y)
    norm, tau0, w = 15.0, 0.8, 0.6
    s = g.entropy_density(c, x, y, norm=norm, tau0=tau0, width=w)
    xy, weight = g.entropy_sources(c)
    dx = x[:, None, None] - xy[None, None, :, 0]
    dy = y[None, :, None] - xy[None, None, :, 1]
    dense = norm / tau0 * np.sum(weight * np.exp(-(dx**2 + dy**2) / (2 * w * w)), axis=2) / (2 * math.pi * w * w)
    atol = norm / tau0 * weight.sum() * math.exp(-0.5 * g.CUTOFF**2) / (2 * math.pi * w * w)
    assert np.abs(s - dense).max() <= atol
    assert np.abs(s - dense).max() > 0.0 or atol == 0.0  # the kernel does cut


def test_longitudinal_profile() -> None:
    eta = np.array([-6.0, -3.35, -2.95, 0.0, 1.0, 2.95, 3.35, 6.0])
    h = g.longitudinal_profile(eta)
    assert np.array_equal(h[2:6], np.ones(4))
    assert h[1] == pytest.approx(math.exp(-0.5)) and h[6] == pytest.approx(math.exp(-0.5))
    assert h[0] == h[7] == pytest.approx(math.exp(-0.5 * (3.05 / 0.4) ** 2))
    c = g.event(79, 197, 79, 197, 200.0, 0.0, 3.3, rng(1))
    x = np.linspace(-8.0, 8.0, 25)
    s3 = g.entropy_density_3d(c, x, x, eta)
    assert s3.shape == (25, 25, 8) and np.allclose(s3[:, :, 3], g.entropy_density(c, x, x), rtol=0, atol=0)
