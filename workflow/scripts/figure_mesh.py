"""Rule figure_mesh: {wheel}/mesh.nc -> figures/mesh_{wheel}.png."""

from rollnoise import datasets
from rollnoise.plots.mesh import plot_mesh

sm = snakemake  # noqa: F821 (injected by Snakemake)
fig = plot_mesh(datasets.read(sm.input.mesh))
fig.savefig(sm.output[0], dpi=150)
with open(sm.log[0], "w") as log:
    log.write(f"wrote {sm.output[0]}\n")
