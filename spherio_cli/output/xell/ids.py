"""Particle ids of the hadron-list formats: PDG Monte Carlo code -> each format's own id (xellwrite, ifzlistfmt).

spherio's HadronList carries PDG codes (``state.HadronList.pdg``). The formats use:

* 01 spherio, 04 ROOT, 05 OSCAR2013: the PDG code itself (OSCAR2013's ``pdg`` column; SMASH reads PDG codes).
* 03 THERMINATOR 2: the id of THERMINATOR's own particle table (SHARE's ``particles.data``, its ``MC`` column:
  ``Particle::MakeTEXTEntry`` writes ``ParticleType::GetPDGCode``). That is the PDG code for the ground states and
  114 others, but THERMINATOR numbers 158 of spherio's hadrons its own way: most excited baryons with the isospin
  order reversed (Delta(1950)++ is 1118 there, the PDG's Delta(1950)-), some mesons otherwise (K*(1410)0 20313,
  K2*(1430)0 10311). :func:`to_therminator` takes those from ``therminator-ids.csv``, derived from THERMINATOR's
  table by quantum numbers and nominal mass and checked against it in the tests; a state THERMINATOR's table does
  not have keeps its PDG code.
* 02 NEXUS/EPOS: the ``nxs`` code of EPOS's ``idtrafo('pdg', 'nxs', id)`` (EPOS source, the table
  ``nxs|pdg|qgs|cor|sib``), see :func:`nexus_id`.

NEXUS/EPOS ids (:func:`nexus_id`)
---------------------------------
Flavours are numbered u = 1, d = 2, s = 3 (PDG: d = 1, u = 2, s = 3). The sign is that of the PDG code.

1. Ground-state mesons (the pseudoscalar and vector nonets, PDG ``|id| < 1000`` with 2J+1 = 1 or 3):
   ``100 i + 10 j + (0 pseudoscalar | 1 vector)`` with the quark i < antiquark j in NEXUS numbering for the charged
   and strange ones (pi+ = u dbar -> 120, K+ = u sbar -> 130, K0 = d sbar -> 230, rho+ 121, K*+ 131, K*0 231); the
   flavour-diagonal neutral mesons copy the PDG digits (pi0 111 -> 110, eta 221 -> 220, eta' 331 -> 330, rho0 113
   -> 111, omega 223 -> 221, phi 333 -> 331).
2. Ground-state baryons (the octet and decuplet, PDG ``|id| < 10000`` with ordered quark digits and 2J+1 = 2 or 4,
   not three equal quarks with J = 1/2): ``1000 i + 100 j + 10 k + (0 octet | 1 decuplet)`` with i <= j <= k
   in NEXUS numbering (p 1120, n 1220, Sigma+ 1130, Sigma0 1230, Sigma- 2230, Xi0 1330, Xi- 2330, Delta++ 1111,
   ... Omega- 3331). Exception: Lambda 3122 -> 2130 (the rule would give Sigma0's 1230).
3. Excited states: EPOS lumps them into mass classes per flavour content (e.g. 1128 holds Delta(1900), (1905),
   (1910), (1920), (1930), (1950)+), a table, not a rule: :data:`NEXUS_EXCITED`, copied from idtrafo for the
   species of spherio's table (antiparticles: the negated code). The tables are keyed in the numbering of the
   packaged hadron file (EPOS's and UrQMD's); a state whose code spherio changed to the PDG's
   (``hadrons/urqmd-pdg-codes.csv``) is looked up under the file's code.
4. Fallback, documented: idtrafo has no entry for 38 particle species of spherio's table (69 with the
   antiparticles: rho(1450), K*(1410), N(1900), Xi(1690), ...). Following EPOS's own lumping, such a state joins
   the class of the listed state nearest in pole mass with the same baryon number, charge, strangeness, isospin
   (2I+1) and, for neutral non-strange mesons, the same ss-bar content (PDG digits 33): :data:`NEXUS_NEAREST`
   (derived by :func:`nearest_classes`, pinned by the tests). A code neither rule nor tables cover raises
   :class:`UnknownId`.

The NEXUS id is many-to-one: :func:`from_nexus` returns the PDG codes of spherio's table a NEXUS id stands for
(EPOS's idtrafo('nxs', 'pdg') picks one of them at random).
"""

from __future__ import annotations

import functools

import numpy as np

PHOTON_NEXUS = 10
"""The photon's NEXUS id (idtrafo: gamma 10 <-> PDG 22)."""

_NXS_FLAVOUR = {1: 2, 2: 1, 3: 3}  # PDG quark digit (d 1, u 2, s 3) -> NEXUS flavour number (u 1, d 2, s 3)
_GROUND_MESONS = frozenset({211, 111, 321, 311, 221, 331, 213, 113, 223, 323, 313, 333})

NEXUS_EXCITED: dict[int, int] = {
    # Delta++ (idtrafo: Delta(1600)++ ... Delta(1950)++)
    32224: 1112, 2222: 1112, 12224: 1113, 12222: 1114, 2226: 1114, 22222: 1114, 22224: 1114, 12226: 1114,
    2228: 1114,
    # Delta-
    31114: 2222, 1112: 2222, 11114: 2223, 11112: 2224, 1116: 2224, 21112: 2224, 21114: 2224, 11116: 2224,
    1118: 2224,
    # N+ and Delta+
    12212: 1122, 2124: 1123, 22212: 1123, 32214: 1124, 2122: 1124, 32212: 1125, 2216: 1125, 12216: 1125,
    12214: 1126, 22124: 1127, 42212: 1127, 32124: 1127, 12122: 1128, 2126: 1128, 22122: 1128, 22214: 1128,
    12126: 1128, 2218: 1128,
    # N0 and Delta0
    12112: 1222, 1214: 1223, 22112: 1223, 32114: 1224, 1212: 1224, 32112: 1225, 2116: 1225, 12116: 1225,
    12114: 1226, 21214: 1227, 42112: 1227, 31214: 1227, 11212: 1228, 1216: 1228, 21212: 1228, 22114: 1228,
    11216: 1228, 2118: 1228,
    # Lambda*
    13122: 1233, 3124: 1234, 23122: 1235, 33122: 1235, 13124: 1235, 43122: 1238, 53122: 1238, 3126: 1238,
    13126: 1238, 23124: 1238,
    # Sigma*0, Sigma*+, Sigma*-
    13212: 1236, 13214: 1236, 23212: 1237, 3216: 1237, 13216: 1239, 23214: 1239,
    13222: 1132, 13224: 1132, 23222: 1133, 3226: 1133, 13226: 1134, 23224: 1134,
    13112: 2232, 13114: 2232, 23112: 2233, 3116: 2233, 13116: 2234, 23114: 2234,
    # excited mesons: b1, a0, K1(1270), K0*(1430), h1, f0(980), h1', a1, a2, K1(1400), K2*(1430), f1, f2, f2'
    10213: 123, 10211: 122, 10313: 233, 10311: 232, 10323: 133, 10321: 132, 10113: 223, 10111: 222,
    10223: 113, 10221: 112, 10333: 333, 20213: 124, 215: 125, 20313: 234, 315: 235, 20323: 134, 325: 135,
    20113: 224, 115: 225, 20223: 114, 225: 115, 335: 335,
}
"""PDG -> NEXUS id of the excited states, from EPOS's idtrafo (particles; an antiparticle takes the negated code)."""

NEXUS_NEAREST: dict[int, int] = {
    20221: 114, 30323: 134, 30313: 234, 50223: 114, 40213: 125, 40113: 225, 60223: 114, 40323: 135, 40313: 235,
    100333: 335, 13322: 1331, 13312: 2331, 30213: 125, 30113: 225, 13324: 1331, 13314: 2331, 42124: 1127,
    41214: 1227, 337: 335, 12128: 1127, 11218: 1227, 23324: 1331, 23314: 2331, 52124: 1127, 51214: 1227, 3326: 1331,
    3316: 2331, 3228: 1134, 3218: 1239, 3118: 2234, 3128: 1238, 23126: 1238, 22128: 1127, 21218: 1227, 2210: 1127,
    2110: 1227, 12210: 1127, 12110: 1227,
}
"""PDG -> NEXUS id of the species of spherio's table that idtrafo does not list (fallback 4 of the module notes;
particles, antiparticles negated)."""


class UnknownId(ValueError):
    """A PDG code the format cannot express."""


def _digits(pdg: int) -> tuple[int, int, int, int]:
    a = abs(pdg)
    return a // 1000 % 10, a // 100 % 10, a // 10 % 10, a % 10


def nexus_ground(pdg: int) -> int | None:
    """The NEXUS id of a ground-state meson or baryon by the quark rule (module notes 1-2), else None."""
    a, sign = abs(pdg), (1 if pdg > 0 else -1)
    if pdg == 22:
        return PHOTON_NEXUS
    if a in _GROUND_MESONS:
        _, q2, q3, _s = _digits(a)
        spin = 0 if a % 10 == 1 else 1
        if q2 == q3:  # flavour-diagonal: the PDG digits are copied
            return 100 * q2 + 10 * q3 + spin
        i, j = sorted((_NXS_FLAVOUR[q2], _NXS_FLAVOUR[q3]))
        return sign * (100 * i + 10 * j + spin)
    q1, q2, q3, s = _digits(a)
    if a >= 10000 or s not in (2, 4) or not q1 >= q2 >= q3 >= 1 or q1 > 3 or (q1 == q3 and s == 2):
        return None if a != 3122 else sign * 2130
    i, j, k = sorted(_NXS_FLAVOUR[q] for q in (q1, q2, q3))
    return sign * (1000 * i + 100 * j + 10 * k + (0 if s == 2 else 1))


def nexus_id(pdg: int) -> int:
    """The NEXUS/EPOS id of PDG code ``pdg`` (module notes); :class:`UnknownId` if none."""
    pdg = int(pdg)
    ground = nexus_ground(pdg)
    if ground is not None:
        return ground
    from ...hadrons.species import TABLE_CODES

    # EPOS's tables are in the numbering of the packaged hadron file: a state spherio gives its PDG code (f0(980)
    # 9010221, K*(1410) 100323, ...) is looked up under the file's code (species.URQMD_CODES)
    a, sign = abs(TABLE_CODES.get(abs(pdg), abs(pdg))), (1 if pdg > 0 else -1)
    for table in (NEXUS_EXCITED, NEXUS_NEAREST):
        if a in table:
            return sign * table[a]
    raise UnknownId(f"PDG code {pdg} ({name(pdg)}) has no NEXUS/EPOS id: it is not a species of spherio's hadron "
                    "table (hadrons/pdg-urqmd_v3.3+.dat); use ifzlistfmt 01, 04 or 05 (PDG codes)")


@functools.cache
def nexus_table() -> dict[int, int]:
    """PDG -> NEXUS id for every species of spherio's table (:func:`~spherio_cli.hadrons.species.load_species`)."""
    from ...hadrons.species import load_species

    return {int(p): nexus_id(int(p)) for p in load_species().pdg}


@functools.cache
def _nexus_inverse() -> dict[int, tuple[int, ...]]:
    inv: dict[int, list[int]] = {}
    for p, n in nexus_table().items():
        inv.setdefault(n, []).append(p)
    return {n: tuple(ps) for n, ps in inv.items()}


def from_nexus(nxs: int) -> tuple[int, ...]:
    """The PDG codes of spherio's table that NEXUS id ``nxs`` stands for (in table order); () if none."""
    return _nexus_inverse().get(int(nxs), ())


def to_nexus(pdg: np.ndarray) -> np.ndarray:
    """:func:`nexus_id` over an array (int64)."""
    table = nexus_table()
    codes = np.asarray(pdg, dtype=np.int64)
    return np.array([table[c] if c in table else nexus_id(c) for c in codes.tolist()], dtype=np.int64)


@functools.cache
def therminator_ids() -> dict[int, int]:
    """PDG code -> THERMINATOR 2 id where the two differ (``therminator-ids.csv``, module notes)."""
    import csv
    from importlib import resources

    text = resources.files(__package__).joinpath("therminator-ids.csv").read_text(encoding="utf-8")
    rows = csv.DictReader(line for line in text.splitlines() if not line.startswith("#"))
    return {int(r["pdg"]): int(r["therminator"]) for r in rows}


def to_therminator(pdg: np.ndarray) -> np.ndarray:
    """THERMINATOR 2 ids (module notes): the id of THERMINATOR's own table, which is the PDG code but for the states
    of :func:`therminator_ids`."""
    table = therminator_ids()
    codes = np.asarray(pdg, dtype=np.int64)
    return np.array([table.get(int(c), int(c)) for c in codes.tolist()], dtype=np.int64).reshape(codes.shape)


def nearest_classes() -> dict[int, int]:
    """Re-derive :data:`NEXUS_NEAREST` from spherio's table by fallback rule 4 (for the tests and the docs), in the
    numbering of the packaged hadron file (the tables' own)."""
    from ...hadrons.species import TABLE_CODES, load_species

    t = load_species()
    codes = [TABLE_CODES.get(int(p), int(p)) for p in t.pdg]  # the file's numbering
    idx = {c: i for i, c in enumerate(codes)}

    def key(i: int) -> tuple[int, ...]:
        p = abs(codes[i])
        ss = int(t.B[i] == 0 and t.Q[i] == 0 and t.S[i] == 0 and p // 10 % 10 == 3 and p // 100 % 10 == 3)
        return int(t.B[i]), int(t.Q[i]), int(t.S[i]), int(t.g_isospin[i]), ss

    listed = [i for i, c in enumerate(codes) if c > 0 and (nexus_ground(c) is not None or c in NEXUS_EXCITED)]
    out = {}
    for p in (c for c in codes if c > 0):
        if nexus_ground(p) is not None or p in NEXUS_EXCITED:
            continue
        i = idx[p]
        same = [j for j in listed if key(j) == key(i)]
        if not same:
            raise UnknownId(f"PDG code {p}: no listed NEXUS class with its quantum numbers")
        j = min(same, key=lambda j: (abs(float(t.mass[j]) - float(t.mass[i])), codes[j]))
        q = codes[j]
        ground = nexus_ground(q)
        out[p] = ground if ground is not None else NEXUS_EXCITED[q]
    return out


@functools.cache
def _table_charges() -> dict[int, int]:
    from ...hadrons.species import load_species

    t = load_species()
    return {int(p): int(q) for p, q in zip(t.pdg, t.Q, strict=True)}


def charge(pdg: np.ndarray) -> np.ndarray:
    """Electric charges [e] (int64): spherio's table's Q, else a hadron's or lepton's from its code
    (:func:`~spherio_cli.hadrons.pdgcode.charge`, the codes of a hadron table a user names), else the ``particle``
    package's; :class:`UnknownId` if none knows the code."""
    table = _table_charges()
    out = []
    for c in np.asarray(pdg, dtype=np.int64).tolist():
        if c in table:
            out.append(table[c])
            continue
        from ...hadrons import pdgcode

        if pdgcode.is_hadron(c) or pdgcode.is_lepton(c):  # any hadron's from its quark content (SMASH's codes)
            out.append(pdgcode.charge(c))
            continue
        from particle import InvalidParticle, Particle, ParticleNotFound

        try:
            q = Particle.from_pdgid(c).charge
        except (ParticleNotFound, InvalidParticle, ValueError):
            raise UnknownId(f"PDG code {c} is unknown to spherio's hadron table and to the particle package: "
                            "its charge cannot be written") from None
        if q is None:
            raise UnknownId(f"PDG code {c}: the particle package gives no charge")
        out.append(round(float(q)))
    return np.array(out, dtype=np.int64)


def name(pdg: int) -> str:
    """A readable name: the ``particle`` package's, else spherio's table's, else ``'PDG <code>'``."""
    from particle import Particle

    try:
        return str(Particle.from_pdgid(int(pdg)).name)
    except Exception:  # particle raises several kinds for codes outside its table
        pass
    from ...hadrons.species import load_species

    t = load_species()
    hit = np.nonzero(t.pdg == int(pdg))[0]
    return str(t.names[int(hit[0])]) if hit.size else f"PDG {int(pdg)}"
