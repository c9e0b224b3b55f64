"""Pictures of the HBT block: :func:`plot_radii` draws R_out, R_side, R_long and R_out/R_side against K_T.

Input: the arrays of :meth:`spherio_cli.hbt.fit.HBTResult.arrays` (``/events/N/hbt`` in spherio.h5): ``kt`` [GeV],
the fitted ``r_out``, ``r_side``, ``r_long`` [fm] with their ``*_err`` (error bars, filled circles) and, where present,
the source-moment radii ``mom_out``, ``mom_side``, ``mom_long`` (open squares, dashed). matplotlib with the Agg
backend; the format follows the suffix of the path (.png, .pdf, or any other matplotlib writes).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import Position, UserError
from .figures import picture_format, pyplot, save

PANELS = (("out", r"$R_{out}$ [fm]"), ("side", r"$R_{side}$ [fm]"), ("long", r"$R_{long}$ [fm]"))


def plot_radii(result_arrays: dict[str, np.ndarray], path: str | Path, title: str = "") -> Path:
    """R_out, R_side, R_long and R_out/R_side against K_T (module docstring); returns the path written."""
    for name in ("kt", "r_out", "r_side", "r_long"):
        if name not in result_arrays:
            raise UserError(Position(f"<-o {path}>"), f"the HBT arrays have no '{name}'",
                            "the arrays of HBTResult.arrays() (/events/N/hbt)")
    plt = pyplot()
    fmt = picture_format(plt, path)
    kt = np.asarray(result_arrays["kt"], dtype=float)
    fig, axes = plt.subplots(2, 2, figsize=(9, 7), sharex=True)
    for ax, (key, label) in zip(axes.flat[:3], PANELS, strict=True):
        r = np.asarray(result_arrays[f"r_{key}"], dtype=float)
        err = result_arrays.get(f"r_{key}_err")
        ax.errorbar(kt, r, yerr=None if err is None else np.nan_to_num(np.asarray(err, float)), fmt="o-", ms=4,
                    lw=1, capsize=2, label="Gaussian fit")
        if f"mom_{key}" in result_arrays:
            ax.plot(kt, result_arrays[f"mom_{key}"], "s--", mfc="none", ms=4, lw=1, label="source moments")
        ax.set_ylabel(label)
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=8)
    ratio = axes.flat[3]
    rs = np.asarray(result_arrays["r_side"], dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio.plot(kt, np.asarray(result_arrays["r_out"], float) / rs, "o-", ms=4, lw=1, label="Gaussian fit")
        if "mom_out" in result_arrays and "mom_side" in result_arrays:
            ratio.plot(kt, np.asarray(result_arrays["mom_out"], float) / np.asarray(result_arrays["mom_side"], float),
                       "s--", mfc="none", ms=4, lw=1, label="source moments")
    ratio.axhline(1.0, color="0.6", lw=0.8)
    ratio.set_ylabel(r"$R_{out}/R_{side}$")
    ratio.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel(r"$K_T$ [GeV]")
    fig.suptitle(title or "HBT radii (LCMS)")
    fig.tight_layout()
    return save(fig, plt, path, fmt)


__all__ = ["plot_radii"]
