"""Cooper-Frye yields per element (weigpr, peso) against brute-force momentum integrals and closed forms.

The reference integrals are independent of the module's rest-frame reduction: they integrate g/(2 pi)^3 d^3p/E
(p.dSigma) f(p.u/T) over lab-frame momenta in the local Cartesian frame of the element (components p^3 = tau p^eta,
Sigma_3 = Sigma_eta/tau, u^3 = tau u^eta), on a tensor grid: polar axis along the spatial part of dSigma, Gauss-
Legendre in cos(theta) split where the sign of p.dSigma can change (panels halving towards both ends of each
range: the |p| of p.dSigma = 0 goes to infinity at the split, and boosted distributions peak at cos = +-1), the
trapezoidal rule in phi (periodic), and composite Gauss-Legendre in |p| up to (max(m, mu) + 50 T)/(u^0 - u_vec.n),
split at the |p| where p.dSigma = 0, on panels halving towards the start of each range (the branch points of E at
|p| = +-i m). Measured on the 8 elements below for pions and protons: the default grid agrees with number_positive
and number_all to 6e-10 at worst (2e-11 for number_all with u.dSigma < 0, where positive and negative parts
cancel), and refining any axis moves it towards them (1e-12), hence the asserted 1e-8 (the brief asked 1e-6).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy import integrate, special

from spherio_cli.emission import weigpr as W
from spherio_cli.emission.weigpr import number_all, number_positive, peso, rest_frame, weigpr
from spherio_cli.hadrons.thermal import BOLTZMANN, BOSE, FERMI, bw_nodes, ideal_gas
from spherio_cli.state import FreezeoutSurface
from spherio_cli.units import HBARC3

pytestmark = pytest.mark.slow  # 7 s on the 2-core CI machine: outside make test-fast

RTOL_BRUTE = 1e-8

PION = (0.138, 1.0, BOSE)
PROTON = (0.938, 2.0, FERMI)
KAON = (0.494, 1.0, BOLTZMANN)


def _u(ux: float, uy: float, tau_ueta: float, tau: float) -> np.ndarray:
    """u^mu contravariant Milne from (u^x, u^y, tau u^eta)."""
    return np.array([np.sqrt(1.0 + ux * ux + uy * uy + tau_ueta**2), ux, uy, tau_ueta / tau])


def _dist(x: np.ndarray, stat: int) -> np.ndarray:
    if stat == BOSE:
        return 1.0 / np.expm1(x)
    if stat == FERMI:
        return special.expit(-x)
    return np.exp(-x)


def _brute(dsigma, u, tau, T, m, g, stat, mu=0.0, part="all", n_c=8, n_cpan=6, n_phi=64, n_pan=8, n_gl=10):
    """g/(2 pi)^3 int d^3p/E w(p.dSigma) f(p.u/T)/(hbar c)^3 on the lab-frame grid of the module docstring;
    w(x) = x (part "all"), max(x, 0) ("positive") or max(-x, 0) ("negative")."""
    ds = np.array([dsigma[0], dsigma[1], dsigma[2], dsigma[3] / tau])
    uc = np.array([u[0], u[1], u[2], u[3] * tau])
    svec = ds[1:]
    smag = np.linalg.norm(svec)
    ez = svec / smag if smag > 0 else np.array([0.0, 0.0, 1.0])
    trial = np.array([1.0, 0.0, 0.0]) if abs(ez[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    ex = np.cross(ez, trial)
    ex /= np.linalg.norm(ex)
    ey = np.cross(ez, ex)
    xg, wg = np.polynomial.legendre.leggauss(n_c)
    xg, wg = 0.5 * (xg + 1.0), 0.5 * wg
    half = 0.5 * 2.0 ** -np.arange(n_cpan, -1, -1.0)
    ce = np.concatenate(([0.0], half, 1.0 - half[-2::-1], [1.0]))  # panels halving towards both ends
    cf = (ce[:-1, None] + np.diff(ce)[:, None] * xg).ravel()  # fractions of a range, graded towards 0
    wf = (np.diff(ce)[:, None] * wg).ravel()
    if smag > abs(ds[0]):  # graded towards c_crit, where the |p| of p.dSigma = 0 goes to infinity
        cc = -ds[0] / smag
        c = np.concatenate([cc - (cc + 1.0) * cf, cc + (1.0 - cc) * cf])
        wc = np.concatenate([(cc + 1.0) * wf, (1.0 - cc) * wf])
    else:
        ue = np.linspace(-1.0, 1.0, 2 * n_cpan + 3)
        c = (ue[:-1, None] + np.diff(ue)[:, None] * xg).ravel()
        wc = (np.diff(ue)[:, None] * wg).ravel()
    phi = 2.0 * np.pi * np.arange(n_phi) / n_phi
    wphi = 2.0 * np.pi / n_phi
    sth = np.sqrt(1.0 - c * c)
    nhat = (sth[:, None, None] * (np.cos(phi)[None, :, None] * ex + np.sin(phi)[None, :, None] * ey)
            + c[:, None, None] * ez)  # (n_c, n_phi, 3)
    kappa = uc[0] - nhat @ uc[1:]
    pmax = (max(m, mu) + 50.0 * T) / kappa  # (n_c, n_phi)
    # |p| where p.dSigma = E Sigma_0 + p |S| c = 0: p/E = v = -Sigma_0/(|S| c)
    with np.errstate(divide="ignore", invalid="ignore"):
        v = -ds[0] / (smag * c)
    kink = (v > 0) & (v < 1) & (m > 0)
    pstar = np.where(kink, m * np.where(kink, v, 0.0) / np.sqrt(1.0 - np.where(kink, v, 0.0) ** 2), np.inf)
    psplit = np.where(pstar[:, None] < pmax, pstar[:, None], 0.5 * pmax)
    xr, wr = np.polynomial.legendre.leggauss(n_gl)
    xr, wr = 0.5 * (xr + 1.0), 0.5 * wr
    fe = np.concatenate(([0.0], 2.0 ** -np.arange(n_pan, -1, -1.0)))  # panels halving towards the range's start
    frac = (fe[:-1, None] + np.diff(fe)[:, None] * xr).ravel()
    wfrac = (np.diff(fe)[:, None] * wr).ravel()
    p = np.concatenate([psplit[..., None] * frac, psplit[..., None] + (pmax - psplit)[..., None] * frac], axis=-1)
    wp = np.concatenate([psplit[..., None] * wfrac, (pmax - psplit)[..., None] * wfrac], axis=-1)
    E = np.sqrt(p * p + m * m)
    pdots = E * ds[0] + p * (smag * c)[:, None, None]
    pdotu = E * uc[0] - p * (nhat @ uc[1:])[..., None]
    w = {"all": pdots, "positive": np.maximum(pdots, 0.0), "negative": np.maximum(-pdots, 0.0)}[part]
    integrand = p * p / E * w * _dist((pdotu - mu) / T, stat)
    total = np.einsum("i,ijk,ijk->", wc, wp, integrand) * wphi
    return g / (2.0 * np.pi) ** 3 * total / HBARC3


# (name, dSigma_mu covariant Milne, u^mu, tau): static and moving, time-like and space-like, 2+1D and 3+1D
ELEMENTS = [
    ("static time-like", np.array([2.0, 0.0, 0.0, 0.0]), _u(0.0, 0.0, 0.0, 1.0), 1.0),
    ("time-like, u_T = 2", np.array([1.5, 0.3, -0.2, 0.0]), _u(2.0 * np.cos(0.4), 2.0 * np.sin(0.4), 0.0, 3.0), 3.0),
    ("space-like at rest", np.array([0.2, 1.0, 0.0, 0.0]), _u(0.0, 0.0, 0.0, 1.0), 1.0),
    ("space-like, u_T = 2 outward", np.array([0.4, 1.3, 0.5, 0.0]), _u(1.8, 0.87, 0.0, 2.0), 2.0),
    ("space-like, u_T = 2 inward", np.array([0.4, 1.3, 0.5, 0.0]), _u(-1.8, -0.87, 0.0, 2.0), 2.0),
    ("3+1D time-like, tau u^eta", np.array([1.2, 0.2, 0.1, 0.9]), _u(0.8, -0.5, 0.7, 2.5), 2.5),
    ("3+1D space-like, tau u^eta", np.array([0.3, -0.6, 0.4, 2.2]), _u(1.5, 1.2, -0.9, 2.5), 2.5),
    ("u.dSigma < 0", np.array([-0.1, 0.8, 0.0, 0.0]), _u(-1.0, 0.0, 0.0, 1.0), 1.0),
]
SPECIES = [("pion", *PION, 0.0), ("proton, mu = 0.3", *PROTON, 0.3), ("kaon Boltzmann", *KAON, 0.1),
           ("massless boson", 0.0, 2.0, BOSE, 0.0)]


@pytest.mark.parametrize("element", ELEMENTS, ids=[e[0] for e in ELEMENTS])
@pytest.mark.parametrize("species", SPECIES, ids=[s[0] for s in SPECIES])
def test_against_brute_force(element, species):
    """number_all ((u.dSigma) n_eq) and number_positive (p.dSigma < 0 clipped) against the lab-frame grid integral
    of p.dSigma f/E and of max(0, p.dSigma) f/E: the grid's own error is below 1e-9 (module docstring), the
    rest-frame quadrature's 2e-14, so 1e-8 has a margin of 10."""
    _, ds, u, tau = element
    _, m, g, stat, mu = species
    T = 0.14
    A, _ = rest_frame(ds, u, tau)
    ref_all = _brute(ds, u, tau, T, m, g, stat, mu, "all")
    ref_pos = _brute(ds, u, tau, T, m, g, stat, mu, "positive")
    assert number_all(A, T, m, g, stat, mu) == pytest.approx(ref_all, rel=RTOL_BRUTE)
    assert number_positive(ds, u, T, m, g, stat, mu, tau=tau) == pytest.approx(ref_pos, rel=RTOL_BRUTE)


def test_brute_force_grid_converged():
    """The reference grid itself, on its worst case: refining cos(theta), the axis that limits it (module docstring),
    changes it by 6e-10 (justifies RTOL_BRUTE); the refined grid agrees with number_positive to 1e-11."""
    _, ds, u, tau = ELEMENTS[6]
    a = _brute(ds, u, tau, 0.14, *PION, 0.0, "positive")
    b = _brute(ds, u, tau, 0.14, *PION, 0.0, "positive", n_c=16, n_cpan=8)
    assert a == pytest.approx(b, rel=1e-8)
    assert number_positive(ds, u, 0.14, *PION, tau=tau) == pytest.approx(b, rel=1e-10)


def _random_elements(rng, n, spacelike, tau=None):
    """n random elements: u with |u_vec| up to 3, dSigma time-like or space-like (``spacelike`` bool or (n,)),
    tau in [0.5, 5] unless given."""
    tau = rng.uniform(0.5, 5.0, n) if tau is None else tau
    uvec = rng.normal(size=(n, 3))
    uvec *= (rng.uniform(0, 3, n) / np.linalg.norm(uvec, axis=1))[:, None]
    u = np.column_stack([np.sqrt(1 + (uvec**2).sum(1)), uvec[:, 0], uvec[:, 1], uvec[:, 2] / tau])
    svec = rng.normal(size=(n, 3))
    s0 = rng.uniform(0.1, 2.0, n)
    lim = np.where(spacelike, rng.uniform(1.01, 5.0, n), rng.uniform(0.0, 0.99, n)) * s0
    svec *= (lim / np.linalg.norm(svec, axis=1))[:, None]
    ds = np.column_stack([s0, svec[:, 0], svec[:, 1], svec[:, 2] * tau])
    return ds, u, tau


def test_timelike_equals_number_all():
    """Time-like dSigma with u.dSigma > 0 (every element of a time-like normal) has no momentum with p.dSigma < 0:
    number_positive == number_all, to rounding (1e-10 asserted, the two share n_eq)."""
    rng = np.random.default_rng(1)
    ds, u, tau = _random_elements(rng, 500, spacelike=False)
    T = rng.uniform(0.1, 0.16, 500)
    A, D = rest_frame(ds, u, tau)
    assert np.all(D <= 0) and np.all(A > 0)
    for m, g, stat in (PION, PROTON, KAON):
        np.testing.assert_allclose(number_positive(ds, u, T, m, g, stat, 0.05, tau=tau),
                                   number_all(A, T, m, g, stat, 0.05), rtol=1e-10)


def test_positive_at_least_all():
    """number_positive >= number_all for every element (space-like, either sign of u.dSigma); the excess is the
    negative contribution, which is > 0 where dSigma is space-like."""
    rng = np.random.default_rng(2)
    ds, u, tau = _random_elements(rng, 400, spacelike=True)
    ds[::3] *= -1.0  # some with u.dSigma < 0
    A, D = rest_frame(ds, u, tau)
    assert np.all(D > 0) and np.any(A < 0)
    for m, g, stat in (PION, PROTON, (0.0, 2.0, BOSE)):
        pos = number_positive(ds, u, 0.15, m, g, stat, tau=tau)
        tot = number_all(A, 0.15, m, g, stat)
        assert np.all(pos >= tot) and np.all(pos > 0)
        # strictly larger unless the excess is below rounding (nearly null dSigma: E* >> T, C ~ exp(-E*/T))
        big = D > 0.1 * A * A
        assert np.all(pos[big] > tot[big])


def test_negative_part_against_brute_force():
    """number_positive - number_all is the clipped negative contribution int max(0, -p.dSigma) f/E (1e-8 as above,
    relative to the positive part)."""
    _, ds, u, tau = ELEMENTS[3]
    neg = _brute(ds, u, tau, 0.15, *PROTON, 0.2, "negative")
    pos = number_positive(ds, u, 0.15, *PROTON, 0.2, tau=tau)
    A, _ = rest_frame(ds, u, tau)
    assert neg > 0
    assert pos - number_all(A, 0.15, *PROTON, 0.2) == pytest.approx(neg, abs=RTOL_BRUTE * pos)


def _quad_excess(alpha, D, T, mu, m, g, stat):
    """C = g/(4 pi^2) int_E*^inf f (p |B| - E alpha)^2/(2 |B|) dE by scipy quad, split at mu and a few T beyond."""
    B = np.sqrt(alpha**2 + D)
    es = m * B / np.sqrt(D)

    def f(E):
        p = np.sqrt(max(E * E - m * m, 0.0))
        return _dist(np.array((E - mu) / T), stat) * (p * B - E * alpha) ** 2 / (2 * B)

    top = max(mu, es)
    edges = sorted({es, *(top + k * T for k in (0, 2, 5, 10, 20, 40, 80))})
    total = sum(integrate.quad(f, a, b, epsabs=0, epsrel=1e-13, limit=400)[0]
                for a, b in itertools.pairwise(edges))
    return g / (4 * np.pi**2) * total / HBARC3


@pytest.mark.parametrize("stat", [BOSE, FERMI, BOLTZMANN])
def test_excess_quadrature_regimes(stat):
    """The 1-d Gauss-Legendre of the excess C (module docstring) against scipy quad of its E-integral from light
    (m/T = 0.01) to heavy (m/T = 30) species, alpha/|B| from 0 to 0.99, bosons near condensation (mu = 0.99 m) and
    degenerate fermions (mu = m + 10 T): 1e-10 asserted (quad reaches ~2e-12 here, the rule 2e-14)."""
    T = 0.15
    for mT in (0.01, 1.0, 30.0):
        m = mT * T
        mus = {BOSE: (0.0, 0.99 * m), FERMI: (0.0, m + 10 * T), BOLTZMANN: (-0.1,)}[stat]
        for ab in (0.0, 0.3, 0.99):
            for mu in mus:
                B = 1.7
                alpha, D = ab * B, B * B * (1 - ab * ab)
                got = W._spacelike(np.array([alpha]), np.array([D]), np.array([B]), np.array([T]), np.array([mu]),
                                   np.array([m]), 3.0, stat)[0]
                assert got == pytest.approx(_quad_excess(alpha, D, T, mu, m, 3.0, stat), rel=1e-10)


def test_massless_closed_form_limit():
    """The massless closed form C = n D^2/(4 |B| (|B| + alpha)^2) is the m -> 0 limit of the quadrature
    (m = 1e-6 GeV: the difference is O(m^2/T^2) ~ 1e-10; 1e-8 asserted)."""
    ds = np.array([0.5, 1.2, -0.4, 0.0])
    u = _u(0.9, 0.3, 0.0, 1.0)
    for stat in (FERMI, BOLTZMANN):
        assert number_positive(ds, u, 0.15, 0.0, 2.0, stat) == pytest.approx(
            number_positive(ds, u, 0.15, 1e-6, 2.0, stat), rel=1e-8)


def test_boltzmann_closed_form():
    """A time-like element at rest, dSigma = (V, 0, 0, 0): the Boltzmann yield is V g m^2 T K2(m/T)/(2 pi^2)/(hbar c)^3
    (1e-13: ideal_gas's series is exact to rounding); Bose and Fermi approach it at large z = m/T, their relative
    difference being about the k = 2 term, K2(2z)/(2 K2(z)) ~ 7e-10 at z = 20 (1e-8 asserted)."""
    V, T, g = 3.0, 0.12, 4.0
    ds, u = np.array([V, 0.0, 0.0, 0.0]), _u(0.0, 0.0, 0.0, 1.0)
    for z in (1.0, 5.0, 20.0):
        m = z * T
        closed = V * g * m * m * T * special.kn(2, z) / (2 * np.pi**2) / HBARC3
        assert number_positive(ds, u, T, m, g, BOLTZMANN) == pytest.approx(closed, rel=1e-13)
    m = 20 * T
    closed = V * g * m * m * T * special.kn(2, 20.0) / (2 * np.pi**2) / HBARC3
    for stat in (BOSE, FERMI):
        assert number_positive(ds, u, T, m, g, stat) == pytest.approx(closed, rel=1e-8)


@pytest.mark.parametrize("element", [ELEMENTS[1], ELEMENTS[2], ELEMENTS[3]], ids=lambda e: e[0])
def test_quantum_statistics_direction(element):
    """f_Bose > f_Boltzmann > f_Fermi pointwise, so the yields are ordered the same way (both integrals have
    non-negative weights in the clipped case), and the Bose excess over Boltzmann in number_all is at least its
    k = 2 Bessel term g m^2 T K2(2m/T)/(2 pi^2 2) (u.dSigma)/(hbar c)^3."""
    _, ds, u, tau = element
    T, m, g = 0.15, 0.138, 3.0
    A, _ = rest_frame(ds, u, tau)
    pos = {s: number_positive(ds, u, T, m, g, s, tau=tau) for s in (BOSE, BOLTZMANN, FERMI)}
    tot = {s: number_all(A, T, m, g, s) for s in (BOSE, BOLTZMANN, FERMI)}
    assert pos[BOSE] > pos[BOLTZMANN] > pos[FERMI] > 0
    assert tot[BOSE] > tot[BOLTZMANN] > tot[FERMI] > 0
    k2term = A * g * m * m * T * special.kn(2, 2 * m / T) / (2 * np.pi**2 * 2) / HBARC3
    assert tot[BOSE] - tot[BOLTZMANN] > k2term
    assert tot[BOLTZMANN] - tot[FERMI] > k2term * 0.5


def test_static_box():
    """A static box, dSigma = (V, 0, 0, 0) and u = (1, 0, 0, 0): both numbers are V n_eq (1e-14)."""
    V, T, mu = 125.0, 0.15, 0.2
    for m, g, stat in (PION, PROTON, KAON):
        n = ideal_gas(m, g, stat, T, mu if stat != BOSE else 0.0).n
        mm = mu if stat != BOSE else 0.0
        got = number_positive([V, 0, 0, 0], [1, 0, 0, 0], T, m, g, stat, mm)
        assert got == pytest.approx(V * n, rel=1e-14)
        assert number_all(V, T, m, g, stat, mm) == pytest.approx(V * n, rel=1e-14)


def _surface(ds_normal, u, tau, T, nu_over_s, mfrs=0.0, msfrs=0.0, dim=3):
    """A FreezeoutSurface with unit normals n_mu (covariant Milne), u^mu and sfrs = (nu/s) n_mu/(n.u)."""
    n = len(tau)
    u = np.asarray(u)
    ufrs = np.column_stack([u[:, 1], u[:, 2], u[:, 3] * tau])
    nrm = np.asarray(ds_normal)
    nu_ = np.einsum("ij,ij->i", nrm, u)
    s = np.full(n, 5.0)
    z, z4, z3 = np.zeros(n), np.zeros((n, 4)), np.zeros((n, 3))
    xfrs = np.column_stack([tau, z, z, z])
    return FreezeoutSurface(
        dim=dim, tempfzout=float(np.mean(T)), xfrs=xfrs, ufrs=ufrs, snfz=nu_over_s * s, bnfz=z, ssfz=s, bbfz=z,
        edfz=z, prfz=z, tempfz=np.broadcast_to(T, (n,)), mfrs=np.broadcast_to(mfrs, (n,)),
        msfrs=np.broadcast_to(msfrs, (n,)), nrfz=nrm, sfrs=nu_over_s[:, None] * nrm / nu_[:, None], ppfz=z,
        kind=np.zeros(n, np.int8), ident=np.arange(n), hasxn=np.zeros(n, bool), xfrsxn=z4, ufrsxn=z3,
        tempfrsxn=z, mfrsxn=z, msfrsxn=z, nrfzxn=z4, sfrsxn=z4)


def test_surface_sum_uniform_T():
    """PHYSICS.md 2.1's unit test: over a surface at uniform T, sum_i number_all = (sum_i u.dSigma_i) n_eq =
    (sum_i nu_i/s_i) n_eq = sum_i peso (1e-12, rounding of the sums)."""
    rng = np.random.default_rng(3)
    n = 300
    tau = rng.uniform(1.0, 8.0, n)
    normals, u, _ = _random_elements(rng, n, rng.uniform(size=n) < 0.3, tau=tau)
    _, D = rest_frame(normals, u, tau)
    normals /= np.sqrt(np.abs(D))[:, None]  # unit normals
    nu_s = rng.uniform(0.5, 3.0, n)
    surf = _surface(normals, u, tau, 0.14, nu_s, mfrs=0.25)
    A, _ = rest_frame(surf.sfrs, surf.u_contravariant, tau)
    np.testing.assert_allclose(A, nu_s, rtol=1e-12)
    n_eq = ideal_gas(*PROTON, 0.14, 0.25).n
    total = number_all(A, 0.14, *PROTON, 0.25).sum()
    assert total == pytest.approx(nu_s.sum() * n_eq, rel=1e-12)
    assert peso(surf, *PROTON, B=1).sum() == pytest.approx(total, rel=1e-12)
    assert weigpr(surf, *PROTON, B=1).sum() > total


def test_weigpr_and_peso():
    """peso (nu/s) n_eq equals weigpr on time-like elements at rest and, since u.dSigma = nu/s by construction of
    sfrs, on moving time-like ones too (1e-12); on space-like moving elements weigpr exceeds peso by the clipped
    negative contribution (brute force, 1e-8). mu=None takes mu = B mfrs + S msfrs."""
    tau = np.array([1.0, 2.0, 2.0, 2.0])
    u = np.array([_u(0, 0, 0, 1.0), _u(0, 0, 0, 2.0), _u(1.5, -1.0, 0.5, 2.0), _u(1.8, 0.87, 0.0, 2.0)])
    normals = np.array([[1.0, 0, 0, 0], [1.0, 0, 0, 0], [1.2, 0.5, 0.2, 0.6], [0.3, 1.3, 0.5, 0.0]])
    normals /= np.sqrt(np.abs(normals[:, 0] ** 2 - normals[:, 1] ** 2 - normals[:, 2] ** 2
                              - normals[:, 3] ** 2 / tau**2))[:, None]
    nu_s = np.array([2.0, 1.0, 1.5, 0.7])
    surf = _surface(normals, u, tau, 0.15, nu_s, mfrs=0.3, msfrs=0.1)
    m, g, stat = 1.116, 2.0, FERMI  # Lambda: B = 1, S = -1, mu = mu_B - mu_S
    w = weigpr(surf, m, g, stat, B=1, S=-1)
    p = peso(surf, m, g, stat, B=1, S=-1)
    np.testing.assert_allclose(w[:3], p[:3], rtol=1e-12)
    assert w[3] > p[3]
    neg = _brute(surf.sfrs[3], surf.u_contravariant[3], tau[3], 0.15, m, g, stat, 0.2, "negative")
    assert w[3] - p[3] == pytest.approx(neg, abs=RTOL_BRUTE * w[3])
    np.testing.assert_allclose(p, nu_s * ideal_gas(m, g, stat, 0.15, 0.2).n, rtol=1e-14)
    np.testing.assert_allclose(weigpr(surf, m, g, stat, mu=0.2), w, rtol=1e-14)  # 0.3 - 0.1 != 0.2
    np.testing.assert_allclose(
        w, number_positive(surf.sfrs, surf.u_contravariant, 0.15, m, g, stat, 0.2, tau=tau), rtol=1e-14)


def test_boost_invariant_dn_dy():
    """2+1D: an element's dSigma per unit eta_s gives dN/dy. The boost-invariant Boltzmann formula of PHYSICS.md 2.1,
    dN/(dy d^2p_T) = g/(2 pi)^3 2 e^(p_T.u_T/T) [m_T S_tau K1(m_T u^tau/T) + p_T.S_T K0(m_T u^tau/T)], integrated over
    p_T on a fine polar grid (converged to ~1e-12), equals number_all (1e-9)."""
    ds, u, T, m, g = np.array([1.1, 0.6, -0.3, 0.0]), _u(1.2, 0.7, 0.0, 4.0), 0.14, 0.494, 1.0
    xr, wr = np.polynomial.legendre.leggauss(24)
    edges = np.linspace(0.0, 12.0, 25)
    pt = (edges[:-1, None] + 0.25 * (xr + 1)).ravel()
    wpt = np.tile(0.25 * wr, 24)
    phi = 2 * np.pi * np.arange(128) / 128
    px, py = pt[:, None] * np.cos(phi), pt[:, None] * np.sin(phi)
    mt = np.sqrt(pt * pt + m * m)[:, None]
    a = mt * u[0] / T
    expo = (px * u[1] + py * u[2]) / T - a  # K_nu(a) = kve(a) e^(-a)
    spec = 2 * np.exp(expo) * (mt * ds[0] * special.k1e(a) + (px * ds[1] + py * ds[2]) * special.k0e(a))
    dndy = g / (2 * np.pi) ** 3 * np.sum(wpt[:, None] * pt[:, None] * spec) * (2 * np.pi / 128) / HBARC3
    A, _ = rest_frame(ds, u, 4.0)
    assert number_all(A, T, m, g, BOLTZMANN) == pytest.approx(dndy, rel=1e-9)


def test_errors_and_shapes():
    """u must be normalised; scalars and (N, 4) inputs broadcast; the result has the leading shape."""
    with pytest.raises(ValueError, match="unit time-like"):
        number_positive([1, 0, 0, 0], [1, 0.5, 0, 0], 0.15, *PION)
    with pytest.raises(ValueError, match="4 components"):
        rest_frame([1, 0, 0], [1, 0, 0])
    out = number_positive(np.array([[1.0, 0, 0, 0], [0.1, 1.0, 0, 0]]), [1.0, 0, 0, 0], [0.12, 0.15], *PION)
    assert out.shape == (2,)
    assert np.shape(number_positive([0.1, 1.0, 0, 0], [1.0, 0, 0, 0], 0.15, *PION)) == ()


def test_the_table_of_a_shared_temperature_equals_the_quadrature():
    """Many space-like elements at one (T, mu) (a thermal surface) take C = |B| c(|A|/|B|) from a Chebyshev table
    (weigpr.TABLE_NODES): it equals the element-by-element quadrature to 1e-9 of the yield."""
    rng = np.random.default_rng(5)
    ds, u, tau = _random_elements(rng, 600, spacelike=True)
    A, D = rest_frame(ds, u, tau)
    alpha = np.abs(A)
    Bm = np.sqrt(alpha * alpha + D)
    for m, g, stat in (PION, PROTON):
        T, mu = np.full(A.size, 0.135), np.full(A.size, 0.05)
        tabled = W._spacelike_shared(alpha, D, Bm, T, mu, np.array([m]), np.ones(1), g, stat)
        direct = W._spacelike(alpha, D, Bm, T, mu, np.full(A.size, m), g, stat)
        scale = np.maximum(np.abs(A), Bm) * ideal_gas(m, g, stat, 0.135, 0.05).n
        assert np.max(np.abs(tabled - direct) / scale) < 1e-9


@pytest.mark.parametrize("spread", [0.03, 0.2])
@pytest.mark.parametrize("every", [1, 3])
def test_the_table_of_a_shared_temperature_and_many_chemical_potentials_equals_the_quadrature(spread, every):
    """A thermal surface in partial chemical equilibrium: one T, every element (``every`` 1) or one in three above
    the others' common mu, spread over ``spread`` GeV. The first takes a table over mu too (weigpr.MU_NODES, the
    fugacity factored out), the second a table at the common mu and the quadrature for the others
    (weigpr.TABLE_COST); both equal the element-by-element quadrature to 1e-9 of the yield (measured 2.1e-11 for
    pions, 1e-14 for the others on the default job's surface), a Breit-Wigner resonance's average included."""
    rng = np.random.default_rng(7)
    ds, u, tau = _random_elements(rng, 3000, spacelike=True)
    A, D = rest_frame(ds, u, tau)
    alpha = np.abs(A)
    Bm = np.sqrt(alpha * alpha + D)
    T = np.full(A.size, 0.135)
    rho, rho_w = bw_nodes(0.775, 0.149, 0.28, 12)
    for masses, weights, g, stat, base in ((np.array([0.138]), np.ones(1), 1.0, BOSE, 0.0),
                                           (np.array([0.938]), np.ones(1), 2.0, FERMI, 0.3),
                                           (np.array([1.5]), np.ones(1), 1.0, BOLTZMANN, 0.1),
                                           (rho, rho_w, 3.0, BOSE, 0.0)):
        mu = np.full(A.size, base)
        mu[::every] += rng.uniform(0.0, spread if masses[0] > 0.2 else min(spread, 0.1), mu[::every].size)
        tabled = W._spacelike_shared(alpha, D, Bm, T, mu, masses, weights, g, stat)
        direct = sum(w * W._spacelike(alpha, D, Bm, T, mu, np.full(A.size, m), g, stat)
                     for m, w in zip(masses, weights, strict=True))
        scale = np.maximum(np.abs(A), Bm) * ideal_gas(float(masses[0]), g, stat, T, mu).n
        assert np.max(np.abs(tabled - direct) / scale) < 1e-9, (masses[0], stat)
