"""Adapter of rule mobility: modes.nc -> mobility/{speed}.nc (rollnoise.mobility)."""
from rollnoise import datasets, mobility
from rollnoise.progress import job_logger, timed

sm = snakemake  # noqa: F821
params = sm.params.config_slice
log = job_logger(sm.log[0], f"mobility {sm.wildcards.wheel} {sm.wildcards.speed} km/h")
with timed(log, f"{len(params['study']['models'])} models"):
    modes = datasets.read(sm.input.modes, drop=["boundary_shape"])  # radiation only
    ds = mobility.wheel_mobility(modes, float(sm.wildcards.speed),
                                 models=params["study"]["models"], damping=params["damping"],
                                 rigid_body=params["wheelset_rigid_body"])
    datasets.write(ds, sm.output[0], params, [sm.input.modes])
