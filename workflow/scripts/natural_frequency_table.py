"""Adapter: modes.nc -> natural-frequency table (CSV)."""
# ruff: noqa: F821  (snakemake is injected by the script directive)
import logging

from rollnoise import datasets, modes

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True)
table = modes.frequency_table(datasets.read(snakemake.input.modes))
table.to_csv(snakemake.output[0], index=False, float_format="%.3f")
logging.info("%d modes below fmax", len(table))
