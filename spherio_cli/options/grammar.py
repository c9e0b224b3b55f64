"""The option-file grammar (aread() of SPheRIO, after NEXUS/EPOS): syntax only, with positions.

An option file is a sequence of statements::

    set KEY VALUE        switch KEY on|off      fname KEY PATH      #define NAME VALUE
    read WORD            write WORD             skip WORD           input PATH   (extension: include a file)

Several statements may share a line (``set laproj 79 set maproj 197``), but a statement's arguments stand on the
same line as its statement word, so that a missing value is reported where it is missing. ``!`` starts a comment
that runs to the end of the line (``!!`` is the manual's habit for explanations; ``!set ...`` comments a statement
out). Arguments are words without blanks, or quoted with ``"`` or ``'`` when a path holds blanks.

The grammar never rejects text: anything that is not a statement is returned as a stray word, and the meaning of
each statement (its keyword, arity and value) is checked by ``config.py``, which owns the error messages.
"""

from __future__ import annotations

from dataclasses import dataclass

import pyparsing as pp

from ..errors import OptionsError, Position
from .keywords import STATEMENTS

_BLANKS = " \t\r\f\v"


@dataclass(frozen=True)
class Token:
    """One word of an option file with its 1-based line and column; ``quoted`` when written in quotes."""

    text: str
    line: int
    col: int
    quoted: bool = False
    unterminated: bool = False

    def at(self, file: str) -> Position:
        return Position(file, self.line, self.col)


@dataclass(frozen=True)
class Statement:
    """A statement word (``set``, ..., or None for a stray word) and the words that follow it on its line."""

    verb: str | None
    head: Token
    args: tuple[Token, ...]


def _build() -> pp.ParserElement:
    """The grammar of one line. Whitespace is blanks only: a statement does not run past its line."""
    old = pp.ParserElement.DEFAULT_WHITE_CHARS
    pp.ParserElement.set_default_whitespace_chars(_BLANKS)
    try:
        not_blank = f"[^{_BLANKS}!]"
        verb = pp.Regex("(" + "|".join(STATEMENTS) + f")(?=[{_BLANKS}!]|$)")("verb")
        quoted = pp.QuotedString('"', esc_char="\\") | pp.QuotedString("'", esc_char="\\")
        quoted.set_parse_action(lambda s, loc, t: Token(t[0], 0, loc + 1, quoted=True))
        unterminated = pp.Regex(r"[\"'].*")
        unterminated.set_parse_action(lambda s, loc, t: Token(t[0], 0, loc + 1, unterminated=True))
        bare = pp.Regex(f"(?![\"']){not_blank}+")
        bare.set_parse_action(lambda s, loc, t: Token(t[0], 0, loc + 1))
        word = quoted | unterminated | bare
        verb_token = verb.copy().set_parse_action(lambda s, loc, t: Token(t[0], 0, loc + 1))
        statement = pp.Group(verb_token("head") + pp.Group(pp.ZeroOrMore(~verb + word))("args"))
        stray = pp.Group(word("stray"))
        comment = pp.Regex(r"!.*").suppress()
        return pp.ZeroOrMore(statement | stray) + pp.Optional(comment)
    finally:
        pp.ParserElement.set_default_whitespace_chars(old)


_LINE = _build().parse_with_tabs()


def parse_text(text: str, file: str = "<string>") -> list[Statement]:
    """Split option-file text into statements with positions. Raises :class:`OptionsError` only for text that
    cannot be an option file at all (a NUL byte)."""
    statements: list[Statement] = []
    for number, raw in enumerate(text.split("\n"), start=1):
        line = raw.rstrip("\r")
        if "\0" in line:
            col = line.index("\0") + 1
            raise OptionsError(Position(file, number, col), "a NUL byte: this is a binary file, not an option file",
                               "a text file of statements such as 'set tempfzout 0.135'")
        if not line.strip(_BLANKS):
            continue
        try:
            groups = _LINE.parse_string(line, parse_all=True)
        except pp.ParseBaseException as exc:  # the grammar accepts every line; this guards against a bug
            raise OptionsError(Position(file, number, exc.loc + 1), f"cannot read this line ({exc.msg})",
                               "statements such as 'set KEY VALUE'") from None
        for group in groups:
            if "stray" in group:
                tok = _on_line(group["stray"], number)
                statements.append(Statement(None, tok, ()))
            else:
                head = _on_line(group["head"], number)
                args = tuple(_on_line(t, number) for t in group["args"])
                statements.append(Statement(head.text, head, args))
    return statements


def _on_line(tok: Token, number: int) -> Token:
    return Token(tok.text, number, tok.col, tok.quoted, tok.unterminated)
