"""The freeze-out stage in a run: lssf() beside the hydro of a small 2+1D Glauber event, the surface in spherio.h5
(/events/N/freezeout) and the fzout table (write and read fzoutTable), continuous emission, and the freeze-out
temperatures from the impact parameter (ibugflg 20, fname tftable)."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

import spherio_cli
from spherio_cli.freezeout.settemp import read_tftable
from spherio_cli.options import loads
from spherio_cli.state import SURFACE_KINDS, FreezeoutSurface

pytestmark = pytest.mark.slow  # 6 s on the 2-core CI machine: outside make test-fast

BASE = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 5 "
        "set hxy 0.8 set dtau 0.3 set tempfzout 0.14 set nfreeze 1 ")


def job(tmp_path, extra, name):
    c = loads(BASE + extra, str(tmp_path / "t.optns"), tmp_path)
    result = spherio_cli.run(c, tmp_path / name)
    assert result.events_done == 1 and result.events_failed == 0
    assert result.complete  # through the hadron emission (one Monte Carlo freeze-out: cheap)
    return result, tmp_path / name


def read_group(path):
    with h5py.File(path / "spherio.h5", "r") as h5:
        ev = h5["events/000000"]
        fo = ev["freezeout"]
        return (sorted(ev), dict(ev.attrs), {k: fo[k][()] for k in fo}, dict(fo.attrs))


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("fo")
    _, out = job(tmp, "fname fzout f.fzo write fzoutTable", "w")
    return tmp, out


def test_the_surface_in_spherio_h5(written):
    tmp, out = written
    groups, ev_attrs, arrays, attrs = read_group(out)
    assert groups == ["freezeout", "hadrons", "hydro", "ic", "observables"] and ev_attrs["status"] == "ok"
    assert sorted(arrays) == sorted(FreezeoutSurface.names())
    n = attrs["n_elements"]
    assert n > 0 and attrs["dim"] == 2 and attrs["tempfzout"] == 0.14
    for k in SURFACE_KINDS:
        name = f"n_{SURFACE_KINDS[k].split(' ')[0]}"
        assert attrs[name] == np.sum(arrays["kind"] == k), name
    assert "n_linear_fallback" in attrs and "n_spacelike" in attrs
    surf = FreezeoutSurface(int(attrs["dim"]), float(attrs["tempfzout"]), **arrays)  # the shapes are right
    assert len(surf) == n
    # every SPH particle (the fluid and those the IC kept aside) once, with its entropy
    assert len(np.unique(surf.ident)) == n == ev_attrs["n_sph"]  # every particle, the aside ones included
    flux = surf.ssfz * np.einsum("ij,ij->i", surf.u_contravariant, surf.sfrs)
    np.testing.assert_allclose(flux, surf.snfz, rtol=1e-12)
    assert attrs["n_initial"] >= ev_attrs["n_aside"]  # the aside particles are below tempfinal < tempfzout
    assert (tmp / "f.fzo").is_file() and (tmp / "f.fzo").stat().st_size > 0
    ztr = (out / "ztr.data").read_text()
    assert any("lssf:" in line and "elements" in line for line in ztr.splitlines())
    assert "wrote the freeze-out table" in ztr
    assert "evgen:" in ztr


def test_read_fzouttable_reproduces_the_surface(written):
    tmp, out = written
    _, _, arrays, attrs = read_group(out)
    _, again = job(tmp, "fname fzout f.fzo read fzoutTable", "r")
    groups, _, arrays2, attrs2 = read_group(again)
    assert "ic" not in groups and "hydro" not in groups and "freezeout" in groups  # no IC, no hydro ran
    assert sorted(arrays2) == sorted(arrays)
    for k in arrays:
        assert arrays2[k].dtype == arrays[k].dtype and np.array_equal(arrays2[k], arrays[k]), k
    for k in ("dim", "tempfzout", "n_elements", *(f"n_{v.split(' ')[0]}" for v in SURFACE_KINDS.values())):
        assert attrs2[k] == attrs[k], k
    ztr = (again / "ztr.data").read_text()
    assert "event 0: lssf:" in ztr and "solvediff:" not in ztr and "setin:" not in ztr  # no hydro, no IC ran


def test_continuous_emission_in_a_run(tmp_path):
    _, out = job(tmp_path, "switch emcontinua on set kappa 0.3", "c")
    _, _, arrays, attrs = read_group(out)
    assert attrs["n_continuous"] > 0 and attrs["n_continuous"] == np.sum(arrays["kind"] == 2)
    cont = arrays["kind"] == 2
    assert np.all((arrays["ppfz"][cont] > 0) & (arrays["ppfz"][cont] <= 1)) and np.all(arrays["ppfz"][~cont] == 0)
    assert "continuous emission" in (out / "ztr.data").read_text()


def test_ibugflg_20_takes_tempfzout_from_the_table_at_b(tmp_path):
    (tmp_path / "t.dat").write_text("# b tempfzout tempqmout\n0 0.15 0.16\n20 0.11 0.16\n", encoding="utf-8")
    _, out = job(tmp_path, "set ibugflg 20 set bminim 4 set bmaxim 6 fname tftable t.dat", "d")
    _, ev_attrs, arrays, attrs = read_group(out)
    b = float(ev_attrs["b"])
    assert 4.0 <= b <= 6.0
    tf, tch = read_tftable(tmp_path / "t.dat").at(b)
    assert tf == pytest.approx(0.15 - 0.002 * b, abs=1e-12) and tch == pytest.approx(0.16, abs=1e-15)
    assert attrs["tempfzout"] == pytest.approx(tf, abs=1e-15) and attrs["tempfzout"] != 0.14
    thermal = arrays["kind"] == 0
    assert thermal.sum() > 0
    np.testing.assert_allclose(arrays["tempfz"][thermal], tf, atol=1e-12)
    ztr = (out / "ztr.data").read_text()
    assert "settempsphdenovo: b = " in ztr and str(tmp_path / "t.dat") in ztr
