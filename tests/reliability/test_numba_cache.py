"""A numba cache that cannot be loaded heals: the damaged kernel's files are removed, the command runs once more
(with a warning) and compiles that kernel afresh; without the healing every run failed until the files were deleted
by hand."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest
from numba.core.caching import _CacheLocator

import spherio_cli

from ..helpers.cli import SPHERIO

pytestmark = pytest.mark.slow  # about 15 s with the package's caches warm (a cold one compiles: about 60 s)

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 12 set nyico 12 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 1 set idecaymode 00\n")


def cache_dir_copy(target: Path) -> None:
    """The package's numba caches copied into a NUMBA_CACHE_DIR layout at ``target`` (so the runs below find them
    there and compile only what is missing)."""
    package = Path(spherio_cli.__file__).parent
    for cache in package.rglob("__pycache__"):
        files = list(cache.glob("*.nb[ic]"))
        if files:
            sub = target / _CacheLocator.get_suitable_cache_subpath(str(cache.parent / "x.py"))
            sub.mkdir(parents=True, exist_ok=True)
            for f in files:
                shutil.copy2(f, sub / f.name)


def test_a_damaged_kernel_cache_is_removed_and_the_run_goes_on(tmp_path):
    cache = tmp_path / "numba"
    cache_dir_copy(cache)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    env.pop("SPHERIO_NUMBA_CACHE_HEALED", None)
    (tmp_path / "j.optns").write_text(JOB)

    def run(out: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([str(SPHERIO), "run", "j.optns", "-o", out, "-q"], cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=600)

    assert run("warm").returncode == 0  # every kernel the job needs is now in the cache folder
    # cut short: numba's loader raises on the first call of the 2+1D SPH density (a kernel that compiles in seconds)
    # (the newest file: a cache folder may still hold the kernel's files of an older source line)
    data = max(cache.rglob("sph._density_plane-*.nbc"), key=lambda f: f.stat().st_mtime)
    data.write_bytes(data.read_bytes()[:100])
    healed = run("out")
    assert healed.returncode == 0, healed.stderr
    assert "the numba cache of a compiled kernel could not be loaded" in healed.stderr
    assert "Traceback" not in healed.stderr
    assert data.stat().st_size > 100  # compiled afresh and cached again
    assert (tmp_path / "out" / "spherio.h5").is_file()
