"""Adapter of rule mobility: modes.nc -> mobility/{speed}.nc (rollnoise.mobility)."""
from rollnoise import datasets, mobility
from rollnoise.progress import script_logger, timed

sm = snakemake  # noqa: F821
params = sm.params.config_slice
log = script_logger(sm)
with timed(log, f"{len(params['study']['models'])} models"):
    modes = datasets.read(sm.input.modes, drop=["boundary_shape"])  # radiation only
    rigid, inputs = params["wheelset_rigid_body"], [sm.input.modes]
    if rigid is not None:  # null mass/roll inertia: from the wheelset mesh (rule rigid_body)
        body = datasets.read(sm.input.rigid_body) if hasattr(sm.input, "rigid_body") else None
        rigid = mobility.rigid_body_terms(rigid, body)
        inputs += [sm.input.rigid_body] if body is not None else []
    ds = mobility.wheel_mobility(modes, float(sm.wildcards.speed),
                                 models=params["study"]["models"], damping=params["damping"],
                                 rigid_body=rigid)
    datasets.write(ds, sm.output[0], params, inputs)
