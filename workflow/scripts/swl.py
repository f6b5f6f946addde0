"""Rule swl: response/{speed}.nc of a wheel + radiation -> {wheel}/swl.nc (rollnoise.soundpower)."""
from rollnoise import datasets, radiation, soundpower
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
params = sm.params.config_slice
responses = [datasets.read(p) for p in sm.input.responses]
if params["radiation"].get("table"):
    rad = radiation.read_efficiency_table(sm.input.radiation)
else:
    rad = datasets.read(sm.input.radiation)
ds = soundpower.swl_dataset(responses, rad, params["radiation"], params["frequency"],
                            wheel=sm.wildcards.wheel)
datasets.write(ds, sm.output[0], params, [*sm.input.responses, sm.input.radiation])
log.info("overall levels:\n" + ds["lwa"].to_dataframe().to_string())
