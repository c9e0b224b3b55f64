"""spherio_cli._numba_cache_dir: a writable numba cache where the package folder and HOME are not writable."""

from __future__ import annotations

import os

import spherio_cli


def test_a_read_only_install_without_a_writable_home_caches_in_the_temporary_folder(monkeypatch, tmp_path):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path / "nohome"))
    monkeypatch.setattr(os, "access", lambda path, mode: False)
    spherio_cli._numba_cache_dir()
    assert os.environ["NUMBA_CACHE_DIR"].endswith(f"spherio-numba-{os.getuid()}")


def test_a_user_setting_or_a_writable_install_is_left_alone(monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", "/somewhere")
    spherio_cli._numba_cache_dir()
    assert os.environ["NUMBA_CACHE_DIR"] == "/somewhere"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    spherio_cli._numba_cache_dir()  # the package folder is writable here
    assert "NUMBA_CACHE_DIR" not in os.environ
