"""Rules figure_total_spectra, figure_total_difference: total_swl.nc -> figures
(rollnoise.plots_total)."""
from rollnoise import datasets, plots_total

sm = snakemake  # noqa: F821 (injected by Snakemake)
total = datasets.read(sm.input.total)
if sm.rule == "figure_total_spectra":
    fig = plots_total.plot_total_spectra(total, sm.wildcards.wheel)
else:
    fig = plots_total.plot_total_difference_vs_speed(total)
fig.savefig(sm.output[0], dpi=150)
with open(sm.log[0], "w") as log:
    log.write(f"wrote {sm.output[0]}\n")
