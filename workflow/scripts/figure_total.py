"""Rule figure_total: total_swl.nc -> the per-wheel source spectra and the ΔLWA figure
(rollnoise.plots.total)."""
from rollnoise import datasets
from rollnoise.plots import total as plots_total
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
total = datasets.read(sm.input.total)
figures = {path: plots_total.plot_total_spectra(total, wheel)
           for path, wheel in zip(sm.output.spectra, sm.params.wheels, strict=True)}
figures[sm.output.difference] = plots_total.plot_total_difference_vs_speed(total)
for path, fig in figures.items():
    fig.savefig(path, dpi=150)
    log.info(f"wrote {path}")
