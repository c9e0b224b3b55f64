"""The per-particle pieces of the viscous EOM (hydro.viscous, findbt.solve_viscous) in 3+1D Milne coordinates: the
reconstruction of pi^{mu nu} from its five evolved components, findbt's viscous variant, and the Milne connection
terms of the relaxation equation, checked against the constraints they must keep (PHYSICS-viscous V1.1, V1.2)."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.eos import build
from spherio_cli.hydro import findbt
from spherio_cli.hydro.transport import Transport, coefficients
from spherio_cli.hydro.viscous import ETA4, _full_pi, _rates
from spherio_cli.options import loads
from spherio_cli.state.surface import shear_tensor

METRIC = np.diag(ETA4)


@pytest.fixture(scope="module")
def pions():
    return build(loads("set ieos 04", "x.optns")).kernel()


def random_state(rng: np.random.Generator, n: int, eta: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """u (n, 3) = u^x, u^y, tau u^eta and the five evolved shear columns (GeV/fm^3), the eta ones 0 unless ``eta``."""
    u = rng.normal(scale=0.8, size=(n, 3))
    shear = rng.normal(scale=0.05, size=(n, 5))
    if not eta:
        u[:, 2] = 0.0
        shear[:, 3:] = 0.0
    return u, shear


def test_the_reconstruction_is_orthogonal_traceless_and_the_surface_s():
    """_full_pi (the EOM's) and state.surface.shear_tensor (the freeze-out's, written apart) give the same pi^{mu nu},
    with u_mu pi^{mu nu} = 0 and pi^mu_mu = 0 to round-off, at flows with tau u^eta up to ~2."""
    rng = np.random.default_rng(3)
    u, shear = random_state(rng, 200)
    ref = shear_tensor(u, shear)
    for i in range(len(u)):
        g = float(np.sqrt(1.0 + u[i] @ u[i]))
        full = _full_pi(u[i, 0], u[i, 1], u[i, 2], g, *shear[i])
        np.testing.assert_allclose(full, ref[i], rtol=0, atol=1e-13)
        u4 = np.array([g, *u[i]])
        assert np.abs(u4 @ METRIC @ full).max() < 1e-13 * max(1.0, np.abs(full).max() * g)
        assert abs(np.trace(METRIC @ full)) < 1e-13
        np.testing.assert_array_equal(full, full.T)


@pytest.mark.parametrize("eta", [True, False])
def test_findbt_viscous_round_trip(pions, eta):
    """u -> T^{tau i} = (w + Pi) gamma u^i + pi^{tau i} (numpy, from the surface's reconstruction) -> u by
    findbt.solve_viscous, to 1e-10; in 2+1D (no eta components) tau u^eta comes out exactly 0."""
    rng = np.random.default_rng(4)
    n, tau = 300, 1.7
    u, shear = random_state(rng, n, eta)
    bulk = rng.normal(scale=0.02, size=n)
    sigma = rng.uniform(5.0, 40.0, n)
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    ratio = np.ones(n)
    s = sigma / (tau * gamma)
    eos = np.empty((n, 6))
    from spherio_cli.eos.lookup import fill

    fill(pions, s, np.zeros(n), True, eos, np.empty(n, dtype=np.int8))
    w = eos[:, 0] + eos[:, 1]
    kvec = ((w + bulk) * gamma)[:, None] * u + shear_tensor(u, shear)[:, 0, 1:]
    got = np.zeros((n, 3))
    out, phase, status = np.empty((n, 6)), np.empty(n, dtype=np.int8), np.empty(n, dtype=np.int8)
    findbt.solve_viscous(pions, sigma, tau, kvec, bulk, shear, ratio, np.zeros(n), got, out, phase, status)
    assert (status == findbt.OK).all()
    np.testing.assert_allclose(got, u, rtol=0, atol=1e-10 * (1.0 + np.abs(u).max()))
    if not eta:
        assert not got[:, 2].any()


def _evaluate(u, shear, gr, acc, tau=1.3, iviscset=1):
    """The rates of one particle at acceleration acc (its state otherwise fixed) and the scratch pi-rate matrix."""
    ux, uy, ue = u
    g = float(np.sqrt(1.0 + u @ u))
    pi4 = _full_pi(ux, uy, ue, g, *shear)
    T, s, e, p = 0.3, 10.0, 2.4, 0.8
    co = coefficients(Transport(etas=0.2, iviscset=iviscset, zetaskind=1, zetas=0.05).par, T, s, e + p, p, 0.3)
    u4 = np.array([g, ux, uy, ue])
    delta = METRIC - np.outer(u4, u4)
    from spherio_cli.hydro.viscous import _pi_pi

    scratch = np.zeros((5, 4, 4))
    ypp = _pi_pi(pi4, delta, scratch[3])
    out = _rates(acc[0], acc[1], acc[2], tau, ux, uy, ue, g, gr, -0.5, e + p, T * s, T, 0.3, 1.0, 10.0, -0.01, pi4,
                 co, scratch[0], scratch[1], delta, scratch[3], scratch[4], ypp, True)
    return out, scratch[4].copy()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_eta_eta_rate_is_the_rate_of_the_reconstruction(seed):
    """The relaxation equation gives d pi^{eta-hat eta-hat}/dtau on its own (with its Milne connection terms G of
    V1.2 in the local frame); tau^2 pi^{eta eta} is also fixed by the five evolved components and u (orthogonality,
    tracelessness). The two agree only if every connection term is right: d/dtau of the reconstruction along (u + a
    dtau, pi + dpi dtau), by central differences, against the equation's rate, to 1e-7 relative. A term left out
    (e.g. the G^{x eta} of pi^{tau x}) breaks it at the 1e-4 level."""
    rng = np.random.default_rng(seed)
    u = rng.normal(scale=0.6, size=3)
    shear = rng.normal(scale=0.05, size=5)
    gr = rng.normal(scale=0.3, size=(3, 3))  # d_j u^b at [b, j]
    acc = rng.normal(scale=0.2, size=3)
    out, dp = _evaluate(u, shear, gr, acc)
    rates = np.array(out[5:10])
    np.testing.assert_allclose(rates, [dp[1, 1], dp[1, 2], dp[2, 2], dp[1, 3], dp[2, 3]], rtol=1e-14)

    def pee(t: float) -> float:
        uu = u + t * acc
        return float(_full_pi(uu[0], uu[1], uu[2], float(np.sqrt(1.0 + uu @ uu)), *(shear + t * rates))[3, 3])

    h = 1e-5
    numeric = (pee(h) - pee(-h)) / (2 * h)
    assert abs(numeric - dp[3, 3]) < 1e-7 * max(abs(dp[3, 3]), np.abs(rates).max())
    assert abs(u[2]) > 0.1  # a flow along eta: the connection terms are not 0


def test_the_rates_are_affine_in_the_acceleration():
    """sources() solves M a = F - b from the rates at a = 0 and the three unit accelerations: that needs them affine
    in a. At a random a the rates equal b + sum_k (c_k - b) a_k to round-off."""
    rng = np.random.default_rng(7)
    u = rng.normal(scale=0.6, size=3)
    shear = rng.normal(scale=0.05, size=5)
    gr = rng.normal(scale=0.3, size=(3, 3))  # d_j u^b at [b, j]
    b = np.array(_evaluate(u, shear, gr, np.zeros(3))[0])
    cols = [np.array(_evaluate(u, shear, gr, np.eye(3)[k])[0]) - b for k in range(3)]
    acc = rng.normal(scale=0.4, size=3)
    got = np.array(_evaluate(u, shear, gr, acc)[0])
    np.testing.assert_allclose(got, b + sum(c * a for c, a in zip(cols, acc, strict=True)), rtol=1e-10, atol=1e-12)
