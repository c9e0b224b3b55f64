"""The viscous EOM (hydro.viscous, iviscosity 02/03) against viscous Bjorken flow (PHYSICS-viscous V2).

A uniform square slab at rest on a lattice (spacing 0.5 fm, h = 1.75 dx) from tau0 = 1 fm at T0 = 0.45 GeV; its
particles' entropy is scaled so that the SPH density at the centre is exactly s0 tau0 (the kernel sum of a lattice
is 4e-4 off 1/dx^2 at this h, which would otherwise shift T by as much). In the interior, which the edge rarefaction
has not reached, the flow is Bjorken's. The references are the V2 equations integrated by scipy
(``analytic.viscous_bjorken``, ``analytic.bulk_bjorken``), which reproduce the published table of V2 to its six
digits (checked first). Shear: massless pions (ieos 04, the table's g = 3 conformal gas), Israel-Stewart and DNMR
with phi7, zero and Navier-Stokes starts; bulk: P = c_s^2 e with c_s^2 = 1/3 - 0.05 as a user EOS, zeta/s = 0.05,
MUSIC's tau_Pi. Measured (rk4, dtau 0.02 fm): at 5 fm within 4.3e-6 on half-widths of 9 and 8 fm (the SPH
precursor of the edge's rarefaction arriving); on 15 fm, T within 1e-9 and phibar within 6e-7 at tau = 1.5, 2 fm,
and T 1.1e-7, phibar 1.0e-6 at 10 fm (shear); the bulk case 2e-8 at 10 fm on 13 fm. The tolerances, 1e-5 and 1e-4,
are the issue's 1e-4 where the edge allows it.
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli import analytic
from spherio_cli.analysis import validation
from spherio_cli.eos import build
from spherio_cli.hydro.transport import Transport
from spherio_cli.options import loads
from spherio_cli.state import SPHState

T0, TAU0, DX = 0.45, 1.0, 0.5
CS2 = 1.0 / 3.0 - 0.05
GAS = f'''
import numpy as np
from spherio_cli.eos import State
C = {CS2!r}
A = 0.45 / ((1.0 + C) * 10.0 ** C)  # T = 0.45 GeV at s = 10 fm^-3
class Gas:
    title = "P = c_s^2 e"
    def at_s(self, s, nB=0.0):
        s = np.asarray(s, dtype=float)
        e = A * s ** (1.0 + C)
        z = np.zeros_like(s)
        return State(T=A * (1.0 + C) * s ** C, muB=z, muS=z, e=e, P=C * e, s=s, nB=z, nS=z, cs2=z + C,
                     phase=np.zeros(s.shape, dtype=np.int8))
'''


@pytest.fixture(scope="module")
def pions():
    """ieos 04 and its s at T0."""
    eos = build(loads("set ieos 04", "x.optns"))
    return eos.kernel(), float(eos.at_T(np.array([T0])).s[0])


@pytest.fixture(scope="module")
def power_law(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cseos")
    (folder / "cseos.py").write_text(GAS)
    eos = build(loads("set ieos 99 set usereos cseos:Gas", str(folder / "x.optns"), folder))
    assert eos.lookup_rtol < 1e-6  # a power law: the table is exact to its round-off here
    return eos.kernel(), 10.0


def slab(s: float, half: float) -> SPHState:
    """The slab at rest with the entropy density s [fm^-3] at its centre (module docstring)."""
    return validation.viscous_bjorken_slab(s, half, DX)


def evolve(kernel, state: SPHState, transport: Transport, visinit: int, taus: tuple[float, ...]):
    """T and the stress ratios of the centre particle at the instants ``taus``, and the run (rk4, dtau 0.02 fm)."""
    return validation.viscous_bjorken_centre(kernel, state, transport, visinit, taus)


def test_the_reference_equations_give_the_published_numbers():
    """PHYSICS-viscous V2's table, a row of each kind."""
    taus = [1.5, 2.0, 5.0, 10.0]
    T, ph = analytic.viscous_bjorken(taus, 0.45, 1.0, 0.08)
    np.testing.assert_allclose(T, [0.394516, 0.359608, 0.266840, 0.212430], atol=6e-7)
    np.testing.assert_allclose(ph, [0.035617, 0.031350, 0.016436, 0.010163], atol=6e-7)
    T, ph = analytic.viscous_bjorken(taus, 0.45, 1.0, 0.2, 38.0 / 21.0, phi7=True, navier_stokes=True)
    np.testing.assert_allclose(T, [0.398674, 0.365127, 0.273663, 0.218798], atol=6e-7)
    np.testing.assert_allclose(ph, [0.091484, 0.075613, 0.039855, 0.024607], atol=6e-7)
    T, pb = analytic.bulk_bjorken(taus, 0.45, 1.0, 0.05, CS2, navier_stokes=True)
    np.testing.assert_allclose(T, [0.402244, 0.371455, 0.287701, 0.236733], atol=6e-7)
    np.testing.assert_allclose(pb, [-0.023889, -0.021865, -0.009954, -0.005039], atol=6e-7)


SHEAR = [(0.08, 0, 0), (0.2, 1, 1)]  # eta/s, iviscset (Israel-Stewart, DNMR with phi7), visinit (zero, NS)


def _shear(pions, etas, iviscset, visinit, half, taus, tol_T, tol_ph):
    got, res = evolve(pions[0], slab(pions[1], half), Transport(etas=etas, iviscset=iviscset), visinit, taus)
    T, ph = analytic.viscous_bjorken(taus, T0, TAU0, etas, 4.0 / 3.0 if iviscset == 0 else 38.0 / 21.0,
                                     phi7=iviscset == 1, navier_stokes=visinit == 1)
    np.testing.assert_allclose(got[:, 0], T, rtol=tol_T)
    np.testing.assert_allclose(got[:, 1], ph, rtol=tol_ph)
    np.testing.assert_allclose(got[:, 3], 1.0, rtol=1e-12)  # pi^xx = pi^yy = phi/2: the reconstruction's pi^ee
    entropy = np.asarray(res.log.entropy)
    assert np.all(np.diff(entropy) > 0.0)  # phi > 0: pi:sigma = phi/tau > 0, the entropy grows every step
    # a few edge particles, where the rarefaction's shear starts against pi, produce negative entropy (counted)
    assert max(res.log.extra["negative_production"]) <= 0.01 * len(res.state) and not any(res.log.extra["regulated"])


@pytest.mark.parametrize(("etas", "iviscset", "visinit"), SHEAR)
def test_shear_bjorken_to_5_fm(pions, etas, iviscset, visinit):
    _shear(pions, etas, iviscset, visinit, 9.0, (1.5, 2.0, 5.0), 1e-5, 1e-5)


@pytest.mark.slow
@pytest.mark.parametrize(("etas", "iviscset", "visinit"), SHEAR)
def test_shear_bjorken_to_10_fm(pions, etas, iviscset, visinit):
    _shear(pions, etas, iviscset, visinit, 15.0, (1.5, 2.0, 5.0, 10.0), 1e-4, 1e-4)


def _bulk(power_law, visinit, half, taus, tol):
    got, res = evolve(power_law[0], slab(power_law[1], half), Transport(zetaskind=1, zetas=0.05, shear=False),
                      visinit, taus)
    T, pb = analytic.bulk_bjorken(taus, T0, TAU0, 0.05, CS2, navier_stokes=visinit == 1)
    np.testing.assert_allclose(got[:, 0], T, rtol=tol)
    np.testing.assert_allclose(got[:, 2], pb, rtol=tol)
    assert np.all(got[:, 1] == 0.0)  # iviscosity 02: no shear
    assert np.all(np.diff(np.asarray(res.log.entropy)) > 0.0)  # -Pi theta > 0 with Pi < 0 in an expansion


@pytest.mark.parametrize("visinit", [0, 1])
def test_bulk_bjorken_to_5_fm(power_law, visinit):
    _bulk(power_law, visinit, 8.0, (1.5, 2.0, 5.0), 1e-5)


@pytest.mark.slow
@pytest.mark.parametrize("visinit", [0, 1])
def test_bulk_bjorken_to_10_fm(power_law, visinit):
    _bulk(power_law, visinit, 13.0, (1.5, 2.0, 5.0, 10.0), 1e-6)


def test_the_navier_stokes_limit(pions):
    """eta/s = 0.01 (tau_pi = 0.02 fm at T0, the step capped at half of it), Israel-Stewart from the Navier-Stokes
    value: the centre's T approaches the first-order formula of PHYSICS.md 4.1, T0 (tau0/tau)^(1/3) [1 + 2 (eta/s)
    hbar c/(3 tau0 T0) (1 - (tau0/tau)^(2/3))], as V2's second-order solution does (1.8e-5 at 5 fm, its own
    distance from Navier-Stokes; the ideal T is 1.9e-3 away)."""
    from spherio_cli.units import HBARC

    taus = (1.5, 2.0, 5.0)
    got, _ = evolve(pions[0], slab(pions[1], 9.0), Transport(etas=0.01), 1, taus)
    t = np.asarray(taus)
    ideal = T0 * (TAU0 / t) ** (1.0 / 3.0)
    ns = ideal * (1.0 + 2.0 * 0.01 * HBARC / (3.0 * TAU0 * T0) * (1.0 - (TAU0 / t) ** (2.0 / 3.0)))
    np.testing.assert_allclose(got[:, 0], ns, rtol=2.5e-5, atol=0.0)
    assert np.all(np.abs(ideal / ns - 1.0) > 25 * 2.5e-5)  # 6.9e-4 .. 1.9e-3: the test resolves the viscosity
