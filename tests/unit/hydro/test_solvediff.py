"""hydro/solvediff.py: the time loop and its bookkeeping (solvediff.solvediff with solvediff.Settings): the end at
taumax, steps shortened onto the snapshot instants, particles leaving the EOM below tempfinal and streaming freely,
the energy bookkeeping E + E_z + E_out + E_cut, the freeze-out hook, the order of the three steppers, splitting,
the diagnostics of a non-physical particle, the step limit, and the Cartesian 1-D and 3+1D geometries."""

from __future__ import annotations

import itertools
import math
import re

import numpy as np
import pytest

from spherio_cli.errors import NumericalError
from spherio_cli.hydro import eom, solvediff
from spherio_cli.hydro.solvediff import Settings
from spherio_cli.state import Particles, SPHState

TAU0 = 1.0


def entropy_density(kernel, temp: np.ndarray) -> np.ndarray:
    """s(T) of the massless gas P = A T^4: s = 4 A T^3."""
    return 4.0 * kernel.par[0] * np.asarray(temp) ** 3


def lattice(half: float, dx: float, dim: int = 2, deta: float = 0.0, neta: int = 0) -> np.ndarray:
    """A square (dim 2), segment (dim 1) or box (dim 3, neta cells of deta in eta) lattice, cell centres."""
    g = (np.arange(round(2 * half / dx)) + 0.5) * dx - half
    if dim == 1:
        pos = np.zeros((g.size, 3))
        pos[:, 0] = g
        return pos
    if dim == 2:
        x, y = np.meshgrid(g, g, indexing="ij")
        pos = np.zeros((x.size, 3))
        pos[:, 0], pos[:, 1] = x.ravel(), y.ravel()
        return pos
    e = (np.arange(neta) + 0.5) * deta - 0.5 * neta * deta
    x, y, z = np.meshgrid(g, g, e, indexing="ij")
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])


def hot_spot(kernel, half: float = 3.0, dx: float = 0.3, t_out: float = 0.1, t_in: float = 0.3, width: float = 1.2,
             u: np.ndarray | None = None) -> SPHState:
    """2+1D: a Gaussian T profile T = t_out + (t_in - t_out) exp(-r^2/2 width^2) on a lattice, at rest (or with
    the flow ``u``), nu = s tau0 dx^2 (PHYSICS.md 1.2), h = 1.5 dx."""
    pos = lattice(half, dx)
    r2 = pos[:, 0] ** 2 + pos[:, 1] ** 2
    temp = t_out + (t_in - t_out) * np.exp(-0.5 * r2 / width**2)
    n = pos.shape[0]
    flow = np.zeros((n, 3)) if u is None else u
    gamma = np.sqrt(1.0 + np.sum(flow**2, axis=1))
    nu = entropy_density(kernel, temp) * gamma * TAU0 * dx * dx
    zero = np.zeros(n)
    return SPHState(TAU0, pos, flow, nu, zero, zero, zero, 2, 1.5 * dx, 1.0)


def thermo(state: SPHState, kernel) -> tuple[eom.Fluid, np.ndarray]:
    sigma = eom.sph.density(state.pos, state.nu, state.hxy, state.het, state.dim, np.empty(len(state)))
    mom = eom.momentum_from_u(state.tau, sigma, state.u, state.nu, state.nb, kernel, state.dim)
    return eom.fluid(state.tau, sigma, mom, state.nu, state.nb, kernel, state.dim), mom


# --- (a) taumax, (b) instants ----------------------------------------------------------------------------------


def test_taumax_ends_the_loop_exactly_there(pion):
    st = hot_spot(pion, half=1.5)
    res = solvediff.solvediff(st, pion, Settings(0.3, taumax=1.7))
    assert res.state.tau == pytest.approx(1.7, abs=1e-12)
    assert res.levels[-1].tau == res.state.tau and res.log.tau[-1] == res.state.tau
    assert "taumax" in res.reason
    steps = np.diff(res.log.tau)
    assert len(steps) == 3 and np.all(steps <= 0.3 + 1e-15)
    np.testing.assert_allclose(steps, [0.3, 0.3, 0.1], rtol=1e-12)
    assert np.all(res.levels[-1].active) and np.all(np.isnan(res.left_at))


def test_the_steps_land_on_the_instants_and_the_observer_sees_each_once(pion):
    st = hot_spot(pion, half=1.5)
    instants = (1.5, 2.0, 2.7)
    seen: list[tuple[float, float]] = []

    def observer(tau, level):
        seen.append((tau, level.tau))

    res = solvediff.solvediff(st, pion, Settings(0.3, taumax=3.0, instants=instants), observer=observer)
    taus = np.array(res.log.tau)
    for t in instants:
        assert np.min(np.abs(taus - t)) < 1e-12, t
    assert len(seen) == len(instants)
    for (tau, level_tau), t in zip(seen, instants, strict=True):
        assert tau == pytest.approx(t, abs=1e-12) and level_tau == tau
    assert np.all(np.diff(taus) <= 0.3 + 1e-12) and np.all(np.diff(taus) > 0.0)
    assert taus[-1] == pytest.approx(3.0, abs=1e-12)
    # 1.0 1.3 1.5 1.8 2.0 2.3 2.6 2.7 3.0
    np.testing.assert_allclose(taus, [1.0, 1.3, 1.5, 1.8, 2.0, 2.3, 2.6, 2.7, 3.0], atol=1e-12)


# --- (c) tempfinal ---------------------------------------------------------------------------------------------


def run_hot_spot(pion, dtau: float, taumax: float | None, trace: list | None = None) -> solvediff.HydroResult:
    st = hot_spot(pion)

    def on_step(log, level):
        if trace is not None:
            trace.append(level)

    return solvediff.solvediff(st, pion, Settings(dtau, tempfinal=0.15, taumax=taumax), on_step=on_step)


def test_cold_particles_leave_the_eom_and_stream_freely(pion):
    trace: list[Particles] = []
    res = run_hot_spot(pion, 0.1, None, trace)
    assert res.reason == "no particle is left in the EOM"
    assert not res.levels[-1].active.any()
    assert np.all(np.isfinite(res.left_at))
    first = trace[0]
    cold0 = ~first.active  # those below tempfinal at tau0 (the rest's T drops as their sigma* lose them: the
    assert 0 < cold0.sum() < len(first.T)  # rest is compared with tempfinal after the next step)
    assert np.all(first.T[cold0] < 0.15) and np.all(res.left_at[cold0] == TAU0)
    # the hot ones leave later, when they have cooled below tempfinal
    assert np.all(res.left_at[~cold0] > TAU0)
    moved = 0
    for a, b in itertools.pairwise(trace):
        out = ~a.active  # out of the EOM during the step a -> b
        assert not b.active[out].any()  # never back in
        dt = b.tau - a.tau
        np.testing.assert_array_equal(b.u[out], a.u[out])  # the flow frozen
        np.testing.assert_allclose(b.pos[out], a.pos[out] + dt * a.u[out] / a.gamma[out, None], rtol=0,
                                   atol=1e-13)
        # the thermodynamics of the instant they left
        np.testing.assert_array_equal(b.T[out], a.T[out])
        # those that left at b are below tempfinal there, with the state the step reached
        now = a.active & ~b.active
        assert np.all(b.T[now] < 0.15)
        np.testing.assert_allclose(res.left_at[now], b.tau, rtol=0, atol=0)
        moved += int(np.count_nonzero(np.abs(a.u[out, 0]) > 1e-3))
    assert moved > 0  # some left with a sizeable flow


@pytest.fixture(scope="module")
def energy_drifts(pion):
    """The hot spot to tau = 3 fm (every particle has left by then) at dtau 0.1 and 0.05: the largest relative
    drift of StepLog.total, and of the same total with E_z integrated over each step with dE_z/dtau of the
    particles that were in the EOM during the step (at its end: the value before the removals there, which the
    hook sees; StepLog.dez holds the value after them)."""
    out = {"log": [], "pre_removal": []}
    for dtau in (0.1, 0.05):
        before: list[float] = []

        def hook(levels, before=before):
            lv = levels[-1]
            a = lv.active  # still the membership of the step just made
            before.append(float(np.sum(lv.nu[a] * (lv.P[a] + (lv.e[a] + lv.P[a]) * lv.u[a, 2] ** 2) / lv.sigma[a])))

        res = solvediff.solvediff(hot_spot(pion), pion, Settings(dtau, tempfinal=0.15, taumax=3.0), hook=hook)
        log = res.log.arrays()
        assert res.log.e_out[-1] > 0.0 and res.log.e_cut[-1] != 0.0 and log["n_eom"][-1] < log["n_eom"][0]
        assert log["energy"][1] < log["energy"][0]
        totals = np.array([res.log.total(i) for i in range(len(log["tau"]))])
        out["log"].append(float(np.max(np.abs(totals / totals[0] - 1.0))))
        ez = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(log["tau"]) * (log["dez"][:-1] + np.array(before)))])
        fixed = log["energy"] + ez + log["e_out"] + log["e_cut"]
        np.testing.assert_allclose(fixed[0], totals[0], rtol=1e-15)
        out["pre_removal"].append(float(np.max(np.abs(fixed / fixed[0] - 1.0))))
    return out


def test_energy_bookkeeping_is_conserved_to_second_order(energy_drifts):
    """E + E_z + E_out + E_cut: the semi-discrete SPH conserves E + E_z exactly for a fixed set of particles, and a
    removal moves the energy it takes (E_out) and the jump of the rest's sigma* (E_cut) into the bookkeeping
    exactly, so what is left is the error of the steps and of the trapezoidal integral E_z, O(dtau^2) for rung
    (Heun): relative drift ~2e-4 at dtau 0.1 (bound 1e-3), and halving dtau divides it by 4 up to the next order
    and the shift of the removal instants with the steps (measured 5.5; band 3 to 7)."""
    drift = energy_drifts["pre_removal"]
    assert drift[0] < 1e-3, drift
    assert 3.0 < drift[0] / drift[1] < 7.0, drift


def test_the_logged_energy_total_is_conserved_to_second_order(energy_drifts):
    drift = energy_drifts["log"]
    assert drift[0] < 1e-3, drift
    assert 3.0 < drift[0] / drift[1] < 7.0, drift


# --- (d) the hook ----------------------------------------------------------------------------------------------


def test_the_hook_sees_the_last_three_levels_and_removes_particles(pion):
    st = hot_spot(pion, half=2.0)
    calls: list[tuple[float, ...]] = []
    gone: dict[str, np.ndarray] = {}

    def hook(levels):
        assert 1 <= len(levels) <= 3
        taus = tuple(lv.tau for lv in levels)
        assert all(b > a for a, b in itertools.pairwise(taus))
        calls.append(taus)
        if len(calls) == 1:
            gone["mask"] = levels[-1].pos[:, 0] > 0.0
            return gone["mask"]
        assert not levels[-1].active[gone["mask"]].any()  # never in the EOM again
        return None

    taus: list[float] = []
    res = solvediff.solvediff(st, pion, Settings(0.2, taumax=2.0), hook=hook,
                              on_step=lambda log, level: taus.append(level.tau))
    assert len(calls) == 5  # one call after every step
    assert [c[-1] for c in calls] == pytest.approx(taus[1:], abs=0)  # the last level is the current instant
    assert [len(c) for c in calls] == [2, 3, 3, 3, 3]  # tau0 and the first step, then three levels
    mask = gone["mask"]
    assert 0 < mask.sum() < len(st)
    assert not res.levels[-1].active[mask].any() and res.levels[-1].active[~mask].all()
    np.testing.assert_allclose(res.left_at[mask], taus[1], rtol=0, atol=0)
    assert np.all(np.isnan(res.left_at[~mask]))
    assert res.log.n_eom[-1] == int((~mask).sum())


def test_a_level_is_never_written_after_it_is_made(pion):
    """The three levels the hook sees are the evolution's own objects, kept by reference: every column of a level
    the hook saw before holds the same values at every later call (particles leave, stream and cool meanwhile), and
    consecutive levels share the columns a step does not change."""
    st = hot_spot(pion)
    seen: list[tuple[Particles, dict[str, np.ndarray]]] = []
    shared = []

    def hook(levels):
        for lv in levels:
            if not any(lv is old for old, _ in seen):
                seen.append((lv, {c: getattr(lv, c).copy() for c in Particles.columns()}))
        for old, snap in seen:
            for c, values in snap.items():
                np.testing.assert_array_equal(getattr(old, c), values, err_msg=c)
        if len(levels) >= 2:
            shared.append(levels[-1].nu is levels[-2].nu and levels[-1].pos is not levels[-2].pos)
        return levels[-1].pos[:, 0] > 2.0 if len(levels) == 3 else None

    res = solvediff.solvediff(st, pion, Settings(0.1, tempfinal=0.15, taumax=2.0), hook=hook)
    assert len(seen) > 10 and all(shared)
    assert np.isfinite(res.left_at).any() and not res.levels[-1].active.all()


# --- (e) the order of the steppers -----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def smooth_reference(pion):
    """A smooth 2+1D problem: the hot spot with a smooth shear flow, to tau = 1.8 fm; rk4 with dtau 0.0125."""
    st = smooth_state(pion)
    fin, _ = solvediff.evolve(st, pion, 0.0125, 1.8, "rk4")
    return st, fin


def smooth_state(pion) -> SPHState:
    pos = lattice(2.4, 0.3)
    u = np.zeros_like(pos)
    u[:, 0] = 0.3 * np.sin(pos[:, 1])
    u[:, 1] = 0.2 * np.cos(pos[:, 0])
    return hot_spot(pion, half=2.4, dx=0.3, u=u)


@pytest.mark.parametrize(("method", "order", "band"), [("rung", 2, (3.0, 6.0)), ("rk2", 2, (3.0, 6.0)),
                                                       ("rk4", 4, (11.0, 26.0))])
def test_the_steppers_converge_with_their_order(pion, smooth_reference, method, order, band):
    """Errors (max |du|, |dx| over the particles at tau = 1.8 fm) against a fine rk4 reference at dtau 0.2 and
    0.1: the ratio is 2^order up to the next term of the error expansion (the edge of the lattice accelerates to
    u ~ 1, measured: rung 3.8, rk2 4.9, rk4 21; bands 3-6 and 11-26). Only these two coarse steps show rk4's order:
    the cubic-spline kernel is C^2, so the force is only C^1 in the positions and the order of rk4 falls towards 3
    and below at smaller steps (0.1 -> 0.05 gives ~7-12). The reference's own error is (0.0125/0.1)^4 ~ 2e-4 of
    the rk4 error at 0.1 (or less, by the same smoothness argument it is at most ~1e-7 absolute)."""
    st, ref = smooth_reference
    errs = []
    for dtau in (0.2, 0.1):
        fin, _ = solvediff.evolve(st, pion, dtau, 1.8, method)
        assert fin.tau == pytest.approx(1.8, abs=1e-12)
        errs.append(max(np.max(np.abs(fin.u - ref.u)), np.max(np.abs(fin.pos - ref.pos))))
    ratio = errs[0] / errs[1]
    assert band[0] < ratio < band[1], (errs, ratio)
    assert errs[1] < (3e-3 if order == 2 else 2e-5)
    assert np.max(np.abs(ref.u - st.u)) > 0.05  # the flow changed


# --- (f) splitting ---------------------------------------------------------------------------------------------


def test_splitting_sparse_particles_conserves_the_entropy_exactly(pion):
    h = 0.5
    dense = lattice(2.0, 0.25)  # spacing h/2: 64 per (4h)^2 box inside, 16 at a corner (no split)
    isolated = np.array([[5.0, 0.0, 0.0], [0.0, 6.5, 0.0], [-7.0, -7.0, 0.0]])
    pos = np.concatenate([dense, isolated])
    n = pos.shape[0]
    nu = entropy_density(pion, np.full(n, 0.25)) * TAU0 * 0.25**2
    nu[-3:] *= [1.0, 0.7, 1.3]
    zero = np.zeros(n)
    st = SPHState(TAU0, pos, np.zeros((n, 3)), nu, zero, zero, zero, 2, h, 1.0, ident=np.arange(n) + 1000)
    res = solvediff.solvediff(st, pion, Settings(0.1, taumax=1.3, sphsplit=True))
    assert math.fsum(res.state.nu) == math.fsum(st.nu)
    assert res.links.shape[0] > 0 and res.links.shape[1] == 2
    assert set(np.unique(res.links[:, 0])) >= {1000 + n - 3, 1000 + n - 2, 1000 + n - 1}
    assert len(res.state) > n
    assert set(res.state.ident[:dense.shape[0]]) == set(range(1000, 1000 + dense.shape[0]))  # the lattice kept
    np.testing.assert_allclose(res.log.entropy, math.fsum(st.nu), rtol=1e-13)
    assert res.state.tau == pytest.approx(1.3, abs=1e-12)


# --- (g) diagnostics -------------------------------------------------------------------------------------------


def neighbour_idents(message: str) -> list[int]:
    tail = message.split("nearest neighbours:")[1]
    return [int(m) for m in re.findall(r"#(\d+) at", tail)]


def test_a_nan_velocity_raises_naming_tau_the_particle_and_its_neighbours(pion):
    st = hot_spot(pion, half=1.5)
    st.ident = np.arange(len(st)) + 500
    i = 40
    st.u[i, 0] = np.nan
    with pytest.raises(NumericalError) as info:
        solvediff.solvediff(st, pion, Settings(0.1, taumax=1.5))
    msg = str(info.value)
    assert "tau = 1 fm" in msg
    assert f"first: #{500 + i} at" in msg
    d = np.sum((st.pos - st.pos[i]) ** 2, axis=1)
    d[i] = np.inf
    closest = set((np.flatnonzero(d <= d.min() * (1 + 1e-9)) + 500).tolist())  # the 4 lattice neighbours
    near = neighbour_idents(msg)
    assert len(near) == 5 and closest <= set(near)


def test_an_entropy_beyond_the_table_raises_naming_the_particle(table_eos):
    """ieos 02: one particle whose smoothed s = sigma*/tau is above the top of the table (s_range()[1] ~ 750
    fm^-3), in a lattice at s = 5 fm^-3; it is particle 0, the first one the diagnostic names."""
    k = table_eos.kernel()
    _, s_max = table_eos.s_range()
    dx = 0.4
    pos = lattice(1.6, dx)
    hot = int(np.argmin(np.abs(pos[:, 0] - 0.2) + np.abs(pos[:, 1] - 0.2)))
    order = np.concatenate([[hot], np.delete(np.arange(pos.shape[0]), hot)])
    pos = pos[order]
    n = pos.shape[0]
    nu = np.full(n, 5.0 * TAU0 * dx * dx)
    nu[0] = 10.0 * s_max * TAU0 * dx * dx  # s ~ nu W(0)/tau ~ 2 s_max
    zero = np.zeros(n)
    st = SPHState(TAU0, pos, np.zeros((n, 3)), nu, zero, zero, zero, 2, 1.5 * dx, 1.0, ident=np.arange(n) + 7)
    fl, _ = thermo(st, k)
    assert fl.s[0] > s_max and fl.phase[0] == -1  # the setup does what it says
    with pytest.raises(NumericalError) as info:
        solvediff.solvediff(st, k, Settings(0.1, taumax=1.5))
    msg = str(info.value)
    assert "tau = 1 fm" in msg and "EOS lookup out of range" in msg
    assert "first: #7 at" in msg
    near = neighbour_idents(msg)
    d = np.sum((pos - pos[0]) ** 2, axis=1)
    d[0] = np.inf
    assert len(near) == 5 and set((np.flatnonzero(d <= d.min() * (1 + 1e-9)) + 7).tolist()) <= set(near)


# --- (h) the step limit ----------------------------------------------------------------------------------------


def test_an_evolution_that_never_cools_hits_max_steps(pion):
    st = hot_spot(pion, half=2.0, t_out=0.3, t_in=0.3)  # uniform: Bjorken cooling, T/T0 = tau^(-1/3) > 0.8
    steps: list[float] = []
    with pytest.raises(NumericalError, match="taumax") as info:
        solvediff.solvediff(st, pion, Settings(0.1, tempfinal=0.05, max_steps=5),
                            on_step=lambda log, level: steps.append(level.tau))
    assert "5 steps" in str(info.value)
    assert len(steps) == 6  # the start and 5 steps


# --- (i) dim 1 and dim 3 ---------------------------------------------------------------------------------------


def total_momentum(state: SPHState, kernel) -> tuple[np.ndarray, float]:
    _, mom = thermo(state, kernel)
    return np.sum(state.nu[:, None] * mom, axis=0), float(np.sum(state.nu[:, None] * np.abs(mom)))


@pytest.mark.parametrize("dim", [1, 3])
def test_cartesian_1d_and_milne_3d_conserve_entropy_and_momentum(pion, dim):
    rng = np.random.default_rng(dim)
    if dim == 1:
        dx = 0.2
        pos = lattice(3.0, dx, 1)
        vol = dx
        hxy, het = 1.5 * dx, 1.0
    else:
        dx, deta = 0.5, 0.25
        pos = lattice(1.5, dx, 3, deta, 6)
        vol = dx * dx * deta
        hxy, het = 1.5 * dx, 1.5 * deta
    n = pos.shape[0]
    pos[:, :dim] += rng.uniform(-0.2, 0.2, (n, dim)) * dx
    u = np.zeros((n, 3))
    u[:, :dim] = rng.normal(scale=0.3, size=(n, dim))
    temp = 0.15 + 0.15 * np.exp(-0.5 * np.sum(pos[:, :2] ** 2, axis=1) / 1.0**2)
    t = eom.time_factor(TAU0, dim)
    nu = entropy_density(pion, temp) * t * np.sqrt(1.0 + np.sum(u * u, axis=1)) * vol * rng.uniform(0.8, 1.2, n)
    zero = np.zeros(n)
    st = SPHState(TAU0, pos, u, nu, zero, zero, zero, dim, hxy, het)
    p0, scale = total_momentum(st, pion)
    res = solvediff.solvediff(st, pion, Settings(0.05, method="rk2", taumax=1.3))
    fin = res.state
    assert fin.tau == pytest.approx(1.3, abs=1e-12) and "taumax" in res.reason
    np.testing.assert_allclose(res.log.entropy, st.total_entropy, rtol=1e-12, atol=0)
    assert fin.total_entropy == pytest.approx(st.total_entropy, rel=1e-12)
    p1, _ = total_momentum(fin, pion)
    assert np.all(np.abs(p1 - p0) < 1e-12 * scale), (p1 - p0) / scale
    assert np.max(np.abs(fin.pos - st.pos)) > 0.02  # it moved
    assert np.all(fin.u[:, dim:] == 0.0) and np.all(fin.pos[:, dim:] == st.pos[:, dim:])
    if dim == 3:
        assert np.max(np.abs(fin.u[:, 2])) > 0.05 and abs(p1[2]) > 1e-3 * scale / n
