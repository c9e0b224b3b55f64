"""The interpolation error bound of T in a tabulated EOS, shared by the table tests and the user-EOS tests."""

from __future__ import annotations

import numpy as np


def hermite_T_bound(dx: float) -> float:
    """Relative error bound of T ~ s^(1/3) from cubic Hermite interpolation in x = ln s with exact slopes:
    max|d4T/dx4| dx^4/384 / T = (1/3)^4 exp(dx/3) dx^4/384 (in a mixed phase T is constant: exact)."""
    return (1 / 3) ** 4 * np.exp(dx / 3) * dx**4 / 384
