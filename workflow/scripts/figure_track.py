"""Rules figure_track_mobility, figure_track_decay, figure_contact_filter, figure_roughness,
figure_rail_radiation (rollnoise.plots.track)."""

from rollnoise import datasets
from rollnoise.plots import track as plots_track
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
if sm.rule == "figure_track_mobility":
    fig = plots_track.plot_track_mobility(datasets.read(sm.input.track))
elif sm.rule == "figure_track_decay":
    fig = plots_track.plot_decay_rate(datasets.read(sm.input.track))
elif sm.rule == "figure_rail_radiation":
    fig = plots_track.plot_rail_radiation_efficiency(datasets.read(sm.input.rail_radiation))
elif sm.rule == "figure_contact_filter":
    fig = plots_track.plot_contact_filter(datasets.read(sm.input.contact_filter))
else:
    fig = plots_track.plot_roughness(datasets.read(sm.input.roughness),
                                     datasets.read(sm.input.contact_filter))
fig.savefig(sm.output[0], dpi=150)
log.info(f"wrote {sm.output[0]}")
