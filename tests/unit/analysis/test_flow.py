"""Q-cumulant and event-plane flow (spherio_cli.analysis.flow): the estimators against a brute-force sum over all
pairs and quadruplets, and a generator of events with known v2, v3 analysed back within the statistical errors."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from spherio_cli.analysis.flow import FlowConfig, flow

from ...helpers.flow import V_IN, generate


def test_estimators_equal_the_sums_over_all_tuples():
    rng = np.random.default_rng(1)
    m = 9
    phi, pt, eta = rng.uniform(0, 2 * np.pi, m), rng.uniform(0.3, 0.9, m), rng.uniform(-0.5, 0.5, m)
    pt[:3] = 0.1  # POI that are no reference particle
    r = flow([(phi, pt, eta, np.ones(m))], FlowConfig(pt_edges=np.array([0.05, 0.5, 1.0])))
    ref = np.nonzero(pt >= 0.2)[0]
    for i, n in enumerate((2, 3, 4)):
        two = np.mean([np.cos(n * (phi[a] - phi[b])) for a, b in itertools.permutations(ref, 2)])
        four = np.mean([np.cos(n * (phi[a] + phi[b] - phi[c] - phi[d])) for a, b, c, d in
                        itertools.permutations(ref, 4)])
        assert r.values["<2>"][i] == pytest.approx(two, abs=1e-12)
        assert r.values["<4>"][i] == pytest.approx(four, abs=1e-12)
        for k, (lo, hi) in enumerate([(0.05, 0.5), (0.5, 1.0)]):
            poi = np.nonzero((pt >= lo) & (pt < hi))[0]
            t2 = np.mean([np.cos(n * (phi[p] - phi[j])) for p in poi for j in ref if j != p])
            t4 = np.mean([np.cos(n * (phi[p] + phi[j] - phi[a] - phi[b])) for p in poi
                          for j, a, b in itertools.permutations(ref, 3) if p not in (j, a, b)])
            assert r.values["<2'>(pT)"][i][k] == pytest.approx(t2, abs=1e-12)
            assert r.values["<4'>(pT)"][i][k] == pytest.approx(t4, abs=1e-12)


@pytest.fixture(scope="module")
def flowing():
    return flow(generate(np.random.default_rng(2)))


@pytest.mark.parametrize("method", ["v{2}", "v{4}", "v{EP}"])
def test_known_v2_v3_recovered(flowing, method):
    for n, v in V_IN.items():
        val, err = flowing.get(method, n)
        assert 0 < err < 0.3 * v
        assert abs(val - v) < 4 * err, (method, n, val, err)


def test_ep_resolution_between_0_and_1(flowing):
    r2, e2 = flowing.get("R{EP}", 2)
    r3, _ = flowing.get("R{EP}", 3)
    assert 0 < r3 < r2 < 1 and e2 < 0.1


def test_errors_match_the_spread_over_seeds():
    vals, errs = [], []
    for seed in range(10):
        r = flow(generate(np.random.default_rng(100 + seed), n_events=100, m_range=(500, 700)))
        vals.append(r.values["v{2}"][:2])
        errs.append(r.errors["v{2}"][:2])
    ratio = np.std(vals, axis=0, ddof=1) / np.mean(errs, axis=0)
    assert np.all((ratio > 0.5) & (ratio < 2.0)), ratio
    assert np.all(np.abs(np.mean(vals, axis=0) - [0.08, 0.04]) < 4 * np.mean(errs, axis=0) / np.sqrt(10))


def test_bootstrap_errors_agree_with_jackknife():
    ev = generate(np.random.default_rng(3), n_events=100, m_range=(500, 700))
    jk, bs = flow(ev), flow(ev, errors="bootstrap", rng=np.random.default_rng(0))
    assert np.allclose(bs.errors["v{2}"][:2], jk.errors["v{2}"][:2], rtol=0.35)
    assert np.array_equal(bs.values["v{2}"], jk.values["v{2}"])


def test_no_flow_gives_cumulants_compatible_with_zero():
    r = flow(generate(np.random.default_rng(5), v={}, n_events=200))
    for n in (2, 3, 4):
        c4, e4 = r.get("c{4}", n)
        c2, e2 = r.get("c{2}", n)
        assert e4 > 0 and abs(c4) < 3 * e4
        assert e2 > 0 and abs(c2) < 3 * e2
        v4, _ = r.get("v{4}", n)
        assert np.isnan(v4) or v4 < 0.03  # (-c4)^(1/4) of a zero cumulant: undefined or small


def test_differential_v2_of_pt():
    def v2(pt):
        return np.minimum(0.1 * pt, 0.2)

    r = flow(generate(np.random.default_rng(6), v={2: v2, 3: 0.04}))
    centre = 0.5 * (r.pt_edges[1:] + r.pt_edges[:-1])
    for name, tol in (("v{2}(pT)", 4), ("v{4}(pT)", 5), ("v{EP}(pT)", 4)):
        val, err = r.get(name, 2)
        assert np.all(err > 0) and np.all(np.isfinite(val)), name
        pull = (val - v2(centre)) / err
        assert np.all(np.abs(pull) < tol), (name, pull)
    # the integrated v2 is the pT average of v2(pT) over the reference particles: between the bins' values
    assert v2(centre)[0] < r.get("v{2}", 2)[0] < v2(centre)[-1]


@pytest.mark.parametrize("mode", ["merge", "sampling"])
def test_oversampled_events(mode):
    ev = generate(np.random.default_rng(7), n_events=60, nfreeze=4, m_range=(300, 400))
    r = flow(ev, samplings=mode)
    assert r.n_events == 60 and r.n_samplings == 240
    for n, v in V_IN.items():
        for method in ("v{2}", "v{EP}"):
            val, err = r.get(method, n)
            assert abs(val - v) < 4 * err, (mode, method, n, val, err)
    if mode == "merge":  # merged: a 4x bigger event, a better plane
        assert r.get("R{EP}", 2)[0] > flow(ev, samplings="sampling").get("R{EP}", 2)[0]


def test_neutral_and_outside_window_ignored():
    rng = np.random.default_rng(8)
    ev = generate(rng, n_events=20, m_range=(400, 500))
    r1 = flow(ev)
    extra = [(np.concatenate([e[0], rng.uniform(0, 1, 50)]), np.concatenate([e[1], np.full(50, 1.0)]),
              np.concatenate([e[2], np.r_[np.zeros(25), np.full(25, 2.0)]]),
              np.concatenate([e[3], np.r_[np.zeros(25), np.ones(25)]])) for e in ev]
    r2 = flow(extra)
    assert np.allclose(r1.values["v{2}"], r2.values["v{2}"], equal_nan=True)
