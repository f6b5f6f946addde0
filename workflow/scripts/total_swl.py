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
speeds = ds["speed_kmh"].values
shown = ds["lwa"].sel(speed_kmh=sorted({speeds[0], speeds[len(speeds) // 2], speeds[-1]}))
log.info(f"LWA per source (dB(A)) at the lowest, middle and highest of {len(speeds)} speeds "
         f"(all in {sm.output[0]}):\n"
         + shown.to_series().unstack("source").round(1).to_string())
