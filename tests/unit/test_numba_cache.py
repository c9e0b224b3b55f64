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


ONE_LAYOUT = """
import sys
from pathlib import Path

import numpy as np
from numba.core import types
from numba.core.registry import CPUDispatcher

from spherio_cli.eos import build
from spherio_cli.eos.lookup import state_from
from spherio_cli.options import loads

eos = build(loads("set ieos 07\\n", str(Path(sys.argv[1]) / "x.optns"), Path(sys.argv[1])))
state_from(eos.kernel(), np.array([1.0, 5.0]), np.zeros(2), True)
state_from(eos.kernel(), np.array([1.0, 5.0]), np.zeros(2), False)
for m in list(sys.modules.values()):
    for v in vars(m).values() if getattr(m, "__name__", "").startswith("spherio_cli") else ():
        if isinstance(v, CPUDispatcher) and v.py_func.__module__ == m.__name__:
            sigs = {tuple(types.unliteral(a) for a in s) for s in v.signatures}
            if len(sigs) > 1:
                print(m.__name__, v.py_func.__name__, len(sigs))
"""


def test_the_lattice_eos_compiles_each_lookup_kernel_for_one_layout(tmp_path):
    """Setting up ieos 07 (its table and the accuracy check of its n_B = 0 row) compiles each @njit kernel for one
    set of argument types: a non-contiguous slice of the table handed to the lookups compiled fill, at_s and
    _table_e a second time (numba's 'A' layout), 4-5 s of every cold start of an ieos 07 job."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", ONE_LAYOUT, str(tmp_path)], capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout == "", out.stdout
