"""Adapter: mesh.nc -> matrices.nc (rollnoise.fe.assemble)."""
# ruff: noqa: F821  (snakemake is injected by the script directive)
import logging
import time

from rollnoise import datasets, fe

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True)
logging.captureWarnings(True)
start = time.perf_counter()
mesh = datasets.read(snakemake.input.mesh)
material = fe.Material.from_config(snakemake.params.config_slice["material"])
mats = fe.assemble(mesh, material)
datasets.write(mats, snakemake.output[0], snakemake.params.config_slice, [snakemake.input.mesh])
logging.info("%s: %d dofs, %d nonzeros, %.2f s", mesh.attrs.get("name"), mats.attrs["n_dof"],
             mats.sizes["nnz"], time.perf_counter() - start)
