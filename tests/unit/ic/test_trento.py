"""ic/trento.py: TRENTo events (text .dat and HDF5, as TRENTo's output.cxx writes them) as entropy ICGrids."""

from __future__ import annotations

import math
from pathlib import Path

import h5py
import numpy as np
import pytest

from spherio_cli.errors import UserError
from spherio_cli.ic import read_trento, trento_cells, trento_events

ECC = {"e2": 0.1234567891, "e3": 0.2, "e4": 0.05, "e5": 0.0123}


def thickness(grid_max: float, grid_step: float) -> np.ndarray:
    """An off-centre, elongated T_R[iy][ix] on TRENTo's grid: every cell different, x and y not interchangeable."""
    n = trento_cells(grid_max, grid_step)
    half = 0.5 * n * grid_step
    c = (np.arange(n) + 0.5) * grid_step - half
    x, y = c[np.newaxis, :], c[:, np.newaxis]
    return 40.0 * np.exp(-((x - 0.3) ** 2) / 2.0 - (y + 0.1) ** 2 / 0.7) * (1.0 + 0.01 * x)


def write_dat(path: Path, grid: np.ndarray, num: int = 0, b: float = 3.14159265358979) -> Path:
    """The text file of TRENTo's write_text_file(): setprecision(10), '# key = value' header, rows of y."""
    g10 = "{:.10g}".format
    lines = [f"# event {num}", f"# b     = {g10(b)}", "# npart = 321", f"# mult  = {g10(1234.56789012)}"]
    lines += [f"# {k}    = {g10(v)}" for k, v in ECC.items()]
    lines += [" ".join(g10(v) for v in row) for row in grid]
    path.write_text("\n".join(lines) + "\n")
    return path


def write_h5(path: Path, grids: dict[int, np.ndarray]) -> Path:
    """TRENTo's HDF5Writer: a chunked, gzip-4 double dataset event_N per event, scalar attributes b npart mult eN."""
    with h5py.File(path, "w") as h5:
        for num, grid in grids.items():
            ds = h5.create_dataset(f"event_{num}", data=grid, dtype="f8", chunks=grid.shape, compression="gzip",
                                   compression_opts=4)
            ds.attrs["b"] = np.float64(1.5 + num)
            ds.attrs["npart"] = np.int32(100 + num)
            ds.attrs["mult"] = np.float64(50.25)
            for key, value in ECC.items():
                ds.attrs[key] = np.float64(value)
    return path


def test_cells_follow_trentos_event_cxx():
    assert trento_cells(10.0, 0.2) == 100  # TRENTo's defaults
    assert trento_cells(1.0, 0.3) == 7  # ceil(6.67): the grid then spans [-1.05, 1.05]
    assert trento_cells(3.0, 0.5) == 12
    with pytest.raises(ValueError, match="grid_step"):
        trento_cells(10.0, 0.0)


@pytest.mark.parametrize(("grid_max", "grid_step"), [(3.0, 0.5), (1.0, 0.3)])
def test_a_text_event_reads_as_a_boost_invariant_entropy_grid(tmp_path, grid_max, grid_step):
    t = thickness(grid_max, grid_step)
    path = write_dat(tmp_path / "0.dat", t, num=7)
    g = read_trento(path, grid_max=grid_max, grid_step=grid_step, tau0=0.6, norm=2.0)
    n = trento_cells(grid_max, grid_step)
    written = np.array([[float(f"{v:.10g}") for v in row] for row in t])
    assert g.kind == "entropy" and g.unit == "1/fm^3" and g.shape == (n, n, 1) and g.boost_invariant
    # element [iy][ix] of the file is site e[ix, iy]: rows are y
    np.testing.assert_array_equal(g.e[:, :, 0], 2.0 * written.T)
    assert g.e[3, 0, 0] == 2.0 * written[0, 3]
    half = 0.5 * n * grid_step
    assert (g.xmin, g.xmax, g.ymin, g.ymax, g.zmin, g.zmax, g.tau0) == (-half, half, -half, half, 0.0, 0.0, 0.6)
    x, y, _ = g.site_coordinates()
    np.testing.assert_allclose(x, (np.arange(n) + 0.5) * grid_step - half, atol=1e-15)  # TRENTo's cell centres
    np.testing.assert_allclose(y, x)
    assert not g.v.any() and not g.f.any()
    assert g.bminim == g.bmaxim == 3.141592654
    assert dict(g.meta) == {"event": 7, "b": 3.141592654, "npart": 321, "mult": 1234.56789, **ECC}


def test_the_maximum_of_the_profile_sits_where_trento_put_it(tmp_path):
    t = thickness(3.0, 0.5)
    g = read_trento(write_dat(tmp_path / "0.dat", t), grid_max=3.0, grid_step=0.5, tau0=1.0)
    ix, iy, _ = np.unravel_index(np.argmax(g.e), g.e.shape)
    x, y, _ = g.site_coordinates()
    assert (x[ix], y[iy]) == (0.25, -0.25)  # the cell centres nearest to the peak at (0.3, -0.1)


def test_a_grid_of_the_wrong_size_is_a_user_error(tmp_path):
    path = write_dat(tmp_path / "0.dat", thickness(3.0, 0.5))
    with pytest.raises(UserError) as info:
        read_trento(path, grid_max=3.0, grid_step=0.25, tau0=0.6)
    message = str(info.value)
    assert message.startswith(f"{path}:9:1: the grid is 12 x 12 cells"), message
    assert "ceil(2*grid_max/grid_step) = 24 cells a side" in message and "--grid-max and --grid-step" in message


@pytest.mark.parametrize(("edit", "line", "col", "piece"), [
    (lambda rows: rows.__setitem__(2, rows[2] + " 1"), 11, None, "a grid row of 13 numbers after a first row of 12"),
    (lambda rows: rows.__setitem__(2, rows[2].rsplit(" ", 1)[0]), 11, None, "a grid row of 11 numbers"),
    (lambda rows: rows.__setitem__(1, "x " + rows[1].split(" ", 1)[1]), 10, 1, "'x' is not a number"),
    (lambda rows: rows.__setitem__(1, "-1 " + rows[1].split(" ", 1)[1]), 10, 1, "negative reduced thickness '-1'"),
    (lambda rows: rows.__setitem__(0, "nan " + rows[0].split(" ", 1)[1]), 9, 1, "'nan' is not a finite number"),
])
def test_a_bad_text_grid_is_a_user_error_at_its_position(tmp_path, edit, line, col, piece):
    path = write_dat(tmp_path / "0.dat", thickness(3.0, 0.5))
    lines = path.read_text().splitlines()
    rows = lines[8:]
    edit(rows)
    path.write_text("\n".join(lines[:8] + rows) + "\n")
    with pytest.raises(UserError) as info:
        read_trento(path, grid_max=3.0, grid_step=0.5, tau0=0.6)
    assert info.value.where.line == line and (col is None or info.value.where.col == col), str(info.value)
    assert piece in str(info.value)


def test_a_header_only_or_missing_file_is_a_user_error(tmp_path):
    path = tmp_path / "0.dat"
    path.write_text("# event 0\n# b     = 1\n")
    with pytest.raises(UserError, match="no grid in the file"):
        read_trento(path, grid_max=3.0, grid_step=0.5, tau0=0.6)
    with pytest.raises(UserError, match="no such file"):
        read_trento(tmp_path / "none.dat", grid_max=3.0, grid_step=0.5, tau0=0.6)
    with pytest.raises(ValueError, match="one event"):
        read_trento(write_dat(path, thickness(3.0, 0.5)), grid_max=3.0, grid_step=0.5, tau0=0.6, event=0)


def test_an_hdf5_event_reads_with_its_attributes(tmp_path):
    grids = {num: thickness(3.0, 0.5) * (1 + num) for num in (0, 1, 2, 10)}
    path = write_h5(tmp_path / "events.hdf", grids)  # TRENTo accepts .hdf5 .hdf .hd5 .h5; the reader sniffs
    assert trento_events(path) == ["event_0", "event_1", "event_2", "event_10"]
    g = read_trento(path, grid_max=3.0, grid_step=0.5, tau0=0.6, norm=0.5, event=2)
    np.testing.assert_array_equal(g.e[:, :, 0], 0.5 * grids[2].T)
    assert g.kind == "entropy" and g.shape == (12, 12, 1) and g.bminim == g.bmaxim == 3.5
    assert dict(g.meta) == {"b": 3.5, "npart": 102, "mult": 50.25, **ECC}
    assert isinstance(g.meta["npart"], int)
    assert read_trento(path, grid_max=3.0, grid_step=0.5, tau0=0.6, event="event_10") == read_trento(
        path, grid_max=3.0, grid_step=0.5, tau0=0.6, event=10)


def test_hdf5_problems_are_user_errors(tmp_path):
    path = write_h5(tmp_path / "events.h5", {0: thickness(3.0, 0.5), 1: thickness(3.0, 0.5)})
    with pytest.raises(UserError, match=r"the file holds 2 events \(event_0, event_1\)"):
        read_trento(path, grid_max=3.0, grid_step=0.5, tau0=0.6)
    with pytest.raises(UserError, match="no event dataset 'event_5' in the file; expected one of event_0, event_1"):
        read_trento(path, grid_max=3.0, grid_step=0.5, tau0=0.6, event=5)
    with pytest.raises(UserError) as info:
        read_trento(path, grid_max=10.0, grid_step=0.5, tau0=0.6, event=1)
    assert str(info.value).startswith(f"{path}[event_1]:1:1: the dataset is 12 x 12 cells")
    single = write_h5(tmp_path / "one.h5", {4: thickness(3.0, 0.5)})
    assert read_trento(single, grid_max=3.0, grid_step=0.5, tau0=0.6).meta["npart"] == 104
    bad = thickness(3.0, 0.5)
    bad[5, 7] = -1.0
    with pytest.raises(UserError, match=r"a negative reduced thickness, -1.0, at \[5, 7\]"):
        read_trento(write_h5(tmp_path / "neg.h5", {0: bad}), grid_max=3.0, grid_step=0.5, tau0=0.6)
    with h5py.File(tmp_path / "cube.h5", "w") as h5:
        h5["event_0"] = np.zeros((12, 12, 3))
    with pytest.raises(UserError, match="the dataset is 3-D"):
        read_trento(tmp_path / "cube.h5", grid_max=3.0, grid_step=0.5, tau0=0.6)


def test_arguments_are_checked():
    for kwargs in ({"tau0": 0.0}, {"tau0": 0.6, "norm": -1.0}, {"tau0": math.nan}):
        with pytest.raises(ValueError):
            read_trento("x.dat", grid_max=3.0, grid_step=0.5, **kwargs)
