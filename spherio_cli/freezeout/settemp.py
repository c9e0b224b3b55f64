"""settempsph(), settempsphdenovo(): the freeze-out temperatures of a full event (manual, section IV, "Initialization").

settempsph() takes tempfzout and tempqmout from the option file. With ``ibugflg 20/21`` the manual's
settempsphdenovo() "automatically readjusts the thermal/chemical freeze-out temperatures according to" the impact
parameter, "using linear interpolation" over the centrality windows of the collision. **The manual gives no numbers**
for that table (as for the rfactor of the same scenario, ``ic/rfactor.py``), so spherio reads it from the file that
``fname tftable FILE`` names, lines ``b [fm]  tempfzout [GeV]  tempqmout [GeV]`` (``#`` starts a comment), b
ascending, linearly interpolated in b and held constant beyond its ends. Without a table the option file's values
hold at every b, and ztr.data says so.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import Position, UserError

_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


@dataclass(frozen=True)
class TfTable:
    """b [fm] (ascending), tempfzout and tempqmout [GeV] at each b."""

    b: np.ndarray
    tf: np.ndarray
    tch: np.ndarray
    source: str

    def at(self, b: float) -> tuple[float, float]:
        return float(np.interp(b, self.b, self.tf)), float(np.interp(b, self.b, self.tch))


def read_tftable(path: str | Path) -> TfTable:
    """The table of ``fname tftable``; a malformed line is a UserError naming FILE:LINE:COL."""
    name = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(Position(name), f"cannot read the tftable file: {exc}", "a text file of lines "
                        "'b tempfzout tempqmout'", "check 'fname tftable FILE'") from None
    rows: list[tuple[float, float, float]] = []
    for ln, line in enumerate(text.splitlines(), start=1):
        body = line.split("#", 1)[0]
        fields = [(m.group(), m.start() + 1) for m in re.finditer(r"\S+", body)]
        if not fields:
            continue
        if len(fields) != 3:
            col = fields[3][1] if len(fields) > 3 else len(body.rstrip()) + 1
            raise UserError(Position(name, ln, col), f"{len(fields)} fields", "3 fields: b [fm] tempfzout [GeV] "
                            "tempqmout [GeV]")
        values = []
        for (tok, col), what in zip(fields, ("b", "tempfzout", "tempqmout"), strict=True):
            if not _NUMBER.fullmatch(tok):
                raise UserError(Position(name, ln, col), f"{what} is not a number: {tok!r}", "a number")
            values.append(float(tok))
        b, tf, tch = values
        if b < 0.0 or not 0.0 < tf <= tch:
            raise UserError(Position(name, ln, 1), f"b {b:g}, tempfzout {tf:g}, tempqmout {tch:g}",
                            "b >= 0 and 0 < tempfzout <= tempqmout")
        if rows and b <= rows[-1][0]:
            raise UserError(Position(name, ln, fields[0][1]), f"b {b:g} fm after b {rows[-1][0]:g} fm",
                            "b ascending")
        rows.append((b, tf, tch))
    if not rows:
        raise UserError(Position(name), "the tftable file has no line", "lines 'b tempfzout tempqmout'")
    a = np.array(rows)
    return TfTable(a[:, 0], a[:, 1], a[:, 2], name)


def settempsph(config: object, b: float | None) -> tuple[float, float, str]:
    """(tempfzout, tempqmout) [GeV] of a full event of impact parameter ``b`` [fm] (None: the IC has none), and a
    line for ztr.data."""
    fo = config.freezeout  # type: ignore[attr-defined]
    tf, tch = float(fo.tempfzout), float(fo.tempqmout)
    if int(config.run.ibugflg) not in (20, 21):  # type: ignore[attr-defined]
        return tf, tch, f"settempsph: tempfzout {tf:g} GeV, tempqmout {tch:g} GeV (option file)"
    if fo.tftable is None:
        return tf, tch, (f"settempsphdenovo: no 'fname tftable' (the manual gives no numbers): tempfzout {tf:g} GeV, "
                         f"tempqmout {tch:g} GeV at every b")
    table = read_tftable(fo.tftable)
    if b is None:
        return tf, tch, "settempsphdenovo: the IC has no impact parameter: the option file's temperatures"
    tf, tch = table.at(b)
    return tf, tch, (f"settempsphdenovo: b = {b:.4g} fm -> tempfzout {tf:.5g} GeV, tempqmout {tch:.5g} GeV "
                     f"({table.source})")
