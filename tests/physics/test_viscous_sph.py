"""The viscous EOM (hydro.viscous) on an anisotropic hot spot with flow: the ideal limit, the conservation laws,
the entropy, the regulation (PHYSICS-viscous V6: 1, 7, 8, 9).

A 2+1D elliptic Gaussian in T (0.12 to 0.42 GeV) with a shear and a drift in its initial flow, massless pions, 576
particles, h 0.5 fm, from tau0 = 1 to 3 fm.
"""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.eos import build
from spherio_cli.hydro import solvediff
from spherio_cli.hydro.transport import Transport
from spherio_cli.options import loads
from spherio_cli.state import SPHState


@pytest.fixture(scope="module")
def pions():
    return build(loads("set ieos 04", "x.optns"))


def hot_spot(eos) -> SPHState:
    g = (np.arange(24) + 0.5) * 0.3 - 3.6
    x, y = np.meshgrid(g, g, indexing="ij")
    n = x.size
    pos = np.zeros((n, 3))
    pos[:, 0], pos[:, 1] = x.ravel(), y.ravel()
    T = 0.12 + 0.3 * np.exp(-0.5 * ((pos[:, 0] / 1.3) ** 2 + (pos[:, 1] / 0.9) ** 2))
    u = np.zeros((n, 3))
    u[:, 0], u[:, 1] = 0.05 * pos[:, 1], 0.02 * pos[:, 0] + 0.03
    gamma = np.sqrt(1.0 + np.einsum("ij,ij->i", u, u))
    zero = np.zeros(n)
    return SPHState(1.0, pos, u, eos.at_T(T).s * 0.09 * gamma, zero, zero, zero, 2, 0.5, 1.0)


def run(eos, transport: Transport | None, dtau: float = 0.02, visinit: int = 0, bound: float = 1.0,
        state: SPHState | None = None):
    st = hot_spot(eos) if state is None else state
    return solvediff.solvediff(st, eos.kernel(), solvediff.Settings(dtau, "rung", taumax=3.0, isolated=False,
                                                                  viscous=transport, visinit=visinit,
                                                                  viscbound=bound))


def test_eta_and_zeta_zero_give_the_ideal_run(pions):
    """The viscous EOM with no viscosity is the ideal one, particle by particle, to round-off (its flow from the
    2-D Newton of findbt's viscous variant instead of the ideal findbt)."""
    ideal, zero = run(pions, None).levels[-1], run(pions, Transport(etas=0.0)).levels[-1]
    np.testing.assert_allclose(zero.pos, ideal.pos, rtol=0, atol=1e-12)
    np.testing.assert_allclose(zero.T, ideal.T, rtol=1e-12)
    np.testing.assert_allclose(zero.u, ideal.u, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(zero.nu, ideal.nu)  # no entropy made
    assert not zero.shear.any() and not zero.bulk.any()


def test_momentum_is_conserved_and_entropy_grows(pions):
    """sum mass q is conserved to round-off (the antisymmetric pair force); the total entropy grows with eta/s 0.08
    and zeta/s 0.05; E + E_z is conserved to 6e-5 at dtau 0.02 and 0.01 alike: the part the step does not set is
    the discretisation's (the entropy the SPH gradients make is not exactly the work the SPH viscous force does;
    the ideal run's drift, 1.6e-5, is its time-step error)."""
    transport = Transport(etas=0.08, zetaskind=1, zetas=0.05)
    res = run(pions, transport, visinit=1)
    p0, lv = res.levels[0], res.levels[-1]
    total = (lv.mass[:, None] * lv.mom).sum(axis=0)
    np.testing.assert_allclose(total, (p0.mass[:, None] * p0.mom).sum(axis=0), rtol=0, atol=1e-12)
    assert abs(total[1]) > 0.1  # the drift: a momentum to conserve
    entropy = np.asarray(res.log.entropy)
    assert np.all(np.diff(entropy) >= -1e-12 * entropy[0]) and entropy[-1] > 1.01 * entropy[0]
    drift = [abs(r.log.total(-1) / r.log.total(0) - 1.0)
             for r in (res, run(pions, transport, dtau=0.01, visinit=1))]
    assert max(drift) < 1e-4, drift  # measured 5.4e-5, 6.5e-5
    assert len(res.log.tau) > 100  # the step was capped below dtau where tau_Pi is short


def test_a_stress_past_the_bound_is_scaled_down_and_counted(pions, caplog):
    """The Navier-Stokes start at the cold edge of the spot exceeds the bound 0.3: scaled down to it before the
    first step (logged), the run stays finite and every later level keeps within the bound (the steps that scale
    are counted); with the bound 100 nothing is scaled."""
    from spherio_cli.hydro.viscous import _stress_sizes

    def largest(level):
        a = level.active
        rs, rb = _stress_sizes(level.u[a], level.gamma[a], np.column_stack([level.e, level.P])[a],
                               level.bulk[a], level.shear[a])
        return float(max(rs.max(), rb.max()))

    st = hot_spot(pions)
    with caplog.at_level("INFO", logger="spherio"):
        res = run(pions, Transport(etas=0.08), bound=0.3, state=st, visinit=1)
    assert "Navier-Stokes stresses of" in caplog.text and "exceed viscbound, scaled down" in caplog.text
    # the bound holds with the e, P the regulation used; a level's own, solved again from the scaled stress, differ
    # by the size of the change (measured 4e-5 relative)
    assert all(largest(level) <= 0.3 * (1.0 + 1e-3) for level in res.levels)
    assert all(np.isfinite(res.levels[-1].shear).ravel())
    small = run(pions, Transport(etas=0.08), bound=100.0, state=st, visinit=1)
    assert not any(small.log.extra["regulated"])
    assert max(largest(level) for level in small.levels) > 0.3  # what the bound 0.3 scaled


def test_the_surface_carries_the_stresses_and_the_fzout_table_keeps_them(pions, tmp_path):
    """lssf interpolates Pi and pi^{ij} onto every element as it does T (the elements at the end of the evolution
    carry their particle's stresses exactly); the fzout table (format 2) writes and reads them bit for bit, and a
    format-1 table reads with them 0."""
    from spherio_cli.freezeout.lssf import END, THERMAL, Lssf
    from spherio_cli.output import fzout

    hook = Lssf(0.2, 0.5, 1.0, 2)
    st = hot_spot(pions)
    res = solvediff.solvediff(st, pions.kernel(), solvediff.Settings(0.02, "rung", taumax=2.0, isolated=False,
                                                                     viscous=Transport(etas=0.08, zetaskind=1,
                                                                                       zetas=0.05), visinit=1),
                              hook=hook)
    surface = hook.finish(res.levels)
    last = res.levels[-1]
    end = surface.kind == END
    rows = np.searchsorted(last.ident, surface.ident[end])
    np.testing.assert_array_equal(surface.pifz[end], last.shear[rows])
    np.testing.assert_array_equal(surface.bulkfz[end], last.bulk[rows])
    thermal = surface.kind == THERMAL
    assert thermal.sum() > 20 and np.all(np.isfinite(surface.pifz)) and np.abs(surface.pifz[thermal, :3]).max() > 0
    assert np.all(surface.bulkfz[thermal] < 0.0)  # an expanding fluid: Pi < 0
    path = tmp_path / "s.fzo"
    fzout.write_fzout(path, surface, ["test"])
    back = fzout.read_fzout(path)
    np.testing.assert_array_equal(back.pifz, surface.pifz)
    np.testing.assert_array_equal(back.bulkfz, surface.bulkfz)
    # format 1: the same table without the viscous columns
    lines = path.read_text().splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("# columns:"))
    names = lines[header].split()[2:]
    keep = [j for j, name in enumerate(names) if not name.startswith(("bulkfz", "pifz"))]
    old = [lines[0].replace("format 2", "format 1")] + lines[1:header] + [
        "# columns: " + " ".join(names[j] for j in keep)] + [
        " ".join(line.split()[j] for j in keep) for line in lines[header + 1:]]
    (tmp_path / "old.fzo").write_text("\n".join(old) + "\n")
    ideal = fzout.read_fzout(tmp_path / "old.fzo")
    assert not ideal.pifz.any() and not ideal.bulkfz.any()
    np.testing.assert_array_equal(ideal.tempfz, surface.tempfz)
