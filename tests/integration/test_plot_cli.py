"""``spherio plot surface`` end to end, in a subprocess: the picture it writes and its errors (exit 2, no
traceback)."""

from __future__ import annotations

import pytest

from ..helpers.cli import spherio
from ..helpers.surfaces import gubser_like_surface, write_run

pytestmark = pytest.mark.slow  # 8 s on the 2-core CI machine: outside make test-fast


def _assert_user_error(out, *words: str) -> None:
    assert out.returncode == 2, (out.stdout, out.stderr)
    assert "Traceback" not in out.stderr and "Traceback" not in out.stdout
    for word in words:
        assert word in out.stderr, (word, out.stderr)


def test_plot_help_lists_surface():
    out = spherio("plot", "--help")
    assert out.returncode == 0 and "surface" in out.stdout
    sub = spherio("plot", "surface", "--help")
    assert sub.returncode == 0 and "--event" in sub.stdout and "--output" in sub.stdout


def test_plot_surface_writes_the_default_picture(tmp_path):
    run = tmp_path / "auau"
    run.mkdir()
    write_run(run / "spherio.h5", {0: gubser_like_surface(3)})
    out = spherio("plot", "surface", str(run))
    assert out.returncode == 0, out.stderr
    picture = run / "surface-event000000.png"
    assert picture.is_file() and picture.stat().st_size > 0
    assert picture.read_bytes()[:4] == b"\x89PNG" and str(picture) in out.stdout


def test_plot_surface_of_another_event_to_a_pdf(tmp_path):
    write_run(tmp_path / "spherio.h5", {0: gubser_like_surface(2), 1: gubser_like_surface(2, seed=3)})
    out = spherio("plot", "surface", ".", "--event", "1", "-o", "one.pdf", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    pdf = tmp_path / "one.pdf"
    assert pdf.is_file() and pdf.read_bytes()[:5] == b"%PDF-"
    assert not (tmp_path / "surface-event000001.png").exists()
    direct = spherio("plot", "surface", str(tmp_path / "spherio.h5"), "--event", "1")  # the file itself as OUT
    assert direct.returncode == 0, direct.stderr
    assert (tmp_path / "surface-event000001.png").stat().st_size > 0


def test_plot_surface_without_spherio_h5(tmp_path):
    _assert_user_error(spherio("plot", "surface", str(tmp_path)), str(tmp_path / "spherio.h5"), "no such file",
                       "spherio run")


def test_plot_surface_of_an_event_that_does_not_exist(tmp_path):
    write_run(tmp_path / "spherio.h5", {0: gubser_like_surface()})
    _assert_user_error(spherio("plot", "surface", str(tmp_path), "--event", "3"), "spherio.h5", "no event 3",
                       "holds 1 event: 000000", "--event")


def test_plot_surface_of_an_event_stopped_before_the_freeze_out(tmp_path):
    write_run(tmp_path / "spherio.h5", {0: None})
    _assert_user_error(spherio("plot", "surface", str(tmp_path)), "spherio.h5[/events/000000]",
                       "no freeze-out surface", "stopped before the freeze-out", "ztr.data")
    assert not (tmp_path / "surface-event000000.png").exists()


def test_plot_surface_to_an_unknown_format(tmp_path):
    write_run(tmp_path / "spherio.h5", {0: gubser_like_surface()})
    _assert_user_error(spherio("plot", "surface", str(tmp_path), "-o", str(tmp_path / "s.xyz")),
                       "no picture format", ".png")


def test_the_3d_surface_slice_holds_enough_elements_to_show_the_surface():
    """The thinnest 3+1D slab (|y| < 0.5 fm, |eta_s| < 0.5) holds ~2% of a 3+1D surface's elements: widened until
    it holds 400; a 2+1D surface keeps the thin slab."""
    from spherio_cli.analysis.plots import SLAB, surface_slice

    surface = gubser_like_surface(3, n=8788)
    thin = (abs(surface.xfrs[:, 2]) < SLAB) & (abs(surface.xfrs[:, 3]) < 0.5)
    assert thin.sum() < 400
    near, slab, eta_cut = surface_slice(surface)
    assert near.sum() >= 400 and SLAB < slab <= 3 * SLAB and eta_cut == pytest.approx(slab)
    flat = gubser_like_surface(2, n=20000)
    near, slab, _ = surface_slice(flat)
    assert slab == SLAB and near.sum() >= 400


def test_the_flow_picture_names_the_classes_and_draws_only_what_it_has(tmp_path):
    """A class result: the legend names each class with its events; a harmonic with no finite point (v4{2} of a
    small run) has no legend entry; the picture is written."""
    import h5py
    import numpy as np

    from spherio_cli.analysis.plots import _flow_plot, flow_series

    with h5py.File(tmp_path / "analysis.h5", "w") as f:
        g = f.create_group("classes/0-10")
        g.attrs["n_events"] = 6
        flow = g.create_group("flow")
        flow.attrs["harmonics"] = (2, 3, 4)
        flow["pt_edges"] = np.array([0.2, 0.5, 1.0, 2.0])
        flow["v{2}(pT)"] = np.array([[0.03, 0.06, np.nan], [0.01, 0.02, 0.03], [np.nan] * 3])
        flow["v{2}(pT)_err"] = np.full((3, 3), 0.005)
    series = flow_series(tmp_path / "analysis.h5")
    assert [label for label, *_ in series] == ["0-10, 6 events: v2{2}", "0-10, 6 events: v3{2}"]
    assert len(series[0][1]) == 2  # the NaN bin is not drawn
    (tmp_path / "plots").mkdir()
    (written,) = _flow_plot(tmp_path / "spherio.h5", 0, tmp_path / "plots", "png", "ignored")
    assert written.is_file() and written.stat().st_size > 0
