"""Smoke tests: the campbell stage writes a labelled dataset and every rotation figure draws."""

import numpy as np

from ring_modes import ring_modes, ring_parameters
from rollnoise import datasets, mobility, rotation
from rollnoise.plots import campbell as plots_campbell
from rollnoise.plots.mobility import plot_vertical_mobility


def test_campbell_dataset_round_trip_and_figures(tmp_path):
    modes = ring_modes(ring_parameters(coupling=0.3), n_max=5)
    camp = rotation.campbell(modes, np.arange(0.0, 501.0, 100.0), critical_step_kmh=50.0,
                              critical_max_speed_kmh=2500.0)
    path = datasets.write(camp, tmp_path / "campbell.nc")
    back = datasets.read(path)
    np.testing.assert_array_equal(back["f"].values, camp["f"].values)
    assert set(back["case"].values) == set(rotation.CASES)
    row = rotation.critical_speed_summary(back)
    assert np.isfinite(row["critical_speed_kmh"]) and row["n"] > 0
    summary = rotation.shift_summary(back, 500.0)
    assert summary["spin_softening_hz"] > 0 and summary["split"]
    for fig in (plots_campbell.plot_frequency_shift_gyroscopic(back),
                plots_campbell.plot_frequency_shift_stress_stiffening(back),
                plots_campbell.plot_wheelset_modes_n0_n1(back),
                plots_campbell.plot_campbell_diagram(back)):
        assert fig.axes
    mob = mobility.wheel_mobility(modes, 350.0, damping={"n0": 1e-3, "n1": 1e-2, "n_ge2": 1e-4})
    datasets.write(mob, tmp_path / "350.nc")
    assert plot_vertical_mobility(mob, np.linspace(10, 1e4, 500)).axes
