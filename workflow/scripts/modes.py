"""Adapter: mesh.nc + matrices.nc -> modes.nc (rollnoise.modes.modal_basis)."""
# ruff: noqa: F821  (snakemake is injected by the script directive)
import time

from rollnoise import datasets, modes
from rollnoise.progress import script_logger

log = script_logger(snakemake)
start = time.perf_counter()
mesh = datasets.read(snakemake.input.mesh)
mats = datasets.read(snakemake.input.matrices)
params = snakemake.params.config_slice
basis = modes.modal_basis(mesh, mats, harmonics=range(params["harmonics"]["max"] + 1),
                          fmax=params["modes"]["fmax_hz"], workers=snakemake.threads)
datasets.write(basis, snakemake.output[0], params,
               [snakemake.input.mesh, snakemake.input.matrices])
log.info("%s: %d harmonics x %d modes, %.2f s", mesh.attrs.get("name"), basis.sizes["n"],
             basis.sizes["mode"], time.perf_counter() - start)
