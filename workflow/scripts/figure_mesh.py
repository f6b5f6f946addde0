"""Rule figure_mesh: {wheel}/mesh.nc -> figures/mesh_{wheel}.png for every wheel."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from rollnoise import datasets  # noqa: E402
from rollnoise.plots.mesh import plot_mesh  # noqa: E402
from rollnoise.progress import script_logger  # noqa: E402

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
for wheel, mesh, output in zip(sm.params.wheels, sm.input.mesh, sm.output, strict=True):
    fig = plot_mesh(datasets.read(mesh))
    fig.savefig(output, dpi=150)
    plt.close(fig)
    log.info(f"{wheel}: wrote {output}")
