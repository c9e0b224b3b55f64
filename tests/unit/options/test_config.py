"""config.py: values, precedence (defaults < file < --set < ibugflg preset), macros, input, provenance."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from spherio_cli.options import defaults, load, loads
from spherio_cli.options.keywords import TABLE

from ...helpers.paths import AUAU


def test_the_manual_example_resolves_to_its_values():
    c = load(AUAU)
    assert (c.collision.laproj, c.collision.maproj, c.collision.latarg, c.collision.matarg) == (79, 197, 79, 197)
    assert c.collision.ecms == 200.0
    assert c.collision.bminim == 0.0 and c.collision.bmaxim == 3.64  # bim06
    assert c.run.nfreeze == 10 and c.run.ibugflg == 20 and c.nevent == 10
    assert (c.ic.nxico, c.ic.nyico, c.ic.nzico) == (50, 50, 25)  # 25 x 25 in the manual: see the option file
    assert (c.ic.xminico, c.ic.xmaxico, c.ic.zminico, c.ic.zmaxico) == (-8, 8, -6, 6)
    assert c.hydro.hxy == 1.0 and c.hydro.het == 1.0 and c.hydro.dtau == 0.25
    assert c.freezeout.tempfzout == 0.135 and c.freezeout.tempqmout == 0.145 and c.hydro.tempfinal == 0.090
    assert c.freezeout.quimfz and c.freezeout.iquimmode == 6 and not c.freezeout.emcontinua
    assert c.eos.ieos == 2 and c.hydro.idimension == 3 and c.hydro.iviscosity == 1
    assert len(c.macros) == 16 and c.macros["bim92"] == "14.57"
    assert c.warnings == ()


def test_the_configuration_is_frozen():
    c = defaults()
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.hydro.dtau = 1.0  # type: ignore[misc]


def test_every_keyword_has_a_field_and_a_setting():
    c = defaults()
    for k in TABLE:
        assert getattr(getattr(c, k.block), k.field) == k.default
        assert c.settings[k.field].origin == "default"


def test_origins_point_at_the_statement(optns):
    path = optns("set nfull 3\n\n   set dtau 0.1\n")
    c = load(path)
    assert str(c.settings["dtau"].where) == f"{path}:3:13"
    assert c.settings["dtau"].origin == "file"


def test_a_keyword_given_twice_keeps_the_later_value_with_a_warning(optns):
    c = load(optns("set tempfzout 0.120\nset tempfzout 0.140\n"))
    assert c.freezeout.tempfzout == 0.140
    assert len(c.warnings) == 1 and "given again" in c.warnings[0] and ":1:15" in c.warnings[0]


def test_macros_are_values(optns):
    c = load(optns("#define bim10 4.73 #define tf 0.130 #define on_ on\nset bmaxim bim10 set tempfzout tf\n"
                   "switch xell on_\n"))
    assert c.collision.bmaxim == 4.73 and c.freezeout.tempfzout == 0.130 and c.emission.xell is True


def test_command_line_overrides_the_file_and_may_use_macros(optns):
    path = optns("#define bim15 5.81\nset tempfzout 0.135\nswitch xell off\n")
    c = load(path, ["tempfzout=0.140", "xell=on", "bmaxim=bim15", "write_fzouttable=on", "fzout=out.fzo"])
    assert c.freezeout.tempfzout == 0.140 and c.emission.xell and c.collision.bmaxim == 5.81
    assert c.settings["tempfzout"].origin == "--set"
    assert c.freezeout.write_fzouttable and c.freezeout.fzout == Path.cwd() / "out.fzo"


def test_the_preset_has_the_last_word_and_says_so(optns):
    path = optns("set ieos 01\nset idimension 3\nset ibugflg 08\n")
    c = load(path, ["ieos=02"])
    assert c.eos.ieos == 4 and c.hydro.idimension == 2 and c.hydro.itrobmode == 8
    assert c.settings["ieos"].origin == "ibugflg 08"
    assert sum("ibugflg 08 sets" in w for w in c.warnings) == 2  # ieos (from --set) and idimension


def test_a_preset_leaves_alone_what_it_does_not_impose(optns):
    c = load(optns("set ibugflg 20\nset icomode 01\nset tempfzout 0.128\n"))
    assert c.eos.ieos == 2 and c.ic.icomode == 1 and c.freezeout.tempfzout == 0.128
    assert c.warnings == ()
    assert [f.stage for f in c.preset.features] == ["ic", "freezeout"]


def test_input_reads_another_file_relative_to_the_first(optns):
    optns("#define bim20 6.68\nset nfull 4\n", "common/centrality.optns")
    main = optns("input common/centrality.optns\nset bmaxim bim20\n", "main.optns")
    c = load(main)
    assert c.run.nfull == 4 and c.collision.bmaxim == 6.68
    assert set(c.texts) == {str(main), str(main.parent / "common" / "centrality.optns")}


def test_fname_paths_are_relative_to_the_option_file(optns, tmp_path):
    (tmp_path / "ev").mkdir()
    (tmp_path / "ev" / "a b.ico").write_text("1\n")
    c = load(optns('fname ico "ev/a b.ico"\n', "sub/../run.optns"))
    assert c.ic.ico.resolve() == (tmp_path / "ev" / "a b.ico").resolve()


def test_write_fzouttable_needs_only_the_folder(optns, tmp_path):
    c = load(optns("fname fzout out.fzo\nwrite fzoutTable\n"))
    assert c.freezeout.fzout == tmp_path / "out.fzo" and c.freezeout.write_fzouttable


def test_skip_icotable_does_not_read_the_ico_file(optns):
    c = load(optns("fname ico missing.ico\nskip icotable\n"))
    assert c.ic.skip_icotable and c.ic.ico.name == "missing.ico"


def test_as_dict_is_json_and_the_replace_records_its_origin():
    c = defaults()
    data = json.loads(c.to_json())
    assert data["tempfzout"] == 0.135 and data["ico"] is None and list(data) == [k.field for k in TABLE]
    d = c.replace("drawn from the system", seed=42)
    assert d.run.seed == 42 and d.settings["seed"].origin == "drawn from the system" and c.run.seed == -1


def test_modeprint_lists_every_keyword_with_value_unit_and_origin():
    c = load(AUAU)
    text = c.modeprint()
    for k in TABLE:
        assert f" {k.name:<11} " in text
    line = next(s for s in text.splitlines() if " bmaxim " in s)
    assert "3.64" in line and "[fm]" in line and "auau.optns:17" in line and "= bim06" in line
    assert "ibugflg 20 (" in next(s for s in text.splitlines() if " ieos " in s)


def test_loads_reads_text_in_memory():
    c = loads("set nfull 2 set nfreeze 5", "mem.optns")
    assert c.nevent == 10 and c.source == "mem.optns"


def test_unicode_blanks_separate_words_and_quotes_have_no_escapes(optns, tmp_path):
    (tmp_path / "my\\tdir").mkdir()
    (tmp_path / "my\\tdir" / "ev.ico").write_text("1\n")
    c = load(optns('set nfull 3\u3000set nfreeze 4\u00a0set dtau\u20020.1\nfname ico "my\\tdir/ev.ico"\n'))
    assert (c.run.nfull, c.run.nfreeze, c.hydro.dtau) == (3, 4, 0.1)
    assert c.ic.ico == tmp_path / "my\\tdir" / "ev.ico"


def test_old_mac_line_ends(optns):
    path = optns("set nfull 2\rset nfreeze 3\r")
    c = load(path)
    assert c.nevent == 6 and str(c.settings["nfreeze"].where) == f"{path}:2:13"


def test_a_lattice_too_coarse_for_hxy_is_warned_with_the_sites_it_needs():
    """One SPH particle per site: below hxy = 3 spacings the flow response comes out low (docs/validation/flow.md)."""
    assert not any("lattice spacings" in w for w in load(AUAU).warnings)  # 50 x 50 on 16 fm, hxy 1: 3.1
    coarse = load(AUAU, ["nxico=25", "nyico=25"])
    (w,) = [w for w in coarse.warnings if "lattice spacings" in w]
    assert w.startswith("<--set nyico=25>:1:") and "hxy 1 fm is 1.56 lattice spacings (0.64 fm)" in w
    assert "at least 48 x 48 sites" in w
    # a larger hxy on the same lattice is resolved; an axis of one site is not a lattice and is left out
    assert not any("lattice spacings" in w for w in load(AUAU, ["nxico=25", "nyico=25", "hxy=2"]).warnings)
    (w,) = [w for w in load(AUAU, ["nxico=25", "nyico=1"]).warnings if "lattice spacings" in w]
    assert "(0.64 fm)" in w and "at least 48 sites (nxico, nyico)" in w


def test_a_trento_grid_is_not_judged_by_nxico():
    """icomode 04 reads its lattice from the TRENTo file (gridstep): the option file's nxico, nyico say nothing of it
    (the IC stage warns with the file's own spacing)."""
    assert not any("lattice spacings" in w for w in
                   load(AUAU, ["icomode=04", "nxico=25", "nyico=25", "hxy=0.3", "gridstep=0.1"]).warnings)


def test_zeta_over_s_with_a_conformal_eos_is_warned():
    """The massless pion gas has c_s^2 = 1/3: its bulk pressure cannot relax (tau_Pi = 1e10 fm), so a zeta/s there
    only freezes Pi at its start; the option file is told so, at the statement."""
    base = ["ibugflg=00", "iviscosity=03", "idimension=2", "nzico=1", "ieos=04"]
    (w,) = [w for w in load(AUAU, [*base, "zetaskind=01", "zetas=0.05"]).warnings if "conformal" in w]
    assert "tau_Pi is then 1e10 fm" in w and "<--set" in w
    assert not any("conformal" in w for w in load(AUAU, base).warnings)
    assert not any("conformal" in w for w in load(AUAU, [*base[:4], "zetaskind=01", "zetas=0.05"]).warnings)
