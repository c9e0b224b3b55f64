"""HDF5 access (h5py is imported here and nowhere else, DESIGN.md): reading foreign HDF5 inputs such as TRENTo's
event files. spherio's own spherio.h5 writer joins this module with the output block."""

from __future__ import annotations

import os

import numpy as np


def datasets(path: str | os.PathLike[str]) -> list[str]:
    """The names of the top-level datasets of an HDF5 file (FileNotFoundError / OSError as h5py raises them)."""
    import h5py  # lazily: most runs never read HDF5, and spherio's start-up stays quick

    with h5py.File(str(path), "r") as h5:
        return [k for k in h5 if isinstance(h5[k], h5py.Dataset)]


def read_dataset(path: str | os.PathLike[str], name: str) -> tuple[np.ndarray, dict[str, object]]:
    """A top-level dataset as a numpy array (its own dtype and shape) and its attributes as a dict."""
    import h5py

    with h5py.File(str(path), "r") as h5:
        ds = h5[name]
        return np.asarray(ds[()]), dict(ds.attrs.items())
