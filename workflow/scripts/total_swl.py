"""Rule total_swl: every wheel's swl.nc (its sound power and the responses' rail and sleeper
velocities) + rail_radiation.nc -> total_swl.nc (wheel, rail and sleeper sound power and their
total; rollnoise.total)."""
from rollnoise import datasets, total
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
params = sm.params.config_slice
wheels = list(sm.params.wheels)
swls = {w: datasets.read(p) for w, p in zip(wheels, sm.input.swl, strict=True)}
ds = total.total_swl_dataset(swls, datasets.read(sm.input.rail_radiation), params["track"],
                             params["radiation"])
datasets.write(ds, sm.output[0], params, [*sm.input.swl, sm.input.rail_radiation])
log.info("LWA per source (dB(A)):\n" + ds["lwa"].to_dataframe().to_string())
