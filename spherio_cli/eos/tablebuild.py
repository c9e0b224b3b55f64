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

The hadron gas is solved in :mod:`.tablebuild_hrgbag` (:meth:`_HRGBag.hadron`) rather than by calling ``ev_hrg`` /
``neutral_mu_s``, with the same equations and method (one ``hrg`` call a round: a Newton step for P, a secant step
for mu_S), for two reasons: a warm start from a nearby state (2-4 rounds instead of 8-35; ``hrg`` costs ~40 ms a
call, which made the build take minutes), and a stop at the noise: near the onset of the nucleons' Fermi sea at low
T (T = 0.012 GeV, mu_B = 0.939 GeV) ``hrg``'s pressure has ~1.2e-14 of noise and excluded.py's iterations, which
stop at a step of 1e-14, never stop (RuntimeError). A state is converged to 1e-14 in P and 1e-13 (|mu_S| + |mu_B|)
in mu_S (|n_S| ~ 1e-13 n_B), i.e. to ``HADRON_NOISE`` = 1e-13 relative; ``tests/physics/test_eos_build.py`` checks
the files against ``thermal.hrg`` directly.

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

The code: this module (the entry points, :data:`SUPPORTED`, :data:`UNSUPPORTED`, and ieos 03 / 00),
:mod:`.tablebuild_hrgbag` (ieos 01 / 02: :class:`_HRGBag`, with MU_STEP, MU_REACH, N_FRACTION, HADRON_NOISE, N_ABS
and COARSE) and :mod:`.tablebuild_common` (the files' grids T_ZERO, NB_MIN, NB0_MIN, E_MAX, N_OUTER, N_INNER,
N_BDY0, STABL_T, STABL_MU, STABL_UT, STABL_MT, the tolerances TOL and MAX_ITER, the helpers both use, stabl2.dat).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ..errors import NotAvailableError, Position, UserError
from . import files
from .tablebuild_common import E_MAX, N_INNER, STABL_T, T_ZERO, Rec, Tables, _rows, _stabl2
from .tablebuild_hrgbag import _HRGBag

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
