"""Rule figure_campbell: campbell.nc of every wheel -> its Campbell diagram, and Figs 2-4 of
the figure wheels (params.figure_wheels; rollnoise.plots.campbell)."""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from rollnoise import datasets  # noqa: E402
from rollnoise.plots import campbell as plots  # noqa: E402
from rollnoise.progress import script_logger  # noqa: E402

sm = snakemake  # noqa: F821
log = script_logger(sm)
campbell = dict(zip(sm.params.wheels, map(datasets.read, sm.input.campbell), strict=True))
shown = sm.params.figure_wheels
paper = {  # figure name -> (wheel, plot)
    "fig02_frequency_shift_gyroscopic": (shown["wheel"],
                                         plots.plot_frequency_shift_gyroscopic),
    "fig03_frequency_shift_stress_stiffening": (shown["wheel"],
                                                plots.plot_frequency_shift_stress_stiffening),
    "fig04_wheelset_modes_n0_n1": (shown["wheelset"], plots.plot_wheelset_modes_n0_n1),
}
for output in sm.output:
    stem = Path(output).stem
    if stem in paper:
        wheel, plot = paper[stem]
        fig = plot(campbell[wheel])
    else:
        wheel = stem.removeprefix("campbell_")
        fig = plots.plot_campbell_diagram(campbell[wheel], title=f"Campbell diagram: {wheel} "
                                          "(inertial frame, gyroscopic + centrifugal)")
    fig.savefig(output, dpi=150)
    plt.close(fig)
    log.info(f"wrote {output}")
