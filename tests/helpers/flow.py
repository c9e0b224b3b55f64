"""Events of hadrons with known anisotropic flow (v2, v3), for the flow analysis and the analysis of a run."""

from __future__ import annotations

import numpy as np

V_IN = {2: 0.08, 3: 0.04}


def generate(rng: np.random.Generator, n_events: int = 200, v: dict | None = None, m_range=(500, 1000),
             nfreeze: int = 1, temperature: float = 0.4, eta_max: float = 1.0, neutral: float = 0.1) -> list:
    """Events of (phi, pT, eta, charge) with dN/dphi ~ 1 + 2 sum_n v_n(pT) cos n(phi - Psi_n), Psi_n random per
    event (shared by the ``nfreeze`` samplings of a full event); v_n a number or a function of pT; pT ~ pT
    exp(-pT/T), eta uniform in |eta| < eta_max, a fraction ``neutral`` of charge 0."""
    v = dict(V_IN) if v is None else v
    events = []
    for _ in range(n_events):
        psi = {n: rng.uniform(0, 2 * np.pi / n) for n in v}
        samples = []
        for _ in range(nfreeze):
            m = int(rng.integers(*m_range))
            pt = rng.gamma(2.0, temperature, m)
            vn = {n: (f(pt) if callable(f) else np.full(m, float(f))) for n, f in v.items()}
            bound = 1 + 2 * sum(float(np.max(np.abs(a))) for a in vn.values())
            phi, todo = np.empty(m), np.arange(m)
            while todo.size:  # accept-reject
                trial = rng.uniform(0, 2 * np.pi, todo.size)
                dens = 1 + 2 * sum(vn[n][todo] * np.cos(n * (trial - psi[n])) for n in v)
                ok = rng.uniform(0, bound, todo.size) < dens
                phi[todo[ok]] = trial[ok]
                todo = todo[~ok]
            eta = rng.uniform(-eta_max, eta_max, m)
            q = rng.choice([-1.0, 1.0], m) * (rng.uniform(size=m) > neutral)
            samples.append((phi, pt, eta, q))
        events.append(samples if nfreeze > 1 else samples[0])
    return events
