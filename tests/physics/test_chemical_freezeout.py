"""Chemical freeze-out (freezeout.chemical.Chemical, checkxn()/recordxn()) beside the thermal one, in Bjorken slabs.

- iquimmode 03/04/06 (T = tempqmout): the xn point is the isotherm T = tempqmout, found by the three-point flintp()
  as the thermal one: in the interior tempfrsxn = tempqmout, the normal (1, 0, 0, 0) and, for the massless pion gas
  (T ~ tau^(-1/3)), tau_xn = tau0 (T0/Tch)^3; it comes before the thermal point (tempqmout > tempfzout).
- iquimmode 01/02 (phase boundaries) with ieos 03 (MIT bag + pion gas, par = [A_H, A_Q, B, T_c], mixed phase at T_c
  for s_H = 4 A_H T_c^3 < s < s_Q = 4 A_Q T_c^3): in Bjorken flow s tau = s0 tau0, so the QGP boundary (02) is at
  tau0 s0/s_Q and the hadron boundary (01) at tau0 s0/s_H. recordxn() puts the crossing on the straight line of s
  between the two levels that bracket it; s = C/tau is convex, the chord lies above it by at most
  dtau^2 C/(4 tau_b^3), so the recorded tau is late by at most dtau^2 tau_c^2/(4 tau_b^3) (tau_b, tau_c: the levels
  before and after). The recorded T is the straight line of T between the two levels too (the module docstring:
  "every quantity linear in between"), within |T_b - T_c| of T_c.
- With the pion gas (ieos 04: no phase transition, every state HADRONIC) modes 01/02 find every particle beyond the
  boundary at tau0 and record its initial state there (n = (1, 0, 0, 0), hasxn True for all). Observed; the module
  docstring's other sentence ("the pion gas none ... gives no such point, and the particle's thermal point stands for
  it (hasxn False)") does not happen: the initial-state rule takes precedence.
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.analysis.validation import bjorken_slab, lattice
from spherio_cli.eos import build
from spherio_cli.freezeout.chemical import Chemical
from spherio_cli.freezeout.lssf import Lssf
from spherio_cli.hydro import solvediff
from spherio_cli.options import loads
from spherio_cli.state import SPHState

TF, TCH = 0.2, 0.25


@pytest.fixture(scope="module")
def bag():
    return build(loads("set ieos 03", "x.optns")).kernel()


def uniform_slab(half, dx, s0, tau0=1.0, hdx=1.75):
    pos = lattice(half, dx)
    n = pos.shape[0]
    zero = np.zeros(n)
    return SPHState(tau0, pos, np.zeros((n, 3)), np.full(n, s0 * tau0 * dx * dx), zero, zero, zero, 2, hdx * dx, 1.0)


def first_level(state, kernel):
    return solvediff.solvediff(state, kernel, solvediff.Settings(0.1, taumax=state.tau)).levels[-1]


def run(state, kernel, chem, dtau, taumax, tf=TF):
    hook = Lssf(tf, state.hxy, state.het, state.dim, extra=[chem])
    res = solvediff.solvediff(state, kernel, solvediff.Settings(dtau, taumax=taumax), hook=hook)
    return hook.finish(res.levels), res


def interior(surface, half):
    return (np.abs(surface.xfrs[:, 1]) < half) & (np.abs(surface.xfrs[:, 2]) < half)


@pytest.mark.parametrize("mode", [3, 4, 6])
def test_isotherm_modes_in_bjorken_flow(pion, mode):
    st = bjorken_slab(pion, 4.0, 0.25)
    t0 = dict(zip(st.ident.tolist(), first_level(st, pion).T.tolist(), strict=True))
    if mode == 4:
        c = loads(f"switch quimfz on set iquimmode 04 set tempqmout {TCH}", "x.optns")
        chem = Chemical.from_config(c, st, c.freezeout.tempqmout, pion)
        assert chem.mode == 4 and chem.tch == TCH
    else:
        chem = Chemical(mode, TCH, st.hxy, st.het, st.dim, pion)
    # dtau = 0.05 fm: the three-point interpolation of T ~ tau^(-1/3) errs by ~4e-6 at tau_xn = 1.73 fm (3.3e-5
    # with dtau = 0.1: the error falls as dtau^3)
    surf, _ = run(st, pion, chem, 0.05, 4.0)
    assert len(surf) == len(st) and np.all(surf.hasxn)
    inner = interior(surf, 1.5)
    assert inner.sum() == 144
    np.testing.assert_allclose(surf.tempfrsxn[inner], TCH, rtol=0, atol=1e-4)
    np.testing.assert_allclose(surf.nrfzxn[inner], np.tile([1.0, 0, 0, 0], (144, 1)), rtol=0, atol=1e-4)
    expected = st.tau * (np.array([t0[i] for i in surf.ident[inner]]) / TCH) ** 3
    np.testing.assert_allclose(surf.xfrsxn[inner, 0], expected, rtol=1e-5)
    assert np.all(surf.xfrsxn[:, 0] < surf.xfrs[:, 0])  # the xn point is earlier than the thermal one
    # dSigma_xn = (nu/s) (1, 0, 0, 0) in the interior, s = 4 A Tch^3 on the isotherm
    s_ch = 4.0 * pion.par[0] * TCH**3
    np.testing.assert_allclose(surf.sfrsxn[inner, 0] * s_ch, surf.snfz[inner], rtol=1e-4)


def boundary_case(bag, mode, s0, taumax, dtau=0.05):
    ah, aq, _, tc = bag.par
    s_b = 4.0 * (aq if mode == 2 else ah) * tc**3
    st = uniform_slab(6.0, 0.25, s0)
    lv0 = first_level(st, bag)
    c = lv0.s[(np.abs(lv0.pos[:, 0]) < 1.5) & (np.abs(lv0.pos[:, 1]) < 1.5)].mean() * st.tau
    chem = Chemical(mode, 0.0, st.hxy, st.het, st.dim, bag)
    surf, res = run(st, bag, chem, dtau, taumax, tf=0.1)
    taus = np.array(res.log.tau)
    s_lv = c / taus  # the interior's s at every level
    k = int(np.nonzero(s_lv <= s_b)[0][0])  # the first level past the boundary (01: s <= s_H; 02: s < s_Q)
    tb, tcl = taus[k - 1], taus[k]
    t_lin = tb + (tcl - tb) * (s_lv[k - 1] - s_b) / (s_lv[k - 1] - s_lv[k])  # the chord's crossing
    t_exact = c / s_b
    bound = (tcl - tb) ** 2 * tcl**2 / (4.0 * tb**3)
    return surf, interior(surf, 1.5), dict(tc=tc, s_b=s_b, c=c, tb=tb, tcl=tcl, t_lin=t_lin, t_exact=t_exact,
                                           bound=bound, k=k)


@pytest.mark.parametrize("mode, s0, taumax", [(2, 9.0, 1.3), (1, 2.0, 3.2)])
def test_phase_boundary_modes_in_bjorken_flow(bag, mode, s0, taumax):
    """02: s0 = 9 fm^-3 (QGP) leaves the QGP at tau0 s0/s_Q = 1.075 fm; 01: s0 = 2 fm^-3 (mixed) reaches the hadron
    gas at tau0 s0/s_H = 2.946 fm; dtau = 0.05 fm: the chord errs by at most 5.8e-4 and 2.1e-4 fm (measured 5.8e-4
    and 6e-5)."""
    surf, inner, g = boundary_case(bag, mode, s0, taumax)
    assert inner.sum() == 144 and np.all(surf.hasxn[inner])
    tau = surf.xfrsxn[inner, 0]
    assert 0.0 <= g["t_lin"] - g["t_exact"] <= g["bound"]
    np.testing.assert_allclose(tau, g["t_lin"], rtol=1e-7)  # the 40 halvings: 2^-40 dtau; s tau const to ~1e-9
    assert np.all(np.abs(tau - g["t_exact"]) <= g["bound"] * (1 + 1e-6))
    assert np.all((tau >= g["tb"]) & (tau <= g["tcl"]))
    # T: the straight line between the levels, which brackets T_c (02: QGP T_b > T_c, mixed T_c after; 01: mixed
    # T_c before, hadron gas after), within |T_b - T_c| of T_c
    tc = g["tc"]
    if mode == 2:
        t_before = (g["c"] / g["tb"] / (4.0 * bag.par[1])) ** (1 / 3)
        width = t_before - tc
    else:
        t_after = (g["c"] / g["tcl"] / (4.0 * bag.par[0])) ** (1 / 3)
        width = tc - t_after
    assert 0.0 < width < 3e-3
    assert np.all(np.abs(surf.tempfrsxn[inner] - tc) <= width * (1 + 1e-6))
    np.testing.assert_allclose(surf.nrfzxn[inner], np.tile([1.0, 0, 0, 0], (144, 1)), rtol=0, atol=1e-4)
    assert np.all(surf.xfrsxn[inner, 0] < surf.xfrs[inner, 0])


@pytest.mark.parametrize("mode, s0, taumax", [(2, 9.0, 1.3), (1, 2.0, 3.2)])
def test_phase_boundary_temperature_is_tc(bag, mode, s0, taumax):
    surf, inner, g = boundary_case(bag, mode, s0, taumax)
    np.testing.assert_allclose(surf.tempfrsxn[inner], g["tc"], rtol=1e-9)


@pytest.mark.parametrize("mode", [1, 2])
def test_phase_boundary_modes_with_the_pion_gas_record_tau0(pion, mode):
    """No phase transition: every particle is HADRONIC at tau0, already past either boundary: all record their
    initial state (module docstring of this test file)."""
    st = bjorken_slab(pion, 3.0, 0.25)
    lv0 = first_level(st, pion)
    assert np.all(lv0.phase == 0)
    chem = Chemical(mode, TCH, st.hxy, st.het, st.dim, pion)
    surf, _ = run(st, pion, chem, 0.1, 4.0)
    assert np.all(surf.hasxn)
    assert np.all(surf.xfrsxn[:, 0] == st.tau)
    np.testing.assert_array_equal(surf.nrfzxn, np.tile([1.0, 0, 0, 0], (len(st), 1)))
    t0 = dict(zip(lv0.ident.tolist(), lv0.T.tolist(), strict=True))
    np.testing.assert_array_equal(surf.tempfrsxn, [t0[i] for i in surf.ident])
    assert len(chem.records) == 1  # only the initial call records
