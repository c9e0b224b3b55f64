"""``spherio merge OUT... -o ALL``: the shards (or partial runs) of one run joined into one output folder.

Every source must be a spherio output folder of the same run: the same option file text, the same configuration
(nfull apart) and the same seed; anything else is refused (exit 2) with what differs. The finished event groups are
copied into ALL/spherio.h5 (an event in two sources is refused), ALL/ztr.data collects the sources' logs, and with
``switch xell on`` the hadron list is rebuilt from the events' hadron tables, in event order: the merged folder
equals the output of the whole run computed at once.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import cast

from ..errors import Position, UserError


def merge(sources: list[str], target: str) -> tuple[Path, list[int]]:
    from ..output.atomic import writable_folder, write_text
    from ..output.hdf5 import copy_events, run_identity
    from ..version import __version__

    if not sources:
        raise UserError(Position("<merge>"), "no output folder to merge", "spherio merge OUT... -o ALL")
    files = []
    identity = None
    first = ""
    for src in sources:
        path = Path(src) / "spherio.h5" if Path(src).is_dir() else Path(src)
        found = run_identity(path)
        if found is None:
            raise UserError(Position(str(path)), "not a spherio.h5 of a run", "an output folder of 'spherio run'")
        if identity is None:
            identity, first = found, str(path)
        else:
            why = _differs(identity, found)
            if why:
                raise UserError(Position(str(path)), f"another run than {first} ({why})",
                                "output folders of one run (one option file and seed, e.g. its --shard K/N)",
                                "merge the shards of one run only")
        files.append(str(path))
    assert identity is not None  # sources is not empty (checked above)
    out = writable_folder(target, Position(f"<output folder {target}>"))
    try:
        events = copy_events(files, str(out / "spherio.h5.part"), __version__, identity)
    except ValueError as exc:
        raise UserError(Position("<merge>"), str(exc), "shards that share no event",
                        "merge each shard once") from None
    (out / "spherio.h5.part").replace(out / "spherio.h5")
    logs = [f"spherio merge of {len(files)} output folders: {', '.join(sources)}; {len(events)} events\n"]
    for src in files:
        ztr = Path(src).with_name("ztr.data")
        if ztr.is_file():
            logs.append(f"\n===== {ztr} =====\n" + ztr.read_text(encoding="utf-8", errors="replace"))
    write_text(out / "ztr.data", "".join(logs))
    settings = json.loads(str(identity["configuration"]))
    if settings.get("xell"):
        from ..output.xell import FILENAMES, WRITERS
        from . import replay_hadrons

        code = int(settings.get("ifzlistfmt", 1))
        meta = {"spherio_version": __version__, "option_file": str(identity.get("option_source", "")),
                "seed": int(cast(int, identity["seed"])),
                "nfull": int(settings.get("nfull", 0)), "nfreeze": int(settings.get("nfreeze", 0))}
        writer = WRITERS[code](out / FILENAMES[code], meta)
        for index in events:
            replay_hadrons(out / "spherio.h5", index, writer)
        writer.close()
    return out, events


def _differs(a: dict[str, object], b: dict[str, object]) -> str:
    if a["option_file"] != b["option_file"]:
        return "another option file"
    if int(a["seed"]) != int(b["seed"]):  # type: ignore[call-overload]
        return f"seed {b['seed']} instead of {a['seed']}"
    ca, cb = json.loads(str(a["configuration"])), json.loads(str(b["configuration"]))
    for c in (ca, cb):
        c.pop("nfull", None)
        c.pop("seed", None)
    if ca != cb:
        return "other settings (" + ", ".join(sorted(k for k in set(ca) | set(cb) if ca.get(k) != cb.get(k))[:5]) + ")"
    return ""
