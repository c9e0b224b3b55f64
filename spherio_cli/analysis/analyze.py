"""``spherio analyze OUT``: the observables a user looks at, from the hadrons of a run's ``OUT/spherio.h5``.

Every full event with status ``ok`` and hadron tables is read; its final-state hadrons (rows not ``decayed``) of the
``nfreeze`` Monte Carlo freeze-outs are its samplings. Per event (averaged over its samplings, as
:class:`~spherio_cli.emission.observables.Observables` does at run time) and per centrality class (averaged over its
events, the error the spread over events / sqrt(N)):

- dN/deta of charged hadrons, dN/dy of pi+-, K+-, p, pbar, their pT spectra (1/(2 pi pT)) dN/(dpT dy) at |y| < 0.5
  and <pT>;
- v_n{2}, v_n{4}, v_n{EP} (n = 2, 3, 4) integrated and in pT bins, by :mod:`spherio_cli.analysis.flow` (charged
  hadrons at |eta| < ``window``; the samplings of an event merged or not, ``samplings``; jackknife errors over full
  events); per event its own <2>_n and Psi_n.

Centrality classes (``classes``: pairs (lo, hi) in percent, or edges [0, 10, 20, ...]). An event's centrality is, by
``centrality="glauber"`` (default), the share of the inelastic cross-section of the run's collision system (nuclei
and ecms of its option file) at impact parameters below its b, from spherio's Glauber model
(:func:`~spherio_cli.ic.glauber_nuclei.centrality_percent`, as ``spherio compare`` takes it): a run of 0-6% events
has centralities 0-6%. By ``"rank"`` it is the event's rank in b among the run's analysed events, c = 100 (rank +
1/2) / N (for a minimum-bias run that is the same; ``"percentile"`` is its earlier name); by ``"table"`` the b of the
manual's Au+Au table (:func:`spherio_cli.options.centrality.b_of`, scaled to the run's system). The rank is written
beside the centrality in any case (``events/rank``, ``rank_pct``). Default: one class "all" with every event.

Writes ``OUT/analysis.h5`` (``events/`` per-event table, ``classes/LABEL/`` the averages of a class, ``centrality/``
the integrated quantities against centrality; every dataset has ``units`` and ``description`` attributes) and
``OUT/analysis/*.csv`` (one file per quantity, a header line, long format with a ``class`` column); see
docs/analysis.md. Returns a summary dict.
"""

from __future__ import annotations

import csv
import itertools
import json
import os
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np

from ..emission.observables import IDENTIFIED, PT_EDGES, Observables, _charged
from ..errors import Position, UserError
from .flow import PT_EDGES as FLOW_PT_EDGES
from .flow import FlowConfig, FlowResult, Particles, combine, event_rows

if TYPE_CHECKING:
    from ..hadrons.species import SpeciesTable
    from ..state import HadronList

METHODS = ("{2}", "{4}", "{EP}")
CENTRALITY = ("glauber", "rank", "table")
"""How an event's centrality follows from its b (module docstring)."""


def parse_classes(text: str) -> list[tuple[float, float]]:
    """``"0-10,10-20,20-40"`` -> [(0, 10), (10, 20), (20, 40)] (percent)."""
    from ..options.centrality import parse_range

    where = Position("<--centrality-classes>")
    out = [parse_range(part, where, 100.0, "0-10,10-20") for part in (p.strip() for p in text.split(",")) if part]
    if not out:
        raise UserError(where, "no centrality class given", "A-B,C-D,..., e.g. 0-10,10-20")
    return out


def _classes(spec: Sequence[float] | Sequence[tuple[float, float]] | str | None) -> list[tuple[float, float]] | None:
    if spec is None:
        return None
    if isinstance(spec, str):
        return parse_classes(spec)
    items: list[float | tuple[float, float]] = list(spec)
    if items and all(np.ndim(x) == 0 for x in items):
        edges = [float(x) for x in cast("list[float]", items)]  # the scalars, by np.ndim
        if len(edges) < 2 or np.any(np.diff(edges) <= 0):
            raise UserError(Position("<centrality_edges>"), f"edges {edges}", "increasing percentages, at least two")
        return list(itertools.pairwise(edges))
    return [(float(a), float(b)) for a, b in cast("list[tuple[float, float]]", items)]


def _label(lo: float, hi: float) -> str:
    return f"{lo:g}-{hi:g}"


def _particles(h: HadronList, species: SpeciesTable) -> Particles:
    p = h.p
    return Particles(np.arctan2(p[:, 2], p[:, 1]), h.pt, h.pseudorapidity, _charged(species, h.pdg).astype(float))


def _mean(stack: np.ndarray, single_err: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Average over events (axis 0) and its error (spread / sqrt(N); ``single_err`` or NaN for one event)."""
    n = stack.shape[0]
    mean = stack.mean(axis=0)
    if n > 1:
        return mean, stack.std(axis=0, ddof=1) / np.sqrt(n)
    return mean, (single_err if single_err is not None else np.full_like(mean, np.nan))


@dataclass
class _Events:
    """The analysed events: their indices in spherio.h5, impact parameters, observables (averaged over samplings),
    flow rows and flow information (``event_rows``), and numbers of samplings."""

    chosen: list[int]
    b: np.ndarray
    obs: list[Observables] = field(default_factory=list)
    rows: list[dict[str, np.ndarray]] = field(default_factory=list)
    infos: list[dict[str, np.ndarray]] = field(default_factory=list)
    n_samp: list[int] = field(default_factory=list)


@dataclass
class _Tables:
    """analysis.h5 as it is made: datasets with their units and descriptions, and the groups' attributes."""

    ds: dict[str, tuple[np.ndarray, dict[str, object]]] = field(default_factory=dict)
    groups: dict[str, dict[str, object]] = field(default_factory=dict)

    def put(self, name: str, value: object, unit: str, description: str) -> None:
        self.ds[name] = (np.asarray(value), {"units": unit, "description": description})


def analyze(out: str | os.PathLike[str], centrality_edges: Sequence[float] | Sequence[tuple[float, float]] | str
            | None = None, centrality: str = "glauber", window: float = 0.8, gap: float = 0.4,
            pt_edges: Sequence[float] | None = None, ref_pt: tuple[float, float] = (0.2, 5.0),
            harmonics: tuple[int, ...] = (2, 3, 4), samplings: str = "merge", errors: str = "jackknife",
            output: str | os.PathLike[str] | None = None) -> dict[str, object]:
    """Analyse ``OUT/spherio.h5`` into ``OUTPUT/analysis.h5`` and ``OUTPUT/analysis/*.csv`` (module docstring;
    ``output`` defaults to ``out``). ``window``, ``gap``, ``pt_edges``, ``ref_pt``, ``harmonics``, ``samplings``:
    :class:`~spherio_cli.analysis.flow.FlowConfig`. Returns a summary dict."""
    from ..output.hdf5 import event_attributes, readable_run, write_tables

    folder = Path(out)
    h5file = folder / "spherio.h5" if folder.is_dir() or not folder.suffix else folder
    target = Path(output) if output is not None else h5file.parent
    if not h5file.exists():
        raise UserError(Position(str(h5file)), "no such file", "the spherio.h5 of a 'spherio run' output folder",
                        "run 'spherio run FILE.optns -o OUT' first, or name the folder it wrote")
    centrality = "rank" if centrality == "percentile" else centrality
    if centrality not in CENTRALITY:
        raise UserError(Position("<centrality>"), f"'{centrality}'", " or ".join(f"'{c}'" for c in CENTRALITY))
    classes = _classes(centrality_edges)
    cfg = FlowConfig(harmonics=harmonics, window=window, ref_pt=ref_pt, gap=gap, samplings=samplings,
                     pt_edges=np.asarray(FLOW_PT_EDGES if pt_edges is None else pt_edges, dtype=float))
    identity = readable_run(h5file)
    try:
        conf = json.loads(str(identity.get("configuration", "{}")))
    except ValueError:
        conf = {}
    two_d = str(conf.get("idimension", "3")).lstrip("0") == "2"
    found = event_attributes(h5file)
    ev = _read_events(h5file, found, cfg, float(conf.get("ywindow", 1.0)) if two_d else None)
    cent = _centrality_of(ev.b, centrality, conf)
    if classes is None:
        bounds, member, labels = [(0.0, 100.0)], [np.ones(len(ev.chosen), bool)], ["all"]
    else:
        if not np.all(np.isfinite(ev.b)):
            raise UserError(Position(str(h5file)), "events without an impact parameter (attribute b)",
                            "events with b for centrality classes", "analyse without --centrality-classes")
        bounds = classes
        member = [(cent >= lo) & ((cent < hi) | ((hi >= 100.0) & (cent <= hi))) for lo, hi in classes]
        labels = [_label(lo, hi) for lo, hi in classes]
    event_class = np.full(len(ev.chosen), -1)
    for k, m in enumerate(member):
        event_class[(event_class < 0) & m] = k

    t = _Tables()
    mid_ch = _put_events(t, ev, cent, event_class, centrality, cfg)
    results: list[FlowResult] = []
    cls_rows: list[dict[str, object]] = []
    for k, (label, (lo, hi), m) in enumerate(zip(labels, bounds, member, strict=True)):
        idx = np.nonzero(m)[0]
        g = f"classes/{label}"
        t.groups[g] = {"c_lo": lo, "c_hi": hi, "n_events": int(idx.size), "index": k}
        res = combine([ev.rows[j] for j in idx], cfg, errors, n_samplings=int(sum(ev.n_samp[j] for j in idx)))
        results.append(res)
        entry: dict[str, object] = {"label": label, "c_lo": lo, "c_hi": hi, "n_events": int(idx.size),
                                    "b_mean": float(np.mean(ev.b[idx])) if idx.size else float("nan")}
        if idx.size:
            _put_class_spectra(t, g, [ev.obs[j] for j in idx], mid_ch[idx], entry)
        _put_class_flow(t, g, res, cfg, errors, entry)
        cls_rows.append(entry)
    _put_centrality(t, bounds, cls_rows, labels, cfg.harmonics, centrality)

    target.mkdir(parents=True, exist_ok=True)
    h5out = target / "analysis.h5"
    root = {"source": str(h5file), "n_events": len(ev.chosen), "centrality": centrality, "classes": labels,
            "harmonics": list(cfg.harmonics), "window": window, "gap": gap, "samplings": samplings,
            "errors": errors, "spherio_version": str(identity.get("spherio_version", ""))}
    write_tables(h5out, t.ds, root, t.groups)
    files = [str(h5out), *_write_csv(target / "analysis", labels, bounds, cls_rows, results, t.ds, ev.chosen, ev.b,
                                     cent, event_class, ev.n_samp, ev.infos, cfg.harmonics)]
    return {"n_events": len(ev.chosen), "n_finished": len(found), "classes": cls_rows, "files": files,
            "output": str(target)}


def _read_events(h5file: Path, found: dict[int, dict[str, object]], cfg: FlowConfig, ywin: float | None) -> _Events:
    """Every event with status ok and hadrons: its final-state hadrons of each sampling, their observables and
    flow rows (a UserError where there is none)."""
    chosen = sorted(i for i, a in found.items() if a.get("status") == "ok" and a.get("has_hadrons"))
    if not chosen:
        raise UserError(Position(str(h5file)), f"no event with status ok and hadrons (of {len(found)} finished)",
                        "a run through the hadron emission stage", "see ztr.data in the output folder")
    ev = _Events(chosen, np.array([float(found[i].get("b", np.nan)) for i in chosen]))  # type: ignore[arg-type]
    for obs, particles in read_full_events(h5file, chosen, ywin):
        ev.obs.append(obs)
        r, info = event_rows(particles, cfg)
        ev.rows.append(r)
        ev.infos.append(info)
        ev.n_samp.append(len(particles))
    return ev


def read_full_events(h5file: Path, chosen: Sequence[int], ywin: float | None) -> Iterator[tuple[Observables,
                                                                                                 list[Particles]]]:
    """Per full event of ``chosen`` (indices in spherio.h5), in order: its observables (averaged over its
    samplings, ``ywin`` the boost-invariant rapidity window or None) and the final-state hadrons of each sampling
    as flow :class:`~spherio_cli.analysis.flow.Particles` (``spherio analyze``, ``spherio compare``)."""
    from ..hadrons.species import load_species
    from ..output.hdf5 import read_hadrons
    from ..state import HadronList

    species = load_species()
    for i in chosen:
        finals = [HadronList(**{k: v for k, v in arrays.items() if k in HadronList.__dataclass_fields__}).final
                  for _, arrays, _ in read_hadrons(h5file, i)]
        yield Observables.of(finals, species, ywin), [_particles(h, species) for h in finals]


def _centrality_of(b: np.ndarray, centrality: str, conf: dict[str, object]) -> np.ndarray:
    """Each event's centrality [%] by ``centrality`` (module docstring) from its b and the run's configuration
    ``conf`` (maproj, matarg, ecms); NaN without b."""
    good = np.isfinite(b)
    cent = np.full(b.size, np.nan)
    a_proj, a_targ = int(cast(int, conf.get("maproj", 197))), int(cast(int, conf.get("matarg", 197)))
    if centrality == "rank":
        order = np.argsort(b[good], kind="stable")
        ranks = np.empty(order.size)
        ranks[order] = np.arange(order.size)
        cent[good] = 100.0 * (ranks + 0.5) / max(order.size, 1)
    elif centrality == "glauber":
        from ..ic.glauber_nuclei import centrality_percent

        if good.any():
            cent[good] = centrality_percent(a_proj, a_targ, float(cast(float, conf.get("ecms", 200.0))), b[good])
    else:
        from ..options.centrality import b_of

        grid = np.linspace(0.0, 92.0, 921)
        bg = np.array([b_of(c, a_proj, a_targ) for c in grid])
        cent[good] = np.interp(b[good], bg, grid)
    return cent


def _put_events(t: _Tables, ev: _Events, cent: np.ndarray, event_class: np.ndarray, centrality: str,
                cfg: FlowConfig) -> np.ndarray:
    """The per-event table ``events/``; returns the charged dN/deta at |eta| < 0.5 of each event."""
    mid_ch = np.array([o.mid["charged dN/deta |eta|<0.5"] for o in ev.obs])
    t.put("events/index", np.array(ev.chosen), "1", "full event index in spherio.h5")
    t.put("events/b", ev.b, "fm", "impact parameter")
    t.put("events/centrality", cent, "%", f"centrality ({centrality})")
    t.put("events/rank", _centrality_of(ev.b, "rank", {}), "%", "rank in b among the analysed events, "
          "100 (rank + 1/2) / N")
    t.put("events/class", event_class, "1", "index of the centrality class (-1: none)")
    t.put("events/n_samplings", np.array(ev.n_samp), "1", "Monte Carlo freeze-outs of the event")
    t.put("events/m_ref", np.array([float(x["m_ref"]) for x in ev.infos]), "1",
          "reference particles of the flow analysis, all samplings")
    t.put("events/dndeta_charged_mid", mid_ch, "1", "charged dN/deta at |eta| < 0.5, mean over samplings")
    for sp in IDENTIFIED:
        t.put(f"events/dndy_mid_{sp}", np.array([o.mid[f"{sp} dN/dy |y|<0.5"] for o in ev.obs]), "1",
              f"dN/dy of {sp} at |y| < 0.5")
        t.put(f"events/mean_pt_{sp}", np.array([o.mean_pt[sp] for o in ev.obs]), "GeV", f"<pT> of {sp}")
    t.put("events/two", np.array([x["two"] for x in ev.infos]), "1",
          "the event's <2>_n (v_n^2 estimate) per harmonic, columns = attribute harmonics")
    t.put("events/psi", np.array([x["psi"] for x in ev.infos]), "rad", "the event's Psi_n from all reference particles")
    t.groups["events"] = {"harmonics": list(cfg.harmonics)}
    return mid_ch


def _put_class_spectra(t: _Tables, g: str, sel: list[Observables], mid_ch: np.ndarray,
                       entry: dict[str, object]) -> None:
    """The averages over a class's events (``sel``, at least one): dN/deta, dN/dy, spectra and <pT>."""
    one = len(sel) == 1
    t.put(f"{g}/eta_edges", sel[0].eta_edges, "1", "pseudorapidity bin edges")
    v, e = _mean(np.array([o.dndeta for o in sel]), sel[0].dndeta_err if one else None)
    t.put(f"{g}/dndeta_charged", v, "1", "charged dN/deta")
    t.put(f"{g}/dndeta_charged_err", e, "1", "its statistical error")
    t.put(f"{g}/y_edges", sel[0].y_edges, "1", "rapidity bin edges")
    t.put(f"{g}/pt_edges", PT_EDGES, "GeV", "pT bin edges of the spectra")
    mv, me = _mean(mid_ch[:, None])
    entry["dNch/deta"] = (float(mv[0]), float(me[0]))
    for sp in IDENTIFIED:
        v, e = _mean(np.array([o.dndy[sp] for o in sel]), sel[0].dndy_err[sp] if one else None)
        t.put(f"{g}/dndy_{sp}", v, "1", f"dN/dy of {sp}")
        t.put(f"{g}/dndy_{sp}_err", e, "1", "its statistical error")
        v, e = _mean(np.array([o.spectra[sp] for o in sel]))
        t.put(f"{g}/spectrum_{sp}", v, "GeV^-2", f"(1/(2 pi pT)) dN/(dpT dy) of {sp} at |y| < 0.5")
        t.put(f"{g}/spectrum_{sp}_err", e, "GeV^-2", "its statistical error")
        counts = np.array([o.mid[f"{sp} dN/dy |y|<0.5"] for o in sel])
        mpt = np.array([o.mean_pt[sp] for o in sel])
        dn, dne = _mean(counts[:, None])
        w = counts.sum()
        mean_pt = float((mpt * counts).sum() / w) if w > 0 else float("nan")
        mpt_err = float(np.std(mpt[counts > 0], ddof=1) / np.sqrt((counts > 0).sum())) \
            if (counts > 0).sum() > 1 else float("nan")
        t.put(f"{g}/mean_pt_{sp}", np.array([mean_pt, mpt_err]), "GeV", f"<pT> of {sp} at |y| < 0.5 (value, error)")
        entry[f"dN/dy({sp})"] = (float(dn[0]), float(dne[0]))
        entry[f"<pT>({sp})"] = (mean_pt, mpt_err)


def _put_class_flow(t: _Tables, g: str, res: FlowResult, cfg: FlowConfig, errors: str,
                    entry: dict[str, object]) -> None:
    """A class's flow: v_n{2}, v_n{4}, v_n{EP} in pT bins and integrated, with their errors."""
    t.put(f"{g}/flow/pt_edges", cfg.pt_edges, "GeV", "pT bin edges of the differential flow")
    for name, arr in res.values.items():
        t.put(f"{g}/flow/{name}", arr, "1", f"{name} per harmonic (rows: attribute harmonics)")
        t.put(f"{g}/flow/{name}_err", res.errors[name], "1", f"the {errors} error of {name}")
    t.groups[f"{g}/flow"] = {"harmonics": list(cfg.harmonics), "window": cfg.window, "gap": cfg.gap,
                             "ref_pt_GeV": list(cfg.ref_pt), "samplings": cfg.samplings, "errors": errors,
                             "n_events": res.n_events, "n_samplings": res.n_samplings}
    for n_ in cfg.harmonics:
        for meth in METHODS:
            val, err = res.get(f"v{meth}", n_)
            entry[f"v{n_}{meth}"] = (float(val), float(err))


def _put_centrality(t: _Tables, bounds: list[tuple[float, float]], cls_rows: list[dict[str, object]],
                    labels: list[str], hs: tuple[int, ...], centrality: str) -> None:
    """The integrated quantities against centrality, one row per class (``centrality/``)."""
    t.put("centrality/c_lo", np.array([c[0] for c in bounds]), "%", "lower edge of the class")
    t.put("centrality/c_hi", np.array([c[1] for c in bounds]), "%", "upper edge of the class")
    t.put("centrality/n_events", np.array([e["n_events"] for e in cls_rows]), "1", "events in the class")
    t.put("centrality/b_mean", np.array([e["b_mean"] for e in cls_rows]), "fm", "mean impact parameter")
    nan2 = (float("nan"), float("nan"))
    t.put("centrality/dndeta_charged_mid", np.array([e.get("dNch/deta", nan2) for e in cls_rows]), "1",
          "charged dN/deta at |eta| < 0.5 (value, error)")
    for n_ in hs:
        for meth in METHODS:
            t.put(f"centrality/v{n_}{meth}", np.array([e[f"v{n_}{meth}"] for e in cls_rows]), "1",
                  f"v_{n_}{meth} integrated over the reference particles (value, error)")
    t.groups["centrality"] = {"classes": labels, "centrality": centrality}


def _write_csv(folder: Path, labels: list[str], bounds: list[tuple[float, float]], cls_rows: list[dict[str, object]],
               results: list[FlowResult], ds: dict[str, tuple[np.ndarray, dict[str, object]]], chosen: list[int],
               b: np.ndarray, cent: np.ndarray, event_class: np.ndarray, n_samp: list[int],
               infos: list[dict[str, np.ndarray]], hs: tuple[int, ...]) -> list[str]:
    folder.mkdir(parents=True, exist_ok=True)
    written: list[str] = []

    def table(name: str, header: list[str], lines: list[list[object]]) -> None:
        path = folder / f"{name}.csv"
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            w.writerows([[f"{x:.8g}" if isinstance(x, (float, np.floating)) else x for x in line] for line in lines])
        written.append(str(path))

    sp = list(IDENTIFIED)
    rank = _centrality_of(b, "rank", {})
    table("events", ["index", "b_fm", "centrality_pct", "rank_pct", "class", "n_samplings", "m_ref", "dNch_deta_mid"]
          + [f"dNdy_mid_{s}" for s in sp] + [f"mean_pt_{s}_GeV" for s in sp] + [f"two_{n}" for n in hs]
          + [f"psi_{n}_rad" for n in hs],
          [[chosen[j], b[j], cent[j], rank[j], int(event_class[j]), n_samp[j], float(infos[j]["m_ref"]),
            float(ds["events/dndeta_charged_mid"][0][j])] + [float(ds[f"events/dndy_mid_{s}"][0][j]) for s in sp]
           + [float(ds[f"events/mean_pt_{s}"][0][j]) for s in sp] + [float(x) for x in infos[j]["two"]]
           + [float(x) for x in infos[j]["psi"]] for j in range(len(chosen))])
    head = ["class", "c_lo_pct", "c_hi_pct", "n_events", "b_mean_fm", "dNch_deta_mid", "dNch_deta_mid_err"]
    flow_cols = [f"v{n}{m}{suffix}" for n in hs for m in METHODS for suffix in ("", "_err")]
    lines = []
    for e in cls_rows:
        d = e.get("dNch/deta", (float("nan"), float("nan")))
        lines.append([e["label"], e["c_lo"], e["c_hi"], e["n_events"], e["b_mean"], d[0], d[1]]  # type: ignore[index]
                     + [x for n in hs for m in METHODS for x in e[f"v{n}{m}"]])  # type: ignore[attr-defined]
    table("centrality", head + flow_cols, lines)

    def binned(key: str, edges_key: str, label: str) -> list[list[object]]:
        out = []
        for lab in labels:
            if f"classes/{lab}/{key}" not in ds:
                continue
            v, e = ds[f"classes/{lab}/{key}"][0], ds[f"classes/{lab}/{key}_err"][0]
            edges = ds[f"classes/{lab}/{edges_key}"][0]
            out += [[lab] + ([label] if label else []) + [edges[i], edges[i + 1], v[i], e[i]] for i in range(v.size)]
        return out

    table("dndeta", ["class", "eta_lo", "eta_hi", "dNch_deta", "dNch_deta_err"], binned("dndeta_charged", "eta_edges",
                                                                                         ""))
    table("dndy", ["class", "species", "y_lo", "y_hi", "dN_dy", "dN_dy_err"],
          [r for s in sp for r in binned(f"dndy_{s}", "y_edges", s)])
    table("spectra", ["class", "species", "pt_lo_GeV", "pt_hi_GeV", "invariant_yield_GeV-2", "invariant_yield_err"],
          [r for s in sp for r in binned(f"spectrum_{s}", "pt_edges", s)])
    mp_lines = []
    for e in cls_rows:
        for s in sp:
            if f"dN/dy({s})" in e:
                mp_lines.append([e["label"], s, *e[f"dN/dy({s})"], *e[f"<pT>({s})"]])  # type: ignore[misc]
    table("mean_pt", ["class", "species", "dN_dy_mid", "dN_dy_mid_err", "mean_pt_GeV", "mean_pt_err_GeV"], mp_lines)
    integ, diff = [], []
    for lab, (lo, hi), res in zip(labels, bounds, results, strict=True):
        for i, n in enumerate(hs):
            for q in ("v{2}", "v{4}", "v{EP}", "c{2}", "c{4}", "R{EP}"):
                integ.append([lab, lo, hi, n, q, float(res.values[q][i]), float(res.errors[q][i])])
            for q in ("v{2}(pT)", "v{4}(pT)", "v{EP}(pT)"):
                pe = res.pt_edges
                diff += [[lab, n, q.replace("(pT)", ""), pe[j], pe[j + 1], float(res.values[q][i][j]),
                          float(res.errors[q][i][j])] for j in range(pe.size - 1)]
    table("flow", ["class", "c_lo_pct", "c_hi_pct", "n", "quantity", "value", "error"], integ)
    table("flow_pt", ["class", "n", "quantity", "pt_lo_GeV", "pt_hi_GeV", "value", "error"], diff)
    return written
