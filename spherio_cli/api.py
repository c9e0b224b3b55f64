"""spherio as a library (docs/api.md): one full event as numpy arrays in a notebook, and a run's spherio.h5 read
back into the same objects.

- :func:`run_event` ``(config, index)``: computes full event ``index`` of a configuration in memory, through the
  stages the job asks for (the IC, the hydro with the freeze-out beside it, the emission ``nfreeze`` times, HBT),
  and returns an :class:`EventData`. It writes no file: the hadron list (``switch xell on``), the freeze-out
  table (``write fzoutTable``), the itrobmode profiles and the HBT tables are left out. Event ``index`` is the same,
  array for array, as event ``index`` of ``spherio run`` with the same options and seed (its random numbers come
  from the seed and the index alone). The EOS is built once and kept for the next call with the same EOS options.
- :func:`open_run` ``(OUT)``: a :class:`RunData` over ``OUT/spherio.h5``; ``run.event(k)`` is an :class:`EventData`
  read from the file, with the same fields.

An :class:`EventData` holds what a physicist looks at: the SPH particles at tau0 (``ic``, an
:class:`~spherio_cli.state.SPHState`), the freeze-out surface (``surface``, a
:class:`~spherio_cli.state.FreezeoutSurface`), the hadrons of each Monte Carlo freeze-out (``hadrons``, a list of
:class:`~spherio_cli.state.HadronList`, as ``idecaymode`` keeps them), the event's observables (``observables``,
an :class:`~spherio_cli.emission.observables.Observables`: dN/deta, dN/dy, <pT>, spectra), the HBT radii
(``hbt``, a :class:`~spherio_cli.hbt.fit.HBTResult`) and the event's attributes (``attrs``: b, N_part, tau0, ...).
A stage the job does not run leaves its field None (empty for ``hadrons``).
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

if TYPE_CHECKING:
    from .emission.observables import Observables
    from .hbt.fit import HBTResult
    from .options.config import Config
    from .pipeline import RunContext
    from .state import FreezeoutSurface, HadronList, SPHState


@dataclass
class EventData:
    """One full event as numpy arrays (module docstring). ``status``: ``ok``, or ``failed`` with the numerical
    ``diagnostic`` (then only ``attrs`` and the fields of the stages before the failure are there)."""

    index: int
    status: str
    attrs: dict[str, object] = field(default_factory=dict)
    ic: SPHState | None = None
    surface: FreezeoutSurface | None = None
    hadrons: list[HadronList] = field(default_factory=list)
    observables: Observables | None = None
    hbt: HBTResult | None = None
    diagnostic: str = ""


_EOS: dict[str, Any] = {}
"""The EOS :func:`run_event` built last, by the options it was built from (one kept: a notebook's next event)."""


def run_event(config: Config, index: int = 0) -> EventData:
    """Full event ``index`` (0-based) of ``config``, computed in memory (module docstring). A seed of -1 is drawn
    here, as ``spherio run`` does, and given in ``attrs["seed"]``. A job that asks for physics that is not built
    raises :class:`~spherio_cli.errors.NotAvailableError`, bad input a :class:`~spherio_cli.errors.UserError`;
    a numerical failure of the event gives ``status == "failed"`` with its diagnostic."""
    from . import pipeline
    from .errors import NumericalError

    if int(config.run.seed) == -1:
        import secrets

        config = config.replace("drawn by run_event", seed=secrets.randbits(63))
    config = config.replace("run_event: no files", xell=False, write_fzouttable=False)
    context = pipeline.RunContext()
    stages = _set_up(config, context)
    # a Recorder as in a run: the stages then do exactly what they do there (it is dropped with the event)
    event = pipeline.Event(int(index), pipeline.event_rng(int(config.run.seed), int(index)), pipeline.Recorder())
    try:
        for name in stages:
            pipeline.EVENT_RUNNERS[name](config, context, event)
        status, diagnostic = "ok", ""
    except NumericalError as exc:
        status, diagnostic = "failed", str(exc)
    p = event.products
    return EventData(int(index), status, {**event.attrs, "seed": int(config.run.seed)},
                     ic=p.ic.state if p.ic is not None else None, surface=p.freezeout, hadrons=list(p.hadrons),
                     observables=p.observables, hbt=p.hbt, diagnostic=diagnostic)


def _set_up(config: Config, context: RunContext) -> list[str]:
    """``pipeline.set_up`` for ``config`` into ``context`` (the IC's checks, the EOS), the EOS taken from the last
    call when it was built from the same options; the per-event stages, in order."""
    from . import pipeline
    from .plan import plan

    runnable, _ = plan(config)
    key = json.dumps({**{k: getattr(config.eos, k) for k in config.eos.__dataclass_fields__},
                      "widths": bool(config.emission.widths), "where": str(config.settings["usereos"].where)},
                     default=str, sort_keys=True)
    if "eos" in runnable and key in _EOS:
        context.eos = _EOS[key]
        runnable = [n for n in runnable if n != "eos"]
    stages = pipeline.set_up(config, context, runnable)
    if context.eos is not None:
        _EOS.clear()
        _EOS[key] = context.eos
    return stages


@dataclass
class RunData:
    """A run's ``OUT/spherio.h5`` (:func:`open_run`): its configuration (``configuration``, the resolved options as
    a dict; ``option_file``, the text it was read from; ``seed``), its events' statuses (``events``: index ->
    ``ok``, ``failed`` or ``partial``), and :meth:`event` to read one."""

    path: Path
    configuration: dict[str, Any]
    option_file: str
    seed: int
    events: dict[int, str]

    def event(self, index: int) -> EventData:
        """Full event ``index`` read from the file (a UserError when it has none: the message lists them)."""
        from .emission.observables import Observables
        from .errors import Position, UserError
        from .hbt.fit import HBTResult
        from .output.hdf5 import read_hadrons, read_surface
        from .state import HadronList, SPHState

        k = int(index)
        if k not in self.events:
            raise UserError(Position(str(self.path)), f"no finished event {k} in the file",
                            f"one of its events {sorted(self.events)}")
        groups = _groups(self.path, k)
        attrs = dict(groups[""][1])
        data = EventData(k, str(attrs.pop("status")), attrs, diagnostic=str(attrs.pop("diagnostic", "")))
        conf = self.configuration
        if "ic" in groups:
            a, ga = groups["ic"]
            data.ic = SPHState(float(cast(float, ga["tau"])), np.column_stack([a["xx"], a["yy"], a["et"]]),
                               np.column_stack([a["ux"], a["uy"], a["ue"]]), a["sn"], a["br"], a["sr"], a["qr"],
                               _dimension(conf), float(conf["hxy"]), float(conf["het"]), ident=a["ident"])
        if "freezeout" in groups:
            data.surface = read_surface(self.path, k)
        data.hadrons = [HadronList(**{n: v for n, v in arrays.items() if n in HadronList.__dataclass_fields__})
                        for _, arrays, _ in read_hadrons(self.path, k)]
        if "observables" in groups:
            data.observables = Observables.from_arrays(*groups["observables"])
        if "hbt" in groups:
            a, ga = groups["hbt"]
            data.hbt = HBTResult(**{n: a[n] for n in HBTResult.ARRAYS}, m=float(cast(float, ga["m"])),
                                 settings={n: v for n, v in ga.items() if n != "m"})
        return data

    def __iter__(self) -> Iterator[EventData]:
        """The events of status ``ok``, in order."""
        for index in sorted(i for i, s in self.events.items() if s == "ok"):
            yield self.event(index)

    def __len__(self) -> int:
        return len(self.events)


def open_run(out: str | os.PathLike[str]) -> RunData:
    """The run in the output folder ``out`` (or its spherio.h5 named directly); a folder whose run is still going
    on, or a file that is not a run's, is a :class:`~spherio_cli.errors.UserError` (the errors of ``spherio
    analyze``)."""
    from .output.hdf5 import event_groups, readable_run

    folder = Path(out)
    path = folder / "spherio.h5" if folder.is_dir() else folder
    identity = readable_run(path)
    return RunData(path, json.loads(str(identity.get("configuration", "{}"))), str(identity.get("option_file", "")),
                   int(cast(int, identity.get("seed", -1))), event_groups(path))


def _dimension(conf: dict[str, Any]) -> int:
    return int(str(conf.get("idimension", 3)).lstrip("0") or 0)


def _groups(path: Path, index: int) -> dict[str, tuple[dict[str, np.ndarray], dict[str, object]]]:
    """The datasets and attributes of ``/events/N`` ("") and of its groups ic, observables and hbt, in one read
    (the surface and the hadron tables have their readers in output/hdf5.py); a group the event lacks is left out."""
    import h5py

    def text(v: object) -> object:
        return v.decode("utf-8", "replace") if isinstance(v, bytes) else v

    out = {}
    with h5py.File(path, "r") as h5:
        event = h5[f"events/{int(index):06d}"]
        for sub in ("", "ic", "observables", "hbt", "freezeout"):
            g = event if not sub else event.get(sub)
            if isinstance(g, h5py.Group):
                arrays = {} if sub in ("", "freezeout") else \
                    {k: np.asarray(g[k][()]) for k in g if isinstance(g[k], h5py.Dataset)}
                out[sub] = (arrays, {k: text(v) for k, v in g.attrs.items()})
    return out


__all__ = ["EventData", "RunData", "open_run", "run_event"]
