"""pipeline.py: what a configuration asks of each stage, and the stop at stages that are not built."""

from __future__ import annotations

import pytest

from spherio_cli import pipeline
from spherio_cli.errors import NotAvailableError
from spherio_cli.options import load, loads
from spherio_cli.options.presets import GAUSSIAN_IC, TF_FROM_B

from ..conftest import AUAU


def test_requests_follow_the_options_and_the_preset():
    asked = pipeline.requests(load(AUAU))
    names = [str(f) for f in asked]
    assert names[0] == "eos: ieos 02: MIT bag + hadron resonance gas with local strangeness neutrality"
    assert TF_FROM_B in asked
    assert [f.stage for f in asked] == sorted((f.stage for f in asked),
                                              key=[s.name for s in pipeline.STAGES].index)
    assert any("quimfz" in n for n in names) and not any(f.stage == "hbt" for f in asked)


def test_reading_the_freezeout_table_skips_the_ic_and_the_hydro(tmp_path):
    (tmp_path / "s.fzo").write_text("")
    c = loads("fname fzout s.fzo read fzoutTable switch ihbt on", "r.optns", tmp_path)
    stages = {f.stage for f in pipeline.requests(c)}
    assert stages == {"eos", "freezeout", "hbt"}


def test_a_built_stage_refuses_what_it_does_not_provide(tmp_path, monkeypatch):
    c = loads("set ibugflg 11", "g.optns", tmp_path)
    assert GAUSSIAN_IC in pipeline.requests(c)
    monkeypatch.setitem(pipeline.BUILT, "ic", frozenset({"icomode 00: anything"}))
    assert GAUSSIAN_IC in pipeline.unavailable(c)
    with pytest.raises(NotAvailableError, match="Gaussian-like IC"):
        pipeline.run(c.replace("test", seed=1), tmp_path / "out")
    assert "not available in this build" in (tmp_path / "out" / "ztr.data").read_text()


def test_run_stops_at_the_first_stage_not_built(tmp_path):
    result = pipeline.run(load(AUAU), tmp_path / "auau")
    assert not result.complete and result.not_built[0].name == "eos"
    assert result.events_done == 0 and result.config.run.seed >= 0
