"""The spherio command end to end, in a subprocess: exit statuses, messages, ztr.data."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from spherio_cli import __version__
from spherio_cli.options.keywords import TABLE

from ..helpers.cli import SPHERIO, spherio
from ..helpers.paths import AUAU

pytestmark = pytest.mark.slow  # 170 s on the 2-core CI machine: outside make test-fast


def test_help_documents_every_command():
    out = spherio("--help")
    assert out.returncode == 0
    for command in ("run", "check", "eos"):
        assert command in out.stdout
    for command in (("run",), ("check",), ("eos", "show"), ("eos", "plot")):
        sub = spherio(*command, "--help")
        assert sub.returncode == 0 and "--set KEY=VALUE" in sub.stdout, command
    assert all(word in spherio("eos", "--help").stdout for word in ("show", "plot"))


def test_version():
    out = spherio("--version")
    assert out.returncode == 0 and __version__ in out.stdout


def test_check_prints_every_keyword_of_the_example_with_its_value():
    out = spherio("check", str(AUAU))
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    for k in TABLE:
        row = next((line for line in lines if line.split()[1:2] == [k.name] and line.split()[0] == k.statement), None)
        assert row is not None, k.usage
    assert any(line.split()[1:3] == ["bmaxim", "3.64"] for line in lines)
    assert any(line.split()[1:3] == ["tempfzout", "0.135"] for line in lines)
    assert "[ok] eos: ieos 02" in out.stdout and "[ok] ic: icomode 03" in out.stdout
    assert "[ok] hydro: idimension 03" in out.stdout and "[ok] hydro: iviscosity 01" in out.stdout
    assert "[ok] freezeout: thermal Cooper-Frye" in out.stdout and "[ok] freezeout: quimfz" in out.stdout
    assert "[ok] emission: Monte Carlo hadrons" in out.stdout and "not built yet" not in out.stdout


def test_check_applies_overrides():
    out = spherio("check", str(AUAU), "--set", "tempfzout=0.140", "--set", "bmaxim=bim10")
    assert out.returncode == 0, out.stderr
    row = next(line for line in out.stdout.splitlines() if line.split()[1:2] == ["tempfzout"])
    assert row.split()[2] == "0.14" and "--set" in row
    assert any(line.split()[1:3] == ["bmaxim", "4.73"] for line in out.stdout.splitlines())


def test_run_writes_ztr_data_and_says_what_it_did_not_compute(tmp_path):
    # the default job, hydro to its end, for one fixed event (the balance depends on the event: -8.1e-4 for seed 5)
    out = spherio("run", str(AUAU), "-o", str(tmp_path / "auau"), "--set", "seed=5", timeout=600)
    assert out.returncode == 0, out.stderr
    assert "1 full events x 10 Monte Carlo freeze-outs" in out.stdout and "dN_ch/deta at |eta| < 0.5" in out.stdout
    assert "stopped before" not in out.stdout
    ztr = (tmp_path / "auau" / "ztr.data").read_text()
    assert f"spherio {__version__}" in ztr and "modeprint()" in ztr
    for k in TABLE:
        assert f" {k.name:<11} " in ztr
    assert "loadeos: ieos 02" in ztr and "T_c(mu_B = 0) = 149.726 MeV" in ztr  # the EOS stage ran
    assert "setin: Glauber: b = " in ztr and "evgen: 10 Monte Carlo freeze-outs" in ztr and "not built" not in ztr
    assert "lssf: " in ztr and "settempsphdenovo: " in ztr
    # the checks that can fail: the energy balance of the surface and the EOS at the interpolated fields
    balance = next(line for line in ztr.splitlines() if "energy through the surface" in line)
    assert abs(float(balance.split("off by ")[1].split()[0])) < 2e-3  # measured -8.1e-4 (seed 5)
    assert "the EOS at the SPH-interpolated s, n_B on" in ztr and "(= sum nu" in ztr
    steps = [line for line in ztr.splitlines() if "solvediff: tau" in line]
    assert len(steps) > 20 and "N_eom" in steps[0] and "E+Ez+Eout+Ecut" in steps[0]
    assert "(no particle is left in the EOM)" in ztr
    assert "seed 5;" in ztr


def test_run_defaults_the_output_folder_to_the_option_file_name(tmp_path):
    (tmp_path / "pbpb.optns").write_text("set laproj 82 set maproj 208 set latarg 82 set matarg 208\nset seed 7\n"
                                         "set ieos 04 set icomode 03 set ecms 2760 set idimension 2 set nzico 1\n"
                                         "set taumax 1.5\nswitch freezeout off\n")
    out = spherio("run", "pbpb.optns", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    ztr = (tmp_path / "pbpb" / "ztr.data").read_text()
    assert "seed 7;" in ztr and "setin: Glauber: b = 0 fm" in ztr and (tmp_path / "pbpb" / "spherio.h5").is_file()
    (tmp_path / "pbpb.optns").write_text((tmp_path / "pbpb.optns").read_text().replace("set seed 7\n", ""))
    out = spherio("run", "pbpb.optns", "-o", "unseeded", cwd=tmp_path)  # no seed: one drawn, and said
    assert out.returncode == 0, out.stderr
    assert "drawn from the system" in (tmp_path / "unseeded" / "ztr.data").read_text()


def test_a_run_without_initial_conditions_says_where_to_name_them(tmp_path):
    (tmp_path / "min.optns").write_text("set seed 7\n")  # icomode 00 (the manual's default) and no 'fname ico'
    out = spherio("run", "min.optns", cwd=tmp_path)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert "icomode 00 reads the .ico file, but no file is named; expected 'fname ico FILE'" in out.stderr


@pytest.mark.parametrize("command", ["run", "check"])
def test_user_errors_exit_2_with_one_message_and_no_traceback(tmp_path, command):
    bad = tmp_path / "bad.optns"
    bad.write_text("set nfull 1\nset tempfzot 0.135\n")
    out = spherio(command, str(bad), "-o", str(tmp_path / "o")) if command == "run" else spherio(command, str(bad))
    assert out.returncode == 2
    assert out.stderr.strip() == (f"{bad}:2:5: unknown keyword 'tempfzot' for 'set'; expected a keyword of 'set' "
                                  "(did you mean 'tempfzout'?)")
    assert "Traceback" not in out.stderr and not (tmp_path / "o").exists()


def test_bad_override_missing_file_and_output_that_is_a_file(tmp_path):
    out = spherio("check", str(AUAU), "--set", "kappa=-1")
    assert out.returncode == 2 and out.stderr.startswith("<--set kappa=-1>:1:7: kappa = -1 is out of range")
    out = spherio("check", str(tmp_path / "none.optns"))
    assert out.returncode == 2 and "no such file" in out.stderr
    (tmp_path / "taken").write_text("")
    out = spherio("run", str(AUAU), "-o", str(tmp_path / "taken"))
    assert out.returncode == 2 and "is a file; expected an output folder" in out.stderr
    for result in (out,):
        assert "Traceback" not in result.stderr


def test_python_m_spherio_cli_is_the_same_command():
    out = subprocess.run([sys.executable, "-m", "spherio_cli", "--version"], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0 and __version__ in out.stdout


def test_output_folders_that_cannot_be_written_and_names_without_extension(tmp_path):
    (tmp_path / "afile").write_text("")
    out = spherio("run", str(AUAU), "-o", str(tmp_path / "afile" / "sub"))
    assert out.returncode == 2 and "cannot write into" in out.stderr and "Traceback" not in out.stderr
    (tmp_path / "noext").write_text("set nfull 1\nset seed 3\nset ieos 04 set icomode 06 set idimension 2 set nzico 1")
    out = spherio("run", "noext", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "noext.out" / "ztr.data").is_file()


def test_eos_show_and_plot(tmp_path):
    out = spherio("eos", "show", "--ieos", "3", "--set", "bagconst=0.235")
    assert out.returncode == 0, out.stderr
    assert "169.1" in out.stdout and "mixed" in out.stdout and "QGP" in out.stdout and "hadronic" in out.stdout
    out = spherio("eos", "show", str(AUAU), "--set", "ibugflg=08")  # the preset's EOS: massless pions
    assert out.returncode == 0 and out.stdout.startswith("ieos 04")
    out = spherio("eos", "show", "--ieos", "1", "--rows", "5")
    assert out.returncode == 0 and "mixed" in out.stdout and "149.73" in out.stdout and "out of range" not in out.stdout
    out = spherio("eos", "show", "--ieos", "5")
    assert out.returncode == 2 and "is not a mode of 'ieos'" in out.stderr
    png = tmp_path / "eos.png"
    out = spherio("eos", "plot", "--ieos", "4", "-o", str(png))
    assert out.returncode == 0, out.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_eos_commands_refuse_bad_output_and_row_counts_without_a_traceback(tmp_path):
    (tmp_path / "afile").write_text("")
    cases = ((tmp_path / "missing" / "x.png", "cannot write"), (tmp_path / "afile" / "x.png", "cannot write"),
             (tmp_path / "noext", "has no picture format"), (tmp_path / "x.xyz", "has no picture format"))
    for target, needle in cases:
        out = spherio("eos", "plot", "--ieos", "4", "-o", str(target))
        assert out.returncode == 2 and needle in out.stderr and "Traceback" not in out.stderr, (target, out.stderr)
    for rows in ("-1", "0", "100000"):
        out = spherio("eos", "show", "--ieos", "3", "--rows", rows)
        assert out.returncode == 2 and "Traceback" not in out.stderr
    out = spherio("eos", "show", "--ieos", "0")
    assert out.returncode == 0 and out.stdout.startswith("ieos 00")


def test_check_and_run_report_a_broken_user_eos_and_ztr_records_it(tmp_path):
    (tmp_path / "broken.py").write_text("def Gas():\n    raise RuntimeError('no')\n")
    path = tmp_path / "u.optns"
    path.write_text("set ieos 99\nset usereos broken:Gas\nset seed 1\nset icomode 03\n")
    for command in (("check", str(path)), ("run", str(path), "-o", str(tmp_path / "out"))):
        out = spherio(*command)
        # (after the warning that the manual's default lattice, 25 x 25, under-resolves hxy 1 fm)
        assert out.returncode == 2 and out.stderr.splitlines()[-1].startswith(f"{path}:2:13: calling 'broken:Gas' "
                                                                              "failed"), out.stderr
    assert "stage 'eos' failed" in (tmp_path / "out" / "ztr.data").read_text()


def test_output_folder_oddities_are_user_errors(tmp_path):
    (tmp_path / "f.optns").write_text("set ieos 04\nset seed 1\n")
    (tmp_path / "o" / "ztr.data").mkdir(parents=True)  # a folder where ztr.data goes
    for args, needle in ((["-o", str(tmp_path / "o")], "cannot write"), (["-o", ""], "output folder name is empty"),
                         (["-o", "a" * 300], "cannot be used")):
        out = spherio("run", str(tmp_path / "f.optns"), *args, cwd=tmp_path)
        assert out.returncode == 2 and needle in out.stderr and "Traceback" not in out.stderr, (args, out.stderr)


def test_an_option_file_whose_name_is_not_utf8(tmp_path):
    name = os.fsdecode(b"\xfd.optns")
    (tmp_path / name).write_text("set ieos 04\nset seed 1\nset icomode 06 set idimension 2 set nzico 1\n"
                                 "set taumax 1.5\nswitch freezeout off\n")
    out = subprocess.run([str(SPHERIO), "run", os.fsencode(name)], capture_output=True, cwd=tmp_path, timeout=120)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / os.fsdecode(b"\xfd") / "ztr.data").is_file()


def test_eos_build_writes_the_13_files_that_loadeos_reads(tmp_path):
    from spherio_cli.eos.files_schemas import SCHEMAS
    from spherio_cli.eos.tablebuild import loadeos

    out = spherio("eos", "build", "--ieos", "3", "--set", "bagconst=0.235", "-o", str(tmp_path / "t"))
    assert out.returncode == 0, out.stderr
    assert "wrote 13 EOS files (ieos 03)" in out.stdout
    (tmp_path / "t" / "README.md").write_text("not an EOS file\n")
    tables = loadeos(tmp_path / "t")
    assert list(tables) == list(SCHEMAS) and tables["eos-eq.dat"].shape == (1, 32)
    assert abs(tables["bdy-qgp.dat"].column("xtm")[0] - 0.1691) < 1e-4  # T_c for B^(1/4) = 0.235 GeV
    out = spherio("eos", "build", "--ieos", "4", "-o", str(tmp_path / "u"))
    assert out.returncode == 3 and "one phase" in out.stderr and "Traceback" not in out.stderr


# every feature a keyword can ask for is built in this version: the "not built yet" path is tested with a stage
# taken out of plan.BUILT (tests/unit/test_pipeline.py)
@pytest.mark.parametrize("job, word", [("set ibugflg 21", "not provided"), ("set ibugflg 30", "not provided")])
def test_a_job_asking_for_what_is_not_built_exits_3_before_computing_anything(tmp_path, job, word):
    optns = tmp_path / "job.optns"
    optns.write_text(AUAU.read_text() + f"\n{job}\n")
    checked = spherio("check", str(optns))
    assert checked.returncode == 3 and f"[{word}]" in checked.stdout and "exit status 3" in checked.stderr
    out = spherio("run", str(optns), "-o", str(tmp_path / "out"))
    assert out.returncode == 3, out.stderr
    assert "Traceback" not in out.stderr and f"{job.split()[1]} {job.split()[2]}" in out.stderr
    assert not (tmp_path / "out" / "spherio.h5").exists()
    assert "loadeos: ieos" not in (tmp_path / "out" / "ztr.data").read_text()


def test_warmup_runs_every_example_job_and_leaves_nothing_behind(tmp_path):
    """spherio warmup: the tiny example jobs of spherio_cli/warmup.py, each reported; its temporary folder is
    removed; the kernels are then in numba's cache (a second process loads them: spherio run afterwards needs no
    compilation, the benchmark's figure)."""
    import importlib.util

    import spherio_cli
    from spherio_cli.warmup import JOBS

    package = Path(spherio_cli.__file__).parent
    modules = sorted(package.rglob("*.py"))
    for m in modules:  # the bytecode of some modules removed: warmup writes it again
        if m.parent == package:
            Path(importlib.util.cache_from_source(str(m))).unlink(missing_ok=True)
    env = {**os.environ, "TMPDIR": str(tmp_path), "PYTHONDONTWRITEBYTECODE": "1"}
    out = subprocess.run([str(SPHERIO), "warmup"], capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stderr
    assert "the package's bytecode is written" in out.stderr
    for m in modules:
        pyc = Path(importlib.util.cache_from_source(str(m)))
        assert pyc.is_file() and pyc.stat().st_mtime >= m.stat().st_mtime, m
    for name in JOBS:
        assert f"  {name}: " in out.stderr
    assert "spherio warmup: done in" in out.stderr
    assert list(tmp_path.iterdir()) == []
