"""thermal.hrg at few points sums all species groups at once (_sums_stacked) instead of one Python pass per group
(_sums_by_group): the two must give the same numbers to the last bit, the same error first, and the choice is by
size (STACK)."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.hadrons import thermal
from spherio_cli.hadrons.species import load_species

RNG = np.random.default_rng(11)


def _inputs(npt: int, widths: bool, charged: bool):
    T = RNG.uniform(0.03, 0.45, npt)  # up to pions above 0.25 GeV: their quadrature
    T[: 2 * npt // 3] = T[0]  # repeated temperatures: the series' per-temperature Bessel factors
    muB = RNG.uniform(-1.2, 1.2, npt)  # |muB| > m_N: the degenerate Fermi sea of the nucleons
    muS = RNG.uniform(-0.2, 0.2, npt) if charged else np.zeros(npt)
    mu0 = -RNG.uniform(0.0, 0.3, npt)
    Tu, inv = np.unique(T, return_inverse=True)
    groups = thermal._groups(load_species(), widths, True, charged, False)
    return groups, T, np.array([muB, muS, np.zeros(npt), mu0]), Tu, inv.ravel()


@pytest.mark.parametrize("npt", [1, 7, 150])
@pytest.mark.parametrize("widths", [False, True])
@pytest.mark.parametrize("charged", [False, True])
def test_stacked_and_group_by_group_sums_are_the_same_to_the_last_bit(npt, widths, charged):
    args = _inputs(npt, widths, charged)
    stacked, by_group = thermal._sums_stacked(*args), thermal._sums_by_group(*args)
    assert np.all(np.isfinite(stacked)) and stacked.shape == (7, npt)
    np.testing.assert_array_equal(stacked, by_group)


def test_the_first_condensing_group_is_reported_the_same_way():
    groups, T, mus, Tu, inv = _inputs(5, False, True)
    mus[1, 3], mus[3, 3] = 0.6, 0.0  # muS = 0.6 GeV > m_K at one point, no excluded-volume shift
    messages = []
    for sums in (thermal._sums_stacked, thermal._sums_by_group):
        with pytest.raises(ValueError, match="Bose condensation") as err:
            sums(groups, T, mus, Tu, inv)
        messages.append(str(err.value))
    assert messages[0] == messages[1]


def test_hrg_stacks_few_points_and_goes_group_by_group_on_a_grid(monkeypatch):
    seen = []
    for name in ("_sums_stacked", "_sums_by_group"):
        real = getattr(thermal, name)
        monkeypatch.setattr(thermal, name, lambda *a, _real=real, _name=name: seen.append(_name) or _real(*a))
    groups = len(thermal._groups(load_species(), False, True, False, False))  # muB only
    thermal.hrg(np.linspace(0.1, 0.2, thermal.STACK // groups), 0.2)
    thermal.hrg(np.linspace(0.1, 0.2, thermal.STACK // groups + 1), 0.2)
    assert seen == ["_sums_stacked", "_sums_by_group"]
