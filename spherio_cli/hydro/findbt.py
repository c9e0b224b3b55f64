"""findbt(), findbt_xy(): the flow of each SPH particle from its canonical momentum (rung() of the manual).

The EOM evolves the canonical momentum per unit entropy Pi = (w/s) u (PHYSICS.md 1.3); the flow u follows from one
equation per particle. With |Pi|^2 = Pi_x^2 + Pi_y^2 + Pi_eta^2/tau^2 (the eta component covariant), the reference
density sigma* and the time factor t (tau in Milne coordinates, 1 in the Cartesian test mode), s = sigma*/(t gamma)
and the equation is

    F(beta) = (w/s)(s(beta), n_B) sinh(beta) - |Pi| = 0,    beta = ln(sqrt(1 + u^2) + u) = asinh |u|,

the manual's variable: u = sinh(beta) is computed from beta directly (or kept from the step that gave beta =
asinh(u)) and gamma = sqrt(1 + u^2) from u, so a flow with v -> 1 (beta large) loses no precision to 1 - v^2. F
increases with beta: dF/dbeta = (w/s)(gamma - c_s^2 u^2/gamma) > 0 for c_s^2 <= 1 (d ln(w/s)/d ln s = c_s^2, exact
at mu_B = 0; at finite n_B only the slope uses it), F(0) = -|Pi|, so the root is unique. The two ideal algorithms of
``iviscosity``:

- ``00`` (algorithm 1, "non-linear equation"; rtflsp1 in SPheRIO): Newton's method in beta from the lower bound
  beta_0 = asinh(|Pi|/(w/s)(sigma*/t)) (w/s falls with s, so F(beta_0) <= 0), kept inside the bracket [lo, hi] that
  the signs of F build up (bisection when a step would leave it, or would not halve the last step: F has a kink
  where s crosses the bottom of a table, and Newton could circle it); converged when the step is below 1e-14 beta.
- ``01`` (algorithm 2, "iteration"): the fixed point u <- |Pi|/(w/s)(s(u)) from u = 0. Its rate is c_s^2 v^2 per
  iteration (monotone, from below), so it converges for every subluminal flow; after 200 iterations without
  reaching 1e-14 (a stiff EOS at v -> 1, where c_s^2 v^2 -> 1) it finishes with the Newton iteration of ``00``.
  Every third point is Aitken's delta^2 extrapolation of the two fixed-point steps before it (Steffensen's
  method; a jump more than 10 steps away is not taken): quadratic convergence, 5 EOS lookups a particle where the
  plain iteration took 14 in a Pb+Pb event (T ~ 0.11-0.16 GeV, v ~ 0.8), the same root.

Where the EOS lookup leaves its range the iteration goes on with the clamped state the lookup returns (finite; F
stays monotone; with e and P fixed w/s grows as 1/s, so Newton's slope takes d ln(w/s)/d ln s = -1 there), and the
particle is flagged EOS_RANGE: the EOM decides whether that is fatal (a particle colder than
the table's bottom, which is leaving the EOM below tempfinal anyway, is not).

Both stop when the step they have just computed is below 1e-14 beta and return that last iterate; the EOS state
returned with it is the one looked up at the point before, within 1e-14 beta of it (one lookup a particle fewer than
a confirming lookup at the returned beta: 5 against 6 from the previous right-hand side's beta in the Pb+Pb event, 1
against 2 from the exact root). Both give the same u to ~1e-14 relative. ``solve`` runs in parallel over particles
(numba prange), each particle independent, so the result does not depend on the number of threads. A particle whose
EOS lookup is out of range, or whose iteration fails, is flagged in ``status`` (OK, EOS_RANGE, NO_ROOT) and left to
the caller's diagnostic.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..eos.base import OUT_OF_RANGE, Kernel
from ..eos.lookup import eos_s
from ..numerics.jit_cache import BLOCK

OK, EOS_RANGE, NO_ROOT = 0, 1, 2
STATUS = {OK: "ok", EOS_RANGE: "EOS lookup out of range", NO_ROOT: "no root for the flow (findbt)"}
TOL = 1e-14
NEWTON, ITERATION = 0, 1
"""The ``iviscosity`` codes 00 and 01 (``algorithm``)."""


@njit(cache=True, inline="always")
def _root(k: Kernel, sg: float, t: float, pm: float, r: float, algorithm: int,
          start: float) -> tuple[float, int, float, float, float, float, float, float, int]:
    """beta, status and the EOS state (e, P, T, mu_B, mu_S, c_s^2, phase) at s = sg/(t cosh beta) for one particle.

    One loop serves both algorithms (its first point, beta = 0 or the warm start ``start``; from beta = 0 the fixed
    point's first iterate is Newton's lower bound beta_0): the EOS is called at one place (a lookup inlined once:
    the compiled kernel stays small); the state returned is the one at the iterate before the step that converged
    (below TOL, module docstring)."""
    if not pm >= 0.0:  # NaN
        return 0.0, NO_ROOT, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, OUT_OF_RANGE
    b = start if (pm > 0.0 and start > 0.0 and np.isfinite(start)) else 0.0
    first = b == 0.0 and pm > 0.0
    lo, hi = 0.0, np.inf
    last = np.inf
    b_prev = -1.0  # the fixed point's iterate before b (b = phi(b_prev)); < 0: none
    u_known = -1.0  # sinh(b) where the step gave it (the fixed point's b = asinh(u)); < 0: not known
    for it in range(400):
        # u = sinh(beta), gamma = sqrt(1 + u^2) = cosh(beta) (a square root is cheaper than cosh, and as exact)
        u = u_known if u_known >= 0.0 else np.sinh(b)
        u_known = -1.0
        g = np.sqrt(1.0 + u * u)
        s = sg / (t * g)
        if not s > 0.0:  # sinh overflowed: far beyond any root; bisect back into the bracket
            hi = min(hi, b)
            b = 0.5 * (lo + hi)
            last = np.inf
            continue
        e, p, temp, mub, mus, cs2, ph = eos_s(k, s, s * r)
        if pm == 0.0 or abs(last) <= TOL * max(b, 1e-300):
            return b, EOS_RANGE if ph == OUT_OF_RANGE else OK, e, p, temp, mub, mus, cs2, ph
        ws = (e + p) / s
        if first:  # at beta = 0: beta_0 = asinh(|Pi|/(w/s)(sigma*/t)), a lower bound of the root
            u_known = pm / ws
            nxt = np.arcsinh(u_known)
            first = False
        elif algorithm == NEWTON or it >= 200:
            f = ws * u - pm
            if f < 0.0:
                lo = max(lo, b)
            else:
                hi = min(hi, b)
            # d ln(w/s)/d ln s: c_s^2 in the table; -1 where the lookup is clamped (out of its range, e and P fixed)
            c = -1.0 if ph == OUT_OF_RANGE else min(max(cs2, 0.0), 1.0)
            slope = ws * (g - c * u * u / g)
            nxt = b - f / slope if slope > 0.0 else np.inf
            if lo <= nxt <= hi and abs(nxt - b) <= TOL * b:  # a step below the tolerance: done (module docstring)
                return nxt, EOS_RANGE if ph == OUT_OF_RANGE else OK, e, p, temp, mub, mus, cs2, ph
            if not (lo <= nxt <= hi) or (hi < np.inf and abs(nxt - b) > 0.5 * abs(last)):
                # outside the bracket, or not halving the last step (a cycle about a kink of the EOS, e.g. the
                # table's edge): bisect, or grow while there is no upper end
                nxt = 0.5 * (lo + hi) if hi < np.inf else 2.0 * b + 1.0
        else:  # the fixed point u <- |Pi|/(w/s)(s(u)), with Aitken's extrapolation (Steffensen's method)
            u_known = pm / ws
            nxt = np.arcsinh(u_known)
            if abs(nxt - b) <= TOL * b:  # a step below the tolerance: done (module docstring)
                return nxt, EOS_RANGE if ph == OUT_OF_RANGE else OK, e, p, temp, mub, mus, cs2, ph
            if b_prev >= 0.0:
                # b_prev, b = phi(b_prev), nxt = phi(b): the iterates approach the root geometrically (rate
                # c_s^2 v^2), and Aitken's delta^2 jumps to where that geometric series ends
                d1, d2 = b - b_prev, nxt - b
                den = d2 - d1
                jump = nxt - d2 * d2 / den if den != 0.0 else -1.0
                b_prev = -1.0
                if jump > 0.0 and np.isfinite(jump) and abs(jump - nxt) < 10.0 * abs(d2) + 1e-300:
                    nxt = jump
                    u_known = -1.0
            else:
                b_prev = b
        if not np.isfinite(nxt):
            break
        last = nxt - b
        b = nxt
    return b, NO_ROOT, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, OUT_OF_RANGE


@njit(cache=True)
def _solve_block(k: Kernel, sigma: np.ndarray, t: float, pmag: np.ndarray, nbr: np.ndarray, algorithm: int,
                 warm: bool, beta: np.ndarray, eos: np.ndarray, phase: np.ndarray, status: np.ndarray, first: int,
                 stop: int) -> None:
    """``solve`` for the particles first <= i < stop, one after another."""
    for i in range(first, stop):
        start = beta[i] if warm else 0.0
        # one call site, so that _root (and the EOS lookup in it) is inlined and compiled once: a second call for
        # the retry below doubled the compilation of this kernel (27 s of a cold warmup's default job on 1 thread)
        for _ in range(2):
            b, st, e, p, temp, mub, mus, cs2, ph = _root(k, sigma[i], t, pmag[i], nbr[i], algorithm, start)
            if not (st == NO_ROOT and start > 0.0):
                break
            start = 0.0  # a warm start can circle where the EOS is clamped (below its table): once more from
            # beta = 0, the fixed point's lower bound first
        beta[i] = b
        eos[i, 0], eos[i, 1], eos[i, 2], eos[i, 3], eos[i, 4], eos[i, 5] = e, p, temp, mub, mus, cs2
        phase[i] = ph
        status[i] = st


@njit(cache=True, parallel=True)
def solve(k: Kernel, sigma: np.ndarray, t: float, pmag: np.ndarray, nbr: np.ndarray, algorithm: int, warm: bool,
          beta: np.ndarray, eos: np.ndarray, phase: np.ndarray, status: np.ndarray) -> None:
    """findbt() for every particle: beta (N,) from sigma* (N,), the time factor ``t``, |Pi| (N,) [GeV] and
    nbr = n_B/s (N,); then eos (N, 6) = (e, P, T, mu_B, mu_S, c_s^2) at the solution, phase (N,) and status (N,).
    ``warm``: start from the values in ``beta`` (the previous right-hand side's: a few times fewer iterations)
    instead of beta = 0, and from beta = 0 again where that finds no root.

    The parallel loop runs over blocks of ``BLOCK`` particles (numerics/jit_cache.py), each solved by
    ``_solve_block``, a serial kernel compiled on its own: with _root and the EOS lookup inlined in a parallel loop's
    body, numba's parallel passes and the outlined parallel function took 14 of the 17 s this kernel compiled in;
    the block kernel compiles in about 5 s and the loop over blocks in 1 s, and the Pb+Pb event runs as fast."""
    n = sigma.shape[0]
    for block in prange((n + BLOCK - 1) // BLOCK):
        _solve_block(k, sigma, t, pmag, nbr, algorithm, warm, beta, eos, phase, status, block * BLOCK,
                     min(n, (block + 1) * BLOCK))


@njit(cache=True)
def _flow_viscous(k: Kernel, sg: float, t: float, kx: float, ky: float, ke: float, bulk: float, pxx: float,
                  pxy: float, pyy: float, pxe: float, pye: float, r: float, nbm: float, ux: float, uy: float,
                  ue: float) -> tuple[float, float, float, int, float, float, float, float, float, float, int]:
    """The flow (u^x, u^y, tau u^eta) of one particle of the viscous EOM, and status and EOS there
    (``solve_viscous``). tau^2 pi^{eta eta} = z(u) from tracelessness and orthogonality."""
    if not (np.isfinite(kx) and np.isfinite(ky) and np.isfinite(ke) and np.isfinite(bulk)):
        return 0.0, 0.0, 0.0, NO_ROOT, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, OUT_OF_RANGE
    tr = pxx + pyy
    done = False
    # one EOS lookup (inlined: a second one for the converged state was a second copy to compile, 2 s): after the
    # step that converged, one more pass looks the state up at the new u and returns it
    for it in range(101):
        perp = 1.0 + ux * ux + uy * uy
        g2 = perp + ue * ue
        g = np.sqrt(g2)
        s = r * sg / (t * g)
        e, p, temp, mub, mus, cs2, ph = eos_s(k, s, nbm * sg / (t * g))
        if done:
            return ux, uy, ue, EOS_RANGE if ph == OUT_OF_RANGE else OK, e, p, temp, mub, mus, cs2, ph
        if it == 100:
            break
        wb = e + p + bulk
        c = min(max(cs2, 0.0), 1.0)
        # the spatial pi^{ij} u^j with pi^{ee} = z: u.pi.u = gamma^2 tr(pi^{ij}) solved for z
        ax = pxx * ux + pxy * uy + pxe * ue
        ay = pxy * ux + pyy * uy + pye * ue
        ae = pxe * ux + pye * uy  # without z
        z = (ax * ux + ay * uy + ae * ue - g2 * tr) / perp
        pux, puy, pue = ax, ay, ae + z * ue
        fx = wb * g * ux + pux / g - kx
        fy = wb * g * uy + puy / g - ky
        fe = wb * g * ue + pue / g - ke
        # the Jacobian of (w(s(gamma)) + Pi) gamma u + pi u/gamma, with dw/dgamma = -(1 + c_s^2) w/gamma (0 where the
        # lookup is out of its range: the clamped state does not change with gamma), and dz/du
        cross = (wb - (0.0 if ph == OUT_OF_RANGE else 1.0 + c) * (e + p)) / g
        g3 = g * g2
        zx = 2.0 * (pux - ux * tr - z * ux) / perp
        zy = 2.0 * (puy - uy * tr - z * uy) / perp
        ze = 2.0 * (ae - ue * tr) / perp
        q = wb * g
        hx, hy, he = cross * ux - pux / g3, cross * uy - puy / g3, cross * ue - pue / g3  # row factors of u_j
        j00, j01, j02 = q + hx * ux + pxx / g, hx * uy + pxy / g, hx * ue + pxe / g
        j10, j11, j12 = hy * ux + pxy / g, q + hy * uy + pyy / g, hy * ue + pye / g
        j20 = he * ux + pxe / g + ue * zx / g
        j21 = he * uy + pye / g + ue * zy / g
        j22 = q + he * ue + z / g + ue * ze / g
        c0, c1, c2 = j11 * j22 - j12 * j21, j10 * j22 - j12 * j20, j10 * j21 - j11 * j20
        det = j00 * c0 - j01 * c1 + j02 * c2
        if not (wb > 0.0 and det != 0.0 and np.isfinite(det)):
            return ux, uy, ue, NO_ROOT, e, p, temp, mub, mus, cs2, ph
        # Cramer's rule for J d = -f
        dx = -(fx * c0 - j01 * (fy * j22 - j12 * fe) + j02 * (fy * j21 - j11 * fe)) / det
        dy = -(j00 * (fy * j22 - j12 * fe) - fx * c1 + j02 * (j10 * fe - fy * j20)) / det
        de = -(j00 * (j11 * fe - fy * j21) - j01 * (j10 * fe - fy * j20) + fx * c2) / det
        big = 1.0 + np.sqrt(ux * ux + uy * uy + ue * ue)
        step = np.sqrt(dx * dx + dy * dy + de * de)
        if step > big:  # keep a far step from overshooting into a spurious region
            dx, dy, de = dx * big / step, dy * big / step, de * big / step
        ux += dx
        uy += dy
        ue += de
        done = step <= 1e-13 * big
    return ux, uy, ue, NO_ROOT, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, OUT_OF_RANGE


@njit(cache=True, parallel=True)
def solve_viscous(k: Kernel, sigma: np.ndarray, t: float, kvec: np.ndarray, bulk: np.ndarray, shear: np.ndarray,
                  ratio: np.ndarray, nbm: np.ndarray, u: np.ndarray, eos: np.ndarray, phase: np.ndarray,
                  status: np.ndarray) -> None:
    """findbt()'s viscous variant: the flow u (N, 3) = (u^x, u^y, tau u^eta) from T^{tau i} = (w + Pi) gamma u^i +
    pi^{ij} u^j/gamma = ``kvec`` (N, 3) [GeV/fm^3] (local-frame components, the eta one tau T^{tau eta}), with s =
    ratio sigma*/(t gamma), n_B = nbm sigma*/(t gamma) (ratio: the particle's entropy over its SPH mass; nbm its
    baryon number over its mass), bulk Pi (N,) and shear (N, 5) = pi^xx, pi^xy, pi^yy, tau pi^x eta, tau pi^y eta
    [GeV/fm^3], tau^2 pi^{eta eta} from tracelessness and orthogonality at each u: Newton's method in u from the
    values in ``u`` (the previous right-hand side's), converged when the step is below 1e-13 (1 + |u|); then eos
    (N, 6), phase and status as ``solve``. With Pi = pi = 0 the equation is the ideal one, w gamma u = T^{tau i}. In
    2+1D (kvec and the eta columns of shear 0) u^eta stays 0 exactly: the Jacobian is block diagonal."""
    for i in prange(sigma.shape[0]):
        ux, uy, ue, st, e, p, temp, mub, mus, cs2, ph = _flow_viscous(
            k, sigma[i], t, kvec[i, 0], kvec[i, 1], kvec[i, 2], bulk[i], shear[i, 0], shear[i, 1], shear[i, 2],
            shear[i, 3], shear[i, 4], ratio[i], nbm[i], u[i, 0], u[i, 1], u[i, 2])
        if st == NO_ROOT and (u[i, 0] != 0.0 or u[i, 1] != 0.0 or u[i, 2] != 0.0):  # once more from rest
            ux, uy, ue, st, e, p, temp, mub, mus, cs2, ph = _flow_viscous(
                k, sigma[i], t, kvec[i, 0], kvec[i, 1], kvec[i, 2], bulk[i], shear[i, 0], shear[i, 1], shear[i, 2],
                shear[i, 3], shear[i, 4], ratio[i], nbm[i], 0.0, 0.0, 0.0)
        u[i, 0], u[i, 1], u[i, 2] = ux, uy, ue
        eos[i, 0], eos[i, 1], eos[i, 2], eos[i, 3], eos[i, 4], eos[i, 5] = e, p, temp, mub, mus, cs2
        phase[i] = ph
        status[i] = st
