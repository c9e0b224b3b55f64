"""The Gaussian fit of C2 and :class:`HBTResult` (PHYSICS.md 5).

Model (q [GeV], R [fm], hbar c from ``units``)::

    C2 = 1 + lambda exp(-(R_o^2 q_o^2 + R_s^2 q_s^2 + R_l^2 q_l^2 + 2 R_os^2 q_o q_s)/(hbar c)^2)

fitted by ``scipy.optimize.least_squares`` (Levenberg-Marquardt) on the computed grid without the q = 0 point (as
v-USPhydro does; C2(0) = 2 holds by construction). The grid holds q_l >= 0 only (C2(-q) = C2(q)): the points with
q_l > 0 get weight 2 so that the fit is that of the full symmetric grid. R_os^2 is signed. The errors are those of
the least-squares fit, sqrt(diag((J^T J)^-1) chi^2/(n - 5)): the computed C2 carries no statistical noise, so they
measure how far the correlator is from the Gaussian on the grid (0 for an exactly Gaussian source).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from ..units import HBARC

PARAMS = ("lambda", "r_out", "r_side", "r_long", "r_os2")


def gaussian(params: np.ndarray, qo: np.ndarray, qs: np.ndarray, ql: np.ndarray) -> np.ndarray:
    """The model C2 at q (GeV, broadcasting) for params (lambda, R_o, R_s, R_l [fm], R_os^2 [fm^2])."""
    lam, ro, rs, rl, ros2 = params
    x = (ro * ro * qo * qo + rs * rs * qs * qs + rl * rl * ql * ql + 2.0 * ros2 * qo * qs) / (HBARC * HBARC)
    return 1.0 + lam * np.exp(-x)


def fit_gaussian(q_out: np.ndarray, q_side: np.ndarray, q_long: np.ndarray, c2: np.ndarray,
                 guess: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Fit the model to c2 (no, ns, nl) on the axes q_out, q_side, q_long [GeV] (q_long >= 0). guess: R_o^2, R_s^2,
    R_l^2 [fm^2] (and R_os^2) to start from (the moment radii). Returns (params, errors), each (5,) in the order of
    ``PARAMS``; radii >= 0."""
    qo, qs, ql = np.meshgrid(q_out, q_side, q_long, indexing="ij")
    keep = (qo != 0) | (qs != 0) | (ql != 0)
    weight = np.where(ql > 0, np.sqrt(2.0), 1.0)[keep]
    qo, qs, ql, data = qo[keep], qs[keep], ql[keep], np.asarray(c2, dtype=float)[keep]
    if guess is None:
        p0 = np.array([1.0, 5.0, 5.0, 5.0, 0.0])
    else:
        g = np.asarray(guess, dtype=float)
        p0 = np.array([1.0, *np.sqrt(np.maximum(g[:3], 0.01)), g[3] if g.size > 3 else 0.0])

    def residual(p: np.ndarray) -> np.ndarray:
        return weight * (gaussian(p, qo, qs, ql) - data)

    sol = least_squares(residual, p0, method="lm", xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=20000)
    p = sol.x.copy()
    p[1:4] = np.abs(p[1:4])
    dof = max(data.size - p.size, 1)
    chi2 = float(np.sum(sol.fun ** 2))
    try:
        cov = np.linalg.inv(sol.jac.T @ sol.jac) * chi2 / dof
        err = np.sqrt(np.maximum(np.diag(cov), 0.0))
    except np.linalg.LinAlgError:
        err = np.full(p.size, np.nan)
    return p, err


@dataclass
class HBTResult:
    """evghbt(): one row per K_T bin.

    - ``kt``, ``mt`` (nbin,) [GeV]; ``m`` [GeV];
    - fitted ``lam``, ``r_out``, ``r_side``, ``r_long`` [fm], ``r_os2`` [fm^2] and their errors ``*_err``;
    - moment radii ``mom_out``, ``mom_side``, ``mom_long`` [fm], ``mom_os2``, ``mom_ol2`` [fm^2];
    - ``spectrum`` (nbin,): the pair-averaged E dN/d^3K = dN/dY d^2K_T [GeV^-2] (per unit Y; 3+1D: averaged over
      the K of the bin);
    - ``q_out``, ``q_side`` (nbin, 2 n_q + 1), ``q_long`` (nbin, n_q + 1) [GeV] and ``c2`` (nbin, no, ns, nl);
    - ``elements`` (nbin,): the mean number of surface elements raplist() kept per pair momentum;
    - ``settings``: dim, y_window, n_phi, n_y, n_eta, n_cut, g, stat, elements (the surface's size).
    """

    kt: np.ndarray
    mt: np.ndarray
    m: float
    lam: np.ndarray
    lam_err: np.ndarray
    r_out: np.ndarray
    r_out_err: np.ndarray
    r_side: np.ndarray
    r_side_err: np.ndarray
    r_long: np.ndarray
    r_long_err: np.ndarray
    r_os2: np.ndarray
    r_os2_err: np.ndarray
    mom_out: np.ndarray
    mom_side: np.ndarray
    mom_long: np.ndarray
    mom_os2: np.ndarray
    mom_ol2: np.ndarray
    spectrum: np.ndarray
    q_out: np.ndarray
    q_side: np.ndarray
    q_long: np.ndarray
    c2: np.ndarray
    elements: np.ndarray
    settings: dict = field(default_factory=dict)

    ARRAYS = ("kt", "mt", "lam", "lam_err", "r_out", "r_out_err", "r_side", "r_side_err", "r_long", "r_long_err",
              "r_os2", "r_os2_err", "mom_out", "mom_side", "mom_long", "mom_os2", "mom_ol2", "spectrum", "q_out",
              "q_side", "q_long", "c2", "elements")

    @classmethod
    def build(cls, kt, m, c2, q_out, q_side, q_long, var, spectrum, fits, counts, settings) -> HBTResult:
        nbin = kt.size
        if any(f is None for f in fits):
            par = np.full((nbin, 5), np.nan)
            err = np.full((nbin, 5), np.nan)
        else:
            par = np.array([f[0] for f in fits])
            err = np.array([f[1] for f in fits])
        mom = np.sqrt(np.maximum(var[:, :3], 0.0))
        return cls(kt, np.sqrt(m * m + kt * kt), m, par[:, 0], err[:, 0], par[:, 1], err[:, 1], par[:, 2], err[:, 2],
                   par[:, 3], err[:, 3], par[:, 4], err[:, 4], mom[:, 0], mom[:, 1], mom[:, 2], var[:, 3], var[:, 4],
                   np.asarray(spectrum, dtype=float), q_out, q_side, q_long, c2, np.asarray(counts, dtype=float),
                   dict(settings))

    def __len__(self) -> int:
        return int(self.kt.size)

    def arrays(self) -> dict[str, np.ndarray]:
        """The datasets of ``/events/N/hbt`` in spherio.h5: every name of ``ARRAYS`` (float64), with ``attributes()``
        for the group's attributes."""
        return {name: np.asarray(getattr(self, name), dtype=np.float64) for name in self.ARRAYS}

    def attributes(self) -> dict[str, float | int]:
        """Scalars for the HDF5 group's attributes: m [GeV] and the settings of evghbt()."""
        return {"m": float(self.m), **self.settings}

    def table(self) -> str:
        """A text table, one line per K_T bin, after a '#' header naming the columns and their units."""
        cols = [("KT[GeV]", self.kt), ("mT[GeV]", self.mt), ("lambda", self.lam), ("dlambda", self.lam_err),
                ("Rout[fm]", self.r_out), ("dRout[fm]", self.r_out_err), ("Rside[fm]", self.r_side),
                ("dRside[fm]", self.r_side_err), ("Rlong[fm]", self.r_long), ("dRlong[fm]", self.r_long_err),
                ("Ros2[fm^2]", self.r_os2), ("dRos2[fm^2]", self.r_os2_err), ("Rout_mom[fm]", self.mom_out),
                ("Rside_mom[fm]", self.mom_side), ("Rlong_mom[fm]", self.mom_long), ("Ros2_mom[fm^2]", self.mom_os2)]
        width = max(13, *(len(name) + 1 for name, _ in cols))
        settings = " ".join(f"{k}={v}" for k, v in self.attributes().items())
        lines = [f"# HBT radii (LCMS, out-side-long; Gaussian fit and source moments); {settings}",
                 "#" + "".join(f"{name:>{width}}" for name, _ in cols)[1:]]
        for j in range(len(self)):
            lines.append("".join(f"{float(v[j]):>{width}.5g}" for _, v in cols))
        return "\n".join(lines) + "\n"
