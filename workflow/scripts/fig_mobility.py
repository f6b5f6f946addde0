"""Adapter of rule fig05_mobilities: mobility/350.nc -> fig05_mobilities.png."""
from pathlib import Path

import numpy as np

from rollnoise import datasets, plots_rotation

sm = snakemake  # noqa: F821
freq = sm.params.frequency
frequency = np.arange(freq["min_hz"], freq["max_hz"] + freq["step_hz"] / 2, freq["step_hz"])
fig = plots_rotation.vertical_mobility(datasets.read(sm.input.mobility), frequency)
Path(sm.output[0]).parent.mkdir(parents=True, exist_ok=True)
fig.savefig(sm.output[0], dpi=150)
