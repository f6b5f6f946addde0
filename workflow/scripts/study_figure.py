"""Rule study_figure: comparison.csv and bands.csv -> comparison.png (rollnoise.plots.studies)."""

import pandas as pd

from rollnoise.plots.studies import plot_study
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
fig = plot_study(pd.read_csv(sm.input.table), pd.read_csv(sm.input.bands),
                 f"parameter study {sm.wildcards.study}")
fig.savefig(sm.output[0], dpi=150)
log.info(f"wrote {sm.output[0]}")
