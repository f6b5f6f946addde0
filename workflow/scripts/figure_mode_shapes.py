"""Adapter: mesh.nc + modes.nc -> figure of representative mode shapes."""
# ruff: noqa: F821  (snakemake is injected by the script directive)
import logging

import matplotlib

matplotlib.use("Agg")

from rollnoise import datasets  # noqa: E402
from rollnoise.plots.modes import plot_mode_shapes  # noqa: E402

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True)
fig = plot_mode_shapes(datasets.read(snakemake.input.mesh),
                             datasets.read(snakemake.input.modes))
fig.savefig(snakemake.output[0], dpi=150)
