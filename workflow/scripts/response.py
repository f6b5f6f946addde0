"""Rule response: modes + contact filter + roughness -> response/{speed}.nc (the wheel models
of the speed evaluated here, as the mobility rule would: rollnoise.mobility.wheel_mobility)."""
# ruff: noqa: E402, F821  (BLAS threads fixed before numpy loads; snakemake is injected)
import os

# one BLAS thread per job (two jobs share the two cores); Snakemake exports
# OPENBLAS_NUM_THREADS = threads (1), so the values are set, not defaulted
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["OMP_NUM_THREADS"] = "1"
import time

from rollnoise import datasets, interaction, mobility
from rollnoise.progress import cpu_seconds, script_logger

startup = cpu_seconds()  # interpreter, Snakemake's preamble and the imports above
sm = snakemake
start = time.perf_counter()
params = sm.params.config_slice
speed = float(sm.wildcards.speed)
modes = datasets.read(sm.input.modes, drop=["boundary_shape"])  # radiation only
rigid, inputs = params["wheelset_rigid_body"], [sm.input.modes]
if rigid is not None:  # null mass/roll inertia: from the wheelset mesh (rule rigid_body)
    body = datasets.read(sm.input.rigid_body) if hasattr(sm.input, "rigid_body") else None
    rigid = mobility.rigid_body_terms(rigid, body)
    inputs += [sm.input.rigid_body] if body is not None else []
loaded = time.perf_counter()
mob = mobility.wheel_mobility(modes, speed, models=params["study"]["models"],
                              damping=params["damping"], rigid_body=rigid)
modelled = time.perf_counter()
ds = interaction.wheel_response(mob, modes, datasets.read(sm.input.roughness),
                                datasets.read(sm.input.contact_filter), params, speed)
ds.attrs["wheel"] = sm.wildcards.wheel
ds.attrs.update({k: mob.attrs[k] for k in ("rigid_body_source", "rigid_body_mass",
                                           "rigid_body_roll_inertia")})
computed = time.perf_counter()
inputs += [sm.input.contact_filter, sm.input.roughness]
datasets.write(ds, sm.output[0], params, inputs)
script_logger(sm).info(
    f"{sm.wildcards.wheel} {speed:g} km/h: {ds.sizes['model']} models, "
    f"{mob.sizes['n']} harmonics, {mob.sizes['pole']} poles; frequency rule "
    f"{ds.attrs['frequency_rule']}, {ds.attrs['frequency_nodes']} nodes; "
    f"start-up {startup:.2f} s CPU; read {loaded - start:.2f} s, "
    f"mobility {modelled - loaded:.2f} s, response {computed - modelled:.2f} s, "
    f"written {time.perf_counter() - computed:.2f} s")
