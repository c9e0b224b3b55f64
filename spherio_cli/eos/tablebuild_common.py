"""What the builders of SPheRIO's 13 EOS files share: the files' grids, the tolerances, the record helpers, stabl2.dat.

The grids and decisions: the module docstring of :mod:`.tablebuild`; used by :mod:`.tablebuild_hrgbag` (ieos 01,
02) and :mod:`.tablebuild` (ieos 03, 00).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..units import HBARC3

T_ZERO = 0.01
"""The temperature [GeV] of bdy-hrg0.dat / bdy-qgp0.dat and the low end of the hadronic grids ("T = 0")."""
NB_MIN = 1e-5
"""The grids' smallest baryon density [fm^-3] (the manual's)."""
NB0_MIN = 1e-3
"""The smallest baryon density of bdy-*0.dat [fm^-3] (the manual's)."""
E_MAX = 21.0
"""The top of the QGP grids [GeV/fm^3] (the manual's)."""
N_OUTER, N_INNER, N_BDY0 = 40, 32, 40
STABL_T = (0.01, 0.17, 41)
STABL_MU = (0.0, 1.0, 41)
STABL_UT = (-20.0, 20.0, 41)
STABL_MT = (0.0, 40.0, 41)
TOL = 1e-13
"""Relative residual of every inversion."""
MAX_ITER = 60

Rec = dict[str, np.ndarray]
Tables = dict[str, tuple[np.ndarray, tuple[int, ...]]]


# ------------------------------------------------------------------------------------------------------------
# small helpers
# ------------------------------------------------------------------------------------------------------------


def _take(rec: Rec, idx: np.ndarray | tuple[np.ndarray, ...]) -> Rec:
    return {k: v[idx] for k, v in rec.items()}


def _put(dst: Rec | None, src: Rec, idx: np.ndarray, n: int) -> Rec:
    if dst is None:
        dst = {k: np.zeros(n) for k in src}
    for k, v in src.items():
        dst[k][idx] = v
    return dst


def _rows(rec: Rec, cols: tuple[str, ...]) -> np.ndarray:
    return np.column_stack([np.broadcast_to(rec[c], rec["T"].shape).ravel() for c in cols])


def _secant(fun: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, Rec]], x0: np.ndarray, slope0: np.ndarray,
            lo: np.ndarray, hi: np.ndarray, what: str, tol: np.ndarray | float = TOL) -> tuple[np.ndarray, Rec]:
    """Roots of increasing functions, one per point: the safeguarded secant method.

    ``fun(x, idx)`` gives the residual (relative: it is compared with TOL) and the state at points ``idx``; the
    first step uses ``slope0``, later ones the secant of the last two evaluations, a step leaving the bracket
    [lo, hi] (kept up to date from the residual's sign) is replaced by bisection. Converged: |residual| <= tol.
    """
    n = x0.size
    tol = np.broadcast_to(np.asarray(tol, dtype=float), (n,))
    x, lo, hi = x0.astype(float).copy(), lo.astype(float).copy(), hi.astype(float).copy()
    slope = slope0.astype(float).copy()
    xp, fp = np.full(n, np.nan), np.full(n, np.nan)
    act = np.arange(n)
    out: Rec | None = None
    for _ in range(MAX_ITER):
        f, rec = fun(x[act], act)
        out = _put(out, rec, act, n)
        conv = np.abs(f) <= tol[act]
        xa, fa = x[act], f
        lo[act] = np.where(fa < 0, np.maximum(lo[act], xa), lo[act])
        hi[act] = np.where(fa > 0, np.minimum(hi[act], xa), hi[act])
        with np.errstate(divide="ignore", invalid="ignore"):
            sec = (fa - fp[act]) / (xa - xp[act])
        slope[act] = np.where(np.isfinite(sec) & (sec > 0), sec, slope[act])
        xp[act], fp[act] = xa, fa
        step = xa - fa / slope[act]
        bad = ~np.isfinite(step) | (step <= lo[act]) | (step >= hi[act])
        x[act] = np.where(bad, 0.5 * (lo[act] + hi[act]), step)
        x[act[conv]] = xa[conv]
        act = act[~conv]
        if act.size == 0:
            assert out is not None
            return x, out
    raise RuntimeError(f"eos tables: {what} did not converge at {act.size} points (first x = {x[act[0]]})")


def _stabl2() -> tuple[np.ndarray, tuple[int, int]]:
    """n/T^3 of one Fermi species of unit degeneracy on (mu/T, m/T) (tablebuild's module docstring)."""
    from ..hadrons.thermal import FERMI, ideal_gas

    ut, mt = np.linspace(*STABL_UT[:2], STABL_UT[2]), np.linspace(*STABL_MT[:2], STABL_MT[2])
    x = np.empty((ut.size, mt.size))
    for j, m in enumerate(mt):
        x[:, j] = ideal_gas(float(m), 1.0, FERMI, 1.0, ut).n * HBARC3  # T = 1 GeV: n [fm^-3] (hbar c)^3 = n/T^3
    U, M = np.meshgrid(ut, mt, indexing="ij")
    return np.column_stack([U.ravel(), M.ravel(), x.ravel()]), U.shape
