"""ic/grid.py: ICGrid, the lattice IC (IcoE, IcoV, IcoF) with its conventions: cell-centred sites, v_eta, u d s."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.ic import ICGrid


def make(shape=(2, 3, 1), tau0=0.6, **kw) -> ICGrid:
    nz = shape[2]
    fields = dict(e=np.ones(shape), v=np.zeros((3, *shape)), f=np.zeros((3, *shape)), tau0=tau0,
                  xmin=-1.0, xmax=1.0, ymin=-3.0, ymax=3.0, zmin=-0.5 if nz > 1 else 0.0, zmax=0.5 if nz > 1 else 0.0)
    fields.update(kw)
    return ICGrid(**fields)


def test_sites_are_cell_centres_as_in_epos():
    # EPOS4 ico.f: xix = xminico + (ix-0.5)*(xmaxico-xminico)/nxico
    g = make((2, 3, 4), zmin=-2.0, zmax=2.0)
    x, y, z = g.site_coordinates()
    np.testing.assert_allclose(x, [-0.5, 0.5])
    np.testing.assert_allclose(y, [-2.0, 0.0, 2.0])
    np.testing.assert_allclose(z, [-1.5, -0.5, 0.5, 1.5])
    assert g.spacing == (1.0, 2.0, 1.0)
    X, Y, Z = g.site_coordinates(mesh=True)
    assert X.shape == Y.shape == Z.shape == (2, 3, 4)
    assert (X[1, 2, 3], Y[1, 2, 3], Z[1, 2, 3]) == (0.5, 2.0, 1.5)


def test_one_eta_site_is_boost_invariant_and_may_have_an_empty_eta_range():
    g = make((2, 3, 1))
    assert g.boost_invariant and g.shape == (2, 3, 1) and (g.nx, g.ny, g.nz) == (2, 3, 1)
    assert g.site_coordinates()[2].tolist() == [0.0]
    assert not make((2, 3, 2)).boost_invariant
    with pytest.raises(ValueError, match=r"zmax = 0\.0 is not above zmin = 0\.0"):
        make((2, 3, 2), zmin=0.0, zmax=0.0)
    with pytest.raises(ValueError, match=r"xmax = -1\.0 is not above xmin = -1\.0"):
        make(xmax=-1.0)


def test_flavour_densities_give_baryon_charge_and_strangeness_as_epos_hlle():
    f = np.zeros((3, 1, 1, 1))
    f[:, 0, 0, 0] = (0.3, 0.6, 0.9)  # n_u n_d n_s
    g = make((1, 1, 1), f=f)
    assert g.baryon[0, 0, 0] == pytest.approx(0.6)
    assert g.charge[0, 0, 0] == pytest.approx((0.6 - 0.6 - 0.9) / 3)
    assert g.strangeness[0, 0, 0] == -0.9


def test_the_speed_limit_applies_to_the_local_velocity_with_tau0_v_eta():
    v = np.zeros((3, 1, 1, 1))
    v[2] = 1.5  # v_eta [1/fm]: tau0 * v_eta = 0.9 at tau0 = 0.6
    g = make((1, 1, 1), v=v, tau0=0.6)
    assert g.v_local[2, 0, 0, 0] == pytest.approx(0.9)
    with pytest.raises(ValueError, match=r"\|v_local\| >= 1 at site"):
        make((1, 1, 1), v=v, tau0=1.0)


@pytest.mark.parametrize(("change", "message"), [
    ({"e": -np.ones((2, 3, 1))}, "negative density"),
    ({"e": np.ones((2, 3))}, "ICGrid.e has shape"),
    ({"v": np.zeros((3, 2, 3, 2))}, "ICGrid.v has shape"),
    ({"f": np.full((3, 2, 3, 1), np.nan)}, "NaN"),
    ({"tau0": 0.0}, "tau0 > 0"),
    ({"engy": float("inf")}, "ICGrid.engy"),
    ({"kind": "pressure"}, "ICGrid.kind"),
])
def test_an_inconsistent_grid_is_refused(change, message):
    with pytest.raises(ValueError, match=message):
        make(**change)


def test_arrays_are_read_only_float64_copies():
    e = np.ones((2, 3, 1), dtype=np.float32)
    g = make(e=e)
    e[0, 0, 0] = 5.0
    assert g.e.dtype == np.float64 and g.e[0, 0, 0] == 1.0 and g.e.flags.c_contiguous
    with pytest.raises(ValueError):
        g.e[0, 0, 0] = 2.0
    with pytest.raises(AttributeError):
        g.tau0 = 1.0  # type: ignore[misc]


def test_equality_is_bit_for_bit():
    assert make() == make()
    e = np.ones((2, 3, 1))
    e[1, 2, 0] = np.nextafter(1.0, 2.0)
    assert make() != make(e=e)
    assert make(engy=0.0) != make(engy=-0.0)
    assert make(meta={"b": 1.0}) != make()
    assert make().unit == "GeV/fm^3" and make(kind="entropy").unit == "1/fm^3"
