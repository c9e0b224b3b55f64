"""The checks a run writes into ztr.data that can fail (freezeout/stage.py, hydro/observe.py), on ideal Gubser flow
(icomode 05, ieos 04, 2+1D, tau0 = 1 fm, tempfzout 0.15 GeV), at h = 0.4 fm and 0.2 fm (lattice h/1, dtau h/8):

* the energy through the freeze-out surface, sum T^{tau nu} dSigma_nu, plus the longitudinal work done inside it,
  against E(tau0): measured -8.4e-4 and -3.7e-4 (tempfinal 0.03 GeV, far below tempfzout, so that the removals of
  cold particles do not jump the energy of particles still inside the surface). Asserted: below 2e-3, and halving;
* the sum of dSigma_tau of the surface against the analytic isotherm's: 3.1e-2 and 8.2e-3, the O(h^2) of the SPH
  normals (asserted: below 1.2e-2 at 0.2 fm, and a ratio below 0.4, O(h^2) being 0.25);
* the EOS at the SPH-interpolated fields against the interpolated e at tau0: 3.6e-2, 1.1e-2, 3.0e-3 at h = 0.4, 0.2,
  0.1 fm, the O(h^2) smoothing error of e ~ s^(4/3) (asserted: each ratio above 3).

* the share of the entropy crossing the surface through space-like elements against the analytic isotherm's
  (``gubser_spacelike_entropy_share``: 0.2224): 0.059, 0.173 and 0.206 at h = 0.4, 0.2, 0.1 fm; the SPH gradient
  smooths the steep edge of the hot region, so the normals there come out too time-like at coarse h (asserted: within
  0.06 at 0.2 fm, the error shrinking by more than 2.5).

Each check is also shown to fail: the surface with its normals replaced by the time-like (1, 0, 0, 0) misses the
energy by 2e-2, a state whose e is 10% off misses the EOS by 9%.
"""

from __future__ import annotations

import dataclasses

import h5py
import numpy as np
import pytest

import spherio_cli
from spherio_cli.analytic import gubser_isotherm_dsigma_tau, gubser_spacelike_entropy_share
from spherio_cli.freezeout.stage import energy_balance, gubser_isotherm
from spherio_cli.hydro import observe
from spherio_cli.options import loads
from spherio_cli.output.hdf5 import read_surface
from spherio_cli.units import HBARC

GUBSER = ("set icomode 05 set ieos 04 set idimension 2 set xminico -4 set xmaxico 4 set yminico -4 set ymaxico 4 "
          "set tempoico 1.0 set tempfzout 0.15 set tempfinal 0.03 set seed 1 set nfreeze 1 set ibugflg 00 "
          "switch quimfz off")


@pytest.fixture(scope="module")
def gubser(tmp_path_factory):
    """h -> (spherio.h5, the event's attributes) of a Gubser run at h = 0.4 and 0.2 fm."""
    out = {}
    for h, n in ((0.4, 40), (0.2, 80)):
        folder = tmp_path_factory.mktemp(f"g{n}")
        text = GUBSER + f" set hxy {h} set nxico {n} set nyico {n} set dtau {h / 8}"
        assert spherio_cli.run(loads(text, "g.optns", folder), folder / "out").complete
        h5 = str(folder / "out" / "spherio.h5")
        with h5py.File(h5) as f:
            out[h] = (h5, dict(f["events/000000"].attrs))
    return out


def test_the_energy_through_the_surface_and_the_work_inside_make_the_initial_energy(gubser):
    coarse, fine = (gubser[h][1]["energy_balance"] for h in (0.4, 0.2))
    assert abs(coarse) < 2e-3 and abs(fine) < 0.6 * abs(coarse)
    # the check can fail: time-like normals everywhere (dSigma = (nu/s) (1, 0, 0, 0)/gamma) break the balance
    h5 = gubser[0.2][0]
    surface = read_surface(h5, 0)
    with h5py.File(h5) as f:
        hydro = f["events/000000/hydro"]
        e0 = float(hydro["steps_energy"][0] + hydro["steps_e_out"][0] + hydro["steps_e_cut"][0])
    _, off = energy_balance(surface, _work(surface, fine, e0), e0)
    assert off == pytest.approx(fine, abs=1e-12)
    gamma = np.sqrt(1.0 + np.sum(surface.ufrs**2, axis=1))
    flat = np.zeros_like(surface.sfrs)
    flat[:, 0] = surface.snfz / surface.ssfz / gamma
    _, wrong = energy_balance(dataclasses.replace(surface, sfrs=flat), _work(surface, fine, e0), e0)
    assert abs(wrong) > 1e-2


def _work(surface, off: float, e0: float) -> float:
    """The longitudinal work of the run, from its recorded balance (off = (E_Sigma + W - E0)/E0)."""
    from spherio_cli.freezeout.stage import energy_through

    return off * e0 + e0 - energy_through(surface)


def test_the_surface_covers_the_analytic_gubser_isotherm(gubser):
    coarse, fine = (gubser[h][1]["gubser_isotherm"] for h in (0.4, 0.2))
    assert abs(fine) < 1.2e-2 and abs(fine) < 0.4 * abs(coarse)
    surface = read_surface(gubser[0.2][0], 0)  # the check can fail: the surface of another temperature misses it
    e_other = 3.0 * np.pi**2 / 30.0 * 0.16**4 / HBARC**3
    sph, other = gubser_isotherm(surface, 1.0, e_other)
    assert abs(sph / other - 1.0) > 0.1


def _spacelike_share(surface) -> float:
    from spherio_cli.freezeout.lssf import THERMAL

    n, thermal = surface.nrfz, surface.kind == THERMAL
    spacelike = n[:, 0] ** 2 - n[:, 1] ** 2 - n[:, 2] ** 2 < 0.0
    return float(surface.snfz[thermal & spacelike].sum() / surface.snfz[thermal].sum())


def test_the_space_like_share_of_the_surface_converges_to_the_analytic_isotherm(gubser):
    e_f = 3.0 * np.pi**2 / 30.0 * 0.15**4 / HBARC**3
    exact = gubser_spacelike_entropy_share(1.0, e_f, 1.0, 1.0)
    coarse, fine = (_spacelike_share(read_surface(gubser[h][0], 0)) for h in (0.4, 0.2))
    assert abs(fine - exact) < 0.06 and abs(coarse - exact) > 2.5 * abs(fine - exact)


def test_the_analytic_space_like_share_against_streamlines_integrated_numerically():
    """gubser_spacelike_entropy_share against RK4 streamlines dr/dtau = v(tau, r) from 4000 r0 at tau0 (dtau 2e-3),
    each crossing found by linear interpolation and classified with central differences: 0.2224 both, to 2e-3."""
    from spherio_cli.analytic import gubser_e, gubser_ur, gubser_v

    e_f, d = 0.05, 1e-6
    exact = gubser_spacelike_entropy_share(1.0, e_f, 1.0, 1.0)
    r0 = np.linspace(0.0, 6.0, 4001)[1:]
    e0 = gubser_e(1.0, r0, 1.0, 1.0)
    r0, weight = r0[e0 > e_f], (e0[e0 > e_f] ** 0.75 * np.sqrt(1.0 + gubser_ur(1.0, r0[e0 > e_f], 1.0) ** 2) *
                                r0[e0 > e_f])
    r, tau, dt = r0.copy(), 1.0, 2e-3
    alive, t_c, r_c = np.ones(r.size, dtype=bool), np.zeros(r.size), np.zeros(r.size)
    while alive.any():
        k1 = gubser_v(tau, r, 1.0)
        k2 = gubser_v(tau + dt / 2, r + dt / 2 * k1, 1.0)
        k3 = gubser_v(tau + dt / 2, r + dt / 2 * k2, 1.0)
        k4 = gubser_v(tau + dt, r + dt * k3, 1.0)
        r_new = r + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        e_old, e_new = gubser_e(tau, r, 1.0, 1.0), gubser_e(tau + dt, r_new, 1.0, 1.0)
        done = alive & (e_new < e_f)
        frac = (e_old[done] - e_f) / (e_old[done] - e_new[done])
        t_c[done], r_c[done] = tau + frac * dt, r[done] + frac * (r_new[done] - r[done])
        alive &= ~done
        r, tau = r_new, tau + dt
    e_t = gubser_e(t_c + d, r_c, 1.0, 1.0) - gubser_e(t_c - d, r_c, 1.0, 1.0)
    e_r = gubser_e(t_c, r_c + d, 1.0, 1.0) - gubser_e(t_c, r_c - d, 1.0, 1.0)
    assert 0.05 < exact < 0.5
    assert np.sum(weight[e_t**2 < e_r**2]) / np.sum(weight) == pytest.approx(exact, abs=2e-3)


def test_the_analytic_isotherm_integral_against_a_brute_force_count():
    """gubser_isotherm_dsigma_tau (closed-form areas, adaptive quadrature) against the midpoint rule on a 6000 x 6000
    grid of (tau, r): 11.25445 and 11.25337, within the count's own error (the boundary cells: ~1e-4)."""
    e_f = 0.05
    exact = gubser_isotherm_dsigma_tau(1.0, e_f, 1.0, 1.0)
    K = (HBARC * (2.0) ** (8.0 / 3.0) / e_f) ** 0.75
    tmax, rmax, n = (K / 4.0) ** (1.0 / 3.0), np.sqrt(K / 2.0), 6000
    tau = 1.0 + (np.arange(n) + 0.5) * (tmax - 1.0) / n
    r = (np.arange(n) + 0.5) * rmax / n
    volume = 0.0
    for i in range(0, n, 500):
        t = tau[i:i + 500, None]
        B = 1.0 + 2.0 * (t * t + r * r) + (t * t - r * r) ** 2
        volume += float(np.sum((t * B < K) * 2.0 * np.pi * r)) * (tmax - 1.0) / n * rmax / n
    root = np.sqrt(K - 4.0)
    disc = np.pi * root  # the hot disc at tau0 = 1: r^2 < sqrt(K - 4) (u_- < 0)
    assert exact == pytest.approx(volume + disc, rel=2e-4)


def test_the_eos_at_the_interpolated_fields_converges_and_catches_a_wrong_state(tmp_path):
    offs = []
    for h, n in ((0.4, 40), (0.2, 80), (0.1, 160)):
        text = GUBSER + f" set hxy {h} set nxico {n} set nyico {n} set dtau 0.05 set taumax 1.0 switch freezeout off"
        out = tmp_path / f"e{n}"
        assert spherio_cli.run(loads(text, "e.optns", tmp_path), out).complete
        with h5py.File(out / "spherio.h5") as f:
            (tau, off, points), = f["events/000000/hydro/eos_check"][:]
        assert tau == 1.0 and points > 1000
        offs.append(off)
        assert f"on {int(points)} points inside the fluid against the interpolated e: off by {off:.2e}" in \
            (out / "ztr.data").read_text()
    assert offs[0] / offs[1] > 3.0 and offs[1] / offs[2] > 3.0
    # a state whose e is not the EOS's at its s: the same check sees it
    from spherio_cli.analysis.validation import sph_fluid
    from spherio_cli.eos import build
    from spherio_cli.ic.build import initial_state

    config = loads(GUBSER + " set hxy 0.2 set nxico 80 set nyico 80 set dtau 0.05", "e.optns", tmp_path)
    eos = build(config)
    state = initial_state(config, eos, np.random.default_rng(0)).state
    fl = sph_fluid(state, eos.kernel())
    args = (state.tau, state.pos, state.nu, state.nb, fl.sigma, fl.s)
    good, _ = observe.eos_consistency(*args, fl.e, fl.gamma, eos.kernel(), state.hxy, state.het, 2)
    bad, _ = observe.eos_consistency(*args, 1.1 * fl.e, fl.gamma, eos.kernel(), state.hxy, state.het, 2)
    assert good == pytest.approx(offs[1], rel=1e-3) and bad > 0.08  # (the run drops the cold particles at tau0)
