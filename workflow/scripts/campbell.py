"""Adapter of rule campbell: modes.nc -> campbell.nc (rollnoise.rotation.campbell)."""
from rollnoise import datasets, rotation
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821
log = script_logger(sm)
params = sm.params.config_slice
options = params.get("campbell", {})
modes = datasets.read(sm.input.modes, drop=["boundary_shape"])  # radiation only
ds = rotation.campbell(
    modes,
    speeds_kmh=params["study"]["campbell_speeds_kmh"],
    critical_max_speed_kmh=options.get("critical_max_speed_kmh", 4000.0),
    critical_step_kmh=options.get("critical_step_kmh", 10.0),
)
log.info("lowest critical speed: %s", rotation.critical_speed_summary(ds))
datasets.write(ds, sm.output[0], params, [sm.input.modes])
