"""Static thermal boxes for the Monte Carlo hadrons: freeze-out surfaces of identical elements at T0, the equilibrium
distributions f(E), and small extracts of the packaged hadron file (TAB3: pi+, K+, p)."""

from __future__ import annotations

from importlib import resources

import numpy as np
from scipy import special

from spherio_cli.hadrons.species import DATA_FILE, read_species
from spherio_cli.state import FreezeoutSurface

T0 = 0.150


def mini_table(pdgs):
    """The species blocks of the packaged hadron file with these pdg codes (decay lines kept)."""
    lines = resources.files("spherio_cli.hadrons").joinpath(DATA_FILE).read_text(encoding="utf-8").splitlines()
    out, i = [], 0
    while i < len(lines):
        tok = lines[i].split()
        if len(tok) == 12:
            nd = int(tok[11])
            if int(tok[0]) in pdgs:
                out.extend(lines[i:i + 1 + nd])
            i += 1 + nd
        else:
            i += 1
    return read_species("\n".join(out) + "\n", "mini")


def surface(dsigma, u=(0.0, 0.0, 0.0), n=1, dim=3, T=T0, tau=1.0, s=1.0):
    """n identical elements at (tau, 0, 0, 0): covariant dSigma (tau, x, y, eta), flow (u^x, u^y, tau u^eta)."""
    z = np.zeros(n)
    ds = np.tile(np.asarray(dsigma, float), (n, 1))
    uf = np.tile(np.asarray(u, float), (n, 1))
    gam = np.sqrt(1.0 + np.sum(uf**2, axis=1))
    uds = gam * ds[:, 0] + uf[:, 0] * ds[:, 1] + uf[:, 1] * ds[:, 2] + uf[:, 2] * ds[:, 3] / tau
    arrays = dict(xfrs=np.column_stack([np.full(n, tau), z, z, z]), ufrs=uf, snfz=s * uds, bnfz=z, ssfz=np.full(n, s),
                  bbfz=z, edfz=z, prfz=z, tempfz=np.full(n, T), mfrs=z, msfrs=z, nrfz=np.tile([1.0, 0, 0, 0], (n, 1)),
                  sfrs=ds, ppfz=z, kind=np.zeros(n, np.int8), ident=np.arange(100, 100 + n), hasxn=np.zeros(n, bool),
                  xfrsxn=np.zeros((n, 4)), ufrsxn=np.zeros((n, 3)), tempfrsxn=z, mfrsxn=z, msfrsxn=z,
                  nrfzxn=np.zeros((n, 4)), sfrsxn=np.zeros((n, 4)))
    return FreezeoutSurface(dim, T, **arrays)


def f_eq(E, stat, T=T0):
    x = E / T
    if stat == 1:
        return np.exp(-x) / -np.expm1(-x)
    if stat == -1:
        return special.expit(-x)
    return np.exp(-x)


TAB3 = mini_table({211, 321, 2212})
