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


class RunFile:
    """``OUT/spherio.h5``, the numeric output of a run (DESIGN.md, output contract).

    Root attributes: spherio's version, the option file's text, the resolved configuration as JSON and the seed.
    ``/events/NNNNNN/`` holds one full event: attributes (status, impact parameter, number of SPH particles, tau0,
    ...) and sub-groups, each written by :meth:`write` as datasets named after the manual's arrays. An event group
    is written whole and the file flushed before the next event starts; its ``status`` attribute is set last
    (``ok``, or ``failed`` with a ``diagnostic``), so a reader skips a group a killed run left without one.
    """

    def __init__(self, path: str | os.PathLike[str], version: str, option_text: str, config_json: str, seed: int):
        import h5py

        self.path = str(path)
        self._h5 = h5py.File(self.path, "w")
        self._h5.attrs.update({"spherio_version": version, "option_file": option_text,
                               "configuration": config_json, "seed": seed})
        self._h5.create_group("events")
        self._h5.flush()

    def event(self, index: int) -> str:
        """Create the group of full event ``index`` (0-based) and return its name."""
        name = f"events/{index:06d}"
        self._h5.create_group(name)
        return name

    def write(self, group: str, arrays: dict[str, np.ndarray], attrs: dict[str, object] | None = None) -> None:
        """Datasets (and attributes) into ``group`` (created if needed), compressed when large."""
        g = self._h5.require_group(group)
        for key, value in arrays.items():
            a = np.asarray(value)
            big = a.size > 4096
            g.create_dataset(key, data=a, compression="gzip" if big else None, shuffle=big)
        if attrs:
            g.attrs.update(attrs)

    def finish_event(self, group: str, status: str, **attrs: object) -> None:
        """Mark an event ``ok`` or ``failed`` (last, see the class docstring) and flush the file."""
        g = self._h5[group]
        g.attrs.update(attrs)
        g.attrs["status"] = status
        self._h5.flush()

    def close(self) -> None:
        self._h5.close()

    def __enter__(self) -> RunFile:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
