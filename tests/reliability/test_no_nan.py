"""No NaN in any output dataset: every float dataset of a run's spherio.h5 is finite (an ideal and a viscous job,
with the step log, snapshots, chemical freeze-out and hadron tables written)."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from ..helpers.cli import spherio

pytestmark = pytest.mark.slow  # about 15 s on the 2-core CI machine

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 set nfreeze 3 set itrobmode 02\nswitch xell on\n")
VISCOUS = JOB.replace("set ieos 04", "set ieos 07") + "set iviscosity 03 set etaskind 01 set etas 0.12\n"


def non_finite(path) -> dict[str, int]:
    """Dataset name -> count of non-finite values, over every float or complex dataset of the file."""
    bad: dict[str, int] = {}

    def visit(name: str, obj: object) -> None:
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fc":
            n = int(np.size(obj) - np.count_nonzero(np.isfinite(obj[()])))
            if n:
                bad[name] = n

    with h5py.File(path, "r") as h5:
        h5.visititems(visit)
    return bad


@pytest.mark.parametrize("job", [JOB, VISCOUS], ids=["ideal", "viscous"])
def test_every_float_dataset_of_a_run_is_finite(tmp_path, job):
    (tmp_path / "j.optns").write_text(job)
    done = spherio("run", "j.optns", "-o", "out", "-q", cwd=tmp_path, timeout=300)
    assert done.returncode == 0, done.stderr
    path = tmp_path / "out" / "spherio.h5"
    with h5py.File(path, "r") as h5:
        steps = h5["events/000000/hydro/steps_eps_p"][()]
        left = h5["events/000000/hydro/steps_n_eom"][()] if "steps_n_eom" in h5["events/000000/hydro"] else None
    assert steps.size > 5
    if left is not None:
        assert np.all(steps[left == 0] == 0.0)  # no particle left in the EOM: no anisotropy, 0
    assert non_finite(path) == {}
