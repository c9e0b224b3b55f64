"""``spherio merge OUT... -o ALL``: the shards (or partial runs) of one run joined into one output folder.

Every source must be a spherio output folder of the same run: the same option file text, the same configuration
(nfull apart) and the same seed; anything else is refused (exit 2) with what differs. The finished event groups are
copied into ALL/spherio.h5 (an event in two sources is refused), ALL/ztr.data collects the sources' logs, and with
``switch xell on`` the hadron list is rebuilt from the events' hadron tables, in event order: the merged folder
equals the output of the whole run computed at once.

The target is locked (``output/lock.py``) while it is written. A target that already holds a spherio.h5 is refused
unless it is one of the sources: a file of another run, one that cannot be read, or this run's events that the
sources do not carry would be overwritten. The events of the run (0 to nfull - 1) that no source has are listed and
refused (exit 2: a shard not given) unless ``allow_missing`` (``--allow-missing``: the merge of what is there, with
a warning). Nothing is written before these checks pass.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import cast

from ..errors import Position, UserError

log = logging.getLogger("spherio")


def _ranges(indices: list[int]) -> str:
    """'3, 5-7, 9' of sorted event indices."""
    runs: list[list[int]] = []
    for i in indices:
        if runs and i == runs[-1][1] + 1:
            runs[-1][1] = i
        else:
            runs.append([i, i])
    return ", ".join(f"{a}" if a == b else f"{a}-{b}" for a, b in runs)


def merge(sources: list[str], target: str, allow_missing: bool = False) -> tuple[Path, list[int]]:
    from ..output.atomic import remove_stale_parts, writable_folder
    from ..output.hdf5 import run_identity
    from ..output.lock import OutputLock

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
    where = Position(f"<output folder {target}>")
    out = writable_folder(target, where)
    with OutputLock(out, "spherio merge", where) as lock:
        lock.warn()
        stale = remove_stale_parts(out)
        if stale:
            log.warning("removed the partial files a killed command left in %s: %s", out, ", ".join(stale))
        return _merge_locked(sources, files, identity, out, allow_missing)


def _merge_locked(sources: list[str], files: list[str], identity: dict[str, object], out: Path,
                  allow_missing: bool) -> tuple[Path, list[int]]:
    from ..output.atomic import refuse_links_out, write_text
    from ..output.hdf5 import copy_events, event_groups, run_identity
    from ..version import __version__
    from . import output_names

    refuse_links_out(out, output_names(), Position(str(out / "spherio.h5")))
    existing = out / "spherio.h5"
    if existing.exists() and not any(existing.resolve() == Path(f).resolve() for f in files):
        held = run_identity(existing)
        what = ("a file that is not a readable spherio.h5" if held is None else
                f"another run ({_differs(identity, held)})" if _differs(identity, held) else
                "events of this run that are not among the sources")
        raise UserError(Position(str(existing)), f"the merge target already holds {what}",
                        "a new output folder, or the target among the sources",
                        "name another -o ALL, or add the target as a source to merge into it")
    nfull = int(json.loads(str(identity["configuration"])).get("nfull", 0))
    seen: dict[int, str] = {}
    for f in files:
        for i in event_groups(f):
            if i in seen:
                raise UserError(Position("<merge>"), f"event {i} is in both {seen[i]} and {f}",
                                "shards that share no event", "merge each shard once")
            seen[i] = f
    have = sorted(seen)
    missing = sorted(set(range(nfull)) - set(have))
    if missing:
        text = f"{len(missing)} of the run's {nfull} events are in none of the sources: {_ranges(missing)}"
        if not allow_missing:
            raise UserError(Position("<merge>"), text, "every shard of the run (spherio run --shard K/N)",
                            "add the missing shards, or --allow-missing to merge what is there")
        log.warning("%s (--allow-missing: merged without them)", text)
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
