"""Rule total_swl: every wheel's swl.nc and response datasets + rail_radiation.nc ->
total_swl.nc (wheel, rail and sleeper sound power and their total; rollnoise.total)."""
from rollnoise import datasets, total
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
params = sm.params.config_slice
wheels = list(sm.params.wheels)
swls = {w: datasets.read(p) for w, p in zip(wheels, sm.input.swl, strict=True)}
per_wheel = len(sm.input.responses) // len(wheels)       # the same speeds for every wheel
responses = {w: [datasets.read(p) for p in sm.input.responses[i * per_wheel:(i + 1) * per_wheel]]
             for i, w in enumerate(wheels)}
ds = total.total_swl_dataset(swls, responses, datasets.read(sm.input.rail_radiation),
                             params["track"], params["radiation"])
datasets.write(ds, sm.output[0], params,
               [*sm.input.swl, *sm.input.responses, sm.input.rail_radiation])
log.info("LWA per source (dB(A)):\n" + ds["lwa"].to_dataframe().to_string())
