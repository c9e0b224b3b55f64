"""mu_S from the EOS to the hadrons: a baryon-rich box with ieos 02 (local strangeness neutrality) gives net
strangeness 0 in the sampled hadrons.

ieos 02 fixes mu_S at every (s, n_B) so that the excluded-volume hadron gas of the species table has n_S = 0. The
hydro carries mu_S through every time level to the freeze-out elements (``msfrs``) and setevg()/evgen() sample every
species at mu_i = B_i mu_B + S_i mu_S. The box (2+1D, at rest, n_B = 0.3 fm^-3, e = 3 GeV/fm^3) freezes out at
tempfzout with mu_B ~ 0.17 GeV: at mu_S = 0 its hyperons outnumber the antihyperons and the net strangeness per
Monte Carlo freeze-out is about -19 (-19.05 +- 1.5 measured before mu_S reached the surface), with the right mu_S
it is 0 (and so at the chemical freeze-out points, ``msfrsxn``). With iquimmode 06 at tempqmout 0.150 GeV the
chemical freeze-out points lie in the QGP (T_c(mu_B) < 0.1497 GeV), whose mu_S (mu_B/3) would give the partial
equilibrium's held hadrons +21 +- 1.5 net strangeness per freeze-out: there the hadron gas takes its own neutral
mu_S (emission/chemistry.py hadronic()). The test: the mean net strangeness per
freeze-out within 5 standard errors of 0 (the standard error from the spread over the freeze-outs), and mu_S > 0
on the surface.
"""

from __future__ import annotations

import h5py
import numpy as np
import pytest

import spherio_cli
from spherio_cli.hadrons.species import load_species
from spherio_cli.options import loads

from ..helpers.boxes import box

BOX = """set ieos 02 set idimension 2 set icomode 01 set nxico 16 set nyico 16 set nzico 1
set xminico -4 set xmaxico 4 set yminico -4 set ymaxico 4 set tempoico 1.0 set hxy 0.75 set dtau 0.1
set nfreeze 40 set seed 7 set ibugflg 00
"""


def net_strangeness(h5: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Net strangeness of each Monte Carlo freeze-out of event 0, the surface's mu_S and its mu_S at the chemical
    freeze-out points."""
    sp = load_species()
    strange = dict(zip(sp.pdg.tolist(), sp.S.tolist(), strict=True))
    with h5py.File(h5) as f:
        ev = f["events/000000"]
        mus, musxn = ev["freezeout/msfrs"][:], ev["freezeout/msfrsxn"][ev["freezeout/hasxn"][:]]
        per = np.array([sum(strange[int(p)] for p in ev[f"hadrons/{k}/pdg"][:]) for k in ev["hadrons"]])
    return per, mus, musxn


@pytest.mark.parametrize("chemistry", ["switch quimfz off", "switch quimfz on set iquimmode 06 set tempqmout 0.15"])
def test_a_baryon_rich_box_emits_no_net_strangeness(tmp_path, chemistry):
    config = loads(BOX + chemistry, "box.optns", tmp_path)
    result = spherio_cli.run(config, tmp_path / "out", ic=box(3.0, nb=0.3))
    assert result.events_done == 1 and result.complete
    per, mus, musxn = net_strangeness(str(tmp_path / "out" / "spherio.h5"))
    assert np.all(mus > 0.01) and np.all(musxn > 0.01)
    assert musxn.size == (256 if "quimfz on" in chemistry else 0)
    err = per.std(ddof=1) / np.sqrt(per.size)
    assert abs(per.mean()) < 5.0 * err, (per.mean(), err)
