"""Conservation over a 2+1D Au+Au event (the default job's Glauber IC in the boost-invariant limit, ieos 02 with
its first-order transition, tempfinal 0.09 GeV): the total entropy is exact (1e-12), and E + E_z + E_out + E_cut
(PHYSICS.md 1.8; E_out, E_cut: the energy the particles that left the EOM below tempfinal took, and the jump of the
others' energy when they left, see solvediff.StepLog.total) is constant to 1e-3 with the manual's stepper at
dtau = 0.1 fm (measured 3e-4 to the event's end at 189 fm; 2.2e-3 at dtau = 0.25 fm, second order: most of it in
the first fm, where dtau/tau is largest). The test stops at taumax = 8 fm, when about half the particles have left.
"""

from __future__ import annotations

import numpy as np

from spherio_cli import pipeline
from spherio_cli.options import load

from ..helpers.paths import AUAU


def test_entropy_and_energy_over_a_2d_auau_event(tmp_path):
    c = load(AUAU, ["idimension=2", "nzico=1", "seed=3", "dtau=0.1", "taumax=8"])
    context = pipeline.RunContext()
    pipeline.load_eos(c, context)
    event = pipeline.Event(0, pipeline.event_rng(3, 0))
    pipeline.build_ic(c, context, event)
    pipeline.run_hydro(c, context, event)
    log = event.products.hydro.result.log
    a = log.arrays()
    np.testing.assert_allclose(a["entropy"], a["entropy"][0], rtol=1e-12, atol=0)
    total = np.array([log.total(i) for i in range(len(a["tau"]))])
    drift = np.max(np.abs(total / total[0] - 1.0))
    print(f"2+1D Au+Au to tau = 8 fm, dtau = 0.1 fm: max |E_total/E_total(tau0) - 1| = {drift:.2e}")
    assert drift < 1e-3, drift
    assert a["n_eom"][-1] < 0.8 * a["n_eom"][0]  # particles did leave, so E_out and E_cut were exercised
    assert a["e_out"][-1] > 0.01 * total[0]
    assert a["ez"][-1] > 0.1 * total[0]  # the longitudinal work took its share
