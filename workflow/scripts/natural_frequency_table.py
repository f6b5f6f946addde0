"""Adapter: modes.nc -> natural-frequency table (CSV)."""
# ruff: noqa: F821  (snakemake is injected by the script directive)
from rollnoise import datasets, modes
from rollnoise.progress import script_logger

log = script_logger(snakemake)
table = modes.frequency_table(datasets.read(snakemake.input.modes))
table.to_csv(snakemake.output[0], index=False, float_format="%.3f")
log.info("%d modes below fmax", len(table))
