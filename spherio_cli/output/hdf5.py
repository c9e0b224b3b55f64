"""HDF5 access (h5py is imported here and nowhere else, DESIGN.md): reading foreign HDF5 inputs such as TRENTo's
event files; spherio's own spherio.h5 (:class:`RunFile` writes it, :func:`read_surface` reads a freeze-out surface
back)."""

from __future__ import annotations

import os
from typing import Any, cast

import numpy as np

from ..errors import Position, UserError
from ..state import FreezeoutSurface


def datasets(path: str | os.PathLike[str]) -> list[str]:
    """The names of the top-level datasets of an HDF5 file (FileNotFoundError / OSError as h5py raises them)."""
    import h5py  # lazily: most runs never read HDF5, and spherio's start-up stays quick

    with h5py.File(str(path), "r") as h5:
        return [k for k in h5 if isinstance(h5[k], h5py.Dataset)]


def read_dataset(path: str | os.PathLike[str], name: str) -> tuple[np.ndarray, dict[str, object]]:
    """A top-level dataset as a numpy array (its own dtype and shape) and its attributes as a dict."""
    import h5py

    with h5py.File(str(path), "r") as h5:
        ds = h5[name]
        return np.asarray(ds[()]), dict(ds.attrs.items())


class RunFile:
    """``OUT/spherio.h5``, the numeric output of a run (DESIGN.md, output contract).

    Root attributes: spherio's version, the option file's text, the resolved configuration as JSON and the seed.
    ``/events/NNNNNN/`` holds one full event: attributes (status, impact parameter, number of SPH particles, tau0,
    ...) and sub-groups, each written by :meth:`write` as datasets named after the manual's arrays. An event group
    is written whole and the file flushed before the next event starts; its ``status`` attribute is set last
    (``ok``, ``partial`` for an --allow-partial run that stopped before a stage not built, or ``failed`` with a
    ``diagnostic``), so a reader skips a group a killed run left without one.
    """

    def __init__(self, path: str | os.PathLike[str], version: str, option_text: str, config_json: str, seed: int,
                 resume: bool = False, source: str = "", keep_partial: bool = False):
        """A new file; with ``resume`` an existing one of the same run is opened to go on (``finished``, and the
        groups of events a killed run left without a status are removed, and those of status ``partial`` unless
        ``keep_partial``: a run that is not --allow-partial computes them whole)."""
        import h5py

        self.path = str(path)
        if resume:
            self._h5 = h5py.File(self.path, "a")
            events = self._h5.require_group("events")
            for name in list(events):
                status = events[name].attrs.get("status")
                if status is None or (_text(status) == "partial" and not keep_partial):
                    del events[name]
            self._h5.flush()
            return
        self._h5 = h5py.File(self.path, "w")
        self._h5.attrs.update({"spherio_version": version, "option_file": option_text,
                               "configuration": config_json, "seed": seed,
                               "option_source": source.encode("utf-8", "backslashreplace").decode("utf-8")})
        self._h5.create_group("events")
        self._h5.flush()

    def finished(self) -> dict[int, str]:
        """Event index -> status (``ok``, ``partial`` or ``failed``) of the events in the file."""
        events = self._h5["events"]
        return {int(k): _text(events[k].attrs["status"]) for k in events if "status" in events[k].attrs}

    def event(self, index: int) -> str:
        """Create the group of full event ``index`` (0-based) and return its name."""
        name = f"events/{index:06d}"
        self._h5.create_group(name)
        return name

    def write(self, group: str, arrays: dict[str, np.ndarray], attrs: dict[str, object] | None = None) -> None:
        """Datasets (and attributes) into ``group`` (created if needed), compressed when large (gzip with shuffle),
        but for the float columns of the hadron tables (``/events/N/hadrons/FFF``: ``x``, ``p``, ``mass``). The
        positions and momenta of sampled hadrons are random to their last bits: gzip saves 4% of them, at 30 MB/s,
        which was 4 of the 10 ms a Monte Carlo freeze-out of 2900 hadrons cost in a run. Their integer columns
        (pdg, source, parent, decayed) compress well and stay compressed when large."""
        g = self._h5.require_group(group)
        hadrons = group.strip("/").split("/")[-2:-1] == ["hadrons"]  # events/N/hadrons/FFF
        for key, value in arrays.items():
            a = np.asarray(value)
            big = a.size > 4096 and not (hadrons and a.dtype.kind == "f")
            if big or not _plain(a):
                g.create_dataset(key, data=a, compression="gzip" if big else None, shuffle=big)
            else:
                _dataset(g, key, a)
        for name, item in (attrs or {}).items():
            v = np.asarray(item)
            if v.ndim == 0 and _plain(v) and name not in g.attrs:
                _attribute(g, name, v)
            else:
                g.attrs[name] = item

    def finish_event(self, group: str, status: str, **attrs: object) -> None:
        """Mark an event ``ok``, ``partial`` or ``failed`` (last, see the class docstring) and flush the file."""
        g = self._h5[group]
        g.attrs.update(attrs)
        g.attrs["status"] = status
        self._h5.flush()

    def close(self) -> None:
        self._h5.close()

    def __enter__(self) -> RunFile:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# An event's Monte Carlo freeze-outs are written as one group each, of 7 datasets and 4 attributes; h5py's
# high-level calls cost about 150 us per dataset or attribute above the library's own work, 2.1-3.4 ms per group of
# 2900 hadrons against 1.3-2.0 ms with the low-level calls below (the same HDF5 objects: types, shapes and values
# read back equal). They take the plain case: numbers and booleans, uncompressed, not empty; the rest goes through
# h5py's high-level calls.


def _plain(a: np.ndarray) -> bool:
    """A numeric or boolean array that the low-level calls write (not empty)."""
    return a.dtype.kind in "biuf" and a.size > 0


def _dataset(g: Any, name: str, a: np.ndarray) -> None:
    """The dataset ``name`` of ``a`` in group ``g``, contiguous and uncompressed, as g.create_dataset(name, data=a)."""
    import h5py

    a = np.require(a, requirements="C")  # (np.ascontiguousarray makes a 0-d array 1-d)
    space = h5py.h5s.create_simple(a.shape) if a.ndim else h5py.h5s.create(h5py.h5s.SCALAR)
    ds = h5py.h5d.create(g.id, name.encode(), h5py.h5t.py_create(a.dtype, logical=True), space)
    ds.write(h5py.h5s.ALL, h5py.h5s.ALL, a)


def _attribute(g: Any, name: str, a: np.ndarray) -> None:
    """The new scalar attribute ``name`` of ``g``, as g.attrs[name] = a."""
    import h5py

    at = h5py.h5a.create(g.id, name.encode(), h5py.h5t.py_create(a.dtype, logical=True),
                         h5py.h5s.create(h5py.h5s.SCALAR))
    at.write(np.require(a, requirements="C"))


def _event_listing(names: list[str]) -> str:
    if not names:
        return "the file holds no event"
    shown = ", ".join(names) if len(names) <= 6 else f"{', '.join(names[:3])}, ..., {', '.join(names[-2:])}"
    return f"the file holds {len(names)} event{'s' if len(names) != 1 else ''}: {shown}"


def read_event_group(path: str | os.PathLike[str], event: int, sub: str, title: str, stage: str,
                     names: tuple[str, ...], attrs: tuple[str, ...] = ()) -> tuple[dict[str, np.ndarray],
                                                                                   dict[str, object], Position]:
    """The datasets ``names`` and attributes ``attrs`` of ``/events/NNNNNN/<sub>`` of a spherio.h5 (``title``: what
    the group is, e.g. "freeze-out surface"; ``stage``: the stage that writes it). A missing or unreadable file,
    event, group, dataset or attribute is a :class:`UserError` (exit 2) naming the file and what is missing."""
    import h5py

    file = str(path)
    what = "the spherio.h5 of a 'spherio run' output folder"
    if not os.path.exists(file):
        raise UserError(Position(file), "no such file", what,
                        "run 'spherio run FILE.optns -o OUT' first, or name the folder it wrote")
    try:
        h5 = h5py.File(file, "r")
    except OSError as exc:
        raise UserError(Position(file), f"cannot read the HDF5 file ({exc})", what) from None
    with h5:
        events = h5.get("events")
        listed = sorted(k for k in events if isinstance(events[k], h5py.Group)) if isinstance(events, h5py.Group) \
            else []
        name = f"{event:06d}"
        if name not in listed:
            raise UserError(Position(file), f"no event {event} (group /events/{name}) in the file",
                            f"an existing event; {_event_listing(listed)}",
                            "choose one of them with --event N" if listed
                            else "rerun the job: no event was finished")
        group = events[name]
        where = Position(f"{file}[/events/{name}]")
        g = group.get(sub)
        if not isinstance(g, h5py.Group):
            status = group.attrs.get("status")
            state = (f"event status '{_text(status)}'" if status is not None
                     else "no status: the run was stopped during this event")
            diagnostic = group.attrs.get("diagnostic")
            if diagnostic is not None:
                state += f": {_text(diagnostic)}"
            raise UserError(where, f"the event has no {title} (group {sub} missing; {state})",
                            f"an event computed through the {stage} stage",
                            f"the run stopped before the {stage}: see ztr.data in the output folder and "
                            "'spherio check FILE.optns' for the stages not built yet")
        where = Position(f"{file}[/events/{name}/{sub}]")
        missing = [k for k in names if not isinstance(g.get(k), h5py.Dataset)]
        missing += [k for k in attrs if k not in g.attrs]
        if missing:
            raise UserError(where, f"the {sub} group lacks {', '.join(missing)}",
                            f"the datasets {', '.join(names)}" + (f" and the attributes {', '.join(attrs)}"
                                                                   if attrs else ""),
                            "rerun the job: the file may come from another version of spherio or a killed run")
        return {k: np.asarray(g[k][()]) for k in names}, dict(g.attrs), where


def read_surface(path: str | os.PathLike[str], event: int = 0) -> FreezeoutSurface:
    """The freeze-out surface of full event ``event`` (0-based) of a spherio.h5: ``/events/NNNNNN/freezeout``, one
    dataset per :meth:`FreezeoutSurface.names` (other datasets there are ignored), attributes ``dim`` and
    ``tempfzout`` (:func:`read_event_group` for the errors)."""
    arrays, attrs, where = read_event_group(path, event, "freezeout", "freeze-out surface", "freeze-out",
                                            FreezeoutSurface.names(), ("dim", "tempfzout"))
    try:
        return FreezeoutSurface(int(cast(int, attrs["dim"])), float(cast(float, attrs["tempfzout"])), **arrays)
    except (ValueError, TypeError) as exc:
        raise UserError(where, f"the freeze-out surface is malformed ({exc})", "a surface spherio wrote") from None


def readable_run(path: str | os.PathLike[str]) -> dict[str, object]:
    """The root attributes of a run's spherio.h5 for a reader (analyze, compare): a UserError while the run writing
    it is in progress (it holds the file open) or when it cannot be read as a run's."""
    from .lock import in_use_by

    holder = in_use_by(os.path.dirname(os.path.abspath(path)))
    if holder:
        raise UserError(Position(str(path)), f"the run writing it is still in progress ({holder})",
                        "the spherio.h5 of a finished run", "wait for it to finish")
    if not os.path.exists(path):
        raise UserError(Position(str(path)), "no such file", "the spherio.h5 of a 'spherio run' output folder",
                        "run 'spherio run FILE.optns -o OUT' first, or name the folder it wrote")
    identity = run_identity(path)
    if identity is None:
        raise UserError(Position(str(path)), "the file cannot be read as a run's spherio.h5 (cut short, or another "
                        "file)", "the spherio.h5 of a 'spherio run' output folder")
    return identity


def run_identity(path: str | os.PathLike[str]) -> dict[str, object] | None:
    """The root attributes of a spherio.h5 (option file text, configuration JSON, seed, version), or None when the
    file does not exist or is not a spherio.h5 (resume and merge compare them)."""
    import h5py

    if not os.path.exists(path):
        return None
    try:
        with h5py.File(str(path), "r") as h5:
            attrs = {k: (_text(v) if isinstance(v, (bytes, str)) else v) for k, v in h5.attrs.items()}
    except OSError:
        return None
    return attrs if {"option_file", "configuration", "seed"} <= set(attrs) else None


def event_groups(path: str | os.PathLike[str]) -> dict[int, str]:
    """Event index -> status of the events of a spherio.h5 that have one (finished)."""
    import h5py

    with h5py.File(str(path), "r") as h5:
        events = h5.get("events", {})
        return {int(k): _text(events[k].attrs["status"]) for k in events if "status" in events[k].attrs}


def read_hadrons(path: str | os.PathLike[str], event: int) -> list[tuple[int, dict[str, np.ndarray],
                                                                         dict[str, object]]]:
    """The hadron tables of an event, ``(freeze, arrays, attrs)`` per Monte Carlo freeze-out, in order."""
    import h5py

    with h5py.File(str(path), "r") as h5:
        group = h5.get(f"events/{event:06d}/hadrons")
        if group is None:
            return []
        return [(int(k), {n: np.asarray(group[k][n][()]) for n in group[k]}, dict(group[k].attrs))
                for k in sorted(group)]


def copy_events(sources: list[str], target: str, version: str, identity: dict[str, object]) -> list[int]:
    """``spherio merge``: every finished event group of the ``sources`` into a new spherio.h5 ``target`` with the
    root attributes ``identity``; returns the event indices, ascending. A duplicate event is a ValueError."""
    import h5py

    seen: dict[int, str] = {}
    with h5py.File(target, "w") as out:
        out.attrs.update({"spherio_version": version, "option_file": identity["option_file"],
                          "configuration": identity["configuration"], "seed": identity["seed"],
                          "option_source": identity.get("option_source", "")})
        events = out.create_group("events")
        for src in sources:
            with h5py.File(src, "r") as h5:
                for name in sorted(h5.get("events", {})):
                    group = h5["events"][name]
                    if "status" not in group.attrs:
                        continue
                    index = int(name)
                    if index in seen:
                        raise ValueError(f"event {index} is in both {seen[index]} and {src}")
                    seen[index] = src
                    h5.copy(group, events, name=name)
    return sorted(seen)


def _text(value: object) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


def read_snapshots(path: str | os.PathLike[str], event: int) -> list[tuple[float, dict[str, dict[str, np.ndarray]]]]:
    """The itrobmode snapshots of an event (``/events/NNNNNN/evolution/KKKK``): (tau, profile -> arrays), in order;
    [] when there are none."""
    import h5py

    with h5py.File(str(path), "r") as h5:
        group = h5.get(f"events/{event:06d}/evolution")
        if group is None:
            return []
        out = []
        for k in sorted(group):
            snap = group[k]
            out.append((float(snap.attrs["tau"]),
                        {name: {a: np.asarray(snap[name][a][()]) for a in snap[name]} for name in snap}))
        return out


def read_class_flow(path: str | os.PathLike[str]) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray,
                                                              tuple[int, ...], int]]:
    """v_n{2}(pT) of each centrality class of an analysis.h5 (``spherio analyze``) that has it: (label, pT edges,
    v (harmonic, bin), its error, the harmonics, the class's number of events)."""
    import h5py

    out = []
    with h5py.File(str(path), "r") as f:
        classes = f.get("classes", {})
        for label in classes:
            flow = classes[label].get("flow")
            if flow is None or "pt_edges" not in flow or "v{2}(pT)" not in flow:
                continue
            out.append((str(label), flow["pt_edges"][()], flow["v{2}(pT)"][()], flow["v{2}(pT)_err"][()],
                        tuple(int(n) for n in flow.attrs.get("harmonics", (2, 3, 4))),
                        int(classes[label].attrs.get("n_events", flow.attrs.get("n_events", 0)))))
    return out


def event_subgroups(path: str | os.PathLike[str], event: int) -> list[str]:
    """The sub-groups of an event of a spherio.h5 ([] when the event is not there)."""
    import h5py

    with h5py.File(str(path), "r") as h5:
        group = h5.get(f"events/{event:06d}")
        return sorted(group) if group is not None else []


def event_record(path: str | os.PathLike[str], event: int) -> dict[str, object]:
    """The attributes an event was written with (``/events/NNNNNN``: b, N_part, tau0, ...), without its status and
    diagnostic: what the hadron list's event header carries, for resume and merge."""
    import h5py

    with h5py.File(str(path), "r") as h5:
        g = h5[f"events/{event:06d}"]
        return {a: (_text(v) if isinstance(v, bytes) else v) for a, v in g.attrs.items()
                if a not in ("status", "diagnostic")}


def event_attributes(path: str | os.PathLike[str]) -> dict[int, dict[str, object]]:
    """Event index -> the attributes of ``/events/NNNNNN`` (status, b, ...) of the finished events of a spherio.h5,
    with ``has_hadrons`` added (the event holds a non-empty ``hadrons`` group); for ``spherio analyze``."""
    import h5py

    out: dict[int, dict[str, object]] = {}
    with h5py.File(str(path), "r") as h5:
        events = h5.get("events", {})
        for k in events:
            g = events[k]
            if not isinstance(g, h5py.Group) or "status" not in g.attrs:
                continue
            attrs = {a: (_text(v) if isinstance(v, bytes) else v) for a, v in g.attrs.items()}
            hadrons = g.get("hadrons")
            attrs["has_hadrons"] = isinstance(hadrons, h5py.Group) and len(hadrons) > 0
            out[int(k)] = attrs
    return out


def write_tables(path: str | os.PathLike[str], datasets: dict[str, tuple[np.ndarray, dict[str, object]]],
                 attrs: dict[str, object] | None = None, groups: dict[str, dict[str, object]] | None = None) -> None:
    """A new HDF5 file of datasets (name -> (array, attributes); names may hold groups, ``a/b/c``), with root
    ``attrs`` and group attributes ``groups`` (group name -> attributes); for ``spherio analyze`` (analysis.h5)."""
    import h5py

    with h5py.File(str(path), "w") as h5:
        h5.attrs.update(attrs or {})
        for name, (value, a) in datasets.items():
            ds = h5.create_dataset(name, data=np.asarray(value))
            ds.attrs.update(a)
        for name, a in (groups or {}).items():
            h5.require_group(name).attrs.update(a)
