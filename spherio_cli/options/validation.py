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
    ico = settings["ico"]
    if ico.value is not None and not v["skip_icotable"]:
        _must_be_file(ico.value, ico, "the .ico file of the initial conditions")  # type: ignore[arg-type]


def _must_be_file(path: Path, setting: Setting, what: str) -> None:
    where = setting.where or Position("<defaults>")
    kind = file_kind(path)
    if kind == "missing":
        raise OptionsError(where, f"'{path}' does not exist", f"{what}: an existing file", _nearby_file(path))
    if kind == "folder":
        raise OptionsError(where, f"'{path}' is a folder", f"{what}: a file")
    if kind == "special":
        raise OptionsError(where, f"'{path}' is not a regular file (a device or a pipe)", f"{what}: a file")
    if kind != "file":
        raise OptionsError(where, f"cannot use '{path}': {kind}", f"{what}: a readable file")
