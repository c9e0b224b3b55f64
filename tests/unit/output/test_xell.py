"""The hadron-list writers (xellwrite, ifzlistfmt 01-05): each file read back by an independent reader (uproot for
ROOT, a parser written here for each text format) and compared with the HadronList it was written from; the id
tables; atomic writes."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from spherio_cli.hadrons.species import load_species
from spherio_cli.output.xell import FILENAMES, WRITERS, UnknownId, block_number, ids, writer
from spherio_cli.state import HadronList

from ...helpers.consumers import therminator_text_reader

META = {"spherio_version": "9.9.9", "option_file": "run.optns", "seed": 7, "nfull": 2, "nfreeze": 2}
BLOCKS = [(0, 0, 5.25), (0, 1, 5.25), (1, 0, None), (1, 1, 0.5)]  # (event, freeze, b) ; (1, 0) is empty


def hadrons(seed: int, n: int) -> HadronList:
    """A HadronList over the whole species table (every kind of id), with decay chains (parent < row)."""
    rng = np.random.default_rng(seed)
    table = load_species()
    pdg = rng.choice(table.pdg[table.hadron], size=n)
    mass = rng.uniform(0.1, 2.5, n)
    p3 = rng.normal(0.0, 1.0, (n, 3))
    p = np.column_stack([np.sqrt(mass**2 + (p3**2).sum(1)), p3])
    x = np.column_stack([rng.uniform(0.5, 30.0, n), rng.normal(0.0, 8.0, (n, 3))])
    parent = np.array([int(rng.integers(-1, i)) if i and rng.random() < 0.5 else -1 for i in range(n)])
    decayed = np.zeros(n, bool)
    decayed[parent[parent >= 0]] = True
    return HadronList(pdg, x, p, mass, rng.integers(0, 10_000, n), parent, decayed)


@pytest.fixture(scope="module")
def lists() -> dict[tuple[int, int], HadronList]:
    return {(e, f): (hadrons(10 * e + f, 40) if (e, f) != (1, 0) else HadronList.empty()) for e, f, _ in BLOCKS}


def write(code: int, folder: Path, lists: dict[tuple[int, int], HadronList]) -> Path:
    path = folder / FILENAMES[code]
    with WRITERS[code](path, META) as w:
        for e, f, b in BLOCKS:
            w.add(e, f, lists[e, f], {} if b is None else {"b": b, "npart": 100})
    return path


def close(a: np.ndarray, b: np.ndarray, digits: int) -> None:
    """Agreement to the printed precision: ``digits`` significant digits."""
    np.testing.assert_allclose(a, b, rtol=0.6 * 10.0 ** (1 - digits), atol=1e-300)


def roots(parent: np.ndarray) -> np.ndarray:
    root = np.arange(parent.size)
    for i in range(parent.size):  # parent < row here, so one pass in row order settles every chain
        root[i] = root[parent[i]] if parent[i] >= 0 else i
    return root


# --- independent readers ----------------------------------------------------------------------------------------

def read_spherio(path: Path) -> tuple[list[str], list[dict]]:
    header, blocks = [], []
    for line in path.read_text().splitlines():
        m = re.fullmatch(r"# event (\d+) freeze (\d+) block (\d+) n (\d+) b (\S+)", line)
        if m:
            blocks.append({"event": int(m[1]), "freeze": int(m[2]), "block": int(m[3]), "n": int(m[4]),
                           "b": float(m[5]), "rows": []})
        elif line.startswith("#"):
            header.append(line)
        else:
            blocks[-1]["rows"].append(line.split())
    return header, blocks


def read_epos(path: Path) -> list[dict]:
    blocks = []
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            continue
        words = line.split()
        if words[0] == "event":
            blocks.append({"event": int(words[1]), "freeze": int(words[2]), "n": int(words[3]),
                           "b": float(words[4]), "rows": []})
        else:
            blocks[-1]["rows"].append(words)
    return blocks


def read_therminator(path: Path) -> tuple[list[str], list[dict]]:
    """THERMINATOR 2's own reading rule (tests/helpers/consumers.py), with the EVENT_ID read as hex: THERMINATOR's
    int extraction reads the 0x... id as 0, whatever it is (its own files too)."""
    ids = [int(m, 16) for m in re.findall(r"^#<EVENT_ID>\t0x([0-9A-F]+)\t</EVENT_ID>$", path.read_text(), re.M)]
    events = therminator_text_reader(path)
    assert [e["id"] for e in events] == [0] * len(events)
    blocks = [{"id": i, "n": e["n"], "rows": e["rows"]} for i, e in zip(ids, events, strict=True)]
    return path.read_text().split("\n")[:2], blocks


def read_oscar(path: Path) -> tuple[list[str], list[dict]]:
    lines = path.read_text().splitlines()
    header, blocks, open_block = lines[:3], [], None
    for line in lines[3:]:
        if m := re.fullmatch(r"# event (\d+) ensemble 0 out (\d+)", line):
            open_block = {"event": int(m[1]), "n": int(m[2]), "rows": []}
        elif m := re.fullmatch(r"# event (\d+) ensemble 0 end 0 impact +(\S+) scattering_projectile_target yes", line):
            assert open_block is not None and int(m[1]) == open_block["event"]
            open_block["b"] = float(m[2])
            blocks.append(open_block)
            open_block = None
        else:
            assert not line.startswith("#"), line
            open_block["rows"].append(line.split())  # type: ignore[index]
    assert open_block is None
    return header, blocks


# --- per format -------------------------------------------------------------------------------------------------

def test_spherio_list(tmp_path, lists):
    header, blocks = read_spherio(write(1, tmp_path, lists))
    assert header[0] == "# spherio hadron list (ifzlistfmt 01)"
    assert "# columns: i pdg t x y z E px py pz mass source parent decayed" in header
    assert "# seed: 7" in header
    assert [(b["event"], b["freeze"], b["block"]) for b in blocks] == [(0, 0, 0), (0, 1, 1), (1, 0, 2), (1, 1, 3)]
    for blk, (e, f, b) in zip(blocks, BLOCKS, strict=True):
        h = lists[e, f]
        assert blk["n"] == len(h) == len(blk["rows"]) and blk["b"] == (b or 0.0)
        if not len(h):
            continue
        rows = np.array(blk["rows"], dtype=object)
        ints = rows[:, [0, 1, 11, 12, 13]].astype(np.int64)
        np.testing.assert_array_equal(ints[:, 0], np.arange(len(h)))
        np.testing.assert_array_equal(ints[:, 1], h.pdg)
        np.testing.assert_array_equal(ints[:, 2], h.source)
        np.testing.assert_array_equal(ints[:, 3], h.parent)
        np.testing.assert_array_equal(ints[:, 4].astype(bool), h.decayed)
        floats = rows[:, 2:11].astype(float)
        close(floats[:, 0:4], h.x, 11)
        close(floats[:, 4:8], h.p, 11)
        close(floats[:, 8], h.mass, 11)


def test_epos_list(tmp_path, lists):
    blocks = read_epos(write(2, tmp_path, lists))
    assert [(b["event"], b["freeze"], b["b"]) for b in blocks] == [(e, f, b or 0.0) for e, f, b in BLOCKS]
    for blk, (e, f, _) in zip(blocks, BLOCKS, strict=True):
        h = lists[e, f]
        assert blk["n"] == len(h) == len(blk["rows"])
        if not len(h):
            continue
        rows = np.array(blk["rows"], dtype=object)
        n, nxs, ist, ity, ior, jor, zus = rows[:, :7].astype(np.int64).T
        np.testing.assert_array_equal(n, np.arange(1, len(h) + 1))
        for code, pdg in zip(nxs, h.pdg, strict=True):  # a NEXUS id stands for a class of PDG codes holding it
            assert int(pdg) in ids.from_nexus(int(code))
        np.testing.assert_array_equal(ist, h.decayed.astype(int))
        assert (ity == 60).all() and (jor == 0).all()
        np.testing.assert_array_equal(ior - 1, h.parent)
        np.testing.assert_array_equal(zus, np.where(h.parent >= 0, h.parent + 1, -2))
        floats = rows[:, 7:].astype(float)
        close(floats[:, [3, 0, 1, 2]], h.p, 8)
        close(floats[:, 4], h.mass, 8)
        close(floats[:, [8, 5, 6, 7]], h.x, 8)


def test_therminator_list(tmp_path, lists):
    header, blocks = read_therminator(write(3, tmp_path, lists))
    assert header == ["# THERMINATOR 2 text output",
                      "#<EVENT_ENTRY>\tEID\tfatherEID\tPID\tfatherPID\trootPID\tdecayed\tmass\tE\tp_x\tp_y\tp_z"
                      "\tt\tx\ty\tz\t</EVENT_ENTRY>"]
    assert [b["id"] for b in blocks] == [block_number(e, f, 2) for e, f, _ in BLOCKS]
    for blk, (e, f, _) in zip(blocks, BLOCKS, strict=True):
        h = lists[e, f]
        assert blk["n"] == len(h) == len(blk["rows"])
        if not len(h):
            continue
        rows = blk["rows"]
        eid, father, pid, fpid, rpid, decayed = rows[:, :6].astype(np.int64).T
        np.testing.assert_array_equal(eid, np.arange(len(h)))
        np.testing.assert_array_equal(father, h.parent)
        tid = ids.to_therminator(h.pdg)  # THERMINATOR's own ids
        np.testing.assert_array_equal(pid, tid)
        np.testing.assert_array_equal(fpid, np.where(h.parent >= 0, tid[np.maximum(h.parent, 0)], tid))
        np.testing.assert_array_equal(rpid, tid[roots(h.parent)])
        np.testing.assert_array_equal(decayed.astype(bool), h.decayed)
        floats = rows[:, 6:].astype(float)
        close(floats[:, 0], h.mass, 7)
        close(floats[:, 1:5], h.p, 7)
        close(floats[:, 5:9], h.x, 7)


def test_oscar_list(tmp_path, lists):
    header, blocks = read_oscar(write(5, tmp_path, lists))
    assert header[0] == "#!OSCAR2013 particle_lists t x y z mass p0 px py pz pdg ID charge"
    assert header[1] == "# Units: fm fm fm fm GeV GeV GeV GeV GeV none none e"
    assert header[2] == "# spherio_cli-9.9.9"
    assert [b["event"] for b in blocks] == [0, 1, 2, 3]
    text = (tmp_path / FILENAMES[5]).read_text()
    assert "# event 0 ensemble 0 end 0 impact   5.250 scattering_projectile_target yes\n" in text
    assert "# event 2 ensemble 0 end 0 impact   0.000 scattering_projectile_target yes\n" in text
    table = load_species()
    q_of = dict(zip(table.pdg.tolist(), table.Q.tolist(), strict=True))
    for blk, (e, f, b) in zip(blocks, BLOCKS, strict=True):
        h = lists[e, f]
        assert blk["n"] == len(h) == len(blk["rows"]) and blk["b"] == pytest.approx(b or 0.0, abs=5e-4)
        if not len(h):
            continue
        rows = np.array(blk["rows"], dtype=object)
        floats = rows[:, :9].astype(float)
        close(floats[:, 0:4], h.x, 9)
        close(floats[:, 4], h.mass, 9)
        close(floats[:, 5:9], h.p, 9)
        pdg, ident, q = rows[:, 9:].astype(np.int64).T
        np.testing.assert_array_equal(pdg, h.pdg)
        np.testing.assert_array_equal(ident, np.arange(len(h)))
        np.testing.assert_array_equal(q, [q_of[c] for c in h.pdg.tolist()])


def test_root_file(tmp_path, lists):
    """One tree ``particles``, one entry per (event, freeze-out), the hadrons as arrays of the entry (the layout of
    SMASH's and EPOS's ROOT outputs), read with uproot as a ROOT user reads it."""
    uproot = pytest.importorskip("uproot")
    path = write(4, tmp_path, lists)
    table = load_species()
    q_of = dict(zip(table.pdg.tolist(), table.Q.tolist(), strict=True))
    with uproot.open(path) as f:
        assert {k.split(";")[0] for k in f.keys()} == {"particles", "provenance"}
        assert '"seed": 7' in str(f["provenance"])
        tree = f["particles"]
        assert tree.num_entries == len(BLOCKS)
        assert set(tree.keys()) == {"event", "freeze", "block", "b", "n", "pdg", "charge", "E", "px", "py", "pz",
                                    "mass", "t", "x", "y", "z", "source", "parent", "decayed"}
        a = tree.arrays(library="np")
        np.testing.assert_array_equal(a["event"], [e for e, _, _ in BLOCKS])
        np.testing.assert_array_equal(a["freeze"], [fr for _, fr, _ in BLOCKS])
        np.testing.assert_array_equal(a["block"], [block_number(e, fr, 2) for e, fr, _ in BLOCKS])
        np.testing.assert_array_equal(a["b"], [b or 0.0 for _, _, b in BLOCKS])
        for k, (e, fr, _) in enumerate(BLOCKS):
            h = lists[e, fr]
            assert a["n"][k] == len(h) == len(a["pdg"][k])
            np.testing.assert_array_equal(a["pdg"][k], h.pdg)
            np.testing.assert_array_equal(a["charge"][k], [q_of[c] for c in h.pdg.tolist()])
            np.testing.assert_array_equal(np.column_stack([a[c][k] for c in ("t", "x", "y", "z")]).reshape(-1, 4), h.x)
            np.testing.assert_array_equal(np.column_stack([a[c][k] for c in ("E", "px", "py", "pz")]).reshape(-1, 4),
                                          h.p)
            for c in ("mass", "source", "parent", "decayed"):
                np.testing.assert_array_equal(a[c][k], getattr(h, c))


def test_root_file_in_baskets_and_empty(tmp_path, monkeypatch):
    """Entries gathered into baskets keep their order across baskets; a list with no block is a tree with none."""
    uproot = pytest.importorskip("uproot")
    from spherio_cli.output.xell import root

    monkeypatch.setattr(root, "BASKET_HADRONS", 50)
    path = tmp_path / "h.root"
    blocks = [hadrons(s, 30) for s in range(5)]
    with WRITERS[4](path, META) as w:
        for k, h in enumerate(blocks):
            w.add(k, 0, h, {"b": float(k)})
    with uproot.open(path) as f:
        a = f["particles"].arrays(library="np")
        assert list(a["event"]) == list(range(5)) and list(a["b"]) == [0.0, 1.0, 2.0, 3.0, 4.0]
        for k, h in enumerate(blocks):
            np.testing.assert_array_equal(a["px"][k], h.p[:, 1])
    empty = tmp_path / "e.root"
    with WRITERS[4](empty, META):
        pass
    with uproot.open(empty) as f:
        assert f["particles"].num_entries == 0 and "pdg" in f["particles"].keys()


# --- the id tables -----------------------------------------------------------------------------------------------

IDTRAFO_GROUND = {  # EPOS idtrafo, table 'nxs|pdg|...', first block (entries for hadrons in spherio's table)
    22: 10, 111: 110, 211: 120, 221: 220, 321: 130, 311: 230, 331: 330, 113: 111, 213: 121, 223: 221, 323: 131,
    313: 231, 333: 331, 2212: 1120, 2112: 1220, 3122: 2130, 3222: 1130, 3212: 1230, 3112: 2230, 3322: 1330,
    3312: 2330, 2224: 1111, 2214: 1121, 2114: 1221, 1114: 2221, 3224: 1131, 3214: 1231, 3114: 2231, 3324: 1331,
    3314: 2331, 3334: 3331,
}


def test_nexus_ids_of_the_ground_states_follow_idtrafo():
    for pdg, nxs in IDTRAFO_GROUND.items():
        assert ids.nexus_ground(pdg) == nxs == ids.nexus_id(pdg)
        if pdg not in (22, 111, 221, 331, 113, 223, 333):
            assert ids.nexus_id(-pdg) == -nxs


def test_nexus_table_covers_every_species_and_round_trips():
    table = load_species()
    nexus = ids.nexus_table()
    assert set(nexus) == set(table.pdg.tolist())
    for pdg in table.pdg.tolist():
        nxs = ids.nexus_id(pdg)
        assert nexus[pdg] == nxs and pdg in ids.from_nexus(nxs)
        assert ids.nexus_id(-pdg) == -nxs if pdg in table and -pdg in table else True
        assert all(np.sign(p) == np.sign(pdg) or nxs in (110, 220, 330, 111, 221, 331) for p in ids.from_nexus(nxs))
    # a one-to-one NEXUS id translates back exactly (pi, K, nucleons, hyperons, ...)
    for pdg in IDTRAFO_GROUND:
        assert ids.from_nexus(IDTRAFO_GROUND[pdg]) == (pdg,) or IDTRAFO_GROUND[pdg] == 1331 or \
            IDTRAFO_GROUND[pdg] == 2331
    np.testing.assert_array_equal(ids.to_nexus(table.pdg), [nexus[p] for p in table.pdg.tolist()])


def test_nexus_fallback_is_the_documented_rule():
    assert ids.nearest_classes() == ids.NEXUS_NEAREST
    assert not set(ids.NEXUS_NEAREST) & set(ids.NEXUS_EXCITED)
    # N(1900)+ (spherio's code 9912214, the file's 42124) joins N(1700-1720)+
    assert ids.nexus_id(9912214) == 1127 and ids.nexus_id(-9912214) == -1127


def test_unknown_ids_are_errors():
    with pytest.raises(UnknownId, match="no NEXUS/EPOS id"):
        ids.nexus_id(4122)  # Lambda_c: not in spherio's table
    with pytest.raises(UnknownId):
        ids.charge(np.array([9999999]))
    with pytest.raises(ValueError, match="valid: 01, 02, 03, 04, 05"):
        writer(6)


def test_therminator_ids_are_those_of_therminators_own_table():
    """The ids of list 03 are THERMINATOR's (SHARE's particles.data, tests/data/therminator): the packaged
    therminator-ids.csv is what the quantum numbers and nominal masses give against that table, every id written
    names in THERMINATOR's table a state of the same charge, baryon number, strangeness and spin, and the
    ground states keep their PDG codes."""
    from ...helpers.consumers import share_entries, share_ids
    from ...helpers.paths import ROOT

    table = load_species()
    path = ROOT / "tests" / "data" / "therminator" / "particles.data"
    derived = share_ids(path, table)
    assert ids.therminator_ids() == {p: mc for p, (mc, _) in derived.items() if mc != p}
    written = ids.to_therminator(table.pdg)
    by_name = {e["name"]: e for e in share_entries(path)}  # (the table repeats a few MC codes)
    for i, (pdg, tid) in enumerate(zip(table.pdg.tolist(), written.tolist(), strict=True)):
        if pdg in derived:
            e = by_name[derived[pdg][1]]
            assert e["mc"] == tid and (e["Q"], e["B"], e["S"]) == (table.Q[i], table.B[i], table.S[i]), pdg
            assert e["J"] == (table.g[i] - 1) / 2
        else:  # a state THERMINATOR's table does not have (or gives other quantum numbers): its PDG code
            assert tid == pdg
    for pdg in (211, -211, 111, 321, -321, 311, 2212, -2212, 2112, 3122, 3222, 3312, 3334, 2224, 113, 223, 333):
        assert ids.to_therminator(np.array([pdg]))[0] == pdg
    assert ids.to_therminator(np.array([2228, -2228])).tolist() == [1118, -1118]  # Delta(1950)++
    np.testing.assert_array_equal(ids.charge(table.pdg), table.Q)


# --- atomic writes and the interface -----------------------------------------------------------------------------

@pytest.mark.parametrize("code", sorted(WRITERS))
def test_no_partial_file_on_an_exception(tmp_path, code, lists):
    path = tmp_path / FILENAMES[code]
    with pytest.raises(RuntimeError, match="boom"), WRITERS[code](path, META) as w:
        w.add(0, 0, lists[0, 0], {"b": 1.0})
        assert not path.exists()
        raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("code", sorted(WRITERS))
def test_the_old_file_stays_until_close(tmp_path, code, lists):
    path = tmp_path / FILENAMES[code]
    path.write_text("old")
    w = WRITERS[code](path, META)
    w.add(0, 0, lists[0, 0], {})
    assert path.read_text() == "old"
    assert w.close() == path and w.close() == path
    assert path.read_bytes() != b"old" and [p.name for p in tmp_path.iterdir()] == [path.name]
    with pytest.raises(ValueError, match="closed"):
        w.add(0, 1, lists[0, 0], {})


def test_block_numbers():
    assert block_number(3, 1, 4) == 13
    with pytest.raises(ValueError, match="nfreeze"):
        block_number(0, 2, 2)


@pytest.mark.parametrize("code", sorted(WRITERS))
def test_hadron_bytes_bounds_the_file(tmp_path, code):
    """The room the batch keeps for an event's hadrons before it writes them (output/atomic.reserve) is enough:
    each hadron takes at most ``hadron_bytes`` of the file, header and block lines included."""
    many = hadrons(3, 5000)
    path = tmp_path / FILENAMES[code]
    with WRITERS[code](path, META) as w:
        for freeze in range(2):
            w.add(0, freeze, many, {"b": 12.5, "npart": 2})
    assert 0 < path.stat().st_size <= 2 * len(many) * WRITERS[code].hadron_bytes
