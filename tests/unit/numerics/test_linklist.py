"""numerics/linklist.py: mklt()/prcn() find exactly the brute-force neighbour set (|r_perp| < 2 hxy, |d eta| < 2 het)
for random, clustered, lattice and far-outlying particles in 1, 2 and 3 dimensions, and for N = 0 and 1."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.numerics import linklist

from ...helpers.points import HET, HXY, clustered, outliers, scale, uniform


def lattice(dim: int, spacing: float) -> np.ndarray:
    """A lattice whose spacing divides 2h: many pairs exactly at the support's edge |r| = 2h, and on cell faces."""
    axes = [np.arange(-6, 7) * spacing * s for s in scale(dim)[:dim]]
    pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dim)
    return np.ascontiguousarray(np.column_stack([pts, np.zeros((pts.shape[0], 3 - dim))]))


def assert_same_neighbours(pos: np.ndarray, dim: int, k: int = linklist.K) -> None:
    start, nbr = linklist.neighbours(pos, HXY, HET, dim, k)
    ref_start, ref_nbr = linklist.brute_neighbours(pos, HXY, HET, dim)
    np.testing.assert_array_equal(start, ref_start)
    np.testing.assert_array_equal(nbr, ref_nbr)


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("case", [uniform, clustered, outliers])
def test_the_cell_list_finds_exactly_the_brute_force_neighbours(dim, case):
    pos = case(np.random.default_rng(11 + dim), dim)
    assert_same_neighbours(pos, dim)
    start, _ = linklist.brute_neighbours(pos, HXY, HET, dim)
    assert np.diff(start).max() > 10  # the test has neighbours to find


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("k", [1, 3])
def test_other_cell_sides_find_the_same_neighbours(dim, k):
    assert_same_neighbours(clustered(np.random.default_rng(5), dim), dim, k)


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("spacing", [0.5, 1.0, 2.0 / 3.0])
def test_lattices_with_pairs_at_the_edge_of_the_support(dim, spacing):
    assert_same_neighbours(lattice(dim, spacing), dim)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_the_sort_path_of_a_sparse_box_gives_the_same_cell_list(dim):
    pos = clustered(np.random.default_rng(3), dim)
    dense = linklist.mklt(pos, HXY, HET, dim, linklist.K, False)
    sparse = linklist.mklt(pos, HXY, HET, dim, linklist.K, True)
    for a, b in zip(dense, sparse, strict=True):
        np.testing.assert_array_equal(a, b)
    order, cell, rows = dense
    assert np.array_equal(np.sort(order), np.arange(pos.shape[0]))  # a permutation
    assert np.all(np.diff(cell) >= 0) and cell[-1] + 1 == rows.shape[0]
    assert rows.shape[1] == (2 * linklist.K + 1) ** (dim - 1)
    assert np.all(rows[:, :, 0] <= rows[:, :, 1])


def test_far_outliers_cost_no_memory():
    rng = np.random.default_rng(2)
    pos = outliers(rng, 3)
    rows = linklist.mklt(pos, HXY, HET, 3, linklist.K, False)[2]
    assert rows.shape[0] <= pos.shape[0]  # occupied cells only


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_no_particle_and_one_particle(dim):
    start, nbr = linklist.neighbours(np.zeros((0, 3)), HXY, HET, dim)
    assert start.tolist() == [0] and nbr.size == 0
    order, cell, rows = linklist.mklt(np.zeros((0, 3)), HXY, HET, dim, linklist.K, False)
    assert order.size == cell.size == rows.shape[0] == 0
    start, nbr = linklist.neighbours(np.array([[1e9, -3.0, 2.0]]), HXY, HET, dim)
    assert start.tolist() == [0, 1] and nbr.tolist() == [0]


def test_bad_input_is_refused():
    pos = np.zeros((3, 3))
    with pytest.raises(ValueError, match="smoothing lengths"):
        linklist.mklt(pos, 0.0, HET, 2, linklist.K, False)
    with pytest.raises(ValueError, match="smoothing lengths"):
        linklist.mklt(pos, HXY, -1.0, 3, linklist.K, False)
    linklist.mklt(pos, HXY, 0.0, 2, linklist.K, False)  # het is unused in 2+1D
    pos[1, 0] = np.nan
    with pytest.raises(ValueError, match="not finite"):
        linklist.mklt(pos, HXY, HET, 2, linklist.K, False)
    pos[1, 0], pos[2, 2] = 0.0, np.inf
    with pytest.raises(ValueError, match="not finite"):
        linklist.mklt(pos, HXY, HET, 3, linklist.K, False)
    linklist.mklt(pos, HXY, HET, 2, linklist.K, False)  # eta is unused in 2+1D
    with pytest.raises(ValueError, match="largest float"):
        linklist.mklt(np.array([[-1e308, 0, 0], [1e308, 0, 0]]), HXY, HET, 1, linklist.K, False)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        linklist.mklt(np.zeros((3, 2)), HXY, HET, 2, linklist.K, False)
