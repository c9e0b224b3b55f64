"""``fname hadrons`` naming SMASH's hadron list: a run samples and decays SMASH's species, and its OSCAR list is
one SMASH's List modus takes whole (tests/helpers/consumers.py, SMASH's reading rules): every code known, every
charge SMASH's, every particle on its mass shell (docs/emission.md, Hadron table)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from spherio_cli.hadrons.species import load_species
from spherio_cli.output.hdf5 import read_hadrons

from ..helpers.cli import spherio
from ..helpers.consumers import smash_charge, smash_codes, smash_list_modus
from ..helpers.paths import ROOT

pytestmark = pytest.mark.slow  # about 15 s on the 2-core CI machine

SMASH = ROOT / "tests" / "data" / "smash"
JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 12 set nyico 12 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 8 set bminim 2 set bmaxim 2\n"
       f"switch xell on set ifzlistfmt 05 fname hadrons {SMASH}\n")


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[int, Path]:
    """idecaymode -> the output folder (00: primordial, the list SMASH takes; 01: final)."""
    folder = tmp_path_factory.mktemp("smash-hadrons")
    (folder / "j.optns").write_text(JOB)
    out = {}
    for mode in (0, 1):
        done = spherio("run", "j.optns", "-o", f"m{mode}", "-q", "--set", f"idecaymode={mode:02d}", cwd=folder,
                       timeout=300)
        assert done.returncode == 0, done.stderr
        out[mode] = folder / f"m{mode}"
    return out


def hadrons(out: Path) -> list[dict[str, np.ndarray]]:
    return [arrays for _, arrays, _ in read_hadrons(out / "spherio.h5", 0)]


def test_the_primordial_hadrons_are_smash_s_species(runs):
    smash = load_species(SMASH)
    codes = np.concatenate([h["pdg"] for h in hadrons(runs[0])])
    assert set(codes.tolist()) <= set(smash.pdg[smash.hadron].tolist())
    packaged = set(load_species().pdg.tolist())
    only_smash = set(codes.tolist()) - packaged  # sigma(500) 9000221, N(1875), ... are SMASH's alone
    assert 9000221 in only_smash and len(only_smash) >= 5, sorted(only_smash)
    assert "pdtable: 634 species (625 hadrons)" in (runs[0] / "ztr.data").read_text()


def test_smash_s_list_modus_takes_the_list_whole(runs):
    read = smash_list_modus(runs[0] / "hadrons.oscar", smash_codes(), smash_charge)
    assert read.unknown == {} and read.off_shell == 0 and read.crowded == []
    n = sum(len(h["pdg"]) for h in hadrons(runs[0]))
    assert sum(len(e.pdg) for e in read.events) == n > 0


def test_the_final_state_is_smash_s_stable_hadrons(runs):
    """SMASH keeps Sigma0 (width 8.9e-6 GeV, below its cutoff) stable; the packaged table decays it to Lambda gamma:
    with SMASH's list the final hadrons hold Sigma0, and only species stable in SMASH's table."""
    smash = load_species(SMASH)
    codes = np.concatenate([h["pdg"] for h in hadrons(runs[1])])
    stable = set(smash.pdg[smash.stable].tolist())
    assert set(codes.tolist()) <= stable
    assert np.count_nonzero(np.abs(codes) == 3212) > 0
    assert not load_species().stable[load_species().index(3212)]


def test_a_broken_list_stops_before_anything_is_computed(tmp_path: Path):
    (tmp_path / "particles.txt").write_text((SMASH / "particles.txt").read_text(encoding="utf-8"), encoding="utf-8")
    decays = (SMASH / "decaymodes.txt").read_text(encoding="utf-8")
    decays = decays.replace("1.      1  π π\n", "1.      1  π pion\n", 1)
    (tmp_path / "decaymodes.txt").write_text(decays, encoding="utf-8")
    line = decays.splitlines().index("1.      1  π pion") + 1
    (tmp_path / "j.optns").write_text(JOB.replace(str(SMASH), str(tmp_path)))
    for command in (["check", "j.optns"], ["run", "j.optns", "-o", "out", "-q"]):
        done = spherio(*command, cwd=tmp_path)
        assert done.returncode == 2, done.stderr
        assert f"decaymodes.txt:{line}:14: 'pion' is neither an isospin multiplet" in done.stderr
        assert "Traceback" not in done.stderr
    assert not (tmp_path / "out" / "spherio.h5").exists()


def test_nexus_ids_are_checked_before_the_run(tmp_path: Path):
    """ifzlistfmt 02 writes NEXUS/EPOS ids, which SMASH's own states (N(1875): 9902114, ...) have none of."""
    (tmp_path / "j.optns").write_text(JOB.replace("set ifzlistfmt 05", "set ifzlistfmt 02"))
    done = spherio("check", "j.optns", cwd=tmp_path)
    assert done.returncode == 2 and "has no NEXUS/EPOS id, which ifzlistfmt 02 writes" in done.stderr, done.stderr
    assert "j.optns:3:" in done.stderr and "ifzlistfmt 05" in done.stderr
