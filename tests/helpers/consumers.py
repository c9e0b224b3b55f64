"""The reading rules of the programs that read spherio's hadron lists, written here from their sources so that a
test reads a list exactly as its consumer does (no lenient regex that skips what the consumer would trip on).

- :func:`therminator_text_reader`: THERMINATOR 2's ``TextEventReader`` (build/src/TextEventReader.cxx):
  ``SetupInput`` skips exactly two lines; ``NextEvent`` reads one line ``tag id tag`` and one ``tag n tag`` with
  C++ stream extraction; ``GetParticle`` reads 15 fields per line.
- :func:`smash_list_modus`: SMASH's List modus (src/listmodus.cc, src/particledata.cc, SMASH 3.x): an event is the
  text up to the next line that holds " end "; comment lines are dropped; each line is ``t x y z mass E px py pz
  pdg`` and the optional quantities ``ID charge`` (SMASH's default ``Optional_Quantities``); a failed conversion
  is a LoadFailure; a charge that is not the PDG code's is an error; a code SMASH does not know is skipped with a
  warning; more than two particles at one position make the whole file invalid; a momentum off the mass shell by
  more than ``really_small`` (1e-6 GeV^2) is put back on it with a warning.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

SMASH_REALLY_SMALL = 1e-6  # SMASH's really_small (constants.h)


def _cpp_int(token: str) -> int:
    """``stream >> int`` on one token: the leading decimal digits (with a sign); 0 when there are none (C++11)."""
    m = re.match(r"[+-]?\d+", token)
    return int(m.group()) if m else 0


def therminator_text_reader(path: Path) -> list[dict]:
    """The events as THERMINATOR 2's TextEventReader reads them: per event ``id`` (its C++ int extraction),
    ``n`` and ``rows`` (15 values each: EID fatherEID PID fatherPID rootPID decayed mass E px py pz t x y z; the
    positions in fm, as written: THERMINATOR then divides them by kHbarC into its GeV^-1). A line that is not what
    the reader expects there raises, where THERMINATOR would read garbage on."""
    lines = path.read_text().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    it = iter(lines[2:])  # SetupInput: two header lines skipped
    events = []
    for first in it:  # NextEvent: "if (std::getline(...))"
        tag, ident, *_ = [*first.split(), "", ""]
        second = next(it, "")
        tag2, count, close = ([*second.split(), "", "", ""])[:3]
        if tag != "#<EVENT_ID>" or tag2 != "#<NO_OF_PARTICLES>" or close != "</NO_OF_PARTICLES>":
            raise ValueError(f"TextEventReader: not an event's two tag lines: {first!r}, {second!r}")
        n = _cpp_int(count)
        rows = []
        for _ in range(n):  # GetParticle
            fields = next(it, "").split()
            if len(fields) < 15:
                raise ValueError(f"TextEventReader: a particle line with {len(fields)} fields")
            rows.append([float(f) for f in fields[:15]])
        events.append({"id": _cpp_int(ident), "n": n, "rows": np.array(rows).reshape(n, 15)})
    return events


def smash_codes() -> set[int]:
    """The PDG codes of SMASH's particle table and their antiparticles: the fields after NAME MASS WIDTH PARITY of
    each line of SMASH's particles.txt (tests/data/smash), ``#`` starting a comment."""
    from .paths import ROOT

    codes = set()
    for line in (ROOT / "tests" / "data" / "smash" / "particles.txt").read_text(encoding="utf-8").splitlines():
        fields = line.split("#", 1)[0].split()
        codes |= {int(c) for c in fields[4:]}
    return codes | {-c for c in codes}


def smash_charge(code: int) -> int:
    """SMASH's ``PdgCode::charge``: the charge of the code's quark content (digits n_q1 n_q2 n_q3 of the PDG
    scheme, for the 99... codes of SMASH's own states too), negated for an antiparticle; a meson's is q(n_q2) -
    q(n_q3), the sign flipped when n_q2 is a down-type quark (K+ 321 = u sbar)."""
    a = abs(int(code))
    if a == 22:  # the photon
        return 0
    q1, q2, q3 = a // 1000 % 10, a // 100 % 10, a // 10 % 10

    def thirds(q: int) -> int:  # 3 x the quark's charge: d s b -1, u c t +2
        return 2 if q % 2 == 0 else -1

    if q1:  # a baryon
        three = thirds(q1) + thirds(q2) + thirds(q3)
    elif q2:  # a meson
        three = (thirds(q2) - thirds(q3)) * (-1 if q2 % 2 else 1)
    else:
        raise ValueError(f"{code}: no quark content")
    return (three // 3) * (1 if code > 0 else -1)


@dataclass
class SmashEvent:
    t_x_y_z: np.ndarray
    mass: np.ndarray
    p: np.ndarray  # E px py pz as SMASH keeps them (E put back on the mass shell where it was off)
    pdg: np.ndarray
    charge: np.ndarray


@dataclass
class SmashRead:
    events: list[SmashEvent] = field(default_factory=list)
    unknown: dict[int, int] = field(default_factory=dict)  # code -> times skipped ("does not recognize pdg code")
    off_shell: int = 0  # particles put back on their mass shell (one warning in SMASH)
    crowded: list[tuple[int, int]] = field(default_factory=list)  # (event, particles at one position) > 2


def smash_list_modus(path: Path, known: set[int], charge_of) -> SmashRead:
    """The events of an OSCAR2013 list as SMASH's List modus reads them. ``known``: the PDG codes SMASH's particle
    table has; ``charge_of(code)``: SMASH's charge of a code (``PdgCode::charge``, from its quark content). A
    charge that disagrees raises (SMASH: "Inconsistent input (charge)"); ``crowded`` non-empty means SMASH refuses
    the file ("more than two particles at the same position"). :func:`smash_charge` is SMASH's charge."""
    out = SmashRead()
    text = path.read_text()
    chunks: list[list[str]] = [[]]
    for line in text.split("\n"):  # next_event_: up to the line holding " end "
        if " end " in line:
            chunks.append([])
        else:
            chunks[-1].append(line)
    for index, chunk in enumerate(chunks[:-1]):
        rows = [line.split("#", 1)[0].strip() for line in chunk]  # line_parser: comments and blank lines dropped
        rows = [r for r in rows if r]
        keep: list[list[float]] = []
        for r in rows:
            f = r.split()
            if len(f) < 12:
                raise ValueError(f"LoadFailure: Failed to convert the input string to the expected data types: {r!r}")
            values = [float(x) for x in f[:9]]
            pdg, charge = int(f[9]), int(f[11])
            if pdg not in known:
                out.unknown[pdg] = out.unknown.get(pdg, 0) + 1
                continue
            if charge_of(pdg) != charge:
                raise ValueError(f"Charge of pdg = {pdg} != {charge}. Inconsistent input (charge).")
            keep.append([*values, pdg, charge])
        a = np.array(keep, dtype=float).reshape(len(keep), 11)
        mass, p = a[:, 4], a[:, 5:9].copy()
        off = np.abs(p[:, 0] ** 2 - (p[:, 1:] ** 2).sum(1) - mass**2) > SMASH_REALLY_SMALL
        out.off_shell += int(off.sum())
        p[off, 0] = np.sqrt(mass[off] ** 2 + (p[off, 1:] ** 2).sum(1))
        # is_list_of_particles_invalid: positions as std::to_string (6 decimals)
        counts: dict[tuple[str, ...], int] = {}
        for pos in a[:, 0:4]:
            key = tuple(f"{v:.6f}" for v in pos)
            counts[key] = counts.get(key, 0) + 1
        out.crowded += [(index, c) for c in counts.values() if c > 2]
        out.events.append(SmashEvent(a[:, 0:4], mass, p, a[:, 9].astype(np.int64), a[:, 10].astype(np.int64)))
    return out


def share_entries(path: Path) -> list[dict]:
    """The particle types of THERMINATOR 2's table (SHARE's ``particles.data``: Name Mass Gamma Spin Isospin I3 Nq
    Ns Naq Nas Nc Nac MC, ``ParticleDB``'s columns), with B, S, Q from the quark counts and the nominal mass of
    the name (its characters 3-6: ``Dl1620plp`` is Delta(1620)++)."""
    out = []
    for line in path.read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        f = line.split()
        name = f[0]
        mass, _, spin, iso, i3, nq, ns, naq, nas, nc, nac = (float(x) for x in f[1:12])
        b = round((nq + ns - naq - nas) / 3)
        s = round(nas - ns)
        nominal = int(name[2:6]) if len(name) == 9 and name[2:6].isdigit() else None
        out.append({"name": name, "mass": mass, "J": spin, "I": iso, "B": b, "S": s, "Q": round(i3 + (b + s) / 2),
                    "C": round(nc - nac), "mc": int(f[12]), "nominal": nominal})
    return out


def share_ids(path: Path, species) -> dict[int, tuple[int, str]]:
    """spherio's PDG code -> (THERMINATOR's MC code, its name) for every hadron of ``species`` that THERMINATOR's
    table holds: the entry with the same B, S, Q, spin and isospin, and the same nominal mass (the number in both
    names; for a ground state without one, the nearest mass within 30 MeV), and between two such the one whose name
    starts as the species' does. A species with no such entry is left out: THERMINATOR's table does not have it, or
    gives it other quantum numbers (Sigma(2030) spin 3/2, Lambda(1820) 1/2)."""
    entries = share_entries(path)
    out = {}
    for i, pdg in enumerate(species.pdg.tolist()):
        if pdg == 22:
            continue
        spin, iso = (species.g[i] - 1) / 2, (species.g_isospin[i] - 1) / 2
        same = [e for e in entries if e["B"] == species.B[i] and e["S"] == species.S[i] and e["Q"] == species.Q[i]
                and abs(e["J"] - spin) < 1e-9 and abs(e["I"] - iso) < 1e-9 and e["C"] == 0]
        numbers = [n for n in re.findall(r"\d+", species.names[i]) if len(n) >= 3]  # 'Delta1620(0)', 'phi31850'
        nominal = int(numbers[-1][-4:]) if numbers else None
        if nominal is not None:
            found = [e for e in same if e["nominal"] == nominal]
        else:
            found = [e for e in sorted(same, key=lambda e: abs(e["mass"] - species.mass[i]))[:1]
                     if abs(e["mass"] - species.mass[i]) < 0.03]
        if len(found) > 1:  # one number, two states (omega(1420) and f1(1420)): the one of the same family name
            found = [e for e in found if e["name"][:2].lower() == species.names[i][:2].lower()]
        if len(found) == 1:
            out[pdg] = (found[0]["mc"], found[0]["name"])
    return out
