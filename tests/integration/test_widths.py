"""``switch widths`` where the user sees it: the same job (same seed, same surface) samples more hadrons with the
resonances averaged over their Breit-Wigner masses, by the ratio setevg() predicts for that surface; on the
hadron-gas EOS (ieos 01) the surface's thermodynamics is that of the gas with widths."""

from __future__ import annotations

import numpy as np
import pytest

from spherio_cli.emission.setevg import setevg
from spherio_cli.hadrons.excluded import ev_hrg, excluded_volume
from spherio_cli.hadrons.species import load_species
from spherio_cli.output.hdf5 import read_hadrons, read_surface

from ..helpers.cli import spherio

pytestmark = pytest.mark.slow  # about 25 s + 35 s on the 2-core CI machine: outside make test-fast

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 3\n"
       "set tempfzout 0.14 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 200 set idecaymode 00\n")


def test_widths_raise_the_sampled_yields_by_the_predicted_ratio(tmp_path):
    counts = {}
    for name, extra in (("pole", ""), ("widths", "switch widths on\n")):
        (tmp_path / f"{name}.optns").write_text(JOB + extra)
        done = spherio("run", f"{name}.optns", "-o", name, "-q", cwd=tmp_path, timeout=300)
        assert done.returncode == 0, done.stderr
        counts[name] = np.array([len(a["pdg"]) for _, a, _ in read_hadrons(tmp_path / name / "spherio.h5", 0)])
    surface = read_surface(tmp_path / "pole" / "spherio.h5", 0)
    same = read_surface(tmp_path / "widths" / "spherio.h5", 0)
    assert np.array_equal(surface.sfrs, same.sfrs)  # the hydro does not see the option
    species = load_species()
    hot = float(surface.tempfzout) * (1.0 + 1e-9)  # the pipeline's "not in the hadronic phase" threshold
    expected = {w: setevg(surface, species, t_hadronic=hot, widths=w).total.sum() for w in (False, True)}
    ratio = expected[True] / expected[False]
    n_pole, n_wide = counts["pole"].sum(), counts["widths"].sum()
    assert abs(n_pole - expected[False] * counts["pole"].size) < 4 * np.sqrt(n_pole)  # Poisson
    assert abs(n_wide - expected[True] * counts["widths"].size) < 4 * np.sqrt(n_wide)
    measured = n_wide / n_pole
    sigma = measured * np.sqrt(1 / n_pole + 1 / n_wide)
    assert ratio - 1.0 > 4 * sigma  # the effect is resolved by the sample (+1.6%: 6 sigma)
    assert abs(measured - ratio) < 4 * sigma


def test_the_hadron_gas_eos_has_the_widths_of_the_yields(tmp_path):
    """ieos 01 with widths: the thermal elements (kind 0, T = tempfzout = 0.14 GeV, mu_B = 0) carry the entropy
    density and pressure of the excluded-volume gas with widths, not those of the pole masses (5.5-6% less at
    0.14 GeV, computed here from ev_hrg). Median over the elements: the crossing interpolation between two time
    steps spreads single elements by up to 0.7%, its median is 1e-5; the table is within 1e-3 of the exact gas."""
    (tmp_path / "w.optns").write_text(JOB.replace("ieos 04", "ieos 01").replace("nfreeze 200", "nfreeze 1")
                                      + "switch widths on\n")
    done = spherio("run", "w.optns", "-o", "out", "-q", cwd=tmp_path, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "resonances over their Breit-Wigner masses" in (tmp_path / "out" / "ztr.data").read_text()
    surface = read_surface(tmp_path / "out" / "spherio.h5", 0)
    thermal = surface.kind == 0
    assert thermal.sum() > 50 and np.all(surface.tempfz[thermal] == 0.14) and np.all(surface.mfrs[thermal] == 0.0)
    v = excluded_volume(0.3)  # rhadron's default
    gas = {w: ev_hrg(0.14, 0.0, 0.0, v=v, widths=w) for w in (False, True)}
    assert 0.05 < float(gas[True].s / gas[False].s) - 1.0 < 0.07
    for name, field in (("s", "ssfz"), ("P", "prfz")):
        values = getattr(surface, field)[thermal]
        assert np.median(np.abs(values / float(getattr(gas[True], name)) - 1.0)) < 1e-3, name
        assert np.median(np.abs(values / float(getattr(gas[False], name)) - 1.0)) > 0.04, name
