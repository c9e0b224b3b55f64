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


def test_the_low_level_writes_read_back_as_h5pys_own(tmp_path):
    """RunFile.write takes h5py's low-level calls for plain numbers (output/hdf5.py): every dataset and attribute
    reads back with the dtype, shape and value that h5py's high-level calls give the same data, bool included, and
    what the low-level path does not take (empty, strings, an attribute already there) still goes through."""
    arrays = {"b": np.array([True, False, True]), "i4": np.arange(3, dtype=np.int32), "i8": np.arange(3),
              "f": np.linspace(0.0, 1.0, 6).reshape(3, 2), "u1": np.array([1, 2], np.uint8), "s": np.array(3.5),
              "empty": np.zeros(0), "text": np.array([b"a", b"bc"])}
    attrs = {"n": 3, "x": 0.5, "flag": True, "i32": np.int32(7), "name": "ok", "vec": np.arange(2)}
    with RunFile(tmp_path / "spherio.h5", "test", "", "{}", 1) as rf:
        group = rf.event(0)
        rf.write(f"{group}/mine", arrays, attrs)
        rf.write(f"{group}/mine", {}, {"n": 4})  # an attribute already there: replaced
    with h5py.File(tmp_path / "theirs.h5", "w") as f:
        g = f.create_group("theirs")
        for key, a in arrays.items():
            g.create_dataset(key, data=a)
        g.attrs.update({**attrs, "n": 4})
    with h5py.File(tmp_path / "spherio.h5") as mine, h5py.File(tmp_path / "theirs.h5") as theirs:
        m, t = mine["events/000000/mine"], theirs["theirs"]
        assert sorted(m) == sorted(t) and sorted(m.attrs) == sorted(t.attrs)
        for key in t:
            assert m[key].dtype == t[key].dtype and m[key].shape == t[key].shape, key
            np.testing.assert_array_equal(m[key][()], t[key][()])
        for key in t.attrs:
            assert type(m.attrs[key]) is type(t.attrs[key]), key
            np.testing.assert_array_equal(m.attrs[key], t.attrs[key])
