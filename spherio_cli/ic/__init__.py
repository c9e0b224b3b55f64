"""Initial conditions: the initialisation block of the manual (section I), config() / latt() / setin().

config() divides space into a lattice and latt() loops over its sites, where setin() gives each SPH particle its
velocity and its energy (or entropy) density. This package holds what they start from:

* :class:`ICGrid` (:mod:`.grid`): one event's IC on a lattice, IcoE / IcoV / IcoF with the .ico header, and the
  conventions the manual leaves open (sites at cell centres; IcoV = (v_x, v_y, v_eta); IcoF = net u, d, s);
* :func:`read_ico` / :func:`write_ico` (:mod:`.ico`): the .ico file of the first IC method (``fname ico FILE``,
  ``set icomode 00``), read strictly as SPheRIO's Fortran transcript reads it, written back bit for bit;
* :func:`read_trento` (:mod:`.trento`): a TRENTo event (text or HDF5) as a boost-invariant entropy-density grid;
* :func:`to_particles` (:mod:`.lattice`): config() / latt() / setin(), the SPH particles of a grid (fluid, the cold
  ones kept aside, a report); :func:`newvel` (Landau matching) and :func:`grid_from_tmunu` for a tensor IC;
* the built-in generators (:mod:`.generators`): :func:`glauber_grid`, :func:`gaussian_grid` (ibugflg 09/11),
  :func:`bjorken_slab`, :func:`gubser_grid`, and :func:`entropy_to_energy` to write an entropy grid as a .ico;
* :func:`rfactorset` / :func:`rfactorprint` (:mod:`.rfactor`, which also has rfactor(); not re-exported, so that
  ``spherio_cli.ic.rfactor`` stays the module): the energy rescaling factor R(eta);
* :func:`settrinimode` / :func:`machconeini` (:mod:`.boost`): the initial transverse boosts of itrinimode.

The generators are imported on first use (module ``__getattr__``): they need :mod:`.glauber`, hence numba, which
``spherio --help`` and ``spherio check`` should not pay for.
"""

from .boost import MachCone, machconeini, settrinimode
from .grid import ICGrid
from .ico import format_ico, read_ico, write_ico
from .lattice import LatticeReport, grid_from_tmunu, newvel, to_particles
from .rfactor import RFactor, rfactorprint, rfactorset
from .trento import read_trento, trento_cells, trento_events

_LAZY = ("bjorken_slab", "entropy_to_energy", "gaussian_grid", "glauber_grid", "glauber_grid_from_config",
         "gubser_grid")


def __getattr__(name: str) -> object:
    if name in _LAZY:
        from . import generators

        return getattr(generators, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["ICGrid", "LatticeReport", "MachCone", "RFactor", "bjorken_slab", "entropy_to_energy", "format_ico",
           "gaussian_grid", "glauber_grid", "glauber_grid_from_config", "grid_from_tmunu", "gubser_grid",
           "machconeini", "newvel", "read_ico", "read_trento", "rfactorprint", "rfactorset",
           "settrinimode", "to_particles", "trento_cells", "trento_events", "write_ico"]
