"""The text files of the hydro's observation (trobsrv(), fldobsrv() of SPheRIO; ``itrobmode``): the profiles of
``hydro.observe.profiles`` and the fluid-rapidity distribution of ``hydro.observe.alpha_distribution``, each file
written atomically."""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np

from ..state import VOCABULARY
from .atomic import write_text

UNITS: dict[str, str] = {
    **{t.profile: t.unit for t in VOCABULARY if t.profile},
    "r": "fm", "tau": "fm/c", "nb": "fm^-3", "ns": "fm^-3", "nq": "fm^-3", "muq": "GeV", "vx": "1", "vy": "1",
    "alpha": "1",
}
"""Units of the column names ``write_profiles`` knows (a name not here is written bare): the particles' profile
names of ``state.VOCABULARY``, and the profiles' own (radius, densities nb ns nq, velocities, alpha). sigma* is
fm^-2 in 2+1D (per unit eta) and in 3+1D (a density in x, y, eta); ueta is tau u^eta."""


def _column(name: str) -> str:
    unit = UNITS.get(name)
    return f"{name}[{unit}]" if unit else name


def _rows(data: np.ndarray) -> str:
    buf = io.StringIO()
    np.savetxt(buf, data, fmt="% .10e")
    return buf.getvalue()


def profile_name(tau: float, profile: str) -> str:
    """The file name of one profile at one instant: ``trobsrv-tau01.000-x_axis.dat`` (tau [fm/c], 3 decimals)."""
    return f"trobsrv-tau{tau:06.3f}-{profile}.dat"


def write_profiles(folder: str | os.PathLike[str], tau: float,
                   snapshot: dict[str, dict[str, np.ndarray]]) -> list[Path]:
    """Write the profiles of one snapshot (``profiles``) at the instant ``tau`` [fm/c] as trobsrv() prints them:
    one text file per profile, ``folder/trobsrv-tau01.000-<profile>.dat`` (``profile_name``), a header line ``#``
    then the column names with their units (``UNITS``; e.g. ``# x[fm] sigma[fm^-2] T[GeV]``), then one row per
    point in "% .10e". The profile's columns are written in its dict's order; a "plane" profile (1-D "x" and "y"
    axes and 2-D fields) becomes the rows x y fields..., x the outer loop, a blank line after each x (gnuplot's
    grid layout; numpy.loadtxt skips it). Each file is written atomically (``output.atomic.write_text``); the
    folder is created if missing. Returns the paths written, in the snapshot's order."""
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for profile, cols in snapshot.items():
        arrays = {k: np.asarray(v, dtype=np.float64) for k, v in cols.items()}
        two_d = [k for k, v in arrays.items() if v.ndim == 2]
        if two_d:
            x, y = arrays["x"], arrays["y"]
            gx, gy = np.meshgrid(x, y, indexing="ij")
            names = ["x", "y", *two_d]
            data = np.column_stack([gx.ravel(), gy.ravel(), *(arrays[k].ravel() for k in two_d)])
            body = "\n".join(_rows(data[i * y.size:(i + 1) * y.size]) for i in range(x.size))
        else:
            names = list(arrays)
            body = _rows(np.column_stack([arrays[k] for k in names]))
        text = "# " + " ".join(_column(c) for c in names) + "\n" + body
        written.append(write_text(out / profile_name(tau, profile), text))
    return written


def write_alpha_distribution(folder: str | os.PathLike[str], tau: float, edges: np.ndarray, weights: np.ndarray,
                             tag: str = "fldobsrv") -> Path:
    """Write ``alpha_distribution``'s result as ``folder/<tag>-tau01.000.dat`` (fldobsrv at the start,
    fldobsrv_fin at the end): a header line ``# alpha_lo[1] alpha_hi[1] nu[1] dnu/dalpha[1]``, one row per bin,
    atomically. Returns the path."""
    edges, weights = np.asarray(edges, dtype=np.float64), np.asarray(weights, dtype=np.float64)
    if edges.shape != (weights.size + 1,):
        raise ValueError(f"observe: {edges.size} edges for {weights.size} bins")
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    np.savetxt(buf, np.column_stack([edges[:-1], edges[1:], weights, weights / np.diff(edges)]), fmt="% .10e",
               header="alpha_lo[1] alpha_hi[1] nu[1] dnu/dalpha[1]", comments="# ")
    return write_text(out / f"{tag}-tau{tau:06.3f}.dat", buf.getvalue())
