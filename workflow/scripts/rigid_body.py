"""Adapter of rule rigid_body: {wheel}/mesh.nc -> {wheel}/rigid_body.nc (rollnoise.fe)."""
from rollnoise import datasets, fe
from rollnoise.progress import script_logger, timed

sm = snakemake  # noqa: F821
params = sm.params.config_slice
log = script_logger(sm)
with timed(log, "mass and inertia"):
    mesh = datasets.read(sm.input.mesh)
    ds = fe.rigid_body_dataset(mesh, params["material"]["density"], source=str(sm.input.mesh))
    log.info(f"mass {float(ds['mass']):.6g} kg, roll inertia {float(ds['roll_inertia']):.6g} "
             f"kg m^2 about the centre of mass (z = {float(ds['centre_z']):.3g} m)")
    datasets.write(ds, sm.output[0], params, [sm.input.mesh])
