"""What a PDG Monte Carlo code says by its digits alone: quark content, charges, spin degeneracy, isospin projection.

The rules are the PDG's numbering scheme (the Review of Particle Physics, "Monte Carlo particle numbering scheme")
as SMASH's ``PdgCode`` applies them, so that a hadron table read from SMASH's files (:mod:`.smash`) gets the
quantum numbers SMASH gives the same code. A hadron code is ``+-(... n_q1 n_q2 n_q3 n_J)`` in its last four
digits: a baryon has three quark digits, a meson ``n_q1 = 0`` and the pair ``n_q2 >= n_q3``; ``n_J = 2J + 1``.
A meson's heavier quark ``n_q2`` is a quark when it is up-type (u, c, t: even) and an antiquark when it is
down-type (d, s, b: odd), the lighter one the opposite (pi+ 211 = u dbar, K+ 321 = u sbar, K0 311 = d sbar,
D0 421 = c ubar); ``n_q2 = n_q3`` is a quarkonium with no net flavour. A negative code is the antiparticle.

Codes of light nuclei (10 digits, ``10LZZZAAAI``) are not hadrons here: spherio samples no nuclei.
"""

from __future__ import annotations


def _digits(code: int) -> tuple[int, int, int, int]:
    a = abs(int(code))
    return a // 1000 % 10, a // 100 % 10, a // 10 % 10, a % 10


def is_nucleus(code: int) -> bool:
    """A nucleus code ``10LZZZAAAI`` (10 digits)."""
    return abs(int(code)) >= 1_000_000_000


def is_hadron(code: int) -> bool:
    """A meson or baryon code: two quark digits at least (SMASH's ``is_hadron``), each a flavour (1-6)."""
    q1, q2, q3, _ = _digits(code)
    return 0 < q2 <= 6 and 0 < q3 <= 6 and q1 <= 6 and not is_nucleus(code)


def is_lepton(code: int) -> bool:
    """e, mu, tau and their neutrinos (11-18)."""
    return 11 <= abs(int(code)) <= 18


def net_quarks(code: int) -> tuple[int, int, int, int, int, int]:
    """Net quark numbers (quarks minus antiquarks) of d, u, s, c, b, t; zeros for a code that is no hadron."""
    if not is_hadron(code):
        return (0, 0, 0, 0, 0, 0)
    net = [0] * 6
    sign = 1 if code > 0 else -1
    q1, q2, q3, _ = _digits(code)
    if q1:  # a baryon: three quarks
        for q in (q1, q2, q3):
            net[q - 1] += sign
    elif q2 != q3:  # a meson: quark and antiquark (the module notes); a quarkonium has none net
        heavy = 1 if q2 % 2 == 0 else -1  # up-type heavier digit: a quark
        net[q2 - 1] += heavy * sign
        net[q3 - 1] -= heavy * sign
    return (net[0], net[1], net[2], net[3], net[4], net[5])


def baryon_number(code: int) -> int:
    """+1 baryon, -1 antibaryon, 0 otherwise."""
    q1 = _digits(code)[0]
    return (1 if code > 0 else -1) if is_hadron(code) and q1 else 0


def charge(code: int) -> int:
    """Electric charge [e]: from the quark content for a hadron; e, mu, tau -1 and their neutrinos 0 for a lepton
    (the antiparticles negated); 0 otherwise (the photon)."""
    if is_hadron(code):
        d, u, s, c, b, t = net_quarks(code)
        three = 2 * (u + c + t) - (d + s + b)
        return three // 3
    a = abs(int(code))
    if is_lepton(code):
        return (-1 if a % 2 else 0) * (1 if code > 0 else -1)
    return 0


def strangeness(code: int) -> int:
    """S = -(n_s - n_sbar)."""
    return -net_quarks(code)[2]


def charm(code: int) -> int:
    """C = n_c - n_cbar."""
    return net_quarks(code)[3]


def bottomness(code: int) -> int:
    """B' = -(n_b - n_bbar)."""
    return -net_quarks(code)[4]


def isospin3_twice(code: int) -> int:
    """2 I_3 = n_u - n_d (SMASH's ``isospin3``)."""
    d, u, *_ = net_quarks(code)
    return u - d


def spin_degeneracy(code: int) -> int:
    """2J + 1: the last digit of a hadron code; 2 for a lepton and for the photon (its two helicities, as spherio's
    packaged table counts it)."""
    if is_hadron(code):
        return _digits(code)[3] or 1
    return 2 if is_lepton(code) or abs(int(code)) == 22 else 1


def has_antiparticle(code: int) -> bool:
    """A baryon, a meson of distinct quark and antiquark flavours (pi+, K0, D0), a lepton; not pi0, eta, phi, the
    photon (SMASH's ``has_antiparticle``)."""
    if is_hadron(code):
        _, q2, q3, _ = _digits(code)
        return baryon_number(code) != 0 or q2 != q3
    return is_lepton(code)
