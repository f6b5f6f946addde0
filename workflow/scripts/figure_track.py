"""Rules figure_track (track mobility and decay rate), figure_roughness (contact filter and
roughness), figure_rail_radiation (rollnoise.plots.track)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from rollnoise import datasets  # noqa: E402
from rollnoise.plots import track as plots_track  # noqa: E402
from rollnoise.progress import script_logger  # noqa: E402

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
if sm.rule == "figure_track":
    track = datasets.read(sm.input.track)
    figures = {sm.output.mobility: plots_track.plot_track_mobility(track),
               sm.output.decay: plots_track.plot_decay_rate(track)}
elif sm.rule == "figure_rail_radiation":
    figures = {sm.output[0]: plots_track.plot_rail_radiation_efficiency(
        datasets.read(sm.input.rail_radiation))}
else:
    contact_filter = datasets.read(sm.input.contact_filter)
    figures = {sm.output.contact_filter: plots_track.plot_contact_filter(contact_filter),
               sm.output.roughness: plots_track.plot_roughness(datasets.read(sm.input.roughness),
                                                               contact_filter)}
for path, fig in figures.items():
    fig.savefig(path, dpi=150)
    plt.close(fig)
    log.info(f"wrote {path}")
