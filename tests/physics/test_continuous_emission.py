"""Continuous emission (freezeout.continuous.Emission, checkce()/probce()) beside the thermal freeze-out (Lssf).

- kappa -> infinity: P = exp(-kappa s^2/|ds/dtau|) -> 0, nothing is emitted and the surface is the sharp
  Cooper-Frye one of Lssf alone, array for array.
- kappa small: P -> 1, nearly every particle escapes at the first level it can (the second level: ds/dtau needs two),
  except those in the QGP phase (MIT bag EOS, ieos 03), which are emitted only once they have left it.
- probce(): P = exp(-kappa s^2/|ds/dtau|). In Bjorken flow s tau = const, ds/dtau = -s/tau, so P = exp(-kappa s tau)
  (= exp(-kappa s0 tau0), constant in time). Emission differentiates s backward over one step:
  (s_n - s_{n-1})/dtau = -s0 tau0/(tau_n tau_{n-1}) = -s_n/tau_{n-1}, so the recorded P is exp(-kappa s_n tau_{n-1})
  exactly (to round-off), and differs from the continuum exp(-kappa s_n tau_n) by the factor exp(kappa s_n dtau) in
  the exponent: |ln P_recorded - ln P_exact| = kappa s_n dtau (the first-order error of the backward difference).
- The Monte Carlo of checkce(): the share dP/(1 - P_prev) of the still free particles escapes at each level, so the
  fraction emitted by level n is P_n while P grows (binomial statistics); where P falls (Bjorken's backward P,
  exp(-kappa s0 tau0 tau_{n-1}/tau_n), falls with n) nobody more is emitted: the fraction is the running maximum.
- Every element carries its particle's entropy, s u.dSigma = nu; every particle freezes once; the draws come from the
  event's generator: same seed, same surface.
"""

from __future__ import annotations

from collections import deque

import numpy as np
import pytest

from spherio_cli.analysis.validation import bjorken_slab, lattice
from spherio_cli.eos import build
from spherio_cli.eos.base import QGP
from spherio_cli.freezeout.continuous import Emission
from spherio_cli.freezeout.lssf import CONTINUOUS, Lssf
from spherio_cli.hydro import solvediff
from spherio_cli.options import loads
from spherio_cli.state import FreezeoutSurface, Particles, SPHState

TF = 0.2


@pytest.fixture(scope="module")
def bag():
    """ieos 03: MIT bag QGP + massless pion gas, par = [A_H, A_Q, B, T_c], mixed phase s_H < s < s_Q."""
    return build(loads("set ieos 03", "x.optns")).kernel()


def run(state, kernel, dtau, taumax, kappa=None, seed=1, tf=TF, spy=None):
    extra = [] if kappa is None else [Emission(kappa, state.hxy, state.het, state.dim, np.random.default_rng(seed),
                                               tf)]
    hook = Lssf(tf, state.hxy, state.het, state.dim, extra=extra)
    call = hook if spy is None else spy(hook)
    res = solvediff.solvediff(state, kernel, solvediff.Settings(dtau, taumax=taumax), hook=call)
    return hook.finish(res.levels), res, hook


def first_level(state, kernel):
    """The SPH fluid at tau0 (s, T, phase of every particle, by label)."""
    return solvediff.solvediff(state, kernel, solvediff.Settings(0.1, taumax=state.tau)).levels[-1]


def entropy_flux(surface):
    return surface.ssfz * np.einsum("ij,ij->i", surface.u_contravariant, surface.sfrs)


def interior(surface, half):
    return (np.abs(surface.xfrs[:, 1]) < half) & (np.abs(surface.xfrs[:, 2]) < half)


def uniform_slab(kernel, half, dx, s0, tau0=1.0, hdx=1.75):
    """A slab at rest with a uniform s0 [fm^-3] at tau0 (any EOS): nu = s0 tau0 dx^2."""
    pos = lattice(half, dx)
    n = pos.shape[0]
    zero = np.zeros(n)
    return SPHState(tau0, pos, np.zeros((n, 3)), np.full(n, s0 * tau0 * dx * dx), zero, zero, zero, 2, hdx * dx, 1.0)


# --- (a) kappa -> infinity --------------------------------------------------------------------------------------

def test_infinite_kappa_gives_back_the_sharp_surface(pion):
    st = bjorken_slab(pion, 3.0, 0.25)
    sharp, _, _ = run(st, pion, 0.1, 4.0)
    cont, _, hook = run(st, pion, 0.1, 4.0, kappa=1e12, seed=3)
    assert hook.extra[0].emitted == 0 and not np.any(cont.kind == CONTINUOUS)
    assert len(cont) == len(sharp) == len(st)
    for name in ("ident", "kind", "xfrs", "sfrs"):
        assert np.array_equal(getattr(cont, name), getattr(sharp, name)), name
    for name in FreezeoutSurface.names():  # and every other array alike
        assert np.array_equal(getattr(cont, name), getattr(sharp, name)), name


# --- (b) kappa small ----------------------------------------------------------------------------------------------

def test_small_kappa_emits_nearly_everything_at_the_first_level(pion):
    st = bjorken_slab(pion, 3.0, 0.25)
    surf, res, _ = run(st, pion, 0.1, 4.0, kappa=1e-3)
    tau1 = res.log.tau[1]
    cont = surf.kind == CONTINUOUS
    assert cont.mean() > 0.98
    assert np.mean(surf.xfrs[cont, 0] == tau1) > 0.95  # the first level where ds/dtau exists
    assert np.all(surf.ppfz[cont] > 0.98) and np.all(surf.ppfz[~cont] == 0.0)
    np.testing.assert_allclose(entropy_flux(surf), surf.snfz, rtol=1e-12)


def test_no_emission_from_the_qgp(bag):
    """A slab in the QGP at tau0 (s0 = 12 fm^-3 > s_Q): with kappa = 1e-3 fm^2 nothing escapes while it is QGP;
    the interior leaves the QGP at tau0 s0/s_Q = 1.43 fm and is emitted at the first level after that."""
    _, aq, _, tc = bag.par
    s_q = 4.0 * aq * tc**3
    s0 = 12.0
    st = uniform_slab(bag, 3.0, 0.25, s0)
    lv0 = first_level(st, bag)
    assert np.mean(lv0.phase == QGP) > 0.8  # the edge rows are in the mixed phase (fewer neighbours)

    seen = []  # (ident, phase at the emission level) of every kind-2 element, as the hook made it

    def spy(hook):
        def call(levels):
            before = len(hook.parts)
            out = hook(levels)
            now = levels[-1]
            for part in hook.parts[before:]:
                k2 = part.ident[part.kind == CONTINUOUS]
                where = np.searchsorted(now.ident, k2)
                assert np.array_equal(now.ident[where], k2)
                seen.extend(zip(k2.tolist(), now.phase[where].tolist(), strict=True))
            return out
        return call

    surf, res, _ = run(st, bag, 0.05, 2.0, kappa=1e-3, tf=0.1, spy=spy)
    cont = surf.kind == CONTINUOUS
    assert cont.sum() > 0.9 * len(st) and len(seen) == cont.sum()
    assert all(ph != QGP for _, ph in seen)
    assert np.all(surf.ssfz[cont] < s_q) and np.all(surf.tempfz[cont] <= tc * (1 + 1e-12))
    inner = cont & interior(surf, 1.0)
    assert inner.sum() > 50
    s0_int = lv0.s[np.abs(lv0.pos[:, 0]) < 1.0].mean()
    t_out = st.tau * s0_int / s_q  # s tau = const: the interior leaves the QGP here
    taus = np.array(res.log.tau)
    first_after = taus[np.searchsorted(taus, t_out)]
    assert np.all(surf.xfrs[inner, 0] >= t_out) and np.all(surf.xfrs[inner, 0] <= first_after + 0.05 + 1e-9)
    np.testing.assert_allclose(entropy_flux(surf), surf.snfz, rtol=1e-12)
    assert np.array_equal(np.sort(surf.ident), np.sort(st.ident))


# --- (c) probce() -------------------------------------------------------------------------------------------------

def test_probability_formula():
    em = Emission(0.3, 0.4, 1.0, 2, np.random.default_rng(0))
    s = np.array([1.0, 2.5, 4.0, 0.7, 3.0])
    ds = np.array([-0.5, -3.0, -10.0, 0.0, 0.2])
    p = em.probability(s, ds)
    hand = np.array([np.exp(-0.3 * 1.0 / 0.5), np.exp(-0.3 * 6.25 / 3.0), np.exp(-0.3 * 16.0 / 10.0), 0.0, 0.0])
    np.testing.assert_allclose(p, hand, rtol=1e-15, atol=0)
    # Bjorken: ds/dtau = -s/tau, P = exp(-kappa s tau)
    tau = np.array([1.0, 1.7, 3.2, 6.0])
    sb = np.array([5.0, 2.0, 1.1, 0.3])
    np.testing.assert_allclose(em.probability(sb, -sb / tau), np.exp(-0.3 * sb * tau), rtol=1e-14)


def test_recorded_probability_in_bjorken_flow(pion):
    """ppfz of the interior elements = exp(-kappa s tau) within the backward difference's error kappa s dtau in the
    exponent (module docstring), and exp(-kappa s_n tau_{n-1}) to round-off."""
    kappa, dtau = 0.05, 0.05
    st = bjorken_slab(pion, 3.0, 0.25)
    surf, res, _ = run(st, pion, dtau, 2.0, kappa=kappa, tf=0.1)
    taus = np.array(res.log.tau)
    inner = (surf.kind == CONTINUOUS) & interior(surf, 1.0)
    assert inner.sum() >= 40
    tau_n = surf.xfrs[inner, 0]
    n = np.searchsorted(taus, tau_n)
    assert np.array_equal(taus[n], tau_n)  # emitted at a level
    s = surf.ssfz[inner]
    lnp = np.log(surf.ppfz[inner])
    exact = -kappa * s * tau_n
    err = np.abs(lnp - exact)
    bound = kappa * s * (tau_n - taus[n - 1])
    assert np.all(err <= bound * (1 + 1e-6)) and np.all(err >= 0.5 * bound)
    # round-off of s (~1e-16 relative, and the interior's s tau constant to ~1e-9) is amplified by the difference
    # (s_n - s_{n-1})/s_n ~ dtau/tau: 1.9e-8 measured
    np.testing.assert_allclose(lnp, -kappa * s * taus[n - 1], rtol=1e-7)
    # s tau = s0 tau0 in the interior
    lv0 = first_level(st, pion)
    s0 = lv0.s[(np.abs(lv0.pos[:, 0]) < 1.0) & (np.abs(lv0.pos[:, 1]) < 1.0)]
    np.testing.assert_allclose(s * tau_n, s0.mean(), rtol=1e-9)


# --- (d) the emitted fraction per step ------------------------------------------------------------------------------

def test_bjorken_fraction_is_the_running_maximum_of_p(pion):
    """In Bjorken flow the backward P_n = exp(-kappa s0 tau0 tau_{n-1}/tau_n) falls with n: the interior escapes
    at the first step with P_1 (binomial), and nobody after."""
    kappa = 0.15
    st = bjorken_slab(pion, 6.0, 0.2)
    lv0 = first_level(st, pion)
    surf, res, _ = run(st, pion, 0.1, 2.5, kappa=kappa, tf=0.1, seed=11)
    taus = np.array(res.log.tau)
    ins = interior(surf, 2.45)
    n_int = int(ins.sum())
    assert n_int == 576
    c = lv0.s[(np.abs(lv0.pos[:, 0]) < 2.45) & (np.abs(lv0.pos[:, 1]) < 2.45)].mean() * st.tau
    p = np.exp(-kappa * c * taus[:-1] / taus[1:])  # P at levels 1, 2, ...
    assert np.all(np.diff(p) < 0)
    emitted = surf.xfrs[ins & (surf.kind == CONTINUOUS), 0]
    for k in range(1, len(taus)):
        frac = np.sum(emitted <= taus[k] + 1e-12) / n_int
        pmax = p[:k].max()
        sigma = np.sqrt(pmax * (1 - pmax) / n_int)
        assert abs(frac - pmax) < 5 * sigma, (k, frac, pmax)
    assert np.all(emitted == taus[1])


def _level(tau, pos, s, ident, nu):
    n = len(s)
    z = np.zeros(n)
    return Particles(tau, pos, np.zeros((n, 3)), nu, z, z, z, 2, 1.0, 1.0, ident, gamma=np.ones(n), sigma=s * tau,
                     s=s, e=3 * s, P=s, T=np.full(n, 0.3), mu_B=z, cs2=np.full(n, 1 / 3))


def test_cumulative_fraction_equals_p_while_p_grows():
    """A large uniform slab whose s falls as tau^-3 (P = exp(-kappa s tau/3) grows as the fluid thins): the
    fraction emitted by level n is P_n within 5 binomial sigma at every n, from the draws dP/(1 - P_prev)."""
    kappa, s0, dt = 0.7, 8.0, 0.1
    pos = lattice(4.0, 0.1)
    n = pos.shape[0]
    ident = np.arange(n, dtype=np.int64)
    nu = np.full(n, s0 * 0.01)
    em = Emission(kappa, 0.175, 1.0, 2, np.random.default_rng(5))
    hook = Lssf(0.0, 0.175, 1.0, 2, extra=[em])
    levels = deque(maxlen=3)
    taus = 1.0 + dt * np.arange(25)
    ps = []
    for k, tau in enumerate(taus):
        s = np.full(n, s0 * tau**-3)
        levels.append(_level(tau, pos, s, ident, nu))
        hook(tuple(levels))
        if k:
            ds = s0 * (tau**-3 - taus[k - 1] ** -3) / dt
            ps.append(np.exp(-kappa * s[0] ** 2 / abs(ds)))
    ps = np.array(ps)
    assert np.all(np.diff(ps) > 0) and ps[0] < 0.3 and ps[-1] > 0.5
    surf = hook.finish(tuple(levels))
    emitted = surf.xfrs[surf.kind == CONTINUOUS, 0]
    for k in range(1, len(taus)):
        frac = np.sum(emitted <= taus[k] + 1e-12) / n
        sigma = np.sqrt(ps[k - 1] * (1 - ps[k - 1]) / n)
        assert abs(frac - ps[k - 1]) < 5 * sigma, (k, frac, ps[k - 1], sigma)
        at = surf.ppfz[(surf.kind == CONTINUOUS) & (surf.xfrs[:, 0] == taus[k])]
        np.testing.assert_allclose(at, ps[k - 1], rtol=1e-12)
    np.testing.assert_allclose(entropy_flux(surf), surf.snfz, rtol=1e-12)
    assert np.array_equal(np.sort(surf.ident), ident)


# --- (e) entropy, once, reproducible ------------------------------------------------------------------------------

def test_entropy_once_and_reproducible(pion):
    st = bjorken_slab(pion, 3.0, 0.25)
    a, _, _ = run(st, pion, 0.1, 5.0, kappa=0.1, seed=21)
    b, _, _ = run(st, pion, 0.1, 5.0, kappa=0.1, seed=21)
    c, _, _ = run(st, pion, 0.1, 5.0, kappa=0.1, seed=22)
    for surf in (a, c):
        kinds = np.bincount(surf.kind, minlength=4)
        assert kinds[CONTINUOUS] > 0 and kinds[0] > 0  # both emitted and thermally frozen elements
        np.testing.assert_allclose(entropy_flux(surf), surf.snfz, rtol=1e-12)
        assert np.array_equal(np.sort(surf.ident), np.sort(st.ident))
        assert len(np.unique(surf.ident)) == len(surf)
    for name in FreezeoutSurface.names():
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert not (np.array_equal(a.ident, c.ident) and np.array_equal(a.kind, c.kind))
