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
