"""settempsph(), settempsphdenovo() and the tftable file (freezeout.settemp)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from spherio_cli.errors import UserError
from spherio_cli.freezeout.settemp import read_tftable, settempsph
from spherio_cli.options import loads

GOOD = """# b [fm]  tempfzout  tempqmout
0.0   0.140  0.160
4.0   0.130  0.150   # a comment
  8.0 0.120  0.150

12.0  1.0e-1 .15
"""


def write(tmp_path, text, name="t.dat"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_interpolation_in_b_and_constant_beyond_the_ends(tmp_path):
    t = read_tftable(write(tmp_path, GOOD))
    np.testing.assert_array_equal(t.b, [0.0, 4.0, 8.0, 12.0])
    np.testing.assert_array_equal(t.tf, [0.14, 0.13, 0.12, 0.1])
    np.testing.assert_array_equal(t.tch, [0.16, 0.15, 0.15, 0.15])
    assert t.at(0.0) == (0.14, 0.16) and t.at(4.0) == (0.13, 0.15)
    tf, tch = t.at(2.0)
    assert tf == pytest.approx(0.135, abs=1e-15) and tch == pytest.approx(0.155, abs=1e-15)
    tf, tch = t.at(10.0)
    assert tf == pytest.approx(0.11, abs=1e-15) and tch == pytest.approx(0.15, abs=1e-15)
    assert t.at(-1.0) == (0.14, 0.16)  # held constant below the first b
    assert t.at(30.0) == (0.1, 0.15)  # and beyond the last
    assert t.source == str(tmp_path / "t.dat")


def test_one_line_table(tmp_path):
    t = read_tftable(write(tmp_path, "5 0.13 0.15\n"))
    assert t.at(0.0) == t.at(5.0) == t.at(20.0) == (0.13, 0.15)


@pytest.mark.parametrize("text, line, col, words", [
    ("0 0.14 0.16\n4 0.13\n", 2, 7, "2 fields"),
    ("0 0.14 0.16 7\n", 1, 13, "4 fields"),
    ("0 0.14 0.16\n4 0.13 abc\n", 2, 8, "tempqmout is not a number"),
    ("x 0.14 0.16\n", 1, 1, "b is not a number"),
    ("0 0.14 0.16\n   4 0.1.3 0.15\n", 2, 6, "tempfzout is not a number"),
    ("0 0.14 0.16\n4 0.13 0.15\n4 0.12 0.15\n", 3, 1, "b ascending"),
    ("0 0.14 0.16\n4 0.13 0.15\n  2 0.12 0.15\n", 3, 3, "b ascending"),
    ("0 0.17 0.16\n", 1, 1, "tempfzout <= tempqmout"),
    ("0 0 0.16\n", 1, 1, "0 < tempfzout"),
    ("-1 0.14 0.16\n", 1, 1, "b >= 0"),
    ("", 1, 1, "no line"),
    ("# only a comment\n\n   \n", 1, 1, "no line"),
])
def test_malformed_files(tmp_path, text, line, col, words):
    p = write(tmp_path, text)
    with pytest.raises(UserError) as err:
        read_tftable(p)
    msg = str(err.value)
    assert msg.startswith(f"{p}:{line}:{col}: "), msg
    assert words in msg, msg
    assert re.match(r".+:\d+:\d+: ", msg)


def test_missing_file(tmp_path):
    p = tmp_path / "nope.dat"
    with pytest.raises(UserError) as err:
        read_tftable(p)
    msg = str(err.value)
    assert msg.startswith(f"{p}:1:1: cannot read the tftable file"), msg
    assert "fname tftable" in msg


def config(tmp_path, text):
    return loads(text, str(tmp_path / "x.optns"), tmp_path)


def test_settempsph_reads_the_option_file(tmp_path):
    c = config(tmp_path, "set ibugflg 00 set tempfzout 0.128 set tempqmout 0.152")
    tf, tch, line = settempsph(c, 7.0)
    assert (tf, tch) == (0.128, 0.152)
    assert line.startswith("settempsph:") and "option file" in line
    write(tmp_path, GOOD)  # a table is ignored without ibugflg 20/21
    c = config(tmp_path, "set tempfzout 0.128 set tempqmout 0.152 fname tftable t.dat")
    assert settempsph(c, 7.0)[:2] == (0.128, 0.152)


def test_ibugflg_20_without_a_table(tmp_path):
    c = config(tmp_path, "set ibugflg 20 set tempfzout 0.128 set tempqmout 0.152")
    assert c.freezeout.tftable is None
    tf, tch, line = settempsph(c, 7.0)
    assert (tf, tch) == (0.128, 0.152)
    assert "settempsphdenovo" in line and "no 'fname tftable'" in line and "every b" in line


@pytest.mark.parametrize("flag", ["20", "21"])
def test_ibugflg_20_with_a_table(tmp_path, flag):
    write(tmp_path, GOOD)
    c = config(tmp_path, f"set ibugflg {flag} set tempfzout 0.128 set tempqmout 0.152 fname tftable t.dat")
    assert str(c.freezeout.tftable) == str(tmp_path / "t.dat")  # next to the option file
    tf, tch, line = settempsph(c, 6.0)
    assert tf == pytest.approx(0.125, abs=1e-15) and tch == pytest.approx(0.15, abs=1e-15)
    assert "b = 6 fm" in line and str(tmp_path / "t.dat") in line
    assert settempsph(c, 20.0)[:2] == (0.1, 0.15)
    tf, tch, line = settempsph(c, None)  # the IC has no impact parameter
    assert (tf, tch) == (0.128, 0.152) and "no impact parameter" in line


def test_ibugflg_20_with_a_bad_table_raises(tmp_path):
    write(tmp_path, "0 0.14 0.16\n4 0.13 x\n")
    c = config(tmp_path, "set ibugflg 20 fname tftable t.dat")
    with pytest.raises(UserError, match=r"t\.dat:2:8: "):
        settempsph(c, 1.0)
