"""The observables a user checks first, per full event from its Monte Carlo freeze-outs (hadron emission block).

``Observables.of(samplings, species, window)``: from the final-state hadrons of the ``nfreeze`` samplings of one full
event (each a :class:`~spherio_cli.state.HadronList`), averaged over the samplings:

- dN/deta of charged hadrons (|Q| > 0 in the species table) in bins of pseudorapidity, and dN/deta at |eta| < 0.5;
- dN/dy of pi+, pi-, K+, K-, p and pbar in bins of rapidity, and dN/dy at |y| < 0.5;
- the mean transverse momentum <pT> of the same species at |y| < 0.5 [GeV];
- the pT spectra (1/(2 pi pT)) dN/(dpT dy) at |y| < 0.5 of the same species [GeV^-2];

with the statistical error of each bin (the spread over samplings / sqrt(nfreeze), or sqrt(N)/nfreeze for one
sampling). ``window``: for a boost-invariant surface the hadrons cover |y| < ywindow only, so the eta/y bins stop
there. ``arrays()`` gives the datasets of ``/events/N/observables`` in spherio.h5.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import cast

import numpy as np

from ..hadrons.species import SpeciesTable
from ..state import HadronList

IDENTIFIED = {"pi+": 211, "pi-": -211, "K+": 321, "K-": -321, "p": 2212, "pbar": -2212}
PT_EDGES = np.linspace(0.0, 3.0, 31)  # GeV


def _charged(species: SpeciesTable, pdg: np.ndarray) -> np.ndarray:
    """|Q| > 0 by the species table (codes the table lacks: by the particle package's charge)."""
    codes, inverse = np.unique(pdg, return_inverse=True)
    charged = np.zeros(codes.size, dtype=bool)
    for k, code in enumerate(codes.tolist()):
        if code in species:
            charged[k] = species.Q[species.index(code)] != 0
            continue
        from particle import Particle

        try:
            charged[k] = (Particle.from_pdgid(int(code)).charge or 0.0) != 0
        except Exception:  # an unknown code counts as neutral
            charged[k] = False
    return charged[inverse.reshape(pdg.shape)]


MID_KEYS = ("charged dN/deta |eta|<0.5", *(f"{name} dN/dy |y|<0.5" for name in IDENTIFIED))
"""The keys of :attr:`Observables.mid`: the yields at midrapidity."""


def _attr_name(key: str) -> str:
    """A key of :attr:`Observables.mid` as its HDF5 attribute's name."""
    return key.replace(" ", "_").replace("|", "").replace("<", "_lt_")


@dataclass
class Observables:
    """dN/deta, dN/dy, <pT> and pT spectra of one full event (module docstring)."""

    nsamplings: int
    eta_edges: np.ndarray
    dndeta: np.ndarray
    dndeta_err: np.ndarray
    y_edges: np.ndarray
    dndy: dict[str, np.ndarray] = field(default_factory=dict)
    dndy_err: dict[str, np.ndarray] = field(default_factory=dict)
    mid: dict[str, float] = field(default_factory=dict)  # dN/deta|_{|eta|<0.5} (charged), dN/dy|_{|y|<0.5} per species
    mean_pt: dict[str, float] = field(default_factory=dict)
    spectra: dict[str, np.ndarray] = field(default_factory=dict)

    @classmethod
    def of(cls, samplings: list[HadronList], species: SpeciesTable, window: float | None = None) -> Observables:
        n = max(len(samplings), 1)
        reach = 5.0 if window is None else min(5.0, window)
        nb = max(round(2 * reach / 0.5), 1)
        eta_edges = np.linspace(-reach, reach, nb + 1)
        y_edges = eta_edges.copy()

        def hist(values: list[np.ndarray], edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            counts = np.array([np.histogram(v, edges)[0] for v in values], dtype=float) if values else \
                np.zeros((1, edges.size - 1))
            mean = counts.mean(axis=0)
            err = counts.std(axis=0, ddof=1) / np.sqrt(n) if n > 1 else np.sqrt(mean)
            return mean / np.diff(edges), err / np.diff(edges)

        charged_eta = [h.pseudorapidity[_charged(species, h.pdg)] for h in samplings]
        dndeta, dndeta_err = hist(charged_eta, eta_edges)
        obs = cls(n, eta_edges, dndeta, dndeta_err, y_edges)
        obs.mid["charged dN/deta |eta|<0.5"] = float(np.mean([np.sum(np.abs(e) < 0.5) for e in charged_eta]))
        ptw = np.diff(PT_EDGES)
        ptc = 0.5 * (PT_EDGES[1:] + PT_EDGES[:-1])
        kinematics = [(h.pdg, h.rapidity, h.pt) for h in samplings]  # once per sampling, not per species
        for name, code in IDENTIFIED.items():
            picked = [(y[pdg == code], pt[pdg == code]) for pdg, y, pt in kinematics]
            obs.dndy[name], obs.dndy_err[name] = hist([y for y, _ in picked], y_edges)
            sel = [pt[np.abs(y) < 0.5] for y, pt in picked]
            allpt = np.concatenate(sel) if sel else np.zeros(0)
            obs.mid[f"{name} dN/dy |y|<0.5"] = float(allpt.size / n)
            obs.mean_pt[name] = float(allpt.mean()) if allpt.size else 0.0
            counts = np.histogram(allpt, PT_EDGES)[0] / n
            obs.spectra[name] = counts / (2.0 * np.pi * ptc * ptw)  # dy = 1 (|y| < 0.5)
        return obs

    def arrays(self) -> dict[str, np.ndarray]:
        out = {"eta_edges": self.eta_edges, "dndeta_charged": self.dndeta, "dndeta_charged_err": self.dndeta_err,
               "y_edges": self.y_edges, "pt_edges": PT_EDGES}
        for name in IDENTIFIED:
            out[f"dndy_{name}"] = self.dndy[name]
            out[f"dndy_{name}_err"] = self.dndy_err[name]
            out[f"spectrum_{name}"] = self.spectra[name]
        return out

    def attrs(self) -> dict[str, object]:
        a: dict[str, object] = {"nsamplings": self.nsamplings}
        a.update({_attr_name(k): v for k, v in self.mid.items()})
        a.update({f"mean_pt_{k}": v for k, v in self.mean_pt.items()})
        return a

    @classmethod
    def from_arrays(cls, arrays: Mapping[str, np.ndarray], attrs: Mapping[str, object]) -> Observables:
        """The observables from their datasets and attributes in spherio.h5 (:meth:`arrays`, :meth:`attrs`)."""
        obs = cls(int(cast(int, attrs["nsamplings"])), np.asarray(arrays["eta_edges"]),
                  np.asarray(arrays["dndeta_charged"]), np.asarray(arrays["dndeta_charged_err"]),
                  np.asarray(arrays["y_edges"]))
        for key in MID_KEYS:
            obs.mid[key] = float(cast(float, attrs[_attr_name(key)]))
        for name in IDENTIFIED:
            obs.dndy[name] = np.asarray(arrays[f"dndy_{name}"])
            obs.dndy_err[name] = np.asarray(arrays[f"dndy_{name}_err"])
            obs.spectra[name] = np.asarray(arrays[f"spectrum_{name}"])
            obs.mean_pt[name] = float(cast(float, attrs[f"mean_pt_{name}"]))
        return obs

    def line(self) -> str:
        """One line for ztr.data and the console summary."""
        parts = [f"dN_ch/deta|0 = {self.mid['charged dN/deta |eta|<0.5']:.1f}"]
        parts += [f"dN/dy|0({k}) = {self.mid[k + ' dN/dy |y|<0.5']:.1f}" for k in ("pi+", "K+", "p")]
        parts += [f"<pT>({k}) = {self.mean_pt[k]:.3f} GeV" for k in ("pi+", "K+", "p")]
        return ", ".join(parts)
