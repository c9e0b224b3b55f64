"""Initial conditions: the initialisation block of the manual (section I), config() / latt() / setin().

config() divides space into a lattice and latt() loops over its sites, where setin() gives each SPH particle its
velocity and its energy (or entropy) density. This package holds what they start from:

* :class:`ICGrid` (:mod:`.grid`): one event's IC on a lattice, IcoE / IcoV / IcoF with the .ico header, and the
  conventions the manual leaves open (sites at cell centres; IcoV = (v_x, v_y, v_eta); IcoF = net u, d, s);
* :func:`read_ico` / :func:`write_ico` (:mod:`.ico`): the .ico file of the first IC method (``fname ico FILE``,
  ``set icomode 00``), read strictly as SPheRIO's Fortran transcript reads it, written back bit for bit;
* :func:`read_trento` (:mod:`.trento`): a TRENTo event (text or HDF5) as a boost-invariant entropy-density grid.
"""

from .grid import ICGrid
from .ico import format_ico, read_ico, write_ico
from .trento import read_trento, trento_cells, trento_events

__all__ = ["ICGrid", "format_ico", "read_ico", "read_trento", "trento_cells", "trento_events", "write_ico"]
