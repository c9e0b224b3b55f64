"""``spherio check --dump FILE`` writes the resolved options as an option file that runs to the same result: the
same configuration when read back (macros, --set overrides, the preset, full-precision numbers, paths), and the
same hadrons when run with the same seed."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from spherio_cli.options.config import load
from spherio_cli.output.hdf5 import read_hadrons

from ..helpers.cli import spherio

JOB = ("#define tfz 0.1434567891\n"
       "set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 12 set nyico 12 set seed 3\n"
       "set tempfzout tfz set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 2 set idecaymode 00\n"
       "set bminim 2 set bmaxim 8 switch xell on\n")


def resolved(config) -> dict[str, object]:
    return {k: (str(Path(v).resolve()) if isinstance(v, Path) else v)
            for k, v in ((k, config.settings[k].value) for k in config.as_dict())}


def test_the_dump_reads_back_as_the_same_configuration(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "j.optns").write_text(JOB + "fname fzout table.fzo write fzoutTable\n")
    done = spherio("check", "sub/j.optns", "--set", "hxy=0.85", "--dump", "dumped.optns", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    dumped = (tmp_path / "dumped.optns").read_text()
    assert "set tempfzout 0.1434567891" in dumped  # full precision (modeprint shows 0.143457)
    assert f"fname fzout {(tmp_path / 'sub' / 'table.fzo').resolve()}" in dumped and "write fzoutTable" in dumped
    original = load(tmp_path / "sub" / "j.optns", ["hxy=0.85"])
    again = load(tmp_path / "dumped.optns")
    assert resolved(again) == resolved(original)
    to_stdout = spherio("check", "sub/j.optns", "--set", "hxy=0.85", "--dump", "-", cwd=tmp_path)
    assert to_stdout.returncode == 0 and to_stdout.stdout.strip() == dumped.strip()
    bad = spherio("check", "sub/j.optns", "--dump", "no/such/folder/x.optns", cwd=tmp_path)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr and "<--dump>" in bad.stderr


@pytest.mark.slow  # about 8 s
def test_the_dump_runs_to_the_same_hadrons(tmp_path):
    (tmp_path / "j.optns").write_text(JOB)
    assert spherio("check", "j.optns", "--set", "nfull=2", "--dump", "d.optns", cwd=tmp_path).returncode == 0
    for name, args in (("orig", ["j.optns", "--set", "nfull=2"]), ("dump", ["d.optns"])):
        done = spherio("run", *args, "-o", name, "-q", cwd=tmp_path, timeout=300)
        assert done.returncode == 0, done.stderr
    for event in (0, 1):
        a, b = (read_hadrons(tmp_path / name / "spherio.h5", event) for name in ("orig", "dump"))
        assert len(a) == len(b) == 2
        for (_, x, _), (_, y, _) in zip(a, b, strict=True):
            assert set(x) == set(y)
            for key in x:
                np.testing.assert_array_equal(x[key], y[key])
