"""What is already in OUT is never lost silently: a spherio.h5 that cannot be read is refused (exit 2, --fresh
starts over), and a run's output path that is a link out of OUT is refused before anything is written through it."""

from __future__ import annotations

import pytest

from spherio_cli.output.hdf5 import event_groups

from ..helpers.cli import spherio

pytestmark = pytest.mark.slow  # about 10 s on the 2-core CI machine

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 12 set nyico 12 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 1 set idecaymode 00\n")


@pytest.mark.parametrize("content", [b"", b"\x89HDF\r\n\x1a\n" + b"\0" * 40, b"hadrons\n"],
                         ids=["empty", "cut-short", "not-hdf5"])
def test_an_unreadable_spherio_h5_is_refused_and_kept(tmp_path, content):
    (tmp_path / "j.optns").write_text(JOB)
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "spherio.h5").write_bytes(content)
    refused = spherio("run", "j.optns", "-o", "out", "-q", cwd=tmp_path)
    assert refused.returncode == 2 and "Traceback" not in refused.stderr
    assert "cannot be read as a run's" in refused.stderr and "--fresh" in refused.stderr
    assert (tmp_path / "out" / "spherio.h5").read_bytes() == content
    assert not (tmp_path / "out" / "ztr.data").exists()
    for reader in (("analyze", "out"), ("compare", "out", "-o", "cmp")):
        out = spherio(*reader, cwd=tmp_path)
        assert out.returncode == 2 and "Traceback" not in out.stderr, out.stderr
        assert "cannot be read as a run's spherio.h5" in out.stderr
    fresh = spherio("run", "j.optns", "-o", "out", "-q", "--fresh", cwd=tmp_path, timeout=300)
    assert fresh.returncode == 0, fresh.stderr
    assert event_groups(tmp_path / "out" / "spherio.h5") == {0: "ok"}


@pytest.mark.parametrize("name", ["spherio.h5", "ztr.data", "hadrons.list"])
def test_an_output_path_linked_out_of_the_folder_is_refused(tmp_path, name):
    (tmp_path / "j.optns").write_text(JOB + "switch xell on\n")
    outside = tmp_path / "precious.dat"
    outside.write_text("keep me\n")
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / name).symlink_to(outside)
    for extra in ([], ["--fresh"]):
        refused = spherio("run", "j.optns", "-o", "out", "-q", *extra, cwd=tmp_path)
        assert refused.returncode == 2 and "outside the output folder" in refused.stderr, refused.stderr
    assert outside.read_text() == "keep me\n"
    refused = spherio("merge", "out", "-o", "out", cwd=tmp_path)
    assert refused.returncode == 2 and outside.read_text() == "keep me\n"
