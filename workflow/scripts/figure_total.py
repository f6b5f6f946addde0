"""Rules figure_total_spectra, figure_total_difference: total_swl.nc -> figures
(rollnoise.plots.total)."""
from rollnoise import datasets
from rollnoise.plots import total as plots_total
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
total = datasets.read(sm.input.total)
if sm.rule == "figure_total_spectra":
    fig = plots_total.plot_total_spectra(total, sm.wildcards.wheel)
else:
    fig = plots_total.plot_total_difference_vs_speed(total)
fig.savefig(sm.output[0], dpi=150)
log.info(f"wrote {sm.output[0]}")
