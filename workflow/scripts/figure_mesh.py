"""Rule figure_mesh: {wheel}/mesh.nc -> figures/mesh_{wheel}.png."""

from rollnoise import datasets
from rollnoise.plots.mesh import plot_mesh
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
fig = plot_mesh(datasets.read(sm.input.mesh))
fig.savefig(sm.output[0], dpi=150)
log.info(f"wrote {sm.output[0]}")
