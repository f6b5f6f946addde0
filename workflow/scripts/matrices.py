"""Adapter: mesh.nc -> matrices.nc (rollnoise.fe.assemble)."""
# ruff: noqa: F821  (snakemake is injected by the script directive)
import time

from rollnoise import datasets, fe
from rollnoise.progress import script_logger

log = script_logger(snakemake)
start = time.perf_counter()
mesh = datasets.read(snakemake.input.mesh)
material = fe.Material.from_config(snakemake.params.config_slice["material"])
mats = fe.assemble(mesh, material)
datasets.write(mats, snakemake.output[0], snakemake.params.config_slice, [snakemake.input.mesh])
log.info("%s: %d dofs, %d nonzeros, %.2f s", mesh.attrs.get("name"), mats.attrs["n_dof"],
             mats.sizes["nnz"], time.perf_counter() - start)
