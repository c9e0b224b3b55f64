"""hydro/transport.py: the eta/s and zeta/s parametrisations and the second-order coefficients against their
formulas (PHYSICS-viscous V1.1, V1.3, V5), and the units (eta = (eta/s) s hbar c)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spherio_cli.hydro.transport import Transport, coefficients, eta_over_s, zeta_over_s
from spherio_cli.units import HBARC


def test_eta_over_s_forms():
    duke = Transport(etaskind=1, etas=0.081, etaslope=1.11, etascrv=-0.48, etast=0.154).par
    assert eta_over_s(duke, 0.140) == 0.081  # below T_c: the minimum
    assert eta_over_s(duke, 0.300) == pytest.approx(0.081 + 1.11 * (0.300 - 0.154) * (0.300 / 0.154) ** -0.48)
    kink = Transport(etaskind=2, etas=0.096, etaslope=0.37, etaslow=-0.776, etast=0.223).par
    assert eta_over_s(kink, 0.150) == pytest.approx(0.096 - 0.776 * (0.150 - 0.223))
    assert eta_over_s(kink, 0.400) == pytest.approx(0.096 + 0.37 * (0.400 - 0.223))
    assert eta_over_s(Transport(etaskind=2, etas=0.0, etaslow=1.0, etast=0.2).par, 0.1) == 1e-6  # floored
    assert eta_over_s(Transport(etas=0.2, shear=False).par, 0.3) == 0.0  # iviscosity 02: no shear


def test_zeta_over_s_forms():
    T = 0.2
    assert zeta_over_s(Transport().par, T) == 0.0
    assert zeta_over_s(Transport(zetaskind=1, zetas=0.05).par, T) == 0.05
    assert zeta_over_s(Transport(zetaskind=2, zetas=0.1, zetatp=0.16, zetaw=0.02).par, T) == pytest.approx(
        0.1 * math.exp(-0.5 * (0.04 / 0.02) ** 2))
    assert zeta_over_s(Transport(zetaskind=3, zetas=0.052, zetatp=0.183, zetaw=0.022).par, T) == pytest.approx(
        0.052 / (1 + (0.017 / 0.022) ** 2))
    js = Transport(zetaskind=4, zetas=0.133, zetatp=0.12, zetaw=0.072, zetalam=-0.122).par
    assert zeta_over_s(js, T) == pytest.approx(0.133 / (1 + (0.08 / (0.072 * (1 - 0.122))) ** 2))
    assert zeta_over_s(js, 0.1) == pytest.approx(0.133 / (1 + (0.02 / (0.072 * (1 + 0.122))) ** 2))


def test_the_second_order_sets():
    T, s, P, cs2 = 0.3, 10.0, 0.75, 0.25
    w = T * s
    par = Transport(etas=0.2, zetaskind=1, zetas=0.05, iviscset=0).par
    eta, tpi, dpp, tpp, phi7, lpP, zeta, tP, dPP, lPp = coefficients(par, T, s, w, P, cs2)
    assert eta == pytest.approx(0.2 * s * HBARC) and zeta == pytest.approx(0.05 * s * HBARC)
    assert tpi == pytest.approx(5 * eta / w) and dpp == pytest.approx(4 / 3 * tpi)
    assert tP == pytest.approx(zeta / (14.55 * (1 / 3 - cs2) ** 2 * w)) and dPP == pytest.approx(2 / 3 * tP)
    assert tpp == phi7 == lpP == lPp == 0.0  # Israel-Stewart
    dnmr = coefficients(Transport(etas=0.2, zetaskind=1, zetas=0.05, iviscset=1).par, T, s, w, P, cs2)
    assert dnmr[3] == pytest.approx(10 / 7 * tpi) and dnmr[4] == pytest.approx(9 / (70 * P))
    assert dnmr[5] == pytest.approx(6 / 5 * tpi) and dnmr[9] == pytest.approx(8 / 5 * (1 / 3 - cs2) * tP)
    assert coefficients(par, T, s, w, P, 1 / 3)[7] == 1e10  # conformal: a frozen Pi, not a division by 0


def test_the_relaxation_times_are_floored_at_taumin():
    """taurmin: where zeta/s is far in the tail of its peak tau_Pi ~ zeta is tiny; the floor keeps it (and tau_pi) at
    taumin, the second-order coefficients following it; taumin 0 leaves them exact."""
    from spherio_cli.hydro.transport import coefficients

    T, s, w, P, cs2 = 0.30, 20.0, 8.0, 2.0, 0.25
    exact = coefficients(Transport(etas=0.08, zetaskind=2, zetas=0.05, zetatp=0.16, zetaw=0.02).par, T, s, w, P, cs2)
    floored = coefficients(Transport(etas=0.08, zetaskind=2, zetas=0.05, zetatp=0.16, zetaw=0.02, taumin=0.2).par,
                           T, s, w, P, cs2)
    assert exact[7] < 1e-10 and floored[7] == 0.2 and floored[8] == pytest.approx(2.0 / 3.0 * 0.2)
    assert exact[1] == pytest.approx(5.0 * 0.08 * s * 0.1973269804 / w) and exact[1] < 0.2
    assert floored[1] == 0.2
    assert floored[0] == exact[0] and floored[6] == exact[6]  # the viscosities themselves are untouched


USER = '''
import numpy as np


class Lattice:
    """eta/s with a minimum at 0.16 GeV, zeta/s a Gaussian."""

    def eta_over_s(self, T):
        return 0.08 + 0.5 * (T - 0.16) ** 2

    def zeta_over_s(self, T):
        return 0.05 * np.exp(-0.5 * ((T - 0.18) / 0.02) ** 2)


def broken():
    return "not a transport"


class Negative:
    def eta_over_s(self, T):
        return T - 0.5


class Jagged:
    def eta_over_s(self, T):
        return 0.1 + 0.05 * (np.round(T * 1e4) % 2)
'''


def _config(tmp_path, extra: str):
    from spherio_cli.options import loads

    (tmp_path / "mytransport.py").write_text(USER)
    return loads("set iviscosity 03 set idimension 2 set nzico 1 " + extra, str(tmp_path / "v.optns"), tmp_path)


def test_a_user_module_gives_eta_and_zeta_over_s_to_the_kernels(tmp_path):
    """etaskind 03, zetaskind 05: the user's functions, tabulated every MeV and interpolated in the kernels, agree
    with the functions themselves to the table's accuracy (1e-4) anywhere in 5 MeV .. 1 GeV, and give the
    viscosities of coefficients()."""
    c = _config(tmp_path, "set etaskind 03 set zetaskind 05 set usertransport mytransport:Lattice")
    tr = Transport.from_config(c)
    par = tr.par
    rng = np.random.default_rng(1)
    for T in rng.uniform(0.005, 1.0, 200):
        assert eta_over_s(par, T) == pytest.approx(0.08 + 0.5 * (T - 0.16) ** 2, abs=1e-4)
        assert zeta_over_s(par, T) == pytest.approx(0.05 * np.exp(-0.5 * ((T - 0.18) / 0.02) ** 2), abs=1e-4)
    s, w = 10.0, 5.0
    eta, zeta = coefficients(par, 0.2, s, w, 1.2, 0.2)[0], coefficients(par, 0.2, s, w, 1.2, 0.2)[6]
    assert eta == pytest.approx((0.08 + 0.5 * 0.04**2) * s * HBARC, rel=1e-6)
    assert zeta == pytest.approx(0.05 * np.exp(-0.5) * s * HBARC, rel=1e-4)
    assert "user" in tr.describe()


@pytest.mark.parametrize(("extra", "words"), [
    ("set etaskind 03", "need the user's transport coefficients"),
    ("set etaskind 03 set usertransport mytransport:Missing", "has no 'Missing'"),
    ("set etaskind 03 set usertransport mytransport:broken", "has no eta_over_s"),
    ("set etaskind 03 set usertransport mytransport:Negative", "values < 0"),
    ("set etaskind 03 set usertransport mytransport:Jagged", "not reproduced by its table"),
    ("set zetaskind 05 set usertransport mytransport:Negative", "has no zeta_over_s"),
])
def test_a_bad_user_module_is_refused_at_its_statement(tmp_path, extra, words):
    from spherio_cli.errors import UserError

    with pytest.raises(UserError, match=words) as info:
        Transport.from_config(_config(tmp_path, extra))
    assert "v.optns:1:" in str(info.value)
