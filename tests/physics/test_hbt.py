"""HBT radii of sources whose answer is known (PHYSICS.md 5; spherio_cli.hbt).

- A static Gaussian source emitting at one time: C2 - 1 is exactly Gaussian, R_out = R_side = R_long = R.
- A boost-invariant (Bjorken) source at one tau_f: the longitudinal correlator in closed form (Bessel functions),
  and R_long ~ tau_f sqrt(T/m_T) (Makhlin-Sinyukov) at m_T >> T.
- C2(0) = 2 and 1 <= C2 <= 2 for a chaotic source; the symmetries of C2.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import kv

from spherio_cli.hbt import evghbt
from spherio_cli.hbt.sources import bjorken, static_gaussian
from spherio_cli.state import FreezeoutSurface
from spherio_cli.units import HBARC

TAU_F, T_F, R_T = 8.0, 0.12, 5.0


@pytest.fixture(scope="module")
def static():
    return evghbt(static_gaussian(R=4.0), y_window=0.0, n_phi=2)


@pytest.fixture(scope="module")
def bj():
    return evghbt(bjorken(R=R_T, tau=TAU_F, T=T_F), n_phi=1)


def _zero(result, j=0):
    """Index of q = 0 on the grid (q_o, q_s symmetric, q_l from 0)."""
    return result.q_out.shape[1] // 2, result.q_side.shape[1] // 2, 0


def test_a_static_gaussian_source_gives_r_out_r_side_r_long_equal_to_its_radius(static):
    # The sampled Gaussian's transform is Gaussian up to aliases e^-79 and the fit converges to 1e-8 (its reported
    # errors are ~1e-7 fm): 1e-5 is far inside the 2% the brief allows, and far outside the numerical noise.
    for r in (static.r_out, static.r_side, static.r_long, static.mom_out, static.mom_side, static.mom_long):
        assert np.allclose(r, 4.0, rtol=1e-5, atol=0)
    assert np.allclose(static.lam, 1.0, atol=1e-6)
    assert np.allclose(static.r_os2, 0.0, atol=1e-5)
    assert np.allclose(static.mom_os2, 0.0, atol=1e-10)
    # the fit and the source moments agree (same Gaussian)
    for fit, mom in ((static.r_out, static.mom_out), (static.r_side, static.mom_side),
                     (static.r_long, static.mom_long)):
        assert np.allclose(fit, mom, rtol=1e-5)


def test_the_correlator_of_the_static_source_is_the_gaussian_on_the_whole_grid(static):
    qo, qs, ql = np.meshgrid(static.q_out[0], static.q_side[0], static.q_long[0], indexing="ij")
    exact = 1.0 + np.exp(-(4.0 / HBARC) ** 2 * (qo ** 2 + qs ** 2 + ql ** 2))
    # the lattice ends at 5 R: the Gaussian beyond (P(|x| > 5 sigma) = 6e-7 per axis) is missing, so C2 is the
    # Gaussian's to a few 1e-7 (7e-7 measured)
    assert np.max(np.abs(static.c2[0] - exact)) < 3e-6


def test_c2_is_two_at_q_zero_and_between_one_and_two_for_a_chaotic_source(bj):
    # exact: numerator and denominator are the same sums at q = 0; |I(q)| <= I(0) because S >= 0
    flowing = evghbt(bjorken(R=4.0, tau=6.0, T=0.14, flow=0.6, centre=(1.0, -0.5)), kt=(0.2, 0.5), n_phi=3)
    for res in (bj, flowing):
        for j in range(len(res)):
            assert abs(res.c2[(j, *_zero(res))] - 2.0) < 1e-12
        assert np.all(res.c2 <= 2.0 + 1e-12) and np.all(res.c2 >= 1.0 - 1e-12)


def _exact_long(mt, q_long):
    """Bjorken, no transverse flow, Bose: I(q_l) ~ sum_n n a K_1(r_n)/r_n, r_n = sqrt(n^2 a^2 + (q_l tau)^2),
    a = m_T/T (from int d eta e^{-a cosh eta + i b sinh eta} = 2 K_0(sqrt(a^2 + b^2)), derived in a)."""
    a = mt / T_F
    b = q_long * TAU_F / HBARC
    n = np.arange(1, 80)[:, None]
    rn = np.sqrt((n * a) ** 2 + b ** 2)
    ratio = np.sum(n * a * kv(1, rn) / rn, axis=0) / np.sum(kv(1, n * a))
    curvature = TAU_F * np.sqrt(np.sum(kv(2, n[:, 0] * a) / (n[:, 0] * a)) / np.sum(kv(1, n[:, 0] * a)))
    return 1.0 + ratio ** 2, curvature


def test_the_bjorken_longitudinal_correlator_matches_its_bessel_closed_form(bj):
    # The eta_s Gauss-Legendre integral (32 nodes) converges to 2e-9 (64 nodes: the same; the floor is the e^-20
    # rapidity cut); the moment radius carries the cut's e^-20 tail weighted by sinh^2: 1e-7 relative.
    for j in range(len(bj)):
        io, js, _ = _zero(bj, j)
        exact, curvature = _exact_long(bj.mt[j], bj.q_long[j])
        assert np.max(np.abs(bj.c2[j, io, js, :] - exact)) < 1e-7
        assert bj.mom_long[j] == pytest.approx(curvature, rel=1e-6)
    # transverse: static Gaussian of width R_T, so R_side = R_T in the moments, but for the lattice's end at 5 R_T
    # (the missing tail lowers the variance by 3.4e-6 relative)
    assert np.allclose(bj.mom_side, R_T, rtol=1e-5)
    # the fit's side radius is pulled by the non-Gaussian long shape only slightly (0.2% here)
    assert np.allclose(bj.r_side, R_T, rtol=5e-3)


def test_the_bjorken_r_long_falls_as_makhlin_sinyukov_tau_sqrt_t_over_mt(bj):
    # R_long sqrt(m_T) is constant within 10% over K_T = 0.15 - 0.65 GeV (6% here: the corrections are O(T/m_T),
    # m_T/T = 1.7 - 5.5), and R_long approaches tau_f sqrt(T/m_T) from above as m_T grows (ratio 1.15 -> 1.08).
    scaled = bj.r_long * np.sqrt(bj.mt)
    assert scaled.max() / scaled.min() - 1.0 < 0.10
    ms = TAU_F * np.sqrt(T_F / bj.mt)
    ratio = bj.r_long / ms
    assert np.all(ratio > 1.0) and np.all(ratio < 1.2)
    assert np.all(np.diff(ratio) < 0)
    assert np.all(np.diff(bj.r_long) < 0)


def test_transverse_flow_makes_r_side_fall_with_kt():
    # Flow: the region emitting at K shrinks as K_T grows (the homogeneity length R/sqrt(1 + m_T u'^2 R^2/T ...));
    # without flow R_side is K_T-independent (test above).
    res = evghbt(bjorken(R=4.0, tau=6.0, T=0.14, flow=0.6), kt=(0.2, 0.4, 0.6), n_phi=1)
    assert np.all(np.diff(res.r_side) < 0) and np.all(np.diff(res.mom_side) < 0)
    assert res.r_side[-1] < 0.9 * 4.0


def test_c2_is_symmetric_under_q_to_minus_q_and_side_reflection():
    # q -> -q: I(-q) = I(q)*; checked on the q_l = 0 plane, where both are computed independently. A source
    # symmetric under y -> -y with K along x (n_phi = 1): C2(q_o, -q_s, q_l) = C2(q_o, q_s, q_l) and R_os = 0.
    res = evghbt(bjorken(R=4.0, tau=6.0, T=0.14, flow=0.5, centre=(1.5, 0.0)), kt=(0.3,), n_phi=1)
    c2 = res.c2[0]
    assert np.allclose(c2[:, :, 0], c2[::-1, ::-1, 0], rtol=0, atol=1e-12)
    assert np.allclose(c2, c2[:, ::-1, :], rtol=0, atol=1e-12)
    assert abs(res.mom_os2[0]) < 1e-10 and abs(res.r_os2[0]) < 1e-6


def test_the_radii_do_not_depend_on_where_the_source_sits_or_how_it_is_rotated():
    # |I|^2 is translation invariant (bjorken() moves the points and the flow field together); a rotation by
    # 2 pi/n_phi maps the pair azimuths onto themselves. Only rounding differs: 1e-11.
    kw = {"kt": (0.25, 0.5), "n_phi": 4, "q_max": 0.1}
    src = bjorken(R=4.0, tau=6.0, T=0.14, flow=0.5, centre=(1.5, 0.5))
    ref = evghbt(src, **kw)
    moved = evghbt(bjorken(R=4.0, tau=6.0, T=0.14, flow=0.5, centre=(4.5, -1.5)), **kw)
    assert np.allclose(moved.c2, ref.c2, rtol=0, atol=1e-11)
    assert np.allclose(moved.mom_out, ref.mom_out, rtol=1e-9)
    rot = src.arrays()
    for name, (i, j) in (("xfrs", (1, 2)), ("ufrs", (0, 1))):
        v = rot[name].copy()
        v[:, i], v[:, j] = -rot[name][:, j], rot[name][:, i]  # 90 degrees
        rot[name] = v
    rotated = evghbt(FreezeoutSurface(2, src.tempfzout, **rot), **kw)
    assert np.allclose(rotated.c2, ref.c2, rtol=0, atol=1e-11)
    assert np.allclose(rotated.r_out, ref.r_out, rtol=1e-8)
