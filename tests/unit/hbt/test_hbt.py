"""spherio_cli.hbt pieces: fndk, raplist, the fit, the emission weights, HBTResult's outputs, plot_radii."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import kv

from spherio_cli.errors import UserError
from spherio_cli.hbt import HBTResult, evghbt, fit_gaussian, fndk, raplist
from spherio_cli.hbt.fit import PARAMS, gaussian
from spherio_cli.hbt.sources import bjorken, static_gaussian, surface_from
from spherio_cli.state import FreezeoutSurface
from spherio_cli.units import HBARC3


@pytest.fixture(scope="module")
def small():
    """A 3+1D Gaussian source with pair rapidities (n_y = 3) and azimuths."""
    return evghbt(static_gaussian(R=3.0, reach=4.0, a_over_R=0.6), kt=(0.2, 0.5), n_phi=2)


def test_fndk_lays_out_azimuths_and_rapidities_with_weights_summing_to_one_per_bin():
    p = fndk((0.2, 0.4), n_phi=4, y_window=0.5, n_y=3)
    assert len(p) == 2 * 4 * 3
    for j in range(2):
        sel = p.bin == j
        assert np.sum(p.weight[sel]) == pytest.approx(1.0, abs=1e-15)
        assert np.all(p.kt[sel] == (0.2, 0.4)[j])
    assert set(np.round(p.phi, 12)) == set(np.round(np.pi / 2 * np.arange(4), 12))
    assert np.all(np.abs(p.y) <= 0.5) and np.sum(p.weight * p.y) == pytest.approx(0.0, abs=1e-15)
    one = fndk((0.3,), n_phi=1, y_window=0.5, boost_invariant=True)
    assert len(one) == 1 and one.phi[0] == 0.0 and one.y[0] == 0.0 and one.weight[0] == 1.0
    assert np.all(fndk((0.3,), n_phi=2, y_window=0.0, n_y=5).y == 0.0)
    for bad in ((), (0.0,), (-0.1,), (np.nan,)):
        with pytest.raises(ValueError):
            fndk(bad)


def test_raplist_gives_the_elements_within_the_reach_of_each_pair_rapidity():
    rng = np.random.default_rng(3)
    alpha = np.sort(rng.normal(0.0, 2.0, 500))
    y = np.array([-1.0, 0.0, 0.3, 4.0])
    reach = np.array([0.5, 1.0, 2.0, 0.1])
    lo, hi = raplist(alpha, y, reach)
    for k in range(y.size):
        inside = np.flatnonzero(np.abs(alpha - y[k]) <= reach[k])
        assert np.array_equal(np.arange(lo[k], hi[k]), inside)


def test_the_gaussian_fit_recovers_known_parameters_including_r_os_and_lambda():
    true = np.array([0.7, 6.0, 4.5, 3.0, -2.0])
    qo = np.linspace(-0.08, 0.08, 11)
    qs = np.linspace(-0.1, 0.1, 11)
    ql = np.linspace(0.0, 0.12, 6)
    c2 = gaussian(true, *np.meshgrid(qo, qs, ql, indexing="ij"))
    par, err = fit_gaussian(qo, qs, ql, c2, guess=np.array([30.0, 25.0, 10.0, 0.0]))
    assert np.allclose(par, true, rtol=1e-8, atol=1e-8)  # exact data: the fit converges to rounding
    assert np.all(err < 1e-6)
    assert PARAMS == ("lambda", "r_out", "r_side", "r_long", "r_os2")


def test_the_spectrum_is_the_cooper_frye_one_of_a_bjorken_source():
    # dN/dY d^2K_T = g/(2 pi)^3 tau A 2 m_T sum_n K_1(n m_T/T)/(hbar c)^3 (Bose; PHYSICS.md 2.1), A = sum of the
    # lattice cells' Gaussian weights; the eta_s quadrature reaches 1e-9.
    src = bjorken(R=3.0, tau=5.0, T=0.13)
    res = evghbt(src, kt=(0.2, 0.6), n_phi=1, fit=False)
    area = np.sum(src.sfrs[:, 0]) / 5.0
    n = np.arange(1, 80)
    exact = [5.0 * area * 2 * mt * np.sum(kv(1, n * mt / 0.13)) / (2 * np.pi) ** 3 / HBARC3 for mt in res.mt]
    assert np.allclose(res.spectrum, exact, rtol=1e-8)
    assert np.all(np.isnan(res.r_out))  # fit=False


def _with(surface: FreezeoutSurface, extra: FreezeoutSurface) -> FreezeoutSurface:
    return FreezeoutSurface.concatenate([surface, extra])


def test_negative_k_dot_dsigma_is_clipped():
    # space-like elements whose normal points against K (K along +x, dSigma_x > 0 means K.dSigma = K_x dSigma_x;
    # here dSigma_x < 0 and dSigma_tau = 0): they emit nothing at K, so C2 and the radii are unchanged
    src = bjorken(R=3.0, tau=5.0, T=0.13)
    n = 20
    xf = np.column_stack([np.full(n, 5.0), np.linspace(-3, 3, n), np.zeros(n), np.zeros(n)])
    sf = np.column_stack([np.zeros(n), np.full(n, -50.0), np.zeros(n), np.zeros(n)])
    bad = surface_from(2, xf, np.zeros((n, 3)), sf, 0.13)
    kw = {"kt": (0.3,), "n_phi": 1, "q_max": 0.08}
    ref, clipped = evghbt(src, **kw), evghbt(_with(src, bad), **kw)
    assert np.array_equal(clipped.c2, ref.c2) and np.array_equal(clipped.mom_out, ref.mom_out)
    with pytest.raises(ValueError, match="no emission"):
        evghbt(bad, **kw)


def test_continuous_emission_elements_weigh_like_the_others():
    src = bjorken(R=3.0, tau=5.0, T=0.13)
    arr = src.arrays()
    arr["kind"] = np.full(len(src), 2, np.int8)
    arr["ppfz"] = np.full(len(src), 0.3)
    ce = FreezeoutSurface(2, src.tempfzout, **arr)
    kw = {"kt": (0.3,), "n_phi": 1, "q_max": 0.08, "fit": False}
    assert np.array_equal(evghbt(ce, **kw).c2, evghbt(src, **kw).c2)


def test_elements_far_in_rapidity_are_left_out_by_raplist(small):
    # a copy of the source moved to eta_s = 8 with fluid rapidity 8: e^-(m_T (cosh 8 - 1)/T) = 0 at |Y| <= 0.5
    src = static_gaussian(R=3.0, reach=4.0, a_over_R=0.6)
    far = src.arrays()
    far["xfrs"] = far["xfrs"].copy()
    far["xfrs"][:, 3] += 8.0
    far["ufrs"] = np.zeros_like(far["ufrs"])
    both = _with(src, FreezeoutSurface(3, src.tempfzout, **far))
    res = evghbt(both, kt=(0.2, 0.5), n_phi=2)
    assert np.array_equal(res.elements, small.elements)
    assert np.array_equal(res.c2, small.c2)
    assert np.all(res.elements == len(src))  # every element of the source itself is within reach (|alpha| < 0.4)


def test_hbt_result_arrays_attributes_and_table(small):
    arr = small.arrays()
    assert tuple(arr) == HBTResult.ARRAYS
    assert all(a.dtype == np.float64 for a in arr.values())
    assert arr["kt"].shape == (2,) and arr["c2"].shape == (2, 11, 11, 6)
    assert arr["q_out"].shape == (2, 11) and arr["q_long"].shape == (2, 6) and np.all(arr["q_long"] >= 0)
    att = small.attributes()
    assert att["m"] == pytest.approx(0.13957) and att["dim"] == 3 and att["n_y"] == 3 and att["n_phi"] == 2
    lines = small.table().splitlines()
    assert lines[0].startswith("#") and "KT[GeV]" in lines[1] and "Rout[fm]" in lines[1]
    assert "Ros2[fm^2]" in lines[1] and "Rlong_mom[fm]" in lines[1]
    assert len(lines) == 2 + len(small)
    assert float(lines[2].split()[0]) == pytest.approx(0.2)
    assert float(lines[3].split()[4]) == pytest.approx(small.r_out[1], rel=1e-4)


def test_bad_surfaces_and_settings_are_refused():
    src = bjorken(R=3.0, tau=5.0, T=0.13)
    with pytest.raises(ValueError, match="no element"):
        evghbt(FreezeoutSurface.empty(3, 0.13))
    arr = src.arrays()
    with pytest.raises(ValueError, match="dim"):
        evghbt(FreezeoutSurface(1, 0.13, **arr))
    for kw in ({"m": 0.0}, {"stat": 2}, {"n_q": 0}, {"q_max": -1.0}, {"kt": (0.1, -0.2)}, {"y_window": -1.0}):
        with pytest.raises(ValueError):
            evghbt(src, **kw)


def test_plot_radii_writes_png_and_pdf(small, tmp_path):
    from spherio_cli.analysis.hbt_plots import plot_radii

    for name in ("radii.png", "radii.pdf"):
        out = plot_radii(small.arrays(), tmp_path / name, title="test")
        assert out.stat().st_size > 1000
    assert (tmp_path / "radii.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "radii.pdf").read_bytes()[:4] == b"%PDF"
    with pytest.raises(UserError):
        plot_radii(small.arrays(), tmp_path / "radii.nope")
    with pytest.raises(UserError):
        plot_radii({"kt": small.kt}, tmp_path / "x.png")
