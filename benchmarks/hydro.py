"""The hydro (issue 5's figures): right-hand side cost, a whole Au+Au event, memory per SPH particle.

- ``rhs``: ideal 2+1D Gubser flow (PHYSICS.md 4.2, ieos 04) on the 0.1 fm lattice of [-5, 5]^2 (10^4 particles),
  hxy = 0.3 fm: microseconds per particle per evaluation of the EOM's right-hand side (cell list, sigma*, findbt with
  its warm start, the EOS, the symmetric pressure-gradient sum), on one thread and on all, and the mean neighbour
  count (particles within 2h, the particle itself included); the iteration algorithm (iviscosity 01) beside Newton
  (00); the viscous right-hand side (iviscosity 03) beside the ideal one on the same particles, in pairs; and the
  3+1D kernel on a lattice of the default job's spacing.
- ``event``: the default job's 3+1D Au+Au event (25^3 lattice, ieos 02, tempfinal 0.09 GeV) and its 2+1D limit,
  hydro only and hydro with the freeze-out beside it (IC built before), to the end of the evolution: wall time,
  steps, SPH particles, and the freeze-out's share of the time.
- ``pbpb``: the peer-shaped Pb+Pb 2+1D event (:data:`PBPB`), hydro only: wall time and microseconds per particle
  per right-hand side with the whole step.
- ``memory``: bytes per SPH particle held during the evolution, from the peak resident memory of two child
  processes that evolve 10^5 and 3 x 10^5 particles a few steps (the difference over the difference of N, so the
  interpreter, numba and the EOS cancel).

``python benchmarks/hydro.py`` prints them; ``bench()`` returns the dict benchmarks/run.py merges into its table.
"""

from __future__ import annotations

import dataclasses
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _median_us(func, repeat: int, n: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return 1e6 * statistics.median(times) / n


def bench_rhs(repeat: int) -> dict[str, object]:
    import numba

    from spherio_cli.analysis.validation import gubser_state
    from spherio_cli.eos import build
    from spherio_cli.hydro import eom
    from spherio_cli.numerics import linklist
    from spherio_cli.options import loads
    from spherio_cli.state import SPHState

    kernel = build(loads("set ieos 04", str(ROOT / "optns" / "bench.optns"))).kernel()
    st = gubser_state(kernel, 5.0, 0.1, 3.0)  # h = 0.3 fm
    n = len(st)
    _, nbr = linklist.neighbours(st.pos, st.hxy, st.het, 2)
    out: dict[str, float] = {"hydro Gubser 2+1D: SPH particles": float(n),
                             "hydro Gubser 2+1D: neighbours per particle (within 2h)": float(nbr.size) / n}
    threads = numba.get_num_threads()
    for code, name in ((0, "iviscosity 00 Newton"), (1, "iviscosity 01 iteration")):
        m = eom.Ideal(kernel, st.nu, st.nb, st.hxy, st.het, 2, eom.ALGORITHMS[code])
        y = m.variables(st.tau, st.pos, st.u)
        m.rhs(st.tau, y)  # compile, and the warm start of findbt as in a run
        for t in sorted({1, threads}):
            numba.set_num_threads(t)
            out[f"hydro Gubser 2+1D rhs, {name}, {t} thread(s) [us/particle]"] = _median_us(
                lambda m=m, y=y: m.rhs(st.tau, y), repeat, n)
        numba.set_num_threads(threads)
    out.update(_viscous_rhs(kernel, build(loads("set ieos 04", str(ROOT / "optns" / "bench.optns"))), repeat))
    # 3+1D: the default job's lattice spacing (16/25 fm, 12/25 in eta), hxy = het = 1
    g = (np.arange(20) + 0.5) * 0.64 - 6.4
    e = (np.arange(20) + 0.5) * 0.48 - 4.8
    x, yy, z = np.meshgrid(g, g, e, indexing="ij")
    pos = np.stack([x.ravel(), yy.ravel(), z.ravel()], axis=1)
    n3 = pos.shape[0]
    zero = np.zeros(n3)
    nu = 4.0 * kernel.par[0] * (0.1 + 0.25 * np.exp(-(x.ravel() ** 2 + yy.ravel() ** 2) / 8)) ** 3 * 0.64**2 * 0.48
    st3 = SPHState(1.0, pos, np.zeros((n3, 3)), nu, zero, zero, zero, 3, 1.0, 1.0)
    _, nbr3 = linklist.neighbours(st3.pos, 1.0, 1.0, 3)
    m3 = eom.Ideal(kernel, st3.nu, st3.nb, 1.0, 1.0, 3)
    y3 = m3.variables(1.0, st3.pos, st3.u)
    m3.rhs(1.0, y3)
    out["hydro 3+1D lattice 20^3: neighbours per particle"] = float(nbr3.size) / n3
    for t in sorted({1, threads}):
        numba.set_num_threads(t)
        out[f"hydro 3+1D rhs, {t} thread(s) [us/particle]"] = _median_us(lambda: m3.rhs(1.0, y3), repeat, n3)
    numba.set_num_threads(threads)
    return out


def _viscous_rhs(kernel, eos, repeat: int) -> dict[str, float]:
    """The viscous right-hand side (iviscosity 03) beside the ideal one on the same particles, one thread, in
    alternating pairs (ideal, viscous, ideal, ...): the median of each and the ratio of the medians. 2+1D: eta/s
    0.2, its shear stress from viscous Gubser flow, h = 1.5 dx (~28 neighbours, a realistic event's count); 3+1D:
    eta/s 0.08, shifted viscous Bjorken flow (tau u^eta up to 0.95), h = 1.5 spacings (~170 neighbours)."""
    import numba

    from spherio_cli.analysis.validation import ShiftedBjorken, viscous_gubser_state
    from spherio_cli.hydro import eom
    from spherio_cli.hydro.transport import Transport
    from spherio_cli.hydro.viscous import Viscous
    from spherio_cli.state import Particles

    out: dict[str, float] = {}
    for dim in (2, 3):
        if dim == 2:
            st, etas = viscous_gubser_state(eos, 5.0, 0.1, 1.5), 0.2
        else:
            st, etas = ShiftedBjorken().state(eos, half=3.0, emax=1.5, dx=0.5, de=0.1, hdx=1.5), 0.08
        n = len(st)
        p = Particles(st.tau, st.pos, st.u, st.nu, st.nb, st.ns, st.nq, dim, st.hxy, st.het, mass=st.nu,
                      shear=st.shear)
        ideal = eom.Ideal(kernel, st.nu, st.nb, st.hxy, st.het, dim)
        visc = Viscous(kernel, st.nu, st.nb, st.hxy, st.het, dim, Transport(etas=etas))
        yi, yv = ideal.initial(p), visc.initial(p)
        ideal.rhs(st.tau, yi)
        visc.rhs(st.tau, yv)
        threads = numba.get_num_threads()
        numba.set_num_threads(1)
        times: dict[str, list[float]] = {"ideal": [], "viscous": []}
        for _ in range(repeat):
            for name, m, y in (("ideal", ideal, yi), ("viscous", visc, yv)):
                t0 = time.perf_counter()
                m.rhs(st.tau, y)
                times[name].append(1e6 * (time.perf_counter() - t0) / n)
        numba.set_num_threads(threads)
        med = {k: statistics.median(v) for k, v in times.items()}
        geo = f"{dim}+1D"
        case = "Gubser, h 1.5 dx" if dim == 2 else "shifted Bjorken, h 1.5 spacings"
        out.update({f"hydro viscous {geo} rhs ({case}), 1 thread [us/particle]": med["viscous"],
                    f"hydro ideal {geo} rhs, the same particles, 1 thread [us/particle]": med["ideal"],
                    f"hydro viscous/ideal {geo} rhs cost (paired)": med["viscous"] / med["ideal"]})
    return out


def bench_event() -> dict[str, object]:
    """The default job's event, hydro alone and hydro + freeze-out (lssf with the default chemical freeze-out,
    iquimmode 06): wall time, steps, and the freeze-out's share of a step, from paired rounds (hydro, hydro +
    freeze-out, hydro, ...: the per-round ratio; a share outside 0-100% is not printed)."""
    from timing import figure, ratios

    from spherio_cli import pipeline
    from spherio_cli.options import load

    out: dict[str, object] = {}
    for label, overrides in (("3+1D", []), ("2+1D", ["idimension=2", "nzico=1"])):
        c = load(ROOT / "optns" / "auau.optns", ["seed=11", *overrides])
        context = pipeline.RunContext()
        pipeline.load_eos(c, context)
        seconds: dict[bool, list[float]] = {False: [], True: []}
        last: dict[bool, pipeline.Event] = {}
        for _ in range(3):  # paired rounds: hydro, hydro + freeze-out, hydro, ... (the IC built outside the clock)
            for with_fo in (False, True):
                event = pipeline.Event(0, pipeline.event_rng(11, 0))
                pipeline.build_ic(c, context, event)
                ctx = dataclasses.replace(context, per_event=["ic", "hydro", "freezeout"] if with_fo else
                                          ["ic", "hydro"])
                t0 = time.perf_counter()
                pipeline.run_hydro(c, ctx, event)
                if with_fo:
                    pipeline.run_freezeout(c, ctx, event)
                seconds[with_fo].append(time.perf_counter() - t0)
                last[with_fo] = event
        evo = last[True].products.hydro
        out[f"hydro Au+Au {label} event to the end (ieos 02, dtau 0.25) [s]"] = figure(seconds[False])
        out[f"hydro + freeze-out Au+Au {label} event [s]"] = figure(seconds[True])
        share = [100.0 * (r - 1.0) for r in ratios(seconds[True], seconds[False])]
        out[f"freeze-out share of a hydro step, Au+Au {label} [%] (paired)"] = figure(share, 0.0, 100.0)
        out[f"hydro Au+Au {label} event: steps"] = float(len(evo.result.log.tau) - 1)
        out[f"hydro Au+Au {label} event: SPH particles"] = float(len(evo.result.state))
        out[f"hydro Au+Au {label} event: freeze-out elements"] = float(len(last[True].products.freezeout))
    return out


PBPB = ("set icomode 03 set bminim 0 set bmaxim 3.5 set laproj 82 set maproj 208 set latarg 82 set matarg 208 "
        "set ecms 2760 set glbnorm 36.2 set glbalpha 0.14 set glbwidth 0.5 set idimension 2 set nzico 1 "
        "set nxico 100 set nyico 100 set xminico -10 set xmaxico 10 set yminico -10 set ymaxico 10 set hxy 0.3 "
        "set dtau 0.05 set tempoico 0.6 set taumax 20 set ieos 07 set nfreeze 1 set seed 5 switch quimfz off\n")
"""The peer-shaped Pb+Pb event: a 2+1D Pb+Pb 0-5% initial state on TRENTo's default grid (step 0.2 fm, +-10 fm),
h = 0.3 fm, dtau 0.05, tau 0.6 -> 20 fm, the lattice EOS (ieos 07): the setting of the side-by-side run with
v-USPhydro2 (issue 21)."""


def bench_pbpb(rounds: int = 3) -> dict[str, object]:
    """The Pb+Pb event of :data:`PBPB`, hydro only (the IC built outside the clock), on this process's threads:
    wall time, and per particle per right-hand side (the wall over the particles of every rhs call: the whole step
    included, findbt, the SPH sums, the time loop's bookkeeping)."""
    from timing import figure

    from spherio_cli import pipeline
    from spherio_cli.hydro import eom
    from spherio_cli.options import loads

    c = loads(PBPB, str(ROOT / "pbpb.optns"), ROOT)
    context = pipeline.RunContext()
    pipeline.load_eos(c, context)
    counted = [0]
    rhs = eom.Ideal.rhs

    def counting(self, tau, y):
        counted[0] += y[0].shape[0]
        return rhs(self, tau, y)

    seconds, per = [], []
    eom.Ideal.rhs = counting
    try:
        for _ in range(rounds):
            event = pipeline.Event(0, pipeline.event_rng(5, 0))
            pipeline.build_ic(c, context, event)
            counted[0] = 0
            t0 = time.perf_counter()
            pipeline.run_hydro(c, dataclasses.replace(context, per_event=["ic", "hydro"]), event)
            seconds.append(time.perf_counter() - t0)
            per.append(1e6 * seconds[-1] / counted[0])
    finally:
        eom.Ideal.rhs = rhs
    import numba

    threads = numba.get_num_threads()
    return {f"hydro Pb+Pb 2+1D TRENTo-grid event (h 0.3, dtau 0.05, tau 0.6-20, ieos 07), {threads} threads [s]":
            figure(seconds),
            f"hydro Pb+Pb 2+1D event: us per particle per rhs, the whole step included, {threads} threads":
            figure(per)}


def bench_viscous_job() -> dict[str, float]:
    """The viscous default job (optns/auau-visc.optns: 2+1D, eta/s 0.08, a zeta/s peak, 50 x 50, nfreeze 10), one
    event end to end through the stages, and the share of each (the EOS tables loaded once before)."""
    from spherio_cli import pipeline
    from spherio_cli.options import load

    c = load(ROOT / "optns" / "auau-visc.optns", ["seed=11"])
    context = pipeline.RunContext()
    pipeline.load_eos(c, context)
    context = dataclasses.replace(context, per_event=["ic", "hydro", "freezeout", "emission"])
    event = pipeline.Event(0, pipeline.event_rng(11, 0))
    times = {}
    for name, stage in (("ic", pipeline.build_ic), ("hydro", pipeline.run_hydro),
                        ("freeze-out", pipeline.run_freezeout), ("emission", pipeline.run_emission)):
        t0 = time.perf_counter()
        stage(c, context, event)
        times[name] = time.perf_counter() - t0
    total = sum(times.values())
    out = {"viscous default job (auau-visc), one event end to end [s]": total,
           "viscous default job: SPH particles": float(len(event.products.hydro.result.state)),
           "viscous default job: hydro steps": float(len(event.products.hydro.result.log.tau) - 1)}
    out.update({f"viscous default job: {k} share [%]": 100.0 * v / total for k, v in times.items()})
    return out


CHILD = """
import resource, sys, numpy as np
from spherio_cli.eos import build
from spherio_cli.options import loads
from spherio_cli.hydro import solvediff
from spherio_cli.state import SPHState
n = int(sys.argv[1]); side = int(np.sqrt(n)); dx = 0.1
g = (np.arange(side) + 0.5) * dx - side * dx / 2
x, y = np.meshgrid(g, g, indexing="ij")
pos = np.zeros((side * side, 3)); pos[:, 0], pos[:, 1] = x.ravel(), y.ravel()
k = build(loads("set ieos 04", "m.optns")).kernel()
T = 0.1 + 0.3 * np.exp(-(pos[:, 0] ** 2 + pos[:, 1] ** 2) / 20.0)
z = np.zeros(len(T))
st = SPHState(1.0, pos, np.zeros_like(pos), 4 * k.par[0] * T**3 * dx * dx, z, z, z, 2, 0.3, 1.0)
solvediff.evolve(st, k, 0.05, 1.2)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)
"""


def bench_memory() -> dict[str, float]:
    rss = {}
    for n in (100_000, 300_000):
        res = subprocess.run([sys.executable, "-c", CHILD, str(n)], check=True, capture_output=True, text=True,
                             cwd=ROOT)
        side = int(np.sqrt(n))
        rss[side * side] = float(res.stdout.split()[-1])
    (n1, r1), (n2, r2) = sorted(rss.items())
    return {"hydro memory held during the evolution (2+1D, rung) [bytes/SPH particle]": (r2 - r1) / (n2 - n1)}


def bench(repeat: int = 15) -> dict[str, object]:
    out = bench_rhs(repeat)
    out.update(bench_event())
    out.update(bench_pbpb())
    out.update(bench_viscous_job())
    out.update(bench_memory())
    return out


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).parent))
    for key, value in bench().items():
        print(f"  {key:<80} {value if isinstance(value, float) else value.text()}")
