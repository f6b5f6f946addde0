"""Adapter of the rotation figure rules: campbell.nc -> PNG (rollnoise.plots_rotation)."""
from pathlib import Path

from rollnoise import datasets, plots_rotation

sm = snakemake  # noqa: F821
campbell = datasets.read(sm.input.campbell)
figure = sm.params.figure
if figure == "fig02":
    fig = plots_rotation.frequency_shift_gyroscopic(campbell)
elif figure == "fig03":
    fig = plots_rotation.frequency_shift_stress_stiffening(campbell)
elif figure == "fig04":
    fig = plots_rotation.wheelset_modes_n0_n1(campbell)
else:
    fig = plots_rotation.campbell_diagram(campbell, title=f"Campbell diagram: {sm.wildcards.wheel}"
                                          " (inertial frame, gyroscopic + centrifugal)")
Path(sm.output[0]).parent.mkdir(parents=True, exist_ok=True)
fig.savefig(sm.output[0], dpi=150)
