"""state/particles.py: the particle set's operations over every column (take, join, repeat), the columns' checks and
fills, and the one table of particle names (VOCABULARY) against the columns and docs/architecture.md."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from spherio_cli.state import VOCABULARY, Particles, SPHState, datasets, vocabulary_markdown

DOCS = Path(__file__).resolve().parents[2] / "docs" / "architecture.md"


def particles(n: int = 6) -> Particles:
    rng = np.random.default_rng(3)
    return Particles(0.6, rng.random((n, 3)), rng.random((n, 3)), rng.random(n), rng.random(n), rng.random(n),
                     rng.random(n), 2, 1.0, 1.0, T=rng.random(n), work=rng.random(n), phase=np.arange(n) % 3)


def test_missing_columns_are_filled_and_wrong_shapes_refused():
    p = particles()
    np.testing.assert_array_equal(p.ident, np.arange(6))
    assert p.active.dtype == np.bool_ and p.active.all() and np.isnan(p.left_at).all()
    assert p.phase.dtype == np.int8 and p.gamma.tolist() == [1.0] * 6 and p.mom.shape == (6, 3)
    with pytest.raises(ValueError, match=r"Particles\.T has shape"):
        dataclasses.replace(p, T=np.zeros(5))
    with pytest.raises(ValueError, match=r"SPHState\.u has shape"):
        SPHState(0.6, np.zeros((3, 3)), np.zeros((3, 2)), np.ones(3), np.zeros(3), np.zeros(3), np.zeros(3), 2, 1.0,
                 1.0)


def test_take_join_and_repeat_act_on_every_column():
    p = particles()
    cols = Particles.columns()
    assert {"pos", "nu", "ident", "mom", "T", "active", "work"} <= set(cols) and "cache" not in cols
    sub = p.take(np.array([4, 1]))
    both = sub.join(p.take(np.array([0])))
    for c in cols:
        np.testing.assert_array_equal(getattr(both, c), getattr(p, c)[[4, 1, 0]], err_msg=c)
    sons = p.repeat(np.array([2, 5]), 4)
    for c in cols:
        rows = np.repeat(getattr(p, c)[[2, 5]], 4, axis=0)
        shared = c in ("nu", "nb", "ns", "nq", "work", "rate")
        np.testing.assert_array_equal(getattr(sons, c), rows / 4 if shared else rows, err_msg=c)
    assert type(sons) is Particles and (sons.tau, sons.dim, sons.hxy) == (p.tau, p.dim, p.hxy)
    assert type(p.state()) is SPHState and p.state().pos is p.pos  # the conserved part, shared


def test_every_name_is_a_column_and_unique():
    cols = set(Particles.columns())
    assert all(t.column in cols for t in VOCABULARY)
    for key in ("manual", "profile"):
        names = [getattr(t, key) for t in VOCABULARY if getattr(t, key)]
        assert len(names) == len(set(names)), key
    # every column the hydro evolves or reports has a name (mom is the EOM's internal variable)
    assert cols - {t.column for t in VOCABULARY} == {"mom", "phase", "active", "work", "rate"}
    p = particles()
    out = datasets(p.state())
    assert list(out)[:3] == ["xx", "yy", "et"] and "temp" not in out
    np.testing.assert_array_equal(out["ue"], p.u[:, 2])
    np.testing.assert_array_equal(datasets(p)["temp"], p.T)


def test_the_architecture_page_shows_the_table():
    assert vocabulary_markdown() in DOCS.read_text()


def test_the_inverse_reynolds_numbers_of_a_bjorken_stress():
    """Bjorken: pi^xx = pi^yy = phi/2, tau^2 pi^{eta eta} = -phi, so pi_{mu nu} pi^{mu nu} = 3 phi^2/2; Pi enters as
    |Pi|/(e + P). The invariant is the same for the fluid moving transversely (the stress built in its rest frame
    and boosted)."""
    from spherio_cli.state import inverse_reynolds, shear_tensor

    phi, e, P, bulk = 0.04, 3.0, 1.0, -0.02
    pifz = np.array([[phi / 2, 0.0, phi / 2, 0.0, 0.0]])
    rs, rb = inverse_reynolds(np.array([e]), np.array([P]), np.zeros((1, 3)), np.array([bulk]), pifz)
    assert rs[0] == pytest.approx(np.sqrt(1.5) * phi / (e + P), rel=1e-14)
    assert rb[0] == pytest.approx(abs(bulk) / (e + P), rel=1e-14)
    full = shear_tensor(np.zeros((1, 3)), pifz)[0]
    assert full[3, 3] == pytest.approx(-phi) and full[0, 0] == 0.0
    # boosted along x with u^x = 0.8: pi'^{mu nu} = L pi L, its five components and the same invariant
    ux = 0.8
    g = np.sqrt(1 + ux * ux)
    lam = np.eye(4)
    lam[0, 0] = lam[1, 1] = g
    lam[0, 1] = lam[1, 0] = ux
    moved = lam @ full @ lam.T
    five = np.array([[moved[1, 1], moved[1, 2], moved[2, 2], moved[1, 3], moved[2, 3]]])
    rs2, _ = inverse_reynolds(np.array([e]), np.array([P]), np.array([[ux, 0.0, 0.0]]), np.array([bulk]), five)
    assert rs2[0] == pytest.approx(rs[0], rel=1e-12)
    assert np.allclose(shear_tensor(np.array([[ux, 0.0, 0.0]]), five)[0], moved, atol=1e-15)
