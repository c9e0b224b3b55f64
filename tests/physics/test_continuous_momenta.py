"""idecomode 01 and 02 in the hadrons of continuous emission (emission/evgen.py, step d; PHYSICS.md 2.3).

One element that checkce() emitted with escape probability P0 = ppfz = 0.3, at rest, with dSigma^mu = V (1, 0.6, 0,
0) in its rest frame (the isentrope's normal tilted along x: s falls towards -x, where the fluid ends). Its pions
follow (p.dSigma) f(E) in idecomode 01, and (p.dSigma) f(E) w(rho) in 02, w = P/(1 - P), P = P0^(1/rho), rho =
p.dSigma/(E A) = 1 - 0.6 p_x/E: the hadrons leaving towards -x (rho > 1) escape more easily. The mean of p_x/E of the
sampled pions (82 000 from the element) is compared with the quadrature of each distribution (5 standard errors):
-0.166 in 01, -0.380 in 02, more than 100 standard errors apart. The number of hadrons is the same in both modes
(setevg() is: the constant C of the manual keeps it).
"""

from __future__ import annotations

import numpy as np
from scipy import integrate

from spherio_cli.emission.evgen import evgen
from spherio_cli.emission.setevg import setevg
from spherio_cli.freezeout.lssf import CONTINUOUS
from spherio_cli.state import FreezeoutSurface

from ..helpers.sampling import T0, TAB3, f_eq, surface

P0, TILT, V = 0.3, 0.6, 2.0e6


def emitted() -> FreezeoutSurface:
    a = surface([V, -TILT * V, 0.0, 0.0]).arrays()  # covariant dSigma_x = -V tilt: S^x = +V tilt at rest
    a["kind"] = np.full(1, CONTINUOUS, np.int8)
    a["ppfz"] = np.full(1, P0)
    return FreezeoutSurface(3, T0, **a)


def predicted_mean(m: float, stat: int, anisotropic: bool) -> float:
    """<p_x/E> of (p.dSigma) f [w(rho)] d^3p/E, by quadrature in |p| and cos(theta) from x."""

    def weight(p: float, c: float) -> float:
        E = np.hypot(p, m)
        rho = 1.0 - TILT * p * c / E
        w = 1.0
        if anisotropic:
            P = P0 ** (1.0 / rho)
            w = P / (1.0 - P)
        return p * p * f_eq(E, stat) * rho * w  # p.dSigma/E = A rho

    num = integrate.dblquad(lambda c, p: weight(p, c) * p * c / np.hypot(p, m), 0.0, 3.0, -1.0, 1.0,
                            epsabs=0, epsrel=1e-10)[0]
    den = integrate.dblquad(lambda c, p: weight(p, c), 0.0, 3.0, -1.0, 1.0, epsabs=0, epsrel=1e-10)[0]
    return num / den


def test_idecomode_02_tilts_the_momenta_of_continuous_emission_towards_the_escape():
    surf = emitted()
    yields = setevg(surf, TAB3)
    i = TAB3.index(211)
    m, stat = float(TAB3.mass[i]), int(TAB3.stat[i])
    means, counts = {}, {}
    for mode, anisotropic in ((1, False), (2, True)):
        stats: dict[str, int] = {}
        h = evgen(surf, TAB3, yields, np.random.default_rng(10 + mode), stats=stats, anisotropic=anisotropic)
        pi = h.pdg == 211
        x = h.p[pi, 1] / h.p[pi, 0]
        err = x.std(ddof=1) / np.sqrt(x.size)
        expected = predicted_mean(m, stat, anisotropic)
        assert abs(x.mean() - expected) < 5.0 * err, (mode, x.mean(), expected, err)
        assert (stats["rejected_escape"] > 0) == anisotropic and stats["gave_up"] == 0
        means[mode], counts[mode] = expected, int(pi.sum())
    assert means[2] - means[1] < -50.0 * err  # towards -x
    expected_n = float(yields.total[i])
    assert all(abs(n - expected_n) < 5.0 * np.sqrt(expected_n) for n in counts.values())


def test_idecomode_02_leaves_thermal_elements_and_time_like_isentropes_alone():
    """A thermal element (kind 0) samples the same hadrons in both modes, byte for byte; a continuous-emission one
    whose isentrope is purely temporal (rho = 1 for every momentum: P = P0, w = w_max) rejects none in step d."""
    for kind, tilt in ((0, TILT), (CONTINUOUS, 0.0)):
        a = surface([V / 100, -tilt * V / 100, 0.0, 0.0]).arrays()
        a["kind"], a["ppfz"] = np.full(1, kind, np.int8), np.full(1, P0)
        surf = FreezeoutSurface(3, T0, **a)
        y = setevg(surf, TAB3)
        h1 = evgen(surf, TAB3, y, np.random.default_rng(3))
        stats: dict[str, int] = {}
        h2 = evgen(surf, TAB3, y, np.random.default_rng(3), stats=stats, anisotropic=True)
        if kind == 0:
            assert np.array_equal(h1.p, h2.p) and stats["rejected_escape"] == 0
        else:  # rho = 1 exactly: w = wmax, accepted with probability 1, one more uniform number per hadron
            assert stats["rejected_escape"] == 0 and len(h1) == len(h2)


def rho_of_hadrons(h5: str) -> tuple[np.ndarray, np.ndarray]:
    """For the primordial hadrons of event 0: rho = (p.dSigma)/((p.u)(u.dSigma)) at their element (Lorentz
    invariant; p.dSigma/(E A) in the rest frame), and whether the element is a continuous-emission one with a tilted
    isentrope, |S|/A > 0.2 in its rest frame (where the two modes differ most; the box's interior is temporal)."""
    import h5py

    from spherio_cli.output.hdf5 import read_surface

    surf = read_surface(h5, 0)
    at = {int(k): j for j, k in enumerate(surf.ident)}
    rho, ce = [], []
    with h5py.File(h5) as f:
        for g in f["events/000000/hadrons"].values():
            keep = g["parent"][:] < 0
            p, x, src = g["p"][:][keep], g["x"][:][keep], g["source"][:][keep]
            e = np.array([at[int(s)] for s in src])
            eta = np.arctanh(x[:, 3] / x[:, 0])
            pt, pe = p[:, 0] * np.cosh(eta) - p[:, 3] * np.sinh(eta), p[:, 3] * np.cosh(eta) - p[:, 0] * np.sinh(eta)
            tau = surf.xfrs[e, 0]
            ds, u = surf.sfrs[e], surf.ufrs[e]
            gam = np.sqrt(1.0 + np.sum(u**2, axis=1))
            p_ds = pt * ds[:, 0] + p[:, 1] * ds[:, 1] + p[:, 2] * ds[:, 2] + pe / tau * ds[:, 3]
            p_u = pt * gam - p[:, 1] * u[:, 0] - p[:, 2] * u[:, 1] - pe * u[:, 2]
            u_ds = gam * ds[:, 0] + u[:, 0] * ds[:, 1] + u[:, 1] * ds[:, 2] + u[:, 2] / tau * ds[:, 3]
            rho.append(p_ds / (p_u * u_ds))
            norm = ds[:, 0] ** 2 - ds[:, 1] ** 2 - ds[:, 2] ** 2 - ds[:, 3] ** 2 / tau**2  # dSigma.dSigma
            tilt = np.sqrt(np.maximum(u_ds**2 - norm, 0.0)) / u_ds  # |S|/A
            ce.append((surf.kind[e] == CONTINUOUS) & (tilt > 0.2))
    return np.concatenate(rho), np.concatenate(ce)


def test_idecomode_01_and_02_in_a_run(tmp_path):
    """A box of hadron gas with continuous emission (ieos 02, e0 = 0.25 GeV/fm^3, kappa 0.3): with idecomode 02 the
    primordial hadrons of the continuous-emission elements of tilted isentropes have a larger mean rho (they leave
    towards the dilute edge) than with 01, by more than 5 standard errors, in the same number within 5 sigma; the
    others keep their distribution (means within 5 standard errors)."""
    import spherio_cli
    from spherio_cli.options import loads

    from ..helpers.boxes import box

    runs = {}
    for mode in (1, 2):
        text = ("set ieos 02 set idimension 2 set icomode 01 set nxico 16 set nyico 16 set nzico 1 set xminico -4 "
                "set xmaxico 4 set yminico -4 set ymaxico 4 set hxy 0.75 set dtau 0.05 set nfreeze 300 set seed 3 "
                f"set ibugflg 00 switch quimfz off switch emcontinua on set idecomode {mode:02d} set idecaymode 02")
        out = tmp_path / f"m{mode}"
        assert spherio_cli.run(loads(text, "ce.optns", tmp_path), out, ic=box(0.25)).complete
        runs[mode] = rho_of_hadrons(str(out / "spherio.h5"))
    (r1, ce1), (r2, ce2) = runs[1], runs[2]
    assert ce1.sum() > 1000 and (~ce1).sum() > 1000, (ce1.sum(), (~ce1).sum())
    se = np.hypot(r1[ce1].std() / np.sqrt(ce1.sum()), r2[ce2].std() / np.sqrt(ce2.sum()))
    assert r2[ce2].mean() - r1[ce1].mean() > 5.0 * se
    assert abs(int(ce2.sum()) - int(ce1.sum())) < 5.0 * np.sqrt(ce1.sum() + ce2.sum())
    se = np.hypot(r1[~ce1].std() / np.sqrt((~ce1).sum()), r2[~ce2].std() / np.sqrt((~ce2).sum()))
    assert abs(r2[~ce2].mean() - r1[~ce1].mean()) < 5.0 * se
