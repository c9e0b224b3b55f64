"""Every reader refuses what it cannot use, with FILE:LINE:COL and no traceback: freeze-out tables with values
out of their physical range, duplicate particles or eta components in a 2+1D table; an .ico header whose lattice the
file cannot fill; option values outside what their model covers (ecms for the Glauber cross-section, glbwidth)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from spherio_cli.errors import UserError
from spherio_cli.ic import read_ico
from spherio_cli.output.fzout import read_fzout, write_fzout

from ..helpers.cli import spherio
from ..helpers.surfaces import gubser_like_surface

ROW = 6  # the first row of a table write_fzout writes with one provenance line (its line number)


@pytest.fixture
def table(tmp_path):
    path = tmp_path / "s.fzo"
    write_fzout(path, gubser_like_surface(dim=2, n=40), ["test"])
    lines = path.read_text().splitlines()
    assert lines[ROW - 2].startswith("# columns:") and not lines[ROW - 1].startswith("#")
    return path, lines


def set_field(lines: list[str], row: int, column: str, token: str) -> None:
    names = [t.split("[")[0] for t in lines[ROW - 2].split()[2:]]
    fields = lines[ROW - 1 + row].split()
    fields[names.index(column)] = token
    lines[ROW - 1 + row] = " ".join(fields)


@pytest.mark.parametrize(("column", "token", "said"), [
    ("tempfz", "0", "outside its physical range (0 < tempfz <= 1)"),
    ("tempfz", "50", "outside its physical range (0 < tempfz <= 1)"),
    ("mfrs", "10", "outside its physical range (-2 <= mfrs <= 2)"),
    ("ufrs_x", "1e200", "outside its physical range (-10000 <= ufrs_x <= 10000)"),
    ("sfrs_tau", "1e12", "outside its physical range (-1e+06 <= sfrs_tau <= 1e+06)"),
    ("snfz", "-1", "outside its physical range (0 <= snfz <= inf)"),
    ("xfrs_eta", "0.3", "nonzero in a 2+1D table"),
])
def test_a_freeze_out_row_out_of_its_physical_range_is_refused(table, column, token, said):
    path, lines = table
    set_field(lines, 3, column, token)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(UserError, match=rf"s\.fzo:{ROW + 3}:\d+: '{re.escape(token)}' in column {column} is "
                                        + re.escape(said)):
        read_fzout(path)


def test_a_particle_twice_is_refused_and_the_run_exits_2(table, tmp_path):
    path, lines = table
    ident = lines[ROW - 1].split()[0]
    set_field(lines, 5, "ident", ident)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(UserError, match=rf"s\.fzo:{ROW + 5}:1: '{ident}' in column ident is a second time "
                                        rf"\(first on line {ROW}\)"):
        read_fzout(path)
    (tmp_path / "r.optns").write_text("set ieos 04 set idimension 2\nfname fzout s.fzo\nread fzoutTable\n")
    out = spherio("run", "r.optns", "-q", cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr and f"s.fzo:{ROW + 5}:1:" in out.stderr


def test_an_ico_header_larger_than_its_file_is_refused(tmp_path):
    lines = (Path(__file__).parents[2] / "optns" / "auau-glauber.ico").read_text().splitlines()
    assert lines[6] == "50 50 1"  # nxico nyico nzico
    lines[6] = "99999999 99999999 99999999"
    (tmp_path / "a.ico").write_text("\n".join(lines) + "\n")
    with pytest.raises(UserError, match=r"a\.ico:7:19: the header's lattice of 999,999,970,000,000,299,999,999 "
                                        r"sites needs"):
        read_ico(tmp_path / "a.ico")


@pytest.mark.parametrize(("line", "said"), [
    ("set ecms 5", "ecms 5 GeV is outside 10-100000 GeV"),
    ("set glbwidth 1e-300", "glbwidth"),
], ids=["ecms", "glbwidth"])
def test_option_values_outside_their_model_are_refused(tmp_path, line, said):
    (tmp_path / "o.optns").write_text("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 12 "
                                      f"set nyico 12\n{line}\n")
    for args in (("check", "o.optns"), ("run", "o.optns", "-q")):
        out = spherio(*args, cwd=tmp_path)
        assert out.returncode == 2 and "Traceback" not in out.stderr, out.stderr
        assert "o.optns:2:" in out.stderr and said in out.stderr


def test_check_refuses_what_run_would_refuse_before_computing(tmp_path):
    """spherio check makes the checks spherio run makes before it builds anything: icomode 00 (the manual's
    default) without 'fname ico' exits 2 in both, with the same message."""
    (tmp_path / "min.optns").write_text("set seed 7\n")
    said = "icomode 00 reads the .ico file, but no file is named; expected 'fname ico FILE'"
    for args in (("check", "min.optns"), ("run", "min.optns", "-q")):
        out = spherio(*args, cwd=tmp_path)
        assert out.returncode == 2 and said in out.stderr and "Traceback" not in out.stderr, out.stderr


def test_check_reads_the_files_the_run_would_read(table, tmp_path):
    """An empty .ico file (icomode 00) and a freeze-out table with a bad row ('read fzoutTable') fail spherio check
    as they fail the run, at the file's position; a good file passes."""
    (tmp_path / "e.ico").write_text("")
    (tmp_path / "i.optns").write_text("set ieos 04 set idimension 2\nfname ico e.ico\n")
    out = spherio("check", "i.optns", cwd=tmp_path)
    assert out.returncode == 2 and "e.ico:1:1: the file is empty" in out.stderr, out.stderr
    path, lines = table
    (tmp_path / "f.optns").write_text(f"set ieos 04 set idimension 2\nfname fzout {path.name}\nread fzoutTable\n")
    assert spherio("check", "f.optns", cwd=tmp_path).returncode == 0
    set_field(lines, 2, "tempfz", "-1")
    path.write_text("\n".join(lines) + "\n")
    out = spherio("check", "f.optns", cwd=tmp_path)
    assert out.returncode == 2 and f"s.fzo:{ROW + 2}:" in out.stderr, out.stderr
