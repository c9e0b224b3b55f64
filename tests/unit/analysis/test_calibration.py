"""The calibration's reading of a run (spherio_cli.analysis.calibration): the multiplicity window of the data, per
event from a real spherio.h5 layout, and the target table's citations."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from spherio_cli.analysis.calibration import OPTNS, TARGETS, Measurement, event_multiplicities, measurement, window_mean


def test_the_window_mean_is_the_width_weighted_mean_of_its_bins():
    edges = np.array([-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0])
    values = np.array([10.0, 20.0, 30.0, 40.0, 50.0, 60.0])
    assert window_mean(edges, values, 1.0) == pytest.approx(35.0)
    assert window_mean(edges, values, 2.0) == pytest.approx((10 + 20 * 0.5 + 30 * 0.5 + 40 * 0.5 + 50 * 0.5 + 60)
                                                           / 4.0)
    with pytest.raises(ValueError, match="edges"):
        window_mean(edges, values, 0.7)
    with pytest.raises(ValueError, match="edges for"):
        window_mean(edges[:-1], values, 1.0)


def test_event_multiplicities_read_each_finished_event(tmp_path):
    """As spherio writes them (/events/N/observables/dndeta_charged on eta_edges); an event without observables
    (failed, or the hydro alone) is skipped."""
    edges = np.arange(-5.0, 5.01, 0.5)
    with h5py.File(tmp_path / "spherio.h5", "w") as f:
        for k, level in enumerate((600.0, 700.0)):
            ob = f.create_group(f"events/{k:06d}/observables")
            ob["eta_edges"] = edges
            ob["dndeta_charged"] = np.full(edges.size - 1, level)
        f.create_group("events/000002/hydro")
    np.testing.assert_allclose(event_multiplicities(tmp_path / "spherio.h5", 1.0), [600.0, 700.0])
    m = measurement("auau", 18.0, tmp_path / "spherio.h5")
    assert (m.events, m.mean, m.data) == (2, 650.0, 655.0) and m.error == pytest.approx(50.0) and m.calibrated


def test_each_target_names_its_job_and_its_source():
    for name, t in TARGETS.items():
        assert (OPTNS / t.job).is_file(), name
        assert t.value > 0 and 0 < t.error < t.value and t.eta_max > 0
        assert "Table" in t.source and any(c.isdigit() for c in t.source)  # the paper and the table it came from
    m = Measurement("auau", 16.6, 10, 580.0, 10.0, 655.0, 35.0, "x")
    assert not m.calibrated and m.proposed_glbnorm == pytest.approx(16.6 * 655.0 / 580.0)
