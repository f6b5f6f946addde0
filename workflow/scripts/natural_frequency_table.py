"""Rule natural_frequency_table: modes.nc of every wheel -> natural-frequency tables (CSV)."""
# ruff: noqa: F821  (snakemake is injected by the script directive)
from rollnoise import datasets, modes
from rollnoise.progress import script_logger

sm = snakemake
log = script_logger(sm)
for wheel, path, output in zip(sm.params.wheels, sm.input.modes, sm.output, strict=True):
    table = modes.frequency_table(datasets.read(path))
    table.to_csv(output, index=False, float_format="%.3f")
    log.info("%s: %d modes below fmax", wheel, len(table))
