"""Ideal 2+1D entropy SPH (hydro.eom, hydro.solvediff) against Bjorken flow (PHYSICS.md 4.1) and the 2+1D
conservation checks (PHYSICS.md 1.8).

A uniform square slab at rest on a lattice (spacing dx, h = 1.75 dx), massless pions (ieos 04, P = e/3), from
tau0 = 1 fm: in the interior, which the edge rarefaction (speed c_s = 1/sqrt(3), smeared by the kernel) has not
reached, the flow is Bjorken's: u = 0, s tau = s0 tau0 and T tau^(1/3) = T0 tau0^(1/3). The half-width 13 fm leaves
the interior |x|, |y| < 2 fm some 5 fm from the rarefaction front at tau = 10 fm; at 8 fm the SPH precursor of the
front reaches 1e-3 there.
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.eos import build
from spherio_cli.hydro import eom, solvediff
from spherio_cli.options import loads
from spherio_cli.state import SPHState

TAU0, T0, DX = 1.0, 0.3, 0.25  # fm, GeV, fm


@pytest.fixture(scope="module")
def kernel():
    return build(loads("set ieos 04", "x.optns")).kernel()


def slab(kernel, half: float, dx: float = DX, hdx: float = 1.75) -> SPHState:
    """A uniform square slab |x|, |y| < half at rest, T = T0 at tau0: nu = s0 tau0 dx^2 (PHYSICS.md 1.2)."""
    g = (np.arange(round(2 * half / dx)) + 0.5) * dx - half
    x, y = np.meshgrid(g, g, indexing="ij")
    n = x.size
    pos = np.zeros((n, 3))
    pos[:, 0], pos[:, 1] = x.ravel(), y.ravel()
    s1 = eom.fluid(1.0, np.ones(1), np.zeros((1, 3)), np.ones(1), np.zeros(1), kernel).T[0]  # T at s = tau = 1
    s0 = (T0 / s1) ** 3  # massless: T ~ s^(1/3)
    zero = np.zeros(n)
    return SPHState(TAU0, pos, np.zeros((n, 3)), np.full(n, s0 * TAU0 * dx * dx), zero, zero, zero, 2, hdx * dx, 1.0)


def thermo(state: SPHState, kernel) -> eom.Fluid:
    sigma = eom.sph.density(state.pos, state.nu, state.hxy, state.het, 2, np.empty(len(state)))
    mom = eom.momentum_from_u(state.tau, sigma, state.u, state.nu, state.nb, kernel)
    return eom.fluid(state.tau, sigma, mom, state.nu, state.nb, kernel)


def interior(state: SPHState, r: float) -> np.ndarray:
    return (np.abs(state.pos[:, 0]) < r) & (np.abs(state.pos[:, 1]) < r)


@pytest.mark.parametrize(("method", "tau_end", "dtau"), [("rk2", 10.0, 0.1), ("rung", 10.0, 0.1), ("rk4", 10.0, 0.2)])
def test_bjorken_interior(kernel, method, tau_end, dtau):
    st = slab(kernel, 13.0)
    f0 = thermo(st, kernel)
    fin, log = solvediff.evolve(st, kernel, dtau, tau_end, method)
    f1 = thermo(fin, kernel)
    assert fin.tau == pytest.approx(tau_end, abs=1e-12)
    inner = interior(st, 2.0)
    assert inner.sum() == 256
    np.testing.assert_allclose(f1.s[inner] * fin.tau, f0.s[inner] * TAU0, rtol=1e-8, atol=0)
    np.testing.assert_allclose(f1.T[inner] * fin.tau ** (1 / 3), f0.T[inner] * TAU0 ** (1 / 3), rtol=1e-4, atol=0)
    np.testing.assert_allclose(f1.T[inner], f0.T[inner] * (TAU0 / fin.tau) ** (1 / 3), rtol=1e-8, atol=0)
    assert np.max(np.abs(fin.u[inner])) < 1e-8
    assert np.max(np.abs(fin.pos[inner] - st.pos[inner])) < 1e-8
    assert abs(f0.T[inner][0] - T0) < 0.02  # the lattice sum of W is close to 1/dx^2
    # the whole slab: entropy exactly conserved, momentum zero by symmetry, the edge accelerated outwards
    a = log.arrays()
    np.testing.assert_allclose(a["entropy"], st.total_entropy, rtol=1e-12, atol=0)
    assert fin.total_entropy == pytest.approx(st.total_entropy, rel=1e-12)
    assert np.all(np.abs(np.sum(fin.nu[:, None] * fin.u, axis=0)) < 1e-10 * fin.total_entropy)
    assert np.max(np.hypot(fin.u[:, 0], fin.u[:, 1])) > 0.5
    # max T follows Bjorken at every step to ~1e-4: on the diagonals the two edge rarefactions' SPH precursors
    # overlap into a weak compression (u ~ -2e-4 inwards) that heats a few particles above the interior's T, by up
    # to 1.6e-4 (rk2, rung; 9e-5 rk4) early on (x = y = 11.1 fm at tau = 2 fm; 1e-6 at x = y = 4.6 fm, tau = 10)
    np.testing.assert_allclose(a["t_max"] * a["tau"] ** (1 / 3), a["t_max"][0] * TAU0 ** (1 / 3), rtol=3e-4)


def test_energy_with_longitudinal_work_is_conserved_to_second_order(kernel):
    """E + int dE_z (PHYSICS.md 1.8) through the edge rarefaction of a small slab: the semi-discrete SPH conserves
    it, so the error is that of the steps and of the trapezoidal integral of dE_z/dtau, O(dtau^2)."""
    st = slab(kernel, 4.0)
    errs = []
    for dtau in (0.1, 0.05):
        _, log = solvediff.evolve(st, kernel, dtau, 3.0, "rk2")
        a = log.arrays()
        work = np.concatenate([[0.0], np.cumsum(0.5 * (a["dez"][1:] + a["dez"][:-1]) * np.diff(a["tau"]))])
        total = a["energy"] + work
        errs.append(abs(total[-1] / total[0] - 1))
        assert a["energy"][-1] < 0.75 * a["energy"][0]  # much of E went into longitudinal work
    assert errs[0] < 1e-3
    assert 3.0 < errs[0] / errs[1] < 5.0


def test_momentum_to_velocity_round_trip(kernel):
    rng = np.random.default_rng(7)
    n = 200
    u = np.zeros((n, 3))
    u[:, :2] = rng.normal(scale=2.0, size=(n, 2))
    u[:5] = 0.0
    sigma, nu, nb = rng.uniform(1.0, 20.0, n), np.ones(n), np.zeros(n)
    tau = 2.5
    mom = eom.momentum_from_u(tau, sigma, u, nu, nb, kernel)
    fl = eom.fluid(tau, sigma, mom, nu, nb, kernel)
    np.testing.assert_allclose(fl.u, u, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(fl.gamma, np.sqrt(1 + np.sum(u * u, axis=1)), rtol=1e-12)
    np.testing.assert_allclose(fl.s, sigma / (tau * fl.gamma), rtol=1e-13)


def test_rejects_unknown_methods_and_steps(kernel):
    st = slab(kernel, 1.0)
    with pytest.raises(ValueError, match="method"):
        solvediff.evolve(st, kernel, 0.1, 1.2, "euler")
    with pytest.raises(ValueError, match="dtau"):
        solvediff.evolve(st, kernel, 0.0, 1.2)


def test_total_momentum_is_conserved_without_symmetry(kernel):
    """sum_a nu_a Pi_a is conserved by the antisymmetric pair sum (PHYSICS.md 1.3(b), 1.5), whatever the
    configuration: a jittered slab with random flow."""
    st = slab(kernel, 2.0)
    rng = np.random.default_rng(3)
    n = len(st)
    st.pos[:, :2] += rng.uniform(-0.3, 0.3, (n, 2)) * DX
    st.u[:, :2] = rng.normal(scale=0.3, size=(n, 2))
    st.nu *= rng.uniform(0.8, 1.2, n)

    def total(state):
        sigma = eom.sph.density(state.pos, state.nu, state.hxy, state.het, 2, np.empty(n))
        mom = eom.momentum_from_u(state.tau, sigma, state.u, state.nu, state.nb, kernel)
        return np.sum(state.nu[:, None] * mom, axis=0), np.sum(state.nu[:, None] * np.abs(mom))

    p0, scale = total(st)
    fin, _ = solvediff.evolve(st, kernel, 0.05, 1.5, "rk2")
    p1, _ = total(fin)
    assert np.all(np.abs(p1 - p0) < 1e-12 * scale)
    assert p1[2] == 0.0 and np.max(np.abs(fin.pos - st.pos)) > 0.05
