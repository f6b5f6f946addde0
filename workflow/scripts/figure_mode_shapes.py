"""Rule figure_mode_shapes: mesh.nc + modes.nc of every wheel -> figures of representative
mode shapes (rollnoise.plots.modes)."""
# ruff: noqa: F821  (snakemake is injected by the script directive)
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from rollnoise import datasets  # noqa: E402
from rollnoise.plots.modes import plot_mode_shapes  # noqa: E402
from rollnoise.progress import script_logger  # noqa: E402

sm = snakemake
log = script_logger(sm)
for wheel, mesh, modes, output in zip(sm.params.wheels, sm.input.mesh, sm.input.modes,
                                      sm.output, strict=True):
    fig = plot_mode_shapes(datasets.read(mesh), datasets.read(modes))
    fig.savefig(output, dpi=150)
    plt.close(fig)
    log.info(f"{wheel}: wrote {output}")
