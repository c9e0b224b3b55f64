"""Shared fixtures: a writer of small option files and the EOSs of the hydro tests (the repository's paths are in
helpers/paths.py)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest


@pytest.fixture
def optns(tmp_path: Path) -> Callable[..., Path]:
    """Write option-file text to tmp_path/NAME (default run.optns) and return its path."""

    def write(text: str, name: str = "run.optns") -> Path:
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        return path

    return write


@pytest.fixture(scope="session")
def pion():
    """The EOS kernel of the massless pion gas (ieos 04, P = e/3): the conformal EOS of the hydro tests."""
    from spherio_cli.eos import build
    from spherio_cli.options import loads

    return build(loads("set ieos 04", "x.optns")).kernel()


@pytest.fixture(scope="session")
def table_eos():
    """ieos 02 (MIT bag + hadron resonance gas, strangeness neutral): a 2-d table with a first-order transition."""
    from spherio_cli.eos import build
    from spherio_cli.options import loads

    return build(loads("set ieos 02", "x.optns"))
