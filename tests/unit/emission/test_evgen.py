"""setevg() yields (exact, peso, setfac, the hadronic-phase factor, 2+1D window) and evgen()'s output contract."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.emission.evgen import STATS, _bw_ratio, breit_wigner, evgen, rest_frame_dsigma
from spherio_cli.emission.setevg import phase_factor, setevg, setfac
from spherio_cli.emission.weigpr import number_positive, rest_frame
from spherio_cli.hadrons.excluded import ev_hrg
from spherio_cli.hadrons.species import load_species
from spherio_cli.hadrons.thermal import hrg, ideal_gas
from spherio_cli.state import FreezeoutSurface

T0 = 0.150
TAB = load_species()


def surface(dsigma, u, T=T0, dim=3, tau=None, eta=None, s=1.0, muB=0.0):
    """Elements with covariant dSigma (n, 4), flow (n, 3) = (u^x, u^y, tau u^eta)."""
    ds = np.atleast_2d(np.asarray(dsigma, float))
    n = ds.shape[0]
    uf = np.broadcast_to(np.asarray(u, float), (n, 3)).copy()
    z = np.zeros(n)
    tau = np.ones(n) if tau is None else np.broadcast_to(np.asarray(tau, float), (n,))
    eta = z if eta is None else np.broadcast_to(np.asarray(eta, float), (n,))
    gam = np.sqrt(1.0 + np.sum(uf**2, axis=1))
    uds = gam * ds[:, 0] + uf[:, 0] * ds[:, 1] + uf[:, 1] * ds[:, 2] + uf[:, 2] * ds[:, 3] / tau
    x = np.linspace(-2.0, 2.0, n)
    arrays = dict(xfrs=np.column_stack([tau, x, -x, eta]), ufrs=uf, snfz=s * uds, bnfz=z, ssfz=np.full(n, s),
                  bbfz=z, edfz=z, prfz=z, tempfz=np.broadcast_to(np.asarray(T, float), (n,)).copy(),
                  mfrs=np.full(n, muB), msfrs=z, nrfz=np.tile([1.0, 0, 0, 0], (n, 1)), sfrs=ds, ppfz=z,
                  kind=np.zeros(n, np.int8), ident=np.arange(7, 7 + n), hasxn=np.zeros(n, bool),
                  xfrsxn=np.zeros((n, 4)), ufrsxn=np.zeros((n, 3)), tempfrsxn=z, mfrsxn=z, msfrsxn=z,
                  nrfzxn=np.zeros((n, 4)), sfrsxn=np.zeros((n, 4)))
    return FreezeoutSurface(dim, T0, **arrays)


def n_eq(pdg, T=T0, mu=0.0):
    i = TAB.index(pdg)
    return float(ideal_gas(TAB.mass[i], TAB.g[i], TAB.stat[i], T, mu).n)


MIXED = surface([[3.0, 0, 0, 0], [2.0, 0.5, 0, 0], [1.0, -2.0, 0.5, 0], [0.5, 0.2, 0.1, 0.3]],
                [[0, 0, 0], [0.8, 0.3, 0], [1.0, 0.0, 0.2], [0.1, -0.2, 0.4]], tau=[1.0, 2.0, 3.0, 1.5],
                eta=[0.0, 0.3, -0.5, 1.0], muB=0.1)


def test_static_box_yields_are_v_neq():
    V = np.array([1.0, 2.0, 5.0])
    surf = surface(np.column_stack([V, 0 * V, 0 * V, 0 * V]), (0, 0, 0))
    for approx in (False, True):
        y = setevg(surf, TAB, approx=approx)
        for pdg in (211, 321, 2212, 113):
            i = TAB.index(pdg)
            assert np.isclose(y.total[i], V.sum() * n_eq(pdg), rtol=1e-12)
            assert np.allclose(y.element_yields(i), V * n_eq(pdg), rtol=1e-12)
        assert y.total[TAB.index(22)] == 0.0
        assert np.allclose(y.cumulative[:, -1], y.total)
        assert np.isclose(y.per_element.sum(), y.total.sum(), rtol=1e-12)
        assert np.allclose(y.per_element, V * hrg(T0, table=TAB).n, rtol=1e-12)


def test_window_of_a_boost_invariant_surface():
    surf2 = surface([[2.0, 0, 0, 0]], (0.3, 0, 0), dim=2)
    surf3 = surface([[2.0, 0, 0, 0]], (0.3, 0, 0), dim=3)
    y2, y3 = setevg(surf2, TAB, ywindow=2.5), setevg(surf3, TAB, ywindow=2.5)
    assert np.allclose(y2.total, 5.0 * y3.total, rtol=1e-14)
    with pytest.raises(ValueError):
        setevg(surf2, TAB, ywindow=0.0)


def test_exact_and_peso_differ_only_on_spacelike_elements():
    exact, approx = setevg(MIXED, TAB), setevg(MIXED, TAB, approx=True)
    _, D = rest_frame(MIXED.sfrs, MIXED.u_contravariant, MIXED.xfrs[:, 0])
    space = D > 0
    assert space.any() and (~space).any()
    for pdg in (211, -321, 2212, -2212):
        i = TAB.index(pdg)
        we, wa = exact.element_yields(i), approx.element_yields(i)
        assert np.allclose(we[~space], wa[~space], rtol=1e-12)
        assert np.all(we[space] > wa[space] * (1 + 1e-6))
        m, g, stat, b = TAB.mass[i], TAB.g[i], TAB.stat[i], TAB.B[i]
        want = number_positive(MIXED.sfrs, MIXED.u_contravariant, MIXED.tempfz, m, g, stat, b * MIXED.mfrs,
                               tau=MIXED.xfrs[:, 0])
        assert np.allclose(we, want, rtol=1e-13)


def test_setfac_excluded_volume():
    v = 0.5
    surf = surface([[2.0, 0, 0, 0], [1.0, 0, 0, 0]], (0, 0, 0), T=[0.15, 0.13], muB=0.2)
    fac, shift = setfac(surf, TAB, v)
    ev = ev_hrg(surf.tempfz, surf.mfrs, surf.msfrs, v=v, table=TAB)
    assert np.allclose(fac, 1 / ev.denom) and np.all(fac < 1) and np.allclose(shift, -v * ev.P)
    y = setevg(surf, TAB, v=v)
    assert np.allclose(y.per_element, surf.sfrs[:, 0] * ev.n, rtol=1e-10)  # the excluded-volume densities
    nb = np.sum(TAB.B[:, None] * np.diff(y.cumulative, axis=1, prepend=0.0), axis=0)
    assert np.allclose(nb, surf.sfrs[:, 0] * ev.nB, rtol=1e-10)
    f0, s0 = setfac(surf, TAB, 0.0)
    assert np.all(f0 == 1.0) and np.all(s0 == 0.0)
    with pytest.raises(ValueError):
        setfac(surf, TAB, -1.0)


def test_correction_for_elements_not_in_the_hadronic_phase():
    T = np.array([0.14, 0.17, 0.20])
    sH = hrg(T, table=TAB).s
    surf = surface(np.tile([1.0, 0, 0, 0], (3, 1)), (0, 0, 0), T=T, s=3.0 * sH)
    assert np.all(phase_factor(surf, TAB, None) == 1.0)
    fac = phase_factor(surf, TAB, 0.16)
    assert np.allclose(fac, [1.0, 3.0, 3.0])
    plain, corr = setevg(surf, TAB), setevg(surf, TAB, t_hadronic=0.16)
    assert np.allclose(corr.per_element, plain.per_element * fac) and np.allclose(corr.factor, fac)
    # the corrected hadrons carry the element's entropy: sum_i s_i V = s_fluid V for the hot elements
    assert np.allclose(corr.per_element[1:] / plain.per_element[1:], surf.ssfz[1:] / sH[1:])


def test_rest_frame_dsigma_matches_weigpr():
    rf = rest_frame_dsigma(MIXED)
    A, D = rest_frame(MIXED.sfrs, MIXED.u_contravariant, MIXED.xfrs[:, 0])
    assert np.allclose(rf[:, 0], A, rtol=1e-13)
    assert np.allclose(np.sum(rf[:, 1:] ** 2, axis=1) - rf[:, 0] ** 2, D, rtol=1e-12, atol=1e-14)
    # a static element: dSigma_mu = (V, 0, 0, 0) -> (V, 0, 0, 0); an element at rest with a spatial normal
    static = surface([[1.0, 0.5, 0.0, 0.0]], (0, 0, 0))
    assert np.allclose(rest_frame_dsigma(static), [[1.0, -0.5, 0.0, 0.0]])


def test_breit_wigner_bound_holds_on_a_dense_grid():
    mmin, mmax, bound, has = breit_wigner(TAB)
    assert has[TAB.index(113)] and not has[TAB.index(211)] and not has[TAB.index(2212)]
    assert np.all(mmin[~has] == TAB.mass[~has]) and np.all(mmin[has] >= TAB.threshold[has])
    for i in np.flatnonzero(has):
        m = np.linspace(mmin[i], mmax[i], 200001)
        assert np.max(_bw_ratio(m, TAB.mass[i], TAB.width[i], mmin[i])) <= bound[i]


def test_evgen_output_contract_and_reproducibility():
    surf = surface(MIXED.sfrs * 200.0, MIXED.ufrs, tau=MIXED.xfrs[:, 0], eta=MIXED.xfrs[:, 3], muB=0.1)
    y = setevg(surf, TAB)
    st: dict[str, int] = {}
    h = evgen(surf, TAB, y, np.random.default_rng(42), stats=st)
    h2 = evgen(surf, TAB, y, np.random.default_rng(42))
    h3 = evgen(surf, TAB, y, np.random.default_rng(43))
    assert len(h) > 100
    for name in ("pdg", "x", "p", "mass", "source"):
        assert np.array_equal(getattr(h, name), getattr(h2, name))
    assert len(h3) != len(h) or not np.array_equal(h3.p, h.p)
    assert np.all(h.parent == -1) and not h.decayed.any()
    assert set(st) == set(STATS) and st["hadrons"] == len(h) and st["gave_up"] == 0 and st["bw_overflow"] == 0
    assert st["candidates"] == len(h) + st["rejected_envelope"] + st["rejected_statistics"] + st["rejected_dsigma"]
    assert np.allclose(h.p[:, 0] ** 2 - np.sum(h.p[:, 1:] ** 2, axis=1), h.mass**2, atol=1e-9)
    assert np.all(h.p[:, 0] > 0)
    # positions: the emitting element's point, Cartesian
    e = h.source - 7
    assert np.all((e >= 0) & (e < len(surf)))
    tau, eta = surf.xfrs[e, 0], surf.xfrs[e, 3]
    assert np.allclose(h.x, np.column_stack([tau * np.cosh(eta), surf.xfrs[e, 1], surf.xfrs[e, 2],
                                             tau * np.sinh(eta)]))
    # p.dSigma >= 0 for every hadron (Cartesian dSigma at the element's eta_s)
    ds = surf.sfrs[e]
    sig_t = ds[:, 0] * np.cosh(eta) - ds[:, 3] / tau * np.sinh(eta)
    sig_z = -ds[:, 0] * np.sinh(eta) + ds[:, 3] / tau * np.cosh(eta)
    assert np.all(h.p[:, 0] * sig_t + h.p[:, 1] * ds[:, 1] + h.p[:, 2] * ds[:, 2] + h.p[:, 3] * sig_z >= 0)
    # pole masses for stable species, Breit-Wigner range for resonances
    mmin, mmax, _, has = breit_wigner(TAB)
    rows = np.array([TAB.index(p) for p in h.pdg])
    assert np.all((h.mass >= mmin[rows] - 1e-15) & (h.mass <= mmax[rows] + 1e-15))
    assert np.all(h.mass[~has[rows]] == TAB.mass[rows[~has[rows]]])


def test_evgen_2d_window_and_errors():
    surf = surface([[5.0, 0, 0, 0], [3.0, 1.0, 0, 0]], [(0, 0, 0), (0.5, 0, 0)], dim=2, tau=[2.0, 4.0])
    y = setevg(surf, TAB, ywindow=1.5)
    h = evgen(surf, TAB, y, np.random.default_rng(1))
    tau = surf.xfrs[h.source - 7, 0]
    assert np.allclose(h.x[:, 0] ** 2 - h.x[:, 3] ** 2, tau**2)
    assert np.all(np.abs(np.arctanh(h.x[:, 3] / h.x[:, 0])) <= 1.5 + 1e-12)
    other = surface([[1.0, 0, 0, 0]], (0, 0, 0))
    with pytest.raises(ValueError):
        evgen(other, TAB, y, np.random.default_rng(1))
    empty = setevg(surface([[1e-12, 0, 0, 0]], (0, 0, 0)), TAB)
    assert len(evgen(surface([[1e-12, 0, 0, 0]], (0, 0, 0)), TAB, empty, np.random.default_rng(1))) == 0
