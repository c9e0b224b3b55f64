"""spherio merge refuses what would lose data: a target that holds another run (or an unreadable file, or events
of this run that the sources lack) and a merge with shards missing (unless --allow-missing); nothing is written
when it refuses."""

from __future__ import annotations

import hashlib

import pytest

from spherio_cli.output.hdf5 import event_groups

from ..helpers.cli import spherio

pytestmark = pytest.mark.slow  # about 15 s on the 2-core CI machine

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 12 set nyico 12 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 2 set idecaymode 00\n"
       "set nfull 4\n")


def digest(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir()) if p.is_file()}


@pytest.fixture(scope="module")
def shards(tmp_path_factory):
    root = tmp_path_factory.mktemp("shards")
    (root / "j.optns").write_text(JOB)
    (root / "k.optns").write_text(JOB.replace("seed 3", "seed 4"))
    for k in (1, 2):
        done = spherio("run", "j.optns", "-o", "s", "--shard", f"{k}/2", "-q", cwd=root, timeout=300)
        assert done.returncode == 0, done.stderr
    done = spherio("run", "k.optns", "-o", "other", "-q", "--set", "nfull=1", cwd=root, timeout=300)
    assert done.returncode == 0, done.stderr
    for k in (1, 2):
        (root / f"s-shard{k}-of-2").rename(root / f"s{k}")
    return root


def test_all_shards_merge(shards, tmp_path):
    done = spherio("merge", str(shards / "s1"), str(shards / "s2"), "-o", str(tmp_path / "all"))
    assert done.returncode == 0, done.stderr
    assert event_groups(tmp_path / "all" / "spherio.h5") == {k: "ok" for k in range(4)}


def test_a_missing_shard_is_refused_unless_allowed(shards, tmp_path):
    refused = spherio("merge", str(shards / "s1"), "-o", str(tmp_path / "half"))
    assert refused.returncode == 2 and "Traceback" not in refused.stderr
    assert "2 of the run's 4 events are in none of the sources: 1, 3" in refused.stderr
    assert not (tmp_path / "half" / "spherio.h5").exists() and not list((tmp_path / "half").glob("*.part"))
    allowed = spherio("merge", str(shards / "s1"), "-o", str(tmp_path / "half"), "--allow-missing")
    assert allowed.returncode == 0 and "--allow-missing: merged without them" in allowed.stderr
    assert event_groups(tmp_path / "half" / "spherio.h5") == {0: "ok", 2: "ok"}


def test_a_target_holding_another_run_or_a_broken_file_is_refused_and_unchanged(shards, tmp_path):
    before = digest(shards / "other")
    refused = spherio("merge", str(shards / "s1"), str(shards / "s2"), "-o", str(shards / "other"))
    assert refused.returncode == 2 and "the merge target already holds another run (another option file)" \
        in refused.stderr
    assert digest(shards / "other") == before
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "spherio.h5").write_bytes(b"not hdf5")
    refused = spherio("merge", str(shards / "s1"), str(shards / "s2"), "-o", str(broken))
    assert refused.returncode == 2 and "not a readable spherio.h5" in refused.stderr
    assert (broken / "spherio.h5").read_bytes() == b"not hdf5"
    into = spherio("merge", str(shards / "s1"), str(shards / "s2"), "-o", str(tmp_path / "all"))
    assert into.returncode == 0
    again = spherio("merge", str(shards / "s1"), "-o", str(tmp_path / "all"), "--allow-missing")
    assert again.returncode == 2 and "events of this run that are not among the sources" in again.stderr
    assert event_groups(tmp_path / "all" / "spherio.h5") == {k: "ok" for k in range(4)}
