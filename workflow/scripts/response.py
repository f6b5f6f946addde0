"""Rule response: mobility + modes + track + contact filter + roughness -> response/{speed}.nc."""
# ruff: noqa: E402, F821  (BLAS threads fixed before numpy loads; snakemake is injected)
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
import time

import numpy as np

from rollnoise import bands, contact, datasets, interaction, track

sm = snakemake
start = time.perf_counter()
params = sm.params.config_slice
speed = float(sm.wildcards.speed)
mob = datasets.read(sm.input.mobility)
modes = datasets.read(sm.input.modes, drop=["boundary_shape"])  # radiation only
trk = datasets.read(sm.input.track)
grid = bands.frequency_grid(**{k: params["frequency"][k] for k in ("min_hz", "max_hz", "step_hz")})
if trk.sizes["frequency"] != grid.size or not np.allclose(trk["frequency"].values, grid):
    raise ValueError(f"{sm.input.track}: frequency grid differs from config 'frequency'; "
                     "rerun the track rule")
density = interaction.roughness_density(grid, speed, datasets.read(sm.input.roughness),
                                        datasets.read(sm.input.contact_filter))
ds = interaction.response_bands(
    mob, modes, grid, track.rail_mobility_matrix(trk),
    contact.contact_mobility_from_dataset(trk, speed), density,
    keep_modal=params["radiation"]["model"] == "modal")
ds.attrs["wheel"] = sm.wildcards.wheel
inputs = [sm.input.mobility, sm.input.modes, sm.input.track, sm.input.contact_filter,
          sm.input.roughness]
datasets.write(ds, sm.output[0], params, inputs)
with open(sm.log[0], "w") as log:
    log.write(f"{sm.wildcards.wheel} {speed:g} km/h: {ds.sizes['model']} models, "
              f"{mob.sizes['n']} harmonics, {mob.sizes['pole']} poles, {grid.size} frequencies, "
              f"{time.perf_counter() - start:.1f} s\n")
