"""hydro/split.py: dectrl() counts exactly the brute-force box neighbours and selects the sparse particles; decay()
conserves nu, nb, ns, nq exactly and the nu-weighted centroid, and records the father-son links; split() leaves a
state with nothing to split untouched."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from spherio_cli.hydro import split as sp
from spherio_cli.state import Particles, SPHState, column

HXY, HET = 0.25, 0.125  # powers of two: lattice coordinates and box faces are exact


def embed(points: np.ndarray, dim: int, rng: np.random.Generator) -> np.ndarray:
    """(N, 3) positions from the first dim columns of points; the unused columns get junk the geometry ignores."""
    pos = rng.normal(0.0, 50.0, (points.shape[0], 3))
    pos[:, :dim] = points[:, :dim]
    return np.ascontiguousarray(pos)


def scale() -> np.ndarray:
    return np.array([HXY, HXY, HET])


def cloud(rng: np.random.Generator, dim: int) -> np.ndarray:
    """A background, a sparse halo, clumps of several widths, coincident particles."""
    parts = [rng.uniform(-12.0, 12.0, (300, 3)), rng.uniform(15.0, 400.0, (40, 3))]
    for width, count in ((0.05, 100), (0.5, 200), (1.5, 200), (4.0, 150)):
        parts.append(rng.uniform(-4.0, 4.0, 3) + rng.normal(0.0, width, (count, 3)))
    parts.append(np.repeat(parts[2][:4], 3, axis=0))
    return embed(np.concatenate(parts) * scale(), dim, rng)


def lattice(dim: int, n: int = 12, spacing: float = 0.5) -> np.ndarray:
    """A lattice of n^dim points with spacing ``spacing`` h per axis (exact binary coordinates)."""
    axes = [np.arange(n) * spacing * s for s in scale()[:dim]]
    pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dim)
    return np.ascontiguousarray(np.column_stack([pts, np.zeros((pts.shape[0], 3 - dim))]))


def make_state(pos: np.ndarray, dim: int, rng: np.random.Generator) -> Particles:
    """An evolution's particle set: the conserved columns, the momentum, a temperature and a work to split."""
    n = pos.shape[0]
    return Particles(0.6, pos, rng.normal(0.0, 0.5, (n, 3)), rng.uniform(0.1, 3.0, n), rng.normal(0.0, 0.2, n),
                     rng.normal(0.0, 0.05, n), rng.normal(0.0, 0.1, n), dim, HXY, HET,
                     ident=rng.permutation(n).astype(np.int64) * 3 + 5, mom=rng.normal(0.0, 1.0, (n, 3)),
                     T=rng.uniform(0.1, 0.3, n), work=rng.uniform(0.0, 2.0, n))


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_the_cell_list_counts_exactly_the_brute_force_box(dim):
    rng = np.random.default_rng(7 + dim)
    pos = cloud(rng, dim)
    counts = sp.count_box(pos, HXY, HET, dim)
    np.testing.assert_array_equal(counts, sp.count_reference(pos, HXY, HET, dim))
    assert counts.min() >= 1 and counts.max() > 30
    sel = sp.dectrl(pos, HXY, HET, dim)
    assert 0 < np.count_nonzero(sel) < pos.shape[0]  # the test has both kinds
    np.testing.assert_array_equal(sel, counts < sp.N_MIN[dim])


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_particles_on_the_box_faces_are_outside(dim):
    """Offsets exactly 2h (on a face: outside) and one ulp inside (inside), on every used axis."""
    half = 2.0 * scale()[:dim]
    pts = [np.zeros(3)]
    for d in range(dim):
        for sign in (1.0, -1.0):
            for inside in (False, True):
                p = np.zeros(3)
                p[d] = sign * (np.nextafter(half[d], 0.0) if inside else half[d])
                pts.append(p)
    pos = np.array(pts)
    counts = sp.count_box(pos, HXY, HET, dim)
    np.testing.assert_array_equal(counts, sp.count_reference(pos, HXY, HET, dim))
    assert counts[0] == 1 + 2 * dim  # itself and the ulp-inside ones
    # lattices whose spacing divides 2h: many pairs exactly on faces, and on cell boundaries
    for spacing in (0.5, 1.0, 2.0 / 3.0):
        lat = lattice(dim, 9, spacing)
        np.testing.assert_array_equal(sp.count_box(lat, HXY, HET, dim), sp.count_reference(lat, HXY, HET, dim))


@pytest.mark.parametrize("dim", [2, 3])
def test_a_lattice_of_spacing_half_h_needs_no_splitting(dim):
    pos = lattice(dim, 10 if dim == 3 else 14)
    counts = sp.count_box(pos, HXY, HET, dim)
    assert counts.max() == 7**dim and counts.min() == 4**dim == sp.N_MIN[dim]  # corners: exactly the threshold
    assert not sp.dectrl(pos, HXY, HET, dim).any()
    rng = np.random.default_rng(1)
    state = make_state(pos, dim, rng)
    new, links = sp.split(state)
    assert new is state
    assert links.shape == (0, 2) and links.dtype == np.int64


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_an_isolated_particle_is_selected_and_split(dim):
    lat = lattice(dim, 8)
    far = np.array([[100.0, -40.0, 3.0]])
    pos = np.concatenate([lat[:3], far, lat[3:]])
    sel = sp.dectrl(pos, HXY, HET, dim)
    assert sel[3] and np.count_nonzero(sel) == 1  # the lattice's corners hold exactly the threshold
    rng = np.random.default_rng(2)
    state = make_state(pos, dim, rng)
    mom = state.mom
    new, links = sp.split(state)
    new_mom = new.mom
    k = 2**dim
    assert len(new) == len(state) - 1 + k
    np.testing.assert_array_equal(new.ident[:-k], np.delete(state.ident, 3))
    np.testing.assert_array_equal(new.pos[:-k], np.delete(state.pos, 3, axis=0))
    np.testing.assert_array_equal(links[:, 0], np.full(k, state.ident[3]))
    np.testing.assert_array_equal(links[:, 1], new.ident[-k:])
    assert new.ident[-k] == state.ident.max() + 1
    sons = new.pos[-k:]
    assert len({tuple(p) for p in sons}) == k
    np.testing.assert_allclose(np.abs(sons[:, :dim] - far[0, :dim]), np.tile(0.5 * scale()[:dim], (k, 1)), rtol=1e-12)
    np.testing.assert_array_equal(sons[:, dim:], np.tile(far[0, dim:], (k, 1)))  # unused coordinates copied
    np.testing.assert_array_equal(new.u[-k:], np.tile(state.u[3], (k, 1)))
    np.testing.assert_array_equal(new_mom[-k:], np.tile(mom[3], (k, 1)))
    np.testing.assert_array_equal(new_mom[:-k], np.delete(mom, 3, axis=0))
    assert (new.tau, new.dim, new.hxy, new.het) == (state.tau, state.dim, state.hxy, state.het)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_decay_conserves_the_charges_exactly_and_the_centroid(dim):
    rng = np.random.default_rng(30 + dim)
    state = make_state(cloud(rng, dim), dim, rng)
    mom = state.mom
    which = rng.uniform(size=len(state)) < 0.4
    new, links = sp.decay(state, which, next_ident=10**6)
    new_mom = new.mom
    k, nf = 2**dim, int(np.count_nonzero(which))
    assert len(new) == len(state) + (k - 1) * nf and new_mom.shape == (len(new), 3)
    for name in ("nu", "nb", "ns", "nq", "work"):
        assert math.fsum(getattr(new, name)) == math.fsum(getattr(state, name)), name
        np.testing.assert_array_equal(getattr(new, name)[-nf * k:] * k, np.repeat(getattr(state, name)[which], k))
    first = np.einsum("i,ij->j", state.nu, state.pos)
    new_first = np.einsum("i,ij->j", new.nu, new.pos)
    np.testing.assert_allclose(new_first, first, rtol=1e-14, atol=1e-14 * np.abs(first).max())
    # links: every father k times, the sons are the appended particles, numbered from next_ident
    assert links.shape == (nf * k, 2) and links.dtype == np.int64
    np.testing.assert_array_equal(links[:, 0], np.repeat(state.ident[which], k))
    np.testing.assert_array_equal(links[:, 1], 10**6 + np.arange(nf * k))
    np.testing.assert_array_equal(new.ident, np.concatenate([state.ident[~which], links[:, 1]]))
    assert np.unique(new.ident).size == len(new)
    # each father's sons are centred on it and carry its u and mom
    son_pos = new.pos[-nf * k:].reshape(nf, k, 3)
    np.testing.assert_allclose(son_pos.mean(axis=1), state.pos[which], rtol=1e-15, atol=1e-15)
    np.testing.assert_array_equal(new.u[-nf * k:], np.repeat(state.u[which], k, axis=0))
    np.testing.assert_array_equal(new_mom[-nf * k:], np.repeat(mom[which], k, axis=0))
    np.testing.assert_array_equal(new.T[-nf * k:], np.repeat(state.T[which], k))  # intensive: copied
    # integer indices select the same
    again = sp.decay(state, np.flatnonzero(which)[::-1], next_ident=10**6)
    np.testing.assert_array_equal(again[0].pos, new.pos)
    np.testing.assert_array_equal(again[1], links)


def test_decay_with_nothing_selected_and_of_an_sph_state():
    rng = np.random.default_rng(4)
    state = make_state(lattice(2, 5), 2, rng).state()
    assert type(state) is SPHState
    new, links = sp.decay(state, np.zeros(len(state), dtype=bool))
    assert type(new) is SPHState and links.shape == (0, 2)
    np.testing.assert_array_equal(new.pos, state.pos)
    np.testing.assert_array_equal(new.ident, state.ident)
    empty = state.take(np.zeros(0, dtype=np.int64))
    e_new, e_links = sp.split(empty)
    assert e_new is empty and e_links.shape == (0, 2)


def test_a_new_column_splits_as_it_declares():
    """A per-particle variable added to the set (here an intensive one, copied to the sons, and an extensive
    tally, shared among them) is carried by decay() without a change to the splitting code."""

    @dataclasses.dataclass
    class Extended(Particles):
        level: np.ndarray = column("an intensive quantity")
        tally: np.ndarray = column("an extensive count", share=True)

    rng = np.random.default_rng(8)
    base = make_state(lattice(2, 5), 2, rng)
    n = len(base)
    state = Extended(**{f.name: getattr(base, f.name) for f in dataclasses.fields(base) if f.init},
                    level=rng.normal(0.0, 0.1, n), tally=np.full(n, 3.0))
    which = np.zeros(n, dtype=bool)
    which[[2, 7]] = True
    new, _ = sp.decay(state, which)
    assert type(new) is Extended and len(new) == n + 2 * 3
    np.testing.assert_array_equal(new.level[-8:], np.repeat(state.level[which], 4))
    np.testing.assert_array_equal(new.tally[-8:], np.full(8, 0.75))
    np.testing.assert_array_equal(new.level[:-8], state.level[~which])
    with pytest.raises(ValueError, match="level has shape"):
        Extended(**{f.name: getattr(base, f.name) for f in dataclasses.fields(base) if f.init}, level=np.zeros(n + 1))


def test_bad_arguments_are_refused():
    rng = np.random.default_rng(5)
    state = make_state(lattice(2, 4), 2, rng)
    n = len(state)
    with pytest.raises(ValueError, match="selection has shape"):
        sp.decay(state, np.zeros(n - 1, dtype=bool))
    with pytest.raises(ValueError, match="outside"):
        sp.decay(state, np.array([0, n]))
    with pytest.raises(ValueError, match="twice"):
        sp.decay(state, np.array([1, 1]))
    with pytest.raises(ValueError, match="integer indices"):
        sp.decay(state, np.array([0.5]))
    with pytest.raises(ValueError, match="mom has shape"):
        dataclasses.replace(state, mom=state.mom[:, :2])
    with pytest.raises(ValueError, match="reuse an ident"):
        sp.decay(state, np.zeros(n, dtype=bool), next_ident=int(state.ident.max()))
    with pytest.raises(ValueError, match="n_min"):
        sp.dectrl(state.pos, HXY, HET, 2, n_min=0)
    with pytest.raises(ValueError, match="dim"):
        sp.dectrl(state.pos, HXY, HET, 4)
    with pytest.raises(ValueError, match="smoothing lengths"):
        sp.dectrl(state.pos, 0.0, HET, 2)
    with pytest.raises(ValueError, match="smoothing lengths"):
        sp.dectrl(state.pos, HXY, -1.0, 3)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        sp.count_box(state.pos[:, :2], HXY, HET, 2)
    assert sp.dectrl(state.pos, HXY, 0.0, 2).shape == (n,)  # het is unused in 2+1D
    assert not sp.dectrl_off(state.pos, HXY, HET, 2).any()


def test_a_large_cloud_counts_exactly():
    """1e5 particles in 2+1D (the O(N) path, many cells): a sample of the counts against every pair."""
    rng = np.random.default_rng(6)
    pos = embed(rng.uniform(-50.0, 50.0, (100_000, 3)) * scale(), 2, rng)
    counts = sp.count_box(pos, HXY, HET, 2)
    sample = rng.choice(pos.shape[0], 50, replace=False)
    inside = np.all(np.abs(pos[sample, None, :2] - pos[None, :, :2]) < 2.0 * HXY, axis=2)
    np.testing.assert_array_equal(counts[sample], np.count_nonzero(inside, axis=1))
