"""Rules figure_swl (the sound-power figures) and figure_responses (Fig. 11 and the contact
forces) (rollnoise.plots.swl)."""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from rollnoise import datasets
from rollnoise.plots import swl as plots_swl
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
if sm.rule == "figure_swl":
    study = datasets.read(sm.input.swl)
    plot = {
        "fig06_swl_spectra": plots_swl.plot_swl_spectra,
        "fig07_swl_difference_bands": plots_swl.plot_swl_difference_bands,
        "fig08_overall_difference_vs_speed": plots_swl.plot_overall_difference_vs_speed,
        "fig09_wheel_vs_wheelset": plots_swl.plot_wheel_vs_wheelset,
        "fig10_wheel_vs_wheelset_overall": plots_swl.plot_wheel_vs_wheelset_overall,
        "fig12_frames_overall": plots_swl.plot_frames_overall,
        "swl_per_harmonic_350": plots_swl.plot_swl_per_harmonic,
    }
    figures = {path: plot[Path(path).stem](study) for path in sm.output}
else:
    responses = {float(r.attrs["speed_kmh"]): r for r in map(datasets.read, sm.input.frames)}
    figures = {sm.output.frames: plots_swl.plot_frames_velocity(responses),
               sm.output.contact: plots_swl.plot_contact_forces(datasets.read(sm.input.contact[0]))}
for path, fig in figures.items():
    fig.savefig(path, dpi=150)
    plt.close(fig)
    log.info(f"wrote {path}")
