"""Render docs/options.md, the options reference, from the keyword table and the presets.

``make docs`` runs ``python -m spherio_cli.options.reference > docs/options.md``; a test fails when the file is stale.
"""

from __future__ import annotations

from .keywords import BLOCKS, STATEMENTS, TABLE, Keyword, Kind, format_code
from .presets import PRESETS

INTRO = """\
# spherio option reference

Generated from `spherio_cli/options/keywords.py` by `make docs`; do not edit by hand.

An option file (`*.optns`, the NEXUS-style interface of the SPheRIO v4.01 manual, section II) is a sequence of
statements: {statements}. Several statements may share a line, but a statement's arguments stay on its line.
`!` starts a comment that runs to the end of the line (`!!` for explanations, `!set ...` to comment a statement
out). `#define NAME VALUE` defines a macro, usable as the value of a later statement (`set bmaxim bim06`); a macro
is defined once. `input PATH` (an extension) reads another option file at that point. Paths in `fname` and `input`
are relative to the file that names them; quote a path that holds blanks (`fname ico "my run/event.ico"`; no
escapes inside quotes). Lines end with LF, CRLF or CR; any Unicode blank separates words. Numbers are ASCII, may use
Fortran exponents (`1.0d-3`) and must be finite; mode numbers are written with one or two digits (`set ieos 02`).
A macro name is a letter or `_` followed by letters, digits or `_`, and not a statement word, `on` or `off`.
Each option file is read at most once (an `input` of a file already read is an error).

Precedence, lowest first: the defaults below, the option file (a keyword given twice keeps the later value, with
a warning in ztr.data), `--set KEY=VALUE` on the command line, and the `ibugflg` preset, which the manual gives the
highest priority. `spherio check FILE.optns` prints every value and where it came from. `spherio check FILE.optns --dump
OUT.optns` writes them as an option file (`--dump -`: to stdout), every keyword at its value with where it came from
as a comment: it reads back as the same configuration and runs to the same result. Numbers are written at full
precision, paths as absolute paths, `read`/`write`/`skip` only where on. A seed of -1 (drawn at run time) stays -1.
User modules (`userico`, `usereos`, `usertransport`) are looked for next to the file that names them, so keep the
dump beside the original or put the module on the Python path.

Defaults are the values of the manual's example option file (`optns/auau.optns`) where it shows one, except
`ibugflg` (00, the normal mode). Keywords marked *extension* are spherio's own.
"""


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def _allowed(k: Keyword) -> str:
    if k.kind is Kind.CODE:
        assert k.choices is not None
        return "<br>".join(f"`{format_code(c)}` {_cell(d)}" for c, d in k.choices.items())
    if k.kind in (Kind.INT, Kind.FLOAT):
        return _cell(k.expected.removesuffix(f" [{k.unit}]"))
    return _cell(k.expected)


def render() -> str:
    """The whole reference as Markdown."""
    out = [INTRO.format(statements=", ".join(f"`{s}`" for s in STATEMENTS))]
    for block, title in BLOCKS.items():
        out.append(f"\n## {title}\n")
        out.append("| statement | type | default | unit | allowed | description |")
        out.append("|---|---|---|---|---|---|")
        for k in TABLE:
            if k.block != block:
                continue
            doc = _cell(k.doc) + (f" (*{k.routine}*)" if k.routine else "") + (" **extension**" if k.extension else "")
            doc += f" **Accepted without effect**: {_cell(k.inert)}." if k.inert else ""
            cells = (f"`{_cell(k.usage)}`", k.kind.value, f"`{k.show(k.default)}`", k.unit, _allowed(k), doc)
            out.append("| " + " | ".join(cells) + " |")
    out.append("\n## ibugflg presets\n")
    out.append("A preset imposes the values below over the option file and `--set`, and asks for the scenarios named "
               "under *needs*. A job that needs a scenario spherio does not provide (21, 30: the reasons are printed) "
               "or has not built stops before anything is computed, with exit status 3 (`spherio check` says so "
               "too).\n")
    out.append("| ibugflg | meaning | imposes | needs |")
    out.append("|---|---|---|---|")
    for p in PRESETS.values():
        imposes = ", ".join(f"`{name} {_show(name, v)}`" for name, v in p.overrides.items())
        needs = "; ".join(f.name for f in p.features)
        meaning = _cell(p.summary) + (" (an error if chosen)" if p.reserved else "")
        out.append(f"| `{format_code(p.code)}` | {meaning} | {imposes} | {_cell(needs)} |")
    out.append(_DECISIONS)
    return "\n".join(out) + "\n"


def _show(name: str, value: object) -> str:
    return next(k for k in TABLE if k.field == name).show(value)


_DECISIONS = """
## Decisions where the manual is vague

- "NEXUS IC" in the presets means initial conditions from the event generator: a preset leaves `icomode` as the
  option file sets it.
- `ibugflg 08` imposes `itrobmode 08` (the list of `itrobmode` ties 08 to it), not the `itrobmode 01` the text of
  the master routine mentions.
- `tempqmfzout`, which the manual's list of `iquimmode` names, is `tempqmout`.
- A statement's arguments must stand on its line, so that a missing value is reported where it is missing.
- Keywords are case-sensitive (`fzoutTable`, as in the manual); a misspelling gets a suggestion.
- A `fname` file that spherio reads must exist when the options are read: `ico` unless `skip icotable`, `fzout`
  with `read fzoutTable`, `hadrons` (a file, or SMASH's input folder); with `write fzoutTable`, its folder must exist.
  `spherio check` and `spherio run` read the hadron table before anything is computed.
- Cross-field rules: `bminim <= bmaxim`, `xminico < xmaxico` (and y, z), protons <= nucleons,
  `tempfinal < tempfzout`, and with `switch quimfz on`, `tempqmout >= tempfzout`; `read` and `write fzoutTable`
  exclude each other and need `fname fzout`.
- Every keyword acts: each is read by some stage of some run (an audit in the tests records what a run reads), except
  those marked *accepted without effect* above (`mprcsion`), which `spherio check` and `spherio run` name in a
  warning when the option file gives them a value other than the default.
- The viscous EOM (`iviscosity 02` bulk, `03` shear and bulk; docs/viscous.md) is built in 2+1D and 3+1D, end to
  end: the hydro, the freeze-out surface with the stresses, the hadrons and the HBT with delta f.
- A job that asks for physics not built or not provided (`ibugflg 21`: yields x 10 would bias
  every output, use a larger `nfreeze`; `ibugflg 30`: the pre-v4 equation of motion is not described anywhere) stops
  with exit status 3 before anything is computed.
- `iquimmode 05` ("specifically for the Omega") fixes the Omega's yield at `tempqmout` and emits it from the thermal
  surface, as `04` does for the hyperons (docs/emission.md); `idecomode 02` weights the momenta of the continuous
  emission by the momentum-dependent escape probability and keeps the numbers of `01`.
"""


if __name__ == "__main__":
    import sys

    sys.stdout.write(render())
