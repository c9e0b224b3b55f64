"""Thermal freeze-out (freezeout.lssf) against analytic surfaces: a Bjorken slab and ideal Gubser flow.

- Bjorken (PHYSICS.md 4.1): in the interior, which the edge rarefaction has not reached by the freeze-out, every
  element has tempfz = T_f, the normal (1, 0, 0, 0) (T does not vary in x, y there), tau_f = tau0 (T0/T_f)^3 of the
  particle's own T0 (the three-point interpolation of T ~ tau^(-1/3) over steps of 0.1 fm errs by ~1e-6), and
  sum sfrs_tau = sum nu/s(T_f): the entropy flux through the surface is the entropy of the fluid.
- Gubser (PHYSICS.md 4.2): the elements lie on the analytic isotherm T(tau, r) = T_f, and their normals point along
  the analytic -d_mu T, within the SPH smoothing error of the T field, which falls as h^2.
- Every element carries the entropy of its particle: s u.dSigma = nu to round-off.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from spherio_cli.analysis.validation import Gubser, bjorken_slab, gubser_state
from spherio_cli.freezeout.lssf import INITIAL, THERMAL, Lssf
from spherio_cli.hydro import solvediff

pytestmark = pytest.mark.slow  # 10 s on the 2-core CI machine: outside make test-fast

TF = 0.2


def freeze(state, kernel, dtau, taumax, tf=TF, leave=False):
    hook = Lssf(tf, state.hxy, state.het, state.dim, leave=leave)
    res = solvediff.solvediff(state, kernel, solvediff.Settings(dtau, taumax=taumax), hook=hook)
    return hook.finish(res.levels), res, hook


def entropy_flux(surface):
    return surface.ssfz * np.einsum("ij,ij->i", surface.u_contravariant, surface.sfrs)


def test_bjorken_slab_freezes_on_the_isochrone(pion):
    st = bjorken_slab(pion, 6.0, 0.25)
    t0 = solvediff.solvediff(st, pion, solvediff.Settings(0.1, taumax=st.tau)).levels[-1].T
    surf, _, hook = freeze(st, pion, 0.1, 5.0)
    assert len(surf) == len(st) and np.all(surf.kind == THERMAL)
    np.testing.assert_allclose(entropy_flux(surf), surf.snfz, rtol=1e-13)
    inner = (np.abs(surf.xfrs[:, 1]) < 2.0) & (np.abs(surf.xfrs[:, 2]) < 2.0)
    assert inner.sum() == 256
    np.testing.assert_allclose(surf.tempfz[inner], TF, rtol=0, atol=1e-4)
    np.testing.assert_allclose(surf.nrfz[inner], np.tile([1.0, 0, 0, 0], (256, 1)), rtol=0, atol=1e-4)
    t0_of = dict(zip(st.ident, t0, strict=True))
    expected = st.tau * (np.array([t0_of[i] for i in surf.ident[inner]]) / TF) ** 3
    np.testing.assert_allclose(surf.xfrs[inner, 0], expected, rtol=1e-5)
    s_f = 4.0 * pion.par[0] * TF**3
    assert abs(surf.sfrs[inner, 0].sum() / (surf.snfz[inner].sum() / s_f) - 1.0) < 1e-3
    assert hook.fallbacks == 0


def test_particles_below_tf_at_tau0_are_on_the_initial_surface(pion):
    st = bjorken_slab(pion, 3.0, 0.25, T0=0.15)  # everything below T_f = 0.2 from the start
    surf, _, _ = freeze(st, pion, 0.1, 1.3)
    assert np.all(surf.kind == INITIAL) and np.all(surf.xfrs[:, 0] == st.tau)
    np.testing.assert_array_equal(surf.nrfz, np.tile([1.0, 0, 0, 0], (len(st), 1)))
    np.testing.assert_allclose(entropy_flux(surf), surf.snfz, rtol=1e-13)


def gubser_isotherm(flow: Gubser, r: float, tf: float) -> float:
    return brentq(lambda t: flow.T(t, np.array([r]))[0] - tf, 0.2, 50.0)


def gubser_surface_errors(pion, dx: float, tf: float = 0.3) -> tuple[float, float, float]:
    """Mean |tau_f - tau_an| [fm], mean and max |n - n_an| of the directions: thermal elements at r < 2.5 fm."""
    flow = Gubser()
    st = gubser_state(pion, 4.5, dx, 2.0)
    surf, _, _ = freeze(st, pion, 0.02, 3.0, tf)
    np.testing.assert_allclose(entropy_flux(surf), surf.snfz, rtol=1e-12)
    assert np.array_equal(np.sort(surf.ident), np.sort(st.ident))
    r = np.hypot(surf.xfrs[:, 1], surf.xfrs[:, 2])
    sel = (surf.kind == THERMAL) & (r < 2.5)
    assert sel.sum() > 300
    tau_an = np.array([gubser_isotherm(flow, ri, tf) for ri in r[sel]])
    tau, x, y = surf.xfrs[sel, 0], surf.xfrs[sel, 1], surf.xfrs[sel, 2]
    h = 1e-5

    def T(t, xx, yy):
        return flow.T(t, np.hypot(xx, yy))

    # the analytic -d_mu T (covariant tau, x, y) by central differences; directions compared as Euclidean unit
    # vectors: the Minkowski-unit normal's components diverge where the isotherm turns from time-like to space-like
    # (r ~ 1.5 fm here), which says nothing about its direction
    d = np.column_stack([(T(tau + h, x, y) - T(tau - h, x, y)) / (2 * h),
                         (T(tau, x + h, y) - T(tau, x - h, y)) / (2 * h),
                         (T(tau, x, y + h) - T(tau, x, y - h)) / (2 * h)])
    n_an = -d / np.linalg.norm(d, axis=1)[:, None]
    n = surf.nrfz[sel, :3] / np.linalg.norm(surf.nrfz[sel, :3], axis=1)[:, None]
    err_n = np.linalg.norm(n - n_an, axis=1)
    err_tau = np.abs(tau - tau_an)
    print(f"Gubser T_f = {tf} GeV, dx = {dx} fm, h = {2 * dx} fm: |tau_f - tau_an| mean {err_tau.mean():.2e} fm, "
          f"normal directions mean {err_n.mean():.2e}, max {err_n.max():.2e}")
    return float(err_tau.mean()), float(err_n.mean()), float(err_n.max())


def test_gubser_surface_is_the_analytic_isotherm(pion):
    """The errors are those of the SPH fields (the smoothing, O(h^2)): at dx = 0.1 fm, h = 0.2 fm (measured) tau_f
    within 0.010 fm and the normals' directions within 0.041 on average (0.10 at most, near the edge); at dx = 0.05
    fm, h = 0.1 fm 0.0021 fm and 0.0105 (0.030): both fall four times when h halves; halving dtau changes nothing."""
    coarse = gubser_surface_errors(pion, 0.1)
    fine = gubser_surface_errors(pion, 0.05)
    assert fine[0] < 0.004 and fine[1] < 0.02 and fine[2] < 0.06
    assert coarse[0] / fine[0] > 3.0 and coarse[1] / fine[1] > 3.0


def test_ihydromode_01_takes_the_frozen_particles_out_of_the_eom(pion):
    st = gubser_state(pion, 3.0, 0.2, 2.0)
    surf, res, _ = freeze(st, pion, 0.05, 2.5, 0.3, leave=True)
    frozen = surf.ident[surf.kind == THERMAL]
    left = dict(zip(res.state.ident, res.left_at, strict=True))
    when = np.array([left[i] for i in frozen])
    tau_f = surf.xfrs[surf.kind == THERMAL, 0]
    assert np.all(np.isfinite(when))
    # they leave at the level that confirmed the freeze-out: two steps after the crossing at most
    assert np.all((when >= tau_f) & (when <= tau_f + 2 * 0.05 + 1e-9))


@pytest.mark.parametrize("tf", [0.25, 0.35])
def test_every_particle_freezes_once(pion, tf):
    st = gubser_state(pion, 3.0, 0.2, 2.0)
    surf, _, _ = freeze(st, pion, 0.05, 4.0, tf)
    assert np.array_equal(np.sort(surf.ident), np.sort(st.ident))
