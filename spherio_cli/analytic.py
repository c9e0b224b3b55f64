"""Analytic solutions of ideal hydrodynamics for validating the SPH evolution (PHYSICS.md section 4).

Plain numpy/scipy functions, vectorised over their array arguments:

- :func:`bjorken`: Bjorken flow, PHYSICS.md 4.1;
- :func:`gubser_e`, :func:`gubser_T`, :func:`gubser_ur`, :func:`gubser_v`: ideal conformal Gubser flow, PHYSICS.md 4.2;
  :func:`gubser_isotherm_dsigma_tau`, the geometry of its isotherms;
- :func:`riemann_plateau`, :func:`riemann`: the 1D relativistic Riemann problem with P = e/3, PHYSICS.md 4.3.

Units: tau, r, x in fm, q in fm^-1, e in GeV/fm^3, T in GeV. The Gubser amplitudes ``e0hat`` and ``T0hat`` are the
dimensionless ones of PHYSICS.md 4.2 (v-USPhydro's and CCAKE's normalisation): the formula's
(2q)^{8/3}/tau^{4/3} is in fm^-4, so e = hbar c * e0hat (2q)^{8/3}/(tau^{4/3} B^{4/3}) GeV/fm^3, and likewise
T = hbar c * T0hat (2q)^{2/3}/(tau^{1/3} B^{1/3}) GeV, with B = 1 + 2 q^2 (tau^2 + r^2) + q^4 (tau^2 - r^2)^2.
For the conformal EOS P = c T^4 (natural units; c = pi^2/30 for the massless pion gas of ieos 04) the two
amplitudes are tied by e0hat = 3 c T0hat^4 (:func:`gubser_e0hat`).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from scipy.optimize import brentq

from .units import HBARC

C_PION = math.pi**2 / 30.0
"""P = c T^4 of the massless pion gas (3 bosons, pi^2/90 each; PHYSICS.md 3.2): ieos 04."""

SQRT3 = math.sqrt(3.0)


def bjorken(tau: np.ndarray | float, tau0: float, e0: float, cs2: float = 1.0 / 3.0) -> np.ndarray:
    """Bjorken flow (PHYSICS.md 4.1): e(tau) = e0 (tau0/tau)^{1 + c_s^2} for P = c_s^2 e, the solution of
    de/dtau = -(e + P)/tau with u^mu = (1, 0, 0, 0). Conformal (c_s^2 = 1/3): e tau^{4/3}, T tau^{1/3}, s tau are
    constant. ``e0`` at ``tau0`` in any unit; returns e in that unit."""
    return e0 * (tau0 / np.asarray(tau, dtype=np.float64)) ** (1.0 + cs2)


def _gubser_b(tau: np.ndarray, r: np.ndarray, q: float) -> np.ndarray:
    """B = 1 + 2 q^2 (tau^2 + r^2) + q^4 (tau^2 - r^2)^2 (dimensionless)."""
    q2 = q * q
    return 1.0 + 2.0 * q2 * (tau * tau + r * r) + q2 * q2 * (tau * tau - r * r) ** 2


def gubser_e0hat(T0hat: float, c: float = C_PION) -> float:
    """e0hat = 3 c T0hat^4: the dimensionless Gubser energy amplitude for the EOS P = c T^4 (PHYSICS.md 4.2)."""
    return 3.0 * c * T0hat**4


def gubser_e(tau: np.ndarray | float, r: np.ndarray | float, q: float, e0hat: float) -> np.ndarray:
    """Ideal Gubser flow energy density [GeV/fm^3] (PHYSICS.md 4.2):

        e(tau, r) = hbar c e0hat (2q)^{8/3} / { tau^{4/3} [1 + 2 q^2 (tau^2 + r^2) + q^4 (tau^2 - r^2)^2]^{4/3} }

    tau, r in fm, q in fm^-1, e0hat dimensionless (the fraction is in fm^-4; hbar c makes it GeV/fm^3)."""
    tau, r = np.asarray(tau, dtype=np.float64), np.asarray(r, dtype=np.float64)
    return HBARC * e0hat * (2.0 * q) ** (8.0 / 3.0) / (tau ** (4.0 / 3.0) * _gubser_b(tau, r, q) ** (4.0 / 3.0))


def gubser_T(tau: np.ndarray | float, r: np.ndarray | float, q: float, T0hat: float) -> np.ndarray:
    """Ideal Gubser flow temperature [GeV] (PHYSICS.md 4.2):

        T(tau, r) = hbar c T0hat (2q)^{2/3} / { tau^{1/3} [1 + 2 q^2 (tau^2 + r^2) + q^4 (tau^2 - r^2)^2]^{1/3} }

    T0hat dimensionless (the fraction is in fm^-1); consistent with :func:`gubser_e` when
    e0hat = :func:`gubser_e0hat` (T0hat, c) for P = c T^4. At tau = 1/q, r = 0: T = hbar c q T0hat."""
    tau, r = np.asarray(tau, dtype=np.float64), np.asarray(r, dtype=np.float64)
    return HBARC * T0hat * (2.0 * q) ** (2.0 / 3.0) / (tau ** (1.0 / 3.0) * _gubser_b(tau, r, q) ** (1.0 / 3.0))


def gubser_isotherm_dsigma_tau(tau0: float, e_f: float, q: float, e0hat: float) -> float:
    """sum of dSigma_tau over the isotherm e = e_f (tau > tau0) of ideal Gubser flow [fm^3 per unit eta]: with
    dSigma_mu = tau n_mu dA (the Milne volume element), the divergence theorem on d_tau(tau) = 1 over the hot region
    R = {tau > tau0, e(tau, r) > e_f} gives the coordinate volume of R plus tau0 times its area at tau0,
    int_tau0 A(tau) dtau + tau0 A(tau0).

    e > e_f is tau B(tau, r) < K = (hbar c e0hat (2q)^{8/3}/e_f)^{3/4} (:func:`gubser_e`), a quadratic in r^2:
    the hot disc or ring at tau is r^2 in (u_-, u_+), u_+- = [q^2 tau^2 - 1 +- sqrt(K/tau - 4 q^2 tau^2)]/q^2, so
    A(tau) = pi (u_+ - max(u_-, 0)) while K/tau > 4 q^2 tau^2, i.e. tau < (K/(4 q^2))^(1/3). The tau integral by
    adaptive quadrature, split where u_- crosses 0 (to 1e-12 relative)."""
    from scipy.integrate import quad

    K = (HBARC * e0hat * (2.0 * q) ** (8.0 / 3.0) / e_f) ** 0.75
    q2 = q * q
    tmax = (K / (4.0 * q2)) ** (1.0 / 3.0)
    if tau0 >= tmax:
        return 0.0

    def area(t: float) -> float:
        root = math.sqrt(max(K / t - 4.0 * q2 * t * t, 0.0))
        hi, lo = (q2 * t * t - 1.0 + root) / q2, (q2 * t * t - 1.0 - root) / q2
        return math.pi * max(hi - max(lo, 0.0), 0.0)

    # u_- = 0 where (q^2 t^2 - 1)^2 = K/t - 4 q^2 t^2 with q^2 t^2 > 1: (q^2 t^2 + 1)^2 = K/t
    kink = [brentq(lambda t: (q2 * t * t + 1.0) ** 2 - K / t, 1.0 / q, tmax)] if 1.0 / q < tmax else []
    kink = [t for t in kink if tau0 < t < tmax]
    volume = sum(quad(area, a, b, epsabs=0.0, epsrel=1e-12, limit=200)[0]
                 for a, b in zip([tau0, *kink], [*kink, tmax], strict=True))
    return volume + tau0 * area(tau0)


def gubser_spacelike_entropy_share(tau0: float, e_f: float, q: float, e0hat: float) -> float:
    """The share of the entropy crossing the isotherm e = e_f of ideal Gubser flow (tau > tau0, the fluid hotter than
    e_f at tau0) through its space-like part, where the isotherm moves slower than light (d_tau e)^2 < (d_r e)^2.

    Each fluid element crosses the isotherm once (e falls along every streamline), so the entropy through a part of
    it is that of the elements crossing there, counted at tau0: s u^tau tau0 2 pi r0 dr0, s ~ e^(3/4). Streamlines
    are the lines of constant de Sitter angle, tan theta = 2 q r/(1 + q^2 tau^2 - q^2 r^2) (Gubser 2010), on which
    r(tau) = (sqrt(cos^2 theta + sin^2 theta (1 + q^2 tau^2)) - cos theta)/(q sin theta); the crossing by brentq on
    e along it, its character from d ln e = -(4/3) (d ln tau + d ln B) (:func:`gubser_e`). The r0 integral by
    adaptive quadrature between the r0 where the crossing changes character (1e-10 relative)."""
    from scipy.integrate import quad

    q2 = q * q

    def crossing(r0: float) -> tuple[float, float]:
        theta = math.atan2(2.0 * q * r0, 1.0 + q2 * tau0 * tau0 - q2 * r0 * r0)
        c, sn = math.cos(theta), math.sin(theta)

        def r_of(t: float) -> float:
            return r0 if sn == 0.0 else (math.sqrt(c * c + sn * sn * (1.0 + q2 * t * t)) - c) / (q * sn)

        hi = 2.0 * tau0
        while float(gubser_e(hi, r_of(hi), q, e0hat)) > e_f:
            hi *= 2.0
        t = brentq(lambda t: float(gubser_e(t, r_of(t), q, e0hat)) - e_f, tau0, hi, xtol=1e-14, rtol=1e-14)
        return t, r_of(t)

    def character(r0: float) -> float:
        """> 0 where the crossing of the streamline from r0 is space-like."""
        t, r = crossing(r0)
        b = float(_gubser_b(np.float64(t), np.float64(r), q))
        b_t = 4.0 * q2 * t + 4.0 * q2 * q2 * t * (t * t - r * r)
        b_r = 4.0 * q2 * r - 4.0 * q2 * q2 * r * (t * t - r * r)
        return abs(b_r / b) - abs(1.0 / t + b_t / b)

    def weight(r0: float) -> float:
        return float(gubser_e(tau0, r0, q, e0hat)) ** 0.75 * math.sqrt(1.0 + float(gubser_ur(tau0, r0, q)) ** 2) * r0

    r_hot = brentq(lambda r: float(gubser_e(tau0, r, q, e0hat)) - e_f, 0.0, 100.0 / q)
    grid = np.linspace(0.0, r_hot, 401)[1:-1]
    sign = np.array([character(r) > 0.0 for r in grid])
    cuts = [brentq(character, grid[i], grid[i + 1]) for i in np.nonzero(sign[1:] != sign[:-1])[0]]
    edges = [0.0, *cuts, r_hot]
    pieces = list(itertools.pairwise(edges))
    parts = [quad(weight, a, b, epsabs=0.0, epsrel=1e-10)[0] for a, b in pieces]
    spacelike = sum(w for w, (a, b) in zip(parts, pieces, strict=True) if character(0.5 * (a + b)) > 0.0)
    return spacelike / sum(parts)


def gubser_v(tau: np.ndarray | float, r: np.ndarray | float, q: float) -> np.ndarray:
    """The radial three-velocity v_r = tanh kappa = 2 q^2 tau r / (1 + q^2 tau^2 + q^2 r^2) (PHYSICS.md 4.2)."""
    tau, r = np.asarray(tau, dtype=np.float64), np.asarray(r, dtype=np.float64)
    q2 = q * q
    return 2.0 * q2 * tau * r / (1.0 + q2 * tau * tau + q2 * r * r)


def gubser_ur(tau: np.ndarray | float, r: np.ndarray | float, q: float) -> np.ndarray:
    """u^r = sinh kappa = v_r / sqrt(1 - v_r^2) with v_r = :func:`gubser_v` (PHYSICS.md 4.2); u^x = u^r x/r,
    u^y = u^r y/r, u^tau = cosh kappa. Closed form: u^r = 2 q^2 tau r / sqrt(B) with B as in :func:`gubser_e`
    (since (1 + q^2 tau^2 + q^2 r^2)^2 - 4 q^4 tau^2 r^2 = B)."""
    tau, r = np.asarray(tau, dtype=np.float64), np.asarray(r, dtype=np.float64)
    return 2.0 * q * q * tau * r / np.sqrt(_gubser_b(tau, r, q))


def _v_rarefaction(e_p: float, e_l: float) -> float:
    """The flow speed (to the right) behind the left-moving rarefaction from e_L at rest down to e_p:
    v = tanh[(c/(1 + c^2)) ln(e_L/e_p)] = tanh[(sqrt3/4) ln(e_L/e_p)] for c = 1/sqrt3."""
    return math.tanh(SQRT3 / 4.0 * math.log(e_l / e_p))


def _v_shock(e_p: float, e_r: float) -> float:
    """The flow speed behind a right-moving shock into e_R at rest, from the Taub adiabat with P = e/3:
    v = (e_p - e_R) / sqrt(3 (e_R + e_p/3)(e_p + e_R/3))."""
    return (e_p - e_r) / math.sqrt(3.0 * (e_r + e_p / 3.0) * (e_p + e_r / 3.0))


def riemann_plateau(e_l: float, e_r: float) -> tuple[float, float, float, float]:
    """(e_p, v_p, xi_t, v_sh) of the conformal (P = e/3) 1D Riemann problem with both states at rest and
    e_L > e_R (PHYSICS.md 4.3): e_p solves tanh[(sqrt3/4) ln(e_L/e_p)] = (e_p - e_R)/sqrt(3 (e_R + e_p/3)(e_p + e_R/3))
    (brentq on (e_R, e_L)), v_p is that speed, xi_t = (v_p - c)/(1 - v_p c) the tail of the rarefaction and
    v_sh = sqrt[(3 e_p + e_R)/(3 (3 e_R + e_p))] the shock speed (c = 1/sqrt3)."""
    if not (e_l > e_r > 0.0):
        raise ValueError(f"riemann_plateau: expected e_L > e_R > 0, got e_L = {e_l}, e_R = {e_r}")
    e_p = brentq(lambda e: _v_rarefaction(e, e_l) - _v_shock(e, e_r), e_r, e_l, xtol=1e-15 * e_l, rtol=1e-15,
                 maxiter=200)
    v_p = _v_shock(e_p, e_r)
    c = 1.0 / SQRT3
    xi_t = (v_p - c) / (1.0 - v_p * c)
    v_sh = math.sqrt((3.0 * e_p + e_r) / (3.0 * (3.0 * e_r + e_p)))
    return float(e_p), float(v_p), float(xi_t), float(v_sh)


def riemann(xi: np.ndarray | float, e_l: float, e_r: float) -> tuple[np.ndarray, np.ndarray]:
    """(e, v) of the conformal 1D Riemann problem (PHYSICS.md 4.3) at xi = (x - x0)/(t - t0), the discontinuity at
    x0 at time t0, e_L on the left, e_R < e_L on the right, both at rest:

        xi < -c:           e = e_L, v = 0
        -c <= xi <= xi_t:  v = (xi + c)/(1 + xi c),  e = e_L [((1 - c)/(1 + c)) ((1 - xi)/(1 + xi))]^{2/sqrt3}
        xi_t < xi < v_sh:  e = e_p, v = v_p          (:func:`riemann_plateau`)
        xi >= v_sh:        e = e_R, v = 0
    """
    xi = np.asarray(xi, dtype=np.float64)
    e_p, v_p, xi_t, v_sh = riemann_plateau(e_l, e_r)
    c = 1.0 / SQRT3
    fan = (xi >= -c) & (xi <= xi_t)
    xf = np.where(fan, xi, 0.0)
    e_fan = e_l * (((1.0 - c) / (1.0 + c)) * ((1.0 - xf) / (1.0 + xf))) ** (2.0 / SQRT3)
    v_fan = (xf + c) / (1.0 + xf * c)
    e = np.select([xi < -c, fan, xi < v_sh], [e_l, e_fan, e_p], e_r)
    v = np.select([xi < -c, fan, xi < v_sh], [0.0, v_fan, v_p], 0.0)
    return e, v


def viscous_bjorken(taus: np.ndarray | list[float], T0: float, tau0: float, etas: float, lam: float = 4.0 / 3.0,
                    phi7: bool = False, navier_stokes: bool = False, bpi: float = 5.0) -> tuple[np.ndarray, np.ndarray]:
    """Second-order viscous Bjorken flow of a conformal gas (PHYSICS-viscous V2, its reduced form): T [GeV] and
    phibar = -tau^2 pi^{eta eta}/(e + P) at the instants ``taus`` [fm] from T0 [GeV] at tau0, eta/s ``etas``,
    tau_pi = bpi (eta/s)/T, lam = delta_pipi/tau_pi + tau_pipi/(3 tau_pi) (4/3 Israel-Stewart, 38/21 DNMR),
    ``phi7``: the 9/(70 P) term; ``navier_stokes``: phibar(tau0) = (4/3)(eta/s)/(T0 tau0), else 0. Integrated with
    scipy's DOP853 at rtol 1e-12 (the reference numbers of PHYSICS-viscous V2 come out to their 6 digits)."""
    from scipy.integrate import solve_ivp

    k7 = 9.0 / 35.0 if phi7 else 0.0

    def f(tau: float, y: np.ndarray) -> list[float]:
        t, ph = y  # T in fm^-1
        tpi = bpi * etas / t
        return [t * (ph - 1.0) / (3.0 * tau),
                ((4.0 / 3.0) * etas / (t * tau) - ph + k7 * ph * ph) / tpi - lam * ph / tau
                - 4.0 * ph * (ph - 1.0) / (3.0 * tau)]

    t0 = T0 / HBARC
    ph0 = (4.0 / 3.0) * etas / (t0 * tau0) if navier_stokes else 0.0
    at = np.atleast_1d(np.asarray(taus, dtype=float))
    sol = solve_ivp(f, (tau0, float(at.max())), [t0, ph0], method="DOP853", rtol=1e-12, atol=1e-14, t_eval=at)
    return sol.y[0] * HBARC, sol.y[1]


def shifted_bjorken_frame(tau: np.ndarray | float, eta: np.ndarray | float,
                          d: float) -> tuple[np.ndarray, np.ndarray]:
    """Bjorken flow about the event (t, z) = (-d, 0) seen in the Milne coordinates (tau, eta_s) about the origin:
    its proper time tau' = sqrt((t + d)^2 - z^2) and flow rapidity Y' = atanh(z/(t + d)) at t = tau cosh eta_s,
    z = tau sinh eta_s [fm]. The flow is u^eta-hat = sinh(Y' - eta_s), u^tau = cosh(Y' - eta_s), and every scalar
    (T, phibar, Pi/(e + P)) is Bjorken's at tau' (a Lorentz-invariant solution translated in t): a 3+1D solution with
    longitudinal flow and eta_s dependence whose reference is the 1-D one. In its rest frame pi = diag(0, phi/2,
    phi/2, -phi) (PHYSICS-viscous V2), so pi^xx = pi^yy = phi/2 and pi^{x eta} = pi^{y eta} = 0 in the local frame."""
    tau, eta = np.asarray(tau, dtype=np.float64), np.asarray(eta, dtype=np.float64)
    t, z = tau * np.cosh(eta) + d, tau * np.sinh(eta)
    return np.sqrt(t * t - z * z), np.arctanh(z / t)


def bulk_bjorken(taus: np.ndarray | list[float], T0: float, tau0: float, zetas: float, cs2: float,
                 bbulk: float = 14.55, navier_stokes: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Bulk-viscous Bjorken flow with P = c_s^2 e (PHYSICS-viscous V2, "Bulk Bjorken"): T [GeV] and Pibar = Pi/(e + P)
    at ``taus`` from T0 at tau0, zeta/s ``zetas``, tau_Pi = zeta/(bbulk (1/3 - c_s^2)^2 (e + P)), delta_PiPi =
    (2/3) tau_Pi; ``navier_stokes``: Pibar(tau0) = -(zeta/s)/(T0 tau0), else 0. DOP853, rtol 1e-12."""
    from scipy.integrate import solve_ivp

    gap2 = (1.0 / 3.0 - cs2) ** 2

    def f(tau: float, y: np.ndarray) -> list[float]:
        t, pb = y
        tpi = zetas / (bbulk * gap2 * t)  # zeta/(e + P) = (zeta/s)/T
        return [-cs2 * t * (1.0 + pb) / tau,
                (-zetas / (t * tau) - pb) / tpi - (2.0 / 3.0) * pb / tau + (1.0 + cs2) * (1.0 + pb) * pb / tau]

    t0 = T0 / HBARC
    pb0 = -zetas / (t0 * tau0) if navier_stokes else 0.0
    at = np.atleast_1d(np.asarray(taus, dtype=float))
    sol = solve_ivp(f, (tau0, float(at.max())), [t0, pb0], method="DOP853", rtol=1e-12, atol=1e-14, t_eval=at)
    return sol.y[0] * HBARC, sol.y[1]


def viscous_gubser_rho(etas: float, T0hat: float = 1.2, rho_min: float = -8.0, rho_max: float = 3.0,
                       dnmr: bool = False):
    """Viscous Gubser flow (PHYSICS-viscous V3, Marrochio et al. PRC 91 014903) in de Sitter time rho: the dense
    solution rho -> (That, pibar) from That(0) = T0hat, pibar(0) = 0, integrated forward and backward (scipy DOP853,
    rtol 1e-12), with tau_pi hat = 5 (eta/s)/That; ``dnmr``: the tau_pipi = 10/7 tau_pi term too (phi7 left out)."""
    from scipy.integrate import solve_ivp

    def f(rho: float, y: np.ndarray) -> list[float]:
        t, pb = y
        th = math.tanh(rho)
        tpi = 5.0 * etas / t
        dpb = -(4.0 / 3.0) * pb * pb * th + ((4.0 / 3.0) * etas * th / t - pb) / tpi
        if dnmr:
            dpb += (10.0 / 21.0) * pb * th
        return [t * th * (pb / 3.0 - 2.0 / 3.0), dpb]

    up = solve_ivp(f, (0.0, rho_max), [T0hat, 0.0], method="DOP853", rtol=1e-12, atol=1e-14, dense_output=True)
    down = solve_ivp(f, (0.0, rho_min), [T0hat, 0.0], method="DOP853", rtol=1e-12, atol=1e-14, dense_output=True)

    def at(rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rho = np.asarray(rho, dtype=float)
        out = np.where(rho >= 0.0, up.sol(np.maximum(rho, 0.0)), down.sol(np.minimum(rho, 0.0)))
        return out[0], out[1]

    return at


def viscous_gubser(tau: float, x: np.ndarray, y: np.ndarray, etas: float, q: float = 1.0, T0hat: float = 1.2,
                   dnmr: bool = False) -> dict[str, np.ndarray]:
    """Viscous Gubser flow at (tau [fm], x, y [fm]) (PHYSICS-viscous V3): T [GeV], u^x, u^y and the shear stress
    over e + P: pi^xx, pi^xy, pi^yy and tau^2 pi^{eta eta} (the conformal e + P = 4 c T^4 cancels c and g)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    r = np.hypot(x, y)
    rho = -np.arcsinh((1.0 - q * q * tau * tau + q * q * r * r) / (2.0 * q * tau))
    that, pb = viscous_gubser_rho(etas, T0hat, dnmr=dnmr)(rho)
    kappa = np.arctanh(2.0 * q * q * tau * r / (1.0 + q * q * tau * tau + q * q * r * r))
    ur = np.sinh(kappa)
    safe = np.where(r > 0.0, r, 1.0)
    cx, cy = np.where(r > 0.0, x / safe, 0.0), np.where(r > 0.0, y / safe, 0.0)
    # pi^{mu nu}/(e + P) from pibar = pi_eta^eta hat/(e + P): tau^2 pi^{eta eta} = pibar (e + P) (V3's map)
    return {"T": HBARC * that / tau, "ux": ur * cx, "uy": ur * cy,
            "pixx": -0.5 * (1.0 + (cx * ur) ** 2) * pb, "piyy": -0.5 * (1.0 + (cy * ur) ** 2) * pb,
            "pixy": -0.5 * cx * cy * ur * ur * pb, "piee": pb}
