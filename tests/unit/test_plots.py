"""The freeze-out surface in spherio.h5 and its picture: read_surface round-trips what RunFile wrote, plot_surface
draws PNG and PDF, and the reader's errors name the file and what is missing."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from spherio_cli.analysis.plots import plot_surface
from spherio_cli.errors import UserError
from spherio_cli.output.hdf5 import read_surface
from spherio_cli.state import FreezeoutSurface

from ..helpers.surfaces import gubser_like_surface, write_run


@pytest.mark.parametrize("dim", [2, 3])
def test_read_surface_round_trips_exactly(tmp_path, dim):
    surfaces = {0: gubser_like_surface(dim, seed=1), 1: gubser_like_surface(dim, n=5000, tempfzout=0.150, seed=2)}
    h5 = write_run(tmp_path / "spherio.h5", surfaces)
    for event, want in surfaces.items():
        got = read_surface(h5, event)
        assert got.dim == want.dim and got.tempfzout == want.tempfzout and len(got) == len(want)
        for name in FreezeoutSurface.names():
            a, b = getattr(got, name), getattr(want, name)
            assert a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b), name


def test_read_surface_of_an_empty_surface(tmp_path):
    h5 = write_run(tmp_path / "spherio.h5", {0: FreezeoutSurface.empty(3, 0.14)})
    got = read_surface(h5, 0)
    assert len(got) == 0 and got.dim == 3 and got.tempfzout == 0.14


def _message(excinfo) -> str:
    return str(excinfo.value)


def test_read_surface_errors_name_the_file_and_what_is_missing(tmp_path):
    with pytest.raises(UserError) as exc:
        read_surface(tmp_path / "spherio.h5", 0)
    assert "spherio.h5" in _message(exc) and "no such file" in _message(exc) and "spherio run" in _message(exc)

    h5 = write_run(tmp_path / "spherio.h5", {0: gubser_like_surface(), 1: None, 2: None}, failed={2: "NaN in u"})
    with pytest.raises(UserError) as exc:
        read_surface(h5, 7)
    msg = _message(exc)
    assert str(h5) in msg and "no event 7" in msg and "000000, 000001, 000002" in msg and "--event" in msg

    with pytest.raises(UserError) as exc:
        read_surface(h5, 1)
    msg = _message(exc)
    assert f"{h5}[/events/000001]" in msg and "no freeze-out surface" in msg and "status 'ok'" in msg
    assert "stopped before the freeze-out" in msg and "ztr.data" in msg

    with pytest.raises(UserError) as exc:
        read_surface(h5, 2)
    assert "status 'failed': NaN in u" in _message(exc)

    with h5py.File(h5, "a") as f:
        del f["events/000000/freezeout/sfrs"]
        del f["events/000000/freezeout"].attrs["tempfzout"]
    with pytest.raises(UserError) as exc:
        read_surface(h5, 0)
    assert "[/events/000000/freezeout]" in _message(exc) and "lacks sfrs, tempfzout" in _message(exc)

    junk = tmp_path / "junk.h5"
    junk.write_text("not HDF5\n")
    with pytest.raises(UserError) as exc:
        read_surface(junk, 0)
    assert str(junk) in _message(exc) and "cannot read the HDF5 file" in _message(exc)


def test_read_surface_of_a_file_without_events(tmp_path):
    h5 = write_run(tmp_path / "spherio.h5", {})
    with pytest.raises(UserError, match="the file holds no event"):
        read_surface(h5, 0)


@pytest.mark.parametrize("dim", [2, 3])
def test_plot_surface_writes_png_and_pdf(tmp_path, dim):
    surface = gubser_like_surface(dim)
    png = plot_surface(surface, tmp_path / "s.png", title="event 0")
    assert png == tmp_path / "s.png" and png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pdf = plot_surface(surface, tmp_path / "s.pdf")
    assert pdf.read_bytes()[:5] == b"%PDF-" and pdf.stat().st_size > 1000


def test_plot_surface_of_an_empty_surface_and_an_empty_slab(tmp_path):
    assert plot_surface(FreezeoutSurface.empty(2, 0.135), tmp_path / "e.png").stat().st_size > 0
    surface = gubser_like_surface(3)
    assert plot_surface(surface, tmp_path / "thin.png", slab=1e-9).stat().st_size > 0


def test_plot_surface_from_the_file_round_trip(tmp_path):
    h5 = write_run(tmp_path / "spherio.h5", {0: gubser_like_surface(3)})
    assert plot_surface(read_surface(h5, 0), tmp_path / "r.png").stat().st_size > 0


def test_plot_surface_rejects_an_unknown_picture_format(tmp_path):
    with pytest.raises(UserError, match="no picture format"):
        plot_surface(gubser_like_surface(), tmp_path / "s.xyz")
    with pytest.raises(UserError, match="cannot write"):
        plot_surface(gubser_like_surface(), tmp_path / "missing-folder" / "s.png")
