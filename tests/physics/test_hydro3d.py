"""The 3+1D Milne EOM (PHYSICS.md 1.3(c)) and the Cartesian 1-D mode against independent checks.

- Boost invariance: a 3+1D state that is a 2+1D one repeated along eta (41 layers dEta apart, u^eta = 0) evolves, in
  the layers the eta edges' rarefaction has not reached, exactly as the 2+1D state with the entropy per unit eta
  nu_3D c_eta/dEta, c_eta = sum_j W_1D(j dEta; het) dEta the lattice sum of the eta kernel (the 3+1D sigma* of a layer
  is the 2+1D one times c_eta/dEta). Round-off apart, the two codes do the same arithmetic in (x, y).
- A genuinely 3+1D blob (Gaussian in x, y and eta): sum_a nu_a Pi_a (x, y and the covariant eta component) is
  conserved to round-off by the antisymmetric pair sums, and E + E_z with the 3+1D longitudinal work
  dE_z/dtau = sum nu (w (tau u^eta)^2 + P)/sigma* (PHYSICS.md 1.8 from d_tau(tau T^tautau) + tau^2 T^etaeta = 0) is
  conserved up to the time-step error: it falls 4x when dtau halves. Leaving out the w (tau u^eta)^2 term, or a wrong
  tau in Pi_eta or in d eta/dtau, breaks this at O(1), not O(dtau^2).
- Cartesian 1-D (t, x; sigma* = gamma s): E = sum nu (w gamma^2 - P)/sigma* is conserved up to O(dt^2), and the
  momentum to round-off.
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.eos import build
from spherio_cli.hydro import eom, solvediff
from spherio_cli.numerics import kernel as krn
from spherio_cli.options import loads
from spherio_cli.state import SPHState


@pytest.fixture(scope="module")
def kernel():
    return build(loads("set ieos 04", "x.optns")).kernel()


def entropy_density(kernel, T: np.ndarray) -> np.ndarray:
    """s(T) of the massless gas from its lookup: s = 4 A T^3 with A = P/T^4."""
    a = kernel.par[0]
    return 4.0 * a * T**3


def blob(n: int, dx: float, T0: float = 0.35, width: float = 1.5) -> tuple[np.ndarray, np.ndarray]:
    g = (np.arange(n) + 0.5) * dx - 0.5 * n * dx
    x, y = np.meshgrid(g, g, indexing="ij")
    r2 = x.ravel() ** 2 + y.ravel() ** 2
    pos = np.zeros((x.size, 3))
    pos[:, 0], pos[:, 1] = x.ravel(), y.ravel()
    return pos, 0.12 + T0 * np.exp(-r2 / (2 * width**2))


def test_3d_reduces_to_2d_when_boost_invariant(kernel):
    dx, h, deta, het, tau0 = 0.4, 0.6, 0.15, 0.3, 1.0
    pos2, T = blob(14, dx)
    s = entropy_density(kernel, T)
    nu2 = s * tau0 * dx * dx
    layers = (np.arange(41) - 20) * deta  # |eta| <= 3
    n2 = len(nu2)
    pos3 = np.tile(pos2, (len(layers), 1))
    pos3[:, 2] = np.repeat(layers, n2)
    nu3 = np.tile(nu2 * deta, len(layers))
    c_eta = sum(krn.N1 / het * krn.f.py_func(abs(j) * deta / het) * deta for j in range(-20, 21))
    zero2, zero3 = np.zeros(n2), np.zeros(len(nu3))
    st2 = SPHState(tau0, pos2, np.zeros((n2, 3)), nu2 * c_eta, zero2, zero2, zero2, 2, h, 1.0)
    st3 = SPHState(tau0, pos3, np.zeros((len(nu3), 3)), nu3, zero3, zero3, zero3, 3, h, het)
    f2, _ = solvediff.evolve(st2, kernel, 0.05, 2.0)
    f3, log3 = solvediff.evolve(st3, kernel, 0.05, 2.0)
    centre = slice(20 * n2, 21 * n2)  # the layer eta = 0
    np.testing.assert_allclose(f3.pos[centre, :2], f2.pos[:, :2], rtol=0, atol=1e-10)  # round-off: 2e-12 seen
    np.testing.assert_allclose(f3.u[centre, :2], f2.u[:, :2], rtol=0, atol=1e-10)
    assert np.max(np.abs(f3.u[centre, 2])) < 1e-13 and np.max(np.abs(f3.pos[centre, 2])) < 1e-14
    assert np.max(np.abs(f2.u[:, :2])) > 0.3  # the blob did expand
    # the eta edges did move: the outer layers flow outwards in eta
    assert np.max(f3.u[-n2:, 2]) > 0.05 and np.min(f3.u[:n2, 2]) < -0.05
    np.testing.assert_allclose(log3.arrays()["entropy"], st3.total_entropy, rtol=1e-12, atol=0)


def blob3d(kernel, dx: float = 0.5, deta: float = 0.25) -> SPHState:
    g = (np.arange(12) + 0.5) * dx - 3.0
    e = (np.arange(16) + 0.5) * deta - 2.0
    x, y, z = np.meshgrid(g, g, e, indexing="ij")
    pos = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    T = 0.1 + 0.3 * np.exp(-(x.ravel() ** 2 + y.ravel() ** 2) / 2.0 - z.ravel() ** 2 / 0.5)
    n = len(T)
    zero = np.zeros(n)
    nu = entropy_density(kernel, T) * 1.0 * dx * dx * deta
    u = np.zeros((n, 3))
    u[:, 2] = 0.2 * np.tanh(pos[:, 2])  # some longitudinal flow relative to Bjorken from the start
    return SPHState(1.0, pos, u, nu, zero, zero, zero, 3, 0.8, 0.4)


def test_3d_momentum_and_energy_with_longitudinal_work(kernel):
    st = blob3d(kernel)
    m = eom.Ideal(kernel, st.nu, st.nb, st.hxy, st.het, 3)
    y0 = m.variables(st.tau, st.pos, st.u)
    p0 = np.sum(st.nu[:, None] * y0[1], axis=0)
    scale = np.sum(st.nu[:, None] * np.abs(y0[1]))
    drifts = []
    for dtau in (0.1, 0.05):
        fin, log = solvediff.evolve(st, kernel, dtau, 2.5, "rung")
        a = log.arrays()
        total = a["energy"] + a["ez"]
        drifts.append(abs(total[-1] / total[0] - 1.0))
        assert a["energy"][-1] < 0.8 * a["energy"][0]  # the longitudinal work is a large share
        y1 = eom.Ideal(kernel, fin.nu, fin.nb, fin.hxy, fin.het, 3).variables(fin.tau, fin.pos, fin.u)
        p1 = np.sum(fin.nu[:, None] * y1[1], axis=0)
        assert np.all(np.abs(p1 - p0) < 1e-12 * scale), (p0, p1)
        assert np.max(np.abs(fin.u[:, 2])) > 0.3 and np.max(np.hypot(fin.u[:, 0], fin.u[:, 1])) > 0.3
    assert drifts[0] < 2e-3
    assert 3.0 < drifts[0] / drifts[1] < 5.0, drifts


def test_cartesian_1d_conserves_energy_and_momentum(kernel):
    dx, h = 0.05, 0.1
    x = (np.arange(200) + 0.5) * dx - 5.0
    n = len(x)
    pos = np.zeros((n, 3))
    pos[:, 0] = x
    T = 0.15 + 0.25 / (1.0 + np.exp(x / 0.3))  # a smooth step: hot on the left
    zero = np.zeros(n)
    st = SPHState(0.0, pos, np.zeros((n, 3)), entropy_density(kernel, T) * dx, zero, zero, zero, 1, h, 1.0)
    drifts = []
    for dt in (0.02, 0.01):
        fin, log = solvediff.evolve(st, kernel, dt, 1.5, "rung")
        a = log.arrays()
        assert np.all(a["dez"] == 0.0)
        drifts.append(abs(a["energy"][-1] / a["energy"][0] - 1.0))
        mom = eom.Ideal(kernel, fin.nu, fin.nb, h, 1.0, 1).variables(fin.tau, fin.pos, fin.u)[1]
        p = np.sum(fin.nu * mom[:, 0])  # zero at t = 0 (at rest)
        assert abs(p) < 1e-12 * np.sum(fin.nu * np.abs(mom[:, 0]))
        assert np.max(fin.u[:, 0]) > 0.2
    assert drifts[0] < 1e-4, drifts
    assert 3.0 < drifts[0] / drifts[1] < 5.0, drifts
