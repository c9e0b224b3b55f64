"""The option-file grammar (aread() of SPheRIO, after NEXUS/EPOS): syntax only, with positions.

An option file is a sequence of statements::

    set KEY VALUE        switch KEY on|off      fname KEY PATH      #define NAME VALUE
    read WORD            write WORD             skip WORD           input PATH   (extension: include a file)

Several statements may share a line (``set laproj 79 set maproj 197``), but a statement's arguments stand on the
same line as its statement word, so that a missing value is reported where it is missing. ``!`` starts a comment
that runs to the end of the line (``!!`` is the manual's habit for explanations; ``!set ...`` comments a statement
out). Arguments are words without blanks, or quoted with ``"`` or ``'`` when a path holds blanks (no
escapes: a backslash inside quotes is a backslash).

The grammar never rejects text: anything that is not a statement is returned as a stray word, and the meaning of
each statement (its keyword, arity and value) is checked by ``config.py``, which owns the error messages.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import pyparsing as pp

from ..errors import OptionsError, Position
from .keywords import STATEMENTS

# Blanks separate words: every Unicode white space but the line ends (\n, \r), which end statements, and the
# zero-width no-break space U+FEFF (a byte-order mark left inside a file by concatenation).
_BLANKS = "".join(c for c in map(chr, range(0x3001)) if c.isspace() and c not in "\n\r") + "\ufeff"
_BLANK_CLASS = "".join(re.escape(c) for c in _BLANKS)
_LINE_END = re.compile(r"\r\n|\r|\n")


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

    def token(**flags: bool):
        def action(text: str, loc: int, toks: pp.ParseResults) -> Token:
            while text[loc] in _BLANKS:  # some elements report the location before the blanks they skip
                loc += 1
            return Token(toks[0], 0, loc + 1, **flags)

        return action

    old = pp.ParserElement.DEFAULT_WHITE_CHARS
    pp.ParserElement.set_default_whitespace_chars(_BLANKS)
    try:
        verb = pp.Regex("(" + "|".join(map(re.escape, STATEMENTS)) + f")(?=[{_BLANK_CLASS}!]|$)")
        # No escapes: a backslash is a backslash (Windows-style paths stay as written).
        quoted = (pp.QuotedString('"', convert_whitespace_escapes=False)
                  | pp.QuotedString("'", convert_whitespace_escapes=False))
        quoted.set_parse_action(token(quoted=True))
        unterminated = pp.Regex(r"[\"'].*").set_parse_action(token(unterminated=True))
        bare = pp.Regex(f"(?![\"'])[^{_BLANK_CLASS}!]+").set_parse_action(token())
        word = quoted | unterminated | bare
        head = verb.copy().set_parse_action(token())
        define = pp.Regex("#define" + f"(?=[{_BLANK_CLASS}!]|$)").set_parse_action(token())
        # '#define set 3' is a (bad) macro name, not a 'set' statement: the name may be any word.
        statement = (pp.Group(define("head") + pp.Group(pp.Optional(word) + pp.ZeroOrMore(~verb + word))("args"))
                     | pp.Group(head("head") + pp.Group(pp.ZeroOrMore(~verb + word))("args")))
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
    for number, line in enumerate(split_lines(text), start=1):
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


def split_lines(text: str) -> list[str]:
    """Lines as spherio counts them: ended by \\n, \\r\\n or a lone \\r (old Mac files)."""
    return _LINE_END.split(text)


def _on_line(tok: Token, number: int) -> Token:
    return Token(tok.text, number, tok.col, tok.quoted, tok.unterminated)
