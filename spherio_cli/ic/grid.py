"""One event's initial condition on a lattice: the arrays IcoE, IcoV, IcoF and the header of a .ico file.

:class:`ICGrid` is what config() / latt() start from when the IC comes from a file (manual, section I,
"Initialization", first method, ``icomode 00``): latt() loops over the lattice sites and setin() gives the SPH
particle at each site its velocity and its energy (or entropy) density. This module only holds and checks the
lattice; building SPH particles from it is the lattice module's job.

Conventions (the manual names the arrays but not their meaning; where it is silent spherio follows EPOS, whose
ico code writes these files; the evidence is quoted so that a reader can check it):

* **Sites are cell centres.** Site ``i = 1..nx`` (Fortran) sits at ``x_i = xmin + (i - 1/2) (xmax - xmin) / nx``,
  so the box ``[xmin, xmax]`` is divided into ``nx`` cells of width ``dx = (xmax - xmin) / nx`` and the sites are
  their centres; likewise y and z (eta). Evidence, EPOS4 ``src/KW/ico.f`` (alisw/EPOS4): IcoStr() fills the
  arrays with ``dxico=(xmaxico-xminico)/nxico`` and names the site position ``xix=xminico+(ix-0.5)*(xmaxico-
  xminico)/nxico``, amaxIcoE() reports the maximum at the same ``x=xminico+(i-0.5)*(xmaxico-xminico)/nxico``, and
  the array dimension comment says "nb of bins"; EPOS4 ``src/KW/h.f`` hlle() interpolates IcoE between the points
  ``xj=xminico+(jx-0.5)*delxico`` with ``delxico=(xmaxico-xminico)/nxico``. (vHLLE's ``icEpos.cpp`` reads another
  EPOS export, a table of ``x y z e vx vy vz`` rows, whose first row sits at ``xmin`` and whose step is
  ``(xmax-xmin)/(NX-1)``; that is not the .ico file and not its convention.)
* **IcoE** ``e[ix, iy, iz]``: the energy density in the fluid's rest frame [GeV/fm^3] (EPOS4 ico.f: "energy
  density in the comoving frame"). A grid read from TRENTo holds an entropy-like density instead
  (``kind == "entropy"``, see :mod:`spherio_cli.ic.trento`).
* **IcoV** ``v[:, ix, iy, iz] = (v_x, v_y, v_eta)``: the flow velocity in hyperbolic coordinates (EPOS4 ico.f:
  "flow velocity in hyperbolic coordinates v=(vx,vy,veta=vz/tau) with the velocity in the frame moving with
  rapidity eta"; hlle() feeds ``vz = IcoV(3) * tau0`` to the fluid). So ``v_x, v_y`` are dimensionless and ``v_eta``
  is in 1/fm; the velocity in the local frame is ``(v_x, v_y, tau0 v_eta)`` (:attr:`ICGrid.v_local`), and
  ``|v_local| < 1`` is required at every site.
* **IcoF** ``f[:, ix, iy, iz] = (n_u, n_d, n_s)``: net up, down and strange quark densities in the rest frame
  [fm^-3] (EPOS4 ico.f: "net flavor density in the comoving frame"; hlle() reads them as ``fu, fd, fs`` and
  forms ``nb=(fu+fd+fs)/3``, ``nq=(2*fu-fd-fs)/3``, ``ns=-fs``). :attr:`ICGrid.baryon`, :attr:`ICGrid.charge` and
  :attr:`ICGrid.strangeness` give those three densities.
* ``nz == 1`` is a boost-invariant (2+1D) IC (:attr:`ICGrid.boost_invariant`): the one z site is the middle of
  ``[zmin, zmax]``, and ``zmin == zmax`` is allowed for it (some writers put 0 0 there).

Arrays are float64, C-ordered, read-only copies, indexed ``[ix, iy, iz]`` with 0-based indices (the file's Fortran
``IcoE(ix,iy,iz)`` is ``e[ix-1, iy-1, iz-1]``).
"""

from __future__ import annotations

import math
import operator
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Literal

import numpy as np

Kind = Literal["energy", "entropy"]
KINDS: tuple[str, ...] = ("energy", "entropy")
UNITS: Mapping[str, str] = MappingProxyType({"energy": "GeV/fm^3", "entropy": "1/fm^3"})

#: The integer header fields of a .ico file, in the file's order.
INT_FIELDS = ("iversn", "laproj", "maproj", "latarg", "matarg", "ikolmx", "ikolmxx", "ninicon")
#: The real header fields.
FLOAT_FIELDS = ("engy", "bminim", "bmaxim", "tau0", "xmin", "xmax", "ymin", "ymax", "zmin", "zmax")


def _frozen(a: object, name: str, shape: tuple[int, ...] | None, ndim: int) -> np.ndarray:
    """A read-only C-ordered float64 copy of ``a``, checked for its shape and for NaN / inf."""
    arr = np.array(a, dtype=np.float64, order="C", copy=True)
    if arr.ndim != ndim or (shape is not None and arr.shape != shape):
        want = shape if shape is not None else f"{ndim} dimensions"
        raise ValueError(f"ICGrid.{name} has shape {arr.shape}; expected {want}")
    if not np.isfinite(arr).all():
        raise ValueError(f"ICGrid.{name} holds NaN or infinite values")
    arr.setflags(write=False)
    return arr


def first_bad_site(e: np.ndarray, v: np.ndarray, tau0: float) -> tuple[str, tuple[int, int, int]] | None:
    """The first site, in the file's Fortran order (ix fastest), where ``e < 0`` or ``|v_local| >= 1``.

    Returns ``("e", (ix, iy, iz))`` or ``("v", (ix, iy, iz))`` with 0-based indices, or None when every site is
    fine. Negative densities are looked for first (IcoE comes first in the file).
    """
    for what, bad in (("e", e < 0.0), ("v", speed(v, tau0) >= 1.0)):
        if bad.any():
            flat = int(np.flatnonzero(bad.ravel(order="F"))[0])
            ix, iy, iz = np.unravel_index(flat, bad.shape, order="F")
            return what, (int(ix), int(iy), int(iz))
    return None


def speed(v: np.ndarray, tau0: float) -> np.ndarray:
    """``|v_local| = sqrt(v_x^2 + v_y^2 + (tau0 v_eta)^2)`` per site, for ``v`` of shape (3, nx, ny, nz)."""
    return np.sqrt(v[0] ** 2 + v[1] ** 2 + (tau0 * v[2]) ** 2)


@dataclass(frozen=True, eq=False, kw_only=True)
class ICGrid:
    """One event's lattice IC: IcoE, IcoV, IcoF on an ``nx x ny x nz`` lattice at ``tau0``, with the .ico header.

    Arrays (float64, read-only, 0-based ``[ix, iy, iz]``; conventions in the module docstring):

    * ``e``: (nx, ny, nz), IcoE, the rest-frame energy density [GeV/fm^3] (``kind="energy"``) or an entropy
      density [1/fm^3] (``kind="entropy"``, from TRENTo); ``e >= 0``.
    * ``v``: (3, nx, ny, nz), IcoV = ``(v_x, v_y, v_eta)``, ``v_eta`` in 1/fm; ``|v_local| < 1``.
    * ``f``: (3, nx, ny, nz), IcoF = net ``(n_u, n_d, n_s)`` quark densities [1/fm^3].

    Box and time: the lattice covers ``[xmin, xmax] x [ymin, ymax]`` [fm] and ``[zmin, zmax]`` in eta, divided
    into cells whose centres are the sites (:meth:`site_coordinates`); ``tau0`` [fm/c] is the .ico's tauico,
    SPheRIO's initial time tempoico. ``max > min`` on every axis, except ``zmax == zmin`` when ``nz == 1``.

    The rest is the .ico header, kept to write the file back (the manual calls it irrelevant or for EPOS
    compatibility): ``iversn`` the file version; ``laproj maproj latarg matarg`` charge and mass numbers of the
    projectile and target; ``engy`` the incident energy [GeV]; ``bminim bmaxim`` the impact parameter range [fm];
    ``ikolmx ikolmxx`` the range of the number of binary collisions (EPOS: ikolmn, ikolmx); ``ninicon`` the
    number of EPOS events averaged into the IC. ``meta`` holds what another source says about the event (TRENTo's
    ``b npart mult e2 e3 e4 e5``), empty for a .ico file.

    Two grids are equal (``==``) when every field is, the arrays bit for bit.
    """

    e: np.ndarray
    v: np.ndarray
    f: np.ndarray
    tau0: float
    xmin: float
    xmax: float
    ymin: float
    ymax: float
    zmin: float
    zmax: float
    kind: Kind = "energy"
    iversn: int = 0
    laproj: int = 0
    maproj: int = 0
    latarg: int = 0
    matarg: int = 0
    engy: float = 0.0
    bminim: float = 0.0
    bmaxim: float = 0.0
    ikolmx: int = 0
    ikolmxx: int = 0
    ninicon: int = 1
    meta: Mapping[str, float | int | str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        put = object.__setattr__
        if self.kind not in KINDS:
            raise ValueError(f"ICGrid.kind is {self.kind!r}; expected one of {', '.join(KINDS)}")
        for name in INT_FIELDS:
            put(self, name, operator.index(getattr(self, name)))
        for name in FLOAT_FIELDS:
            value = float(getattr(self, name))
            if not math.isfinite(value):
                raise ValueError(f"ICGrid.{name} is {value}; expected a finite number")
            put(self, name, value)
        if not self.tau0 > 0.0:
            raise ValueError(f"ICGrid.tau0 is {self.tau0}; expected tau0 > 0")
        e = _frozen(self.e, "e", None, 3)
        if min(e.shape) < 1:
            raise ValueError(f"ICGrid.e has shape {e.shape}; expected at least one site per axis")
        put(self, "e", e)
        put(self, "v", _frozen(self.v, "v", (3, *e.shape), 4))
        put(self, "f", _frozen(self.f, "f", (3, *e.shape), 4))
        for axis, lo, hi in (("x", self.xmin, self.xmax), ("y", self.ymin, self.ymax), ("z", self.zmin, self.zmax)):
            if not (hi > lo or (axis == "z" and hi == lo and e.shape[2] == 1)):
                raise ValueError(f"ICGrid box: {axis}max = {hi} is not above {axis}min = {lo}")
        bad = first_bad_site(self.e, self.v, self.tau0)
        if bad is not None:
            what, site = bad
            problem = "a negative density" if what == "e" else "|v_local| >= 1"
            raise ValueError(f"ICGrid has {problem} at site [ix, iy, iz] = {list(site)} (0-based)")
        put(self, "meta", MappingProxyType(dict(self.meta)))

    # --- shape and geometry ---------------------------------------------------------------------------------

    @property
    def shape(self) -> tuple[int, int, int]:
        """``(nx, ny, nz)``, the .ico's nxico nyico nzico."""
        nx, ny, nz = self.e.shape
        return nx, ny, nz

    @property
    def nx(self) -> int:
        return self.e.shape[0]

    @property
    def ny(self) -> int:
        return self.e.shape[1]

    @property
    def nz(self) -> int:
        return self.e.shape[2]

    @property
    def boost_invariant(self) -> bool:
        """True for a 2+1D IC: one site in eta (``nz == 1``)."""
        return self.nz == 1

    @property
    def spacing(self) -> tuple[float, float, float]:
        """The cell sizes ``(dx, dy, deta) = ((xmax - xmin)/nx, ...)`` [fm, fm, 1]."""
        return ((self.xmax - self.xmin) / self.nx, (self.ymax - self.ymin) / self.ny, (self.zmax - self.zmin) / self.nz)

    def site_coordinates(self, mesh: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The sites' ``x, y`` [fm] and ``z`` (eta) coordinates: the cell centres ``xmin + (i + 1/2) dx``.

        By default three 1-D axes of lengths nx, ny, nz; with ``mesh=True`` three (nx, ny, nz) arrays
        (``numpy.meshgrid(..., indexing="ij")``), so that ``x[ix, iy, iz]`` is the x of site ``e[ix, iy, iz]``.
        """
        bounds = ((self.xmin, self.xmax, self.nx), (self.ymin, self.ymax, self.ny), (self.zmin, self.zmax, self.nz))
        axes = tuple(lo + (np.arange(n) + 0.5) * (hi - lo) / n for lo, hi, n in bounds)
        if mesh:
            x, y, z = np.meshgrid(*axes, indexing="ij")
            return x, y, z
        return axes[0], axes[1], axes[2]

    # --- derived fields -------------------------------------------------------------------------------------

    @property
    def unit(self) -> str:
        """The unit of :attr:`e`: GeV/fm^3 for an energy density, 1/fm^3 for an entropy density."""
        return UNITS[self.kind]

    @property
    def v_local(self) -> np.ndarray:
        """``(v_x, v_y, tau0 v_eta)``, (3, nx, ny, nz): the velocity in the frame moving with rapidity eta."""
        return np.stack([self.v[0], self.v[1], self.tau0 * self.v[2]])

    @property
    def baryon(self) -> np.ndarray:
        """Net baryon density ``(n_u + n_d + n_s) / 3`` [1/fm^3], (nx, ny, nz)."""
        return (self.f[0] + self.f[1] + self.f[2]) / 3.0

    @property
    def charge(self) -> np.ndarray:
        """Net electric charge density ``(2 n_u - n_d - n_s) / 3`` [1/fm^3], (nx, ny, nz)."""
        return (2.0 * self.f[0] - self.f[1] - self.f[2]) / 3.0

    @property
    def strangeness(self) -> np.ndarray:
        """Net strangeness density ``-n_s`` [1/fm^3], (nx, ny, nz)."""
        return -self.f[2]

    # --- equality -------------------------------------------------------------------------------------------

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ICGrid):
            return NotImplemented
        scalars = ("kind", *INT_FIELDS, *FLOAT_FIELDS)
        if any(getattr(self, n) != getattr(other, n) for n in scalars):
            return False
        if any(math.copysign(1.0, getattr(self, n)) != math.copysign(1.0, getattr(other, n)) for n in FLOAT_FIELDS):
            return False  # -0.0 and 0.0 differ in a bit-for-bit comparison
        if dict(self.meta) != dict(other.meta):
            return False
        return all(a.shape == b.shape and a.tobytes() == b.tobytes()
                   for a, b in ((self.e, other.e), (self.v, other.v), (self.f, other.f)))

    __hash__ = None  # type: ignore[assignment]
