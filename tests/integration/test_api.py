"""spherio as a library (docs/api.md): ``run_event`` computes one full event in memory, writing nothing, and
``open_run`` reads a run's spherio.h5 back into the same objects; event k of both is the same, array for array."""

from __future__ import annotations

import numpy as np
import pytest

import spherio_cli
from spherio_cli.errors import UserError

from ..helpers.cli import spherio

pytestmark = pytest.mark.slow  # about 15 s

BASE = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 12 set nyico 12 set seed 7\n"
        "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set bminim 2 set bmaxim 8 set nfull 2\n")
JOBS = {"hadrons": BASE + "set nfreeze 2 set idecaymode 02 switch xell on\n",  # the emission, a list asked for
        "hbt": BASE + "switch ihbt on\n"}  # evghbt in place of the emission


def same(a, b) -> None:
    np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


@pytest.mark.parametrize("job", sorted(JOBS))
def test_run_event_is_the_runs_event_and_open_run_reads_it_back(tmp_path, job):
    (tmp_path / "j.optns").write_text(JOBS[job])
    config = spherio_cli.load_config(tmp_path / "j.optns")
    mine = spherio_cli.run_event(config, 1)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["j.optns"]  # run_event wrote no file
    assert mine.status == "ok" and mine.attrs["seed"] == 7 and 2 <= float(mine.attrs["b"]) <= 8
    assert mine.ic is not None and mine.surface is not None
    if job == "hadrons":
        assert mine.observables is not None and len(mine.hadrons) == 2 and all(len(h) > 0 for h in mine.hadrons)
        assert mine.hbt is None
    else:
        assert mine.hbt is not None and mine.observables is None and mine.hadrons == []

    done = spherio("run", "j.optns", "-o", "out", "-q", cwd=tmp_path, timeout=300)
    assert done.returncode == 0, done.stderr
    run = spherio_cli.open_run(tmp_path / "out")
    assert run.seed == 7 and run.events == {0: "ok", 1: "ok"} and run.configuration["nfull"] == 2
    theirs = run.event(1)
    assert theirs.status == "ok" and theirs.attrs["b"] == mine.attrs["b"]
    for name in ("pos", "u", "nu", "nb", "ident"):
        same(getattr(theirs.ic, name), getattr(mine.ic, name))
    assert theirs.ic.tau == mine.ic.tau and len(theirs.ic) == len(mine.ic)
    for name in mine.surface.names():
        same(getattr(theirs.surface, name), getattr(mine.surface, name))
    assert len(theirs.hadrons) == len(mine.hadrons)
    for a, b in zip(theirs.hadrons, mine.hadrons, strict=True):
        for key, value in b.arrays().items():
            same(getattr(a, key), value)
    if job == "hadrons":
        assert theirs.observables.mid == mine.observables.mid
        assert theirs.observables.mean_pt == mine.observables.mean_pt
        same(theirs.observables.dndeta, mine.observables.dndeta)
        same(theirs.observables.spectra["pi+"], mine.observables.spectra["pi+"])
    else:
        for name in theirs.hbt.ARRAYS:
            same(getattr(theirs.hbt, name), getattr(mine.hbt, name))
    assert [e.index for e in run] == [0, 1] and len(run) == 2


def test_open_run_errors_are_the_readers(tmp_path):
    with pytest.raises(UserError, match=r"spherio\.h5:1:1: no such file"):
        spherio_cli.open_run(tmp_path)
    (tmp_path / "spherio.h5").write_text("not HDF5")
    with pytest.raises(UserError, match=r"cannot be read as a run.s spherio\.h5"):
        spherio_cli.open_run(tmp_path)
