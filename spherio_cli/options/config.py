"""From option-file statements to a frozen, validated configuration (aread(), settempsph(), modeprint()).

Order of precedence, lowest first: the keyword table's defaults, the option file (and the files it ``input``s;
a keyword set twice keeps the later value, with a warning), ``--set KEY=VALUE`` on the command line, and last the
preset of ``ibugflg`` (the manual's rule: ibugflg has the highest priority).

Every value remembers where it came from (:class:`Setting`), so that an error or modeprint() can point at the line.
Reading the files is in :mod:`.reader`; the preset and the cross-field rules are in :mod:`.validation`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any, cast

from ..version import __version__
from . import keywords as kw
from .keywords import BLOCKS, TABLE
from .presets import PRESETS, Preset
from .reader import Setting, _override, _Reader
from .validation import _apply_preset, _validate

_RECORDERS: list[set[str]] = []
"""The open :func:`recording` sets: every keyword field read from a configuration block goes into each."""


class _Recorded:
    """Base of the block classes: while :func:`recording` is open, reading a keyword's field is recorded."""

    __slots__ = ()

    def __getattribute__(self, name: str) -> Any:
        if _RECORDERS and name in type(self).__dataclass_fields__:  # type: ignore[attr-defined]
            for reads in _RECORDERS:
                reads.add(name)
        return object.__getattribute__(self, name)


@contextlib.contextmanager
def recording() -> Iterator[set[str]]:
    """The keyword fields (``Keyword.field``) that code reads from any Config's blocks (``config.hydro.dtau``) or
    with ``Config.value`` while the context is open, in this process: the audit that every keyword acts
    (tests/integration/test_every_option_acts.py)."""
    reads: set[str] = set()
    _RECORDERS.append(reads)
    try:
        yield reads
    finally:
        _RECORDERS.remove(reads)


def _block_class(block: str) -> type:
    fields = [(k.field, Any) for k in TABLE if k.block == block]
    name = "".join(part.capitalize() for part in block.split("_")) + "Options"
    cls = dataclasses.make_dataclass(name, fields, frozen=True, bases=(_Recorded,))
    cls.__doc__ = f"{BLOCKS[block]}: the keywords of this block (see spherio_cli.options.keywords)."
    cls.__module__ = __name__
    return cls


BLOCK_CLASSES: Mapping[str, type] = MappingProxyType({b: _block_class(b) for b in BLOCKS})


@dataclass(frozen=True)
class Config:
    """The resolved configuration of a run: one frozen dataclass per block of the manual.

    ``config.hydro.dtau``, ``config.freezeout.tempfzout``, ``config.run.nfreeze``, ... hold the values;
    ``settings`` says where each came from; ``texts`` holds the option file and its inputs as read (provenance).
    """

    source: str
    run: Any
    collision: Any
    ic: Any
    eos: Any
    hydro: Any
    freezeout: Any
    emission: Any
    hbt: Any
    settings: Mapping[str, Setting]
    macros: Mapping[str, str]
    texts: Mapping[str, str]
    warnings: tuple[str, ...] = ()

    @property
    def preset(self) -> Preset:
        """The ibugflg preset in force."""
        return PRESETS[self.run.ibugflg]

    @property
    def nevent(self) -> int:
        """nevent = nfull x nfreeze, the number of Monte Carlo events of the run (aamain)."""
        return int(self.run.nfull) * int(self.run.nfreeze)

    def value(self, field: str) -> Any:
        """The value of keyword ``field`` (of the keyword's type: int, float, bool, str, Path)."""
        for reads in _RECORDERS:
            reads.add(field)
        return self.settings[field].value

    def as_dict(self) -> dict[str, object]:
        """Every keyword's value, JSON-ready (paths as strings), in the order of the keyword table."""
        out: dict[str, object] = {}
        for k in TABLE:
            v = self.settings[k.field].value
            out[k.field] = str(v) if isinstance(v, Path) else v
        return out

    def to_json(self) -> str:
        return json.dumps(self.as_dict(), indent=1)

    def __reduce__(self) -> tuple[object, tuple[object, ...]]:
        """Pickled as the parts it is assembled from (the block classes are made at import; a worker process or a
        Dask worker rebuilds the same Config)."""
        return _assemble, (self.source, dict(self.settings), dict(self.macros), dict(self.texts), list(self.warnings))

    def replace(self, origin: str, **values: object) -> Config:
        """A copy with some values changed (e.g. the seed drawn at run time), recorded with ``origin``."""
        settings = dict(self.settings)
        for field, value in values.items():
            settings[field] = Setting(value, origin)
        return _assemble(self.source, settings, dict(self.macros), dict(self.texts), list(self.warnings))

    def option_file(self) -> str:
        """The resolved configuration as an option file (``spherio check --dump``): it runs to the same result.

        Every keyword at its de facto value, by block, each with where it came from as a comment. Numbers are
        written at full precision (the shortest text that reads back as the same double), paths as absolute paths,
        ``read``/``write``/``skip`` flags only where they are on. A path or user object that is not set is left out
        (its default). A seed of -1 (drawn at run time) stays -1; give a seed to get the same events. User modules
        (``userico``, ``usereos``, ``usertransport``) are looked for next to the option file that names them: keep
        the written file beside the original, or put the module on the Python path."""
        lines = [f"!! spherio {__version__}: the resolved options of {self.source} (spherio check --dump)",
                 "!! every keyword at its de facto value; '! from ...' says where it came from", ""]
        for block, title in BLOCKS.items():
            lines.append(f"!! [{block}] {title}")
            for k in TABLE:
                if k.block != block:
                    continue
                s = self.settings[k.field]
                value = s.value
                if value is None or (k.kind is kw.Kind.FLAG and not value):
                    continue
                if k.kind is kw.Kind.FLAG:
                    statement = f"{k.statement} {k.name}"
                elif k.kind is kw.Kind.FLOAT:
                    statement = f"{k.statement} {k.name} {float(cast(float, value))!r}"
                elif k.kind is kw.Kind.PATH:
                    statement = f"{k.statement} {k.name} {Path(cast(Path, value)).resolve()}"
                else:
                    statement = f"{k.statement} {k.name} {k.show(value)}"
                origin = s.origin if s.where is None else str(s.where) if s.origin == "file" else \
                    f"{s.origin} ({s.where})"
                lines.append(f"{statement:<40} ! from {origin}")
            lines.append("")
        return "\n".join(lines)

    def modeprint(self) -> str:
        """modeprint(): the de facto value of every parameter, by block, with its unit and origin."""
        lines = [f"option file: {self.source}",
                 f"ibugflg {kw.format_code(self.run.ibugflg)}: {self.preset.summary}",
                 f"nevent = nfull x nfreeze = {self.run.nfull} x {self.run.nfreeze} = {self.nevent}"]
        if self.macros:
            lines.append("macros: " + "  ".join(f"{n}={v}" for n, v in self.macros.items()))
        for block, title in BLOCKS.items():
            lines.append("")
            lines.append(f"[{block}] {title}")
            for k in TABLE:
                if k.block != block:
                    continue
                s = self.settings[k.field]
                origin = s.origin if s.where is None else str(s.where) if s.origin == "file" else \
                    f"{s.origin} ({s.where})"
                if s.text in self.macros:
                    origin += f" = {s.text}"
                unit = f"[{k.unit}]" if k.unit else ""
                lines.append(f"  {k.usage.split()[0]:<7} {k.name:<11} {k.show(s.value):<10} {unit:<8} {origin}")
        return "\n".join(lines)


# --------------------------------------------------------------------------------------------------------------
# Assembling and loading


def _assemble(source: str, settings: dict[str, Setting], macros: dict[str, str], texts: dict[str, str],
              warnings: list[str]) -> Config:
    blocks = {b: cls(**{k.field: settings[k.field].value for k in TABLE if k.block == b})
              for b, cls in BLOCK_CLASSES.items()}
    return Config(source=source, settings=MappingProxyType(dict(settings)), macros=MappingProxyType(macros),
                  texts=MappingProxyType(texts), warnings=tuple(warnings), **blocks)


def _finish(reader: _Reader, source: str, overrides: Iterable[str]) -> Config:
    for raw in overrides:
        _override(reader, raw)
    settings = {k.field: Setting(k.default, "default") for k in TABLE}
    settings.update(reader.settings)
    warnings = list(reader.warnings)
    _apply_preset(settings, warnings)
    _validate(settings, warnings)
    macros = {name: value for name, (value, _) in reader.macros.items()}
    return _assemble(source, settings, macros, reader.texts, warnings)


def load(path: str | os.PathLike[str], overrides: Iterable[str] = ()) -> Config:
    """Read an option file (``aread()``), apply ``--set KEY=VALUE`` overrides and the ibugflg preset, validate.

    Raises :class:`spherio_cli.errors.OptionsError` with the file, line and column of the first mistake.
    """
    display = os.fspath(path)
    reader = _Reader()
    reader.read_file(Path(display), display)
    return _finish(reader, display, overrides)


def loads(text: str, name: str = "<string>", base: str | os.PathLike[str] = ".",
          overrides: Iterable[str] = ()) -> Config:
    """The same as :func:`load` for option-file text in memory; relative paths are resolved against ``base``."""
    reader = _Reader()
    reader.text(text, name, Path(base))
    return _finish(reader, name, overrides)


def defaults() -> Config:
    """The configuration of an empty option file: every keyword at its default."""
    return loads("", "<defaults>")
