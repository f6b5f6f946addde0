"""Rule figure_radiation_efficiency: radiation.nc of every wheel with its own BEM -> σ_r,n and
σ_z,n figure (n = 0..6) each."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from rollnoise import datasets  # noqa: E402
from rollnoise.plots.radiation import plot_radiation_efficiency  # noqa: E402
from rollnoise.progress import script_logger  # noqa: E402

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
for wheel, path, output in zip(sm.params.wheels, sm.input.radiation, sm.output, strict=True):
    ds = datasets.read(path)
    ds.attrs.setdefault("wheel", wheel)
    fig = plot_radiation_efficiency(ds)
    fig.savefig(output, dpi=150)
    plt.close(fig)
    log.info(f"{wheel}: wrote {output}")
