"""Rule table_track: config track -> tables/table01_track_parameters.csv (paper Table 1)."""

from rollnoise.progress import script_logger
from rollnoise.track import track_parameter_table

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
table = track_parameter_table(sm.params.config_slice["track"])
table.to_csv(sm.output[0], index=False)
log.info(f"{len(table)} rows")
