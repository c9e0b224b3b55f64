"""hydro/findbt.py through eom.fluid: the flow u of each SPH particle from its canonical momentum Pi = (w/s) u
(PHYSICS.md 1.3). The two ideal algorithms (iviscosity 00 Newton, 01 fixed-point iteration) agree; the flow
round-trips u -> Pi -> u in every geometry (the eta component of Pi covariant in 3+1D); the massless gas has an
independent closed-form answer; ultra-relativistic flow keeps its precision; a warm start changes nothing;
broken input is flagged in Fluid.status, never left as NaN; the parallel loop does not depend on the thread count."""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest
from scipy.optimize import brentq

from spherio_cli.hydro import eom, findbt
from spherio_cli.units import HBARC3

ALGORITHMS = (findbt.NEWTON, findbt.ITERATION)


@pytest.fixture(scope="module")
def table(table_eos):
    return table_eos.kernel()


def random_flow(rng: np.random.Generator, n: int, dim: int, scale: float = 2.0) -> np.ndarray:
    """u (n, 3) = u^x, u^y, tau u^eta, the components dim does not use 0; a few particles at rest."""
    u = rng.normal(scale=scale, size=(n, 3))
    u[:, dim:] = 0.0
    u[:5] = 0.0
    return u


def random_particles(rng: np.random.Generator, n: int, baryon: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """sigma* (well inside the ieos 02 table at tau ~ 2 and gamma up to ~20), nu, nb (n_B/s up to 0.05: the table
    reaches 0.07)."""
    sigma = rng.uniform(2.0, 40.0, n)
    nu = rng.uniform(0.5, 2.0, n)
    nb = nu * rng.uniform(0.0, 0.05, n) if baryon else np.zeros(n)
    return sigma, nu, nb


def kernel_of(name: str, pion, table):
    return {"pion": pion, "table": table}[name]


# --- the two algorithms, the round trip ----------------------------------------------------------------------


@pytest.mark.parametrize("eos", ["pion", "table"])
@pytest.mark.parametrize("dim", [2, 3])
def test_newton_and_iteration_agree(eos, dim, pion, table):
    k = kernel_of(eos, pion, table)
    rng = np.random.default_rng(10 + dim)
    n, tau = 400, 1.7
    sigma, nu, nb = random_particles(rng, n, eos == "table")
    mom = rng.normal(scale=1.0, size=(n, 3))
    mom[:, 2] *= tau  # covariant Pi_eta ~ tau Pi_perp
    mom[:, dim:] = 0.0
    mom[:3] = 0.0
    f0 = eom.fluid(tau, sigma, mom, nu, nb, k, dim, findbt.NEWTON)
    f1 = eom.fluid(tau, sigma, mom, nu, nb, k, dim, findbt.ITERATION)
    assert np.all(f0.status == findbt.OK) and np.all(f1.status == findbt.OK)
    umag = np.sqrt(np.sum(f0.u**2, axis=1))
    assert np.all(np.abs(f1.u - f0.u) <= 1e-13 * umag[:, None])
    np.testing.assert_allclose(f1.gamma, f0.gamma, rtol=1e-13, atol=0)
    np.testing.assert_allclose(f1.s, f0.s, rtol=1e-13, atol=0)
    np.testing.assert_allclose(f1.eos[:, :5], f0.eos[:, :5], rtol=1e-12, atol=1e-15)
    # c_s^2: each state is the EOS at the last iterate, within TOL = 1e-14 of the root, and the table's c_s^2 varies
    # up to ~550 times faster than s next to the transition of ieos 02 (d ln c_s^2/d ln s = -545 measured at this
    # sample's worst particle): 1e-14 x 1000
    np.testing.assert_allclose(f1.eos[:, 5], f0.eos[:, 5], rtol=1e-11, atol=1e-15)
    assert np.all(f0.u[:3] == 0.0) and np.all(f0.gamma[:3] == 1.0)
    assert umag.max() > 5.0  # the sample reaches relativistic flow


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_converged_start_costs_one_eos_lookup(monkeypatch, table, algorithm):
    """findbt stops on the step it has just computed (module docstring): from the root itself one EOS lookup a
    particle (a confirming lookup at the returned beta made it 2), and the beta returned is that root to TOL."""
    rng = np.random.default_rng(12)
    n, tau = 40, 1.9
    sigma, nu, nb = random_particles(rng, n, True)
    mom = eom.momentum_from_u(tau, sigma, random_flow(rng, n, 2), nu, nb, table, 2)
    root = eom.fluid(tau, sigma, mom, nu, nb, table, 2, algorithm)
    calls = [0]
    lookup = findbt.eos_s

    def counted(k, s, n_b):
        calls[0] += 1
        return lookup(k, s, n_b)

    monkeypatch.setattr(findbt, "eos_s", counted)  # the Python version of _root looks it up in the module
    pmag = np.hypot(mom[:, 0], mom[:, 1])
    moving = np.flatnonzero(pmag > 0)
    for i in moving:
        calls[0] = 0
        beta, status, *_ = findbt._root.py_func(table, sigma[i], tau, pmag[i], nb[i] / nu[i], algorithm,
                                                root.beta[i])
        assert calls[0] == 1 and status == findbt.OK
        assert abs(beta - root.beta[i]) <= 2 * findbt.TOL * root.beta[i]
    assert moving.size > 30


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("eos", ["pion", "table"])
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_round_trip_from_u_to_momentum_and_back(dim, eos, algorithm, pion, table):
    k = kernel_of(eos, pion, table)
    rng = np.random.default_rng(dim)
    n, tau = 300, 2.3
    u = random_flow(rng, n, dim)
    sigma, nu, nb = random_particles(rng, n, eos == "table")
    mom = eom.momentum_from_u(tau, sigma, u, nu, nb, k, dim)
    assert np.all(mom[:, dim:] == 0.0)
    fl = eom.fluid(tau, sigma, mom, nu, nb, k, dim, algorithm)
    assert np.all(fl.status == findbt.OK)
    gamma = np.sqrt(1.0 + np.sum(u * u, axis=1))
    np.testing.assert_allclose(fl.u, u, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(fl.gamma, gamma, rtol=1e-12, atol=0)
    np.testing.assert_allclose(fl.s, sigma / (eom.time_factor(tau, dim) * gamma), rtol=1e-12, atol=0)
    # Pi = (w/s) (u^x, u^y, tau * (tau u^eta)): the eta component covariant
    covariant = u.copy()
    covariant[:, 2] *= tau
    np.testing.assert_allclose(mom, fl.w_over_s[:, None] * covariant, rtol=1e-12, atol=1e-14)
    if eos == "table":
        assert np.any(fl.mu_B > 0.05)  # the baryon number changes the state


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_the_eta_component_is_covariant(pion, algorithm):
    """|Pi|^2 = Pi_x^2 + Pi_y^2 + (Pi_eta/tau)^2: Pi = (0, 0, tau P) gives the flow of Pi = (P, 0, 0), along eta,
    with u[:, 2] = tau u^eta."""
    rng = np.random.default_rng(4)
    n, tau = 50, 3.5
    sigma, nu, nb = random_particles(rng, n, False)
    p = rng.uniform(0.01, 5.0, n)
    along_x, along_eta = np.zeros((n, 3)), np.zeros((n, 3))
    along_x[:, 0], along_eta[:, 2] = p, tau * p
    fx = eom.fluid(tau, sigma, along_x, nu, nb, pion, 3, algorithm)
    fe = eom.fluid(tau, sigma, along_eta, nu, nb, pion, 3, algorithm)
    np.testing.assert_allclose(fe.u[:, 2], fx.u[:, 0], rtol=1e-14, atol=0)
    assert np.all(fe.u[:, :2] == 0.0)
    np.testing.assert_allclose(fe.gamma, fx.gamma, rtol=1e-15, atol=0)
    # in 2+1D the eta component is not used
    f2 = eom.fluid(tau, sigma, along_x + along_eta, nu, nb, pion, 2, algorithm)
    np.testing.assert_array_equal(f2.u, fx.u)


# --- the massless gas: an independent closed form --------------------------------------------------------------


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("dim", [2, 3])
def test_massless_gas_against_an_independent_root(pion, algorithm, dim):
    """P = A T^4, A = 3 pi^2/90/(hbar c)^3: s = 4 A T^3 and w = T s (Euler relation at mu = 0), so w/s = T =
    (s/4A)^(1/3) and T(s) u = |Pi| with s = sigma*/(tau gamma) is one equation in u, solved here by brentq.
    (w/s is T, not (4/3) T: w = e + P = 4P = 4 A T^4 and s = 4 A T^3.)"""
    a = 3.0 * math.pi**2 / 90.0 / HBARC3
    assert pion.par[0] == pytest.approx(a, rel=1e-15)
    rng = np.random.default_rng(21)
    n, tau = 60, 1.3
    sigma, nu, nb = random_particles(rng, n, False)
    mom = np.zeros((n, 3))
    mom[:, 0] = np.exp(rng.uniform(np.log(1e-3), np.log(50.0), n))
    if dim == 3:
        mom[:, 2] = tau * rng.uniform(-2.0, 2.0, n)
    pmag = np.sqrt(mom[:, 0] ** 2 + (mom[:, 2] / tau) ** 2)
    fl = eom.fluid(tau, sigma, mom, nu, nb, pion, dim, algorithm)
    assert np.all(fl.status == findbt.OK)
    expected = np.empty(n)
    for i in range(n):
        c = (sigma[i] / (4.0 * a * tau)) ** (1.0 / 3.0)

        def f(u, c=c, p=pmag[i]):
            return c * u * (1.0 + u * u) ** (-1.0 / 6.0) - p

        expected[i] = brentq(f, 0.0, 1e3 * (1.0 + pmag[i] / c) ** 1.5, xtol=1e-300, rtol=4 * np.finfo(float).eps,
                             maxiter=500)
    umag = np.sqrt(np.sum(fl.u**2, axis=1))
    np.testing.assert_allclose(umag, expected, rtol=1e-12, atol=0)
    s = sigma / (tau * np.sqrt(1.0 + expected**2))
    np.testing.assert_allclose(fl.T, (s / (4.0 * a)) ** (1.0 / 3.0), rtol=1e-12, atol=0)
    np.testing.assert_allclose(fl.w_over_s, fl.T, rtol=1e-13, atol=0)
    np.testing.assert_allclose(fl.cs2, 1.0 / 3.0, rtol=1e-15)
    # u along Pi (contravariant: u[:, 2] = tau u^eta = Pi_eta/tau / (w/s))
    np.testing.assert_allclose(fl.u[:, 0] * pmag, mom[:, 0] * umag, rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(fl.u[:, 2] * pmag, mom[:, 2] / tau * umag, rtol=1e-13, atol=1e-300)


# --- ultra-relativistic flow -------------------------------------------------------------------------------------


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("eos", ["pion", "table"])
@pytest.mark.parametrize("umag", [1e3, 1e5])
def test_ultra_relativistic_flow_keeps_its_precision(umag, eos, algorithm, pion, table, table_eos):
    """u = 1e3, 1e5 (1 - v ~ 1/(2u^2) = 5e-7, 5e-11): u and gamma both to 1e-12 relative, and s = sigma*/(tau
    gamma) too (gamma from cosh(beta), not from 1/sqrt(1 - v^2)). sigma* is chosen so that s stays inside the
    ieos 02 table (its bottom is ~0.02 fm^-3)."""
    k = kernel_of(eos, pion, table)
    tau = 2.0
    d = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.6, -0.8, 0.0], [0.0, 0.0, 1.0], [0.48, 0.6, 0.64]])
    n = d.shape[0]
    u = umag * d
    s_target = np.array([0.1, 1.0, 10.0, 0.5, 3.0])
    sigma = s_target * tau * np.sqrt(1.0 + umag**2)
    nu = np.ones(n)
    nb = np.zeros(n) if eos == "pion" else 0.02 * nu
    lo, hi = table_eos.s_range()
    assert np.all((lo < s_target) & (s_target < hi))
    mom = eom.momentum_from_u(tau, sigma, u, nu, nb, k, 3)
    fl = eom.fluid(tau, sigma, mom, nu, nb, k, 3, algorithm)
    assert np.all(fl.status == findbt.OK)
    gamma = np.sqrt(1.0 + umag**2)
    np.testing.assert_allclose(np.sqrt(np.sum(fl.u**2, axis=1)), umag, rtol=1e-12, atol=0)
    np.testing.assert_allclose(fl.u, u, rtol=1e-12, atol=1e-12 * umag)
    np.testing.assert_allclose(fl.gamma, gamma, rtol=1e-12, atol=0)
    np.testing.assert_allclose(fl.s, s_target, rtol=1e-12, atol=0)
    np.testing.assert_allclose(fl.beta, np.arcsinh(umag), rtol=1e-12, atol=0)
    # the exact identity gamma - u = exp(-beta) = 1/(gamma + u) ~ 1/(2u), computed without cancellation
    np.testing.assert_allclose(np.exp(-fl.beta), 1.0 / (2.0 * umag), rtol=1.0 / umag**2 + 1e-11)


# --- warm start ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("eos", ["pion", "table"])
def test_a_warm_start_gives_the_same_answer(eos, algorithm, pion, table):
    """The ``guess`` of eom.fluid (the previous right-hand side's beta, here exact, perturbed, random, flat)."""
    k = kernel_of(eos, pion, table)
    rng = np.random.default_rng(8)
    n, tau = 300, 1.9
    u = random_flow(rng, n, 2)
    sigma, nu, nb = random_particles(rng, n, eos == "table")
    mom = eom.momentum_from_u(tau, sigma, u, nu, nb, k, 2)
    cold = eom.fluid(tau, sigma, mom, nu, nb, k, 2, algorithm)
    for guess in (cold.beta, cold.beta * 1.05, cold.beta * rng.uniform(0.3, 3.0, n), np.full(n, 0.1)):
        warm = eom.fluid(tau, sigma, mom, nu, nb, k, 2, algorithm, guess=np.array(guess))
        assert np.all(warm.status == findbt.OK)
        np.testing.assert_allclose(warm.beta, cold.beta, rtol=1e-14, atol=0)
        # beta to findbt.TOL = 1e-14 relative is u = sinh(beta) to 1e-14 beta coth(beta) relative (>= 1e-14; the
        # fixed point approaches from the side it starts on, so its two answers differ by up to that)
        du = np.abs(warm.u - cold.u)
        bound = 1e-14 * np.where(cold.beta > 0.0, cold.beta / np.tanh(np.where(cold.beta > 0.0, cold.beta, 1.0)), 1.0)
        assert np.all(du <= bound[:, None] * np.abs(cold.u)), np.max(du / np.maximum(np.abs(cold.u), 1e-300))
    # a guess of the wrong shape is ignored (a cold start)
    other = eom.fluid(tau, sigma, mom, nu, nb, k, 2, algorithm, guess=np.ones(n + 1))
    np.testing.assert_array_equal(other.beta, cold.beta)


# --- broken input ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_nan_momentum_is_flagged_no_root(pion, table, algorithm):
    mom = np.array([[np.nan, 0.0, 0.0], [0.3, np.nan, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, np.nan]])
    n = mom.shape[0]
    for k in (pion, table):
        fl = eom.fluid(1.0, np.full(n, 5.0), mom, np.ones(n), np.zeros(n), k, 3, algorithm)
        np.testing.assert_array_equal(fl.status, [findbt.NO_ROOT, findbt.NO_ROOT, findbt.OK, findbt.NO_ROOT])
        assert np.all(np.isfinite(fl.beta)) and np.all(np.isfinite(fl.gamma))
        assert fl.u[2, 0] > 0.0 and np.all(fl.u[2, 1:] == 0.0)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_nan_momentum_leaves_no_nan_in_u(pion, algorithm):
    mom = np.array([[np.nan, 0.0, 0.0], [0.3, np.nan, 0.0], [1.0, 0.0, 0.0]])
    fl = eom.fluid(1.0, np.full(3, 5.0), mom, np.ones(3), np.zeros(3), pion, 2, algorithm)
    assert np.all(fl.status[:2] == findbt.NO_ROOT)
    assert np.all(np.isfinite(fl.u))


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_entropy_outside_the_table_is_flagged(table, table_eos, algorithm):
    """sigma* that puts s below the bottom or above the top of the ieos 02 table: EOS_RANGE (or NO_ROOT where the
    clamped state defeats the iteration), the phase OUT_OF_RANGE, and a finite flow (moderate |Pi|)."""
    lo, hi = table_eos.s_range()
    sigma = np.array([lo * 1e-3, lo * 0.5, hi * 2.0, hi * 1e3, lo * 1e-3, hi * 1e3, 1.0])
    mom = np.zeros((sigma.size, 3))
    mom[:, 0] = [0.0, 0.05, 0.0, 3.0, 0.2, 30.0, 0.2]
    n = sigma.size
    fl = eom.fluid(1.0, sigma, mom, np.ones(n), np.zeros(n), table, 2, algorithm)
    assert np.all(np.isin(fl.status[:-1], (findbt.EOS_RANGE, findbt.NO_ROOT)))
    assert np.all(fl.status[[0, 2, 3]] == findbt.EOS_RANGE)
    assert fl.status[-1] == findbt.OK
    assert np.all(fl.phase[:-1] == -1)
    assert np.all(np.isfinite(fl.u)) and np.all(np.isfinite(fl.gamma)) and np.all(np.isfinite(fl.eos))
    assert np.all((fl.s[:2] < lo) & (fl.s[4] < lo)) and np.all(fl.s[2:4] > hi)


def test_iteration_below_the_table_with_a_large_momentum_stays_finite(table, table_eos):
    lo, _ = table_eos.s_range()
    pm = np.array([7e3, 2e4, 1e5])
    n = pm.size
    mom = np.zeros((n, 3))
    mom[:, 0] = pm
    with np.errstate(over="ignore", invalid="ignore"):
        newton = eom.fluid(1.0, np.full(n, 0.5 * lo), mom, np.ones(n), np.zeros(n), table, 2, findbt.NEWTON)
        it = eom.fluid(1.0, np.full(n, 0.5 * lo), mom, np.ones(n), np.zeros(n), table, 2, findbt.ITERATION)
    assert np.all(np.isfinite(newton.u))  # Newton from beta_0 is fine
    assert np.all(np.isfinite(it.u)) and np.all(np.isfinite(it.gamma))


# --- threads ---------------------------------------------------------------------------------------------------


@pytest.mark.threads
@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_the_result_does_not_depend_on_the_number_of_threads(table, algorithm):
    assert numba.get_num_threads() >= 2, "run with numba's threads (make test runs the threads tests apart)"
    rng = np.random.default_rng(99)
    n, tau = 4000, 1.4
    u = random_flow(rng, n, 3)
    sigma, nu, nb = random_particles(rng, n, True)
    mom = eom.momentum_from_u(tau, sigma, u, nu, nb, table, 3)
    default = numba.get_num_threads()
    try:
        many = eom.fluid(tau, sigma, mom, nu, nb, table, 3, algorithm)
        numba.set_num_threads(1)
        one = eom.fluid(tau, sigma, mom, nu, nb, table, 3, algorithm)
    finally:
        numba.set_num_threads(default)
    assert numba.get_num_threads() == default
    for name in ("u", "gamma", "s", "eos", "phase", "status", "beta"):
        np.testing.assert_array_equal(getattr(one, name), getattr(many, name), err_msg=name)


def test_a_warm_start_that_circles_below_the_table_starts_again_from_rest():
    """A particle of the dilute edge just below the bottom of the ieos 02 table (sigma* 0.3737 fm^-3 at tau 7.375 fm,
    |Pi| 0.1413 GeV, seen in a lumpy Glauber event): Newton from the previous step's beta = 1.5 went round the clamped
    EOS without converging (NO_ROOT, the event stopped); from beta = 0 it finds the root, below the table (EOS_RANGE,
    which the EOM tolerates for a cold particle), with w/s sinh(beta) = |Pi|."""
    from spherio_cli.eos import build
    from spherio_cli.options import loads

    k = build(loads("set ieos 02", "x.optns", ".")).kernel()
    found = []
    for warm, start in ((True, 1.5), (False, 0.0)):
        beta, eos = np.array([start]), np.zeros((1, 6))
        phase, status = np.zeros(1, dtype=np.int8), np.zeros(1, dtype=np.int8)
        findbt.solve(k, np.array([0.3737]), 7.375, np.array([0.1413]), np.zeros(1), findbt.NEWTON, warm, beta, eos,
                     phase, status)
        assert status[0] == findbt.EOS_RANGE
        e, p, T = eos[0, :3]
        s = 0.3737 / (7.375 * np.cosh(beta[0]))
        assert (e + p) / s * np.sinh(beta[0]) == pytest.approx(0.1413, rel=1e-10) and T > 0.0
        found.append(beta[0])
    assert found[0] == pytest.approx(found[1], rel=1e-12)


def test_roots_next_to_the_bottom_of_the_table_are_found_from_rest_and_warm():
    """Below the ieos 02 table the lookup is clamped (e, P fixed, w/s grows as 1/s), so f(beta) = (w/s) sinh beta -
    |Pi| has a kink at the table's edge. Newton with the table's c_s^2 on both sides of it went round a 2-cycle there
    for a band of sigma* (the warm and the cold start alike: NO_ROOT). With the clamped slope (c -> -1) and
    bisection whenever a step does not halve the last one, every particle of sigma* 0.30-0.45 fm^-3 (roots on both
    sides of the edge) converges from rest and from two warm starts, to the residual |Pi| 1e-10."""
    from spherio_cli.eos import build
    from spherio_cli.options import loads

    k = build(loads("set ieos 02", "x.optns", ".")).kernel()
    n = 400
    sigma = np.linspace(0.30, 0.45, n)
    pm = np.full(n, 0.1413)
    for warm, start in ((True, 1.5), (True, 3.0), (False, 0.0)):
        beta, eos = np.full(n, start), np.zeros((n, 6))
        phase, status = np.zeros(n, dtype=np.int8), np.zeros(n, dtype=np.int8)
        findbt.solve(k, sigma, 7.375, pm, np.zeros(n), findbt.NEWTON, warm, beta, eos, phase, status)
        assert np.all(status != findbt.NO_ROOT)
        assert {findbt.OK, findbt.EOS_RANGE} <= set(status.tolist())  # the band straddles the edge
        s = sigma / (7.375 * np.cosh(beta))
        np.testing.assert_allclose((eos[:, 0] + eos[:, 1]) / s * np.sinh(beta), pm, rtol=1e-10)
