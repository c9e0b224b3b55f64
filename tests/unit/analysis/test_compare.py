"""``spherio compare``'s parts: the data-table format and its checks, the shipped tables and their citations, the
centrality of an event from its b, and the model against data on a spherio.h5 written from hadrons of known
multiplicity, <pT>, flow and HBT radii (the model's numbers recomputed here from the hadrons themselves)."""

from __future__ import annotations

import csv
import json
import math
import re

import numpy as np
import pytest

from spherio_cli.analysis.compare import (
    COLUMNS,
    DATA,
    HEADER,
    TableError,
    compare,
    data_tables,
    matching_tables,
    read_table,
)
from spherio_cli.errors import UserError
from spherio_cli.ic.glauber_nuclei import centrality_b, centrality_percent
from spherio_cli.output.hdf5 import RunFile

from ...helpers.flow import generate, hadron_list

HEAD = {"experiment": "TEST", "reference": "a table made for this test", "doi": "none", "arxiv": "none",
        "table": "Table 0", "source": "none", "system": "Au+Au", "sqrt_s_nn_gev": "200", "x": "centrality",
        "window": "|eta| < 1, 0.2 < pT < 5 GeV", "errors": "stat and sys absolute"}


def table_text(rows: list[str], **head: str) -> str:
    meta = {**HEAD, **head}
    return "".join(f"# {k}: {v}\n" for k, v in meta.items() if v) + ",".join(COLUMNS) + "\n" + \
        "".join(r + "\n" for r in rows)


def write_table(folder, name: str, rows: list[str], **head: str):
    path = folder / f"{name}.csv"
    path.write_text(table_text(rows, **head))
    return path


# --- the format ---------------------------------------------------------------------------------------------------


def test_a_table_reads_with_its_header_and_windows(tmp_path):
    t = read_table(write_table(tmp_path, "t", ["dndeta,charged,0,5,,655,5,35", "v2_2,charged,10,20,,0.05,0,0.003"]))
    assert t.name == "t" and t.system == (79, 197) and t.sqrt_s == 200.0 and t.x == "centrality"
    assert t.eta_max == 1.0 and t.pt_range == (0.2, 5.0)
    assert t.rows[0].value == 655 and t.rows[0].error == pytest.approx(math.hypot(5, 35))
    assert t.rows[1].c_lo == 10 and t.rows[1].x is None


@pytest.mark.parametrize("rows, head, line, message", [
    (["dndeta,charged,0,5,,655,5,35"], {"table": ""}, 0, "lacks '# table"),
    (["dndeta,charged,0,5,,655,5,35"], {"system": "Pb+Au"}, 0, "system 'Pb+Au'"),
    (["dndeta,charged,5,5,,655,5,35"], {}, 1, "centrality class 5-5"),
    (["dndeta,charged,0,5,,655,x,35"], {}, 1, "not a number"),
    (["dndeta,charged,0,5,0.1,655,5,35"], {}, 1, "x is empty exactly"),
    (["dndeta,charged,0,5,,655,-5,35"], {}, 1, "errors >= 0"),
    (["dndeta,charged,0,5,,655,0,0"], {}, 1, "without an error"),
    (["dndeta,pi+,0,5,,655,5,35"], {}, 1, "particle 'pi+' for dndeta"),
    (["r_out,pi,0,5,,6,0.1,0.3"], {}, 1, "r_out against centrality"),
    (["v3_2,charged,0,5,,0.02,0,0.001"], {}, 1, "observable 'v3_2'"),
    (["dndeta,charged,0,5,,655,5"], {}, 1, "7 cells"),
    (["dndeta,charged,0,5,,655,5,35", ""], {}, 2, "blank line"),
])
def test_a_bad_table_is_refused_with_its_file_and_line(tmp_path, rows, head, line, message):
    """``line``: the row after the column line (0: the column line, where the header is checked)."""
    path = write_table(tmp_path, "bad", rows, **head)
    columns = path.read_text().splitlines().index(",".join(COLUMNS)) + 1
    with pytest.raises(TableError, match=re.escape(message)) as info:
        read_table(path)
    assert f"bad.csv:{columns + line}:" in str(info.value)


def test_the_column_line_is_checked(tmp_path):
    path = tmp_path / "cols.csv"
    path.write_text(table_text([]).replace(",".join(COLUMNS), "observable,value") + "dndeta,1\n")
    with pytest.raises(TableError, match="column line"):
        read_table(path)


# --- the shipped tables -------------------------------------------------------------------------------------------


SHIPPED = sorted(DATA.glob("*.csv"))


def test_data_are_shipped_for_rhic_and_the_lhc():
    tables = data_tables()
    systems = {(t.meta["system"], t.sqrt_s) for t in tables}
    assert {("Au+Au", 200.0), ("Pb+Pb", 2760.0)} <= systems
    observables = {r.observable for t in tables for r in t.rows}
    assert {"dndeta", "dndy", "mean_pt", "v2_2", "v2_4", "r_out", "r_side", "r_long"} <= observables


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_each_shipped_table_has_its_citation(path):
    t = read_table(path)
    assert set(HEADER) <= set(t.meta)
    assert t.meta["experiment"].lower() in path.stem  # the file is named after its experiment
    assert re.match(r"10\.\d{4,}/\S+$", t.meta["doi"]), t.meta["doi"]  # a published paper
    assert re.search(r"\b(Table|Fig\.)\s*\S+", t.meta["table"]), t.meta["table"]  # where in the paper
    assert t.meta["source"].startswith("http")
    assert re.search(r"(Phys\. Rev\.|Phys\. Lett\.|Nucl\. Phys\.|JHEP|Eur\. Phys\.)", t.meta["reference"])
    assert t.eta_max is not None  # every measurement says its acceptance


# --- centrality from b --------------------------------------------------------------------------------------------


def test_centrality_percent_inverts_centrality_b():
    fractions = np.array([0.05, 0.1, 0.3, 0.6])
    b = centrality_b(197, 197, 200.0, fractions)
    assert centrality_percent(197, 197, 200.0, b) == pytest.approx(100 * fractions, rel=2e-3)
    # the geometric limit at small b: c = pi b^2 / sigma_AB
    small = centrality_percent(197, 197, 200.0, [1.0])[0]
    assert small == pytest.approx(100 * 0.05 * (1.0 / b[0]) ** 2, rel=0.02)


# --- the model against data on a run of known hadrons -------------------------------------------------------------


N_EVENTS = 40
KT = np.array([0.2, 0.3, 0.4, 0.5])


def write_run(out, b_range=(0.0, 8.0), seed=5, system=(79, 197), ecms=200.0):
    """N_EVENTS Au+Au events with b in b_range (sqrt-uniform), 2 samplings each, v2 = 0.08, and HBT radii
    R_out = 6 - 2 k_T (+ 0.1 per event index) on four K_T; returns b and the hadron lists."""
    rng = np.random.default_rng(seed)
    events = generate(rng, n_events=N_EVENTS, nfreeze=2, m_range=(900, 1100))
    conf = {"nfreeze": 2, "idimension": 3, "laproj": system[0], "maproj": system[1], "latarg": system[0],
            "matarg": system[1], "ecms": ecms, "bminim": b_range[0], "bmaxim": b_range[1]}
    b = np.sqrt(rng.uniform(b_range[0] ** 2, b_range[1] ** 2, N_EVENTS))
    lists = []
    with RunFile(out / "spherio.h5", "test", "set nfreeze 2\n", json.dumps(conf), seed) as rf:
        for i, ev in enumerate(events):
            group = rf.event(i)
            lists.append([hadron_list(rng, *s) for s in ev])
            for f, h in enumerate(lists[-1]):
                rf.write(f"{group}/hadrons/{f:03d}", h.arrays(), {"freeze": f})
            zeros = np.zeros(KT.size)
            hbt = {"kt": KT, "lam": zeros + 0.5, "lam_err": zeros + 0.01, "r_out": 6.0 - 2.0 * KT + 0.1 * i,
                   "r_out_err": zeros + 0.1, "r_side": 5.0 - KT, "r_side_err": zeros + 0.1, "r_long": 8.0 - 4 * KT,
                   "r_long_err": zeros + 0.1}
            rf.write(f"{group}/hbt", hbt, {"m": 0.13957})
            rf.finish_event(group, "ok", b=float(b[i]))
    return b, lists


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """40 Au+Au events with b from 0 to 8 fm (module docstring of write_run)."""
    out = tmp_path_factory.mktemp("run")
    b, lists = write_run(out)
    return out, b, lists


def class_of(b: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """The events in [lo, hi) % by the Glauber b edges (centrality_b, independent of the inversion)."""
    edges = [0.0 if lo == 0 else centrality_b(197, 197, 200.0, lo / 100), centrality_b(197, 197, 200.0, hi / 100)]
    return np.nonzero((b >= edges[0]) & (b < edges[1]))[0]


def test_compare_against_the_hadrons_themselves(run, tmp_path):
    out, b, lists = run
    data = tmp_path / "data"
    data.mkdir()
    write_table(data, "test_centrality", ["dndeta,charged,0,10,,400,0,20", "dndeta,charged,10,20,,300,0,20",
                                          "dndeta,charged,20,28,,200,0,20", "dndeta,charged,30,40,,100,0,10",
                                          "dndy,pi+,0,10,,150,5,10", "mean_pt,pi+,0,10,,0.6,0,0.03",
                                          "v2_2,charged,0,10,,0.07,0,0.005", "v2_2,charged,10,20,,0.08,0,0.005"])
    write_table(data, "test_hbt", ["r_out,pi,0,20,0.25,5.5,0,0.2", "r_side,pi,0,20,0.45,4.5,0,0.2",
                                   "r_long,pi,0,20,0.8,3.0,0,0.2"], x="kt", window="|y| < 0.5")
    write_table(data, "other_energy", ["dndeta,charged,0,10,,1600,0,60"], system="Pb+Pb", sqrt_s_nn_gev="2760",
                window="|eta| < 0.5")
    result = compare(out, tmp_path / "cmp", tables=data_tables(data))
    assert [t.name for t in result.tables] == ["test_centrality", "test_hbt"]  # the Pb+Pb table is not this run's
    ((lo, hi),) = result.windows
    assert lo == 0.0 and hi == pytest.approx(29.0, abs=1.0)
    got = {(p.row.observable, p.row.particle, p.row.c_lo, p.row.x): p for p in result.points}
    assert ("dndeta", "charged", 30.0, None) not in got  # 30-40% lies outside the run's window: not listed

    for lo, hi in ((0, 10), (10, 20), (20, 28)):
        idx = class_of(b, lo, hi)
        per = [np.mean([np.sum((np.abs(h.final.pseudorapidity) < 1) & (np.abs(h.final.pdg) != 111)) / 2.0
                        for h in lists[j]]) for j in idx]
        p = got[("dndeta", "charged", float(lo), None)]
        assert p.n_events == idx.size
        assert p.model == pytest.approx(np.mean(per), rel=1e-12)
        assert p.model_error == pytest.approx(np.std(per, ddof=1) / math.sqrt(len(per)), rel=1e-9)
        assert p.pull == pytest.approx((p.model - p.row.value) / math.hypot(p.model_error, 20.0), rel=1e-12)

    idx = class_of(b, 0, 10)
    pions = [[h.final for h in lists[j]] for j in idx]
    sel = [[(h.pdg == 211) & (np.abs(h.rapidity) < 0.5) for h in ev] for ev in pions]
    counts = [np.mean([s.sum() for s in ev]) for ev in sel]
    assert got[("dndy", "pi+", 0.0, None)].model == pytest.approx(np.mean(counts), rel=1e-12)
    pts = np.concatenate([h.pt[s] for ev, ss in zip(pions, sel, strict=True) for h, s in zip(ev, ss, strict=True)])
    assert got[("mean_pt", "pi+", 0.0, None)].model == pytest.approx(pts.mean(), rel=1e-12)
    for lo in (0.0, 10.0):
        p = got[("v2_2", "charged", lo, None)]
        assert abs(p.model - 0.08) < 4 * p.model_error and p.model_error < 0.01

    in_hbt = class_of(b, 0, 20)
    assert got[("r_out", "pi", 0.0, 0.25)].model == pytest.approx(6.0 - 0.5 + 0.1 * in_hbt.mean(), rel=1e-12)
    assert got[("r_side", "pi", 0.0, 0.45)].model == pytest.approx(4.55, rel=1e-12)
    assert ("r_long", "pi", 0.0, 0.8) not in got  # k_T 0.8 is beyond the run's 0.2-0.5 GeV
    assert any("r_long pi 0-20% at x = 0.8" in s for s in result.skipped)

    with open(tmp_path / "cmp" / "compare.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == len(result.points)
    first = next(r for r in rows if r["observable"] == "dndeta" and r["c_lo"] == "0")
    assert float(first["model"]) == pytest.approx(got[("dndeta", "charged", 0.0, None)].model, rel=1e-5)
    assert float(first["data"]) == 400 and float(first["data_err"]) == 20
    assert (tmp_path / "cmp" / "test_centrality.png").stat().st_size > 0
    assert (tmp_path / "cmp" / "test_hbt.png").stat().st_size > 0


def test_v2_against_pt_is_the_differential_cumulant_at_the_datas_points(run, tmp_path):
    """The hadrons carry v2 = 0.08 at every pT (no fluctuations): v2{2}(pT) and v2{4}(pT) of the class are 0.08
    within 4 of their jackknife errors at the data's pT (interpolated between the flow bins' centres, 0.3 to 2.75
    GeV), and a point beyond the last centre is listed as skipped, not compared."""
    out, b, _ = run
    data = tmp_path / "data"
    data.mkdir()
    rows = [f"{o},charged,0,20,{x},0.08,0,0.005" for o in ("v2_2", "v2_4") for x in (0.5, 0.9, 1.75, 4.0)]
    write_table(data, "test_pt", rows, x="pt", window="|eta| < 1, 0.2 < pT < 3 GeV")
    result = compare(out, tmp_path / "cmp", plots=False, tables=data_tables(data))
    got = {(p.row.observable, p.row.x): p for p in result.points}
    assert sorted(got) == [(o, x) for o in ("v2_2", "v2_4") for x in (0.5, 0.9, 1.75)]
    for p in got.values():
        assert p.n_events == class_of(b, 0, 20).size
        assert 0.0 < p.model_error < 0.02 and abs(p.model - 0.08) < 4 * p.model_error, (p.row, p.model)
    assert sum("at x = 4" in s for s in result.skipped) == 2


def test_the_star_v2_pt_table_is_compared_in_its_class(run, tmp_path):
    """The shipped STAR v2{4}(pT) of 10-40 % (PRC 77 054901): the run (0-29 %) does not cover the class, so it is
    not listed; a run declared 10-40 % is compared at the table's pT up to the last flow bin's centre."""
    out, _, _ = run
    star = [t for t in data_tables() if t.name == "star_auau200_v2_pt"]
    assert [len(t.rows) for t in star] == [20] and star[0].pt_range == (0.15, 2.0)
    result = compare(out, tmp_path / "a", plots=False, tables=star)
    assert result.points == []
    declared = compare(out, tmp_path / "b", centrality="10-40", plots=False, tables=star)
    xs = sorted(p.row.x for p in declared.points)
    assert xs[0] == pytest.approx(0.330488) and xs[-1] == pytest.approx(2.578) and len(xs) == 11
    assert sum("outside the flow bins" in s for s in declared.skipped) == 9  # 2.80 to 6.05 GeV


def test_a_declared_class_takes_every_event(run, tmp_path):
    out, _, _ = run
    data = tmp_path / "data"
    data.mkdir()
    write_table(data, "t", ["dndeta,charged,0,5,,400,0,20", "dndeta,charged,5,10,,350,0,20"])
    result = compare(out, tmp_path / "cmp", centrality="0-5", plots=False, tables=data_tables(data))
    (p,) = result.points  # 5-10% is not covered by the declared 0-5%
    assert p.row.c_hi == 5 and p.n_events == N_EVENTS


def test_compare_refuses_what_it_cannot_compare(run, tmp_path):
    out, _, _ = run
    with pytest.raises(UserError, match=r"no spherio\.h5"):
        compare(tmp_path / "nothing")
    data = tmp_path / "data"
    data.mkdir()
    write_table(data, "t", ["dndeta,charged,0,10,,1600,0,60"], system="Pb+Pb", sqrt_s_nn_gev="2760",
                window="|eta| < 0.5")
    with pytest.raises(UserError, match=r"no published data for .*200 GeV"):
        compare(out, tmp_path / "cmp", tables=data_tables(data))
    assert matching_tables((79, 197, 79, 197), 200.0, data_tables(data)) == []
    assert [t.name for t in matching_tables((82, 208, 82, 208), 2760.0 * 1.005, data_tables(data))] == ["t"]



def test_the_calibration_targets_are_the_shipped_data():
    """make calibrate's targets and spherio compare's tables are the same numbers (one source for each)."""
    from spherio_cli.analysis.calibration import TARGETS

    rows = {(t.name, r.c_lo, r.c_hi): r for t in data_tables() for r in t.rows if r.observable == "dndeta"
            and t.x == "centrality"}
    alice = rows[("alice_pbpb2760_dndeta_centrality", 0.0, 5.0)]
    assert (alice.value, alice.error) == (TARGETS["pbpb"].value, TARGETS["pbpb"].error)
    phobos = [rows[("phobos_auau200_dndeta_centrality", lo, hi)].value for lo, hi in ((0.0, 3.0), (3.0, 6.0))]
    assert np.mean(phobos) == TARGETS["auau"].value


def test_runs_of_several_classes_are_compared_together(run, tmp_path):
    """One run per centrality window, as a shell loop over --centrality makes them: each class is compared with
    the events of the runs that cover it, and a run of another system is refused."""
    out, b, _ = run
    peripheral = tmp_path / "peripheral"
    peripheral.mkdir()
    b2, _ = write_run(peripheral, (8.0, 10.5), seed=6)
    data = tmp_path / "data"
    data.mkdir()
    write_table(data, "t", ["dndeta,charged,20,28,,200,0,20", "dndeta,charged,30,40,,100,0,10",
                            "dndeta,charged,50,60,,50,0,5"])
    result = compare([out, peripheral], tmp_path / "cmp", plots=False, tables=data_tables(data))
    assert len(result.windows) == 2 and result.n_events == 2 * N_EVENTS
    got = {p.row.c_lo: p for p in result.points}
    assert set(got) == {20.0, 30.0}  # 50-60% is beyond both windows
    assert got[20.0].n_events == class_of(b, 20, 28).size + class_of(b2, 20, 28).size
    assert got[30.0].n_events == class_of(b2, 30, 40).size > 0
    other = tmp_path / "pbpb"
    other.mkdir()
    write_run(other, system=(82, 208), ecms=2760.0)
    with pytest.raises(UserError, match="runs of one system and energy"):
        compare([out, other], tmp_path / "cmp2", plots=False, tables=data_tables(data))
