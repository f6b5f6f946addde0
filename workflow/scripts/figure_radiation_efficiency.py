"""Rule figure_radiation_efficiency: radiation.nc -> σ_r,n and σ_z,n figure (n = 0..6)."""
import matplotlib

matplotlib.use("Agg")
from rollnoise import datasets  # noqa: E402
from rollnoise.plots.radiation import plot_radiation_efficiency  # noqa: E402
from rollnoise.progress import script_logger  # noqa: E402

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
ds = datasets.read(sm.input.radiation)
ds.attrs.setdefault("wheel", sm.wildcards.wheel)
fig = plot_radiation_efficiency(ds)
fig.savefig(sm.output[0], dpi=150)
log.info(f"wrote {sm.output[0]}")
