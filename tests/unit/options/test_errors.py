"""Every user mistake is an OptionsError whose message is FILE:LINE:COL: what is wrong; expected ... (hint)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from spherio_cli.errors import OptionsError
from spherio_cli.options import load


def error(path: Path, overrides=()) -> str:
    with pytest.raises(OptionsError) as info:
        load(path, overrides)
    return str(info.value)


@pytest.mark.parametrize(("text", "where", "needles"), [
    # unknown keyword, with a suggestion
    ("set tempfzot 0.135", "1:5", ["unknown keyword 'tempfzot' for 'set'", "did you mean 'tempfzout'?"]),
    ("set TempFzout 0.135", "1:5", ["did you mean 'tempfzout'?"]),
    ("switch emcontinu on", "1:8", ["did you mean 'emcontinua'?"]),
    ("read fzouttable", "1:6", ["did you mean 'fzoutTable'?"]),
    # a keyword under the wrong statement
    ("set xell on", "1:5", ["'xell' is not a 'set' keyword", "switch xell on|off"]),
    ("switch ieos 02", "1:8", ["'ieos' is not a 'switch' keyword", "set ieos VALUE"]),
    # unknown statement
    ("sett tempfzout 0.135", "1:1", ["unknown statement 'sett'", "did you mean 'set'?"]),
    ("tempfzout 0.135", "1:1", ["unknown statement 'tempfzout'", "did you mean 'set tempfzout'?"]),
    ("set hxy 1.0\n  #if x", "2:3", ["unknown statement '#if'"]),
    # missing value or keyword
    ("set hxy", "1:8", ["missing value for 'set hxy'; expected a number > 0 [fm]"]),
    ("set hxy\n1.0", "1:8", ["missing value for 'set hxy'"]),
    ("set", "1:4", ["missing keyword after 'set'", "expected set KEY VALUE"]),
    ("switch xell", "1:12", ["missing value for 'switch xell'", "expected on or off"]),
    ("read", "1:5", ["missing word after 'read'", "'read fzoutTable'"]),
    ("#define bim06", "1:14", ["missing value for macro 'bim06'"]),
    # extra words
    ("set hxy 1.0 2.0", "1:13", ["unexpected '2.0' after 'set hxy 1.0'", "a comment starting with '!'"]),
    ("skip icotable now", "1:15", ["unexpected 'now'"]),
    # wrong type, out of range
    ("set nxico 2.5", "1:11", ["'2.5' is not an integer (value of 'nxico')", "expected an integer in [1, 4096]"]),
    ("set dtau fast", "1:10", ["undefined macro 'fast'", "expected a number > 0 [fm/c]"]),
    ("set dtau 0.1.2", "1:10", ["'0.1.2' is not a number"]),
    ("set dtau -0.1", "1:10", ["dtau = -0.1 is out of range", "expected a number > 0"]),
    ("set ecms 1e400", "1:10", ["overflows"]),
    ("set ieos 05", "1:10", ["ieos 05 is not a mode of 'ieos'", "one of 00, 01, 02, 03, 04, 07, 08, 99"]),
    ("set ieos 2.0", "1:10", ["is not a mode number"]),
    # switch with a word other than on/off
    ("switch xell yes", "1:13", ["switch 'xell' takes on or off, not 'yes'"]),
    ("switch xell ON", "1:13", ["takes on or off, not 'ON'"]),
    # macros: undefined, defined twice, bad name, bad value
    ("#define bim06 3.64\nset bmaxim bim07", "2:12", ["undefined macro 'bim07'", "did you mean 'bim06'?"]),
    ("set bmaxim bim06\n#define bim06 3.64", "1:12", ["undefined macro 'bim06'"]),
    ("#define bim06 3.64\n#define bim06 3.70", "2:9", ["macro 'bim06' defined twice (first at", ":1:9)"]),
    ("#define 6bim 3.64", "1:9", ["'6bim' is not a macro name"]),
    ("#define b x\nset bmaxim b", "2:12", ["'x' is not a number", "macro 'b' defined at"]),
    # quotes
    ("fname ico 'a.ico", "1:11", ["unterminated quote", "a closing '"]),
    # presets and cross-field rules
    ("set ibugflg 03", "1:13", ["ibugflg 03 is reserved"]),
    ("set bminim 5 set bmaxim 3", "1:25", ["bminim 5 is larger than bmaxim 3"]),
    ("set xminico 8", "1:13", ["xminico 8 is not below xmaxico 8"]),
    ("set laproj 100 set maproj 90", "1:27", ["more protons (laproj 100) than nucleons (maproj 90)"]),
    ("set tempfinal 0.140", "1:15", ["tempfinal 0.14 GeV is not below tempfzout 0.135 GeV"]),
    ("set tempqmout 0.120", "1:15", ["tempqmout 0.12 GeV is below tempfzout", "switch quimfz off"]),
    ("read fzoutTable", "1:1", ["'read fzoutTable' needs the file name", "fname fzout FILE"]),
    ("fname fzout a.fzo\nread fzoutTable\nwrite fzoutTable", "3:1", ["both 'read fzoutTable' and"]),
    # missing fname files
    ("fname ico nothere.ico", "1:11", ["nothere.ico' does not exist", "an existing file"]),
    ("fname fzout gone.fzo read fzoutTable", "1:13", ["does not exist"]),
    ("fname fzout nofolder/x.fzo write fzoutTable", "1:13", ["the folder of", "does not exist"]),
    ("fname ico .", "1:11", ["is a folder"]),
    # found by trying to break the reader
    ("set nfull 1" + "0" * 5000, "1:11", ["is not an integer"]),
    ("set laproj 1" + "0" * 400, "1:12", ["is not an integer"]),
    ("set nfull 1" + "0" * 12, "1:11", ["out of range", "[1, 1000000000]"]),
    ("set nfull ３", "1:11", ["'３' is not an integer"]),
    ("set ecms １.５", "1:10", ["is not a number"]),
    ("set ieos -0", "1:10", ["is not a mode number"]),
    ("set ieos 0002", "1:10", ["is not a mode number"]),
    ("set xminico 1e-400", "1:13", ["underflows"]),
    ("set ecms nan", "1:10", ["'nan' is not a finite number"]),
    ("set ecms -Infinity", "1:10", ["is not a finite number"]),
    ('set nfull 2  "junk"', "1:14", ["unexpected 'junk' after 'set nfull 2'"]),
    ('#define a 1\nset nfull "a"', "2:11", ["'a' is not an integer"]),
    ('set "nfull" 3', "1:5", ['"nfull": a keyword is written without quotes']),
    ('"set" nfull 3', "1:1", ['unknown statement "set"', "without quotes"]),
    ('"abc', "1:1", ["unterminated quote"]),
    ("#define on off\nswitch freezeout on", "1:9", ["'on' is a word of the option language"]),
    ("#define set 3", "1:9", ["'set' is a word of the option language"]),
    ('#define "q" 3', "1:9", ['"q" is not a macro name']),
    ("SET nfull 3", "1:1", ["did you mean 'set'?"]),
    ("skip fzoutTable", "1:6", ["'read fzoutTable' or 'write fzoutTable'"]),
    ("set nfull 2\rset nfreeze x", "2:13", ["undefined macro 'x'"]),
    ("set nfull 3\u3000set nfreeze 0", "1:25", ["nfreeze = 0 is out of range"]),
    ("set nfull 1\n\ufeffset nfreeze 0", "2:14", ["nfreeze = 0 is out of range"]),  # a BOM inside is a blank
    ("set ibugflg 04", "1:13", ["expected one of 00, 01, 02, 08,"]),  # the reserved 03, 07 are not offered
    ("fname ico /dev/null", "1:11", ["not a regular file"]),
    ("fname ico ~nosuchuser-spherio/a.ico", "1:11", ["cannot expand '~nosuchuser-spherio'"]),
    ("fname ico " + "a" * 300 + ".ico", "1:11", ["cannot use", "File name too long"]),
    ("input " + "a" * 300 + ".optns", "1:7", ["cannot read", "File name too long"]),
])
def test_mistakes_in_an_option_file(optns, text, where, needles):
    path = optns(text + "\n")
    message = error(path)
    assert message.startswith(f"{path}:{where}: "), message
    assert "; expected " in message
    for needle in needles:
        assert needle in message, (needle, message)


def test_a_suggestion_for_a_misspelt_file(optns, tmp_path):
    (tmp_path / "auau-event1.ico").write_text("1\n")
    message = error(optns("fname ico auau-evnt1.ico\n"))
    assert "did you mean" in message and "auau-event1.ico" in message


@pytest.mark.parametrize(("content", "needle", "where"), [
    (b"", "the option file is empty", "1:1"),
    (b"!! only comments\n\n! set hxy 1\n", "the option file is empty", "1:1"),
    (b"set hxy 1.0\n\x00\x01\x02binary", "a NUL byte", "2:1"),
    (b"set hxy 1.0 ! S\xe3o Paulo\n", "byte 0xe3 is not UTF-8", "1:16"),
    (b"!\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xff\n", "byte 0xff is not UTF-8", "1:6"),  # columns count characters
    (b"\xef\xbb\xbfset nfull 3 \x00", "a NUL byte", "1:13"),  # after a byte-order mark
])
def test_files_that_are_not_option_files(tmp_path, content, needle, where):
    path = tmp_path / "bad.optns"
    path.write_bytes(content)
    message = error(path)
    assert message.startswith(f"{path}:{where}: ") and needle in message and "; expected " in message


def test_an_option_file_that_is_a_folder_missing_or_unreadable(tmp_path):
    assert "is a folder, not an option file" in error(tmp_path)
    assert "no such file" in error(tmp_path / "nothere.optns")
    link = tmp_path / "dangling.optns"
    os.symlink(tmp_path / "gone", link)
    assert error(link).startswith(f"{link}:1:1: cannot read")


def test_special_files_are_refused_without_reading_them(tmp_path):
    fifo = tmp_path / "pipe.optns"
    os.mkfifo(fifo)
    assert error(fifo).startswith(f"{fifo}:1:1: '{fifo}' is not a regular file")
    assert "not a regular file" in error(Path("/dev/zero"))


def test_cross_field_errors_blame_the_statement_read_last(optns):
    optns("\n" * 9 + "set bmaxim 3\n", "inc.optns")
    main = optns("input inc.optns\nset bminim 5\n", "main.optns")
    assert error(main).startswith(f"{main}:2:12: bminim 5 is larger than bmaxim 3")


def test_a_file_input_twice_is_an_error_at_the_second_input(optns):
    optns("#define m 5\n", "inc.optns")
    main = optns("input inc.optns\ninput inc.optns\n", "main.optns")
    inc = main.parent / "inc.optns"
    assert error(main).startswith(f"{main}:2:7: '{inc}' is input a second time (first at {main}:1:7)")


def test_a_byte_order_mark_and_crlf_are_fine(tmp_path):
    path = tmp_path / "win.optns"
    path.write_bytes(b"\xef\xbb\xbfset hxy 0.5\r\nset het 0.5\r\n")
    c = load(path)
    assert c.hydro.hxy == 0.5 and c.hydro.het == 0.5


def test_input_errors_point_at_the_included_file_or_the_statement(optns):
    inner = optns("set dtau x1\n", "inner.optns")
    outer = optns("set nfull 2\ninput inner.optns\n", "outer.optns")
    assert error(outer).startswith(f"{inner}:1:10: undefined macro 'x1'")
    outer = optns("input missing.optns\n", "outer.optns")
    assert error(outer).startswith(f"{outer}:1:7: cannot read")
    loop = optns("input loop.optns\n", "loop.optns")
    assert "includes itself" in error(loop)


@pytest.mark.parametrize(("override", "needle"), [
    ("tempfzout", "has no '='"),
    ("tempfzot=0.1", "did you mean 'tempfzout'?"),
    ("tempfzout=abc", "undefined macro 'abc'"),
    ("tempfzout=", "missing value for 'tempfzout'"),
    ("xell=maybe", "takes on or off"),
    ("ieos=06", "not a mode"),
])
def test_mistakes_in_command_line_overrides(optns, override, needle):
    message = error(optns("set nfull 1\n"), [override])
    assert message.startswith(f"<--set {override}>:1:") and needle in message, message
