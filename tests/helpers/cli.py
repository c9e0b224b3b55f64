"""The ``spherio`` command of this virtual environment, and a runner of it in a subprocess."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

SPHERIO = Path(sys.executable).with_name("spherio")


def spherio(*args: str, cwd: Path | None = None, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(SPHERIO), *args], capture_output=True, text=True, cwd=cwd, timeout=timeout)
