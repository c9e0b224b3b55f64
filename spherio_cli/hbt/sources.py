"""Synthetic freeze-out surfaces with known HBT radii, for the tests and for validation.

- :func:`static_gaussian`: a 3+1D source at rest in the Cartesian frame, emitting at one time t0, with a Gaussian
  profile exp(-r^2/(2 R^2)) on a cubic lattice of spacing ``a_over_R`` R out to ``reach`` R. Each element is a piece
  of the hypersurface t = t0 written in Milne coordinates: tau = sqrt(t0^2 - z^2), eta_s = atanh(z/t0),
  dSigma_mu = V (cosh eta_s, 0, 0, tau sinh eta_s) and u = (0, 0, -sinh eta_s) (u^t = 1, u^z = 0), V the lattice
  cell times the Gaussian. Its emission function is the same Gaussian at every K, so R_out = R_side = R_long = R
  (beta_T t~ = 0 at one time; the Fourier transform of the sampled Gaussian differs from the continuous one by the
  aliases, ~exp(-2 pi^2 (R/a)^2) = e^-79 for a = R/2).
- :func:`bjorken`: a 2+1D boost-invariant source at one tau_f, Gaussian transverse profile of width R on a square
  lattice, dSigma_mu = (tau_f V, 0, 0, 0) per unit eta_s, optional linear transverse flow u_T = flow r/R.
"""

from __future__ import annotations

import numpy as np

from ..state import FreezeoutSurface


def surface_from(dim: int, xfrs: np.ndarray, ufrs: np.ndarray, sfrs: np.ndarray, T: float | np.ndarray,
                 kind: int = 0) -> FreezeoutSurface:
    """A FreezeoutSurface with the given points, flow, dSigma and T [GeV] (thermal kind; the thermodynamic arrays
    other than T are placeholders: s = 1, nu = u.dSigma)."""
    n = xfrs.shape[0]
    z = np.zeros(n)
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", ufrs, ufrs))
    ucon = np.column_stack([gamma, ufrs[:, :2], ufrs[:, 2] / xfrs[:, 0]])
    nu = np.einsum("ij,ij->i", sfrs, ucon)
    temp = np.broadcast_to(np.asarray(T, dtype=float), (n,)).copy()
    return FreezeoutSurface.of(dim, float(np.max(temp)) if n else 0.0, xfrs=xfrs, ufrs=ufrs, snfz=nu,
                               ssfz=np.ones(n), edfz=z, prfz=z, tempfz=temp, nrfz=np.zeros((n, 4)), sfrs=sfrs,
                               kind=np.full(n, kind, np.int8))


def _lattice(R: float, a_over_R: float, reach: float, dims: int) -> tuple[np.ndarray, float]:
    a = a_over_R * R
    g = np.arange(-int(np.floor(reach / a_over_R)), int(np.floor(reach / a_over_R)) + 1) * a
    return np.stack([v.ravel() for v in np.meshgrid(*([g] * dims), indexing="ij")], axis=1), a


def static_gaussian(R: float = 4.0, t0: float = 30.0, T: float = 0.12, a_over_R: float = 0.5, reach: float = 5.0,
                    centre: tuple[float, float] = (0.0, 0.0)) -> FreezeoutSurface:
    """The static Gaussian source of the module docstring (R, t0 [fm], T [GeV]; centre: (x, y) shift [fm])."""
    pts, a = _lattice(R, a_over_R, reach, 3)
    x, y, zc = pts.T
    if reach * R >= t0:
        raise ValueError("static_gaussian: the source must lie inside |z| < t0")
    w = np.exp(-(x * x + y * y + zc * zc) / (2.0 * R * R)) * a ** 3
    eta = np.arctanh(zc / t0)
    tau = np.sqrt(t0 * t0 - zc * zc)
    zero = np.zeros_like(x)
    xfrs = np.column_stack([tau, x + centre[0], y + centre[1], eta])
    ufrs = np.column_stack([zero, zero, -np.sinh(eta)])
    sfrs = np.column_stack([w * np.cosh(eta), zero, zero, w * tau * np.sinh(eta)])
    return surface_from(3, xfrs, ufrs, sfrs, T)


def bjorken(R: float = 5.0, tau: float = 8.0, T: float = 0.12, flow: float = 0.0, a_over_R: float = 0.5,
            reach: float = 5.0, centre: tuple[float, float] = (0.0, 0.0)) -> FreezeoutSurface:
    """The boost-invariant source of the module docstring (R, tau [fm], T [GeV], flow: u_T at r = R)."""
    pts, a = _lattice(R, a_over_R, reach, 2)
    x, y = pts.T
    n = x.size
    w = np.exp(-(x * x + y * y) / (2.0 * R * R)) * a ** 2
    xfrs = np.column_stack([np.full(n, tau), x + centre[0], y + centre[1], np.zeros(n)])
    ufrs = np.column_stack([flow * x / R, flow * y / R, np.zeros(n)])
    sfrs = np.column_stack([tau * w, np.zeros(n), np.zeros(n), np.zeros(n)])
    return surface_from(2, xfrs, ufrs, sfrs, T)
