"""The ibugflg preset (the manual's rule: ibugflg has the highest priority) and the cross-field rules of the
settings (settempsph and friends), with the position of the offending statement: the last steps of
:func:`.config.load` before the values are frozen.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from ..errors import OptionsError, Position
from . import keywords as kw
from .keywords import TABLE
from .presets import PRESETS
from .reader import Setting, _nearby_file, file_kind


def _apply_preset(settings: dict[str, Setting], warnings: list[str]) -> None:
    flag = settings["ibugflg"]
    preset = PRESETS[flag.value]  # type: ignore[index]
    code = kw.format_code(preset.code)
    if preset.reserved:
        raise OptionsError(flag.where or Position("<defaults>"), f"ibugflg {code} is reserved in SPheRIO v4.01",
                           "one of " + ", ".join(kw.format_code(c) for c, p in PRESETS.items() if not p.reserved))
    for field, value in preset.overrides.items():
        old = settings[field]
        if old.origin != "default" and old.value != value:
            k = kw.BY_FIELD[field]
            warnings.append(f"{old.where}: ibugflg {code} sets {k.name} {k.show(value)}; "
                            f"the value {k.show(old.value)} given here is overridden")
        settings[field] = Setting(value, f"ibugflg {code}", flag.where, seq=flag.seq)


def _blame(settings: Mapping[str, Setting], *fields: str) -> Position:
    """The position of the most recently read of some settings (the one an error most likely concerns)."""
    latest = max((settings[f] for f in fields), key=lambda s: s.seq)
    return latest.where or Position("<defaults>")


def _validate(settings: Mapping[str, Setting], warnings: list[str]) -> None:
    """Cross-field rules (settempsph and friends), with the position of the offending statement."""
    v: dict[str, Any] = {f: s.value for f, s in settings.items()}  # each field's value has its own type

    def fail(fields: Iterable[str], problem: str, expected: str, suggestion: str = "") -> None:
        raise OptionsError(_blame(settings, *fields), problem, expected, suggestion)

    if v["bminim"] > v["bmaxim"]:
        fail(("bminim", "bmaxim"), f"bminim {v['bminim']:g} is larger than bmaxim {v['bmaxim']:g}",
             "bminim <= bmaxim [fm]")
    for axis in "xyz":
        lo, hi = f"{axis}minico", f"{axis}maxico"
        if v[lo] >= v[hi]:
            fail((lo, hi), f"{lo} {v[lo]:g} is not below {hi} {v[hi]:g}", f"{lo} < {hi}")
    for z, a, who in (("laproj", "maproj", "projectile"), ("latarg", "matarg", "target")):
        if v[z] > v[a]:
            fail((z, a), f"the {who} has more protons ({z} {v[z]}) than nucleons ({a} {v[a]})", f"{z} <= {a}")
    if v["tempfinal"] >= v["tempfzout"]:
        fail(("tempfinal", "tempfzout"), f"tempfinal {v['tempfinal']:g} GeV is not below tempfzout "
             f"{v['tempfzout']:g} GeV", "tempfinal < tempfzout: the fluid must reach freeze-out before it is dropped")
    if v["quimfz"] and v["tempqmout"] < v["tempfzout"]:
        fail(("tempqmout", "tempfzout", "quimfz"), f"tempqmout {v['tempqmout']:g} GeV is below tempfzout "
             f"{v['tempfzout']:g} GeV", "chemical freeze-out at or above the thermal one (tempqmout >= tempfzout)",
             "or 'switch quimfz off'")
    if v["read_fzouttable"] and v["write_fzouttable"]:
        fail(("read_fzouttable", "write_fzouttable"), "both 'read fzoutTable' and 'write fzoutTable' are given",
             "one of them: read skips the hydro, write saves its surface")
    if not v["freezeout"]:
        for field, what in (("write_fzouttable", "'write fzoutTable' saves the freeze-out surface"),
                            ("ihbt", "'switch ihbt on' computes HBT radii from the freeze-out surface")):
            if v[field]:
                fail(("freezeout", field), f"{what}, but 'switch freezeout off' computes no surface",
                     "the freeze-out on for it", "remove one of the two statements")
    for field in ("read_fzouttable", "write_fzouttable"):
        if v[field] and v["fzout"] is None:
            where = settings[field].where or Position("<defaults>")
            raise OptionsError(where, f"'{kw.BY_FIELD[field].usage}' needs the file name",
                               "'fname fzout FILE' in the option file")
    fz = settings["fzout"]
    if fz.value is not None:
        path: Path = fz.value  # type: ignore[assignment]
        if v["read_fzouttable"]:
            _must_be_file(path, fz, "the freeze-out table to read")
        elif v["write_fzouttable"]:
            if file_kind(path.parent) != "folder":
                raise OptionsError(fz.where or Position("<defaults>"), f"the folder of '{path}' does not exist",
                                   "a path in an existing folder for the freeze-out table to write")
            if file_kind(path) == "folder":
                raise OptionsError(fz.where or Position("<defaults>"), f"'{path}' is a folder",
                                   "a file name for the freeze-out table to write")
        else:
            warnings.append(f"{fz.where}: 'fname fzout' is given but neither 'read fzoutTable' nor "
                            "'write fzoutTable'; the file is not used")
    if v["ieos"] == 99 and v["usereos"] is None:
        fail(("ieos",), "ieos 99 needs the user EOS", "'set usereos module:attribute' (docs/eos.md)")
    if v["usereos"] is not None and v["ieos"] != 99:
        warnings.append(f"{settings['usereos'].where}: 'usereos' is given but ieos is not 99; it is not used")
    if v["iviscosity"] in (2, 3) and (v["etaskind"] == 3 or v["zetaskind"] == 5) and v["usertransport"] is None:
        fail(("etaskind" if v["etaskind"] == 3 else "zetaskind",), "etaskind 03 and zetaskind 05 need the user's "
             "transport coefficients", "'set usertransport module:attribute' (docs/viscous.md)")
    if v["iviscosity"] in (2, 3) and v["zetaskind"] != 0 and v["ieos"] == 4:
        warnings.append(f"{_blame(settings, 'zetaskind', 'ieos')}: zeta/s with the massless pion gas (ieos 04, c_s^2 "
                        "= 1/3): a conformal fluid has no bulk viscosity; tau_Pi is then 1e10 fm and Pi keeps its "
                        "starting value (0, or -zeta theta with visinit 01); use zetaskind 00 or a non-conformal EOS")
    if v["icomode"] == 2 and v["userico"] is None:
        fail(("icomode",), "icomode 02 needs the user's initial conditions",
             "'set userico module:function' (docs/ic.md)")
    if v["userico"] is not None and v["icomode"] != 2:
        warnings.append(f"{settings['userico'].where}: 'userico' is given but icomode is not 02; it is not used")
    if v["icomode"] in (0, 1) and v["nfull"] > 1 and v["ibugflg"] not in (9, 11):
        warnings.append(f"{_blame(settings, 'nfull', 'icomode')}: nfull {v['nfull']} full events of one fixed initial "
                        f"state (icomode {v['icomode']:02d}) repeat the same hydro: they differ only in their Monte "
                        "Carlo freeze-outs; for more samplings raise nfreeze, for fluctuating events read a TRENTo "
                        "event set (icomode 04) or generate them (icomode 03)")
    if v["xell"] and v["ifzlistfmt"] == 5 and v["idecaymode"] != 0:
        warnings.append(f"{_blame(settings, 'ifzlistfmt', 'idecaymode')}: the OSCAR2013 list holds decay products "
                        f"(idecaymode {v['idecaymode']:02d}); SMASH's List modus refuses an event with more than two "
                        "particles at one point, as the products of a three-body decay are: for SMASH as the "
                        "afterburner use idecaymode 00 (SMASH decays the resonances)")
    for k in TABLE:
        if k.inert and settings[k.field].value != k.default:
            warnings.append(f"{settings[k.field].where}: '{k.usage.split()[0]} {k.name} {k.show(v[k.field])}' is "
                            f"accepted without effect: {k.inert}")
    if v["icomode"] in (3, 5, 6) and v["idimension"] >= 2:  # the generators' lattice (.ico, TRENTo bring their own)
        from ..numerics.sph import resolution_warning

        axes = [(v[f"{a}maxico"] - v[f"{a}minico"]) / v[f"n{a}ico"] for a in "xy"]
        coarse = resolution_warning(v["hxy"], tuple(axes), (v["nxico"], v["nyico"]))
        if coarse:
            warnings.append(f"{_blame(settings, 'nxico', 'nyico', 'hxy')}: {coarse}")
    _bounded(settings, v, fail)
    table = settings["hadrons"]
    if table.value is not None:
        _must_be_file(table.value, table, "the hadron table (a file, or SMASH's input folder)",  # type: ignore[arg-type]
                      folder_ok=True)
    ico = settings["ico"]
    if ico.value is not None and not v["skip_icotable"]:
        if v["icomode"] == 4:  # a TRENTo event, an HDF5 event set or the folder of its .dat files
            _must_be_file(ico.value, ico, "the TRENTo event or event set", folder_ok=True)  # type: ignore[arg-type]
        else:
            _must_be_file(ico.value, ico, "the .ico file of the initial conditions")  # type: ignore[arg-type]


IC_BYTES_PER_SITE = 500
"""Peak memory of the generated IC lattice per site (icomode 03/05/06): measured with ``spherio ic generate`` of
auau.optns at 50^2 x 25, 100^2 x 50 and 160^2 x 80 sites (245, 472 and 1240 MB; 496 bytes per site on top)."""
MEMORY_SHARE = 0.8
"""A job whose IC lattice would need more than this share of the machine's memory is refused."""
HXY_MAX, HET_MAX = 30.0, 20.0
"""fm and units of eta: SPH particle sizes beyond any collision system (a Pb nucleus is 14 fm across; the beam
rapidity of the LHC is 8), whatever the IC."""
MAX_STEPS = 1_000_000
"""The most time steps a hydro may take to its end (taumax, or 100 fm/c when it is not set)."""


def physical_memory() -> int:
    """The machine's memory [bytes] (POSIX sysconf; 0 where it is not known)."""
    import os

    try:
        return int(os.sysconf("SC_PHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return 0


def _bounded(settings: Mapping[str, Setting], v: dict[str, Any], fail: Any) -> None:
    """Bounded work for every accepted value (docs/reliability.md): the SPH sizes within the system, a time step
    that advances and does not outrun the particles, an IC lattice that fits in memory."""
    for name, top, unit in (("hxy", HXY_MAX, " fm"), ("het", HET_MAX, "")):
        if v[name] > top:
            fail((name,), f"{name} {v[name]:g}{unit} is larger than any collision system", f"{name} <= {top:g}{unit}")
    if v["icomode"] in (3, 5, 6):  # the lattice of the generators (.ico and TRENTo files bring their own)
        box = max(v["xmaxico"] - v["xminico"], v["ymaxico"] - v["yminico"])
        if v["hxy"] > box:
            fail(("hxy", "xminico", "xmaxico"), f"hxy {v['hxy']:g} fm is larger than the IC lattice ({box:g} fm "
                 "across): every particle would see all the others", f"hxy below {box:g} fm (typically 0.3-1 fm)")
        if v["idimension"] == 3 and v["het"] > v["zmaxico"] - v["zminico"]:
            span = v["zmaxico"] - v["zminico"]
            fail(("het", "zminico", "zmaxico"), f"het {v['het']:g} is larger than the IC lattice in eta ({span:g})",
                 f"het below {span:g} (typically 0.3-1)")
        sites = int(v["nxico"]) * int(v["nyico"]) * (1 if v["idimension"] == 2 else int(v["nzico"]))
        need, have = sites * IC_BYTES_PER_SITE, physical_memory()
        if have and need > MEMORY_SHARE * have:
            fail(("nxico", "nyico", "nzico"), f"nxico x nyico x nzico = {sites:,} lattice sites need about "
                 f"{need / 1e9:.1f} GB for the initial conditions ({IC_BYTES_PER_SITE} bytes per site), more than "
                 f"{MEMORY_SHARE:.0%} of this machine's {have / 1e9:.1f} GB",
                 "a lattice that fits in memory", "fewer sites, or a coarser lattice with a larger hxy")
    if v["dtau"] > v["hxy"]:
        fail(("dtau", "hxy"), f"dtau {v['dtau']:g} fm/c is longer than the SPH particle size hxy {v['hxy']:g} fm: "
             "signals would cross a particle in one step (CFL)", "dtau <= hxy (typically hxy/4 to hxy/2)")
    end = v["taumax"] if v["taumax"] > 0 else 100.0  # hydro.stage.TAU_HORIZON
    steps = (end - v["tempoico"]) / v["dtau"]
    if steps > MAX_STEPS:
        fail(("dtau",), f"dtau {v['dtau']:g} fm/c would take {steps:.3g} steps from tau0 {v['tempoico']:g} to "
             f"{end:g} fm/c", f"at most {MAX_STEPS:,} steps: dtau >= {(end - v['tempoico']) / MAX_STEPS:.3g} fm/c")


def _must_be_file(path: Path, setting: Setting, what: str, folder_ok: bool = False) -> None:
    where = setting.where or Position("<defaults>")
    kind = file_kind(path)
    if folder_ok and kind == "folder":
        return
    if kind == "missing":
        raise OptionsError(where, f"'{path}' does not exist", f"{what}: an existing file", _nearby_file(path))
    if kind == "folder":
        raise OptionsError(where, f"'{path}' is a folder", f"{what}: a file")
    if kind == "special":
        raise OptionsError(where, f"'{path}' is not a regular file (a device or a pipe)", f"{what}: a file")
    if kind != "file":
        raise OptionsError(where, f"cannot use '{path}': {kind}", f"{what}: a readable file")
