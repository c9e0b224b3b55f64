"""Hadron resonance gas with the excluded-volume ("finite volume") correction of SPheRIO's ieos 01 / 02.

Thermodynamically consistent excluded volume (Rischke, Gorenstein, Stoecker, Greiner, Z. Phys. C 51 (1991) 485;
used in SPheRIO as Eqs. (28)-(29) of Hama, Kodama, Socolowski, Braz. J. Phys. 35 (2005) 24, whose text was not at
hand: what is implemented is written out here). Every hadron has the same excluded volume v [fm^3]; with
mu_i = B_i muB + S_i muS (no muQ) and mu~_i = mu_i - v P::

    P(T, mu) = sum_i P_i^id(T, mu~_i)                                     (a fixed-point equation for P)
    n_i = n_i^id(T, mu~_i)/D,   s = s^id/D,   e = e^id/D,   D = 1 + v n^id,   n^id = sum_i n_i^id(T, mu~_i)

(s^id, e^id: the ideal sums at mu~). These follow from the first line alone: d/dmu_j of it gives
dP/dmu_j (1 + v n^id) = n_j^id, d/dT gives s (1 + v n^id) = s^id, and e = T s - P + sum_i mu_i n_i = e^id/D
(using P = P^id(mu~)). D is the "denom" of SPheRIO's stabl tables; mu~ is :func:`.thermal.hrg` with mu0 = -v P.

The fixed point is solved by Newton's method on F(P) = P - P^id(T, mu; mu0 = -v P), F'(P) = 1 + v n^id(mu~) >= 1.
F is increasing and concave (P^id is convex in mu0: d^2 P^id/dmu0^2 = sum_i chi_i > 0), so a Newton iterate lies
at or below the root, and then increases monotonically to it; iterates are clamped at P >= 0 (F(0) < 0). The start
is the Boltzmann solution with the slope of the gas: for P^id(mu0) = P^id e^(mu0 n^id/P^id) (exact for Boltzmann,
n = P/T), P = P^id e^(-v P n^id/P^id) has the root P0 = P^id W(v n^id)/(v n^id), W the Lambert W function (the
start is off by at most ~2e-2 relative, from Bose/Fermi statistics). Newton stops at the first step |dP| <= TOL_P P
(TOL_P = 1e-14), which is taken; 2-4 steps (rarely 5-6) including that last one, for T = 0.05-0.4 GeV, muB = 0-1.2
GeV, r = 0.3-0.8 fm. The densities are those of the evaluation before the last step, consistent with P to TOL_P;
the error of P is quadratic in the last step, i.e. round-off (measured: |P - P^id(mu - vP)| <= 6e-15 P on that
range). Each step costs one :func:`.thermal.hrg` call on the unconverged points, plus one for the start: about 4
hrg calls in all. v = 0 skips the iteration and gives hrg exactly.

Bose condensation: mu~_i < m_i is needed for every boson. Non-strange mesons have mu~ = -v P < 0 and never condense;
strange mesons have mu~ = +-muS - v P and condense for |muS| >= m_K + v P (kaons, 0.494 GeV); baryons are fermions.
The iteration starts from the ideal gas at (T, mu), so points with B_i muB + S_i muS >= m_i for some boson are
refused (ValueError naming T, muB, muS) even where the shift -v P would bring them below m_i.

Strangeness neutrality (ieos 02): :func:`neutral_mu_s` finds muS with nS = 0. nS is strictly increasing in muS:
with chi_i = dn_i^id/dmu_i > 0 (a susceptibility, > 0 for every ideal gas) and dmu~_i/dmuS = S_i - v nS,
d nS/d muS = sum_i chi_i (S_i - v nS)^2 / (1 + v n^id) > 0 (only squares: it can vanish for no v). So the root is
unique; it is found by a vectorised safeguarded secant method (bracket and bisection fallback, :func:`_neutral`)
iterated together with the Newton steps for P, one hrg call per round: 6-9 calls for T = 0.08-0.25 GeV, muB <= 0.8
GeV (rarely up to ~35), |nS| <= 4e-13 nB. muB = 0 gives muS = 0 exactly (the table is charge-conjugation symmetric).
Where the neutral muS would reach the kaon condensation limit (T >~ 0.3 GeV with muB >~ 1 GeV) it is a ValueError.

Shapes and units: T > 0, muB, muS [GeV] and v [fm^3] broadcast together; results have the broadcast shape; P, e
[GeV/fm^3], s, n, nB, nS [fm^-3], denom dimensionless, mu_shift [GeV].
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from scipy import special

from .species import SpeciesTable, load_species
from .thermal import HRGThermo, hrg

TOL_P = 1e-14
"""Newton on P stops when the step is below TOL_P P (relative)."""
N_ITER_P = 50
TOL_MUS = 1e-14
"""The secant on muS stops when the step is below TOL_MUS (|muS| + |muB|) [GeV], or nS is exactly 0."""
N_ITER_MUS = 100
MUS_GUESS = 0.25
"""First trial muS/muB of the neutrality search (the HRG value is 0.2-0.33 for T = 0.05-0.4 GeV)."""


class EVThermo(NamedTuple):
    """Excluded-volume hadron gas: P, e [GeV/fm^3]; s, nB, nS, n (all hadrons) [fm^-3]; denom = 1 + v n^id;
    mu_shift = -v P [GeV] (the mu0 of :func:`.thermal.hrg`). Each of the broadcast shape of the inputs."""

    P: np.ndarray
    e: np.ndarray
    s: np.ndarray
    nB: np.ndarray
    nS: np.ndarray
    n: np.ndarray
    denom: np.ndarray
    mu_shift: np.ndarray


def excluded_volume(r: ArrayLike) -> np.ndarray:
    """Excluded volume v = 16 pi r^3/3 [fm^3] of a hadron of hard-sphere radius r [fm].

    The van der Waals convention: two spheres of radius r cannot approach closer than 2r, so a pair excludes the
    sphere of radius 2r, 32 pi r^3/3, half of it per particle: v = 4 (4 pi r^3/3), four times a hadron's own volume.
    """
    r = np.asarray(r, dtype=float)
    return 16.0 * np.pi * r**3 / 3.0


# ---------------------------------------------------------------------------------------------------------------
# helpers on flat arrays


def _bosons(tab: SpeciesTable) -> list[tuple[int, int, float]]:
    """(B, S, lightest mass) of the hadron bosons carrying B or S (condensation limits mu~_i < m_i)."""
    sel = tab.hadron & (tab.stat == 1)
    out: dict[tuple[int, int], float] = {}
    for b, s, m in zip(tab.B[sel], tab.S[sel], tab.mass[sel], strict=True):
        key = (int(b), int(s))
        if key != (0, 0):
            out[key] = min(out.get(key, np.inf), float(m))
    return [(b, s, m) for (b, s), m in sorted(out.items())]


def _check_bose(bosons: list[tuple[int, int, float]], T: np.ndarray, muB: np.ndarray, muS: np.ndarray,
                mu0: np.ndarray | float) -> None:
    for b, s, m in bosons:
        bad = b * muB + s * muS + mu0 >= m
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            raise ValueError(f"Bose condensation in the excluded-volume hadron gas at T = {T[i]} GeV, muB = "
                             f"{muB[i]} GeV, muS = {muS[i]} GeV: a boson with B = {b}, S = {s}, m = {m} GeV has "
                             f"B muB + S muS - v P >= m")


def _solve(T: np.ndarray, muB: np.ndarray, muS: np.ndarray, v: np.ndarray, tab: SpeciesTable,
           bosons: list[tuple[int, int, float]], P0: np.ndarray | None = None, widths: bool = False
           ) -> tuple[np.ndarray, HRGThermo, np.ndarray]:
    """Newton for P = P^id(T, mu - v P) at flat points; returns P, the ideal sums at mu~ and the step counts.

    Without P0 the start is the Lambert-W solution (module docstring); the ideal gas at mu0 = 0 is then computed
    once, and is the answer where v = 0. With P0 (a warm start, >= 0) that call is skipped.
    """
    npt = T.size
    iters = np.zeros(npt, dtype=np.int64)
    if P0 is None:
        _check_bose(bosons, T, muB, muS, 0.0)
        ideal = hrg(T, muB, muS, table=tab, widths=widths)
        x = v * ideal.n
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(x > 0, special.lambertw(x).real / x, 1.0)
        P = ideal.P * ratio
        th = np.array(ideal)
        active = v > 0
    else:
        P = np.maximum(np.asarray(P0, dtype=float).copy(), 0.0)
        th = np.empty((len(HRGThermo._fields), npt))
        active = np.ones(npt, dtype=bool)
    for _ in range(N_ITER_P):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        mu0 = -v[idx] * P[idx]
        _check_bose(bosons, T[idx], muB[idx], muS[idx], mu0)
        h = hrg(T[idx], muB[idx], muS[idx], table=tab, mu0=mu0, widths=widths)
        th[:, idx] = np.array(h)
        step = (h.P - P[idx]) / (1.0 + v[idx] * h.n)  # -F/F'
        Pn = np.where(v[idx] > 0, np.maximum(P[idx] + step, 0.0), h.P)  # v = 0: hrg exactly
        P[idx] = Pn
        iters[idx] += 1
        # The ideal sums are those at the P before this step: stopping on a small step (not on a predicted small
        # error) keeps them consistent with the returned P to TOL_P.
        active[idx[np.abs(step) <= TOL_P * Pn]] = False
    else:
        if active.any():
            i = int(np.flatnonzero(active)[0])
            raise RuntimeError(f"excluded-volume pressure did not converge in {N_ITER_P} Newton steps at "
                               f"T = {T[i]} GeV, muB = {muB[i]} GeV, muS = {muS[i]} GeV, v = {v[i]} fm^3")
    return P, HRGThermo(*th), iters


def _state(P: np.ndarray, th: HRGThermo, v: np.ndarray) -> EVThermo:
    D = 1.0 + v * th.n
    return EVThermo(P, th.e / D, th.s / D, th.nB / D, th.nS / D, th.n / D, D, -v * P)


def _flat(T: ArrayLike, muB: ArrayLike, muS: ArrayLike, v: ArrayLike) -> tuple[tuple[int, ...], list[np.ndarray]]:
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (T, muB, muS, v)))
    vf = arrays[3]
    if not np.all(np.isfinite(vf) & (vf >= 0)):
        raise ValueError("excluded volume v must be finite and >= 0 [fm^3]")
    if not np.all(np.isfinite(arrays[0]) & (arrays[0] > 0)):
        raise ValueError("temperature must be finite and > 0 [GeV]")
    if not np.all(np.isfinite(arrays[1]) & np.isfinite(arrays[2])):
        raise ValueError("chemical potentials must be finite [GeV]")
    return arrays[0].shape, [a.ravel().copy() for a in arrays]


# ---------------------------------------------------------------------------------------------------------------
# public API


def ev_hrg(T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0, *, v: ArrayLike,
           table: SpeciesTable | None = None, widths: bool = False, P0: ArrayLike | None = None) -> EVThermo:
    """Excluded-volume hadron resonance gas (module docstring): P = sum_i P_i^id(T, mu_i - v P), densities / denom.

    T > 0, muB, muS [GeV] and v >= 0 [fm^3] (see :func:`excluded_volume`) broadcast together; ``table`` defaults to
    :func:`.species.load_species`; ``widths``: the resonances averaged over their Breit-Wigner masses
    (:func:`.thermal.hrg`); ``P0`` [GeV/fm^3]: the pressure's Newton starts there (a nearby solution, e.g. the
    last iterate of an outer search) instead of at the Lambert-W start. Returns :class:`EVThermo`. v = 0 gives
    :func:`.thermal.hrg` exactly (muQ = 0). ValueError where a boson would condense (strange mesons at
    |muS| >= m_K).
    """
    tab = load_species() if table is None else table
    shape, (Tf, mB, mS, vf) = _flat(T, muB, muS, v)
    warm = None if P0 is None else np.broadcast_to(np.asarray(P0, dtype=float), shape).ravel()
    P, th, _ = _solve(Tf, mB, mS, vf, tab, _bosons(tab), warm, widths)
    return EVThermo(*(a.reshape(shape) for a in _state(P, th, vf)))


def _neutral(T: np.ndarray, muB: np.ndarray, v: np.ndarray, tab: SpeciesTable, widths: bool = False,
             guess: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """muS with nS = 0 at flat points; returns muS, P there and the hrg calls per point. ``guess``: the second
    iterate (the first is muS = 0), default MUS_GUESS muB.

    One hrg call per round k at (x_k, P_k) gives a Newton step for P (as in :func:`_solve`) and
    f_k = nS^id/(1 + v n^id), the net strangeness at x_k (exact once P has converged, which it does quadratically).
    f is strictly increasing in x = muS. Keep the last two iterates and, once found, a bracket lo < root < hi
    (f(lo) < 0 < f(hi)). The secant point is taken where it falls strictly inside the bracket, else the bisection;
    before a bracket is known, the secant extrapolation is limited to 4 times the last step (and to the condensation
    limit of the strange mesons), towards the sign change. P_{k+1} = P_k + dP + f_k (x_{k+1} - x_k) (dP/dmuS = nS).
    Stop when the P step is below TOL_P P and the muS step below TOL_MUS (|muS| + |muB|).
    """
    bosons = _bosons(tab)
    npt = T.size
    muS = np.zeros(npt)
    P = np.zeros(npt)
    calls = np.zeros(npt, dtype=np.int64)
    # the Bose limits on muS: B muB + S muS < m for every strange boson (mesons: |muS| < m_K)
    up = np.full(npt, np.inf)
    dn = np.full(npt, -np.inf)
    for b, s, m in bosons:
        if s > 0:
            up = np.minimum(up, (m - b * muB) / s)
        elif s < 0:
            dn = np.maximum(dn, (m - b * muB) / s)
    todo = np.flatnonzero(muB != 0)  # muB = 0: muS = 0 exactly (charge-conjugation symmetry)
    if todo.size == 0:
        return muS, P, calls
    Tt, mBt, vt, upt, dnt = T[todo], muB[todo], v[todo], up[todo], dn[todo]
    m = todo.size
    # round 0 at x = 0: the ideal gas, P from the Lambert-W start of _solve
    _check_bose(bosons, Tt, mBt, np.zeros(m), 0.0)
    h = hrg(Tt, mBt, 0.0, table=tab, widths=widths)
    x_ = vt * h.n
    with np.errstate(invalid="ignore", divide="ignore"):
        Pk = h.P * np.where(x_ > 0, special.lambertw(x_).real / x_, 1.0)
    xa = np.zeros(m)
    fa = h.nS / (1.0 + x_)
    xb = np.clip(MUS_GUESS * mBt if guess is None else guess[todo], 0.5 * dnt, 0.5 * upt)
    Pk = np.maximum(Pk + fa * xb, 0.0)
    lo = np.where(fa < 0, xa, -np.inf)
    hi = np.where(fa > 0, xa, np.inf)
    cnt = np.ones(m, dtype=np.int64)
    active = fa != 0
    xb[~active] = 0.0
    first = np.ones(m, dtype=bool)
    for _ in range(N_ITER_MUS):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        cnt[idx] += 1
        b, Pi, vi = xb[idx], Pk[idx], vt[idx]
        mu0 = -vi * Pi
        _check_bose(bosons, Tt[idx], mBt[idx], b, mu0)
        h = hrg(Tt[idx], mBt[idx], b, table=tab, mu0=mu0, widths=widths)
        D = 1.0 + vi * h.n
        dP = np.where(vi > 0, (h.P - Pi) / D, h.P - Pi)
        fn = h.nS / D
        a, fa_ = xa[idx], fa[idx]
        lo_i = np.where((fn < 0) & (b > lo[idx]), b, lo[idx])
        hi_i = np.where((fn > 0) & (b < hi[idx]), b, hi[idx])
        lo[idx], hi[idx] = lo_i, hi_i
        with np.errstate(divide="ignore", invalid="ignore"):
            sec = b - fn * (b - a) / (fn - fa_)
        bracketed = np.isfinite(lo_i) & np.isfinite(hi_i)
        inside = np.isfinite(sec) & (sec > lo_i) & (sec < hi_i)
        # no bracket yet: move towards the sign change, at most 4 times the last step, short of the Bose limit
        d = np.abs(b - a) * 4.0 + 1e-3 * np.abs(mBt[idx])
        towards = np.where(fn < 0, 1.0, -1.0)
        ok_dir = np.isfinite(sec) & ((sec - b) * towards > 0)
        ext = np.where(ok_dir, b + towards * np.minimum(np.abs(sec - b), d), b + towards * d)
        ext = np.where(towards > 0, np.minimum(ext, 0.5 * (b + upt[idx])), np.maximum(ext, 0.5 * (b + dnt[idx])))
        # a secant step below the tolerance is taken as is (at the noise floor it may fall just outside the bracket)
        tol = TOL_MUS * (np.abs(b) + np.abs(mBt[idx]))
        conv = np.isfinite(sec) & (np.abs(sec - b) <= tol)
        xn = np.where(conv, sec, np.where(bracketed, np.where(inside, sec, 0.5 * (lo_i + hi_i)), ext))
        xn = np.where(fn == 0, b, xn)
        Pn = np.where(vi > 0, np.maximum(Pi + dP + fn * (xn - b), 0.0), h.P)
        xa[idx], fa[idx] = b, fn
        xb[idx] = xn
        Pk[idx] = Pn
        pconv = np.abs(dP) <= TOL_P * (Pi + dP)
        done = pconv & ~first[idx] & (conv | (fn == 0) | (np.abs(xn - b) <= tol))
        first[idx] = False
        active[idx[done]] = False
    else:
        if active.any():
            i = int(todo[np.flatnonzero(active)[0]])
            raise RuntimeError(f"strangeness neutrality did not converge in {N_ITER_MUS} steps at T = {T[i]} GeV,"
                               f" muB = {muB[i]} GeV, v = {v[i]} fm^3")
    stuck = ~(np.isfinite(lo) & np.isfinite(hi)) & ((np.abs(xb - upt) < 1e-9) | (np.abs(xb - dnt) < 1e-9))
    if stuck.any():
        j = int(np.flatnonzero(stuck)[0])
        raise ValueError(f"no strangeness-neutral muS below kaon condensation at T = {Tt[j]} GeV, muB = {mBt[j]} "
                         f"GeV (muS would exceed {float(xb[j])} GeV)")
    muS[todo] = xb
    P[todo] = Pk
    calls[todo] = cnt
    return muS, P, calls


def neutral_mu_s(T: ArrayLike, muB: ArrayLike, *, v: ArrayLike, table: SpeciesTable | None = None,
                 widths: bool = False) -> np.ndarray:
    """Strangeness chemical potential muS [GeV] with nS(T, muB, muS) = 0 in the excluded-volume gas (ieos 02).

    T > 0, muB [GeV] and v >= 0 [fm^3] broadcast together; result of the broadcast shape. muS = 0 where muB = 0,
    muS has the sign of muB (strange baryons carry S < 0) and approaches muB/3 (zero strange-quark chemical
    potential) as T grows. Method and monotonicity in the module docstring. ``widths``: the resonances over their
    Breit-Wigner masses (:func:`.thermal.hrg`).
    """
    tab = load_species() if table is None else table
    shape, (Tf, mB, _, vf) = _flat(T, muB, 0.0, v)
    muS, _, _ = _neutral(Tf, mB, vf, tab, widths)
    return muS.reshape(shape)


def neutral_state(T: ArrayLike, muB: ArrayLike, *, v: ArrayLike, table: SpeciesTable | None = None,
                  widths: bool = False, muS0: ArrayLike | None = None) -> tuple[EVThermo, np.ndarray]:
    """:func:`ev_hrg` at the strangeness-neutral muS of :func:`neutral_mu_s` (ieos 02), and that muS; same shapes
    and units. The pressure's Newton starts from the neutrality search's P (muB = 0: from the Lambert-W start);
    ``muS0`` [GeV]: a nearby neutral muS to start the search from (e.g. the last iterate of an outer search)."""
    tab = load_species() if table is None else table
    shape, (Tf, mB, _, vf) = _flat(T, muB, 0.0, v)
    guess = None if muS0 is None else np.broadcast_to(np.asarray(muS0, dtype=float), shape).ravel()
    muS, P, _ = _neutral(Tf, mB, vf, tab, widths, guess)
    th = np.empty((len(HRGThermo._fields), Tf.size))
    bosons = _bosons(tab)
    for part, warm in ((mB != 0, True), (mB == 0, False)):
        i = np.flatnonzero(part)
        if i.size:
            P[i], got, _ = _solve(Tf[i], mB[i], muS[i], vf[i], tab, bosons, P[i] if warm else None, widths)
            th[:, i] = np.array(got)
    state = _state(P, HRGThermo(*th), vf)
    return EVThermo(*(a.reshape(shape) for a in state)), muS.reshape(shape)


def ev_hrg_neutral(T: ArrayLike, muB: ArrayLike, *, v: ArrayLike, table: SpeciesTable | None = None,
                   widths: bool = False) -> EVThermo:
    """:func:`ev_hrg` at the strangeness-neutral muS of :func:`neutral_mu_s` (ieos 02); same shapes and units."""
    return neutral_state(T, muB, v=v, table=table, widths=widths)[0]
