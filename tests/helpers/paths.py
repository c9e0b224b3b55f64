"""The repository's paths the tests read: its root and the example option file."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
AUAU = ROOT / "optns" / "auau.optns"
