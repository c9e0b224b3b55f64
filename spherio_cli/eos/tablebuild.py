"""SPheRIO's 13 EOS data files (manual, section III) computed from an EOS: ``spherio eos build``, and loadeos().

:func:`tables` computes them, :func:`build` writes them (``files.write_all``, the schemas of :mod:`.files`),
:func:`loadeos` reads a folder of them back (``files.read_all``). ``make eos`` writes ``eos_tables/`` with
``spherio eos build --ieos 02 -o eos_tables``. (The module is not called ``build.py``: importing a submodule of
that name would replace the function ``spherio_cli.eos.build``, the EOS factory, as an attribute of the package.)

Which EOS
---------
* ieos 01, 02 (:mod:`.hrgbag`, SPheRIO's own EOS: bag QGP + excluded-volume hadron gas, first-order transition
  at finite mu_B), fully, from the exact phases: the QGP is ``BagQGP`` (02: mu_S = mu_B/3), the hadron gas the
  equations of ``ev_hrg`` (02: at the strangeness-neutral mu_S of ``neutral_mu_s``), the phase boundary is solved
  by Newton's method on P_Q - P_H = 0 in T at each mu_B needed. Only the EOS's parameters (bagconst, rhadron,
  neutrality) are read: the hydro's table and its splines (``eos.parts``) are ~1e-9 off the exact phases, and
  their 20 s build is not needed.
* ieos 03, 00 (:mod:`.bag`: bag QGP + massless pions, mu_B = 0 only), in closed form: the boundary is one row at
  T_c, the T = 0.01 GeV files one row at n_B = 0, the grids one n_B row (n_B = 0, mu_B = 0), the stabl1/3 grids
  one mu_B column (mu_B = 0: utb = utab = 0, denom = 1, xx_P the pion pressure).
* ieos 04, 07, 08, 99: :class:`NotAvailableError` (exit 3) with the reason in :data:`UNSUPPORTED` (one phase, a
  crossover, or an entropy representation only: nothing for the boundary and mixed-phase files).

The hadron gas is solved here (:meth:`_HRGBag.hadron`) rather than by calling ``ev_hrg`` / ``neutral_mu_s``, with
the same equations and method (one ``hrg`` call a round: a Newton step for P, a secant step for mu_S), for two
reasons: a warm start from a nearby state (2-4 rounds instead of 8-35; ``hrg`` costs ~40 ms a call, which made
the build take minutes), and a stop at the noise: near the onset of the nucleons' Fermi sea at low T
(T = 0.012 GeV, mu_B = 0.939 GeV) ``hrg``'s pressure has ~1.2e-14 of noise and excluded.py's iterations, which
stop at a step of 1e-14, never stop (RuntimeError). A state is converged to 1e-14 in P and 1e-13 (|mu_S| + |mu_B|)
in mu_S (|n_S| ~ 1e-13 n_B), i.e. to ``HADRON_NOISE`` = 1e-13 relative; ``tests/physics/test_eos_build.py``
checks the files against ``thermal.hrg`` directly.

The boundary and the grids (01, 02; 03 is the same with n_B = 0)
-----------------------------------------------------------------
* The phase boundary is solved on mu_B = 0, 0.005, ... up to ``MU_REACH`` (1.4 GeV for 01, 1.2 for 02, as in
  hrgbag) and kept while T_c falls. 02's T_c(mu_B) has a minimum (138.4 MeV at mu_B = 0.77 GeV), where n_B is the
  same on both sides (Clausius-Clapeyron: dT_c/dmu_B = -(n_Q - n_H)/(s_Q - s_H)), and rises beyond it with
  n_H > n_Q; since T is "the only variable" of bdy-qgp.dat / bdy-hrg.dat, those rows are dropped: 155 rows are
  kept for 02 (mu_B <= 0.77 GeV), 281 for 01 (mu_B <= 1.4 GeV, T_c from 149.7 down to 107.5 MeV). The rows are in
  the order of increasing T (decreasing mu_B; the last row is mu_B = 0). xmus is each side's own mu_S (bdy-qgp:
  the QGP's, mu_B/3 in 02; bdy-hrg: the hadron gas's neutral mu_S; 0 in 01); the other 12 columns are the same in
  both files. P is each side's own (equal to ~5e-15: T_c to round-off). xfs = n_S/n_B, at mu_B = 0 its limit
  (01 QGP: -1; 01 hadrons: chi_BS/chi_B = -0.435, Richardson-extrapolated; 02: 0); n_B and n_S are set to 0 at
  mu_B = 0 (the sums leave ~1e-17 fm^-3 of round-off there). 01 has n_S != 0 (mu_S = 0 is not neutrality).
* The grids' outer variable is n_B: ``N_OUTER`` = 40 values geometric from ``NB_MIN`` = 1e-5 fm^-3 (the
  manual's) to n_end = ``N_FRACTION`` (0.9) x the smaller side's n_B at the end of the kept boundary: 0.5177
  fm^-3 for 02, where the two sides meet at the T_c minimum and the mixed phase at fixed n_B would degenerate
  (lambda = 0/0); 1.4648 for 01. The manual's 2.5 fm^-3 is beyond the boundary's reach.
* Each row has its own ``N_INNER`` = 32 values of the inner variable (e or s), spanning the phase's extent at
  that n_B, both ends included, so that the three e-files (and the three s-files) tile each row without gap or
  overlap, sharing their end states: eos-er / eos-sr (hadrons) from the state at T = 0.01 GeV (the "T = 0" line
  of bdy-hrg0.dat) to the hadron side of the boundary; mix-ee / mix-tp from there to the QGP side of the
  boundary (lambda = 0 to 1); eos-eq / eos-sq from there to e = ``E_MAX`` = 21 GeV/fm^3 (the manual's top; sq:
  to s at e = 21 GeV/fm^3 and the row's n_B; T up to 0.318 GeV). Geometric spacing in the pure phases, uniform in
  the mixed phase. The two grid columns hold the grid values exactly; the other columns are the state there,
  solved by Newton / secant methods to ``TOL`` = 1e-13 (+ ``HADRON_NOISE`` where the hadron gas enters, + an
  absolute ``N_ABS`` = 1e-16 fm^-3 in n_B: the hadron gas's n_B is a difference of baryons and antibaryons).
  The Euler relation P = T s + mu_B n_B - e holds to ~1e-15 (QGP), ~2e-13 (hadrons, from mu_S n_S and the
  tolerance) and ~3e-12 (mixed: lambda = (n_B - n_H)/(n_Q - n_H) carries n_H's absolute round-off, 1e-12 of
  n_B = 1e-5, and its 1e-13 amplified near the T_c minimum where n_Q - n_H is small).
* The mixed phase (the Gibbs construction of hrgbag's ``at_s``, on the exact boundary): at fixed n_B the state
  moves along the boundary, T = T_c(mu_B), P = P_c(mu_B), lambda = (n_B - n_H)/(n_Q - n_H) (the QGP volume
  fraction), e = lambda e_Q + (1 - lambda) e_H and s likewise, mu_S = lambda mu_S^Q + (1 - lambda) mu_S^H (as in
  ``at_s``; a label, each phase has its own); mu_B is solved for the row's e (mix-ee) or s (mix-tp).
* bdy-hrg0.dat / bdy-qgp0.dat: each phase at T = ``T_ZERO`` = 0.01 GeV (the manual's "T = 0"; the hadron gas is
  solved there reliably, 02 up to mu_B ~ 1.59 GeV where its neutral mu_S reaches the kaon mass), ``N_BDY0`` = 40
  rows geometric in n_B from ``NB0_MIN`` = 0.001 fm^-3 (the manual's start) to n_end. The QGP there is the
  phase's function, with P < 0 at low n_B (the bag constant).
* stabl1.dat, stabl3.dat: the hadron gas on T (outer, 0.01 to 0.17 GeV, 41 values, 4 MeV steps) x mu_B (inner, 0
  to 1 GeV, 41 values, 25 MeV steps), mu_S neutral in 02. With the excluded volume's shifted chemical potentials
  mu_i* = mu_i - v P (hep-ph/0407264, eqs. 28-29; :mod:`..hadrons.excluded`): utb = (mu_B - v P)/T (the proton),
  utab = (-mu_B - v P)/T (the antiproton), denom = 1 + v sum_j n_j^id(T, mu_j*), the denominator of
  n_i = n_i^id(T, mu_i*)/denom (``EVThermo.denom``); xx_P = P.
* stabl2.dat: xintg = n/T^3 = (1/2 pi^2) int_0^inf q^2 dq / (exp(sqrt(q^2 + mt^2) - ut) + 1), the number
  density over T^3 of one Fermi species of unit degeneracy (particles only: an antibaryon is the same species at
  -ut), on ut = mu/T from -20 to 20 (outer) x mt = m/T from 0 to 40 (inner), steps of 1, 41 x 41
  (:func:`..hadrons.thermal.ideal_gas` at T = 1 GeV, within ~5e-15 of quadrature).

Sizes: 40 x 32 rows for each of the six grids, 41 x 41 for the stabl files: 1.9 MB in all for 02. Time on one
core: ~20 s for 02, ~8 s for 01 (the hadron gas: ~500 ``hrg`` calls), ~0.3 s for 03. The output is deterministic;
another machine's libm may change the last digits of some numbers.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from ..errors import NotAvailableError, Position, UserError
from ..units import HBARC3
from . import files

T_ZERO = 0.01
"""The temperature [GeV] of bdy-hrg0.dat / bdy-qgp0.dat and the low end of the hadronic grids ("T = 0")."""
NB_MIN = 1e-5
"""The grids' smallest baryon density [fm^-3] (the manual's)."""
NB0_MIN = 1e-3
"""The smallest baryon density of bdy-*0.dat [fm^-3] (the manual's)."""
E_MAX = 21.0
"""The top of the QGP grids [GeV/fm^3] (the manual's)."""
N_OUTER, N_INNER, N_BDY0 = 40, 32, 40
MU_STEP = 0.005
MU_REACH = {False: 1.4, True: 1.2}
"""How far in mu_B [GeV] the boundary is solved for 01 / 02 (as in hrgbag); kept while T_c falls."""
N_FRACTION = 0.9
STABL_T = (0.01, 0.17, 41)
STABL_MU = (0.0, 1.0, 41)
STABL_UT = (-20.0, 20.0, 41)
STABL_MT = (0.0, 40.0, 41)
TOL = 1e-13
"""Relative residual of every inversion."""
HADRON_NOISE = 1e-13
"""The relative precision of a hadron-gas state (mu_S to 1e-13 (|mu_S| + |mu_B|), P to 1e-14): residuals that
involve the hadron gas allow it on top of TOL."""
N_ABS = 1e-16
"""Absolute residual allowed in n_B [fm^-3] on top of TOL: the hadron gas's n_B is a difference of baryons and
antibaryons, ~1e-17 fm^-3 of round-off near mu_B = 0."""
COARSE = (32, 64)
"""The exact hadron gas on this (T, mu_B) grid gives the starting points of the 2-d inversions."""
MAX_ITER = 60

SUPPORTED = (0, 1, 2, 3)
UNSUPPORTED = {
    4: "ieos 04 (a massless pion gas) has one phase: SPheRIO's EOS files describe a QGP, a hadron gas and the "
       "phase boundary between them",
    7: "ieos 07 (the lattice EOS) is a crossover: it has no phase boundary or mixed phase for bdy-*.dat and "
       "mix-*.dat",
    8: "ieos 08 (the lattice EOS) is a crossover: it has no phase boundary or mixed phase for bdy-*.dat and "
       "mix-*.dat",
    99: "ieos 99 (a user EOS) gives its entropy representation only: the files need the two phases and their "
        "boundary",
}

_PI2 = math.pi**2
_A = 16 * _PI2 / 90 + 3 * 7 * _PI2 / 60  # P/T^4 of gluons and 3 massless quark flavours at mu = 0

Rec = dict[str, np.ndarray]
Tables = dict[str, tuple[np.ndarray, tuple[int, ...]]]


# ------------------------------------------------------------------------------------------------------------
# public API
# ------------------------------------------------------------------------------------------------------------


def check_supported(ieos: int) -> None:
    """NotAvailableError (exit 3) for an ieos whose files spherio does not write, with the reason."""
    if ieos in SUPPORTED:
        return
    reason = UNSUPPORTED.get(ieos, f"ieos {ieos:02d} has no EOS files")
    raise NotAvailableError(f"spherio eos build: {reason}; the files are written for ieos 00, 01, 02 and 03")


def tables(eos: object) -> Tables:
    """The 13 files of an EOS: file name -> (data (rows, columns), shape), in the order of ``files.SCHEMAS``.

    ieos 01 / 02 (:class:`.hrgbag.HRGBagEOS`), 03 / 00 (:class:`.bag.BagPionEOS`); other EOS are a
    :class:`NotAvailableError`. Layout and decisions: the module docstring.
    """
    from .bag import BagPionEOS
    from .hrgbag import HRGBagEOS

    if isinstance(eos, HRGBagEOS):
        out = _HRGBag(eos.bag14, eos.rhadron, eos.neutral).tables()
    elif isinstance(eos, BagPionEOS):
        out = _bag_tables(eos)
    else:
        check_supported(int(getattr(eos, "ieos", -1)))
        raise NotAvailableError(f"spherio eos build: no EOS files for {type(eos).__name__}")
    return {name: (np.asarray(out[name][0], dtype=float) + 0.0, out[name][1]) for name in files.SCHEMAS}  # no -0


def prepare_folder(folder: str | os.PathLike[str]) -> Path:
    """Create ``folder`` (and its parents) and check that a file can be written there; else a UserError."""
    from ..output.atomic import writable_folder

    where = Position(f"<-o {os.fspath(folder)}>")
    if not str(folder).strip():
        raise UserError(where, "the output folder name is empty", "-o FOLDER with a folder name")
    return writable_folder(folder, where, "-o FOLDER")


def build(eos: object, folder: str | os.PathLike[str]) -> list[Path]:
    """Write the 13 EOS files of ``eos`` into ``folder`` (created if needed); returns their paths.

    Only the 13 files are written (other files in the folder, such as a README, are left alone). A folder that
    cannot be written is a :class:`UserError` (exit 2), checked before the tables are computed.
    """
    out = prepare_folder(folder)
    data = tables(eos)
    try:
        return files.write_all(out, data)
    except OSError as exc:
        raise UserError(Position(f"<-o {out}>"), f"cannot write into '{out}': {exc.strerror or exc}",
                        "a folder you can write") from None


def loadeos(folder: str | os.PathLike[str]) -> dict[str, files.Table]:
    """loadeos() of SPheRIO: read the 13 EOS files of ``folder`` (``files.read_all``), file name -> Table.

    Other files in the folder are ignored. A missing or malformed file is a :class:`UserError` at its file, line
    and column.
    """
    return files.read_all(folder)


# ------------------------------------------------------------------------------------------------------------
# small helpers
# ------------------------------------------------------------------------------------------------------------


def _take(rec: Rec, idx: np.ndarray) -> Rec:
    return {k: v[idx] for k, v in rec.items()}


def _put(dst: Rec | None, src: Rec, idx: np.ndarray, n: int) -> Rec:
    if dst is None:
        dst = {k: np.zeros(n) for k in src}
    for k, v in src.items():
        dst[k][idx] = v
    return dst


def _rows(rec: Rec, cols: tuple[str, ...]) -> np.ndarray:
    return np.column_stack([np.broadcast_to(rec[c], rec["T"].shape).ravel() for c in cols])


def _xfs(nS: np.ndarray, nB: np.ndarray, limit: float) -> np.ndarray:
    """n_S / n_B, and its mu_B -> 0 limit where n_B = 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(nB != 0, nS / np.where(nB != 0, nB, 1.0), limit)


def _ln_sinh(nu: np.ndarray) -> np.ndarray:
    """ln sinh(nu) for nu > 0, without overflow."""
    return nu + np.log1p(-np.exp(-2 * nu)) - math.log(2.0)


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


# ------------------------------------------------------------------------------------------------------------
# ieos 01 / 02
# ------------------------------------------------------------------------------------------------------------


class _Warm:
    """The last states of an iteration, by point, to warm-start the hadron gas at the next trial point."""

    def __init__(self, n: int):
        self.n, self.rec = n, None

    def get(self, idx: np.ndarray) -> Rec | None:
        return None if self.rec is None else _take(self.rec, idx)

    def put(self, rec: Rec, idx: np.ndarray) -> None:
        self.rec = _put(self.rec, rec, idx, self.n)


class _HRGBag:
    """The exact phases of ieos 01 / 02, their boundary, and the tables (module docstring)."""

    def __init__(self, bag14: float, rhadron: float, neutral: bool):
        from ..hadrons.excluded import excluded_volume
        from ..hadrons.species import load_species
        from .qgp import BagQGP

        self.neutral = neutral
        self.v = float(excluded_volume(rhadron))
        self.quarks = BagQGP(bag14, nf=3)
        self.B = self.quarks.B
        self.k = 2.0 if neutral else 3.0  # flavours with mu_q = mu_B/3 (02: the s quark has mu_s = 0)
        tab = load_species()
        self.m_kaon = float(np.min(tab.mass[tab.hadron & (tab.stat == 1) & (tab.S != 0)]))

    # ---- the exact phases ----------------------------------------------------------------------------------
    def hadron(self, T: np.ndarray, mu: np.ndarray, warm: Rec | None = None, tol: np.ndarray | float = 0.0
               ) -> Rec:
        """The excluded-volume hadron gas at (T, mu_B), mu_S = 0 (01) or strangeness-neutral (02).

        The equations of ``ev_hrg`` / ``neutral_mu_s`` (:mod:`..hadrons.excluded`), solved as its ``_neutral``
        does: one ``hrg`` call a round gives a Newton step for P = P^id(T, mu - v P) and n_S at the trial mu_S,
        which is moved by the secant method (bracketed, bisection as the fallback). Two differences: the
        iteration starts from ``warm`` (the state at a nearby point: its mu_S, P and secant slope) where given,
        which takes 2-4 rounds instead of 8-35 (``hrg`` costs ~40 ms a call); and it also stops when the steps no
        longer shrink below 1e-12 P: near the onset of the nucleons' Fermi sea at low T (T = 0.012 GeV,
        mu_B = 0.939 GeV) the pressure of ``hrg`` has ~1.2e-14 of noise, where excluded.py's Newton (stopping at
        1e-14) never stops. The state is that of the last ``hrg`` call with P + dP (consistent with the Euler
        relation, as in ev_hrg); mu_S is converged to 1e-13 (|mu_S| + |mu_B|), |n_S| to ~1e-13 n_B. ``tol`` > 0
        stops at that relative step instead (for the early, far-off iterates of an outer iteration).
        """
        from scipy import special

        from ..hadrons.thermal import hrg

        T, mu = (np.ascontiguousarray(a, dtype=float).ravel().copy() for a in np.broadcast_arrays(T, mu))
        n, v = T.size, self.v
        tol_p = np.maximum(np.broadcast_to(np.asarray(tol, dtype=float), (n,)), 1e-14)
        tol_x = np.maximum(tol_p, 1e-13)
        neutral = self.neutral
        if warm is not None:
            x, P, slope = (np.array(warm[f], dtype=float) for f in ("muS", "P", "slope"))
        else:
            x = 0.25 * mu if neutral else np.zeros(n)  # the HRG's mu_S/mu_B is 0.2-0.33
            ideal = hrg(T, mu, x)
            lam = v * ideal.n
            with np.errstate(invalid="ignore", divide="ignore"):
                P = ideal.P * np.where(lam > 0, special.lambertw(lam).real / lam, 1.0)  # ev_hrg's start
            slope = np.full(n, np.nan)
        if not neutral:
            x[:] = 0.0
        x = np.where(mu == 0, 0.0, x)
        lo, hi = np.full(n, -np.inf), np.full(n, np.inf)
        xp, fp = np.full(n, np.nan), np.full(n, np.nan)
        dPp = np.full(n, np.inf)
        top = self.m_kaon  # |mu_S| < m_K: no kaon condensation
        out: Rec | None = None
        act = np.arange(n)
        for _ in range(4 * MAX_ITER):
            h = hrg(T[act], mu[act], x[act], mu0=-v * P[act])
            D = 1.0 + v * h.n
            dP = (h.P - P[act]) / D
            Pn = np.maximum(P[act] + dP, 0.0)
            xa = x[act]
            rel = np.abs(dP) / np.where(Pn > 0, Pn, 1.0)
            pconv = (rel <= tol_p[act]) | ((rel <= 1e-12) & (rel >= 0.5 * dPp[act]))
            if neutral:
                f = h.nS / D
                lo[act] = np.where(f < 0, np.maximum(lo[act], xa), lo[act])
                hi[act] = np.where(f > 0, np.minimum(hi[act], xa), hi[act])
                with np.errstate(divide="ignore", invalid="ignore"):
                    sec = (f - fp[act]) / (xa - xp[act])
                sl = np.where(np.isfinite(sec) & (sec > 0), sec, slope[act])
                with np.errstate(divide="ignore", invalid="ignore"):
                    nx = np.where(np.isfinite(sl) & (sl > 0), xa - f / sl, np.nan)
                probe = xa - np.sign(f) * 1e-3 * np.maximum(mu[act], T[act])  # no slope yet
                nx = np.where(np.isnan(nx), probe, nx)
                la, ha = lo[act], hi[act]
                inside = (nx > la) & (nx < ha)
                nx = np.where(np.isfinite(la) & np.isfinite(ha) & ~inside, 0.5 * (la + ha), nx)
                nx = np.clip(nx, 0.5 * (xa - top), 0.5 * (xa + top))
                nx = np.where((mu[act] == 0) | (f == 0), xa, nx)
                dx = np.abs(nx - xa)
                scale = np.abs(xa) + np.abs(mu[act])
                xconv = dx <= tol_x[act] * scale
                slope[act], xp[act], fp[act] = sl, xa, f
                Pn2 = np.maximum(Pn + f * (nx - xa), 0.0)  # dP/dmu_S = n_S
            else:
                nx, xconv, Pn2 = xa, np.ones(act.size, dtype=bool), Pn
            done = pconv & xconv
            dPp[act] = rel
            rec = dict(T=T[act], muB=mu[act], muS=xa, e=h.e / D, s=h.s / D, nB=h.nB / D, nS=h.nS / D, P=Pn,
                       denom=D, shift=-v * P[act], slope=slope[act])
            out = _put(out, rec, act, n)
            x[act], P[act] = np.where(done, xa, nx), np.where(done, P[act], Pn2)
            act = act[~done]
            if act.size == 0:
                assert out is not None
                zero = mu == 0  # n_B = n_S = 0 exactly there (the sums leave ~1e-17 of round-off)
                out["nB"], out["nS"] = np.where(zero, 0.0, out["nB"]), np.where(zero, 0.0, out["nS"])
                return out
        raise RuntimeError(f"eos tables: the hadron gas did not converge at T = {T[act[0]]} GeV, "
                           f"mu_B = {mu[act[0]]} GeV")

    def qgp(self, T: np.ndarray, mu: np.ndarray) -> Rec:
        T, mu = (np.ascontiguousarray(a, dtype=float).ravel() for a in np.broadcast_arrays(T, mu))
        mus = mu / 3 if self.neutral else np.zeros_like(T)
        q = self.quarks(T, mu, mus)
        return dict(T=T, muB=mu, muS=mus, e=q.e, s=q.s, nB=q.nB, nS=q.nS, P=q.P)

    # ---- the QGP in closed form ----------------------------------------------------------------------------
    def _x_bisect(self, g: Callable[[np.ndarray], np.ndarray], target: np.ndarray) -> np.ndarray:
        """x = mu_q/T with g(x) = target for an increasing g: bisection in ln x down to adjacent doubles."""
        lo, hi = np.full(target.shape, -40.0), np.full(target.shape, 12.0)
        for _ in range(120):
            m = 0.5 * (lo + hi)
            pos = g(np.exp(m)) > target
            lo, hi = np.where(pos, lo, m), np.where(pos, m, hi)
        return np.exp(0.5 * (lo + hi))

    def qgp_at(self, is_e: np.ndarray, q: np.ndarray, nB: np.ndarray) -> Rec:
        """The QGP at (e, n_B) where is_e, else at (s, n_B). With x = mu_q/T: n_B/s depends on x alone, and so
        does n_B^(4/3)/(P + B), where P + B = (e - B)/3."""
        k = self.k

        def g_e(x: np.ndarray) -> np.ndarray:
            return ((k / 3) * (x + x**3 / _PI2)) ** (4 / 3) / (_A + k * (x**2 / 2 + x**4 / (4 * _PI2)))

        def g_s(x: np.ndarray) -> np.ndarray:
            return (k / 3) * (x + x**3 / _PI2) / (4 * _A + k * x**2)

        p0 = (q - self.B) / 3 * HBARC3  # GeV^4, where is_e
        with np.errstate(invalid="ignore"):
            target = np.where(is_e, (nB * HBARC3) ** (4 / 3) / p0, nB / q)
        if np.any(is_e & ~(target < (k / (3 * _PI2)) ** (4 / 3) * 4 * _PI2 / k)):
            raise ValueError("eos tables: a QGP grid point lies below T = 0")
        x = self._x_bisect(lambda x: np.where(is_e, g_e(x), g_s(x)), target)
        with np.errstate(invalid="ignore"):
            Te = (p0 / (_A + k * (x**2 / 2 + x**4 / (4 * _PI2)))) ** 0.25
        Ts = (q * HBARC3 / (4 * _A + k * x**2)) ** (1 / 3)
        T = np.where(is_e, Te, Ts)
        return self.qgp(T, 3 * x * T)

    def qgp_at_T(self, T: float, nB: np.ndarray) -> Rec:
        """The QGP at temperature T with baryon density n_B: n_B = (k/3)(u T^2 + u^3/pi^2), u = mu_B/3."""
        c = 3 * nB * HBARC3 / self.k
        u = np.cbrt(_PI2 * c)  # T = 0: an upper bound; Newton decreases monotonically from it
        for _ in range(MAX_ITER):
            step = (u * T**2 + u**3 / _PI2 - c) / (T**2 + 3 * u**2 / _PI2)
            u = u - step
            if np.all(np.abs(step) <= 1e-16 * u):
                break
        return self.qgp(np.full(nB.shape, T), 3 * u)

    # ---- the phase boundary --------------------------------------------------------------------------------
    def _gibbs(self, mu: np.ndarray, T: np.ndarray, warm: Rec | None = None) -> tuple[Rec, Rec]:
        """Both phases on the boundary at mu_B: Newton's method on P_Q - P_H in T (dP/dT = s on each side)."""
        n = mu.size
        T = T.copy()
        act = np.arange(n)
        H: Rec | None = None
        Q: Rec | None = None
        last = np.full(n, np.inf)  # the last |step|/T
        for it in range(MAX_ITER):
            w = warm if it == 0 else _take(H, act)  # type: ignore[arg-type]
            far = float(np.max(last[act]))  # while T is still far off, the hadron gas need not be exact
            h = self.hadron(T[act], mu[act], w, tol=1e-3 * far if np.isfinite(far) and far > 1e-8 else 0.0)
            q = self.qgp(T[act], mu[act])
            H, Q = _put(H, h, act, n), _put(Q, q, act, n)
            step = (q["P"] - h["P"]) / (q["s"] - h["s"])
            rel = np.abs(step) / T[act]
            exact = not (np.isfinite(far) and far > 1e-8)
            conv = exact & ((rel <= 1e-15) | ((rel <= 1e-13) & (rel >= 0.5 * last[act])))
            last[act] = rel
            T[act[~conv]] -= step[~conv]
            act = act[~conv]
            if act.size == 0:
                assert H is not None and Q is not None
                return H, Q
        raise RuntimeError("eos tables: the phase boundary did not converge")

    def _boundary(self) -> None:
        mu = np.linspace(0.0, MU_REACH[self.neutral], round(MU_REACH[self.neutral] / MU_STEP) + 1)
        H, Q = self._gibbs(mu, 0.15 - 0.03 * mu)
        T = H["T"]
        rise = np.flatnonzero(np.diff(T) >= 0)
        last = int(rise[0]) if rise.size else mu.size - 1  # the T_c minimum
        keep = np.arange(last + 1)
        self.H, self.Q = _take(H, keep), _take(Q, keep)
        mu = mu[keep]
        self.mu_end = float(mu[-1])
        self.n_end = N_FRACTION * float(min(self.H["nB"][-1], self.Q["nB"][-1]))
        dT = -(self.Q["nB"] - self.H["nB"]) / (self.Q["s"] - self.H["s"])  # Clausius-Clapeyron
        self.T_spl = CubicHermiteSpline(mu, self.H["T"], dT)
        self.muS_spl, self.P_spl = CubicSpline(mu, self.H["muS"]), CubicSpline(mu, self.H["P"])
        self.spl = {f"{f}{side}": CubicSpline(mu, rec[f]) for side, rec in (("H", self.H), ("Q", self.Q))
                    for f in ("e", "s", "nB")}

    def gibbs(self, mu: np.ndarray, warm: Rec | None = None) -> tuple[Rec, Rec]:
        """Both phases on the exact boundary at mu_B (T from the nodes' Hermite spline, then Newton; the hadron
        gas warm-started from ``warm`` or else from the nodes' splines of its mu_S and P)."""
        if warm is None:
            near = np.clip(np.rint(mu / MU_STEP).astype(int), 0, self.H["T"].size - 1)
            warm = dict(muS=self.muS_spl(mu), P=self.P_spl(mu), slope=self.H["slope"][near])
        return self._gibbs(mu, self.T_spl(mu), warm)

    def on_boundary(self, side_h: np.ndarray, nB: np.ndarray) -> tuple[Rec, Rec]:
        """The boundary point where the hadron side (side_h) or the QGP side has baryon density n_B: (H, Q)."""
        spl_h, spl_q = self.spl["nBH"], self.spl["nBQ"]

        def n_spl(m: np.ndarray, d: int = 0) -> np.ndarray:
            return np.where(side_h, spl_h(m, d), spl_q(m, d))

        lo, hi = np.zeros_like(nB), np.full_like(nB, self.mu_end)
        for _ in range(64):  # a start on the nodes' splines
            m = 0.5 * (lo + hi)
            pos = n_spl(m) > nB
            lo, hi = np.where(pos, lo, m), np.where(pos, m, hi)
        mu0 = 0.5 * (lo + hi)
        warm = _Warm(nB.size)
        store: dict[str, Rec] = {}

        def fun(m: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, Rec]:
            h, q = self.gibbs(m, warm.get(idx))
            warm.put(h, idx)
            store["H"], store["Q"] = _put(store.get("H"), h, idx, nB.size), _put(store.get("Q"), q, idx, nB.size)
            return np.log(np.where(side_h[idx], h["nB"], q["nB"]) / nB[idx]), {}

        _secant(fun, mu0, n_spl(mu0, 1) / n_spl(mu0), np.zeros_like(nB), np.full_like(nB, self.mu_end),
                "the boundary point of a baryon density", TOL + HADRON_NOISE + N_ABS / nB)
        return store["H"], store["Q"]

    # ---- the hadron gas: coarse table and inversions -------------------------------------------------------
    def _coarse(self) -> None:
        """The exact hadron gas on COARSE points: T geometric from T_ZERO to T_c(0) x mu_B > 0 uniform up to a
        top that covers n_end at T_ZERO (the first row, a scan up to the boundary's reach + 0.2 GeV, finds it)."""
        nt, nm = COARSE
        T = np.geomspace(T_ZERO, float(self.H["T"][0]), nt)
        scan = np.linspace(0.0, MU_REACH[self.neutral] + 0.2, nm)[1:]
        first = self.hadron(np.full(scan.shape, T_ZERO), scan)
        ln0 = np.log(first["nB"])
        if ln0[-1] <= math.log(self.n_end):
            raise RuntimeError(f"eos tables: the hadron gas at T = {T_ZERO} GeV does not reach n_B = "
                               f"{self.n_end:.4g} fm^-3 below mu_B = {scan[-1]:.3g} GeV")
        top = min(float(scan[-1]), 1.02 * float(np.interp(math.log(self.n_end), ln0, scan)) + 0.01)
        MM = np.vstack([scan] + [np.linspace(0.0, top, nm)[1:]] * (nt - 1))
        TT = np.broadcast_to(T[:, None], MM.shape)
        rest = self.hadron(TT[1:].ravel(), MM[1:].ravel())
        allr = {f: np.concatenate([first[f], rest[f]]).reshape(MM.shape) for f in first}
        self.cx, self.cmu, self.crec = np.log(T), MM, allr
        self.cY = _ln_sinh(MM / TT)
        self.cL = {f: np.log(allr[f]) for f in ("nB", "e", "s")}
        if not np.all(np.diff(self.cL["nB"], axis=1) > 0):
            raise RuntimeError("eos tables: n_B of the hadron gas does not rise with mu_B on the coarse table")

    def _y_at(self, j: int, ln_n: np.ndarray) -> np.ndarray:
        """y = ln sinh(mu_B/T) at the coarse table's j-th temperature where ln n_B = ln_n (n_B ~ sinh(mu_B/T))."""
        LN, Y = self.cL["nB"][j], self.cY[j]
        y = np.interp(ln_n, LN, Y)
        below = ln_n < LN[0]
        return np.where(below, Y[0] + (ln_n - LN[0]), y)

    def hadron_at_T0(self, nB: np.ndarray) -> Rec:
        """The hadron gas at T = T_ZERO with baryon density n_B (the coarse table's first row brackets mu_B)."""
        ln_n = np.log(nB)
        LN = self.cL["nB"][0]
        k = np.clip(np.searchsorted(LN, ln_n) - 1, 0, LN.size - 2)
        lo, hi = self.cmu[0, k], self.cmu[0, k + 1]
        mu0 = np.clip(T_ZERO * np.arcsinh(np.exp(self._y_at(0, ln_n))), lo, hi)
        slope0 = (LN[k + 1] - LN[k]) / (hi - lo)
        warm = _Warm(nB.size)
        warm.put(_take(self.crec, (np.zeros_like(k), k)), np.arange(nB.size))

        def fun(m: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, Rec]:
            rec = self.hadron(np.full(m.shape, T_ZERO), m, warm.get(idx))
            warm.put(rec, idx)
            return np.log(rec["nB"]) - ln_n[idx], rec

        return _secant(fun, mu0, slope0, lo, hi, f"the hadron gas at T = {T_ZERO} GeV",
                       TOL + HADRON_NOISE + N_ABS / nB)[1]

    def hadron_at(self, is_e: np.ndarray, q: np.ndarray, nB: np.ndarray) -> Rec:
        """The hadron gas with e (where is_e) or s = q and baryon density n_B: Newton's method in (ln T, mu_B)
        on (ln q, ln n_B), from the coarse table, a finite-difference Jacobian, then Broyden's updates."""
        lq, ln_n = np.log(q), np.log(nB)
        n, nt = q.size, self.cx.size
        ys, ls = np.empty((n, nt)), np.empty((n, nt))
        for j in range(nt):
            ys[:, j] = self._y_at(j, ln_n)
            ls[:, j] = np.where(is_e, np.interp(ys[:, j], self.cY[j], self.cL["e"][j]),
                                np.interp(ys[:, j], self.cY[j], self.cL["s"][j]))
        j = np.clip(np.sum(ls < lq[:, None], axis=1) - 1, 0, nt - 2)
        i = np.arange(n)
        w = np.clip((lq - ls[i, j]) / (ls[i, j + 1] - ls[i, j]), 0.0, 1.0)
        x = self.cx[j] + w * (self.cx[j + 1] - self.cx[j])
        y = ys[i, j] + w * (ys[i, j + 1] - ys[i, j])
        z = np.column_stack([x, np.exp(x) * np.arcsinh(np.exp(y))])  # (ln T, mu_B)
        near = np.clip(np.sum(self.cmu[j] < z[:, 1:2], axis=1), 0, self.cmu.shape[1] - 1)
        warm = _Warm(n)
        warm.put(_take(self.crec, (j, near)), i)

        def resid(zz: np.ndarray, idx: np.ndarray, w: Rec | None, tol: np.ndarray | float = 0.0
                  ) -> tuple[np.ndarray, Rec]:
            rec = self.hadron(np.exp(zz[:, 0]), zz[:, 1], w, tol)
            val = np.where(is_e[idx], rec["e"], rec["s"])
            return np.column_stack([np.log(val) - lq[idx], np.log(rec["nB"]) - ln_n[idx]]), rec

        J = np.zeros((n, 2, 2))
        zp, Rp = np.zeros((n, 2)), np.zeros((n, 2))
        act = np.arange(n)
        out: Rec | None = None
        loose = np.zeros(n)  # the hadron gas's tolerance: 1e-2 of the last residual until close
        for it in range(MAX_ITER):
            strict = np.zeros(act.size) if it % 8 == 0 else loose[act]
            R, rec = resid(z[act], act, warm.get(act), strict)
            warm.put(rec, act)
            out = _put(out, rec, act, n)
            conv = ((np.abs(R[:, 0]) <= TOL + HADRON_NOISE) & (np.abs(R[:, 1]) <= TOL + HADRON_NOISE + N_ABS / nB[act])
                    & (strict == 0))  # only a state solved to the end counts
            if it % 8 == 0:  # a finite-difference Jacobian (then Broyden's updates)
                za = z[act]
                h = np.column_stack([np.full(act.size, 1e-7), 1e-7 * np.minimum(za[:, 1], np.exp(za[:, 0]))])
                zc = np.concatenate([za + h * [1, 0], za + h * [0, 1]])
                both = np.concatenate([act, act])
                Rc = resid(zc, both, _take(rec, np.concatenate([np.arange(act.size)] * 2)))[0]
                J[act, :, 0] = (Rc[: act.size] - R) / h[:, :1]
                J[act, :, 1] = (Rc[act.size:] - R) / h[:, 1:]
            else:
                dz, dR = z[act] - zp[act], R - Rp[act]
                u = dR - np.einsum("nij,nj->ni", J[act], dz)
                J[act] += u[:, :, None] * dz[:, None, :] / np.sum(dz * dz, axis=1)[:, None, None]
            zp[act], Rp[act] = z[act], R
            big = np.max(np.abs(R), axis=1)
            loose[act] = np.where(big > 1e-8, 1e-2 * big, 0.0)
            Ja = J[act]
            det = Ja[:, 0, 0] * Ja[:, 1, 1] - Ja[:, 0, 1] * Ja[:, 1, 0]
            dx = -(Ja[:, 1, 1] * R[:, 0] - Ja[:, 0, 1] * R[:, 1]) / det
            dm = -(Ja[:, 0, 0] * R[:, 1] - Ja[:, 1, 0] * R[:, 0]) / det
            za = z[act]
            mu_new = za[:, 1] + np.clip(dm, -0.1, 0.1)
            mu_new = np.where(mu_new > 0, mu_new, 0.5 * za[:, 1])
            z[act] = np.where(conv[:, None], za, np.column_stack([za[:, 0] + np.clip(dx, -0.3, 0.3), mu_new]))
            act = act[~conv]
            if act.size == 0:
                assert out is not None
                return out
        raise RuntimeError(f"eos tables: the hadron gas at (e or s, n_B) did not converge at {act.size} points")

    # ---- the mixed phase -----------------------------------------------------------------------------------
    def mixed_at(self, is_e: np.ndarray, q: np.ndarray, nB: np.ndarray, mu_h: np.ndarray, mu_q: np.ndarray
                 ) -> Rec:
        """The mixed phase with e (where is_e) or s = q and baryon density n_B, mu_B between mu_q (the QGP
        end, lambda = 1) and mu_h (the hadron end, lambda = 0)."""
        sp = self.spl

        def pick(m: np.ndarray, side: str, d: int = 0) -> np.ndarray:
            return np.where(is_e, sp[f"e{side}"](m, d), sp[f"s{side}"](m, d))

        def q_mix(m: np.ndarray, d: int = 0) -> np.ndarray:
            """q of the mixed phase at mu_B = m on the nodes' splines (d = 1: its derivative in mu_B)."""
            nh, nq, qh, qq = sp["nBH"](m), sp["nBQ"](m), pick(m, "H"), pick(m, "Q")
            lam = (nB - nh) / (nq - nh)
            if d == 0:
                return qh + lam * (qq - qh)
            nh1, nq1, qh1, qq1 = sp["nBH"](m, 1), sp["nBQ"](m, 1), pick(m, "H", 1), pick(m, "Q", 1)
            lam1 = (-nh1 - lam * (nq1 - nh1)) / (nq - nh)
            return qh1 + lam1 * (qq - qh) + lam * (qq1 - qh1)

        lo, hi = mu_q.copy(), mu_h.copy()  # q_mix falls from q_Q(mu_q) to q_H(mu_h)
        for _ in range(64):  # a start on the nodes' splines
            m = 0.5 * (lo + hi)
            big = q_mix(m) > q
            lo, hi = np.where(big, m, lo), np.where(big, hi, m)
        mu0 = 0.5 * (lo + hi)
        slope0 = -q_mix(mu0, 1) / q
        # lambda carries the noise of n_H, amplified by 1/(n_Q - n_H): that much more residual is allowed
        gap = np.abs(pick(mu0, "Q") - pick(mu0, "H")) / q
        noise = HADRON_NOISE * sp["nBH"](mu0) + N_ABS
        tol = TOL + HADRON_NOISE + gap * noise / np.abs(sp["nBQ"](mu0) - sp["nBH"](mu0))
        warm = _Warm(q.size)
        store: dict[str, Rec] = {}

        def fun(m: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, Rec]:
            h, qq = self.gibbs(m, warm.get(idx))
            warm.put(h, idx)
            store["H"], store["Q"] = _put(store.get("H"), h, idx, q.size), _put(store.get("Q"), qq, idx, q.size)
            lam = (nB[idx] - h["nB"]) / (qq["nB"] - h["nB"])
            hv, qv = np.where(is_e[idx], h["e"], h["s"]), np.where(is_e[idx], qq["e"], qq["s"])
            return (q[idx] - (hv + lam * (qv - hv))) / q[idx], {"lam": lam}

        _, got = _secant(fun, mu0, slope0, mu_q, mu_h, "the mixed phase", tol)
        lam, h, qq = got["lam"], store["H"], store["Q"]
        mix = {f: lam * qq[f] + (1 - lam) * h[f] for f in ("e", "s", "nB", "muS")}
        return dict(T=h["T"], muB=h["muB"], muS=mix["muS"], e=mix["e"], s=mix["s"], nB=mix["nB"], P=h["P"], lam=lam)

    # ---- the files -----------------------------------------------------------------------------------------
    def tables(self) -> Tables:
        self._boundary()
        self._coarse()
        out: Tables = self._bdy()
        nb = np.geomspace(NB_MIN, self.n_end, N_OUTER)
        nb0 = np.geomspace(NB0_MIN, self.n_end, N_BDY0)
        cold = self.hadron_at_T0(np.concatenate([nb, nb0]))
        low, cold0 = _take(cold, np.arange(N_OUTER)), _take(cold, np.arange(N_OUTER, N_OUTER + N_BDY0))
        cols0 = ("T", "muB", "muS", "e", "s", "nB", "P")
        cold0["nB"] = nb0
        out["bdy-hrg0.dat"] = (_rows(cold0, cols0), (N_BDY0,))
        q0 = self.qgp_at_T(T_ZERO, nb0)
        q0["nB"] = nb0
        out["bdy-qgp0.dat"] = (_rows(q0, cols0), (N_BDY0,))
        H, Q = self.on_boundary(np.repeat([True, False], N_OUTER), np.concatenate([nb, nb]))
        hb, qb = _take(H, np.arange(N_OUTER)), _take(Q, np.arange(N_OUTER, 2 * N_OUTER))
        e_top = np.full(N_OUTER, E_MAX)
        s_top = self.qgp_at(np.ones(N_OUTER, dtype=bool), e_top, nb)["s"]
        t = np.linspace(0.0, 1.0, N_INNER)
        grids = {}  # (phase, which) -> the inner variable, (N_OUTER, N_INNER)
        for which in ("e", "s"):
            top = e_top if which == "e" else s_top
            for phase, lo, hi in (("q", qb[which], top), ("r", low[which], hb[which]), ("m", hb[which], qb[which])):
                g = lo[:, None] + (hi - lo)[:, None] * t if phase == "m" else \
                    np.exp(np.log(lo)[:, None] + np.log(hi / lo)[:, None] * t)
                g[:, 0], g[:, -1] = lo, hi
                grids[phase, which] = g
        ends = {"q": (qb, None), "r": (low, hb), "m": (hb, qb)}
        for phase in ("q", "r", "m"):
            inner = slice(1, None) if phase == "q" else slice(1, -1)
            m = N_INNER - (1 if phase == "q" else 2)
            q = np.concatenate([grids[phase, "e"][:, inner].ravel(), grids[phase, "s"][:, inner].ravel()])
            is_e = np.repeat([True, False], N_OUTER * m)
            n = np.tile(np.repeat(nb, m), 2)
            if phase == "q":
                st = self.qgp_at(is_e, q, n)
            elif phase == "r":
                st = self.hadron_at(is_e, q, n)
            else:
                rows = np.tile(np.repeat(np.arange(N_OUTER), m), 2)
                st = self.mixed_at(is_e, q, n, hb["muB"][rows], qb["muB"][rows])
            first, last = ends[phase]
            for k, which in enumerate(("e", "s")):
                part = _take(st, np.arange(k * N_OUTER * m, (k + 1) * N_OUTER * m))
                name = f"mix-{'ee' if which == 'e' else 'tp'}.dat" if phase == "m" else f"eos-{which}{phase}.dat"
                out[name] = self._grid(which, nb, grids[phase, which], part, inner, first, last, phase == "m")
        out.update(self._stabl())
        return {name: out[name] for name in files.SCHEMAS}

    @staticmethod
    def _grid(which: str, nb: np.ndarray, grid: np.ndarray, st: Rec, inner: slice, first: Rec, last: Rec | None,
              mixed: bool) -> tuple[np.ndarray, tuple[int, int]]:
        """One 2-d file from the solved interior points and the rows' end states."""
        fields = ("T", "muB", "muS", "e", "s", "P") + (("lam",) if mixed else ())
        full = {}
        for f in fields:
            a = np.zeros(grid.shape)
            a[:, inner] = st[f].reshape(grid.shape[0], -1)
            a[:, 0] = np.zeros(grid.shape[0]) if f == "lam" else first[f]
            if last is not None:
                a[:, -1] = np.ones(grid.shape[0]) if f == "lam" else last[f]
            full[f] = a
        full[which] = grid
        full["nB"] = np.broadcast_to(nb[:, None], grid.shape)
        cols = ("e", "s", "nB", "P", "T", "muB", "muS") + (("lam",) if mixed else ())
        return np.column_stack([full[c].ravel() for c in cols]), grid.shape

    def _bdy(self) -> Tables:
        H, Q = self.H, self.Q
        order = np.arange(H["T"].size)[::-1]  # increasing T
        H, Q = _take(H, order), _take(Q, order)
        lim_q, lim_h = (0.0, 0.0) if self.neutral else (-1.0, self._xfs_hadron_limit(float(H["T"][-1])))
        side = {}
        for tag, rec, lim in (("qgp", Q, lim_q), ("hrg", H, lim_h)):
            side[tag] = [rec["e"], rec["s"], rec["nB"], rec["nS"], _xfs(rec["nS"], rec["nB"], lim), rec["P"]]
        both = np.column_stack(side["qgp"] + side["hrg"])
        out = {}
        for name, mus in (("bdy-qgp.dat", Q["muS"]), ("bdy-hrg.dat", H["muS"])):
            out[name] = (np.column_stack([H["T"], H["muB"], mus, both]), (H["T"].size,))
        return out

    def _xfs_hadron_limit(self, T: float) -> float:
        """lim n_S/n_B at mu_B -> 0 of the hadron gas with mu_S = 0: Richardson on mu_B = h, 2h."""
        h = self.hadron(np.full(2, T), np.array([1e-4, 2e-4]))
        r = h["nS"] / h["nB"]
        return float((4 * r[0] - r[1]) / 3)

    def _stabl(self) -> Tables:
        T, mu = np.linspace(*STABL_T[:2], STABL_T[2]), np.linspace(*STABL_MU[:2], STABL_MU[2])
        TT, MM = np.meshgrid(T, mu, indexing="ij")
        h = self.hadron(TT.ravel(), MM.ravel())
        t, m = TT.ravel(), MM.ravel()
        return {"stabl1.dat": (np.column_stack([t, m, (m + h["shift"]) / t, (-m + h["shift"]) / t, h["denom"]]),
                               TT.shape),
                "stabl2.dat": _stabl2(),
                "stabl3.dat": (np.column_stack([t, m, h["P"]]), TT.shape)}


def _stabl2() -> tuple[np.ndarray, tuple[int, int]]:
    """n/T^3 of one Fermi species of unit degeneracy on (mu/T, m/T) (module docstring)."""
    from ..hadrons.thermal import FERMI, ideal_gas

    ut, mt = np.linspace(*STABL_UT[:2], STABL_UT[2]), np.linspace(*STABL_MT[:2], STABL_MT[2])
    x = np.empty((ut.size, mt.size))
    for j, m in enumerate(mt):
        x[:, j] = ideal_gas(float(m), 1.0, FERMI, 1.0, ut).n * HBARC3  # T = 1 GeV: n [fm^-3] (hbar c)^3 = n/T^3
    U, M = np.meshgrid(ut, mt, indexing="ij")
    return np.column_stack([U.ravel(), M.ravel(), x.ravel()]), U.shape


# ------------------------------------------------------------------------------------------------------------
# ieos 03 / 00
# ------------------------------------------------------------------------------------------------------------


def _bag_tables(eos: object) -> Tables:
    """Bag QGP + massless pions at mu_B = 0 in closed form (module docstring)."""
    aH, aQ, B, Tc = (float(getattr(eos, f)) for f in ("aH", "aQ", "B", "Tc"))
    Pc = aH * Tc**4
    z = np.zeros(1)

    def phase(a: float, bag: float, T: np.ndarray) -> Rec:
        T = np.asarray(T, dtype=float)
        zz = np.zeros(T.shape)
        return dict(T=T, muB=zz, muS=zz, e=3 * a * T**4 + bag, s=4 * a * T**3, nB=zz, nS=zz, P=a * T**4 - bag)

    hc, qc = phase(aH, 0.0, np.array([Tc])), phase(aQ, B, np.array([Tc]))
    out: Tables = {}
    sides = [hc["e"], hc["s"], z, z, z, hc["P"]]
    qside = [qc["e"], qc["s"], z, z, z, qc["P"]]
    for name in ("bdy-qgp.dat", "bdy-hrg.dat"):
        out[name] = (np.column_stack([np.array([Tc]), z, z, *qside, *sides]), (1,))
    cols0 = ("T", "muB", "muS", "e", "s", "nB", "P")
    out["bdy-hrg0.dat"] = (_rows(phase(aH, 0.0, np.array([T_ZERO])), cols0), (1,))
    out["bdy-qgp0.dat"] = (_rows(phase(aQ, B, np.array([T_ZERO])), cols0), (1,))
    t = np.linspace(0.0, 1.0, N_INNER)
    cols = ("e", "s", "nB", "P", "T", "muB", "muS")

    def geo(lo: float, hi: float) -> np.ndarray:
        g = np.exp(math.log(lo) + math.log(hi / lo) * t)
        g[0], g[-1] = lo, hi
        return g

    h0 = phase(aH, 0.0, np.array([T_ZERO]))
    e_top = E_MAX
    s_top = float(4 * aQ * ((E_MAX - B) / (3 * aQ)) ** 0.75)
    for which, lo_q, top, lo_r, hi_r in (("e", float(qc["e"][0]), e_top, float(h0["e"][0]), float(hc["e"][0])),
                                         ("s", float(qc["s"][0]), s_top, float(h0["s"][0]), float(hc["s"][0]))):
        for tag, a, bag, lo, hi in (("q", aQ, B, lo_q, top), ("r", aH, 0.0, lo_r, hi_r)):
            g = geo(lo, hi)
            T = ((g - bag) / (3 * a)) ** 0.25 if which == "e" else (g / (4 * a)) ** (1 / 3)
            st = phase(a, bag, T)
            st[which] = g
            out[f"eos-{which}{tag}.dat"] = (_rows(st, cols), (1, N_INNER))
    for which, name in (("e", "mix-ee.dat"), ("s", "mix-tp.dat")):
        lo, hi = float(hc[which][0]), float(qc[which][0])
        g = lo + (hi - lo) * t
        g[0], g[-1] = lo, hi
        lam = (g - lo) / (hi - lo)
        e = g if which == "e" else Tc * g - Pc
        s = g if which == "s" else (g + Pc) / Tc
        zz = np.zeros(N_INNER)
        out[name] = (np.column_stack([e, s, zz, np.full(N_INNER, Pc), np.full(N_INNER, Tc), zz, zz, lam]),
                     (1, N_INNER))
    T = np.linspace(*STABL_T[:2], STABL_T[2])
    zt = np.zeros(T.size)
    out["stabl1.dat"] = (np.column_stack([T, zt, zt, zt, np.ones(T.size)]), (T.size, 1))
    out["stabl3.dat"] = (np.column_stack([T, zt, aH * T**4]), (T.size, 1))
    out["stabl2.dat"] = _stabl2()
    return out


__all__ = ["SUPPORTED", "UNSUPPORTED", "build", "check_supported", "loadeos", "prepare_folder", "tables"]
