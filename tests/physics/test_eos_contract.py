"""The contract every registered EOS passes (gala-style: a new ieos is tested by being registered).

The checks, and the reasons of their tolerances: tests/helpers/eos_contract.py.
"""

from __future__ import annotations

import pytest

from spherio_cli.eos import FAMILIES, build, registry
from spherio_cli.options import loads

from ..helpers.eos_contract import (
    check_baryon_density_is_dP_dmuB,
    check_checks_for_ztr_name_the_eos,
    check_entropy_is_dP_dT,
    check_entropy_representation_round_trips,
    check_euler_relation,
    check_grand_canonical_and_entropy_representations_agree,
    check_mixed_phase_has_zero_sound_speed,
    check_outside_the_covered_range_is_flagged,
    check_outside_the_domain_is_flagged_never_nan,
    check_sound_speed_is_bounded_and_is_dP_de,
)
from ..helpers.paths import ROOT

pytestmark = pytest.mark.slow  # 59 s on the 2-core CI machine: outside make test-fast

USER_EOS = "set usereos conformal_eos:ConformalEOS"  # the example user EOS next to optns/auau.optns


def test_the_families_table_names_every_registered_eos():
    reg = registry()
    assert set(reg) == set(FAMILIES)
    for n, factory in reg.items():
        assert factory.__module__ == f"spherio_cli.eos.{FAMILIES[n]}", n


@pytest.fixture(params=sorted(FAMILIES), ids=lambda n: f"ieos{n:02d}")
def eos(request):
    text = f"set ieos {request.param:02d}" + (f" {USER_EOS}" if request.param == 99 else "")
    return build(loads(text, str(ROOT / "optns" / "contract.optns")))


def test_euler_relation(eos):
    check_euler_relation(eos)


def test_entropy_is_dP_dT(eos):
    check_entropy_is_dP_dT(eos)


def test_baryon_density_is_dP_dmuB(eos):
    check_baryon_density_is_dP_dmuB(eos)


def test_sound_speed_is_bounded_and_is_dP_de(eos):
    check_sound_speed_is_bounded_and_is_dP_de(eos)


def test_entropy_representation_round_trips(eos):
    check_entropy_representation_round_trips(eos)


def test_grand_canonical_and_entropy_representations_agree(eos):
    check_grand_canonical_and_entropy_representations_agree(eos)


def test_outside_the_domain_is_flagged_never_nan(eos):
    check_outside_the_domain_is_flagged_never_nan(eos)


def test_checks_for_ztr_name_the_eos(eos):
    check_checks_for_ztr_name_the_eos(eos)


def test_outside_the_covered_range_is_flagged(eos):
    check_outside_the_covered_range_is_flagged(eos)


def test_mixed_phase_has_zero_sound_speed(eos):
    check_mixed_phase_has_zero_sound_speed(eos)
