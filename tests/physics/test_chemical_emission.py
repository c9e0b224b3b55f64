"""Chemical freeze-out in the hadrons (``switch quimfz on``, iquimmode 01-06; emission/chemistry.py), where the user
sees it: the hadrons of a run.

The box: ieos 02 (excluded-volume hadron gas below T_c = 149.7 MeV), 2+1D, 32 x 32 sites of 0.5 fm, at rest, e0 =
0.25 GeV/fm^3 (T0 ~ 148 MeV, in the hadron gas), tempfzout 0.130 GeV, hadrons in |eta_s| < 3. Its 484 elements with
|x|, |y| < 5.6 fm stay at rest (|u| < 5e-4: the rarefaction from the edges has not reached them) and freeze out
chemically and thermally with time-like normals (within 1e-2 of (1, 0, 0, 0)), so that each emits (u.dSigma) n =
(nu/s) n of every species, as a static gas: after all decays,
the number of stable hadron k that they emit (counted by the ``source`` of the final hadrons) is predicted exactly,
with n_R the excluded-volume densities of the EOS's hadron gas (hadrons/excluded.py) and b_Rk the feed-down of the
decays (emission/decays.py feeddown(), itself checked against the decays in tests/unit/emission/test_decays.py):

* chemical equilibrium (quimfz off): N_k = 2 ywindow V_f sum_R b_Rk n_R(T_f), V_f = sum_e nu_e/s_e;
* partial chemical equilibrium (04-06): N_k = 2 ywindow V_f s_H(T_f) (n_k^eff/s_H)(T_ch): the number per unit
  entropy of the chemical freeze-out, n_k^eff = sum_R b_Rk n_R;
* emitted from the chemical points (01-03), set = hyperons: N_k = 2 ywindow [S sum_{R in set} b_Rk n_R(T_ch)/s_H(T_ch)
  + V_f sum_{R not in set} b_Rk n_R(T_f)], S = sum_e nu_e.

Each count is the mean over the Monte Carlo freeze-outs, compared within 5 standard errors (the spread of the count
over the freeze-outs / sqrt(their number)); the difference between the scenarios' predictions is 10-20 standard
errors for protons and Lambdas, so each comparison tells them apart.
"""

from __future__ import annotations

import h5py
import numpy as np
import pytest

import spherio_cli
from spherio_cli.emission.chemistry import sources, species_of
from spherio_cli.emission.decays import feeddown
from spherio_cli.emission.setevg import setevg
from spherio_cli.hadrons.excluded import ev_hrg
from spherio_cli.hadrons.species import load_species
from spherio_cli.hadrons.thermal import ideal_gases
from spherio_cli.options import loads
from spherio_cli.output.hdf5 import read_surface

from ..helpers.boxes import box

pytestmark = pytest.mark.slow  # 28 s on the 2-core CI machine: outside make test-fast

SPECIES = load_species()
FEED = feeddown(SPECIES)
HADRONS = np.flatnonzero(SPECIES.hadron)
V_EXCLUDED = 16.0 * np.pi * 0.3**3 / 3.0  # ieos 02's excluded volume (rhadron 0.3 fm)
TF, YWINDOW, INNER = 0.130, 3.0, 5.6
BOX = f"""set ieos 02 set idimension 2 set icomode 01 set nxico 32 set nyico 32 set nzico 1
set xminico -8 set xmaxico 8 set yminico -8 set ymaxico 8 set tempoico 1.0 set hxy 0.75 set dtau 0.05
set seed 7 set ibugflg 00 set tempfzout {TF} set tempfinal 0.1 set ywindow {YWINDOW}
"""
COUNTED = (211, 321, 2212, 3122)  # pi+, K+, p, Lambda


def gas(T: float) -> tuple[np.ndarray, float]:
    """(n_R per species row (S,) [fm^-3], s_H [fm^-3]) of the EOS's excluded-volume hadron gas at T, mu = 0."""
    ev = ev_hrg(T, 0.0, 0.0, v=V_EXCLUDED, table=SPECIES)
    n = np.zeros(len(SPECIES))
    n[HADRONS] = ideal_gases(SPECIES.mass[HADRONS], SPECIES.g[HADRONS], SPECIES.stat[HADRONS], np.array([T]),
                             np.full((1, HADRONS.size), float(ev.mu_shift))).n[0] / float(ev.denom)
    return n, float(ev.s)


def column(pdg: int) -> int:
    return list(FEED.stable).index(SPECIES.index(pdg))


def run_box(tmp_path, chemistry: str, nfreeze: int = 300, e0: float = 0.25, extra: str = "") -> str:
    out = tmp_path / "out"
    config = loads(BOX + f"set nfreeze {nfreeze} " + chemistry + " " + extra, "box.optns", tmp_path)
    result = spherio_cli.run(config, out, ic=box(e0, n=32, half=8.0))
    assert result.complete and result.events_done == 1
    return str(out / "spherio.h5")


def interior(h5: str) -> tuple[np.ndarray, float, float]:
    """The interior elements' labels, V_f = sum nu/s and S = sum nu; checks that they are at rest."""
    surface = read_surface(h5, 0)
    inner = (np.abs(surface.xfrs[:, 1]) < INNER) & (np.abs(surface.xfrs[:, 2]) < INNER)
    assert inner.sum() == 484 and np.abs(surface.ufrs[inner]).max() < 5e-4
    n = surface.nrfz[inner]  # time-like (the SPH gradient of T tilts it by < 1e-2): u.dSigma = nu/s gives the yield
    assert np.all(n[:, 0] ** 2 - n[:, 1] ** 2 - n[:, 2] ** 2 > 0.99)
    return surface.ident[inner], float(np.sum(surface.snfz[inner] / surface.ssfz[inner])), \
        float(np.sum(surface.snfz[inner]))


def counts(h5: str, sources_: np.ndarray, pdg: int, primordial: bool = False) -> np.ndarray:
    """Per Monte Carlo freeze-out: the final (or primordial) hadrons ``pdg`` emitted by the elements ``sources_``."""
    out = []
    with h5py.File(h5) as f:
        for g in f["events/000000/hadrons"].values():
            keep = np.isin(g["source"][:], sources_) & (g["pdg"][:] == pdg)
            keep &= (g["parent"][:] < 0) if primordial else ~g["decayed"][:]
            out.append(int(keep.sum()))
    return np.asarray(out, dtype=float)


def within(measured: np.ndarray, predicted: float) -> tuple[bool, float]:
    err = measured.std(ddof=1) / np.sqrt(measured.size)
    return abs(measured.mean() - predicted) < 5.0 * err, err


@pytest.mark.parametrize("tch", [None, 0.140, 0.145])
def test_partial_equilibrium_holds_the_stable_hadrons_of_the_chemical_freeze_out(tmp_path, tch):
    """iquimmode 06: pi+, K+, p, Lambda per unit entropy are those of the hadron gas at tempqmout; with quimfz off
    those at tempfzout."""
    chemistry = "switch quimfz off" if tch is None else f"switch quimfz on set iquimmode 06 set tempqmout {tch}"
    h5 = run_box(tmp_path, chemistry)
    idents, vf, _ = interior(h5)
    n_f, s_f = gas(TF)
    for pdg in COUNTED:
        k = column(pdg)
        eq = 2 * YWINDOW * vf * float(n_f @ FEED.b[:, k])
        if tch is None:
            predicted = eq
        else:
            n_c, s_c = gas(tch)
            predicted = 2 * YWINDOW * vf * s_f * float(n_c @ FEED.b[:, k]) / s_c
        ok, err = within(counts(h5, idents, pdg), predicted)
        assert ok, (pdg, counts(h5, idents, pdg).mean(), predicted, err)
        if tch == 0.145 and pdg in (2212, 3122):  # the test tells the scenarios apart
            assert abs(predicted - eq) > 10.0 * err


def test_hyperons_from_the_chemical_points_or_with_their_numbers_fixed_there(tmp_path):
    """iquimmode 03 emits the hyperons from the isotherm T = tempqmout (their primordial hadrons are produced at the
    tau of the elements' chemical points), 04 emits them from the thermal surface with their numbers of
    tempqmout; both give the Lambda count their predictions say, and 03's non-hyperons stay in equilibrium."""
    tch = 0.145
    n_f, s_f = gas(TF)
    n_c, s_c = gas(tch)
    hyp = species_of(SPECIES, "hyperons")
    k = column(3122)
    def from_points(entropy: float, vf: float, pdg: int) -> float:
        kk = column(pdg)
        at_points, thermal = float(n_c[hyp] @ FEED.b[hyp, kk]) / s_c, float(n_f[~hyp] @ FEED.b[~hyp, kk])
        return 2 * YWINDOW * (entropy * at_points + vf * thermal)

    for mode in (3, 4):
        h5 = run_box(tmp_path / f"m{mode}", f"switch quimfz on set iquimmode {mode:02d} set tempqmout {tch}",
                     extra="set idecaymode 02")
        idents, vf, entropy = interior(h5)
        if mode == 3:
            predicted = from_points(entropy, vf, 3122)
        else:
            predicted = 2 * YWINDOW * vf * s_f * float(n_c @ FEED.b[:, k]) / s_c
        ok, err = within(counts(h5, idents, 3122), predicted)
        assert ok, (mode, counts(h5, idents, 3122).mean(), predicted, err)
        surface = read_surface(h5, 0)
        point = dict(zip(surface.ident.tolist(), (surface.xfrsxn if mode == 3 else surface.xfrs)[:, 0].tolist(),
                         strict=True))
        with h5py.File(h5) as f:
            tables = list(f["events/000000/hadrons"].values())
            pdg, src, parent = (np.concatenate([g[k][:] for g in tables]) for k in ("pdg", "source", "parent"))
            x = np.concatenate([g["x"][:] for g in tables])
        born = (parent < 0) & np.isin(np.abs(pdg), [3122, 3212, 3224, 3114]) & np.isin(src, idents)
        assert born.sum() > 500
        tau = np.sqrt(x[born, 0] ** 2 - x[born, 3] ** 2)
        np.testing.assert_allclose(tau, [point[s] for s in src[born]], rtol=1e-9)
        if mode == 3:  # the hyperons' points are the isotherm at tempqmout, well before the thermal one
            assert np.all(surface.tempfrsxn[np.isin(surface.ident, idents)] == tch)
            assert np.all(tau < np.median(surface.xfrs[:, 0]) - 0.5)
            for pdg in (211, 2212):
                ok, err = within(counts(h5, idents, pdg), from_points(entropy, vf, pdg))
                assert ok, (pdg, counts(h5, idents, pdg).mean(), from_points(entropy, vf, pdg), err)


def test_omega_scenario_fixes_the_omega_and_scales_the_rest_by_the_entropy(tmp_path):
    """iquimmode 05: the Omega's expected yield at each interior element is nu/s (n_Omega/s_H)(T_ch) s_H(T_f) (to the
    Newton tolerance); every other species is the equilibrium yield times Pce.volume = s_H/s_H(delta), the entropy
    the held Omegas take from the rest of the element's hadrons (0.9995 here)."""
    tch = 0.145
    h5 = run_box(tmp_path, f"switch quimfz on set iquimmode 05 set tempqmout {tch}", nfreeze=1)
    surface = read_surface(h5, 0)
    inner = (np.abs(surface.xfrs[:, 1]) < INNER) & (np.abs(surface.xfrs[:, 2]) < INNER)
    v = V_EXCLUDED
    (held,) = sources(surface, SPECIES, 5, v=v)
    y5 = setevg(surface, SPECIES, ywindow=YWINDOW, v=v, rows=held.rows, pce=held.pce)
    y0 = setevg(surface, SPECIES, ywindow=YWINDOW, v=v)
    _, s_f = gas(TF)
    n_c, s_c = gas(tch)
    omega = SPECIES.index(3334)
    expected = 2 * YWINDOW * (surface.snfz / surface.ssfz) * s_f * n_c[omega] / s_c
    np.testing.assert_allclose(y5.element_yields(omega)[inner], expected[inner], rtol=1e-9)
    volume = held.pce.volume  # s_H/(s_H + the entropy the extra Omegas and anti-Omegas carry)
    ev = ev_hrg(TF, 0.0, 0.0, v=v, table=SPECIES)
    rows = [omega, SPECIES.index(-3334)]
    delta = held.pce.delta[inner] @ held.pce.b[rows].T  # (N, 2)
    mu = float(ev.mu_shift) + np.vstack([np.zeros(2), delta])
    s_om = ideal_gases(SPECIES.mass[rows], SPECIES.g[rows], SPECIES.stat[rows], np.full(len(mu), TF), mu).s
    extra = (s_om[1:] - s_om[0]).sum(axis=1) / float(ev.denom)
    np.testing.assert_allclose(volume[inner], s_f / (s_f + extra), rtol=1e-9)
    assert np.all(volume[inner] < 1.0)
    for pdg in (211, 2212, 3122):
        i = SPECIES.index(pdg)
        np.testing.assert_allclose(y5.element_yields(i), y0.element_yields(i) * volume, rtol=1e-12)


@pytest.mark.parametrize("mode", [1, 2])
def test_hyperons_from_the_phase_boundaries_carry_the_hadron_gas_of_tc(tmp_path, mode):
    """iquimmode 01 (hadron boundary) and 02 (QGP boundary): a box starting in the QGP (e0 = 3 GeV/fm^3) records
    its points at T_c, and each time-like point emits nu (n_R/s_H)(T_c) of every hyperon R: on the QGP side the
    element's s_Q/s_H correction makes its hyperons those of the hadron gas that carries its entropy, as on the
    hadron side (setevg's correction of elements above the hadron gas)."""
    h5 = run_box(tmp_path, f"switch quimfz on set iquimmode {mode:02d}", nfreeze=1, e0=3.0)
    surface = read_surface(h5, 0)
    has = surface.hasxn
    tc = 0.149726
    assert has.sum() > 900 and np.allclose(surface.tempfrsxn[has], tc, atol=2e-4)
    n = surface.nrfzxn
    timelike = has & (n[:, 0] ** 2 - n[:, 1] ** 2 - n[:, 2] ** 2 > 0.1)
    assert timelike.sum() > 100
    _, hyperons = sources(surface, SPECIES, mode, v=V_EXCLUDED)
    y = setevg(hyperons.surface, SPECIES, ywindow=YWINDOW, v=V_EXCLUDED, rows=hyperons.rows,
               t_hadronic=TF * (1 + 1e-9))
    for pdg in (3122, 3312, 3224):
        i = SPECIES.index(pdg)
        T = surface.tempfrsxn[timelike]
        ev = ev_hrg(T, surface.mfrsxn[timelike], surface.msfrsxn[timelike], v=V_EXCLUDED, table=SPECIES)
        mu = SPECIES.B[i] * surface.mfrsxn[timelike] + SPECIES.S[i] * surface.msfrsxn[timelike] + ev.mu_shift
        n_i = ideal_gases(SPECIES.mass[[i]], SPECIES.g[[i]], SPECIES.stat[[i]], T, mu[:, None]).n[:, 0] / ev.denom
        expected = 2 * YWINDOW * surface.snfz[timelike] * n_i / ev.s
        np.testing.assert_allclose(y.element_yields(i)[timelike], expected, rtol=1e-9)


def test_without_chemical_freeze_out_tempqmout_changes_nothing(tmp_path):
    """quimfz off: the hadrons do not depend on tempqmout (byte for byte, same seed); quimfz on with tempqmout =
    tempfzout (iquimmode 06: the chemical point is the thermal one, delta = 0 exactly) gives the same hadrons."""

    def hadrons(name: str, chemistry: str) -> list[np.ndarray]:
        h5 = run_box(tmp_path / name, chemistry, nfreeze=3)
        with h5py.File(h5) as f:
            return [g[k][:] for g in f["events/000000/hadrons"].values() for k in ("pdg", "p", "x")]

    off = hadrons("a", "switch quimfz off set tempqmout 0.140")
    for name, chemistry in (("b", "switch quimfz off set tempqmout 0.145"),
                            ("c", f"switch quimfz on set iquimmode 06 set tempqmout {TF}")):
        other = hadrons(name, chemistry)
        assert len(other) == len(off) and all(np.array_equal(a, b) for a, b in zip(off, other, strict=True))
