"""Rule response: mobility + modes + contact filter + roughness -> response/{speed}.nc."""
# ruff: noqa: E402, F821  (BLAS threads fixed before numpy loads; snakemake is injected)
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
import time

from rollnoise import datasets, interaction

sm = snakemake
start = time.perf_counter()
params = sm.params.config_slice
speed = float(sm.wildcards.speed)
mob = datasets.read(sm.input.mobility)
modes = datasets.read(sm.input.modes, drop=["boundary_shape"])  # radiation only
loaded = time.perf_counter()
ds = interaction.wheel_response(mob, modes, datasets.read(sm.input.roughness),
                                datasets.read(sm.input.contact_filter), params, speed)
ds.attrs["wheel"] = sm.wildcards.wheel
computed = time.perf_counter()
inputs = [sm.input.mobility, sm.input.modes, sm.input.contact_filter, sm.input.roughness]
datasets.write(ds, sm.output[0], params, inputs)
with open(sm.log[0], "w") as log:
    log.write(f"{sm.wildcards.wheel} {speed:g} km/h: {ds.sizes['model']} models, "
              f"{mob.sizes['n']} harmonics, {mob.sizes['pole']} poles; frequency rule "
              f"{ds.attrs['frequency_rule']}, {ds.attrs['frequency_nodes']} nodes; "
              f"read {loaded - start:.2f} s, computed {computed - loaded:.2f} s, "
              f"written {time.perf_counter() - computed:.2f} s\n")
