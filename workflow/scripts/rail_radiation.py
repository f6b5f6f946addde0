"""Rule rail_radiation: rail profile -> rail_radiation.nc (thin adapter around
rollnoise.rail_radiation)."""
# ruff: noqa: E402, F821  (BLAS threads are fixed before numpy loads; snakemake is injected)
import os

# The job's threads are used as worker processes (frequency chunks), each with one BLAS thread.
# Snakemake exports OPENBLAS_NUM_THREADS = threads, so override it (setdefault would not).
for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "GOTO_NUM_THREADS"):
    os.environ[var] = "1"

from rollnoise import datasets, quadrature, rail_radiation
from rollnoise.progress import script_logger
from rollnoise.radiation import AIR_DENSITY, SOUND_SPEED

sm = snakemake
log = script_logger(sm)
params = sm.params.config_slice
air = params["radiation"]
# the one-third-octave bands of the response stage's analysis range
_, bands = quadrature.analysis_range(params["frequency"])
ds = rail_radiation.rail_radiation_dataset(
    params["rail_radiation"], bands["centre"], band_nominal=bands["nominal"],
    rho0=air.get("air_density", AIR_DENSITY), c0=air.get("sound_speed", SOUND_SPEED),
    workers=sm.threads, log=log.info)
datasets.write(ds, sm.output[0], params, [sm.input.profile])
