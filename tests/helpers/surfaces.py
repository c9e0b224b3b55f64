"""Synthetic freeze-out surfaces and the spherio.h5 files that hold them, for the surface reader and its pictures."""

from __future__ import annotations

import numpy as np

from spherio_cli.output.hdf5 import RunFile
from spherio_cli.state import FreezeoutSurface


def gubser_like_surface(dim: int = 2, n: int = 600, tempfzout: float = 0.135, seed: int = 1) -> FreezeoutSurface:
    """A synthetic surface of the Gubser/Bjorken shape: tau_f(r) decreasing with r, u_T growing with r. Elements
    beyond R froze out on the initial surface (tau0), a few by continuous emission, a few at the end."""
    rng = np.random.default_rng(seed)
    tau0, tau_max, big_r = 0.6, 8.0, 6.0
    r = big_r * 1.2 * np.sqrt(rng.random(n))
    phi = rng.uniform(0, 2 * np.pi, n)
    x, y = r * np.cos(phi), r * np.sin(phi)
    eta = rng.uniform(-2, 2, n) if dim == 3 else np.zeros(n)
    inside = r < big_r
    tau = np.where(inside, tau0 + (tau_max - tau0) * np.sqrt(np.clip(1 - (r / big_r) ** 2, 0, 1)), tau0)
    kind = np.where(inside, 0, 1).astype(np.int8)
    kind[rng.random(n) < 0.1] = 2
    kind[np.argsort(r)[:5]] = 3
    ut = np.where(inside, 0.9 * r / big_r, 0.0)
    ufrs = np.column_stack([ut * np.cos(phi), ut * np.sin(phi), np.zeros(n)])
    gamma = np.sqrt(1 + ut**2)
    normal = np.column_stack([gamma, -ufrs[:, 0], -ufrs[:, 1], np.zeros(n)])
    hasxn = rng.random(n) < 0.5
    xn = np.where(hasxn[:, None], np.column_stack([0.8 * tau, x, y, eta]), 0.0)
    ones = np.ones(n)
    return FreezeoutSurface(
        dim, tempfzout, xfrs=np.column_stack([tau, x, y, eta]), ufrs=ufrs, snfz=rng.random(n), bnfz=0.01 * ones,
        ssfz=2.0 * ones, bbfz=0.001 * ones, edfz=0.3 * ones, prfz=0.05 * ones, tempfz=tempfzout * ones,
        mfrs=np.zeros(n), msfrs=np.zeros(n), nrfz=normal, sfrs=0.1 * normal, ppfz=np.where(kind == 2, 0.3, 0.0),
        kind=kind, ident=rng.permutation(n).astype(np.int64), hasxn=hasxn, xfrsxn=xn, ufrsxn=0.5 * ufrs,
        tempfrsxn=np.where(hasxn, 0.150, 0.0), mfrsxn=np.zeros(n), msfrsxn=np.zeros(n), nrfzxn=0.5 * normal,
        sfrsxn=0.05 * normal)


def write_run(path, surfaces: dict[int, FreezeoutSurface | None], failed: dict[int, str] | None = None):
    """A spherio.h5 with one event per key: its freeze-out group when the value is a surface, none for None
    (a run that stopped before the freeze-out); ``failed`` marks events failed with a diagnostic."""
    failed = failed or {}
    with RunFile(path, "test", "set ieos 04\n", "{}", 7) as rf:
        for index, surface in surfaces.items():
            group = rf.event(index)
            rf.write(f"{group}/ic", {"x": np.zeros((3, 3))})
            if surface is not None:
                rf.write(f"events/{index:06d}/freezeout", surface.arrays(),
                         {"dim": surface.dim, "tempfzout": surface.tempfzout})
            if index in failed:
                rf.finish_event(group, "failed", diagnostic=failed[index])
            else:
                rf.finish_event(group, "ok")
    return path
