"""Validation of the ideal entropy SPH against the analytic solutions of PHYSICS.md 4: plots and a README.

    python validation/run.py [--out docs/validation]

Runs, with the set-ups of ``spherio_cli.analysis.validation`` (the ones the tests in tests/physics use):

- Bjorken flow (4.1): a uniform slab |x|, |y| < 13 fm at rest, T0 = 0.3 GeV at tau0 = 1 fm, dx = 0.25 fm, h = 1.75 dx,
  RK2 dtau = 0.1 fm, to tau = 10 fm: T tau^(1/3) of the interior |x|, |y| < 2 fm against the constant;
- Gubser flow (4.2): the set-up of tests/physics/test_gubser.py (dx = 0.05 fm, h = 0.1 fm, RK2 dtau = 0.02 fm)
  and, for comparison, dx = 0.1 fm with h = 0.2 fm and dx = 0.025 fm with h = 0.075 fm: e(r) and u^x(r) at
  tau = 1.5 and 2 fm, with the L1 errors over r < 3 fm;
- the shock tube (4.3): the set-up of tests/physics/test_shock_tube.py (e_L/e_R = 10, dx_R = 0.004 fm, h = 0.008 fm)
  and dx_R = 0.002 fm: e(x) and v(x) at t - t0 = 0.4 fm/c;
- the Riemann problem with a first-order EOS (ieos 03) of tests/physics/test_first_order_riemann.py at dx_R = 0.02,
  0.01 and 0.005 fm against the finite-volume reference (``analysis.riemann_fv``).

- viscous Bjorken flow (PHYSICS-viscous V2) and viscous Gubser flow (V3) with the viscous EOM, the set-ups of
  tests/physics/test_viscous_bjorken.py and test_viscous_gubser.py.

Writes bjorken.png, gubser.png, shock_tube.png, first_order_riemann.png, viscous_bjorken.png, viscous_gubser.png and
README.md (the figures, the measured errors and resolutions) into the output folder. About 5 minutes on two cores.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from spherio_cli.analysis import riemann_fv, validation  # noqa: E402
from spherio_cli.eos import build  # noqa: E402
from spherio_cli.hydro import solvediff  # noqa: E402
from spherio_cli.options import loads  # noqa: E402


def bjorken(kernel, out: Path) -> dict:
    t = time.perf_counter()
    half, dx, hdx, dtau, T0 = 13.0, 0.25, 1.75, 0.1, 0.3
    st = validation.bjorken_slab(kernel, half, dx, hdx, T0)
    inner = (np.abs(st.pos[:, 0]) < 2.0) & (np.abs(st.pos[:, 1]) < 2.0)
    taus, tt, tt_lo, tt_hi, edge_u = [], [], [], [], []
    for tau in np.arange(1.0, 10.01, 0.5):
        if tau > st.tau:
            st, _ = solvediff.evolve(st, kernel, dtau, float(tau), "rk2")
        fl = validation.sph_fluid(st, kernel)
        x = fl.T[inner] * st.tau ** (1.0 / 3.0)
        taus.append(st.tau)
        tt.append(np.mean(x))
        tt_lo.append(np.min(x))
        tt_hi.append(np.max(x))
        edge_u.append(np.max(np.hypot(st.u[:, 0], st.u[:, 1])))
    taus, tt = np.array(taus), np.array(tt)
    dev = float(max(np.max(np.abs(np.array(tt_lo) / tt[0] - 1)), np.max(np.abs(np.array(tt_hi) / tt[0] - 1))))
    fig, ax = plt.subplots(figsize=(6.5, 4))
    ax.plot(taus, tt / tt[0] - 1.0, "o", label="SPH, interior mean")
    ax.fill_between(taus, np.array(tt_lo) / tt[0] - 1.0, np.array(tt_hi) / tt[0] - 1.0, alpha=0.3,
                    label="interior min-max")
    ax.axhline(0.0, color="k", lw=1, label=r"Bjorken: $T\tau^{1/3}$ = const")
    ax.set_xlabel(r"$\tau$ [fm]")
    ax.set_ylabel(r"$T\tau^{1/3} / (T_0\tau_0^{1/3}) - 1$")
    ax.set_title(f"Bjorken slab |x|, |y| < {half:g} fm, interior |x|, |y| < 2 fm\n"
                 f"dx = {dx} fm, h = {hdx * dx:g} fm, RK2 dtau = {dtau} fm; $T_0$ = {T0} GeV")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "bjorken.png", dpi=110)
    plt.close(fig)
    return {"dev": dev, "seconds": time.perf_counter() - t, "dx": dx, "h": hdx * dx, "dtau": dtau,
            "n": len(st), "edge_u": float(edge_u[-1])}


def gubser(kernel, out: Path) -> list[dict]:
    flow = validation.Gubser()
    c = validation.conformal(kernel).c
    runs = [(4.5, 0.05, 2.0, 0.02), (4.5, 0.1, 2.0, 0.02), (4.5, 0.025, 3.0, 0.02)]
    results, snaps = [], {}
    for half, dx, hdx, dtau in runs:
        t = time.perf_counter()
        st = validation.gubser_state(kernel, half, dx, hdx, flow)
        if dx == runs[0][1]:  # the row of particles nearest the x axis (y = dx/2 at tau0), x > 0
            row0 = (np.abs(st.pos[:, 1] - 0.5 * dx) < 1e-9) & (st.pos[:, 0] > 0.0)
        row = {"dx": dx, "h": hdx * dx, "dtau": dtau, "half": half, "n": len(st),
               "e0": validation.gubser_errors(st, kernel, flow)["e"]}
        for tau in (1.5, 2.0):
            st, _ = solvediff.evolve(st, kernel, dtau, tau, "rk2")
            er = validation.gubser_errors(st, kernel, flow)
            row[tau] = er
            if dx == runs[0][1]:
                snaps[tau] = (st.pos.copy(), validation.sph_fluid(st, kernel).e, st.u[:, 0].copy())
        row["seconds"] = time.perf_counter() - t
        results.append(row)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    r = np.linspace(0.0, 4.0, 400)
    for j, tau in enumerate((1.5, 2.0)):
        pos, e, ux = snaps[tau]
        rp = np.hypot(pos[row0, 0], pos[row0, 1])
        ax = axes[0, j]
        ax.plot(rp, e[row0], ".", ms=3, label="SPH (the row nearest the x axis)")
        ax.plot(r, flow.e(tau, r, c), "k-", lw=1, label="Gubser")
        ax.set_title(rf"$\tau$ = {tau} fm: L1(e) = {results[0][tau]['e']:.1e} (r < 3 fm)")
        ax.set_ylabel(r"$e$ [GeV/fm$^3$]")
        ax.legend()
        ax = axes[1, j]
        ax.plot(rp, ux[row0], ".", ms=3, label="SPH")
        ax.plot(rp, flow.ur(tau, rp) * pos[row0, 0] / rp, "k-", lw=1, label=r"Gubser $u^r x/r$")
        ax.set_title(rf"L1($u^x$) = {results[0][tau]['ux']:.1e}")
        ax.set_xlabel("r [fm]")
        ax.set_ylabel(r"$u^x$")
        ax.axvline(3.0, color="grey", lw=0.5)
        axes[0, j].axvline(3.0, color="grey", lw=0.5)
    fig.suptitle(f"Ideal Gubser flow, q = {flow.q} fm$^{{-1}}$, T0hat = {flow.T0hat}, ieos 04, tau0 = 1 fm\n"
                 f"dx = {runs[0][1]} fm, h = {runs[0][1] * runs[0][2]:g} fm, RK2 dtau = {runs[0][3]} fm")
    fig.tight_layout()
    fig.savefig(out / "gubser.png", dpi=110)
    plt.close(fig)
    return results


def viscous_bjorken(kernel, out: Path) -> list[dict]:
    """The viscous EOM against viscous Bjorken flow (PHYSICS-viscous V2): the slab of
    tests/physics/test_viscous_bjorken.py (T0 = 0.45 GeV, dx 0.5 fm, h 1.75 dx, half-width 15 fm, rk4 dtau 0.02 fm),
    the centre particle's T and phibar against the semi-analytic solution to tau = 10 fm."""
    from spherio_cli import analytic
    from spherio_cli.hydro.transport import Transport

    s0 = float(validation.conformal(kernel).s_of_T(0.45))
    taus = tuple(float(t) for t in np.arange(1.25, 10.01, 0.25))
    cases = [(0.08, 0, 0, "eta/s 0.08, Israel-Stewart, zero start"),
             (0.2, 1, 1, "eta/s 0.2, DNMR with phi7, Navier-Stokes start")]
    rows = []
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for k, (etas, iset, start, label) in enumerate(cases):
        t = time.perf_counter()
        got, _ = validation.viscous_bjorken_centre(kernel, validation.viscous_bjorken_slab(s0, 15.0), Transport(
            etas=etas, iviscset=iset), start, taus)
        T, ph = analytic.viscous_bjorken(list(taus), 0.45, 1.0, etas, 4.0 / 3.0 if iset == 0 else 38.0 / 21.0,
                                         phi7=iset == 1, navier_stokes=start == 1)
        rel_T, rel_ph = np.abs(got[:, 0] / T - 1.0), np.abs(got[:, 1] / ph - 1.0)
        rows.append({"label": label, "T5": float(rel_T[np.isclose(taus, 5.0)][0]),
                     "ph5": float(rel_ph[np.isclose(taus, 5.0)][0]), "T10": float(rel_T[-1]),
                     "ph10": float(rel_ph[-1]), "seconds": time.perf_counter() - t})
        col = f"C{k}"
        axes[0].plot(taus, T * np.power(taus, 1.0 / 3.0), "-", color=col, lw=1)
        axes[0].plot(taus, got[:, 0] * np.power(taus, 1.0 / 3.0), "o", color=col, ms=3, label=label)
        axes[1].plot(taus, ph, "-", color=col, lw=1)
        axes[1].plot(taus, got[:, 1], "o", color=col, ms=3, label=label)
        axes[2].semilogy(taus, np.maximum(rel_T, 1e-16), "-o", color=col, ms=2, label=f"T, {label}")
        axes[2].semilogy(taus, np.maximum(rel_ph, 1e-16), "--s", color=col, ms=2, label=f"phibar, {label}")
    axes[0].set_ylabel(r"$T\tau^{1/3}$ [GeV fm$^{1/3}$] (lines: semi-analytic)")
    axes[1].set_ylabel(r"$\bar\phi = (\pi^{xx} + \pi^{yy})/(e + P)$")
    axes[2].set_ylabel("relative error of the centre particle")
    for ax in axes:
        ax.set_xlabel(r"$\tau$ [fm]")
        ax.legend(fontsize=7)
    fig.suptitle("Viscous Bjorken flow: the centre of a slab |x|, |y| < 15 fm, massless pions, T0 = 0.45 GeV, "
                 "dx 0.5 fm, h 0.875 fm, RK4 dtau 0.02 fm")
    fig.tight_layout()
    fig.savefig(out / "viscous_bjorken.png", dpi=110)
    plt.close(fig)
    return rows


def viscous_gubser(out: Path) -> dict:
    """The viscous EOM against viscous Gubser flow (PHYSICS-viscous V3): the set-up of
    tests/physics/test_viscous_gubser.py at dx 0.05 fm, h 0.1 fm; T and pi^xx/(e + P) along the row of particles
    nearest the x axis against the semi-analytic solution at tau = 1.2, 1.5, 2 fm."""
    from spherio_cli import analytic
    from spherio_cli.hydro.transport import Transport

    t = time.perf_counter()
    eos = build(loads("set ieos 04", "x.optns"))
    dx, taus = 0.05, (1.2, 1.5, 2.0)
    state = validation.viscous_gubser_state(eos, 4.5, dx, 2.0)
    snaps, errs = {}, {}
    start = (np.abs(state.pos[:, 1] - 0.5 * dx) < 1e-9) & (state.pos[:, 0] > 0.0)  # the row nearest the x axis

    def observer(tau, lv):
        row = start & (lv.pos[:, 0] < 4.0)  # the same particles (none leaves the EOM here)
        snaps[tau] = (lv.pos[row, 0].copy(), lv.T[row].copy(), lv.shear[row, 0] / (lv.e[row] + lv.P[row]))
        errs[tau] = validation.viscous_gubser_errors(lv)

    solvediff.solvediff(state, eos.kernel(), solvediff.Settings(0.02, "rk2", taumax=2.0, isolated=False,
                                                                instants=taus, viscous=Transport(etas=0.2)),
                        observer=observer)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    r = np.linspace(0.0, 4.0, 300)
    for k, tau in enumerate(taus):
        x, T, pxx = snaps[tau]
        ref = analytic.viscous_gubser(tau, r, np.zeros_like(r), 0.2)
        col = f"C{k}"
        axes[0].plot(r, ref["T"], "-", color=col, lw=1)
        axes[0].plot(x, T, ".", color=col, ms=3, label=f"tau = {tau} fm: L1(T) = {errs[tau]['T']:.1e}")
        axes[1].plot(r, ref["pixx"], "-", color=col, lw=1)
        axes[1].plot(x, pxx, ".", color=col, ms=3, label=f"tau = {tau} fm: L1 = {errs[tau]['pixx']:.1e}")
    axes[0].set_ylabel("T [GeV] (lines: semi-analytic)")
    axes[1].set_ylabel(r"$\pi^{xx}/(e + P)$")
    for ax in axes:
        ax.set_xlabel("x [fm] (the row of particles nearest the x axis; lines at y = 0)")
        ax.axvline(3.0, color="grey", lw=0.5)
        ax.legend(fontsize=7)
    fig.suptitle("Viscous Gubser flow, q = 1 fm$^{-1}$, T0hat = 1.2, eta/s = 0.2, Israel-Stewart, massless pions\n"
                 f"dx {dx} fm, h {2 * dx:g} fm, RK2 dtau 0.02 fm (L1 over r < 3 fm)")
    fig.tight_layout()
    fig.savefig(out / "viscous_gubser.png", dpi=110)
    plt.close(fig)
    return {"errors": errs, "n": len(state), "seconds": time.perf_counter() - t}


def shock_tube(kernel, out: Path) -> list[dict]:
    tube = validation.ShockTube(10.0, 1.0, 0.0, 1.0)
    duration, runs = 0.4, [(1.0, 0.004, 2.0, 0.001), (1.0, 0.002, 2.0, 0.0005)]
    results, snap = [], None
    for half, dx_r, hdx, dt in runs:
        t = time.perf_counter()
        st = validation.shock_tube_state(kernel, half, dx_r, hdx, tube)
        fin, _ = solvediff.evolve(st, kernel, dt, tube.t0 + duration, "rk2")
        m = validation.shock_tube_measure(fin, kernel, tube)
        m.update({"dx_r": dx_r, "h": hdx * dx_r, "dt": dt, "n": len(st), "seconds": time.perf_counter() - t})
        results.append(m)
        if snap is None:
            fl = validation.sph_fluid(fin, kernel)
            snap = (fin.pos[:, 0].copy(), fl.e, fl.u[:, 0] / fl.gamma, fin.tau)
    x, e, v, t_end = snap
    xs = np.linspace(-0.5, 0.5, 2001)
    e_an, v_an = tube.exact(t_end, xs)
    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    axes[0].plot(x, e, ".", ms=2, label="SPH")
    axes[0].plot(xs, e_an, "k-", lw=1, label="exact (Taub shock)")
    axes[0].set_ylabel(r"$e$ [GeV/fm$^3$]")
    axes[0].set_title(f"e plateau {results[0]['e_rel']:+.2%}, shock {results[0]['shock_h']:+.2f} h")
    axes[0].legend()
    axes[1].plot(x, v, ".", ms=2, label="SPH")
    axes[1].plot(xs, v_an, "k-", lw=1, label="exact")
    axes[1].set_ylabel("v")
    axes[1].set_xlabel("x [fm]")
    axes[1].set_title(f"v plateau {results[0]['v_rel']:+.2%}")
    axes[1].set_xlim(-0.5, 0.5)
    axes[1].set_ylim(-0.05, 0.85)
    fig.suptitle(f"Riemann problem e_L/e_R = 10, P = e/3, Cartesian 1D, t - t0 = {duration} fm/c\n"
                 f"dx_R = {runs[0][1]} fm, h = {runs[0][1] * runs[0][2]:g} fm, RK2 dt = {runs[0][3]} fm/c")
    fig.tight_layout()
    fig.savefig(out / "shock_tube.png", dpi=110)
    plt.close(fig)
    return results


def first_order(out: Path) -> tuple[list[dict], dict]:
    """The Riemann problem of tests/physics/test_first_order_riemann.py (ieos 03, e_L = 2, e_R = 0.02 GeV/fm^3, t =
    1 fm/c) at three resolutions against the finite-volume reference on 6000 cells."""
    bag = build(loads("set ieos 03", "x.optns"))
    e_l, e_r, dur, half = 2.0, 0.02, 1.0, 1.5
    t = time.perf_counter()
    ref = riemann_fv.riemann(bag, e_l, e_r, dur, half=half, cells=6000)
    fv = {"seconds": time.perf_counter() - t, "entropy": ref.entropy / ref.entropy0 - 1.0}
    mixed_r = (ref.x > -0.25) & (ref.x < 0.1)
    gas_r = (ref.x > 0.35) & (ref.x < 0.65)
    e_mix, v_mix, v_gas = (float(np.mean(a[m])) for a, m in ((ref.e, mixed_r), (ref.v, mixed_r), (ref.v, gas_r)))
    s = bag.at_e(np.array([e_l, e_r])).s
    results, snap = [], None
    for dx_r in (0.02, 0.01, 0.005):
        t = time.perf_counter()
        st = validation.riemann_state(float(s[0]), float(s[1]), half, dx_r, 2.0)
        fin, _ = solvediff.evolve(st, bag.kernel(), st.hxy / 8.0, st.tau + dur, "rk2")
        fl = validation.sph_fluid(fin, bag.kernel())
        x, h, v = fin.pos[:, 0], fin.hxy, fl.u[:, 0] / fl.gamma
        mixed = (x > -0.35 + 3 * h) & (x < 0.21 - 3 * h)
        gas = (x > 0.21 + 4 * h) & (x < 0.65)
        results.append({"dx_r": dx_r, "h": h, "n": len(st), "e_mix": float(np.mean(fl.e[mixed])) / e_mix - 1.0,
                        "v_mix": float(np.mean(v[mixed])) / v_mix - 1.0,
                        "v_gas": float(np.mean(v[gas])) / v_gas - 1.0,
                        "v_gas_sd": float(np.std(v[gas])) / v_gas, "v_gas_range": (float(v[gas].min()),
                                                                                   float(v[gas].max())),
                        "seconds": time.perf_counter() - t})
        if dx_r == 0.01:
            snap = (x.copy(), fl.e, v)
    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    axes[0].semilogy(snap[0], snap[1], ".", ms=2, label="SPH, h = 0.02 fm")
    axes[0].semilogy(ref.x, ref.e, "k-", lw=1, label="finite volume (HLLE, 6000 cells)")
    axes[0].set_ylabel(r"$e$ [GeV/fm$^3$]")
    axes[0].set_ylim(1e-2, 3.0)
    axes[0].legend()
    axes[1].plot(snap[0], snap[2], ".", ms=2)
    axes[1].set_ylim(-0.05, 0.85)
    axes[1].plot(ref.x, ref.v, "k-", lw=1)
    axes[1].set_ylabel("v")
    axes[1].set_xlabel("x [fm]")
    axes[1].set_xlim(-0.8, 0.9)
    fig.suptitle("Riemann problem with a first-order EOS (ieos 03), e_L = 2, e_R = 0.02 GeV/fm^3, t = 1 fm/c:\n"
                 "QGP fan, mixed-phase plateau, rarefaction shock to hadron gas, compression shock")
    fig.tight_layout()
    fig.savefig(out / "first_order_riemann.png", dpi=110)
    plt.close(fig)
    return results, fv


def viscous_readme(vb: list[dict], vg: dict) -> list[str]:
    lines = ["## viscous_bjorken.png: viscous Bjorken flow (PHYSICS-viscous V2)", "",
             "The viscous EOM (iviscosity 03, `hydro/viscous.py`) on the slab of "
             "tests/physics/test_viscous_bjorken.py "
             "(|x|, |y| < 15 fm, T0 = 0.45 GeV at tau0 = 1 fm, dx 0.5 fm, h 0.875 fm, RK4 dtau 0.02 fm): the centre "
             "particle against the V2 equations integrated by scipy (`analytic.viscous_bjorken`). Relative errors:", "",
             "| case | T at 5 fm | phibar at 5 fm | T at 10 fm | phibar at 10 fm | time [s] |",
             "|---|---|---|---|---|---|"]
    for r in vb:
        lines.append(f"| {r['label']} | {r['T5']:.1e} | {r['ph5']:.1e} | {r['T10']:.1e} | {r['ph10']:.1e} | "
                     f"{r['seconds']:.1f} |")
    e = vg["errors"]
    lines += ["", "The error grows from 1e-8 when the SPH precursor of the slab edge's rarefaction reaches the centre "
              "(docs/viscous.md).", "",
              "## viscous_gubser.png: viscous Gubser flow (PHYSICS-viscous V3)", "",
              f"q = 1 fm^-1, T0hat = 1.2, eta/s = 0.2, Israel-Stewart, each of {vg['n']} particles started from the "
              "semi-analytic solution with its shear stress (dx 0.05 fm, h 0.1 fm, RK2 dtau 0.02 fm). Relative L1 "
              "errors over r < 3 fm:", "", "| tau [fm] | T | pi^xx/(e + P) | u^x |", "|---|---|---|---|"]
    for tau in sorted(e):
        lines.append(f"| {tau} | {e[tau]['T']:.1e} | {e[tau]['pixx']:.1e} | {e[tau]['ux']:.1e} |")
    lines += ["", f"{vg['seconds']:.1f} s. The convergence in h is in tests/physics/test_viscous_gubser.py.", ""]
    return lines


def readme(bj: dict, gb: list[dict], sh: list[dict], fo: tuple[list[dict], dict], vb: list[dict],
           vg: dict) -> str:
    lines = ["# Validation against analytic solutions", "",
             "Generated by `make validate` (`python validation/run.py --out docs/validation`): ideal entropy SPH",
             "(`hydro.eom`, `hydro.solvediff`, RK2 midpoint) with the massless pion gas (ieos 04, P = e/3) against",
             "the analytic solutions of PHYSICS.md 4 (`spherio_cli/analytic.py`); set-ups in",
             "`spherio_cli/analysis/validation.py`, shared with tests/physics/test_gubser.py and test_shock_tube.py.",
             "Times are wall-clock on the machine that ran this (numba compilation excluded when cached).", "",
             "## bjorken.png: Bjorken flow (PHYSICS.md 4.1)", "",
             f"A uniform slab |x|, |y| < 13 fm at rest, T0 = 0.3 GeV at tau0 = 1 fm, {bj['n']} particles, dx = "
             f"{bj['dx']} fm, h = {bj['h']:g} fm, dtau = {bj['dtau']} fm, to tau = 10 fm. T tau^(1/3) of the "
             f"interior |x|, |y| < 2 fm stays within {bj['dev']:.1e} of its initial value (the edge rarefaction "
             f"accelerates the slab's edge to |u| = {bj['edge_u']:.2f}). {bj['seconds']:.1f} s.", "",
             "## gubser.png: ideal Gubser flow (PHYSICS.md 4.2)", "",
             "q = 1 fm^-1, T0hat = 2.5 (T = 0.49 GeV at the centre at tau0 = 1 fm), particles on a square lattice",
             "on [-4.5, 4.5]^2 fm with nu = s gamma tau0 dx^2 and u from the analytic solution; relative L1 errors",
             "sum |a_sph - a_an| / sum |a_an| over the particles with r < 3 fm (the figure shows the row of particles",
             "nearest the x axis against r, u^x against u^r x/r):", "",
             "| dx [fm] | h [fm] | dtau [fm] | particles | L1(e) tau0 | L1(e) 1.5 | L1(u^x) 1.5 | L1(e) 2.0 "
             "| L1(u^x) 2.0 | time [s] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for g in gb:
        lines.append(f"| {g['dx']} | {g['h']:g} | {g['dtau']} | {g['n']} | {g['e0']:.1e} | {g[1.5]['e']:.1e} | "
                     f"{g[1.5]['ux']:.1e} | {g[2.0]['e']:.1e} | {g[2.0]['ux']:.1e} | {g['seconds']:.1f} |")
    lines += ["", "The test requires < 5e-3 for both at both times with the first row (the reference grid code: "
              "2.9e-3 and 4.0e-3 for e on a 0.05 fm grid). The centre of Gubser flow expands: by tau = 2 fm the",
              "central particle spacing has grown ~2.5 times, so at h = 2 dx the centre is under-resolved in particles",
              "(h about the spacing) and u^r there is 3% low whatever dx (the u^x floor of ~1.6e-3 of the first two",
              "rows); h = 3 dx removes it (last row). h = 1.5 dx fails outright (L1(e) 2e-2 at tau = 2 fm).", "",
              "## shock_tube.png: 1D Riemann problem (PHYSICS.md 4.3)", "",
              "e_L/e_R = 10, P = e/3, Cartesian 1D (`SPHState(dim=1)`), particles of equal entropy (spacing dx_R on "
              "the right, dx_R s_R/s_L on the left), t - t0 = 0.4 fm/c. Plateau: the mean over the particles 4 h "
              "inside its ends, relative to e_p = 0.313983 e_L and v_p = 0.463381; shock: the crossing of "
              "(e_p + e_R)/2 minus x0 + v_sh (t - t0).", "",
              "| dx_R [fm] | h [fm] | dt | particles | e plateau | v plateau | max dev e, v | shock [h] "
              "| fan L1(e) | time [s] |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for s in sh:
        lines.append(f"| {s['dx_r']} | {s['h']:g} | {s['dt']} | {s['n']} | {s['e_rel']:+.2%} | {s['v_rel']:+.2%} | "
                     f"{s['e_maxdev']:.0%}, {s['v_maxdev']:.0%} | {s['shock_h']:+.2f} | {s['fan_l1']:.1e} | "
                     f"{s['seconds']:.1f} |")
    lines += ["", "Ideal entropy SPH keeps each particle's entropy, so it cannot make the entropy of the shock: the",
              "particles behind it ring (the max deviations), and the compression is close to an isentropic one,",
              "whose plateau (e_p = sqrt(e_L e_R), v_p = 0.4611) lies within 0.7% of the Taub plateau. The sharp",
              "initial discontinuity delays the rarefaction by O(h) (the fan's L1 error halves with h).", "",
              "## first_order_riemann.png: 1D Riemann problem with a first-order EOS", "",
              "ieos 03 (bag + massless pions, mixed phase e = 0.081-1.300 GeV/fm^3, c_s^2 = 0 inside), e_L = 2.0 "
              "(QGP), e_R = 0.02 GeV/fm^3 (hadron gas), t = 1 fm/c, against a conservative finite-volume solution "
              "(`spherio_cli/analysis/riemann_fv.py`: HLLE, minmod, RK2, 6000 cells; it matches the analytic "
              f"conformal plateau to 2e-5; {fo[1]['seconds']:.1f} s, entropy {fo[1]['entropy']:+.1e} of the "
              "total). The QGP fan stops at the edge of the mixed phase (e = 1.300, v = 0.2266); a rarefaction "
              "shock takes the mixed phase straight to hadron gas (e = 0.0618, v = 0.4578), since c_s jumps from 0 "
              "to 1/sqrt(3) there. Mixed plateau 3 h inside its ends, hadron gas from 4 h behind the rarefaction "
              "shock to x = 0.65 fm; v relative to the reference's:", "",
              "| dx_R [fm] | h [fm] | particles | e mixed | v mixed | v gas (mean) | v gas (sd) | v gas (range) "
              "| time [s] |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in fo[0]:
        lines.append(f"| {r['dx_r']} | {r['h']:g} | {r['n']} | {r['e_mix']:+.2%} | {r['v_mix']:+.2%} | "
                     f"{r['v_gas']:+.1%} | {r['v_gas_sd']:.0%} | {r['v_gas_range'][0]:.2f}-{r['v_gas_range'][1]:.2f}"
                     f" | {r['seconds']:.1f} |")
    lines += ["", "The fan and the mixed plateau are right and converge (the plateau's e -1.3%, -1.1%, -0.65%); the",
              "rarefaction shock is not: SPH spreads it into a ramp about 0.15 fm wide, and the hadron gas behind it",
              "moves with a velocity scatter of 30%, 22%, 18% as h halves, far slower than the O(h^2) of smooth",
              "flow. The shock makes entropy in the matter that crosses it (the finite-volume total grows by 4e-4),",
              "and ideal entropy SPH keeps every particle's entropy, so the particles that cross ring instead of",
              "heating. That is why eps_p(tau) of a first-order EOS falls below MUSIC's at late times (flow.md);",
              "tests/physics/test_first_order_riemann.py keeps it as a strict xfail until the dissipation of",
              "viscous SPH (a bulk viscosity near T_c) removes it.", ""]
    lines += viscous_readme(vb, vg)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "validation", help="output folder")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    kernel = build(loads("set ieos 04", "x.optns")).kernel()
    bj = bjorken(kernel, args.out)
    print(f"bjorken: T tau^(1/3) within {bj['dev']:.1e} ({bj['seconds']:.1f} s)")
    gb = gubser(kernel, args.out)
    for g in gb:
        print(f"gubser dx {g['dx']} h {g['h']:g}: L1 e {g[1.5]['e']:.2e} {g[2.0]['e']:.2e}, "
              f"u^x {g[1.5]['ux']:.2e} {g[2.0]['ux']:.2e} ({g['seconds']:.1f} s)")
    sh = shock_tube(kernel, args.out)
    for s in sh:
        print(f"shock tube dx_R {s['dx_r']}: e {s['e_rel']:+.2%} v {s['v_rel']:+.2%} shock {s['shock_h']:+.2f} h "
              f"({s['seconds']:.1f} s)")
    fo = first_order(args.out)
    for r in fo[0]:
        print(f"first-order Riemann dx_R {r['dx_r']}: mixed e {r['e_mix']:+.2%} v {r['v_mix']:+.2%}, gas v "
              f"{r['v_gas']:+.1%} sd {r['v_gas_sd']:.0%} ({r['seconds']:.1f} s)")
    vb = viscous_bjorken(kernel, args.out)
    for r in vb:
        print(f"viscous bjorken {r['label']}: T {r['T5']:.1e} / {r['T10']:.1e}, phibar {r['ph5']:.1e} / "
              f"{r['ph10']:.1e} at 5 / 10 fm ({r['seconds']:.1f} s)")
    vg = viscous_gubser(args.out)
    print("viscous gubser: " + ", ".join(f"tau {t}: T {e['T']:.1e} pixx {e['pixx']:.1e}"
                                          for t, e in sorted(vg["errors"].items())) + f" ({vg['seconds']:.1f} s)")
    (args.out / "README.md").write_text(readme(bj, gb, sh, fo, vb, vg))
    print(f"wrote {args.out}/bjorken.png, gubser.png, shock_tube.png, first_order_riemann.png, viscous_bjorken.png, "
          "viscous_gubser.png, README.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
