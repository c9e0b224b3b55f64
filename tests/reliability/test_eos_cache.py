"""Caches that heal: a cached EOS table that is cut short, bit-flipped, rewritten with a shorter array, or not a
NumPy file at all is not used; the table is rebuilt with a warning and the rebuilt one replaces it."""

from __future__ import annotations

import logging
import zipfile

import numpy as np
import pytest

from spherio_cli.eos import cache

SOURCES = ("eos/cache.py",)
TABLE = {"table": np.linspace(0.0, 1.0, 4000).reshape(4, 1000), "kind": np.array(2)}


def damage(path, how: str) -> None:
    data = path.read_bytes()
    if how == "cut":
        path.write_bytes(data[: len(data) // 2])
    elif how == "flip":  # a byte inside the table's data (past the zip and .npy headers)
        with zipfile.ZipFile(path) as z:
            info = z.getinfo("table.npy")
        at = info.header_offset + 30 + len(info.filename) + 200
        path.write_bytes(data[:at] + bytes([data[at] ^ 0x40]) + data[at + 1:])
    elif how == "short":  # a valid file, its table cut short, the old checksum kept
        with np.load(path) as f:
            entries = {k: f[k] for k in f.files}
        entries["table"] = entries["table"][:, :10]
        with open(path, "wb") as fh:
            np.savez(fh, **entries)
    else:
        path.write_bytes(b"not a table\n")


@pytest.mark.parametrize("how", ["cut", "flip", "short", "garbage"])
def test_a_damaged_cache_entry_is_not_used(tmp_path, monkeypatch, caplog, how):
    monkeypatch.setenv("SPHERIO_CACHE", str(tmp_path))
    cache.store("t", {"a": 1.0}, SOURCES, TABLE)
    got = cache.load("t", {"a": 1.0}, SOURCES)
    assert got is not None and all(np.array_equal(got[k], v) for k, v in TABLE.items())
    (path,) = tmp_path.glob("t-*.npz")
    damage(path, how)
    with caplog.at_level(logging.WARNING, logger="spherio.eos"):
        assert cache.load("t", {"a": 1.0}, SOURCES) is None
    assert "it is rebuilt" in caplog.text


@pytest.mark.slow  # builds the ieos 01 table once (about 10 s on the 2-core CI machine)
def test_the_hadron_gas_eos_rebuilds_a_damaged_table(tmp_path, monkeypatch, caplog):
    """A cache entry under the very name of the ieos 01 table, damaged, is not read: the table is built (and
    cached whole: the next EOS reads it, and it is the one built)."""
    from spherio_cli.eos.hrgbag import SOURCES as HRGBAG_SOURCES
    from spherio_cli.eos.hrgbag import HRGBagEOS, built

    monkeypatch.setenv("SPHERIO_CACHE", str(tmp_path))
    cache.store("hrgbag-01", {"bagconst": 0.22, "rhadron": 0.3}, HRGBAG_SOURCES, TABLE)
    (path,) = tmp_path.glob("hrgbag-01-*.npz")
    damage(path, "short")
    built.cache_clear()
    with caplog.at_level(logging.WARNING, logger="spherio.eos"):
        rebuilt = HRGBagEOS()
    assert not rebuilt.cached and "does not match its checksum" in caplog.text
    again = HRGBagEOS()
    assert again.cached and np.array_equal(again.kernel().table, rebuilt.kernel().table)
    assert np.array_equal(rebuilt.kernel().table, built(0.22, 0.3, False).kernel.table)
