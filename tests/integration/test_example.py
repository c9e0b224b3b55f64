"""``spherio example``: the example files shipped with the package, written where the user asks."""

from __future__ import annotations

from spherio_cli.cli import EXAMPLES

from ..helpers.cli import spherio
from ..helpers.paths import ROOT


def test_without_a_name_it_lists_every_example():
    out = spherio("example")
    assert out.returncode == 0
    assert [line.split()[0] for line in out.stdout.splitlines()] == list(EXAMPLES)


def test_an_example_and_the_files_it_reads_are_written_as_shipped(tmp_path):
    out = spherio("example", "auau-ico", "-o", str(tmp_path / "mine"))
    assert out.returncode == 0, out.stderr
    for name in EXAMPLES["auau-ico"][0]:  # the option file and the .ico it names
        assert (tmp_path / "mine" / name).read_bytes() == (ROOT / "optns" / name).read_bytes()
    again = spherio("example", "auau-ico", "-o", str(tmp_path / "mine"))  # never overwrites without --force
    assert again.returncode == 2 and "exists" in again.stderr and "--force" in again.stderr
    assert spherio("example", "auau-ico", "-o", str(tmp_path / "mine"), "--force").returncode == 0


def test_an_unknown_example_is_refused_with_the_names():
    out = spherio("example", "pbpb")
    assert out.returncode == 2
    assert "no example 'pbpb'" in out.stderr and "auau" in out.stderr and "Traceback" not in out.stderr
