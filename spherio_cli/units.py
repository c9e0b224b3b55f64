"""Physical constants and unit conversions: spherio works in GeV, fm and fm/c; no other module defines constants.

Energy density in GeV/fm^3, entropy and number densities in fm^-3, T and mu in GeV (natural units with
hbar = c = k_B = 1, converted with hbar c).
"""

HBARC = 0.1973269804
"""hbar c in GeV fm (CODATA 2018)."""

HBARC3 = HBARC**3
"""(hbar c)^3 in GeV^3 fm^3: T^4 [GeV^4] / HBARC3 is an energy density in GeV/fm^3."""
