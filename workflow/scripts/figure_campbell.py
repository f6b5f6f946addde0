"""Rules figure_campbell, figure_frequency_shift_gyroscopic,
figure_frequency_shift_stress_stiffening, figure_wheelset_modes_n0_n1: campbell.nc -> PNG
(rollnoise.plots.campbell)."""
from pathlib import Path

from rollnoise import datasets
from rollnoise.plots import campbell as plots
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821
log = script_logger(sm)
campbell = datasets.read(sm.input.campbell)
if sm.rule == "figure_frequency_shift_gyroscopic":
    fig = plots.plot_frequency_shift_gyroscopic(campbell)
elif sm.rule == "figure_frequency_shift_stress_stiffening":
    fig = plots.plot_frequency_shift_stress_stiffening(campbell)
elif sm.rule == "figure_wheelset_modes_n0_n1":
    fig = plots.plot_wheelset_modes_n0_n1(campbell)
else:
    fig = plots.plot_campbell_diagram(campbell, title=f"Campbell diagram: {sm.wildcards.wheel}"
                                      " (inertial frame, gyroscopic + centrifugal)")
Path(sm.output[0]).parent.mkdir(parents=True, exist_ok=True)
fig.savefig(sm.output[0], dpi=150)
log.info(f"wrote {sm.output[0]}")
