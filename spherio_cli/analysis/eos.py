"""``spherio eos show`` and ``spherio eos plot``: an EOS as a table and as a picture.

Both sample the entropy representation (the lookups the hydro uses), so a mixed phase shows as the rows at
T = T_c with c_s^2 = 0. Dimensionless ratios use natural units: P/T^4 = P (hbar c)^3/T^4.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..eos import EOS, PHASES
from ..errors import Position, UserError
from ..units import HBARC3


def sample(eos: EOS, t_min: float = 0.05, t_max: float = 0.6, n: int = 400):
    """The state on a logarithmic grid of s between s(t_min) and s(t_max) [GeV], within what the lookups cover."""
    lo, hi = eos.s_range()
    s_lo, s_hi = max(float(eos.at_T(t_min).s), lo * (1 + 1e-12)), min(float(eos.at_T(t_max).s), hi * (1 - 1e-12))
    return eos.at_s(np.geomspace(s_lo, s_hi, n))


def table(eos: EOS, rows: int = 24, t_min: float = 0.05, t_max: float = 0.6) -> str:
    """A short table: T, e, P, s, c_s^2, the dimensionless P/T^4, e/T^4, s/T^3 and the phase."""
    st = sample(eos, t_min, t_max, rows)
    head = (f"{'T [MeV]':>9} {'e [GeV/fm3]':>12} {'P [GeV/fm3]':>12} {'s [1/fm3]':>10} {'cs2':>7} "
            f"{'P/T^4':>7} {'e/T^4':>7} {'s/T^3':>7}  phase")
    lines = [f"ieos {eos.ieos:02d}: {eos.title}", head]
    for i in range(rows):
        t = st.T[i]
        lines.append(f"{1e3 * t:9.2f} {st.e[i]:12.5g} {st.P[i]:12.5g} {st.s[i]:10.5g} {st.cs2[i]:7.4f} "
                     f"{st.P[i] * HBARC3 / t**4:7.4f} {st.e[i] * HBARC3 / t**4:7.4f} {st.s[i] * HBARC3 / t**3:7.4f}"
                     f"  {PHASES[int(st.phase[i])]}")
    return "\n".join(lines)


def plot(eos: EOS, path: str | Path, t_min: float = 0.05, t_max: float = 0.6) -> Path:
    """P/T^4, e/T^4, s/T^3 and c_s^2 against T, in one figure (PNG, PDF or any format matplotlib knows)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(path)
    fig = plt.figure()
    formats = fig.canvas.get_supported_filetypes()
    plt.close(fig)
    suffix = out.suffix.lower().lstrip(".")
    if suffix not in formats or suffix == "pgf":
        known = ", ".join(f".{k}" for k in sorted(formats) if k != "pgf")
        raise UserError(Position(f"<-o {path}>"), f"'{path}' has no picture format spherio can write",
                        f"a file name ending in one of {known}")
    st = sample(eos, t_min, t_max)
    t_mev = 1e3 * st.T
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for values, label in ((st.P * HBARC3 / st.T**4, "$P/T^4$"), (st.e * HBARC3 / st.T**4, r"$\varepsilon/T^4$"),
                          (st.s * HBARC3 / st.T**3, "$s/T^3$")):
        left.plot(t_mev, values, label=label)
    left.set_xlabel("T [MeV]")
    left.legend()
    right.plot(t_mev, st.cs2)
    right.set_xlabel("T [MeV]")
    right.set_ylabel("$c_s^2$")
    right.set_ylim(0, 0.4)
    fig.suptitle(f"ieos {eos.ieos:02d}: {eos.title}")
    try:
        fig.savefig(out, format=suffix)
    except OSError as exc:
        raise UserError(Position(f"<-o {path}>"), f"cannot write '{path}': {exc.strerror or exc}",
                        "a file in a folder you can write") from None
    finally:
        plt.close(fig)
    return out
