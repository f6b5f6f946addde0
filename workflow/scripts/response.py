"""Rule response: modes + contact filter + roughness -> {wheel}/response/{speed}.nc for each
wheel of the job (params.wheels: every study wheel at one speed, or a variant's one wheel); the
wheel models of the speed evaluated here, as the mobility rule would
(rollnoise.mobility.wheel_mobility)."""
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
log = script_logger(sm)
speed = float(sm.wildcards.speed)
start = time.perf_counter()
roughness = datasets.read(sm.input.roughness)
contact_filter = datasets.read(sm.input.contact_filter)
shared_read = time.perf_counter() - start
bodies = {}  # rigid_body.nc by path
log.info(f"{speed:g} km/h: {len(sm.params.wheels)} wheels; start-up {startup:.2f} s CPU, "
         f"roughness and contact filter read in {shared_read:.2f} s")
for wheel, output in zip(sm.params.wheels, sm.output, strict=True):
    params, files = sm.params.config_slices[wheel], sm.params.files[wheel]
    start = time.perf_counter()
    modes = datasets.read(files["modes"], drop=["boundary_shape"])  # radiation only
    rigid, inputs = params["wheelset_rigid_body"], [files["modes"]]
    if rigid is not None:  # null mass/roll inertia: from the wheelset mesh (rule rigid_body)
        body = None
        if files["rigid_body"]:  # one file for the study's hub-clamped wheels: read once
            if files["rigid_body"] not in bodies:
                bodies[files["rigid_body"]] = datasets.read(files["rigid_body"])
            body = bodies[files["rigid_body"]]
        rigid = mobility.rigid_body_terms(rigid, body)
        inputs += [files["rigid_body"]] if body is not None else []
    loaded = time.perf_counter()
    mob = mobility.wheel_mobility(modes, speed, models=params["study"]["models"],
                                  damping=params["damping"], rigid_body=rigid)
    modelled = time.perf_counter()
    ds = interaction.wheel_response(mob, modes, roughness, contact_filter, params, speed)
    ds.attrs["wheel"] = wheel
    ds.attrs.update({k: mob.attrs[k] for k in ("rigid_body_source", "rigid_body_mass",
                                               "rigid_body_roll_inertia")})
    computed = time.perf_counter()
    inputs += [sm.input.contact_filter, sm.input.roughness]
    datasets.write(ds, output, params, inputs)
    log.info(
        f"{wheel} {speed:g} km/h: {ds.sizes['model']} models, {mob.sizes['n']} harmonics, "
        f"{mob.sizes['pole']} poles; frequency rule {ds.attrs['frequency_rule']}, "
        f"{ds.attrs['frequency_nodes']} nodes; read {loaded - start:.2f} s, "
        f"mobility {modelled - loaded:.2f} s, response {computed - modelled:.2f} s, "
        f"written {time.perf_counter() - computed:.2f} s")
