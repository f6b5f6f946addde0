"""Adapter: mesh.nc + modes.nc -> figure of representative mode shapes."""
# ruff: noqa: F821  (snakemake is injected by the script directive)
import matplotlib

matplotlib.use("Agg")

from rollnoise import datasets  # noqa: E402
from rollnoise.plots.modes import plot_mode_shapes  # noqa: E402
from rollnoise.progress import script_logger  # noqa: E402

log = script_logger(snakemake)
fig = plot_mode_shapes(datasets.read(snakemake.input.mesh),
                             datasets.read(snakemake.input.modes))
fig.savefig(snakemake.output[0], dpi=150)
log.info(f"wrote {snakemake.output[0]}")
