"""Shared fixtures: the repository's paths and a writer of small option files."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
AUAU = ROOT / "optns" / "auau.optns"


@pytest.fixture
def optns(tmp_path: Path) -> Callable[..., Path]:
    """Write option-file text to tmp_path/NAME (default run.optns) and return its path."""

    def write(text: str, name: str = "run.optns") -> Path:
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        return path

    return write
