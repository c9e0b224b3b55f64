"""Where a user waits before and between the physics (issue 21's figures 1 and 2):

- ``startup``: a warm ``spherio run`` of a one-step job (ieos 04, a 6 x 6 Bjorken slab to tau 1.05 fm, one Monte
  Carlo freeze-out): the command's whole wall time, imports, numba's cached kernels and the EOS set-up included.
- ``per_sample``: one more Monte Carlo freeze-out of frzout's 960-cell surface (tests/data/frzout, read as a
  freeze-out table; ieos 02, idecaymode 01) in a run: the wall-time difference of nfreeze 220 and 20, in paired
  rounds, per sample and per hadron; beside it the sampler's own time per sample (evgen alone on the same surface)
  and the ratio of the two.
- ``cold``: ``spherio warmup`` into an empty numba cache (the first use after an installation), and the first run
  after it.

``python benchmarks/startup.py`` prints them; ``bench()`` returns the dict benchmarks/run.py merges into its table.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SPHERIO = str(Path(sys.executable).with_name("spherio"))
ONE_STEP = "set ieos 04 set icomode 06 set idimension 2 set nxico 6 set nyico 6 set taumax 1.05 set dtau 0.05 " \
           "set nfreeze 1 set seed 1\n"
FEW, MANY = 20, 220
TINY_LATTICE = ("set nxico 8 set nyico 8 set nzico 4 set xminico -6 set xmaxico 6 set yminico -6 set ymaxico 6 "
                "set zminico -2 set zmaxico 2 set taumax 1.6 set nfreeze 1 set seed 1\n")


def _run(folder: Path, optns: str, out: str) -> None:
    subprocess.run([SPHERIO, "run", optns, "-o", out, "-q", "--fresh"], cwd=folder, check=True, capture_output=True)


def bench_startup(repeat: int = 5) -> dict[str, object]:
    from timing import figure

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "one.optns").write_text(ONE_STEP)
        _run(folder, "one.optns", "warm")  # compile or load the caches
        times = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            _run(folder, "one.optns", "one")
            times.append(time.perf_counter() - t0)
    return {"start-up: warm 'spherio run' of a one-step job [s]": figure(times)}


def _surface():
    sys.path.insert(0, str(ROOT))
    from tests.physics.test_frzout_anchor import frzout_surface

    s = frzout_surface()
    return dataclasses.replace(s, snfz=np.abs(s.snfz))  # 14 of its cells have u.dSigma < 0


def bench_per_sample(rounds: int = 2) -> dict[str, object]:
    from timing import figure, paired

    from spherio_cli.emission.evgen import evgen
    from spherio_cli.emission.setevg import setevg
    from spherio_cli.hadrons.species import load_species
    from spherio_cli.output.fzout import write_fzout
    from spherio_cli.output.hdf5 import event_attributes

    surface = _surface()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        write_fzout(folder / "s960.fzo", surface, ["frzout's 960-cell surface"])
        for n in (FEW, MANY):
            (folder / f"r{n}.optns").write_text("set ieos 02 set idimension 2 set ywindow 1.0\nfname fzout s960.fzo\n"
                                                f"read fzoutTable\nswitch quimfz off set idecaymode 01 set seed 1 "
                                                f"set nfreeze {n}\n")
        _run(folder, f"r{FEW}.optns", "warm")
        times = paired({n: (lambda n=n: _run(folder, f"r{n}.optns", f"o{n}")) for n in (FEW, MANY)}, rounds)
        hadrons = float(event_attributes(folder / f"o{MANY}" / "spherio.h5")[0]["n_hadrons"]) / MANY  # type: ignore
    per_sample = [(b - a) / (MANY - FEW) for a, b in zip(times[FEW], times[MANY], strict=True)]
    species = load_species()
    yields = setevg(surface, species, ywindow=1.0)
    rng = np.random.default_rng(1)
    evgen(surface, species, yields, rng, 1.0)  # compile or load
    sampler = []
    for _ in range(20):
        t0 = time.perf_counter()
        evgen(surface, species, yields, rng, 1.0)
        sampler.append(time.perf_counter() - t0)
    own = float(np.median(sampler))
    return {"per sample: one more Monte Carlo freeze-out in a run, 960-cell surface [ms] (paired)":
            figure([1e3 * t for t in per_sample]),
            "per sample: the same per final hadron [us]": figure([1e6 * t / hadrons for t in per_sample]),
            "per sample: the sampler alone (evgen, primordial) [ms]": figure([1e3 * t for t in sampler]),
            "per sample: run / sampler": figure([t / own for t in per_sample])}


def bench_cold() -> dict[str, object]:
    """The first run after an installation: ``spherio warmup`` into an empty numba cache (every kernel of the
    example jobs compiled; the EOS tables' disk cache stays as it is), then the tiny default job, which only loads
    them."""
    import os

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        env = {**os.environ, "NUMBA_CACHE_DIR": str(folder / "numba")}
        t0 = time.perf_counter()
        subprocess.run([SPHERIO, "warmup"], cwd=folder, check=True, capture_output=True, env=env)
        compile_s = time.perf_counter() - t0
        (folder / "job.optns").write_text((ROOT / "optns" / "auau.optns").read_text() + "\n" + TINY_LATTICE)
        t0 = time.perf_counter()
        subprocess.run([SPHERIO, "run", "job.optns", "-o", "out", "-q"], cwd=folder, check=True, capture_output=True,
                       env=env)
        first = time.perf_counter() - t0
    return {f"start-up: 'spherio warmup' into an empty numba cache ({os.cpu_count()} cores) [s]": compile_s,
            "start-up: then the first run, the default job on an 8 x 8 x 4 lattice [s]": first}


def bench() -> dict[str, object]:
    return {**bench_startup(), **bench_per_sample(), **bench_cold()}


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).parent))
    for key, value in bench().items():
        print(f"  {key:<84} {value if isinstance(value, float) else value.text()}")
