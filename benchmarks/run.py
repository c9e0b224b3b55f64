"""make bench: timings of spherio, printed as a table and written as JSON. Never asserted in tests.

Each figure is the median of repeated runs on this machine; compare figures of one run with each other. What
compares two things is taken in paired rounds (benchmarks/timing.py): the per-round ratios, their median with the
minimum and maximum, and no share or efficiency outside its possible range. The machine's load average is printed
at the start and the end, and written into the JSON with every figure's spread.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
AUAU = ROOT / "optns" / "auau.optns"
SPHERIO = str(Path(sys.executable).with_name("spherio"))


def median_seconds(func, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def bench_options(repeat: int) -> dict[str, float]:
    from spherio_cli.options import load

    load(AUAU)  # warm the imports
    return {"options.load(auau.optns) [ms]": 1e3 * median_seconds(lambda: load(AUAU), repeat)}


def bench_eos(repeat: int, n: int = 1_000_000) -> dict[str, float]:
    """(s, n_B) -> (e, P, T, mu_B, mu_S, c_s^2, phase) inside an @njit loop over n particles, on one core."""
    import numpy as np

    from spherio_cli.eos import FAMILIES, build
    from spherio_cli.eos.lookup import fill
    from spherio_cli.options import loads

    rng = np.random.default_rng(1)
    out: dict[str, float] = {}
    for ieos in sorted(FAMILIES):
        text = f"set ieos {ieos:02d}" + (" set usereos conformal_eos:ConformalEOS" if ieos == 99 else "")
        eos = build(loads(text, str(ROOT / "optns" / "bench.optns")))  # 99: the example user EOS in optns/
        k = eos.kernel()
        s = np.exp(rng.uniform(np.log(0.01), np.log(100.0), n))  # fm^-3, through every phase
        nb = np.zeros(n)
        res, phase = np.empty((n, 6)), np.empty(n, dtype=np.int8)
        fill(k, s, nb, True, res, phase)  # compile (or load from the cache)
        args = (k, s, nb, True, res, phase)
        seconds = median_seconds(lambda args=args: fill(*args), repeat)
        out[f"eos lookup (s, nB) ieos {ieos:02d} [ns/particle]"] = 1e9 * seconds / n
        if eos.has_baryon:  # the 2-d tables at n_B/s = 0.005 (RHIC-like), inside every table's range
            nb5 = 0.005 * s
            fill(k, s, nb5, True, res, phase)
            args = (k, s, nb5, True, res, phase)
            seconds = median_seconds(lambda args=args: fill(*args), repeat)
            out[f"eos lookup (s, nB/s = 0.005) ieos {ieos:02d} [ns/particle]"] = 1e9 * seconds / n
    return out


def bench_ic(repeat: int) -> dict[str, float]:
    """One Au+Au event of the default job's IC: Monte Carlo Glauber on the 25 x 25 x 25 lattice, then
    config/latt/setin onto SPH particles with ieos 02 (the EOS built or read from its cache beforehand)."""
    import numpy as np

    from spherio_cli.eos import build
    from spherio_cli.ic.build import initial_state
    from spherio_cli.options import load

    config = load(AUAU)
    eos = build(config)
    rng = np.random.default_rng(5)
    initial_state(config, eos, rng)  # compile
    return {"IC Au+Au 25^3 Glauber -> SPH particles, ieos 02 [ms/event]":
            1e3 * median_seconds(lambda: initial_state(config, eos, rng), repeat)}


def bench_cli(repeat: int) -> dict[str, float]:
    def call(*args: str) -> None:
        subprocess.run([SPHERIO, *args], check=True, capture_output=True)

    return {
        "spherio --help [ms]": 1e3 * median_seconds(lambda: call("--help"), repeat),
        "spherio check auau.optns [ms]": 1e3 * median_seconds(lambda: call("check", str(AUAU)), repeat),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--json", type=Path, default=ROOT / "benchmarks" / "results.json")
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    sys.path.insert(0, str(Path(__file__).parent))
    from timing import Figure, load_average

    load_start = load_average()
    print(f"load average at the start: {load_start:.2f} ({os.cpu_count()} cpus)")
    results: dict[str, object] = {}
    results.update(bench_options(args.repeat * 5))
    results.update(bench_eos(args.repeat))
    results.update(bench_ic(args.repeat))
    from sph_sums import bench as bench_sph  # the SPH sums of numerics/ (the hydro's kernel), 1 and all threads

    results.update(bench_sph(3 * args.repeat))
    from hydro import bench as bench_hydro  # the EOM's right-hand side, a whole Au+Au event, memory per particle

    results.update(bench_hydro(2 * args.repeat))
    from batch import bench as bench_batch  # events per minute on 1 and 2 workers, the batch layer's overhead

    results.update(bench_batch())
    from hbt import bench as bench_hbt  # the HBT radii of the default event

    results.update(bench_hbt())
    results.update(bench_cli(args.repeat))
    from startup import bench as bench_startup  # a warm one-step run; one more Monte Carlo freeze-out in a run

    results.update(bench_startup())
    load_end = load_average()
    machine = {"machine": platform.machine(), "processor": platform.processor(), "cpus": os.cpu_count(),
               "python": platform.python_version(), "load_start": load_start, "load_end": load_end}
    width = max(map(len, results))
    print(f"spherio benchmarks ({machine['cpus']} cpus, python {machine['python']}; load {load_start:.2f} at the "
          f"start, {load_end:.2f} at the end)")
    for name, value in results.items():
        shown = value.text() if isinstance(value, Figure) else f"{value:10.2f}"
        print(f"  {name:<{width}}  {shown}")
    payload = {k: (v.as_json() if isinstance(v, Figure) else v) for k, v in results.items()}
    args.json.write_text(json.dumps({"machine": machine, "results": payload}, indent=1) + "\n")
    print(f"written to {args.json}")


if __name__ == "__main__":
    main()
