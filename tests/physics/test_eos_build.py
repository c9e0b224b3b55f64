"""spherio eos build: SPheRIO's 13 EOS data files (eos/tablebuild.py), the committed eos_tables/ and their physics.

The fresh ieos 02 build (~20 s) is made once for the module and compared with eos_tables/ by the numbers, not by
the bytes: another machine's libm (exp, log, Bessel functions) may change the last digit of some numbers, and so
move an iteration's stopping point within its tolerance (1e-13 relative; up to ~1e-11 at n_B ~ 1e-5, where the
hadron gas's n_B is a difference of baryons and antibaryons, and ~3e-12 in the mixed phase). The
physics checks use the exact phases through their definitions: ``BagQGP`` for the QGP, and for the hadron gas
the excluded-volume equations P = P^id(T, mu - v P), densities / (1 + v n^id), evaluated with ``thermal.hrg``
directly (``ev_hrg`` itself does not converge at a few low-T points near the nucleons' Fermi-sea onset).
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from spherio_cli.eos import build as build_eos
from spherio_cli.eos import files, tablebuild
from spherio_cli.eos.qgp import BagQGP
from spherio_cli.errors import NotAvailableError, UserError
from spherio_cli.hadrons.excluded import ev_hrg, excluded_volume, neutral_mu_s
from spherio_cli.hadrons.thermal import hrg
from spherio_cli.options.config import loads

from ..helpers.cli import SPHERIO
from ..helpers.paths import ROOT

pytestmark = pytest.mark.slow  # 35 s on the 2-core CI machine: outside make test-fast

COMMITTED = ROOT / "eos_tables"
V = float(excluded_volume(0.3))
QGP = BagQGP(0.220, nf=3)


def eos_of(ieos: int):
    return build_eos(loads("", "<eos>", ".", (f"ieos={ieos}",)))


@pytest.fixture(scope="module")
def fresh(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("eos02")
    paths = tablebuild.build(eos_of(2), folder)
    assert sorted(p.name for p in paths) == sorted(files.SCHEMAS)
    return folder


@pytest.fixture(scope="module")
def t02() -> dict[str, files.Table]:
    return tablebuild.loadeos(COMMITTED)


def hadron_by_definition(T, mu, mus, P):
    """The excluded-volume gas from its equations at (T, mu_B, mu_S) and the pressure P: the fixed-point residual
    |P^id(T, mu - v P) - P|/P and e, s, n_B, n_S."""
    h = hrg(T, mu, mus, mu0=-V * P)
    D = 1 + V * h.n
    return np.abs(h.P - P) / P, h.e / D, h.s / D, h.nB / D, h.nS / D


def grid(t: files.Table, stem: str) -> np.ndarray:
    return t.grid(stem + t.name[4:6])


# ---- the committed folder -----------------------------------------------------------------------------------


def test_a_fresh_build_equals_the_committed_tables(fresh, t02):
    assert sorted(p.name for p in COMMITTED.iterdir()) == sorted([*files.SCHEMAS, "README.md"])
    again = tablebuild.loadeos(fresh)
    for name, old in t02.items():
        new = again[name]
        lines_old = (COMMITTED / name).read_text().splitlines()
        lines_new = (fresh / name).read_text().splitlines()
        assert lines_new[: 1 + old.schema.comment] == lines_old[: 1 + old.schema.comment], name  # header, comment
        assert new.shape == old.shape and new.comment == old.comment, name
        # closed forms and direct evaluations to 1e-12; what comes out of an iteration to its tolerance (above)
        rtol = 1e-12 if name in ("stabl1.dat", "stabl2.dat", "stabl3.dat") else 1e-10
        for c, column in enumerate(old.schema.names):
            atol = 0.0
            if column == "ssdsthrg":  # the neutral hadron gas's n_S: zero up to its noise, ~1e-13 n_B
                atol = 1e-11 * float(np.max(old.column("bbdsthrg")))
            elif column == "xfshrg":
                atol = 1e-11
            np.testing.assert_allclose(new.data[:, c], old.data[:, c], rtol=rtol, atol=atol, err_msg=f"{name} {column}")


def test_loadeos_reads_every_file_with_the_documented_layout(t02):
    assert list(t02) == list(files.SCHEMAS)
    shapes = {name: t.shape for name, t in t02.items()}
    assert shapes["bdy-qgp.dat"] == shapes["bdy-hrg.dat"] == (155,)
    assert shapes["bdy-qgp0.dat"] == shapes["bdy-hrg0.dat"] == (40,)
    for name in ("eos-eq.dat", "eos-er.dat", "eos-sq.dat", "eos-sr.dat", "mix-ee.dat", "mix-tp.dat"):
        assert shapes[name] == (40, 32), name
    assert shapes["stabl1.dat"] == shapes["stabl2.dat"] == shapes["stabl3.dat"] == (41, 41)
    assert t02["bdy-qgp.dat"].comment == files.SCHEMAS["bdy-qgp.dat"].default_comment
    assert sum((COMMITTED / n).stat().st_size for n in files.SCHEMAS) < 2_100_000


# ---- the boundary ------------------------------------------------------------------------------------------


def test_boundary_rows_obey_gibbs_and_euler_on_each_side(t02):
    q, h = t02["bdy-qgp.dat"], t02["bdy-hrg.dat"]
    T, mu = q.column("xtm"), q.column("xmub")
    assert np.all(np.diff(T) > 0) and np.all(np.diff(mu) < 0)  # increasing T, mu_B from 0.77 GeV down to 0
    assert mu[-1] == 0 and abs(mu[0] - 0.77) < 1e-12
    assert abs(T[-1] - eos_of(2).Tc) < 1e-12 and abs(T[-1] - 0.14973) < 1e-5  # T_c(0) of hrgbag (docs/eos.md)
    np.testing.assert_array_equal(np.delete(q.data, 2, axis=1), np.delete(h.data, 2, axis=1))  # only xmus differs
    np.testing.assert_allclose(q.column("xmus"), mu / 3, rtol=1e-15)
    np.testing.assert_allclose(q.column("ppdstqgp"), q.column("ppdsthrg"), rtol=1e-13, atol=0)  # Gibbs: T, mu, P
    for side in ("qgp", "hrg"):
        e, s, n, P = (q.column(f"{c}{side}") for c in ("eedst", "tpdst", "bbdst", "ppdst"))
        np.testing.assert_allclose(P, T * s + mu * n - e, rtol=1e-12, atol=0, err_msg=side)
    # each side is its exact phase there
    ph = QGP(T, mu, mu / 3)
    for col, val in (("eedstqgp", ph.e), ("tpdstqgp", ph.s), ("bbdstqgp", ph.nB), ("ppdstqgp", ph.P)):
        np.testing.assert_allclose(q.column(col), val, rtol=1e-13, atol=1e-300, err_msg=col)
    res, e, s, n, ns = hadron_by_definition(T, mu, h.column("xmus"), h.column("ppdsthrg"))
    assert np.max(res) < 1e-13
    np.testing.assert_allclose(h.column("eedsthrg"), e, rtol=1e-13)
    np.testing.assert_allclose(h.column("tpdsthrg"), s, rtol=1e-13)
    np.testing.assert_allclose(h.column("bbdsthrg"), n, rtol=1e-12, atol=1e-16)
    assert np.all(np.abs(ns) <= 1e-12 * n + 1e-16)  # strangeness-neutral hadron side
    assert np.all(q.column("ssdstqgp") == 0) and np.all(q.column("xfsqgp") == 0)
    assert np.all(np.abs(q.column("xfshrg")) < 1e-11)


def test_the_t0_files_are_each_phase_at_10_mev(t02):
    for name in ("bdy-hrg0.dat", "bdy-qgp0.dat"):
        t = t02[name]
        assert np.all(t.column("xtm") == 0.01)
        n = t.column("bbdstqgp")
        np.testing.assert_allclose(n, np.geomspace(1e-3, n[-1], 40), rtol=1e-14)
        e, s, P, T, mu = (t.column(c) for c in ("eedstqgp", "tpdstqgp", "ppdstqgp", "xtm", "xmub"))
        np.testing.assert_allclose(P, T * s + mu * n - e, rtol=1e-11, atol=1e-14, err_msg=name)
    q = t02["bdy-qgp0.dat"]
    ph = QGP(0.01, q.column("xmub"), q.column("xmus"))
    np.testing.assert_allclose(q.column("bbdstqgp"), ph.nB, rtol=1e-14)
    h = t02["bdy-hrg0.dat"]
    res, e, _s, n, ns = hadron_by_definition(0.01, h.column("xmub"), h.column("xmus"), h.column("ppdstqgp"))
    assert np.max(res) < 1e-13
    np.testing.assert_allclose(h.column("eedstqgp"), e, rtol=1e-13)
    np.testing.assert_allclose(h.column("bbdstqgp"), n, rtol=1e-12)
    assert np.all(np.abs(ns) <= 1e-12 * n)


# ---- the grids ---------------------------------------------------------------------------------------------


def test_grid_rows_are_exact_states_on_the_documented_grid(t02):
    nb = grid(t02["eos-eq.dat"], "rhob")
    n_end = 0.9 * min(t02["bdy-hrg.dat"].column("bbdsthrg")[0], t02["bdy-qgp.dat"].column("bbdstqgp")[0])
    np.testing.assert_allclose(nb[:, 0], np.geomspace(1e-5, n_end, 40), rtol=1e-13)
    for name in ("eos-eq.dat", "eos-er.dat", "eos-sq.dat", "eos-sr.dat", "mix-ee.dat", "mix-tp.dat"):
        t = t02[name]
        e, s, n, P, T, mu = (grid(t, c) for c in ("ed", "sd", "rhob", "pp", "tt", "mub"))
        np.testing.assert_array_equal(n, nb, err_msg=name)  # the same outer grid, constant in each row
        inner = e if name[4] == "e" or name == "mix-ee.dat" else s
        assert np.all(np.diff(inner, axis=1) > 0), name
        if not name.startswith("mix"):  # geometric in each row
            step = np.diff(np.log(inner), axis=1)
            np.testing.assert_allclose(step, np.broadcast_to(step[:, :1], step.shape), rtol=1e-9, err_msg=name)
        np.testing.assert_allclose(P, T * s + mu * n - e, rtol=0, atol=1e-11 * np.max(T * s), err_msg=name)
        np.testing.assert_allclose(P, T * s + mu * n - e, rtol=1e-10, atol=1e-13, err_msg=name)
    assert np.all(grid(t02["eos-eq.dat"], "ed")[:, -1] == 21.0)  # the manual's top
    # the QGP grids: BagQGP at their (T, mu_B, mu_S)
    for name in ("eos-eq.dat", "eos-sq.dat"):
        t = t02[name]
        e, s, n, P, T, mu, mus = (t.column(c + name[4:6]) for c in ("ed", "sd", "rhob", "pp", "tt", "mub", "mus"))
        ph = QGP(T, mu, mus)
        for val, ex in ((e, ph.e), (s, ph.s), (n, ph.nB), (P, ph.P)):
            np.testing.assert_allclose(val, ex, rtol=1e-12, err_msg=name)
        np.testing.assert_allclose(mus, mu / 3, rtol=1e-15)
    # the hadron grids: the excluded-volume equations at their (T, mu_B, mu_S, P), strangeness-neutral
    for name in ("eos-er.dat", "eos-sr.dat"):
        t = t02[name]
        e, s, n, P, T, mu, mus = (t.column(c + name[4:6]) for c in ("ed", "sd", "rhob", "pp", "tt", "mub", "mus"))
        res, he, hs, hn, hns = hadron_by_definition(T, mu, mus, P)
        assert np.max(res) < 1e-13, name
        np.testing.assert_allclose(e, he, rtol=1e-12, err_msg=name)
        np.testing.assert_allclose(s, hs, rtol=1e-12, err_msg=name)
        np.testing.assert_allclose(n, hn, rtol=1e-12, atol=1e-16, err_msg=name)
        assert np.all(np.abs(hns) <= 1e-11 * hn), name
        assert np.all(T[::32] == 0.01), name  # each row starts on the T = 0.01 GeV line


def test_the_grids_tile_each_row(t02):
    """eos-er ends where mix-ee starts (the hadron side of the boundary), mix-ee ends where eos-eq starts."""
    for r, m, q in (("eos-er.dat", "mix-ee.dat", "eos-eq.dat"), ("eos-sr.dat", "mix-tp.dat", "eos-sq.dat")):
        for c in ("ed", "sd", "pp", "tt", "mub"):
            hr, mx, qg = (grid(t02[f], c) for f in (r, m, q))
            np.testing.assert_array_equal(hr[:, -1], mx[:, 0], err_msg=c)
            np.testing.assert_array_equal(mx[:, -1], qg[:, 0], err_msg=c)


def test_mixed_phase_is_the_gibbs_construction_on_the_exact_boundary(t02):
    for name in ("mix-ee.dat", "mix-tp.dat"):
        t = t02[name]
        tag = name[4:6]
        lam = grid(t, "xlam")
        assert np.all(lam[:, 0] == 0) and np.all(lam[:, -1] == 1) and np.all(np.diff(lam, axis=1) > 0)
        rows = slice(None, None, 3)  # every third row: ev_hrg and neutral_mu_s take ~1 s per 500 points
        e, s, n, P, T, mu, lm = (grid(t, c)[rows].ravel() for c in ("ed", "sd", "rhob", "pp", "tt", "mub", "xlam"))
        hs = ev_hrg(T, mu, neutral_mu_s(T, mu, v=V), v=V)
        qs = QGP(T, mu, mu / 3)
        np.testing.assert_allclose(qs.P, hs.P, rtol=1e-12, err_msg=tag)  # T = T_c(mu_B): equal pressures
        np.testing.assert_allclose(P, hs.P, rtol=1e-12, err_msg=tag)
        for val, a, b in ((e, qs.e, hs.e), (s, qs.s, hs.s)):
            np.testing.assert_allclose(val, lm * a + (1 - lm) * b, rtol=1e-10, err_msg=tag)
        np.testing.assert_allclose(n, lm * qs.nB + (1 - lm) * hs.nB, rtol=1e-10, atol=1e-15, err_msg=tag)


# ---- the stabl files ---------------------------------------------------------------------------------------


def test_stabl_tables(t02):
    s1, s2, s3 = t02["stabl1.dat"], t02["stabl2.dat"], t02["stabl3.dat"]
    T, mu, P = s3.column("xx_T"), s3.column("xx_ub"), s3.column("xx_P")
    np.testing.assert_array_equal(s1.column("temp"), T)
    np.testing.assert_array_equal(s1.column("chemb"), mu)
    np.testing.assert_allclose(np.unique(T), np.linspace(0.01, 0.17, 41), rtol=1e-14)
    np.testing.assert_allclose(np.unique(mu), np.linspace(0.0, 1.0, 41), rtol=1e-14, atol=0)
    # utb, utab: the proton's and antiproton's mu* = +-mu_B - v P over T (excluded volume, hep-ph/0407264 28-29)
    np.testing.assert_allclose(s1.column("utb"), (mu - V * P) / T, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(s1.column("utab"), (-mu - V * P) / T, rtol=1e-13, atol=1e-15)
    # xx_P is ev_hrg's pressure (strangeness-neutral): on a sample with T >= 0.02 GeV, where ev_hrg converges
    rows, cols = np.meshgrid(np.arange(3, 41, 4), np.arange(0, 41, 3), indexing="ij")  # T = 0.022, 0.038, ...
    pick = (rows * 41 + cols).ravel()
    assert pick.size == 140 and np.all(T[pick] >= 0.02)
    mus = neutral_mu_s(T[pick], mu[pick], v=V)
    h = ev_hrg(T[pick], mu[pick], mus, v=V)
    np.testing.assert_allclose(P[pick], h.P, rtol=1e-13)
    np.testing.assert_allclose(s1.column("denom")[pick], h.denom, rtol=1e-13)
    # xintg: n/T^3 of one Fermi species, g = 1, against quadrature
    ut, mt, x = s2.column("ut"), s2.column("mt"), s2.column("xintg")
    for k in (0, 5 * 41 + 3, 20 * 41, 25 * 41 + 10, 30 * 41 + 40, 40 * 41, 40 * 41 + 40, 13 * 41 + 17):
        u, m = ut[k], mt[k]
        pf = np.sqrt(max(u * u - m * m, 0.0))

        def f(q: float, u: float = u, m: float = m) -> float:
            a = np.sqrt(q * q + m * m) - u
            return q * q / (np.exp(a) + 1) if a < 700 else 0.0

        val = quad(f, 0, pf + 60, epsabs=0, epsrel=1e-13, limit=400, points=[pf] if pf > 0 else None)[0]
        assert abs(x[k] - val / (2 * np.pi**2)) <= 1e-10 * x[k], (u, m)


# ---- other EOS and errors ----------------------------------------------------------------------------------


def test_ieos_01_tables():
    t = tablebuild.tables(eos_of(1))
    assert list(t) == list(files.SCHEMAS)
    bdy, shape = t["bdy-hrg.dat"]
    assert shape == (281,)  # T_c falls all the way to mu_B = 1.4 GeV
    tab = files.Table("bdy-hrg.dat", shape, None, bdy)
    T = tab.column("xtm")
    assert np.all(np.diff(T) > 0) and abs(T[0] - 0.10745) < 1e-5 and np.all(tab.column("xmus") == 0)
    np.testing.assert_allclose(tab.column("xfsqgp"), -1.0, rtol=1e-14)  # mu_S = 0: the s quarks carry mu_B/3 too
    xfs = tab.column("xfshrg")
    assert abs(xfs[-1] - (4 * xfs[-2] - xfs[-3]) / 3) < 1e-8 and -0.5 < xfs[-1] < -0.4  # mu_B -> 0: chi_BS/chi_B
    for name in ("eos-er.dat", "mix-tp.dat"):
        data, shape = t[name]
        g = files.Table(name, shape, None, data)
        tag = name[4:6]
        e, s, n, P, Tg, mu = (g.column(c + tag) for c in ("ed", "sd", "rhob", "pp", "tt", "mub"))
        np.testing.assert_allclose(P, Tg * s + mu * n - e, rtol=1e-10, atol=1e-13, err_msg=name)
        assert abs(n.max() - 1.4647550) < 1e-6


def test_ieos_03_tables_in_closed_form():
    eos = eos_of(3)
    t = {name: files.Table(name, shape, None, data) for name, (data, shape) in tablebuild.tables(eos).items()}
    assert t["bdy-qgp.dat"].shape == (1,) and t["eos-eq.dat"].shape == (1, 32) and t["stabl1.dat"].shape == (41, 1)
    b = t["bdy-qgp.dat"]
    assert b.column("xtm")[0] == eos.Tc and abs(eos.Tc - 0.1583) < 1e-4
    assert b.column("ppdstqgp")[0] == pytest.approx(b.column("ppdsthrg")[0], rel=1e-14)
    m = t["mix-ee.dat"]
    np.testing.assert_allclose(m.column("xlamee"), np.linspace(0, 1, 32), atol=1e-15)
    assert np.all(m.column("ttee") == eos.Tc) and np.all(m.column("rhobee") == 0)
    q = t["eos-eq.dat"]
    assert q.column("edeq")[-1] == 21.0 and q.column("edeq")[0] == m.column("edee")[-1]
    np.testing.assert_allclose(t["stabl3.dat"].column("xx_P"), eos.aH * t["stabl3.dat"].column("xx_T") ** 4)


@pytest.mark.parametrize("ieos", [4, 7, 8, 99])
def test_unsupported_ieos_is_not_available(ieos):
    with pytest.raises(NotAvailableError, match=f"ieos {ieos:02d}"):
        tablebuild.check_supported(ieos)


def test_unsupported_ieos_exits_3_and_an_unwritable_folder_exits_2(tmp_path):
    for ieos, needle in ((4, "one phase"), (7, "crossover"), (8, "crossover")):
        out = subprocess.run([str(SPHERIO), "eos", "build", "--ieos", str(ieos), "-o", str(tmp_path / "x")],
                             capture_output=True, text=True, timeout=120)
        assert out.returncode == 3 and needle in out.stderr and "Traceback" not in out.stderr, out.stderr
        assert not (tmp_path / "x").exists()
    (tmp_path / "afile").write_text("")
    for target in (tmp_path / "afile", tmp_path / "afile" / "sub"):  # checked before the 20 s of ieos 02
        out = subprocess.run([str(SPHERIO), "eos", "build", "--ieos", "2", "-o", str(target)],
                             capture_output=True, text=True, timeout=60)
        assert out.returncode == 2 and "cannot write into" in out.stderr and "Traceback" not in out.stderr, out.stderr
    with pytest.raises(UserError, match="output folder name is empty"):
        tablebuild.prepare_folder("")
