"""Reading option files (aread()): the statements of an option file and of the files it ``input``s, and the
``--set KEY=VALUE`` overrides, as :class:`Setting` values; :mod:`.config` turns them into a :class:`.config.Config`.

Every value remembers where it came from (:class:`Setting`), so that an error or modeprint() can point at the line.
"""

from __future__ import annotations

import dataclasses
import difflib
import os
import re
from dataclasses import dataclass
from pathlib import Path

from ..errors import OptionsError, Position
from . import keywords as kw
from .grammar import Statement, Token, parse_text, split_lines
from .keywords import BadValue, Keyword, Kind

_NAME_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_RESERVED = (*kw.STATEMENTS, "on", "off")  # words a macro may not be called
_ARITY = {"set": 2, "switch": 2, "fname": 2, "#define": 2, "read": 1, "write": 1, "skip": 1, "input": 1}
_SYNOPSIS = {"set": "set KEY VALUE", "switch": "switch KEY on|off", "fname": "fname KEY PATH",
             "#define": "#define NAME VALUE", "read": "read WORD", "write": "write WORD", "skip": "skip WORD",
             "input": "input PATH"}


@dataclass(frozen=True)
class Setting:
    """A resolved value and its provenance: ``origin`` is ``default``, ``file``, ``--set`` or ``ibugflg NN``;
    ``where`` the statement that set it (None for defaults); ``text`` the value as written."""

    value: object
    origin: str
    where: Position | None = None
    text: str | None = None
    seq: int = 0  # order in which the statements were read (defaults 0); the later, the larger


# --------------------------------------------------------------------------------------------------------------
# Reading option files


class _Reader:
    """Collects the settings, macros and texts of an option file and the files it inputs."""

    def __init__(self) -> None:
        self.settings: dict[str, Setting] = {}
        self.macros: dict[str, tuple[str, Position]] = {}
        self.texts: dict[str, str] = {}
        self.warnings: list[str] = []
        self.read: dict[str, Position] = {}  # real path of each file read -> where it was first read
        self.seq = 0

    def next_seq(self) -> int:
        self.seq += 1
        return self.seq

    # -- files --
    def read_file(self, path: Path, display: str, included_from: Position | None = None,
                  stack: tuple[str, ...] = ()) -> None:
        where = included_from or Position(display, 1, 1)
        key = os.path.realpath(path)
        if key in stack:
            raise OptionsError(where, f"'{display}' includes itself (through input statements)",
                               "each option file to be input at most once along a chain")
        if key in self.read:
            raise OptionsError(where, f"'{display}' is input a second time (first at {self.read[key]})",
                               "each option file input once", "remove one of the input statements")
        self.read[key] = where
        data = _read_bytes(path, display, where)
        text = _decode(data, display)
        statements = parse_text(text, display)
        if not statements and included_from is None:
            raise OptionsError(Position(display, 1, 1), "the option file is empty (no statements)",
                               "statements such as 'set tempfzout 0.135'", "see optns/auau.optns for an example")
        self.texts[display] = text
        for st in statements:
            self.statement(st, display, path.parent, (*stack, key))

    def text(self, text: str, display: str, base: Path) -> None:
        self.texts[display] = text
        for st in parse_text(text, display):
            self.statement(st, display, base, ())

    # -- statements --
    def statement(self, st: Statement, file: str, base: Path, stack: tuple[str, ...]) -> None:
        verb = st.verb
        for tok in (st.head, *st.args):
            if tok.unterminated:
                raise OptionsError(tok.at(file), f"unterminated quote in {tok.text!r}",
                                   f"a closing {tok.text[0]} on the same line")
        if verb is None:
            raise _unknown_statement(st.head, file)
        arity = _ARITY[verb]
        if len(st.args) > arity:
            extra = st.args[arity]
            shown = " ".join([verb] + [t.text for t in st.args[:arity]])
            raise OptionsError(extra.at(file), f"unexpected '{extra.text}' after '{shown}'",
                               "a new statement (set, switch, fname, ...) or a comment starting with '!'")
        if verb == "#define":
            self.define(st, file)
        elif verb == "input":
            if not st.args:
                raise _missing(st, file, "missing file name after 'input'", "input PATH")
            tok = st.args[0]
            path = kw.Keyword("input", "input", Kind.PATH, None, "run", "").convert(tok.text, base)
            assert isinstance(path, Path)
            self.read_file(path, os.path.normpath(path), tok.at(file), stack)
        elif verb in ("read", "write", "skip"):
            self.flag(st, file)
        else:
            self.assign(st, file, base)

    def define(self, st: Statement, file: str) -> None:
        if not st.args:
            raise _missing(st, file, "missing macro name after '#define'", "#define NAME VALUE")
        name = st.args[0]
        if name.quoted or not _NAME_RE.match(name.text):
            raise OptionsError(name.at(file), f"{_shown(name)} is not a macro name",
                               "a letter or '_' followed by letters, digits or '_', without quotes")
        if name.text in _RESERVED:
            raise OptionsError(name.at(file), f"'{name.text}' is a word of the option language, not a macro name",
                               "a name other than " + ", ".join(_RESERVED))
        if len(st.args) < 2:
            raise _missing(st, file, f"missing value for macro '{name.text}'", "#define NAME VALUE")
        if name.text in self.macros:
            first = self.macros[name.text][1]
            raise OptionsError(name.at(file), f"macro '{name.text}' defined twice (first at {first})",
                               "each macro defined once", f"rename one, or remove the line at {first}")
        self.macros[name.text] = (self.expand(st.args[1]), name.at(file))

    def flag(self, st: Statement, file: str) -> None:
        verb = st.verb
        assert verb is not None
        if not st.args:
            words = ", ".join(f"'{verb} {n}'" for n in kw.BY_STATEMENT[verb])
            raise _missing(st, file, f"missing word after '{verb}'", words)
        tok = st.args[0]
        k = None if tok.quoted else kw.lookup(verb, tok.text)
        if k is None:
            raise _unknown_keyword(verb, tok, file)
        self.put(k, Setting(True, "file", st.head.at(file), f"{verb} {tok.text}", self.next_seq()), file)

    def assign(self, st: Statement, file: str, base: Path) -> None:
        verb = st.verb
        assert verb is not None
        if not st.args:
            raise _missing(st, file, f"missing keyword after '{verb}'", _SYNOPSIS[verb])
        name = st.args[0]
        k = None if name.quoted else kw.lookup(verb, name.text)
        if k is None:
            raise _unknown_keyword(verb, name, file)
        if len(st.args) < 2:
            raise _missing(st, file, f"missing value for '{verb} {k.name}'", k.expected)
        tok = st.args[1]
        value = self.convert(k, tok, file, base)
        self.put(k, Setting(value, "file", tok.at(file), tok.text, self.next_seq()), file)

    def put(self, k: Keyword, setting: Setting, file: str) -> None:
        old = self.settings.get(k.field)
        if old is not None and old.where is not None:
            self.warnings.append(f"{setting.where}: '{k.name}' given again; the value at {old.where} is replaced")
        self.settings[k.field] = setting

    # -- values --
    def expand(self, tok: Token) -> str:
        """A value token with a macro replaced by its value (quoted words are never macros)."""
        if not tok.quoted and tok.text in self.macros:
            return self.macros[tok.text][0]
        return tok.text

    def convert(self, k: Keyword, tok: Token, file: str, base: Path) -> object:
        text = self.expand(tok)
        try:
            return k.convert(text, base)
        except BadValue as exc:
            if not tok.quoted and text == tok.text and k.kind in (Kind.INT, Kind.FLOAT, Kind.CODE) \
                    and _NAME_RE.match(text) and text.lower() not in ("nan", "inf", "infinity"):
                close = difflib.get_close_matches(text, list(self.macros), n=1)
                hint = f"did you mean '{close[0]}'?" if close else f"define it first: '#define {text} VALUE'"
                raise OptionsError(tok.at(file), f"undefined macro '{text}' (value of '{k.name}')",
                                   k.expected, hint) from None
            problem = exc.problem
            if text != tok.text:
                problem += f" (macro '{tok.text}' defined at {self.macros[tok.text][1]})"
            raise OptionsError(tok.at(file), problem, exc.expected) from None


MAX_OPTION_FILE = 16 * 2**20
"""An option file larger than this (16 MiB) is refused: it is not a hand-written option file."""


def file_kind(path: Path) -> str:
    """'file', 'folder', 'missing', 'special' (a device, a pipe, ...) or the system's reason it cannot be told."""
    try:
        if path.is_dir():
            return "folder"
        if path.is_file():
            return "file"
        return "special" if path.exists() else "missing"
    except OSError as exc:
        return exc.strerror or str(exc)


def _read_bytes(path: Path, display: str, where: Position) -> bytes:
    kind = file_kind(path)
    if kind == "folder":
        raise OptionsError(where, f"'{display}' is a folder, not an option file", "a file such as auau.optns")
    if kind == "missing":
        raise OptionsError(where, f"cannot read '{display}': no such file", "an existing option file",
                           _nearby_file(path))
    if kind == "special":
        raise OptionsError(where, f"'{display}' is not a regular file (a device or a pipe)", "an option file")
    if kind != "file":
        raise OptionsError(where, f"cannot read '{display}': {kind}", "a readable option file")
    try:
        with path.open("rb") as handle:
            data = handle.read(MAX_OPTION_FILE + 1)
    except OSError as exc:
        raise OptionsError(where, f"cannot read '{display}': {exc.strerror or exc}", "a readable option file") from None
    if len(data) > MAX_OPTION_FILE:
        raise OptionsError(where, f"'{display}' is larger than {MAX_OPTION_FILE // 2**20} MiB",
                           "a hand-written option file")
    return data


def _byte_position(data: bytes, pos: int) -> tuple[int, int]:
    """Line and column, in characters, of byte ``pos`` (after a byte-order mark, if any)."""
    text = data[:pos].decode("utf-8", errors="replace").removeprefix("\ufeff")
    lines = split_lines(text)
    return len(lines), len(lines[-1]) + 1


def _decode(data: bytes, display: str) -> str:
    if b"\0" in data:
        line, col = _byte_position(data, data.index(b"\0"))
        raise OptionsError(Position(display, line, col), "a NUL byte: this is a binary file, not an option file",
                           "a text file of statements such as 'set tempfzout 0.135'")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line, col = _byte_position(data, exc.start)
        raise OptionsError(Position(display, line, col), f"byte 0x{data[exc.start]:02x} is not UTF-8 text",
                           "a UTF-8 text file", "save the file as UTF-8") from None


def _nearby_file(path: Path) -> str:
    folder = path.parent
    if file_kind(folder) != "folder":
        return f"the folder '{folder}' does not exist either"
    names = [p.name for p in folder.iterdir()]
    close = difflib.get_close_matches(path.name, names, n=1, cutoff=0.75)
    return f"did you mean '{folder / close[0]}'?" if close and close[0] != path.name else ""


def _missing(st: Statement, file: str, problem: str, expected: str) -> OptionsError:
    """A statement that ends too early: the position is just after its last word."""
    last = st.args[-1] if st.args else st.head
    return OptionsError(Position(file, last.line, last.col + len(last.text)), problem, expected)


def _shown(tok: Token) -> str:
    return f'"{tok.text}"' if tok.quoted else f"'{tok.text}'"


def _unknown_statement(tok: Token, file: str) -> OptionsError:
    hint = ""
    if tok.quoted:
        hint = "statement words are written without quotes"
    else:
        for verb in ("set", "switch", "fname"):
            if tok.text in kw.BY_STATEMENT[verb]:
                hint = f"did you mean '{verb} {tok.text}'?"
                break
        else:
            close = difflib.get_close_matches(tok.text.lower(), kw.STATEMENTS, n=1, cutoff=0.5)
            if close:
                hint = f"did you mean '{close[0]}'?"
    return OptionsError(tok.at(file), f"unknown statement {_shown(tok)}",
                        "one of " + ", ".join(kw.STATEMENTS) + ", or a comment starting with '!'", hint)


def _unknown_keyword(verb: str, tok: Token, file: str) -> OptionsError:
    if tok.quoted:
        return OptionsError(tok.at(file), f"{_shown(tok)}: a keyword is written without quotes",
                            f"{_SYNOPSIS[verb]} with an unquoted KEY")
    elsewhere = [k for other in ("set", "switch", "fname", "read", "write", "skip") if other != verb
                 for k in [kw.lookup(other, tok.text)] if k is not None]
    if elsewhere:
        usages = " or ".join(f"'{k.usage}'" for k in elsewhere)
        return OptionsError(tok.at(file), f"'{tok.text}' is not a '{verb}' keyword", usages, f"write {usages}")
    names = list(kw.BY_STATEMENT[verb])
    close = difflib.get_close_matches(tok.text, names, n=1, cutoff=0.6)
    if not close:
        close = difflib.get_close_matches(tok.text.lower(), [n.lower() for n in names], n=1, cutoff=0.6)
        close = [n for n in names if n.lower() == close[0]] if close else []
    hint = f"did you mean '{close[0]}'?" if close else f"the keywords of '{verb}' are listed in docs/options.md"
    return OptionsError(tok.at(file), f"unknown keyword '{tok.text}' for '{verb}'", f"a keyword of '{verb}'", hint)


# --------------------------------------------------------------------------------------------------------------
# Command-line overrides


def _override(reader: _Reader, raw: str) -> None:
    """Apply one ``--set KEY=VALUE`` (paths relative to the working directory, macros allowed)."""
    file = f"<--set {raw}>"
    key, sep, value = raw.partition("=")
    key = key.strip()
    if not sep:
        raise OptionsError(Position(file, 1, 1), f"'{raw}' has no '='", "KEY=VALUE, e.g. tempfzout=0.140")
    k = kw.BY_FIELD.get(key)
    if k is None:
        close = difflib.get_close_matches(key, list(kw.BY_FIELD), n=1)
        raise OptionsError(Position(file, 1, 1), f"unknown keyword '{key}'", "a keyword of docs/options.md",
                           f"did you mean '{close[0]}'?" if close else "")
    tok = Token(value.strip(), 1, raw.index("=") + 2 + len(value) - len(value.lstrip()))
    if not tok.text:
        raise OptionsError(tok.at(file), f"missing value for '{key}'", k.expected)
    as_switch = dataclasses.replace(k, kind=Kind.SWITCH) if k.kind is Kind.FLAG else k
    val = reader.convert(as_switch, tok, file, Path.cwd())
    reader.settings[k.field] = Setting(val, "--set", tok.at(file), tok.text, reader.next_seq())
