"""grammar.py: statements, arguments and positions; the grammar accepts any text."""

from __future__ import annotations

import pytest

from spherio_cli.errors import OptionsError
from spherio_cli.options.grammar import parse_text


def words(text: str) -> list[tuple[str | None, list[str]]]:
    return [(st.verb, [t.text for t in st.args]) for st in parse_text(text)]


def test_several_statements_share_a_line():
    assert words("set laproj 79 set maproj 197\tswitch xell on") == [
        ("set", ["laproj", "79"]), ("set", ["maproj", "197"]), ("switch", ["xell", "on"])]


def test_arguments_do_not_run_past_the_line():
    assert words("set hxy\n1.0") == [("set", ["hxy"]), (None, [])]


def test_comments_and_blank_lines():
    text = "!! explanation\n\n   \t\nset dtau 0.1 ! tail\n!set dtau 0.2\nset het 1.0!no blank before the comment\n"
    assert words(text) == [("set", ["dtau", "0.1"]), ("set", ["het", "1.0"])]


def test_define_read_write_skip_input():
    text = "#define bim06 3.64\t#define bim10 4.73\nread fzoutTable\nwrite fzoutTable skip icotable\ninput x.optns"
    assert words(text) == [("#define", ["bim06", "3.64"]), ("#define", ["bim10", "4.73"]),
                           ("read", ["fzoutTable"]), ("write", ["fzoutTable"]), ("skip", ["icotable"]),
                           ("input", ["x.optns"])]


def test_statement_words_need_a_boundary():
    # 'settings' is not the statement 'set'; 'set!' is.
    assert words("settings 1") == [(None, []), (None, [])]
    assert words("set!comment") == [("set", [])]


def test_positions_are_one_based_and_count_a_tab_as_one_column():
    sts = parse_text("\n  set\thxy  1.0\r\n", "f.optns")
    (st,) = sts
    assert (st.head.line, st.head.col) == (2, 3)
    assert [(t.line, t.col) for t in st.args] == [(2, 7), (2, 12)]
    assert st.head.at("f.optns").__str__() == "f.optns:2:3"


def test_quoted_paths_keep_blanks_and_unterminated_quotes_are_marked():
    (st,) = parse_text('fname ico "my run/event 1.ico"')
    assert st.args[1].text == "my run/event 1.ico" and st.args[1].quoted
    (st,) = parse_text("fname ico 'oops")
    assert st.args[1].unterminated


def test_a_nul_byte_is_an_error_with_its_position():
    with pytest.raises(OptionsError) as info:
        parse_text("set hxy 1.0\nset \0", "b.optns")
    assert str(info.value).startswith("b.optns:2:5: a NUL byte")
