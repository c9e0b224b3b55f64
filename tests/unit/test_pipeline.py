"""pipeline.py: what a configuration asks of each stage, and the stop at stages that are not built."""

from __future__ import annotations

import pytest

import spherio_cli
from spherio_cli import plan
from spherio_cli.errors import NotAvailableError, UserError
from spherio_cli.options import load, loads
from spherio_cli.options.presets import GAUSSIAN_IC, TF_FROM_B, Feature

from ..helpers.paths import AUAU


def test_requests_follow_the_options_and_the_preset():
    asked = plan.requests(load(AUAU))
    names = [str(f) for f in asked]
    assert names[0] == "eos: ieos 02: MIT bag + hadron resonance gas with local strangeness neutrality"
    assert TF_FROM_B in asked
    assert [f.stage for f in asked] == sorted((f.stage for f in asked),
                                              key=[s.name for s in plan.STAGES].index)
    assert any("quimfz" in n for n in names) and not any(f.stage == "hbt" for f in asked)


def test_reading_the_freezeout_table_skips_the_ic_and_the_hydro(tmp_path):
    (tmp_path / "s.fzo").write_text("")
    c = loads("fname fzout s.fzo read fzoutTable switch ihbt on", "r.optns", tmp_path)
    stages = {f.stage for f in plan.requests(c)}
    assert stages == {"eos", "freezeout", "hbt"}


def test_a_job_asking_for_what_is_not_built_stops_before_anything_is_computed(tmp_path, monkeypatch):
    c = loads("set ibugflg 09", "g.optns", tmp_path).replace("test", seed=1)  # ieos 03 (built), Gaussian IC
    monkeypatch.setitem(plan.BUILT, "ic", frozenset({plan.mode_feature("icomode", 0)}))
    with pytest.raises(NotAvailableError, match=r"has not built: ic: Gaussian-like IC.*Nothing was computed"):
        spherio_cli.run(c, tmp_path / "out")
    ztr = (tmp_path / "out" / "ztr.data").read_text()
    assert "not built in this version of spherio: ic: Gaussian-like IC" in ztr and "loadeos: ieos" not in ztr
    assert not (tmp_path / "out" / "spherio.h5").exists()


@pytest.mark.parametrize("job", ["set iviscosity 02", "set iviscosity 03"])
def test_viscous_jobs_are_built_in_both_geometries(tmp_path, job):
    """The viscous EOM is built in 2+1D and 3+1D, through the surface to the hadrons with the shear and bulk delta
    f and to the HBT radii (docs/viscous.md): the plan asks for each piece and finds it built."""
    name = plan.mode_feature("iviscosity", int(job[-1]))
    for geometry, extra in (("3+1D", ""), ("2+1D", " set idimension 2 set nzico 1")):
        c = loads(job + extra, "v.optns", tmp_path)
        assert Feature("hydro", f"{name}, {geometry}") in plan.requests(c) and plan.not_built(c) == []
        bulk = loads(job + extra + " set zetaskind 01 set zetas 0.05", "v.optns", tmp_path)
        assert plan.not_built(bulk) == [] and Feature("emission", plan.BULK_DELTAF) in plan.requests(bulk)
        hbt = loads(job + extra + " switch ihbt on", "v.optns", tmp_path)
        assert plan.not_built(hbt) == [] and Feature("hbt", plan.VISCOUS_HBT) in plan.requests(hbt)
        assert plan.not_built(loads(job + extra + " switch freezeout off", "v.optns", tmp_path)) == []


@pytest.mark.parametrize("flag, reason", [(21, "nfreeze"), (30, "cannot be rebuilt")])
def test_ibugflg_21_and_30_are_refused_with_the_reason(tmp_path, flag, reason):
    c = loads(f"set ibugflg {flag}", "b.optns", tmp_path).replace("test", seed=1)
    assert plan.unavailable(c)
    with pytest.raises(NotAvailableError, match=reason):
        spherio_cli.run(c, tmp_path / "out")
    assert not (tmp_path / "out" / "spherio.h5").exists()


def test_allow_partial_goes_through_built_stages_and_marks_the_events_partial(tmp_path, monkeypatch):
    from spherio_cli.batch import Batch

    c = loads("set ibugflg 09", "g.optns", tmp_path).replace("test", seed=1)  # ieos 03 (built), Gaussian IC
    assert GAUSSIAN_IC in plan.requests(c)
    monkeypatch.setitem(plan.BUILT, "ic", frozenset({plan.mode_feature("icomode", 0)}))
    result = spherio_cli.run(c, tmp_path / "out", batch=Batch(allow_partial=True))
    assert result.stopped_before.name == "ic"
    later = [f for f in plan.requests(c)  # hydro's are built, and the thermal freeze-out
             if f.stage in ("freezeout", "emission", "hbt") and f.name not in plan.BUILT.get(f.stage, ())]
    assert all(f.stage != "hydro" for f in later)
    assert result.not_built == [GAUSSIAN_IC, *later]
    ztr = (tmp_path / "out" / "ztr.data").read_text()
    assert "loadeos: ieos 03" in ztr and "T_c = 158.3" in ztr
    assert "not built yet: ic: Gaussian-like IC" in ztr


def test_every_registered_eos_is_a_built_feature():
    for n in (0, 3, 4):
        assert plan.mode_feature("ieos", n) in plan.BUILT["eos"]


def test_an_unsupported_feature_stops_the_run_with_not_available(tmp_path, monkeypatch):
    c = loads("set ibugflg 11", "g.optns", tmp_path).replace("test", seed=1)
    monkeypatch.setitem(plan.UNSUPPORTED, GAUSSIAN_IC, "a test says so")
    with pytest.raises(NotAvailableError, match=r"Gaussian-like IC \(ibugflg 09/11\) \(a test says so\)"):
        spherio_cli.run(c, tmp_path / "out")
    assert "not available in spherio" in (tmp_path / "out" / "ztr.data").read_text()


def test_allow_partial_stops_at_the_first_stage_not_built_and_a_full_rerun_recomputes(tmp_path, monkeypatch):
    from spherio_cli.batch import Batch
    from spherio_cli.output.hdf5 import event_groups

    config = load(AUAU).replace("test", taumax=1.5, seed=3, nfreeze=1, nxico=10, nyico=10, nzico=5)
    with monkeypatch.context() as m:
        m.setitem(plan.BUILT, "emission", frozenset())  # as if the emission were not built yet
        result = spherio_cli.run(config, tmp_path / "auau", batch=Batch(allow_partial=True))
        assert not result.complete and result.stopped_before.name == "emission"
        assert result.events_done == 1 and result.events_failed == 0 and result.config.run.seed >= 0
        assert event_groups(tmp_path / "auau" / "spherio.h5") == {0: "partial"}
    again = spherio_cli.run(config, tmp_path / "auau")  # everything built: the partial event is computed whole
    assert again.complete and again.events_done == 1
    assert event_groups(tmp_path / "auau" / "spherio.h5") == {0: "ok"}


def test_the_ic_source_is_checked_before_anything_runs(tmp_path):
    c = loads("set ieos 02 set icomode 00", "r.optns", tmp_path).replace("test", seed=1)
    with pytest.raises(UserError, match=r"r.optns:1:25: icomode 00 reads the .ico file, but no file is named"):
        spherio_cli.run(c, tmp_path / "out")
    assert "loadeos: ieos" not in (tmp_path / "out" / "ztr.data").read_text()  # failed before the EOS was built


def test_widths_are_built_for_the_yields_the_chemistry_and_the_hadron_gas_eos(tmp_path):
    """switch widths: the yields, the chemical freeze-out and the hadron-gas EOS (ieos 01/02) over the
    Breit-Wigner masses are all built, and the EOS block passes the switch to the EOS (a surface read from a file
    has no EOS request)."""
    ok = loads("set ieos 07 switch quimfz off switch widths on", "w.optns", tmp_path)
    assert Feature("emission", plan.WIDTHS) in plan.requests(ok) and plan.not_built(ok) == []
    pce = loads("set ieos 07 switch widths on", "w.optns", tmp_path)
    assert Feature("emission", plan.WIDTHS_PCE) in plan.requests(pce) and plan.not_built(pce) == []
    for ieos in ("01", "02"):
        eos = loads(f"set ieos {ieos} switch quimfz off switch widths on", "w.optns", tmp_path)
        assert Feature("emission", plan.WIDTHS_EOS) in plan.requests(eos) and plan.not_built(eos) == []
    (tmp_path / "s.fzo").write_text("")
    read = loads("set ieos 02 switch quimfz off switch widths on fname fzout s.fzo read fzoutTable", "w.optns",
                 tmp_path)
    assert Feature("emission", plan.WIDTHS_EOS) not in plan.requests(read) and plan.not_built(read) == []
