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


def test_the_shear_tensor_of_a_moving_element_is_orthogonal_traceless_and_boosts_to_its_rest_frame():
    """FreezeoutSurface.shear_tensor rebuilds pi^{mu nu} from the five stored components (3+1D flow with an eta
    part): u_mu pi^{mu nu} = 0 and pi^mu_mu = 0; evgen's rest-frame stress keeps the invariant pi_{mu nu} pi^{mu nu}
    and is traceless there (a wrong boost or reconstruction fails both)."""
    from spherio_cli.emission.evgen import rest_frame_shear

    rng = np.random.default_rng(12)
    n = 50
    s = FreezeoutSurface.of(3, 0.14, **required(n), pifz=rng.normal(0.0, 0.01, (n, 5)))
    s.ufrs[:] = rng.normal(0.0, 0.8, (n, 3))
    s.edfz[:], s.prfz[:], s.tempfz[:] = 0.5, 0.15, 0.15
    full = s.shear_tensor()
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", s.ufrs, s.ufrs))
    u_low = np.column_stack([gamma, -s.ufrs])  # u_mu in the local frame, metric diag(1, -1, -1, -1)
    np.testing.assert_allclose(np.einsum("nm,nmk->nk", u_low, full), 0.0, atol=1e-15)
    eta = np.array([1.0, -1.0, -1.0, -1.0])
    np.testing.assert_allclose(np.einsum("m,nmm->n", eta, full), 0.0, atol=1e-15)
    c = rest_frame_shear(s) * (2.0 * 0.65 * 0.15**2)
    hat = c[:, [0, 1, 2, 1, 3, 4, 2, 4, 5]].reshape(n, 3, 3)
    np.testing.assert_allclose(np.trace(hat, axis1=1, axis2=2), 0.0, atol=1e-15)
    invariant = np.einsum("m,k,nmk,nmk->n", eta, eta, full, full)
    np.testing.assert_allclose(np.einsum("nij,nij->n", hat, hat), invariant, rtol=1e-10)
