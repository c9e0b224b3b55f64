"""ic/rfactor.py: rfactor() / rfactorset() / rfactorprint() as a small data-driven table."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.ic.rfactor import FORMS, RFACTORS, RFactor, rfactor, rfactorprint, rfactorset

ETA = np.linspace(-8.0, 8.0, 33)


def test_unit_is_the_default_and_is_one():
    rf = rfactorset()
    assert rf.name == "unit" and rf.is_unit
    np.testing.assert_array_equal(rf(ETA), 1.0)
    np.testing.assert_array_equal(rfactor(ETA), 1.0)
    assert rfactor(0.3).shape == ()
    assert rfactorset(engy=200.0, b=3.0, tau0=1.0, ibugflg=0).name == "unit"
    assert RFACTORS[-1].name == "unit" and RFACTORS[-1].auto


def test_ibugflg_20_gets_the_unit_factor_with_a_note():
    rf = rfactorset(engy=200.0, b=2.0, tau0=1.0, ibugflg=20)
    assert rf.name == "bug20" and rf.is_unit and "no numbers" in rf.note
    assert rfactorset(ibugflg=21).name == "bug20"
    assert rfactorset(ibugflg=None).name == "unit"


def test_unknown_name_or_parameter_is_a_clear_error():
    with pytest.raises(ValueError, match=r"unknown rescaling factor 'bug20_t1a0'.*valid: bug20, plateau_gaussian"):
        rfactorset("bug20_t1a0")
    with pytest.raises(ValueError, match="no parameter 'width'"):
        rfactorset("plateau_gaussian", params={"width": 1.0})
    with pytest.raises(ValueError, match="sigma_eta > 0"):
        rfactorset("plateau_gaussian", params={"sigma_eta": 0.0})
    with pytest.raises(ValueError, match="unknown rfactor form"):
        RFactor("x", "spline")


def test_plateau_gaussian_and_gaussian_forms():
    rf = rfactorset("plateau_gaussian")
    assert dict(rf.params) == {"norm": 1.0, "eta_flat": 2.95, "sigma_eta": 0.4}
    d = np.maximum(np.abs(ETA) - 2.95, 0.0)
    np.testing.assert_allclose(rf(ETA), np.exp(-(d**2) / (2 * 0.4**2)), rtol=1e-13)
    assert not rf.is_unit and rf(0.0) == 1.0
    g = rfactorset("gaussian", params={"norm": 2.0, "sigma_eta": 1.5})
    np.testing.assert_allclose(g(ETA), 2.0 * np.exp(-(ETA**2) / 4.5), rtol=1e-13)
    assert set(FORMS) == {"constant", "plateau_gaussian", "gaussian"}
    # selectable by name only
    assert all(r.name == "unit" or r.name == "bug20" for r in RFACTORS if r.auto)


def test_rfactorprint_lists_the_factor_vs_eta():
    rf = rfactorset("plateau_gaussian")
    lines = rfactorprint(rf, [0.0, 3.35, 5.0])
    assert lines[0].startswith("rfactor plateau_gaussian: R = norm exp")
    values = [float(line.split()[1]) for line in lines[-3:]]
    assert values[0] == 1.0 and values[1] == pytest.approx(np.exp(-0.5), rel=1e-7)
    assert len(rfactorprint()) == 2 + 1 + 25  # label, note, header, eta = -6..6 by 0.5
