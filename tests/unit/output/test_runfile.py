"""RunFile's storage of spherio.h5: large datasets compressed (gzip, shuffle) but the float columns of the hadron
tables, which gzip does not shrink (sampled positions and momenta); every array reads back as written."""

from __future__ import annotations

import h5py
import numpy as np

from spherio_cli.output.hdf5 import RunFile


def test_large_datasets_are_compressed_but_the_hadron_floats(tmp_path):
    rng = np.random.default_rng(1)
    n = 6000
    hadrons = {"pdg": rng.choice([211, -211, 321, 2212], n), "p": rng.normal(size=(n, 4)), "mass": np.full(n, 0.138)}
    surface = {"xfrs": rng.normal(size=(n, 4)), "kind": np.zeros(n, np.int8)}
    with RunFile(tmp_path / "spherio.h5", "test", "", "{}", 1) as rf:
        group = rf.event(0)
        rf.write(f"{group}/hadrons/000", hadrons)
        rf.write(f"{group}/freezeout", surface)
        rf.finish_event(group, "ok")
    with h5py.File(tmp_path / "spherio.h5") as f:
        h, s = f["events/000000/hadrons/000"], f["events/000000/freezeout"]
        assert h["pdg"].compression == "gzip" and h["p"].compression is None and h["mass"].compression is None
        assert s["xfrs"].compression == "gzip" and s["kind"].compression == "gzip"
        for name, a in hadrons.items():
            np.testing.assert_array_equal(h[name][()], a)
        for name, a in surface.items():
            np.testing.assert_array_equal(s[name][()], a)
