"""The 1D Riemann problem with a first-order EOS (ieos 03, bag + massless pions: mixed phase e = 0.081-1.300
GeV/fm^3 at T_c, c_s^2 = 0 inside it): ideal entropy SPH against a conservative finite-volume solution
(``analysis.riemann_fv``: HLLE, minmod, RK2), the reference checked first against the analytic conformal problem.

Set-up: e_L = 2.0 GeV/fm^3 (QGP) for x < 0, e_R = 0.02 GeV/fm^3 (hadron gas) for x > 0, at rest, evolved for 1
fm/c on [-1.5, 1.5] fm (the vacuum beyond sends rarefactions in at c_s = 0.58; they stay clear of the waves). The
solution: a rarefaction fan in the QGP that stops at the edge of the mixed phase (e = 1.300, v = 0.2266), a plateau
there, a rarefaction shock from the mixed phase straight to hadron gas (e = 0.0618, v = 0.4578: c_s jumps
from 0 to 1/sqrt(3), so the expansion steepens into a discontinuity) and a compression shock into the right state.

SPH (``validation.riemann_state``: particles of equal entropy, dx_R = 0.02 fm, h = 0.04 fm, RK2, dt = h/8) gets the
fan, the mixed-phase plateau and, to within h, where the rarefaction shock starts. It cannot get the hadron gas
behind it: the shock makes entropy (4e-4 of the total in the finite-volume solution, in the matter that crosses it)
and SPH keeps every particle's entropy, so SPH spreads the shock into a ramp and the particles that cross ring with
velocities from 0.14 to 0.68 around the true 0.458; the scatter, 30%, 22%, 18% at dx_R = 0.02, 0.01, 0.005 fm,
shrinks only slowly (docs/validation/README.md). That is the known defect
kept visible by the strict xfail below; it is what makes eps_p(tau) of a first-order EOS fall below MUSIC's at late
times (docs/validation/flow.md), and the dissipation that removes it comes with viscous SPH (bulk viscosity).
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli import analytic
from spherio_cli.analysis import riemann_fv, validation
from spherio_cli.eos import build
from spherio_cli.hydro import solvediff
from spherio_cli.options import loads

pytestmark = pytest.mark.slow  # 8 s on the 2-core CI machine: outside make test-fast

E_L, E_R, DURATION, HALF = 2.0, 0.02, 1.0, 1.5
E_MIXED, V_MIXED, E_HAD, V_HAD = 1.300, 0.2266, 0.0618, 0.4578  # the finite-volume plateaus (6000 cells, t = 2)


@pytest.fixture(scope="module")
def bag():
    return build(loads("set ieos 03", "x.optns"))


@pytest.fixture(scope="module")
def reference(bag):
    return riemann_fv.riemann(bag, E_L, E_R, DURATION, half=HALF, cells=2400)


@pytest.fixture(scope="module")
def particles(bag):
    s = bag.at_e(np.array([E_L, E_R])).s
    st = validation.riemann_state(float(s[0]), float(s[1]), HALF, 0.02, 2.0)
    fin, _ = solvediff.evolve(st, bag.kernel(), st.hxy / 8.0, st.tau + DURATION, "rk2")
    fl = validation.sph_fluid(fin, bag.kernel())
    order = np.argsort(fin.pos[:, 0])
    return fin.pos[order, 0], fl.e[order], (fl.u[:, 0] / fl.gamma)[order], fin.hxy


def test_reference_solves_the_conformal_problem():
    """The finite-volume solver against PHYSICS.md 4.3 (e_L/e_R = 10, P = e/3) at t = 0.3 fm/c, 1000 cells of
    1.2 mm: plateau e and v within 1e-3 (a conservative scheme gets the Taub plateau; measured 2e-5), fan L1 < 1%."""
    sol = riemann_fv.riemann(build(loads("set ieos 04", "x.optns")), 10.0, 1.0, 0.3, half=0.6, cells=1000)
    e_p, v_p, xi_t, v_sh = analytic.riemann_plateau(10.0, 1.0)
    plateau = (sol.x > xi_t * 0.3 + 0.03) & (sol.x < v_sh * 0.3 - 0.03)
    assert abs(np.mean(sol.e[plateau]) / e_p - 1.0) < 1e-3
    assert abs(np.mean(sol.v[plateau]) / v_p - 1.0) < 1e-3
    fan = (sol.x > -0.3 / analytic.SQRT3 + 0.03) & (sol.x < xi_t * 0.3 - 0.03)
    e_fan, _ = analytic.riemann(sol.x[fan] / 0.3, 10.0, 1.0)
    assert validation.l1(sol.e[fan], e_fan) < 1e-2


def test_reference_first_order_plateaus(reference):
    """The mixed-phase edge and the hadron gas behind the rarefaction shock, as the finite-volume solution has
    them at t = 2 fm/c on 6000 cells, are there at t = 1 on 2400 cells (to 0.5%), and the entropy grows."""
    mixed = (reference.x > -0.2) & (reference.x < 0.1)
    hadron = (reference.x > 0.35) & (reference.x < 0.65)
    assert abs(np.mean(reference.e[mixed]) / E_MIXED - 1.0) < 5e-3
    assert abs(np.mean(reference.v[mixed]) / V_MIXED - 1.0) < 5e-3
    assert abs(np.mean(reference.e[hadron]) / E_HAD - 1.0) < 5e-3
    assert abs(np.mean(reference.v[hadron]) / V_HAD - 1.0) < 5e-3
    assert reference.entropy > reference.entropy0


def shock_position(x, e):
    """Where e, scanned from the left, first falls below the midpoint of the mixed edge and the hadron gas."""
    mid = 0.5 * (E_MIXED + E_HAD)
    i = int(np.nonzero((x > -0.2) & (e < mid))[0][0])
    return x[i - 1] + (x[i] - x[i - 1]) * (e[i - 1] - mid) / (e[i - 1] - e[i])


def test_sph_mixed_phase_and_rarefaction_shock(particles, reference):
    """SPH's mixed-phase plateau, 3 h inside its ends (the fan's end at x = -0.35 fm, the rarefaction shock at
    0.21 fm), within 2% of the reference in e and v (measured -1.5% and +1.5%), and its rarefaction shock within 2 h
    of the reference's (measured +0.5 h)."""
    x, e, v, h = particles
    sel = (x > -0.35 + 3 * h) & (x < 0.21 - 3 * h)
    ref = (reference.x > -0.35 + 3 * h) & (reference.x < 0.21 - 3 * h)
    assert abs(np.mean(e[sel]) / np.mean(reference.e[ref]) - 1.0) < 0.02
    assert abs(np.mean(v[sel]) / np.mean(reference.v[ref]) - 1.0) < 0.02
    assert abs(shock_position(x, e) - shock_position(reference.x, reference.e)) < 2.0 * h


@pytest.mark.xfail(strict=True, reason="ideal entropy SPH makes no entropy at the rarefaction shock (module doc)")
def test_sph_hadron_gas_behind_the_rarefaction_shock(particles, reference):
    """The hadron gas between the rarefaction shock and the compression shock: every particle's v within 10% of the
    reference's. Today they scatter from 0.1 to 0.6 around 0.458."""
    x, _, v, h = particles
    ref = (reference.x > 0.35) & (reference.x < 0.65)
    v_ref = np.mean(reference.v[ref])
    lo, hi = shock_position(reference.x, reference.e) + 4 * h, 0.65
    sel = (x > lo) & (x < hi)
    assert sel.sum() >= 3
    assert np.max(np.abs(v[sel] / v_ref - 1.0)) < 0.10
