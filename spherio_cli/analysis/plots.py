"""Pictures of an event's results: ``spherio plot surface`` (the freeze-out surface; later spectra, flow, HBT).

:func:`plot_surface` draws a :class:`~spherio_cli.state.FreezeoutSurface` in two panels:

- tau against x for the elements in the slab |y| < ``slab`` (default 0.5 fm, about one SPH smoothing length of the
  default jobs: thin enough to be a cut through the surface, thick enough to hold a line of SPH particles) and, in
  3+1D, |eta_s| < ``eta_cut`` (default 0.5), both widened together until the slice holds enough elements to show
  the surface (:func:`surface_slice`; the axis label gives the cut);
- tau against r = sqrt(x^2 + y^2) for every element (every eta_s in 3+1D).

Each point is coloured by the transverse flow u_T = sqrt(u^x^2 + u^y^2) (colour map viridis, one colour bar for
both panels) and its marker says how the SPH particle froze out (``SURFACE_KINDS``): o thermal, s initial surface,
^ continuous emission, D end of the evolution (X for a code outside the table).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..state import SURFACE_KINDS, FreezeoutSurface
from .figures import picture_format, pyplot, save

SLAB = 0.5
"""Half-width [fm] of the slab |y| < SLAB of the tau-x panel."""
ETA_CUT = 0.5
"""|eta_s| < ETA_CUT of the tau-x panel in 3+1D."""
SLICE_ELEMENTS, SLICE_WIDEST = 400, 6.0
"""The tau-x slice is widened (by factors up to SLICE_WIDEST) until it holds SLICE_ELEMENTS elements."""
MARKERS = {0: "o", 1: "s", 2: "^", 3: "D", 4: "v"}
"""Marker of each ``FreezeoutSurface.kind`` code (``X`` for any other)."""
SHORT_KINDS = {code: text.split(" (")[0] for code, text in SURFACE_KINDS.items()}
"""Legend labels: ``SURFACE_KINDS`` without the parenthesis."""


def _scatter(ax, horizontal: np.ndarray, tau: np.ndarray, ut: np.ndarray, kind: np.ndarray, norm) -> None:
    for code in np.unique(kind):
        sel = kind == code
        ax.scatter(horizontal[sel], tau[sel], c=ut[sel], norm=norm, cmap="viridis", s=9,
                   marker=MARKERS.get(int(code), "X"), linewidths=0.3, edgecolors="k", rasterized=True)


def surface_slice(surface: FreezeoutSurface, slab: float = SLAB, eta_cut: float = ETA_CUT,
                  enough: int = SLICE_ELEMENTS) -> tuple[np.ndarray, float, float]:
    """The elements of the tau-x panel: |y| < slab (and |eta_s| < eta_cut in 3+1D), both widened together by
    factors up to :data:`SLICE_WIDEST` until the slice holds ``enough`` elements (or all). A 3+1D lattice event
    has a few SPH particles in the thinnest slab, |y| < 0.5 fm at |eta_s| < 0.5 (53 of 8788: no surface to see);
    the widened slab is still a cut, and the picture says which. Returns (mask, slab, eta_cut)."""
    y, eta = surface.xfrs[:, 2], surface.xfrs[:, 3]
    target = min(enough, len(surface))
    for factor in (1.0, 1.5, 2.0, 3.0, 4.0, SLICE_WIDEST):
        s, e = slab * factor, eta_cut * factor
        near = np.abs(y) < s
        if surface.dim == 3:
            near &= np.abs(eta) < e
        if int(near.sum()) >= target:
            break
    return near, s, e


def plot_surface(surface: FreezeoutSurface, path: str | Path, title: str = "", slab: float = SLAB,
                 eta_cut: float = ETA_CUT) -> Path:
    """The freeze-out surface as tau against x (near y = 0) and against r, coloured by u_T, marked by kind (see
    the module docstring); ``title`` heads the figure, followed by dim, tempfzout and the number of elements.
    Writes PNG, PDF or any format matplotlib knows (from the suffix of ``path``); returns ``path``."""
    plt = pyplot()
    from matplotlib.colors import Normalize
    from matplotlib.lines import Line2D

    out = Path(path)
    suffix = picture_format(plt, out)
    tau, x, y = surface.xfrs[:, 0], surface.xfrs[:, 1], surface.xfrs[:, 2]
    ut = np.hypot(surface.ufrs[:, 0], surface.ufrs[:, 1])
    kind = surface.kind
    r = np.hypot(x, y)
    near, slab, eta_cut = surface_slice(surface, slab, eta_cut)
    hi = float(ut.max()) if len(surface) else 1.0
    norm = Normalize(0.0, hi if hi > 0 else 1.0)

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True, constrained_layout=True)
    _scatter(left, x[near], tau[near], ut[near], kind[near], norm)
    _scatter(right, r, tau, ut, kind, norm)
    cut = f"|y| < {slab:g} fm" + (rf", $|\eta_s|$ < {eta_cut:g}" if surface.dim == 3 else "")
    left.set_xlabel(f"x [fm]   ({cut}: {int(near.sum())} of {len(surface)} elements)")
    left.set_ylabel(r"$\tau$ [fm/c]")
    right.set_xlabel(r"r = $\sqrt{x^2 + y^2}$ [fm]   (all elements)")
    for ax, n in ((left, int(near.sum())), (right, len(surface))):
        if n == 0:
            ax.text(0.5, 0.5, "no element", transform=ax.transAxes, ha="center", va="center", color="0.4")
    mappable = plt.cm.ScalarMappable(norm=norm, cmap="viridis")
    fig.colorbar(mappable, ax=[left, right], label=r"$u_T = \sqrt{(u^x)^2 + (u^y)^2}$")
    handles = [Line2D([], [], linestyle="", marker=MARKERS.get(int(code), "X"), color="0.6", markeredgecolor="k",
                      markeredgewidth=0.5, label=SHORT_KINDS.get(int(code), f"kind {int(code)}"))
               for code in np.unique(kind)]
    if handles:
        right.legend(handles=handles, title="froze out by", loc="best", fontsize="small")
    flavour = {1: "1+1D", 2: "2+1D, boost invariant", 3: "3+1D"}.get(surface.dim, f"dim {surface.dim}")
    head = f"{title}: " if title else ""
    fig.suptitle(f"{head}freeze-out surface, dim {surface.dim} ({flavour}), tempfzout = {surface.tempfzout:g} GeV, "
                 f"{len(surface)} elements")
    return save(fig, plt, out, suffix)


__all__ = ["ETA_CUT", "MARKERS", "SLAB", "plot_surface", "surface_slice"]


SPECTRA_SPECIES = ("pi+", "pi-", "K+", "K-", "p", "pbar")


def plot_spectra(arrays: dict[str, np.ndarray], path: str | Path, title: str = "") -> Path:
    """``spherio plot spectra``: the pT spectra (1/(2 pi pT)) dN/(dpT dy) at |y| < 0.5 of pi+-, K+-, p, pbar (log
    scale) and dN/deta of charged hadrons with its errors, from an event's observables (``/events/N/observables``:
    ``emission.observables.Observables.arrays``). Returns the path written."""
    plt = pyplot()
    fmt = picture_format(plt, path)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    edges = arrays["pt_edges"]
    centres = 0.5 * (edges[1:] + edges[:-1])
    for name in SPECTRA_SPECIES:
        spec = arrays[f"spectrum_{name}"]
        shown = spec > 0
        if shown.any():
            left.plot(centres[shown], spec[shown], marker="o", ms=3, lw=1, label=name)
    left.set_yscale("log")
    left.set_xlabel(r"$p_T$ [GeV]")
    left.set_ylabel(r"$\frac{1}{2\pi p_T}\frac{dN}{dp_T\,dy}$ [GeV$^{-2}$], $|y| < 0.5$")
    left.legend(fontsize=8)
    eta = arrays["eta_edges"]
    mid = 0.5 * (eta[1:] + eta[:-1])
    right.errorbar(mid, arrays["dndeta_charged"], yerr=arrays["dndeta_charged_err"], fmt="o-", ms=3, lw=1,
                   label="charged hadrons")
    right.set_xlabel(r"$\eta$")
    right.set_ylabel(r"$dN_{ch}/d\eta$")
    right.set_ylim(bottom=0)
    right.legend(fontsize=8)
    fig.suptitle(title or "spectra")
    fig.tight_layout()
    return save(fig, plt, path, fmt)


def _snapshot_panels(plt, snapshots: list) -> tuple:
    """One panel per itrobmode instant (at most 6, three a row): (figure, the axes array, [(axis, snapshot)])."""
    shown = snapshots[:6]
    cols = min(3, max(len(shown), 1))
    rows = (len(shown) + cols - 1) // cols or 1
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.6 * rows), squeeze=False)
    for ax in axes.ravel()[len(shown):]:
        ax.axis("off")
    return fig, axes, list(zip(axes.ravel(), shown, strict=False))


def plot_temperature(snapshots: list[tuple[float, dict[str, dict[str, np.ndarray]]]], path: str | Path,
                     title: str = "") -> Path:
    """The temperature at the itrobmode instants of an event (``/events/N/evolution/KKKK``): maps on the transverse
    plane where the mode records it (12, 14, 08, 15), else T along the x and y axes (01, 02, 13), else the raw SPH
    particles' T against r (09). One panel per instant (at most 6), T in MeV."""
    plt = pyplot()
    fmt = picture_format(plt, path)
    fig, axes, panels = _snapshot_panels(plt, snapshots)
    for ax, (tau, snap) in panels:
        if "plane" in snap:
            p = snap["plane"]
            im = ax.pcolormesh(p["x"], p["y"], 1000.0 * p["T"].T, shading="auto", cmap="inferno")
            fig.colorbar(im, ax=ax, label="T [MeV]")
            ax.set_aspect("equal")
            ax.set_xlabel("x [fm]")
            ax.set_ylabel("y [fm]")
        elif "x_axis" in snap:
            ax.plot(snap["x_axis"]["x"], 1000.0 * snap["x_axis"]["T"], label="along x")
            ax.plot(snap["y_axis"]["y"], 1000.0 * snap["y_axis"]["T"], label="along y", ls="--")
            ax.set_xlabel("x, y [fm]")
            ax.set_ylabel("T [MeV]")
            ax.legend(fontsize=8)
        elif "particles" in snap:
            q = snap["particles"]
            ax.scatter(q["r"], 1000.0 * q["T"], s=3)
            ax.set_xlabel("r [fm]")
            ax.set_ylabel("T [MeV] (SPH particles)")
        ax.set_title(f"tau = {tau:g} fm")
    if not panels:
        axes[0, 0].text(0.5, 0.5, "no itrobmode snapshot (set itrobmode)", ha="center", va="center")
        axes[0, 0].axis("off")
    fig.suptitle(title or "temperature")
    fig.tight_layout()
    return save(fig, plt, path, fmt)


def _reynolds(group: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The inverse Reynolds numbers (shear, bulk) of one snapshot group of a viscous run."""
    from ..state import inverse_reynolds

    u = np.stack([group["ux"], group["uy"], group["ueta"]], axis=-1)
    pif = np.stack([group[k] for k in ("pixx", "pixy", "piyy", "pixe", "piye")], axis=-1)
    shape = group["e"].shape
    rs, rb = inverse_reynolds(group["e"].ravel(), group["P"].ravel(), u.reshape(-1, 3), group["bulk"].ravel(),
                              pif.reshape(-1, 5))
    return rs.reshape(shape), rb.reshape(shape)


def viscous_snapshots(snapshots: list[tuple[float, dict[str, dict[str, np.ndarray]]]]) -> bool:
    """Whether the itrobmode snapshots are those of a viscous run (they hold the stresses)."""
    return any("pixx" in group for _, snap in snapshots for group in snap.values())


def plot_stresses(snapshots: list[tuple[float, dict[str, dict[str, np.ndarray]]]], path: str | Path,
                  title: str = "") -> Path:
    """The inverse Reynolds numbers sqrt(pi_{mu nu} pi^{mu nu})/(e + P) and |Pi|/(e + P) of a viscous run at the
    itrobmode instants: along the x and y axes, or the shear one as a map of the transverse plane, or against r
    for the raw SPH particles (the snapshot kinds of :func:`plot_temperature`); one panel per instant (at most 6)."""
    plt = pyplot()
    fmt = picture_format(plt, path)
    fig, _, panels = _snapshot_panels(plt, snapshots)
    for ax, (tau, snap) in panels:
        if "plane" in snap:
            p = snap["plane"]
            rs, _ = _reynolds(p)
            im = ax.pcolormesh(p["x"], p["y"], rs.T, shading="auto", cmap="viridis")
            fig.colorbar(im, ax=ax, label=r"$\sqrt{\pi:\pi}/(e+P)$")
            ax.set_aspect("equal")
            ax.set_xlabel("x [fm]")
            ax.set_ylabel("y [fm]")
        elif "x_axis" in snap:
            for axis, style in (("x", "-"), ("y", "--")):
                g = snap[f"{axis}_axis"]
                rs, rb = _reynolds(g)
                ax.plot(g[axis], rs, ls=style, color="C0", label=rf"$\sqrt{{\pi:\pi}}/(e+P)$ along {axis}")
                ax.plot(g[axis], rb, ls=style, color="C3", label=rf"$|\Pi|/(e+P)$ along {axis}")
            ax.set_xlabel("x, y [fm]")
            ax.set_ylabel("inverse Reynolds number")
            ax.legend(fontsize=7)
        elif "particles" in snap:
            q = snap["particles"]
            rs, rb = _reynolds(q)
            ax.scatter(q["r"], rs, s=3, label=r"$\sqrt{\pi:\pi}/(e+P)$")
            ax.scatter(q["r"], rb, s=3, label=r"$|\Pi|/(e+P)$")
            ax.set_xlabel("r [fm]")
            ax.legend(fontsize=7)
        ax.set_title(f"tau = {tau:g} fm")
    fig.suptitle(title or "inverse Reynolds numbers")
    fig.tight_layout()
    return save(fig, plt, path, fmt)


EXTRA_PLOTS: list = []
"""More pictures for ``spherio plot all``: functions (h5 path, event, folder, format, title) -> [paths written] that
the analysis modules register (flow harmonics, HBT radii) when they have data to draw."""


def _hbt_plot(h5: Path, event: int, folder: Path, fmt: str, title: str) -> list[Path]:
    """The HBT radii of an event (``switch ihbt on``), when it has them."""
    from ..output.hdf5 import event_subgroups, read_event_group
    from .hbt_plots import plot_radii

    if "hbt" not in event_subgroups(h5, event):
        return []
    arrays, _, _ = read_event_group(h5, event, "hbt", "HBT radii", "HBT", ("kt", "r_out", "r_side", "r_long"))
    return [plot_radii(arrays, folder / f"hbt-event{event:06d}.{fmt}", title)]


def flow_series(path: Path) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray]]:
    """The curves of the flow picture from an analysis.h5: (legend label, pT bin centres, v_n{2}, error) for each
    class and harmonic with at least one finite point (a harmonic the run's statistics leave undefined everywhere,
    often v4{2}, gets no legend entry and no curve)."""
    from ..output.hdf5 import read_class_flow

    out = []
    for label, edges, v, err, harmonics, n_events in read_class_flow(path):
        mid = 0.5 * (edges[1:] + edges[:-1])
        for row, n in enumerate(harmonics):  # rows of v and err: the harmonics
            ok = np.isfinite(v[row])
            if ok.any():
                events = f", {n_events} events" if n_events else ""
                out.append((f"{label}{events}: v{n}{{2}}", mid[ok], v[row][ok], np.nan_to_num(err[row][ok])))
    return out


def _flow_plot(h5: Path, event: int, folder: Path, fmt: str, title: str) -> list[Path]:
    """v_n{2}(pT) of the run's centrality classes (after 'spherio analyze'), when OUT/analysis.h5 exists: a result
    of the classes, not of one event, so its title names the run and the legend stands beside the axes."""
    path = h5.parent / "analysis.h5"
    if not path.is_file():
        return []
    series = flow_series(path)
    if not series:
        return []
    plt = pyplot()
    pic_fmt = picture_format(plt, folder / f"flow.{fmt}")
    fig, ax = plt.subplots(figsize=(8.5, 4.5), constrained_layout=True)
    for label, mid, v, err in series:
        ax.errorbar(mid, v, yerr=err, fmt="o-", ms=3, lw=1, label=label)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel(r"$p_T$ [GeV]")
    ax.set_ylabel(r"$v_n\{2\}$")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    ax.set_title(f"{h5.parent.name or h5.parent}: " + r"$v_n\{2\}(p_T)$ per centrality class (spherio analyze)")
    return [save(fig, plt, folder / f"flow.{fmt}", pic_fmt)]


EXTRA_PLOTS.extend([_flow_plot, _hbt_plot])
