"""Ideal entropy SPH in the Cartesian 1-D mode (``SPHState(dim=1)``: t for tau, sigma* = gamma s) against the
conformal relativistic Riemann problem e_L/e_R = 10, P = e/3 (PHYSICS.md 4.3; massless pions, ieos 04).

Set-up (``analysis.validation.shock_tube_state``): e_L = 10, e_R = 1 GeV/fm^3 at rest, the discontinuity at x0 = 0
when the clock reads t0 = 1 fm/c; particles of equal entropy nu = s_R dx_R on [-1, 1] fm, spaced dx_R = 0.004 fm on
the right and dx_R s_R/s_L = 7.1e-4 fm on the left (1655 particles), so that the plateau, made of left and right
particles alike, has one spacing and no spurious contact; h = 2 dx_R = 0.008 fm; RK2 (midpoint), dt = 0.001 fm/c,
to t - t0 = 0.4 fm/c. The vacuum beyond +-1 fm sends rarefactions inwards at c_s; they reach +-0.77 fm by then,
far from the waves (the rarefaction head at -0.23 fm, the shock at 0.30 fm).

Checks: the plateau (4 h inside its ends) has mean e and v within 2% of e_p = 0.313983 e_L and v_p = 0.463381
(measured -0.3% and -0.5%), and the shock (e crossing (e_p + e_R)/2) is within 2 h of x0 + v_sh (t - t0)
(measured -0.6 h). Ideal entropy SPH keeps every particle's entropy, so it cannot produce the shock's entropy: the
particles behind the shock ring (up to ~30% in e pointwise), and the compression is close to isentropic, whose
plateau (e_p = sqrt(e_L e_R), v_p = 0.4611) is within 0.7% of the Taub one: the 2% test cannot tell them apart.
The initially sharp discontinuity delays the rarefaction by O(h): its L1 error in e is 2.3% at h = 0.008 fm and
halves with h.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from spherio_cli.analysis import validation
from spherio_cli.eos import build
from spherio_cli.hydro import solvediff
from spherio_cli.options import loads

HALF, DX_R, HDX, DT, DURATION, METHOD = 1.0, 0.004, 2.0, 0.001, 0.4, "rk2"


@pytest.fixture(scope="module")
def kernel():
    return build(loads("set ieos 04", "x.optns")).kernel()


def run(kernel, tube: validation.ShockTube):
    st = validation.shock_tube_state(kernel, HALF, DX_R, HDX, tube)
    fin, log = solvediff.evolve(st, kernel, DT, tube.t0 + DURATION, METHOD)
    return st, fin, log


def test_shock_tube_plateau_and_shock(kernel):
    t = time.perf_counter()
    tube = validation.ShockTube(10.0, 1.0, 0.0, 1.0)
    st, fin, log = run(kernel, tube)
    m = validation.shock_tube_measure(fin, kernel, tube)
    msg = (f"plateau e {m['e_rel']:+.2%} (max {m['e_maxdev']:.1%}), v {m['v_rel']:+.2%} (max {m['v_maxdev']:.1%}) "
           f"over {m['n_plateau']} particles; shock {m['shock_h']:+.2f} h; fan L1(e) {m['fan_l1']:.2e} "
           f"(dx_R {DX_R} fm, h {fin.hxy:g} fm, dt {DT}, {METHOD}; {time.perf_counter() - t:.1f} s)")
    print("\nshock tube:", msg)
    assert fin.tau == pytest.approx(tube.t0 + DURATION, abs=1e-12)
    assert m["n_plateau"] > 100, msg
    assert abs(m["e_rel"]) < 0.02 and abs(m["v_rel"]) < 0.02, msg
    assert abs(m["shock_h"]) < 2.0, msg
    # ideal SPH: the entropy is exact, and the Cartesian energy E = sum nu (w gamma^2 - P)/sigma* is conserved by
    # the semi-discrete equations (the vacuum edges included): here to the steps' accuracy
    a = log.arrays()
    np.testing.assert_allclose(a["entropy"], st.total_entropy, rtol=1e-12)
    assert abs(a["energy"][-1] / a["energy"][0] - 1.0) < 1e-4, a["energy"][[0, -1]]
    assert np.all(a["dez"] == 0.0)


def test_shock_tube_does_not_depend_on_the_clock(kernel):
    """In the Cartesian mode tau is the time t and enters the EOM nowhere: starting the clock at t0 = 1 or 5 gives
    the same particles."""
    _, a, _ = run(kernel, validation.ShockTube(10.0, 1.0, 0.0, 1.0))
    _, b, _ = run(kernel, validation.ShockTube(10.0, 1.0, 0.0, 5.0))
    np.testing.assert_allclose(b.pos, a.pos, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.u, a.u, rtol=0, atol=1e-8)
