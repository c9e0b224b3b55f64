"""The ``ibugflg`` presets of spherio() (settempsphdenovo, seteosmode), as data.

The manual's rule: a value set by the preset of ``ibugflg`` has a higher priority than the option file (and, in
spherio, than ``--set`` on the command line); every override of a value the user gave is logged as a warning.

A preset does two things:

* ``overrides``: keyword values it imposes (``ibugflg 08`` is ``ieos 04``, ``idimension 2``, ``itrobmode 08``);
* ``features``: scenarios it asks for that no keyword expresses (the Gaussian-like IC of 09 and 11, the
  freeze-out temperatures chosen from the impact parameter of 20, ...). The pipeline checks each against what
  this build of spherio provides before anything is computed, and refuses the job (exit status 3) where one is not
  built or not provided: 21's yields multiplied by 10 and 30's original equation of motion are not provided
  (``plan.UNSUPPORTED`` gives the reasons).

Decisions where the manual is vague (written down in docs/options.md too):

* "NEXUS IC" in the manual means initial conditions from the event generator: the preset leaves ``icomode`` as the
  option file sets it (an .ico file, or arrays in memory), rather than forcing ``icomode 00``.
* ``ibugflg 08``: the manual's text suggests ``itrobmode 01``, its list of ``itrobmode`` ties ``08`` to
  ``ibugflg 08``; spherio follows the list (``itrobmode 08``).
* "original EOS without strangeness" is ``ieos 01`` and "new EOS with strangeness" ``ieos 02``.
* ``03`` and ``07`` are reserved: choosing one is an error.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from .keywords import IBUGFLG_MODES


@dataclass(frozen=True)
class Feature:
    """A piece of physics a run asks for: the pipeline ``stage`` that provides it and a ``name`` within it."""

    stage: str
    name: str

    def __str__(self) -> str:
        return f"{self.stage}: {self.name}"


GAUSSIAN_IC = Feature("ic", "Gaussian-like IC (ibugflg 09/11)")
TF_FROM_B = Feature("freezeout", "freeze-out temperatures from the impact parameter (settempsphdenovo, ibugflg 20/21)")
RFACTOR_FROM_B = Feature("ic", "energy rescaling rfactor() from the centrality (rfactorset, ibugflg 20/21)")
YIELDS_X10 = Feature("emission", "yields of some particles multiplied by 10 for v2 (ibugflg 21)")
ORIGINAL_EOM = Feature("hydro", "original equation of motion and kernel function of SPheRIO before v4 (ibugflg 30)")


@dataclass(frozen=True)
class Preset:
    """One ``ibugflg`` mode: what it means, the keyword values it imposes and the scenarios it asks for."""

    code: int
    summary: str
    overrides: Mapping[str, object] = field(default_factory=lambda: MappingProxyType({}))
    features: tuple[Feature, ...] = ()
    reserved: bool = False


def _p(code: int, features: tuple[Feature, ...] = (), reserved: bool = False, **overrides: object) -> Preset:
    return Preset(code, IBUGFLG_MODES[code], MappingProxyType(overrides), features, reserved)


PRESETS: Mapping[int, Preset] = MappingProxyType({p.code: p for p in (
    _p(0),
    _p(1, ieos=1),
    _p(2, ieos=2),
    _p(3, reserved=True),
    _p(7, reserved=True),
    _p(8, ieos=4, idimension=2, itrobmode=8),
    _p(9, (GAUSSIAN_IC,), ieos=3, itrobmode=9),
    _p(10, ieos=3),
    _p(11, (GAUSSIAN_IC,), ieos=2),
    _p(12, ieos=2, itrobmode=12),
    _p(13, ieos=2, itrobmode=13),
    _p(15, ieos=4, idimension=2, itrobmode=15),
    _p(20, (RFACTOR_FROM_B, TF_FROM_B), ieos=2),
    _p(21, (RFACTOR_FROM_B, TF_FROM_B, YIELDS_X10), ieos=2),
    _p(30, (ORIGINAL_EOM,), ieos=1),
)})
