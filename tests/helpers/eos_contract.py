"""The contract every registered EOS passes: its checks, each a function of the EOS.

Tolerances: thermodynamic identities hold to round-off in closed forms (1e-8 relative asked, ~1e-15 expected);
derivatives by central differences with step h = 1e-5 T have truncation error ~(h/T)^2 ~ 1e-10 and round-off
~1e-16/(h/T) ~ 1e-11, so 1e-7 relative bounds both with margin; round trips through the lookups, 1e-10.

The two derivative checks (s = dP/dT, n_B = dP/dmu_B) also allow an absolute floor fd_floor = eps_P |P| / h, with
eps_P = eos.pressure_rtol the relative round-off of at_T's P (1e-15 for closed forms; an iterated P, such as
ev_hrg's, is converged only to its tolerance). The difference of two values of P each uncertain by eps_P |P| is
uncertain by ~2 eps_P |P|, so the quotient (P(x + h) - P(x - h))/(2h) cannot be closer to the derivative than
eps_P |P|/h whatever the EOS: no EOS can pass below that floor, so it is not a loosening. It matters only where the
derivative is tiny next to P/h (n_B ~ e^(-m_N/T) at T = 0.04 GeV); elsewhere the 1e-7 relative bound decides.
"""

from __future__ import annotations

import numpy as np

from spherio_cli.eos import MIXED, OUT_OF_RANGE
from spherio_cli.eos.base import State

T_GRID = np.linspace(0.04, 0.6, 113)  # GeV; avoid landing exactly on a transition (checked per EOS below)


def smooth_points(eos, T: np.ndarray, h: float) -> np.ndarray:
    """Temperatures at least 10 steps away from a first-order transition (where dP/dT jumps)."""
    tc = getattr(eos, "Tc", None)
    return T if tc is None else T[np.abs(T - tc) > 10 * h]


def fd_floor(eos, P: np.ndarray, h: float | np.ndarray) -> np.ndarray:
    """The round-off of a central difference of at_T's P with step h (module docstring)."""
    return eos.pressure_rtol * np.abs(P) / h


def rel(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)) / np.maximum(np.abs(b), 1e-300)


def check_euler_relation(eos):
    st = eos.at_T(T_GRID)
    lhs = st.e + st.P
    rhs = st.T * st.s + st.muB * st.nB + st.muS * st.nS
    assert rel(lhs, rhs).max() < 1e-8


def check_entropy_is_dP_dT(eos):
    h = 1e-5 * T_GRID
    T = smooth_points(eos, T_GRID, h.max())
    h = 1e-5 * T
    st = eos.at_T(T)
    dpdt = (eos.at_T(T + h).P - eos.at_T(T - h).P) / (2 * h)
    assert np.all(np.abs(dpdt - st.s) <= 1e-7 * np.abs(st.s) + fd_floor(eos, st.P, h))


def check_baryon_density_is_dP_dmuB(eos):
    if not eos.has_baryon:
        st = eos.at_T(T_GRID, muB=0.3)
        assert np.all(st.nB == 0.0) and np.all(st.muB == 0.0)
        return
    mu = np.full_like(T_GRID, 0.2)
    h = 1e-5
    st = eos.at_T(T_GRID, mu)
    dpdmu = (eos.at_T(T_GRID, mu + h).P - eos.at_T(T_GRID, mu - h).P) / (2 * h)
    assert np.all(np.abs(dpdmu - st.nB) <= 1e-7 * np.abs(st.nB) + fd_floor(eos, st.P, h))


def covered(eos, s: np.ndarray) -> np.ndarray:
    """The entropies of s inside the range the EOS's lookups cover (a table's; all for closed forms), with a
    margin of 1e-5 for the derivative steps; at least 80 % of the points are asked to be inside."""
    lo, hi = eos.s_range()
    inside = s[(s > lo * (1 + 1e-5)) & (s < hi * (1 - 1e-5))]
    assert inside.size >= 0.8 * s.size
    return inside


def check_sound_speed_is_bounded_and_is_dP_de(eos):
    s = covered(eos, eos.at_T(T_GRID).s)
    st = eos.at_s(s)
    assert np.all((st.cs2 >= 0.0) & (st.cs2 <= 1.0))
    h = 1e-6 * s
    hi, lo = eos.at_s(s + h), eos.at_s(s - h)
    same_phase = (hi.phase == lo.phase) & (hi.phase == st.phase)
    dpde = (hi.P - lo.P) / (hi.e - lo.e)
    assert same_phase.sum() > 0.9 * s.size
    # absolute (c_s^2 may be 0 in a mixed phase): 1e-6 for the h = 1e-6 difference, plus a table's own grid error
    assert np.abs(dpde - st.cs2)[same_phase].max() < 1e-6 + eos.cs2_atol


def check_entropy_representation_round_trips(eos):
    lo, hi = eos.s_range()
    s = np.geomspace(max(1e-3, lo), min(200.0, hi), 4001)  # fm^-3, through every phase
    by_s = eos.at_s(s)
    by_e = eos.at_e(by_s.e)
    assert rel(by_e.s, s).max() < 1e-10
    assert rel(by_e.T, by_s.T).max() < 1e-10 and np.all(by_e.phase == by_s.phase)
    assert np.all(np.diff(by_s.e) > 0) and np.all(np.diff(by_s.T) >= 0)  # e(s) increases, T(s) never falls


def check_grand_canonical_and_entropy_representations_agree(eos):
    lo, hi = eos.s_range()
    st = eos.at_T(T_GRID[(eos.at_T(T_GRID).s > lo) & (eos.at_T(T_GRID).s < hi)])
    back = eos.at_s(st.s)
    for field in ("T", "e", "P"):
        assert rel(getattr(back, field), getattr(st, field)).max() < eos.lookup_rtol, field


def check_outside_the_domain_is_flagged_never_nan(eos):
    for st in (eos.at_s(np.array([-1.0, np.nan, 1.0])), eos.at_e(np.array([-1.0, np.nan, 1.0]))):
        assert isinstance(st, State)
        assert list(st.phase[:2]) == [OUT_OF_RANGE] * 2 and st.phase[2] != OUT_OF_RANGE
        for field in ("T", "e", "P", "s", "cs2"):
            assert np.all(np.isfinite(getattr(st, field))), field


def check_checks_for_ztr_name_the_eos(eos):
    lines = eos.checks()
    assert lines[0].startswith(f"ieos {eos.ieos:02d}: ")


def check_outside_the_covered_range_is_flagged(eos):
    lo, hi = eos.s_range()
    outside = [x for x in (lo * 0.9, hi * 1.1) if 0.0 < x < np.inf]
    if outside:
        st = eos.at_s(np.array(outside))
        assert np.all(st.phase == OUT_OF_RANGE) and np.all(np.isfinite(st.e))


def check_mixed_phase_has_zero_sound_speed(eos):
    st = eos.at_s(np.geomspace(1e-3, 200.0, 2001))
    mixed = st.phase == MIXED
    if hasattr(eos, "Tc"):
        assert mixed.any()
    assert np.all(st.cs2[mixed] == 0.0)
