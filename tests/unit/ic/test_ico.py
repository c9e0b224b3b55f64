"""ic/ico.py: the .ico file as the manual's Fortran transcript reads it; exact round trip; strict errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from spherio_cli.errors import UserError
from spherio_cli.ic import ICGrid, format_ico, ico, read_ico, write_ico

TINY = Path(__file__).resolve().parents[2] / "data" / "tiny.ico"

# A valid 2 x 1 x 1 file: 14 values in read 9 (IcoE 2, IcoV 6, IcoF 6). Tests replace single lines (1-based).
BASE = [
    "201",
    "79 197 79 197",
    "200.",
    "0.0 2.5 10 800",
    "0.6",
    "1",
    "2 1 1",
    "-1.5 1.5 -1 1 0 0",
    "1.0 2.0",
    "0.1 0.0 0.0 0.2 0.0 0.0",
    "1 2 3 4 5 6",
]


def ico_text(changes: dict[int, str] | None = None, drop_from: int | None = None) -> str:
    lines = list(BASE)
    for number, line in (changes or {}).items():
        lines[number - 1] = line
    return "\n".join(lines[: drop_from and drop_from - 1]) + "\n"


def read_text(tmp_path: Path, text: str, name: str = "run.ico") -> ICGrid:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8", newline="")
    return read_ico(path)


def error(tmp_path: Path, text: str) -> UserError:
    with pytest.raises(UserError) as info:
        read_text(tmp_path, text, "bad.ico")
    return info.value


# --- the manual's layout ---------------------------------------------------------------------------------------


def test_tiny_file_reads_to_known_arrays_in_fortran_order():
    g = read_ico(TINY)
    assert (g.iversn, g.laproj, g.maproj, g.latarg, g.matarg) == (201, 79, 197, 79, 197)
    assert (g.engy, g.bminim, g.bmaxim, g.ikolmx, g.ikolmxx) == (200.0, 0.0, 2.5, 10, 800)  # read 4 spans 2 lines
    assert (g.tau0, g.ninicon, g.shape) == (0.6, 1, (2, 3, 1))
    assert (g.xmin, g.xmax, g.ymin, g.ymax, g.zmin, g.zmax) == (-1.5, 1.5, -3.0, 3.0, 0.0, 0.0)
    assert g.kind == "energy" and g.boost_invariant
    # IcoE(ix,iy,iz) with ix fastest: the file's 1 2 3 4(D exponent) 5 6 fill (1,1) (2,1) (1,2) (2,2) (1,3) (2,3)
    assert g.e[:, :, 0].tolist() == [[1.0, 3.0, 5.0], [2.0, 4.0, 6.0]]
    assert g.e[1, 0, 0] == 2.0 and g.e[0, 1, 0] == 3.0
    # IcoV(i,ix,iy,iz) with i fastest: one site a line, sites in the same order as IcoE
    assert g.v[:, 0, 0, 0].tolist() == [0.1, 0.0, 0.0]
    assert g.v[:, 1, 0, 0].tolist() == [0.2, -0.1, 0.1]  # "0.20,-0.10 0.100": a comma separates too
    assert g.v[:, 1, 2, 0].tolist() == [0.6, -0.5, 0.5]
    assert g.f[:, 0, 1, 0].tolist() == [1.2, 2.1, -3.2]  # "2.1d0": lower-case D exponent
    assert g.f[:, 1, 2, 0].tolist() == [1.5, 2.5, 0.35]
    x, y, z = g.site_coordinates()
    assert x.tolist() == [-0.75, 0.75] and y.tolist() == [-2.0, 0.0, 2.0] and z.tolist() == [0.0]


def test_fortran_list_directed_forms_are_read(tmp_path):
    plain = read_text(tmp_path, ico_text())
    fancy = ico_text({
        1: "\ufeff+201",
        4: "0.0,2.5 ,10\t800",
        8: "-1.5 1.5",  # read 8 over three lines, after a blank line
        9: "-1 1\n\n  0 0",
        10: "1.0, .2D1 1.0-1 0.0 0.0 0.2 2*0.0",  # a letterless exponent and a repeat count
        11: "1. 2.0e0 3.0E+00 4 5.0d+00 6",
    })
    fancy = fancy.replace("1.0, .2D1 1.0-1", "1.0, .2D1\n1.0-1").replace("\n", "\r\n")
    got = read_text(tmp_path, fancy)
    assert got.e[:, 0, 0].tolist() == [1.0, 2.0]
    assert got.v[:, 0, 0, 0].tolist() == [0.1, 0.0, 0.0]
    assert got == plain


def test_the_fast_and_the_value_by_value_paths_agree(tmp_path, monkeypatch):
    g = random_grid(np.random.default_rng(7), (3, 2, 2))
    text = format_ico(g)
    lines = text.splitlines()
    # letterless exponents (1.0+05) in read 9: numpy does not read them, so only the slow path can
    letterless = "\n".join(lines[:10] + [ln.replace("e+", "+").replace("e-", "-") for ln in lines[10:]]) + "\n"
    calls = []
    slow = ico._block_slowly
    monkeypatch.setattr(ico, "_block_slowly", lambda *a: calls.append(1) or slow(*a))
    assert read_text(tmp_path, text) == g and not calls
    # Intel Fortran writes runs of equal values as r*value: still the fast path
    zeros = ICGrid(e=np.zeros((3, 2, 2)), v=np.zeros((3, 3, 2, 2)), f=np.zeros((3, 3, 2, 2)), tau0=1.0, xmin=0,
                   xmax=1, ymin=0, ymax=1, zmin=0, zmax=1)
    intel = "\n".join(format_ico(zeros).splitlines()[:10]) + "\n 12*0.0000000E+00\n36*0.0000000E+00 36*0.0\n"
    assert read_text(tmp_path, intel) == zeros and not calls
    assert read_text(tmp_path, letterless) == g and calls


# --- exact round trip ------------------------------------------------------------------------------------------

SPECIALS = [0.0, -0.0, 5e-324, 2.0**-1074, np.finfo(float).tiny, np.finfo(float).max, 1 / 3, 0.1, 1e22]


def random_grid(rng: np.random.Generator, shape: tuple[int, int, int]) -> ICGrid:
    n = int(np.prod(shape))
    e = np.abs(rng.uniform(-1, 1, n)) * 10.0 ** rng.integers(-300, 300, n)
    e[: min(n, 6)] = [0.0, -0.0, 5e-324, np.finfo(float).max, 1 / 3, 0.1][: min(n, 6)]
    v = rng.uniform(-0.5, 0.5, (3, n)) * 10.0 ** rng.integers(-320, 0, (3, n))
    f = rng.uniform(-1, 1, 3 * n) * 10.0 ** rng.integers(-300, 300, 3 * n)
    f[: len(SPECIALS)] = SPECIALS[: 3 * n]
    return ICGrid(e=e.reshape(shape), v=v.reshape(3, *shape), f=f.reshape(3, *shape), tau0=0.123456789,
                  xmin=-10.1, xmax=np.nextafter(10.1, 11), ymin=-1e-300, ymax=1e-300, zmin=-1 / 3, zmax=2 / 3,
                  iversn=201, laproj=82, maproj=208, latarg=-1, matarg=0, engy=-0.0, bminim=1e-310,
                  bmaxim=np.pi, ikolmx=-(2**31) + 1, ikolmxx=2**31 - 1, ninicon=-7)


def bits(a: np.ndarray) -> bytes:
    return np.ascontiguousarray(a, dtype=np.float64).tobytes()


@pytest.mark.parametrize("shape", [(1, 1, 1), (2, 3, 1), (4, 3, 5)])
def test_write_then_read_is_bit_for_bit(tmp_path, shape):
    g = random_grid(np.random.default_rng(sum(shape)), shape)
    path = write_ico(g, tmp_path / "g.ico")
    back = read_ico(path)
    assert back == g
    assert bits(back.e) == bits(g.e) and bits(back.v) == bits(g.v) and bits(back.f) == bits(g.f)
    assert format_ico(back) == path.read_text(encoding="utf-8")
    assert not list(tmp_path.glob(".*.part"))  # the atomic write left no temporary file


def test_the_written_layout_is_the_transcripts_with_short_lines():
    text = format_ico(read_ico(TINY))
    lines = text.splitlines()
    assert lines[:7] == ["201", "79 197 79 197", " 2.0000000000000000e+02",
                         " 0.0000000000000000e+00  2.5000000000000000e+00 10 800", " 5.9999999999999998e-01", "1",
                         "2 3 1"]
    assert lines[7:10] == ["-1.5000000000000000e+00  1.5000000000000000e+00",
                           "-3.0000000000000000e+00  3.0000000000000000e+00",
                           " 0.0000000000000000e+00  0.0000000000000000e+00"]
    assert len(lines) == 10 + 2 + 6 + 6  # IcoE 6 values three a line, IcoV and IcoF one site a line
    assert max(map(len, lines)) <= 80


def test_an_entropy_grid_is_not_written_as_ico(tmp_path):
    g = read_ico(TINY)
    s = ICGrid(e=g.e, v=g.v, f=g.f, tau0=g.tau0, xmin=g.xmin, xmax=g.xmax, ymin=g.ymin, ymax=g.ymax, zmin=g.zmin,
               zmax=g.zmax, kind="entropy")
    with pytest.raises(ValueError, match="energy density"):
        write_ico(s, tmp_path / "s.ico")
    assert not (tmp_path / "s.ico").exists()


finite = st.floats(allow_nan=False, allow_infinity=False)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data(), shape=st.tuples(*[st.integers(1, 3)] * 3))
def test_round_trip_property(tmp_path, data, shape):
    e = data.draw(hnp.arrays(np.float64, shape, elements=st.floats(0.0, allow_infinity=False)))
    v = data.draw(hnp.arrays(np.float64, (3, *shape), elements=st.floats(-0.5, 0.5)))
    f = data.draw(hnp.arrays(np.float64, (3, *shape), elements=finite))
    xmin, ymin = data.draw(finite.filter(lambda x: abs(x) < 1e300)), data.draw(st.floats(-1e3, 1e3))
    zmin = data.draw(st.floats(-10, 10))
    g = ICGrid(e=e, v=v, f=f, tau0=data.draw(st.floats(1e-3, 1.0)), xmin=xmin, xmax=xmin + abs(xmin) + 1.0,
               ymin=ymin, ymax=ymin + 2.0, zmin=zmin, zmax=zmin + 0.5, engy=data.draw(finite),
               bminim=data.draw(finite), ninicon=data.draw(st.integers(-(2**31) + 1, 2**31 - 1)))
    assert read_ico(write_ico(g, tmp_path / "p.ico")) == g


# --- every way a file can be wrong, at its position ------------------------------------------------------------


def at(err: UserError, line: int, col: int, *pieces: str) -> None:
    message = str(err)
    assert message.startswith(f"{err.where.file}:{line}:{col}: "), message
    assert (err.where.line, err.where.col) == (line, col)
    for piece in pieces:
        assert piece in message, message


@pytest.mark.parametrize(("changes", "drop_from", "line", "col", "pieces"), [
    # too few values: in a header read, and in read 9 (naming the first missing element)
    ({4: "0.0 2.5"}, 5, 4, 8, ["the file ends in read 4 (bminim bmaxim ikolmx ikolmxx): 2 of 4 values read"]),
    ({11: "1 2 3 4 5"}, None, 11, 10, ["the file ends after 13 of the 14 values of read 9",
                                       "IcoF(3,2,1,1) is the first one missing"]),
    ({}, 10, 9, 8, ["2 of the 14 values", "IcoV(1,1,1,1) is the first one missing"]),
    # too many
    ({11: "1 2 3 4 5 6 7"}, None, 11, 13, ["extra value '7' after the last IcoF value", "nxico nyico nzico = 2 1 1"]),
    ({7: "2 1 1 9"}, None, 7, 7, ["extra value '9' after read 7 (nxico nyico nzico)", "skip it silently"]),
    ({1: "2*201"}, None, 1, 1, ["the repeat count gives 1 more values than read 1 (iversn) takes"]),
    # not numbers, not integers, not finite
    ({3: "abc"}, None, 3, 1, ["'abc' is not a number; expected a real number for engy, value 1 of read 3"]),
    ({10: "0.1 0.0 x 0.2 0.0 0.0"}, None, 10, 9, ["'x' is not a number; expected a real number for IcoV(3,1,1,1)"]),
    ({11: "1 2 3 4 5 6e"}, None, 11, 11, ["'6e' is not a number", "IcoF(3,2,1,1)"]),
    ({7: "2.0 1 1"}, None, 7, 1, ["'2.0' is not an integer; expected an integer for nxico"]),
    ({2: "79 197 79 1e2"}, None, 2, 11, ["'1e2' is not an integer", "matarg, value 4 of read 2"]),
    ({6: "99999999999"}, None, 6, 1, ["'99999999999' does not fit a Fortran integer"]),
    ({6: "-" + "9" * 5000}, None, 6, 1, ["does not fit a Fortran integer"]),
    ({5: "NaN"}, None, 5, 1, ["'NaN' is not a finite number", "tauico"]),
    ({9: "1.0 -inf"}, None, 9, 5, ["'-inf' is not a finite number", "IcoE(2,1,1)"]),
    ({3: "1e999"}, None, 3, 1, ["'1e999' overflows a double"]),
    ({9: "1.0 2.0\u00a0"}, None, 9, 5, ["is not a number", "\\xa0"]),
    # Fortran null values and the slash
    ({4: "0.0,,2.5 10 800"}, None, 4, 5, ["an empty value between two commas"]),
    ({9: ", 1.0 2.0"}, None, 9, 1, ["a comma before the first value of read 9"]),
    ({11: "3* 4 5 6"}, None, 11, 1, ["'3*' is a Fortran null value"]),
    ({11: "0*1 1 2 3 4 5 6"}, None, 11, 1, ["repeat count 0 in '0*1'"]),
    ({11: "1 2 3 / 4 5 6"}, None, 11, 7, ["a '/' ends Fortran's list-directed read"]),
    # header values SPheRIO cannot use
    ({7: "0 1 1"}, None, 7, 1, ["nxico = 0 is not positive; expected nxico >= 1"]),
    ({7: "2 1 -3"}, None, 7, 5, ["nzico = -3 is not positive"]),
    ({8: "-1.5 -1.5 -1 1 0 0"}, None, 8, 6, ["xmaxico = -1.5 is not above xminico = -1.5"]),
    ({8: "-1.5 1.5 1 -1 0 0"}, None, 8, 12, ["ymaxico = -1.0 is not above yminico = 1.0"]),
    ({7: "1 1 2"}, None, 8, 17, ["zmaxico = 0.0 is not above zminico = 0.0", "or equal when nzico = 1"]),
    ({5: "0.0"}, None, 5, 1, ["tauico = 0.0 is not positive; expected tauico > 0"]),
    ({5: " -0.6"}, None, 5, 2, ["tauico = -0.6 is not positive"]),
    # physics at a site
    ({9: "1.0 -2.0"}, None, 9, 5, ["negative energy density IcoE(2,1,1) = -2.0"]),
    ({10: "0.1 0.0 0.0 0.8 0.7 0.0"}, None, 10, 13, ["|v| = 1.063014", ">= 1 at site ix,iy,iz = 2,1,1",
                                                   "IcoV = (0.8, 0.7, 0.0) with tauico = 0.6"]),
    ({10: "0.1 0.0 1.7 0.2 0.0 0.0"}, None, 10, 1, ["|v| = 1.02", "site ix,iy,iz = 1,1,1", "v_eta = v_z/tau"]),
])
def test_a_bad_file_is_a_user_error_at_the_offending_value(tmp_path, changes, drop_from, line, col, pieces):
    at(error(tmp_path, ico_text(changes, drop_from)), line, col, *pieces)


def test_v_eta_is_scaled_by_tau0_before_the_speed_limit(tmp_path):
    # tau0 * v_eta = 0.6 * 1.5 = 0.9 < 1: fine, although the raw IcoV(3) is above 1
    g = read_text(tmp_path, ico_text({10: "0.1 0.0 1.5 0.2 0.0 0.0"}))
    assert g.v[2, 0, 0, 0] == 1.5 and g.v_local[2, 0, 0, 0] == pytest.approx(0.9)
    at(error(tmp_path, ico_text({5: "1.0", 10: "0.1 0.0 1.5 0.2 0.0 0.0"})), 10, 1, "|v| = 1.50332")


def test_a_negative_density_deep_in_a_big_file_names_its_site_and_line(tmp_path):
    g = random_grid(np.random.default_rng(3), (4, 3, 2))
    lines = format_ico(g).splitlines()
    # IcoE(3,2,2) is value 3-1 + 4*(2-1 + 3*(2-1)) = 18 (0-based) of read 9: line 11 + 18 // 3, third value
    k = 2 + 4 * (1 + 3 * 1)
    row = lines[10 + k // 3].split()
    row[k % 3] = "-1.0"
    lines[10 + k // 3] = " ".join(row)
    err = error(tmp_path, "\n".join(lines) + "\n")
    col = len(" ".join(row[: k % 3])) + (2 if k % 3 else 1)
    at(err, 11 + k // 3, col, "negative energy density IcoE(3,2,2) = -1.0")


def test_missing_empty_and_unreadable_files(tmp_path):
    missing = tmp_path / "none.ico"
    with pytest.raises(UserError) as info:
        read_ico(missing)
    at(info.value, 1, 1, "no such file", ".ico")
    assert info.value.exit_status == 2
    at(error(tmp_path, " \n\n"), 1, 1, "the file is empty")
    with pytest.raises(UserError) as info:
        read_ico(tmp_path)
    at(info.value, 1, 1, "cannot read the file")


def test_a_bom_does_not_shift_columns(tmp_path):
    at(error(tmp_path, "\ufeff" + ico_text({1: "20x"})), 1, 1, "'20x' is not a number")


EDITS = st.lists(st.tuples(st.integers(0, 200), st.integers(0, 3),
                           st.sampled_from(["", " ", "\n", ",", ",,", "/", "*", "3*", "-", ".", "e", "D", "x", "1",
                                            "0", "9e999", "nan", "\t", "\r\n", "\ufeff", "\u00a0", "2*1.0"])),
                 max_size=5)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(edits=EDITS)
def test_a_mangled_file_reads_or_is_a_user_error_inside_the_text(tmp_path, edits):
    text = ico_text()
    for at_, cut, insert in edits:
        at_ = min(at_, len(text))
        text = text[:at_] + insert + text[at_ + cut:]
    path = tmp_path / "fuzz.ico"
    path.write_text(text, encoding="utf-8", newline="")
    try:
        grid = read_ico(path)
    except UserError as exc:
        assert "; expected " in str(exc)
        lines = text.removeprefix("\ufeff").split("\n")
        assert 1 <= exc.where.line <= len(lines), str(exc)
        assert 1 <= exc.where.col <= len(lines[exc.where.line - 1]) + 1, str(exc)
    else:
        assert read_ico(write_ico(grid, tmp_path / "again.ico")) == grid
