"""Property: any text either parses into a Config or raises OptionsError, never another exception."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from spherio_cli.errors import OptionsError
from spherio_cli.options import keywords as kw
from spherio_cli.options import load, loads
from spherio_cli.options.grammar import split_lines

WORDS = [*kw.STATEMENTS, *(k.name for k in kw.TABLE), "on", "off", "yes", "bim06", "bim10", "0", "00", "02", "99",
         "3.64", "-8", "1e-3", "1.0d0", "1e999", "nan", "0.135", "x.ico", '"a b"', "'q", "!", "!!", "=", "\t", "\0"]
SOUP = st.lists(st.one_of(st.sampled_from(WORDS), st.sampled_from([" ", "  ", "\n", "\r\n", "\t"]),
                          st.text(max_size=4)), max_size=40).map(" ".join)
TEXT = st.one_of(SOUP, st.text(max_size=200))

FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def parses_or_user_error(call, file: str, text: str | None = None) -> None:
    """Run ``call``; an OptionsError must name ``file`` (or an override) at a line and column inside ``text``."""
    try:
        config = call()
    except OptionsError as exc:
        message = str(exc)
        assert "; expected " in message
        where = exc.where
        assert where.file in (file, "<defaults>") or where.file.startswith("<--set"), message
        if text is not None and where.file == file:
            lines = split_lines(text)
            assert 1 <= where.line <= len(lines), message
            assert 1 <= where.col <= len(lines[where.line - 1]) + 1, message
    else:
        assert config.nevent >= 1


@FUZZ
@given(TEXT)
def test_random_text(text):
    with tempfile.TemporaryDirectory() as base:
        parses_or_user_error(lambda: loads(text, "fuzz.optns", base), "fuzz.optns", text)


@FUZZ
@given(st.binary(max_size=200) | SOUP.map(lambda s: s.encode("utf-8", "surrogatepass")))
def test_random_files(data):
    with tempfile.TemporaryDirectory() as base:
        path = Path(base) / "fuzz.optns"
        path.write_bytes(data)
        parses_or_user_error(lambda: load(path), str(path))


@FUZZ
@given(st.lists(st.text(max_size=30), max_size=4))
def test_random_overrides(overrides):
    parses_or_user_error(lambda: loads("set nfull 1", "o.optns", ".", overrides), "o.optns")
