"""FreezeoutSurface.of: the surface from the arrays that describe it, the optional parts defaulted."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.state import FreezeoutSurface


def required(n: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(4)
    return {"xfrs": rng.random((n, 4)), "ufrs": rng.random((n, 3)), "snfz": rng.random(n), "ssfz": rng.random(n),
            "edfz": rng.random(n), "prfz": rng.random(n), "tempfz": rng.random(n), "nrfz": rng.random((n, 4)),
            "sfrs": rng.random((n, 4))}


def test_the_optional_arrays_take_their_defaults():
    s = FreezeoutSurface.of(2, 0.14, **required(5))
    assert len(s) == 5
    np.testing.assert_array_equal(s.ident, np.arange(5))
    assert s.kind.dtype == np.int8 and not s.kind.any()
    assert s.hasxn.dtype == np.bool_ and not s.hasxn.any()
    assert s.xfrsxn.shape == (5, 4) and s.ufrsxn.shape == (5, 3) and not s.sfrsxn.any()
    assert not (s.bnfz.any() or s.mfrs.any() or s.msfrs.any() or s.ppfz.any())


def test_given_optional_arrays_are_kept():
    s = FreezeoutSurface.of(3, 0.14, **required(3), ident=np.array([7, 8, 9]), ppfz=np.full(3, 0.5))
    np.testing.assert_array_equal(s.ident, [7, 8, 9])
    np.testing.assert_array_equal(s.ppfz, 0.5)


def test_a_missing_required_array_or_an_unknown_name_is_refused():
    arrays = required(3)
    del arrays["sfrs"]
    with pytest.raises(TypeError, match="sfrs must be given"):
        FreezeoutSurface.of(2, 0.14, **arrays)
    with pytest.raises(TypeError, match="no array sfrz"):
        FreezeoutSurface.of(2, 0.14, **required(3), sfrz=np.zeros(3))
