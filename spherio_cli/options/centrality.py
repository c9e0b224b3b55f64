"""``spherio run FILE --centrality A-B``: a centrality class as the impact-parameter window (bminim, bmaxim).

For Au+Au the table is the manual's (its ``#define bimNN`` macros of the PHOBOS and STAR windows, optns/auau.optns):
the upper b of the class 0-c% for c in ``AU_AU``; between its points b is interpolated linearly in sqrt(c) (b grows
as sqrt(c) in the geometric picture, b(c) = sqrt(c/100) b_max). Other systems scale the Au+Au table by the ratio of
the nuclear radii, (A_proj A_targ / 197^2)^(1/6) (R ~ A^(1/3)): the geometric estimate, documented as such; for
precise classes give bminim and bmaxim from a Glauber calculation of the experiment.

Au+Au, centrality [%]: b [fm]: 0: 0, 3: 2.55, 5: 3.32, 6: 3.64, 10: 4.73, 15: 5.81, 20: 6.68, 25: 7.46, 30: 8.17,
35: 8.83, 40: 9.42, 45: 10.00, 50: 10.55, 60: 11.57, 70: 12.48, 80: 13.37, 92: 14.57.
"""

from __future__ import annotations

import numpy as np

from ..errors import Position, UserError

AU_AU = {0: 0.0, 3: 2.55, 5: 3.32, 6: 3.64, 10: 4.73, 15: 5.81, 20: 6.68, 25: 7.46, 30: 8.17, 35: 8.83, 40: 9.42,
         45: 10.00, 50: 10.55, 60: 11.57, 70: 12.48, 80: 13.37, 92: 14.57}
"""Centrality [%] -> b [fm]: the manual's bim macros for Au+Au."""


def b_of(c: float, a_proj: int = 197, a_targ: int = 197) -> float:
    """The impact parameter [fm] at centrality c [%] (module docstring)."""
    cs = np.sqrt(np.array(list(AU_AU)))
    bs = np.array(list(AU_AU.values()))
    scale = (a_proj * a_targ / 197.0**2) ** (1.0 / 6.0)
    return float(np.interp(np.sqrt(c), cs, bs)) * scale


def parse_range(text: str, where: Position, high: float, example: str) -> tuple[float, float]:
    """``"A-B"`` -> (A, B) percent with 0 <= A < B <= high; a UserError at ``where`` otherwise."""
    head, sep, tail = text.strip().partition("-")
    try:
        lo, hi = float(head), float(tail)
    except ValueError:
        raise UserError(where, f"'{text}' is not a range of percentages", f"A-B, e.g. {example}") from None
    if not sep or not 0.0 <= lo < hi <= high:
        raise UserError(where, f"centrality {text}", f"A-B with 0 <= A < B <= {high:g} (percent)",
                        f"e.g. {example}")
    return lo, hi


def window(text: str, a_proj: int, a_targ: int) -> tuple[float, float]:
    """(bminim, bmaxim) of ``--centrality A-B`` (percent, 0 <= A < B <= 92)."""
    lo, hi = parse_range(text, Position("<--centrality>"), max(AU_AU), "0-5 or 20-30")
    return b_of(lo, a_proj, a_targ), b_of(hi, a_proj, a_targ)
