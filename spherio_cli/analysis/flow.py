"""Anisotropic flow: v_n{2} and v_n{4} from Q-cumulants, and the event-plane v_n{EP} with a pseudorapidity gap.

Q-cumulants: A. Bilandzic, R. Snellings, S. Voloshin, Phys. Rev. C 83, 044913 (2011) (BSV below). Per event, from
the flow vectors Q_n = sum_i exp(i n phi_i) of the M reference particles (RFP: charged, |eta| < ``window``, pT in
``ref_pt``):

- <2> = (|Q_n|^2 - M) / (M(M-1))                                                       (BSV eq. 16)
- <4> = (|Q_n|^4 + |Q_2n|^2 - 2 Re(Q_2n Q_n* Q_n*) - 2 [2(M-2)|Q_n|^2 - M(M-3)]) / (M(M-1)(M-2)(M-3))  (eq. 18)

averaged over events with the weights W_2 = M(M-1) and W_4 = M(M-1)(M-2)(M-3) (the number of distinct pairs and
quadruplets, eq. 22-23: the unbiased "all combinations" average), then c_n{2} = <<2>>, c_n{4} = <<4>> - 2 <<2>>^2,
v_n{2} = sqrt(c_n{2}), v_n{4} = (-c_n{4})^(1/4) (NaN where the cumulant has the wrong sign).

Differential flow (BSV eq. 29-32): the particles of interest (POI: charged, |eta| < ``window``, in a bin of
``pt_edges``) with p_n (all POI of the bin), q_n (POI of the bin that are also RFP), m_p and m_q, give <2'> and <4'>
with the weights m_p M - m_q and (m_p M - 3 m_q)(M-1)(M-2); d_n{2} = <<2'>>, d_n{4} = <<4'>> - 2 <<2'>><<2>>,
v'_n{2} = d_n{2} / sqrt(c_n{2}), v'_n{4} = -d_n{4} / (-c_n{4})^(3/4).

Event plane: the RFP are split into the sub-events A (-window <= eta < -gap/2) and B (gap/2 < eta <= window);
Psi_n^A = arg(Q_n^A)/n, likewise B. The resolution of one sub-event plane is R_n = sqrt(<cos n(Psi_n^A - Psi_n^B)>)
(the two sub-events are symmetric), and v_n{EP} = <cos n(phi - Psi_n^X)> / R_n over the particles of the *other*
sub-event (B against Psi^A and A against Psi^B, pooled), so no particle enters its own plane and the pairs have at
least ``gap`` in pseudorapidity. Differential v_n{EP}(pT): the POI of the bin in the opposite sub-event.

Everything reduces to sums over events of per-event numerators and weights (``rows``): the average over events is a
ratio of such sums, and the statistical errors are the delete-one **jackknife over full events**
(``errors="jackknife"``, default: sigma^2 = (G-1)/G sum_g (theta_(g) - theta_(.))^2, theta_(g) the estimate without
full event g) or a **bootstrap** over full events (``errors="bootstrap"``: ``n_boot`` resamplings of the full events
with replacement, sigma = the spread of the estimates; a resampling where an estimate is undefined, e.g.
c_n{4} > 0 for v_n{4}, is left out of that estimate's spread, and the error is NaN when more than half are).
Both take the nonlinear steps (sqrt, the fourth root, the
ratio by the resolution, the correlations between <<2>> and <<4>>) into account.

Oversampling (``samplings``). A spherio full event holds ``nfreeze`` Monte Carlo freeze-outs of one hydro event:
independent samples of the same single-particle distribution (same v_n and Psi_n). Two ways to treat them:

- ``"merge"`` (default): the samplings of a full event are merged into one event (their Q-vectors added) before
  the per-event correlators are formed. <2> and <4> are then estimates of v_n^2 and v_n^4 *of the hydro event*
  from all pairs/quadruplets, most of them across samplings. The pairs inside one sampling carry the non-flow of
  the resonance decays (and of any other few-particle correlation); across samplings there is none, so the
  non-flow part of <<2>> is diluted by ~1/nfreeze, and the statistical precision grows with nfreeze. This is the
  estimate of the hydrodynamic flow the oversampling is for. Caveat: the event-plane resolution is that of a
  multiplicity nfreeze times the real one, so v_n{EP} sits nearer <v_n> than the experiment's (which, at low
  resolution, measures nearer sqrt(<v_n^2>)).
- ``"sampling"``: each Monte Carlo freeze-out is an event of its own (the experiment's multiplicity, its
  EP resolution and its non-flow from decays at full strength). Both the weights and the numerators are those of
  the single samplings, added up per full event.

In both modes the error estimate resamples **full events**: samplings of one hydro event share its v_n and Psi_n
(and its fluctuations), so they are not independent and must be removed or drawn together.

Input: an event is a :class:`Particles` (or any 4-tuple) of arrays ``(phi, pt, eta, charge)`` [rad, GeV, -, e];
a full event is a list of such samplings. :func:`flow` takes a list of events or full events (mixed allowed).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

HARMONICS = (2, 3, 4)
PT_EDGES = np.array([0.2, 0.4, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0])  # GeV
"""Default bins of the differential flow."""


class Particles(NamedTuple):
    """One event or one Monte Carlo sampling: azimuth [rad], transverse momentum [GeV], pseudorapidity, charge [e]."""

    phi: np.ndarray
    pt: np.ndarray
    eta: np.ndarray
    charge: np.ndarray


@dataclass(frozen=True)
class FlowConfig:
    """The selections of the flow analysis (module docstring)."""

    harmonics: tuple[int, ...] = HARMONICS
    window: float = 0.8  # |eta| < window for RFP and POI
    ref_pt: tuple[float, float] = (0.2, 5.0)  # GeV, pT range of the reference particles
    pt_edges: np.ndarray = field(default_factory=lambda: PT_EDGES.copy())  # GeV, POI bins
    gap: float = 0.4  # the eta gap between the two EP sub-events
    samplings: str = "merge"  # "merge" or "sampling"

    def __post_init__(self) -> None:
        if self.samplings not in ("merge", "sampling"):
            raise ValueError(f"samplings must be 'merge' or 'sampling', not {self.samplings!r}")
        if not 0.0 <= self.gap < 2.0 * self.window:
            raise ValueError(f"the eta gap {self.gap} must be in [0, 2 window) = [0, {2 * self.window})")
        object.__setattr__(self, "pt_edges", np.asarray(self.pt_edges, dtype=float))
        object.__setattr__(self, "harmonics", tuple(int(n) for n in self.harmonics))


def _is_sampling(item: object) -> bool:
    """A 4-tuple of arrays (one sampling) rather than a list of samplings."""
    if isinstance(item, Particles):
        return True
    first = item[0] if isinstance(item, (tuple, list)) and len(item) else None
    return not (isinstance(first, (tuple, list)) and len(first) == 4 and not np.isscalar(first[0]))


def full_events(events: Iterable[object]) -> list[list[Particles]]:
    """Every event as a list of samplings (a single sampling becomes a full event of one)."""
    out = []
    for e in events:
        samples: list[Any] = [e] if _is_sampling(e) else list(e)  # type: ignore[call-overload]
        out.append([Particles(*(np.asarray(a, dtype=float) for a in s)) for s in samples])
    return out


def _bin_sums(values: np.ndarray, index: np.ndarray, nbins: int) -> np.ndarray:
    """Sums of complex ``values`` (k, N) by ``index`` (N,) into (k, nbins)."""
    out = np.empty((values.shape[0], nbins), dtype=complex)
    for k in range(values.shape[0]):
        out[k] = np.bincount(index, values[k].real, nbins) + 1j * np.bincount(index, values[k].imag, nbins)
    return out


def event_rows(samplings: Sequence[Particles], cfg: FlowConfig) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The additive per-full-event sums of the estimators (module docstring), and per-event diagnostics (the event's
    own <2> per harmonic, its Psi_n from all RFP, its RFP multiplicity; over the merged samplings)."""
    hs = np.array(cfg.harmonics)
    nh, nb = hs.size, cfg.pt_edges.size - 1
    ns = len(samplings)
    if ns:
        phi, pt, eta, q = (np.concatenate([np.asarray(s[i], dtype=float) for s in samplings]) for i in range(4))
        sidx = np.repeat(np.arange(ns), [len(s[0]) for s in samplings])
    else:
        phi = pt = eta = q = np.zeros(0)
        sidx = np.zeros(0, np.int64)
        ns = 1
    inside = (q != 0) & (np.abs(eta) < cfg.window)
    phi, pt, eta, sidx = phi[inside], pt[inside], eta[inside], sidx[inside]
    ref = (pt >= cfg.ref_pt[0]) & (pt < cfg.ref_pt[1])
    pbin = np.searchsorted(cfg.pt_edges, pt, side="right") - 1
    poi = (pbin >= 0) & (pbin < nb)
    pbin = np.where(poi, pbin, 0)
    # the harmonics n and 2n, e^{i k phi} for every particle: (2 nh, N)
    ks = np.concatenate([hs, 2 * hs])
    u = np.exp(1j * ks[:, None] * phi[None, :])
    # flow vectors per sampling: RFP Q (2nh, ns); POI p, overlap q per bin (2nh, ns, nb)
    Q = _bin_sums(u * ref, sidx, ns)
    M = np.bincount(sidx, ref.astype(float), ns)
    flat = sidx * nb + pbin
    p = _bin_sums(u * poi, flat, ns * nb).reshape(2 * nh, ns, nb)
    qv = _bin_sums(u * (poi & ref), flat, ns * nb).reshape(2 * nh, ns, nb)
    mp = np.bincount(flat, poi.astype(float), ns * nb).reshape(ns, nb)
    mq = np.bincount(flat, (poi & ref).astype(float), ns * nb).reshape(ns, nb)
    # event-plane sub-events
    a, b = ref & (eta < -cfg.gap / 2), ref & (eta > cfg.gap / 2)
    QA, QB = _bin_sums(u[:nh] * a, sidx, ns), _bin_sums(u[:nh] * b, sidx, ns)
    MA, MB = np.bincount(sidx, a.astype(float), ns), np.bincount(sidx, b.astype(float), ns)
    pA = _bin_sums(u[:nh] * (poi & (eta < -cfg.gap / 2)), flat, ns * nb).reshape(nh, ns, nb)
    pB = _bin_sums(u[:nh] * (poi & (eta > cfg.gap / 2)), flat, ns * nb).reshape(nh, ns, nb)
    mA = np.bincount(flat, (poi & (eta < -cfg.gap / 2)).astype(float), ns * nb).reshape(ns, nb)
    mB = np.bincount(flat, (poi & (eta > cfg.gap / 2)).astype(float), ns * nb).reshape(ns, nb)
    if cfg.samplings == "merge":
        Q, p, qv, QA, QB, pA, pB = (x.sum(axis=1, keepdims=True) for x in (Q, p, qv, QA, QB, pA, pB))
        M, MA, MB, mp, mq, mA, mB = (x.sum(axis=0, keepdims=True) for x in (M, MA, MB, mp, mq, mA, mB))
    Qn, Q2n = Q[:nh], Q[nh:]  # (nh, s)
    pn, qn, q2n = p[:nh], qv[:nh], qv[nh:]  # (nh, s, nb)
    Qn2 = np.abs(Qn) ** 2
    rows: dict[str, np.ndarray] = {}
    rows["S2"] = (Qn2 - M).sum(axis=1)
    rows["W2"] = np.broadcast_to((M * (M - 1)).sum(), (nh,)).copy()
    four = Qn2**2 + np.abs(Q2n) ** 2 - 2 * (Q2n * np.conj(Qn) ** 2).real - 2 * (2 * (M - 2) * Qn2 - M * (M - 3))
    w4 = M * (M - 1) * (M - 2) * (M - 3)
    rows["S4"] = np.where(w4 > 0, four, 0.0).sum(axis=1)
    rows["W4"] = np.broadcast_to(np.where(w4 > 0, w4, 0.0).sum(), (nh,)).copy()
    Qc, Q2c = np.conj(Qn)[..., None], np.conj(Q2n)[..., None]
    Mx, Qn2x = M[None, :, None], Qn2[..., None]
    rows["S2p"] = ((pn * Qc).real - mq).sum(axis=1)
    rows["W2p"] = np.broadcast_to((mp * M[:, None] - mq).sum(axis=0), (nh, nb)).copy()
    four_p = (pn * Qn2x * Qc - q2n * Qc**2 - pn * Qn[..., None] * Q2c - 2 * Mx * pn * Qc - 2 * mq * Qn2x
              + 7 * qn * Qc - Qn[..., None] * np.conj(qn) + q2n * Q2c + 2 * pn * Qc + 2 * mq * Mx - 6 * mq).real
    w4p = (mp * M[:, None] - 3 * mq) * ((M - 1) * (M - 2))[:, None]
    ok4p = (w4p > 0) & (M[:, None] >= 4)
    rows["S4p"] = np.where(ok4p, four_p, 0.0).sum(axis=1)
    rows["W4p"] = np.broadcast_to(np.where(ok4p, w4p, 0.0).sum(axis=0), (nh, nb)).copy()
    # event plane: unit vectors of the sub-event planes, zero where a sub-event is empty
    both = (MA > 0) & (MB > 0)
    absA, absB = np.abs(QA), np.abs(QB)
    eA = np.where(both & (absA > 0), np.conj(QA) / np.where(absA > 0, absA, 1.0), 0.0)
    eB = np.where(both & (absB > 0), np.conj(QB) / np.where(absB > 0, absB, 1.0), 0.0)
    rows["Sep"] = ((QB * eA).real + (QA * eB).real).sum(axis=1)
    rows["Nep"] = np.broadcast_to((np.where(both, MA + MB, 0.0)).sum(), (nh,)).copy()
    rows["Sres"] = ((QA * np.conj(QB)).real / np.where((absA * absB) > 0, absA * absB, 1.0)
                    * (eA != 0) * (eB != 0)).sum(axis=1)
    rows["Nres"] = ((eA != 0) & (eB != 0)).sum(axis=1).astype(float)
    rows["Sepp"] = ((pB * eA[..., None]).real + (pA * eB[..., None]).real).sum(axis=1)
    rows["Nepp"] = np.broadcast_to(np.where(both[:, None], mA + mB, 0.0).sum(axis=0), (nh, nb)).copy()
    Qall = Qn.sum(axis=1)
    Mall = M.sum()
    npairs = (M * (M - 1)).sum()
    info = {"two": np.where(npairs > 0, rows["S2"] / max(npairs, 1.0), np.nan),
            "psi": np.angle(Qall) / hs, "m_ref": np.array(float(Mall)), "n_samplings": np.array(float(len(samplings)))}
    return rows, info


def _sqrt(x: np.ndarray) -> np.ndarray:
    return np.sqrt(np.where(x > 0, x, np.nan))


def estimates(t: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The flow estimates from summed rows (any leading axes)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        two, four = t["S2"] / t["W2"], t["S4"] / t["W4"]
        c2 = two
        c4 = four - 2 * two**2
        two_p, four_p = t["S2p"] / t["W2p"], t["S4p"] / t["W4p"]
        d2 = two_p
        d4 = four_p - 2 * two_p * two[..., None]
        v2 = _sqrt(c2)
        v4 = _sqrt(_sqrt(-c4))
        res = _sqrt(t["Sres"] / t["Nres"])
        return {"<2>": two, "<4>": four, "c{2}": c2, "c{4}": c4, "v{2}": v2, "v{4}": v4,
                "<2'>(pT)": two_p, "<4'>(pT)": four_p, "d{2}(pT)": d2, "d{4}(pT)": d4,
                "v{2}(pT)": d2 / v2[..., None], "v{4}(pT)": -d4 / (v4**3)[..., None],
                "R{EP}": res, "v{EP}": t["Sep"] / t["Nep"] / res, "v{EP}(pT)": t["Sepp"] / t["Nepp"] / res[..., None]}


@dataclass
class FlowResult:
    """Estimates and statistical errors, each an array over ``harmonics`` (the ``(pT)`` ones: harmonics x bins)."""

    harmonics: tuple[int, ...]
    pt_edges: np.ndarray
    n_events: int  # full events
    n_samplings: int
    values: dict[str, np.ndarray]
    errors: dict[str, np.ndarray]
    method: str
    config: FlowConfig

    def get(self, name: str, n: int) -> tuple[np.ndarray, np.ndarray]:
        """(value, error) of estimate ``name`` (e.g. "v{2}", "v{4}(pT)") for harmonic ``n``."""
        i = self.harmonics.index(n)
        return self.values[name][i], self.errors[name][i]


def combine(rows: Sequence[dict[str, np.ndarray]], cfg: FlowConfig, errors: str = "jackknife", n_boot: int = 200,
            rng: np.random.Generator | None = None, n_samplings: int | None = None) -> FlowResult:
    """The estimates over the full events whose :func:`event_rows` are ``rows``, with the errors (module
    docstring); with fewer than two events the errors are NaN."""
    if errors not in ("jackknife", "bootstrap"):
        raise ValueError(f"errors must be 'jackknife' or 'bootstrap', not {errors!r}")
    g = len(rows)
    nh, nb = len(cfg.harmonics), cfg.pt_edges.size - 1
    keys = ("S2", "W2", "S4", "W4", "Sep", "Nep", "Sres", "Nres", "S2p", "W2p", "S4p", "W4p", "Sepp", "Nepp")
    stack = {k: (np.stack([r[k] for r in rows]) if g else np.zeros((0, nh) if i < 8 else (0, nh, nb)))
             for i, k in enumerate(keys)}
    total = {k: v.sum(axis=0) for k, v in stack.items()}
    values = estimates(total)
    if g < 2:
        errs = {k: np.full_like(v, np.nan, dtype=float) for k, v in values.items()}
    elif errors == "jackknife":
        loo = estimates({k: total[k][None] - stack[k] for k in keys})
        errs = {k: np.sqrt((g - 1) / g * ((v - v.mean(axis=0)) ** 2).sum(axis=0)) for k, v in loo.items()}
    else:
        rng = rng or np.random.default_rng(0)
        counts = rng.multinomial(g, np.full(g, 1.0 / g), size=n_boot).astype(float)  # (B, G)
        boot = estimates({k: np.tensordot(counts, stack[k], axes=(1, 0)) for k in keys})
        finite = {k: np.isfinite(v).sum(axis=0) for k, v in boot.items()}
        with np.errstate(invalid="ignore", divide="ignore"):
            errs = {k: np.where(finite[k] >= max(n_boot // 2, 2), np.nanstd(np.where(np.isfinite(v), v, np.nan),
                                                                             axis=0, ddof=1)
                                if np.any(finite[k] >= 2) else np.nan, np.nan) for k, v in boot.items()}
    return FlowResult(cfg.harmonics, cfg.pt_edges, g, int(n_samplings if n_samplings is not None else g), values,
                      errs, errors, cfg)


def flow(events: Iterable[object], cfg: FlowConfig | None = None, errors: str = "jackknife", n_boot: int = 200,
         rng: np.random.Generator | None = None, **options: object) -> FlowResult:
    """v_n{2}, v_n{4}, v_n{EP} (integrated and in pT bins) of ``events`` (module docstring); ``options`` are
    :class:`FlowConfig` fields when ``cfg`` is not given."""
    cfg = cfg or FlowConfig(**options)  # type: ignore[arg-type]
    evs = full_events(events)
    rows = [event_rows(e, cfg)[0] for e in evs]
    return combine(rows, cfg, errors, n_boot, rng, n_samplings=sum(len(e) for e in evs))
