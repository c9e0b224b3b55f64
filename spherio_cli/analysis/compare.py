"""``spherio compare OUT``: a run's hadron observables beside published RHIC and LHC data (docs/compare.md).

The data (``DATA``, spherio_cli/analysis/data/*.csv) are tables typed in from the papers, one file per table of a
paper, each with its citation and the table it came from in its header (:func:`read_table` reads and checks one;
the format is in docs/compare.md). A run is compared with the tables of its collision system and energy (the
nuclei and ecms of its option file, the energy within 1%).

Centrality. An event's centrality is the fraction of the inelastic cross-section of the run's own Glauber model
at impact parameters below its b (:func:`~spherio_cli.ic.glauber_nuclei.centrality_percent`: the b-sharp
centrality of the IC spherio drew the event from), and the run's centrality window that of its bminim, bmaxim.
A data class [lo, hi] is compared when the run's window covers at least ``COVER`` of it and some of the run's
events lie in it; the model is the average over those events. ``centrality="A-B"`` declares the run's class
instead (an IC without impact parameters, e.g. a TRENTo or .ico file): every event then counts for each data class
the window A-B covers.

The model, per observable (the error: the spread over the events / sqrt(N); zero for one event, so a class with
one event has the data's error alone in its pull):

- ``dndeta``: charged dN/deta; against centrality averaged over the table's |eta| window (its ``window``), against
  eta at the data's points (linear between the centres of the run's bins of 0.5);
- ``dndy``, ``mean_pt``: dN/dy and <pT> at |y| < 0.5 of pi+, pi-, K+, K-, p, pbar (``pi``, ``K``: the mean of the
  two charges; <pT> weighted by the yields);
- ``v2_2``, ``v2_4``: v2{2}, v2{4} of charged hadrons from Q-cumulants (:mod:`~spherio_cli.analysis.flow`, the
  samplings of a full event merged, jackknife errors over full events) in the table's |eta| and pT window; against
  pT at the data's points between the centres of the flow bins;
- ``r_out``, ``r_side``, ``r_long``, ``lambda``: the HBT radii of the run (``switch ihbt on``), averaged over the
  events, at the data's k_T between the run's K_T points.

Each compared point is a :class:`Point`: model and data with their errors (the data's: statistical and systematic
in quadrature) and the pull (model - data) / sqrt(model error^2 + data error^2). ``compare`` writes
``FOLDER/compare.csv`` and one overlay picture per table, ``FOLDER/<table>.png``; what could not be compared and why
is in the result's ``skipped``.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import Position, UserError
from .flow import FlowConfig

DATA = Path(__file__).with_name("data")
"""The shipped data tables."""

COVER = 0.8
"""The fraction of a data class the run's centrality window must cover for the class to be compared."""

HEADER = ("experiment", "reference", "doi", "arxiv", "table", "source", "system", "sqrt_s_nn_gev", "x", "window",
          "errors")
"""The header keys every data table has (``# key: value`` lines; ``note`` is optional)."""

COLUMNS = ("observable", "particle", "c_lo", "c_hi", "x", "value", "stat", "sys")
"""The columns of a data table, in this order."""

OBSERVABLES = {"dndeta": ("dN_ch/deta", ""), "dndy": ("dN/dy", ""), "mean_pt": ("<pT>", "GeV"),
               "v2_2": ("v2{2}", ""), "v2_4": ("v2{4}", ""), "r_out": ("R_out", "fm"), "r_side": ("R_side", "fm"),
               "r_long": ("R_long", "fm"), "lambda": ("lambda", "")}
"""Observable name -> (label, unit)."""

HBT = ("r_out", "r_side", "r_long", "lambda")
PARTICLES = ("charged", "pi+", "pi-", "K+", "K-", "p", "pbar", "pi", "K")
X_AXES = {"centrality": "centrality [%]", "eta": "eta", "pt": "p_T [GeV]", "kt": "k_T [GeV]"}
SYSTEMS = {"Au+Au": (79, 197), "Pb+Pb": (82, 208), "Cu+Cu": (29, 63), "U+U": (92, 238), "Xe+Xe": (54, 129)}
"""System name of a table -> (Z, A) of both nuclei."""

_ALLOWED = {"dndeta": {"charged"}, "dndy": set(PARTICLES) - {"charged"}, "mean_pt": set(PARTICLES) - {"charged"},
            "v2_2": {"charged"}, "v2_4": {"charged"}, "r_out": {"pi", "pi+", "pi-"}, "r_side": {"pi", "pi+", "pi-"},
            "r_long": {"pi", "pi+", "pi-"}, "lambda": {"pi", "pi+", "pi-"}}
_X_OF = {"dndeta": {"centrality", "eta"}, "dndy": {"centrality"}, "mean_pt": {"centrality"},
         "v2_2": {"centrality", "pt"}, "v2_4": {"centrality", "pt"}, "r_out": {"kt"}, "r_side": {"kt"},
         "r_long": {"kt"}, "lambda": {"kt"}}


@dataclass(frozen=True)
class Row:
    """One published point: ``value`` +- ``stat`` (statistical) +- ``sys`` (systematic) of ``observable`` for
    ``particle`` in the centrality class [c_lo, c_hi] %, at ``x`` (None against centrality)."""

    observable: str
    particle: str
    c_lo: float
    c_hi: float
    x: float | None
    value: float
    stat: float
    sys: float

    @property
    def error(self) -> float:
        return math.hypot(self.stat, self.sys)


@dataclass(frozen=True)
class DataTable:
    """A data file: its name (the file's stem), header and rows."""

    name: str
    meta: dict[str, str]
    rows: tuple[Row, ...]

    @property
    def system(self) -> tuple[int, int]:
        return SYSTEMS[self.meta["system"]]

    @property
    def sqrt_s(self) -> float:
        return float(self.meta["sqrt_s_nn_gev"])

    @property
    def x(self) -> str:
        return self.meta["x"]

    @property
    def citation(self) -> str:
        return f"{self.meta['experiment']}, {self.meta['reference']}, {self.meta['table']}"

    @property
    def eta_max(self) -> float | None:
        """The |eta| (or |y|) window of the measurement from the header's ``window`` ("|eta| < 0.8, ...")."""
        m = re.search(r"\|\s*(?:eta|y)\s*\|\s*<\s*([0-9.]+)", self.meta["window"])
        return float(m.group(1)) if m else None

    @property
    def pt_range(self) -> tuple[float, float] | None:
        """The pT range [GeV] of the measurement from the header's ``window`` ("0.15 < pT < 2 GeV")."""
        m = re.search(r"([0-9.]+)\s*<\s*p_?T\s*<\s*([0-9.]+)", self.meta["window"])
        return (float(m.group(1)), float(m.group(2))) if m else None


class TableError(ValueError):
    """A data file that does not follow the format (the message names the file and line)."""


def read_table(path: str | os.PathLike[str]) -> DataTable:
    """A data table (module docstring; the format: docs/compare.md), checked: every header key, the columns,
    numbers, 0 <= c_lo < c_hi <= 100, errors >= 0, x given unless the table is against centrality, the observable,
    particle and x axis known and consistent. A :class:`TableError` names the file and line of what is wrong."""
    p = Path(path)
    meta: dict[str, str] = {}
    rows: list[Row] = []
    header_line = 0
    lines = p.read_text(encoding="utf-8").splitlines()

    def fail(n: int, what: str) -> TableError:
        return TableError(f"{p}:{n}: {what}")

    for n, line in enumerate(lines, 1):
        if line.startswith("#"):
            key, sep, text = line[1:].partition(":")
            if sep and key.strip() in (*HEADER, "note"):
                meta[key.strip()] = text.strip()
            continue
        if not header_line:
            if tuple(c.strip() for c in line.split(",")) != COLUMNS:
                raise fail(n, f"the column line must be {','.join(COLUMNS)}, not '{line}'")
            header_line = n
            missing = [k for k in HEADER if not meta.get(k)]
            if missing:
                raise fail(n, f"the header lacks '# {missing[0]}: ...' (every table has {', '.join(HEADER)})")
            if meta["system"] not in SYSTEMS:
                raise fail(n, f"system '{meta['system']}' is not one of {', '.join(SYSTEMS)}")
            if meta["x"] not in X_AXES:
                raise fail(n, f"x '{meta['x']}' is not one of {', '.join(X_AXES)}")
            try:
                float(meta["sqrt_s_nn_gev"])
            except ValueError:
                raise fail(n, f"sqrt_s_nn_gev '{meta['sqrt_s_nn_gev']}' is not a number") from None
            continue
        if not line.strip():
            raise fail(n, "a blank line inside the data")
        cells = next(csv.reader(io.StringIO(line)))
        if len(cells) != len(COLUMNS):
            raise fail(n, f"{len(cells)} cells, not {len(COLUMNS)}")
        obs, part = cells[0].strip(), cells[1].strip()
        if obs not in OBSERVABLES:
            raise fail(n, f"observable '{obs}' is not one of {', '.join(OBSERVABLES)}")
        if part not in _ALLOWED[obs]:
            raise fail(n, f"particle '{part}' for {obs}: one of {', '.join(sorted(_ALLOWED[obs]))}")
        if meta["x"] not in _X_OF[obs]:
            raise fail(n, f"{obs} against {meta['x']}: spherio compares it against {', '.join(sorted(_X_OF[obs]))}")
        try:
            c_lo, c_hi, value, stat, sys_ = (float(cells[i]) for i in (2, 3, 5, 6, 7))
            x = float(cells[4]) if cells[4].strip() else None
        except ValueError:
            raise fail(n, f"a cell that is not a number in '{line}'") from None
        if not 0.0 <= c_lo < c_hi <= 100.0:
            raise fail(n, f"centrality class {c_lo:g}-{c_hi:g}: 0 <= c_lo < c_hi <= 100")
        if not all(math.isfinite(v) for v in (value, stat, sys_)) or stat < 0.0 or sys_ < 0.0:
            raise fail(n, "value and errors must be finite numbers, the errors >= 0")
        if stat == 0.0 and sys_ == 0.0:
            raise fail(n, "a point without an error (stat and sys both 0): its pull would be undefined")
        if (x is None) != (meta["x"] == "centrality"):
            raise fail(n, "x is empty exactly when the table is against centrality")
        rows.append(Row(obs, part, c_lo, c_hi, x, value, stat, sys_))
    if not rows:
        raise fail(len(lines), "no data rows")
    return DataTable(p.stem, meta, tuple(rows))


def data_tables(folder: str | os.PathLike[str] = DATA) -> list[DataTable]:
    """Every table of ``folder`` (the shipped data by default), by file name."""
    return [read_table(p) for p in sorted(Path(folder).glob("*.csv"))]


# --- the run ------------------------------------------------------------------------------------------------------


@dataclass
class RunEvents:
    """What ``compare`` needs of one run or several of one system (:meth:`merged`): the system, energy and the
    runs' centrality windows, and per finished event its centrality, its run's window, observables, flow rows (one
    list per flow selection) and HBT radii."""

    system: tuple[int, int, int, int]  # Z, A of the projectile, Z, A of the target
    sqrt_s: float
    windows: list[tuple[float, float]]  # each run's centrality window [%]
    declared: np.ndarray  # per event: its run's window was declared (--centrality), the event has no centrality
    window_of: np.ndarray  # per event: the index of its run's window
    cent: np.ndarray
    obs: list = field(default_factory=list)  # Observables per event (None: an event without hadrons)
    flow_rows: dict[tuple, list] = field(default_factory=dict)  # FlowConfig key -> rows per event
    hbt: list = field(default_factory=list)  # per event: dict of arrays or None

    @classmethod
    def merged(cls, runs: Sequence[RunEvents]) -> RunEvents:
        """The events of several runs of one system and energy as one set (each keeps its run's window)."""
        first = runs[0]
        offsets = np.cumsum([0] + [len(r.windows) for r in runs[:-1]])
        return cls(first.system, first.sqrt_s, [w for r in runs for w in r.windows],
                   np.concatenate([r.declared for r in runs]),
                   np.concatenate([r.window_of + k for r, k in zip(runs, offsets, strict=True)]),
                   np.concatenate([r.cent for r in runs]), [o for r in runs for o in r.obs],
                   {key: [x for r in runs for x in r.flow_rows[key]] for key in first.flow_rows},
                   [h for r in runs for h in r.hbt])


def _flow_key(table: DataTable) -> tuple[float, float, float]:
    eta = table.eta_max if table.eta_max is not None else 0.8
    pt = table.pt_range if table.pt_range is not None else (0.2, 5.0)
    return (eta, pt[0], pt[1])


def _flow_config(key: tuple[float, float, float]) -> FlowConfig:
    """The v2 selection of a table's window (``_flow_key``): |eta| < key[0], key[1] < pT < key[2] GeV."""
    return FlowConfig(harmonics=(2,), window=key[0], ref_pt=key[1:], gap=0.0)


def run_of(out: str | os.PathLike[str]) -> tuple[Path, dict[str, object], tuple[int, int, int, int], float]:
    """The spherio.h5 of the run in ``out`` (its folder or the file), its configuration, (Z, A) of both nuclei and
    sqrt(s_NN) [GeV]; a UserError where there is no finished run."""
    from ..output.hdf5 import readable_run

    folder = Path(out)
    h5 = folder / "spherio.h5" if folder.is_dir() or not folder.suffix else folder
    if not h5.is_file():
        raise UserError(Position(str(h5)), "no spherio.h5 of a 'spherio run' here",
                        "the output folder of 'spherio run' (or its spherio.h5)",
                        "run 'spherio run FILE.optns -o OUT' first, or name the folder it wrote")
    identity = readable_run(h5)
    conf = json.loads(str(identity.get("configuration", "{}")))
    system = tuple(int(conf.get(k, d)) for k, d in (("laproj", 79), ("maproj", 197), ("latarg", 79),
                                                      ("matarg", 197)))
    return h5, conf, system, float(conf.get("ecms", 200.0))  # type: ignore[return-value]


def read_run(out: str | os.PathLike[str], tables: Sequence[DataTable], centrality: str | None = None) -> RunEvents:
    """The finished events of ``OUT/spherio.h5`` (or that file itself), with the flow rows the ``tables`` need."""
    from ..ic.glauber_nuclei import centrality_percent
    from ..options.centrality import parse_range
    from ..output.hdf5 import event_attributes, event_subgroups, read_event_group
    from .analyze import read_full_events
    from .flow import event_rows

    h5, conf, system, sqrt_s = run_of(out)
    found = event_attributes(h5)
    has_hbt = {i for i, a in found.items() if a.get("status") == "ok" and "hbt" in event_subgroups(h5, i)}
    chosen = sorted(i for i, a in found.items() if a.get("status") == "ok" and (a.get("has_hadrons") or i in has_hbt))
    if not chosen:
        raise UserError(Position(str(h5)), f"no event with status ok and hadrons or HBT radii (of {len(found)} "
                        "finished)", "a run through the hadron emission stage (or switch ihbt on)",
                        "see ztr.data in the output folder")
    b = np.array([float(found[i].get("b", np.nan)) for i in chosen])  # type: ignore[arg-type]
    if centrality is not None:
        window = parse_range(centrality, Position("<--centrality>"), 100.0, "0-5")
        cent, declared = np.full(b.size, np.nan), True
    else:
        if not np.all(np.isfinite(b)):
            raise UserError(Position(str(h5)), "events without an impact parameter (an IC from a file?)",
                            "events with b, or the run's class declared",
                            "give the run's centrality class: spherio compare OUT --centrality 0-5")
        a_p, a_t = system[1], system[3]
        b_window = [float(conf.get("bminim", 0.0)), float(conf.get("bmaxim", 20.0))]  # type: ignore[arg-type]
        lo_hi = centrality_percent(a_p, a_t, sqrt_s, b_window)
        window = (float(lo_hi[0]), float(lo_hi[1]))
        cent, declared = centrality_percent(a_p, a_t, sqrt_s, b), False
    two_d = str(conf.get("idimension", "3")).lstrip("0") == "2"
    ywin = float(conf.get("ywindow", 1.0)) if two_d else None  # type: ignore[arg-type]
    keys = {_flow_key(t) for t in tables if any(r.observable in ("v2_2", "v2_4") for r in t.rows)}
    configs = {k: _flow_config(k) for k in keys}
    run = RunEvents(system, sqrt_s, [window], np.full(b.size, declared), np.zeros(b.size, np.int64), cent)
    run.flow_rows = {k: [] for k in configs}
    with_hadrons = [i for i in chosen if found[i].get("has_hadrons")]
    read = dict(zip(with_hadrons, read_full_events(h5, with_hadrons, ywin), strict=True))
    for i in chosen:
        obs, particles = read.get(i, (None, None))
        run.obs.append(obs)
        for k, cfg in configs.items():
            run.flow_rows[k].append(None if particles is None else event_rows(particles, cfg)[0])
        if i in has_hbt:
            names = ("kt", "lam", "lam_err", "r_out", "r_out_err", "r_side", "r_side_err", "r_long", "r_long_err")
            arrays, _, _ = read_event_group(h5, i, "hbt", "HBT radii", "HBT", names)
            run.hbt.append(arrays)
        else:
            run.hbt.append(None)
    return run


# --- model against data -------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Point:
    """One compared point: the data row, the model's value and error over ``n_events`` events, and the pull."""

    table: str
    row: Row
    model: float
    model_error: float
    n_events: int

    @property
    def pull(self) -> float:
        err = math.hypot(self.model_error, self.row.error)
        return (self.model - self.row.value) / err if err > 0.0 else float("nan")

    def csv_row(self) -> list[object]:
        r = self.row
        return [self.table, r.observable, r.particle, f"{r.c_lo:g}", f"{r.c_hi:g}", "" if r.x is None else f"{r.x:g}",
                f"{self.model:.6g}", f"{self.model_error:.3g}", f"{r.value:.6g}", f"{r.error:.3g}",
                f"{self.pull:.3f}", self.n_events]


CSV_HEADER = ["table", "observable", "particle", "c_lo", "c_hi", "x", "model", "model_err", "data", "data_err",
              "pull", "n_events"]


def _mean_err(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean over events (axis 0) and the spread / sqrt(N) (0 for one event)."""
    n = values.shape[0]
    mean = values.mean(axis=0)
    return mean, (values.std(axis=0, ddof=1) / math.sqrt(n) if n > 1 else np.zeros_like(mean))


def _species(particle: str) -> tuple[str, ...]:
    return {"pi": ("pi+", "pi-"), "K": ("K+", "K-")}.get(particle, (particle,))


def _at(x: np.ndarray, grid: np.ndarray, values: np.ndarray) -> np.ndarray:
    """``values`` (events x grid) linear in ``grid`` at the points ``x`` (NaN outside the grid)."""
    return np.array([np.interp(x, grid, v, left=np.nan, right=np.nan) for v in values])


def _model(table: DataTable, rows: list[Row], idx: np.ndarray, run: RunEvents) -> tuple[np.ndarray, np.ndarray, str]:
    """The model at ``rows`` (one observable, particle and class) from the events ``idx``: values, errors and why
    a point has none (NaN values)."""
    from .calibration import window_mean
    from .flow import combine

    r0 = rows[0]
    obs = [run.obs[j] for j in idx]
    nan = np.full(len(rows), np.nan)
    if r0.observable == "dndeta" and table.x == "centrality":
        eta = table.eta_max
        if eta is None:
            return nan, nan, f"no |eta| window in the table's window '{table.meta['window']}'"
        try:
            per = np.array([[window_mean(o.eta_edges, o.dndeta, eta)] for o in obs])
        except ValueError:
            return nan, nan, f"the run's eta bins have no edges at +-{eta:g}"
    elif r0.observable == "dndeta":
        x = np.array([r.x for r in rows], dtype=float)
        per = np.array([np.interp(x, 0.5 * (o.eta_edges[1:] + o.eta_edges[:-1]), o.dndeta, left=np.nan,
                                  right=np.nan) for o in obs])
    elif r0.observable == "dndy":
        per = np.array([[np.mean([o.mid[f"{s} dN/dy |y|<0.5"] for s in _species(r0.particle)])] for o in obs])
    elif r0.observable == "mean_pt":
        sp = _species(r0.particle)
        counts = np.array([[o.mid[f"{s} dN/dy |y|<0.5"] for s in sp] for o in obs])
        mpt = np.array([[o.mean_pt[s] for s in sp] for o in obs])
        w = counts.sum()
        if w <= 0.0:
            return nan, nan, f"no {r0.particle} at |y| < 0.5"
        per_event = (mpt * counts).sum(axis=1) / np.maximum(counts.sum(axis=1), 1e-300)
        err = float(per_event.std(ddof=1) / math.sqrt(len(obs))) if len(obs) > 1 else 0.0
        return np.array([(mpt * counts).sum() / w]), np.array([err]), ""
    elif r0.observable in ("v2_2", "v2_4"):
        key = _flow_key(table)
        cfg = _flow_config(key)
        res = combine([run.flow_rows[key][j] for j in idx], cfg)
        name = "v{2}" if r0.observable == "v2_2" else "v{4}"
        if table.x == "centrality":
            v, e = res.get(name, 2)
            return np.array([float(v)]), np.array([float(e) if np.isfinite(e) else 0.0]), \
                "" if np.isfinite(v) else f"{name} undefined (the cumulant has the wrong sign)"
        v, e = res.get(f"{name}(pT)", 2)
        centres = 0.5 * (cfg.pt_edges[1:] + cfg.pt_edges[:-1])
        x = np.array([r.x for r in rows], dtype=float)
        val = np.interp(x, centres, v, left=np.nan, right=np.nan)
        err = np.interp(x, centres, np.where(np.isfinite(e), e, 0.0), left=np.nan, right=np.nan)
        return val, err, "outside the flow bins or undefined"
    else:  # HBT
        hbt = [run.hbt[j] for j in idx]
        name = "lam" if r0.observable == "lambda" else r0.observable
        x = np.array([r.x for r in rows], dtype=float)
        per = np.array([np.interp(x, h["kt"], h[name], left=np.nan, right=np.nan) for h in hbt])
        if len(hbt) == 1:
            err = np.interp(x, hbt[0]["kt"], hbt[0][f"{name}_err"], left=np.nan, right=np.nan)
            return per[0], np.where(np.isfinite(err), err, 0.0), "outside the run's K_T range"
    mean, spread = _mean_err(per)
    return mean.ravel(), spread.ravel(), "outside the run's range"


def _overlap(a: tuple[float, float], b: tuple[float, float]) -> float:
    return max(0.0, min(a[1], b[1]) - max(a[0], b[0]))


def _covered(cls: tuple[float, float], windows: Sequence[tuple[float, float]]) -> float:
    """The length of the class [lo, hi] inside the union of the windows."""
    cuts = sorted((max(lo, cls[0]), min(hi, cls[1])) for lo, hi in windows if min(hi, cls[1]) > max(lo, cls[0]))
    total, end = 0.0, -math.inf
    for lo, hi in cuts:
        total += max(0.0, hi - max(lo, end))
        end = max(end, hi)
    return total


def comparisons(run: RunEvents, tables: Sequence[DataTable]) -> tuple[list[Point], list[str]]:
    """Every data point of ``tables`` the run (or runs, :meth:`RunEvents.merged`) can be compared with, and a line
    for each group it cannot."""
    points: list[Point] = []
    skipped: list[str] = []
    for t in tables:
        groups: dict[tuple[str, str, float, float], list[Row]] = {}
        for r in t.rows:
            groups.setdefault((r.observable, r.particle, r.c_lo, r.c_hi), []).append(r)
        for (obs, part, lo, hi), rows in groups.items():
            what = f"{t.name}: {obs} {part} {lo:g}-{hi:g}%"
            if _covered((lo, hi), run.windows) < COVER * (hi - lo):
                continue  # a class the runs do not cover is not a miss: it is not listed
            covers = np.array([_overlap((lo, hi), w) >= COVER * (hi - lo) for w in run.windows])
            inside = np.where(run.declared, covers[run.window_of],
                              (run.cent >= lo) & ((run.cent < hi) | ((hi >= 100.0) & (run.cent <= hi))))
            has = np.array([h is not None for h in run.hbt] if obs in HBT else [o is not None for o in run.obs])
            idx = np.nonzero(inside & has)[0]
            if idx.size == 0:
                skipped.append(f"{what}: no event of the run in the class" if not inside.any() else
                               f"{what}: the run's events have no " + ("HBT radii (switch ihbt on)" if obs in HBT
                                                                      else "hadrons (ihbt on replaces them)"))
                continue
            val, err, why = _model(t, rows, idx, run)
            for r, v, e in zip(rows, val, err, strict=True):
                if np.isfinite(v):
                    points.append(Point(t.name, r, float(v), float(e) if np.isfinite(e) else 0.0, int(idx.size)))
                else:
                    skipped.append(f"{what}" + (f" at x = {r.x:g}" if r.x is not None else "") + f": {why}")
    return points, skipped


def matching_tables(run_system: tuple[int, int, int, int], sqrt_s: float,
                    tables: Sequence[DataTable] | None = None) -> list[DataTable]:
    """The tables of the run's collision system (both nuclei) and energy (within 1%)."""
    tables = data_tables() if tables is None else tables
    z_p, a_p, z_t, a_t = run_system
    return [t for t in tables if t.system == (z_p, a_p) == (z_t, a_t) and abs(t.sqrt_s / sqrt_s - 1.0) <= 0.01]


@dataclass
class Comparison:
    """The result of :func:`compare`: the points, what was not compared, the files written."""

    points: list[Point]
    skipped: list[str]
    tables: list[DataTable]
    files: list[str]
    n_events: int
    windows: list[tuple[float, float]]

    def lines(self) -> list[str]:
        """The table a user reads: one line per point."""
        out = [f"{'table':34s} {'observable':14s} {'class':>7s} {'x':>6s} {'model':>18s} {'data':>18s} {'pull':>6s} "
               f"{'events':>6s}"]
        for p in self.points:
            r = p.row
            label = f"{OBSERVABLES[r.observable][0]} {r.particle}" if r.particle != "charged" else \
                OBSERVABLES[r.observable][0]
            x = "" if r.x is None else f"{r.x:g}"
            out.append(f"{p.table:34s} {label:14s} {f'{r.c_lo:g}-{r.c_hi:g}':>7s} {x:>6s} "
                       f"{f'{p.model:.4g} +- {p.model_error:.2g}':>18s} {f'{r.value:.4g} +- {r.error:.2g}':>18s} "
                       f"{p.pull:6.2f} {p.n_events:6d}")
        return out


def compare(out: str | os.PathLike[str] | Sequence[str | os.PathLike[str]],
            output: str | os.PathLike[str] | None = None, centrality: str | None = None, plots: bool = True,
            tables: Sequence[DataTable] | None = None) -> Comparison:
    """Compare the run in ``out`` (or the runs, e.g. one per centrality class, of one system and energy) with the
    published data of its system (module docstring): ``FOLDER/compare.csv`` and the pictures ``FOLDER/<table>.png``
    (FOLDER = ``output``, default the first run's OUT/compare). ``centrality``: the class every run declares."""
    from ..output.atomic import write_text

    outs = [out] if isinstance(out, (str, os.PathLike)) else list(out)
    ids = [run_of(o) for o in outs]
    h5, _, system, sqrt_s = ids[0]
    for other, (h5b, _, sys_b, s_b) in zip(outs[1:], ids[1:], strict=True):
        if sys_b != system or abs(s_b / sqrt_s - 1.0) > 0.01:
            raise UserError(Position(str(h5b)), f"a run of (Z, A) = {sys_b[:2]} + {sys_b[2:]} at {s_b:g} GeV",
                            f"runs of one system and energy, as {h5} ({system[:2]} + {system[2:]}, {sqrt_s:g} GeV)",
                            f"compare {other} on its own")
    every = data_tables() if tables is None else list(tables)
    chosen = matching_tables(system, sqrt_s, every)
    if not chosen:
        have = sorted({f"{t.meta['system']} {t.sqrt_s:g} GeV" for t in every})
        raise UserError(Position(str(h5)), f"no published data for (Z, A) = {system[:2]} + {system[2:]} at "
                        f"sqrt(s_NN) = {sqrt_s:g} GeV", f"a run of one of: {', '.join(have)}",
                        "add a table of that system to spherio_cli/analysis/data (docs/compare.md)")
    run = RunEvents.merged([read_run(i[0], chosen, centrality) for i in ids])
    points, skipped = comparisons(run, chosen)
    target = Path(output) if output is not None else h5.parent / "compare"
    target.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_HEADER)
    w.writerows(p.csv_row() for p in points)
    files = [str(write_text(target / "compare.csv", buf.getvalue()))]
    if plots:
        from .compare_plots import plot_table

        title = ", ".join(i[0].parent.name for i in ids)
        for t in chosen:
            mine = [p for p in points if p.table == t.name]
            if mine:
                files.append(str(plot_table(t, mine, target / f"{t.name}.png", OBSERVABLES, PARTICLES, X_AXES[t.x],
                                            title=title)))
    return Comparison(points, skipped, chosen, files, len(run.obs), run.windows)
