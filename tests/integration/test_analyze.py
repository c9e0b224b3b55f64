"""``analyze()`` on a small spherio.h5 written with RunFile from generated hadrons of known v2, v3: the outputs
exist, have units and headers, and hold the input flow."""

from __future__ import annotations

import csv

import h5py
import numpy as np
import pytest

from spherio_cli.analysis.analyze import analyze, parse_classes
from spherio_cli.errors import UserError
from spherio_cli.output.hdf5 import RunFile

from ..helpers.flow import generate
from ..helpers.flow import hadron_list as hadrons

pytestmark = pytest.mark.slow  # 6 s on the 2-core CI machine: outside make test-fast

@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    rng = np.random.default_rng(11)
    events = generate(rng, n_events=80, nfreeze=2, m_range=(500, 700))
    with RunFile(out / "spherio.h5", "test", "set nfreeze 2\n", '{"nfreeze": 2, "idimension": 3}', 11) as rf:
        for i, ev in enumerate(events):
            group = rf.event(i)
            for f, s in enumerate(ev):
                h = hadrons(rng, *s)
                rf.write(f"{group}/hadrons/{f:03d}", h.arrays(), {"freeze": f})
            rf.finish_event(group, "ok", b=float(rng.uniform(0, 12)))
        group = rf.event(80)
        rf.finish_event(group, "failed", diagnostic="test")  # skipped
    return out


def test_analyze_one_class(run, tmp_path):
    summary = analyze(run, output=tmp_path)
    assert summary["n_events"] == 80 and summary["n_finished"] == 81
    (cls,) = summary["classes"]
    for n, v in {2: 0.08, 3: 0.04}.items():
        for meth in ("{2}", "{4}", "{EP}"):
            val, err = cls[f"v{n}{meth}"]
            assert abs(val - v) < 4 * err, (n, meth, val, err)
    assert cls["dNch/deta"][0] > 0 and 0.3 < cls["<pT>(pi+)"][0] < 1.5
    with h5py.File(tmp_path / "analysis.h5", "r") as h5:
        assert h5["events/b"].attrs["units"] == "fm"
        assert h5["classes/all/mean_pt_pi+"].attrs["units"] == "GeV"
        assert h5["classes/all/spectrum_K+"].attrs["units"] == "GeV^-2"
        v2pt = h5["classes/all/flow/v{2}(pT)"][()]
        assert v2pt.shape == (3, h5["classes/all/flow/pt_edges"].size - 1)
        assert h5["events/two"].shape == (80, 3)
    names = {p.name for p in (tmp_path / "analysis").iterdir()}
    assert {"events.csv", "centrality.csv", "dndeta.csv", "dndy.csv", "spectra.csv", "mean_pt.csv", "flow.csv",
            "flow_pt.csv"} <= names
    with open(tmp_path / "analysis" / "flow.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    v22 = next(r for r in rows if r["n"] == "2" and r["quantity"] == "v{2}")
    assert abs(float(v22["value"]) - 0.08) < 4 * float(v22["error"])


def test_analyze_centrality_classes(run, tmp_path):
    summary = analyze(run, "0-50,50-100", centrality="rank", output=tmp_path)
    a, b = summary["classes"]
    assert a["n_events"] == b["n_events"] == 40 and a["b_mean"] < b["b_mean"]
    for cls in (a, b):
        val, err = cls["v2{2}"]
        assert abs(val - 0.08) < 4 * err
    with h5py.File(tmp_path / "analysis.h5", "r") as h5:
        assert list(h5["centrality/c_hi"][()]) == [50, 100]
        assert h5["centrality/v2{2}"].shape == (2, 2)
    table = analyze(run, [0, 20, 92], centrality="table", output=tmp_path)
    assert sum(c["n_events"] for c in table["classes"]) == 80  # b < 12 fm: all within 0-92 %


def test_centrality_is_the_systems_not_a_rank_in_the_run(tmp_path):
    """A run of central events (b 1.0, 2.54, 3.62 fm: 0-6% of Au+Au at 200 GeV) gets centralities of the collision
    system's cross-section, within 0.3% of the manual's table (b = 2.55 fm at 3%, 3.64 at 6%), not its own ranks;
    the rank is the next column."""
    rng = np.random.default_rng(5)
    events = generate(rng, n_events=3, nfreeze=1, m_range=(300, 400))
    conf = '{"nfreeze": 1, "idimension": 3, "maproj": 197, "matarg": 197, "ecms": 200.0}'
    with RunFile(tmp_path / "spherio.h5", "test", "set nfreeze 1\n", conf, 5) as rf:
        for i, (ev, b) in enumerate(zip(events, (1.0, 2.54, 3.62), strict=True)):
            group = rf.event(i)
            rf.write(f"{group}/hadrons/000", hadrons(rng, *ev).arrays(), {"freeze": 0})
            rf.finish_event(group, "ok", b=b)
    analyze(tmp_path, output=tmp_path)
    with open(tmp_path / "analysis" / "events.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    cent = [float(r["centrality_pct"]) for r in rows]
    assert cent[0] == pytest.approx(3.0 * (1.0 / 2.54) ** 2, abs=0.05)  # c grows as b^2 where P(b) = 1
    assert cent[1] == pytest.approx(3.0, abs=0.3) and cent[2] == pytest.approx(6.0, abs=0.3)
    assert [float(r["rank_pct"]) for r in rows] == pytest.approx([100 / 6, 50, 500 / 6])


def test_analyze_errors(tmp_path):
    with pytest.raises(UserError, match="no such file"):
        analyze(tmp_path)
    with pytest.raises(UserError):
        parse_classes("10-5")
    assert parse_classes("0-10, 10-20") == [(0, 10), (10, 20)]


def test_the_flow_picture_after_analyze(run, tmp_path):
    """``spherio plot``'s flow panel draws v_n{2}(pT) of OUT/analysis.h5 (a non-empty PNG and PDF)."""
    from spherio_cli.analysis import plots

    analyze(run)  # into the run's folder, where the picture looks for analysis.h5
    for fmt in ("png", "pdf"):
        written = plots._flow_plot(run / "spherio.h5", 0, tmp_path, fmt, "test")
        assert len(written) == 1 and written[0].stat().st_size > 5_000
    assert (tmp_path / "flow.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
