"""SPH sums (spherio_cli.numerics.sph): density and gradient sum with the cell list, on one thread and on all.

The case of DESIGN.md (Performance habits): 10^4 particles on a 0.1 fm lattice (cell centres) in [-5, 5]^2,
2+1D, hxy = 0.3 fm (113 neighbours within 2h). One evaluation is mklt() + density + gradient sum, the cell list
shared as in a right-hand side; figures in microseconds per particle per evaluation, medians of ``repeat`` runs.
``bench()`` returns the dict that benchmarks/run.py can merge into its table; ``python benchmarks/sph_sums.py``
prints it, with the cell-side comparison (k cells per 2h) behind ``linklist.K``.

Measured on the 2-core development machine (Intel Xeon, shared with other jobs; numba 0.68), mklt + density +
gradient, us per particle per evaluation, 107 neighbours on average (113 in the interior), medians: 1 thread
0.96-1.6 (the spread is the machine's load over an hour: best runs 0.89-1.4); 2 threads 0.73-0.89 with the second
core free, and no gain (1.5-2.0) while another job held it. The cell list is 0.02 of it; density and gradient
about equal. Cell sides (1 thread, best of 25, at one time): k = 1 1.29, k = 2 0.92, k = 3 0.87 (linklist.py
explains the choice of k = 2). With the kernels over pairs of particles of one cell (sph.py), on the 2-core AMD EPYC
VM at load 0.9: 0.83 us (best 0.82) on 1 thread, density 0.34 and gradient 0.49; 0.74 (best 0.62) on 2 threads.
"""

from __future__ import annotations

import statistics
import time

import numpy as np


def lattice(dx: float = 0.1, half: float = 5.0) -> np.ndarray:
    """Cell centres of a dx lattice in [-half, half]^2, as (N, 3) positions with eta = 0."""
    x = np.arange(-half + dx / 2, half, dx)
    xx, yy = np.meshgrid(x, x, indexing="ij")
    return np.ascontiguousarray(np.column_stack([xx.ravel(), yy.ravel(), np.zeros(xx.size)]))


def _times_us(func, repeat: int, n: int) -> list[float]:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(1e6 * (time.perf_counter() - t0) / n)
    return times


def _median_us(func, repeat: int, n: int) -> float:
    return statistics.median(_times_us(func, repeat, n))


def bench(repeat: int = 21, k: int | None = None, hxy: float = 0.3) -> dict[str, float]:
    """Timings of mklt + density + gradient sum (2+1D, 10^4 particles, hxy = 0.3 fm) on 1 thread and all threads,
    in microseconds per particle per evaluation, and the mean neighbour count (self included)."""
    import numba

    from spherio_cli.numerics import linklist, sph

    k = linklist.K if k is None else k
    pos = lattice()
    n = pos.shape[0]
    rng = np.random.default_rng(3)
    m = rng.uniform(0.5, 1.5, n)
    fb = rng.uniform(0.5, 1.5, n)
    rho, grad = np.empty(n), np.empty((n, 3))

    def cells():
        return linklist.mklt(pos, hxy, 0.0, 2, k, False)

    def evaluation() -> None:
        cl = cells()
        sph.density_with(cl, pos, m, hxy, 0.0, 2, rho)
        sph.gradient_sum_with(cl, pos, m, fb, hxy, 0.0, 2, grad)

    start, _ = linklist.neighbours(pos, hxy, 0.0, 2)
    evaluation()  # compile or load from the cache
    cl = cells()
    nthreads = numba.config.NUMBA_NUM_THREADS
    out: dict[str, float] = {"sph sums: particles": float(n),
                             "sph sums: mean neighbours": float(np.mean(np.diff(start)))}
    before = numba.get_num_threads()
    try:
        for threads in sorted({1, nthreads}):
            numba.set_num_threads(threads)
            tag = f"{threads} thread{'s' if threads > 1 else ''}"
            times = _times_us(evaluation, repeat, n)
            out[f"sph sums: mklt + density + gradient, {tag} [us/particle]"] = statistics.median(times)
            # the fastest run: the figure least disturbed by other jobs on a shared machine
            out[f"sph sums: mklt + density + gradient, {tag}, best [us/particle]"] = min(times)
            out[f"sph sums: mklt, {tag} [us/particle]"] = _median_us(cells, repeat, n)
            out[f"sph sums: density, {tag} [us/particle]"] = _median_us(
                lambda: sph.density_with(cl, pos, m, hxy, 0.0, 2, rho), repeat, n)
            out[f"sph sums: gradient, {tag} [us/particle]"] = _median_us(
                lambda: sph.gradient_sum_with(cl, pos, m, fb, hxy, 0.0, 2, grad), repeat, n)
    finally:
        numba.set_num_threads(before)
    return out


if __name__ == "__main__":
    for kk in (1, 2, 3):
        print(f"k = {kk} (cell side 2h/{kk})")
        for key, value in bench(k=kk).items():
            print(f"  {key:60s} {value:10.3f}")
