"""Rule figure_mobilities: mobility/350.nc + track.nc -> fig05_mobilities.png."""
from pathlib import Path

import numpy as np

from rollnoise import datasets
from rollnoise.plots.mobility import plot_vertical_mobility
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821
log = script_logger(sm)
freq = sm.params.frequency
frequency = np.arange(freq["min_hz"], freq["max_hz"] + freq["step_hz"] / 2, freq["step_hz"])
track = datasets.read(sm.input.track)
fig = plot_vertical_mobility(
    datasets.read(sm.input.mobility), frequency,
    track=track["vertical_plot"].rename(frequency_plot="frequency"),
    contact=track["contact_vertical_plot"].rename(frequency_plot="frequency"))
Path(sm.output[0]).parent.mkdir(parents=True, exist_ok=True)
fig.savefig(sm.output[0], dpi=150)
log.info(f"wrote {sm.output[0]}")
