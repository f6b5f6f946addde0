"""Rule radiation: mesh.nc + modes.nc -> radiation.nc (thin adapter around rollnoise.radiation)."""
# ruff: noqa: E402, F821  (BLAS threads are fixed before numpy loads; snakemake is injected)
import os

# The job's threads are used as worker processes (frequency chunks), each with one BLAS thread.
# Snakemake exports OPENBLAS_NUM_THREADS = threads, so override it (setdefault would not).
for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "GOTO_NUM_THREADS"):
    os.environ[var] = "1"
import time

from rollnoise import datasets, radiation
from rollnoise.progress import script_logger

sm = snakemake
log = script_logger(sm)
start = time.perf_counter()
params = sm.params.config_slice
rad = params["radiation"]
mesh = datasets.read(sm.input.mesh)
modes = datasets.read(sm.input.modes)
# one-third-octave centres of the analysis range (10 Hz-10 kHz in the default study)
centres = radiation.third_octave_centres(params["frequency"]["min_hz"],
                                         params["frequency"]["max_hz"])
ds = radiation.wheel_radiation(
    mesh, modes, centres, n_max=params["harmonics"]["max"],
    rho0=rad.get("air_density", radiation.AIR_DENSITY),
    c0=rad.get("sound_speed", radiation.SOUND_SPEED),
    elements_per_wavelength=rad.get("elements_per_wavelength", 6),
    workers=sm.threads, log=log.info)
ds.attrs["wheel"] = sm.wildcards.wheel
datasets.write(ds, sm.output[0], params, [sm.input.mesh, sm.input.modes])
log.info(f"{sm.wildcards.wheel}: {ds.sizes['n']} harmonics x {ds.sizes['frequency']} "
         f"frequencies x {ds.sizes['mode']} modes, {time.perf_counter() - start:.1f} s on "
         f"{sm.threads} processes")
