"""The hadron lists of a real run, read by the programs that read them: THERMINATOR 2 and SMASH by their reading
rules written from their sources (tests/helpers/consumers.py), sparkx and hic as installed, uproot for ROOT. Each
reads every event, and what it reads equals the hadrons in spherio.h5 (docs/xell.md)."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from spherio_cli.hadrons.species import load_species
from spherio_cli.output.hdf5 import event_attributes, read_hadrons
from spherio_cli.output.xell.ids import to_therminator

from ..helpers.cli import spherio
from ..helpers.consumers import smash_charge, smash_codes, smash_list_modus, therminator_text_reader

pytestmark = pytest.mark.slow  # about 15 s on the 2-core CI machine

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 12 set nyico 12 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 2 set idecaymode 00\n"
       "set bminim 2 set bmaxim 8 set nfull 2 switch xell on\n")


SMASH_LEAVES_OUT = {10333, 32224, 32214, 32114, 31114}
"""The species of spherio's table SMASH's particles.txt does not list: h1(1415) and the Delta(1600) (commented out
there)."""


def test_every_code_of_the_species_table_is_smashs_but_the_states_it_leaves_out():
    known = {abs(c) for c in smash_codes()}
    assert {abs(int(p)) for p in load_species().pdg} - known == SMASH_LEAVES_OUT


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[int, Path]:
    """ifzlistfmt -> the output folder of the same run written in that format."""
    folder = tmp_path_factory.mktemp("consumers")
    (folder / "j.optns").write_text(JOB)
    out = {}
    for code in (3, 4, 5):
        done = spherio("run", "j.optns", "-o", f"f{code}", "-q", "--set", f"ifzlistfmt={code:02d}", cwd=folder,
                       timeout=300)
        assert done.returncode == 0, done.stderr
        out[code] = folder / f"f{code}"
    return out


def blocks(out: Path) -> list[tuple[float, dict[str, np.ndarray]]]:
    """(b, hadron arrays) of every Monte Carlo freeze-out of spherio.h5, in the lists' block order."""
    attrs = event_attributes(out / "spherio.h5")
    got = []
    for event in sorted(attrs):
        for _, arrays, _ in read_hadrons(out / "spherio.h5", event):
            got.append((float(attrs[event]["b"]), arrays))
    assert len(got) == 4 and len({b for b, _ in got}) == 2 and all(2 <= b <= 8 for b, _ in got)
    return got


def test_therminator_reads_every_event(runs):
    events = therminator_text_reader(runs[3] / "hadrons.therminator")
    expected = blocks(runs[3])
    assert len(events) == len(expected)
    for event, (_, h) in zip(events, expected, strict=True):
        assert event["n"] == len(h["pdg"]) > 0
        rows = event["rows"]
        np.testing.assert_array_equal(rows[:, 2].astype(np.int64), to_therminator(h["pdg"]))  # its own ids
        np.testing.assert_allclose(rows[:, 7:11], h["p"], rtol=1e-6, atol=1e-12)
        np.testing.assert_allclose(rows[:, 11:15], h["x"], rtol=1e-6, atol=1e-12)


def test_smash_list_modus_reads_every_event(runs):
    known = smash_codes()
    read = smash_list_modus(runs[5] / "hadrons.oscar", known, smash_charge)
    expected = blocks(runs[5])
    assert len(read.events) == len(expected)
    assert read.off_shell == 0  # %.9g keeps E^2 - p^2 - m^2 below SMASH's 1e-6 GeV^2
    assert read.crowded == []  # primordial hadrons: no two at one point (idecaymode 00)
    for event, (_, h) in zip(read.events, expected, strict=True):
        # a code SMASH does not know is skipped: only h1(1415) and the Delta(1600), states SMASH leaves out of
        # its table (their PDG codes are right); the UrQMD-era codes are the PDG's since urqmd-pdg-codes.csv
        taken = np.isin(h["pdg"], list(known))
        assert set(np.abs(h["pdg"][~taken]).tolist()) <= SMASH_LEAVES_OUT
        assert len(event.pdg) == int(taken.sum()) > 0
        np.testing.assert_array_equal(event.pdg, h["pdg"][taken])
        np.testing.assert_allclose(event.p, h["p"][taken], rtol=1e-8, atol=1e-12)
    assert set(np.abs(list(read.unknown)).tolist()) <= SMASH_LEAVES_OUT


def test_smash_would_refuse_a_list_of_final_hadrons_and_spherio_warns(tmp_path):
    """Three-body decay products share their vertex: SMASH's List modus refuses the file. spherio says so."""
    (tmp_path / "j.optns").write_text(JOB.replace("set idecaymode 00", "set idecaymode 01 set ifzlistfmt 05"))
    done = spherio("run", "j.optns", "-o", "out", "-q", "--set", "nfull=1", cwd=tmp_path, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "SMASH's List modus refuses an event with more than two particles at one point" in \
        (tmp_path / "out" / "ztr.data").read_text()
    read = smash_list_modus(tmp_path / "out" / "hadrons.oscar", set(load_species().pdg.tolist()), smash_charge)
    assert read.crowded and max(c for _, c in read.crowded) >= 3


def read_sparkx(path: Path):
    """The OSCAR file as sparkx reads it (``sparkx.Oscar``)."""
    import sparkx

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # once per code the particle package does not know (UrQMD's)
        return sparkx.Oscar(str(path))


def test_sparkx_reads_the_events_and_their_impact_parameters(runs):
    oscar = read_sparkx(runs[5] / "hadrons.oscar")
    expected = blocks(runs[5])
    assert oscar.num_events() == len(expected)
    np.testing.assert_allclose(oscar.impact_parameters(), [b for b, _ in expected], atol=5e-4)
    table = load_species()
    q_of = dict(zip(table.pdg.tolist(), table.Q.tolist(), strict=True))
    for particles, (_, h) in zip(oscar.particle_objects_list(), expected, strict=True):
        assert [int(p.pdg) for p in particles] == h["pdg"].tolist()
        assert [int(p.charge) for p in particles] == [q_of[c] for c in h["pdg"].tolist()]
        np.testing.assert_allclose([[p.E, p.px, p.py, p.pz] for p in particles], h["p"], rtol=1e-8, atol=1e-12)


def test_hic_flow_vectors_of_the_list_equal_those_of_spherio_h5(runs):
    """hic (the Duke heavy-ion tools) computes Q_n from the azimuths it is given: those of the OSCAR file (read by
    sparkx) and those of spherio.h5's hadrons give the same Q_2, Q_3."""
    import hic.flow as hic_flow

    oscar = read_sparkx(runs[5] / "hadrons.oscar")
    for particles, (_, h) in zip(oscar.particle_objects_list(), blocks(runs[5]), strict=True):
        phi_list = np.arctan2([p.py for p in particles], [p.px for p in particles])
        phi_h5 = np.arctan2(h["p"][:, 2], h["p"][:, 1])
        q_list, q_h5 = hic_flow.qn(phi_list, 2, 3), hic_flow.qn(phi_h5, 2, 3)
        np.testing.assert_allclose(q_list, q_h5, rtol=1e-7, atol=1e-7 * len(phi_h5))


def test_uproot_reads_one_entry_per_freeze_out(runs):
    import uproot

    expected = blocks(runs[4])
    with uproot.open(runs[4] / "hadrons.root") as f:
        a = f["particles"].arrays(library="np")
    assert len(a["n"]) == len(expected)
    for k, (b, h) in enumerate(expected):
        assert a["b"][k] == pytest.approx(b) and a["n"][k] == len(h["pdg"])
        np.testing.assert_array_equal(a["pdg"][k], h["pdg"])
        np.testing.assert_array_equal(np.column_stack([a[c][k] for c in ("E", "px", "py", "pz")]), h["p"])
