"""Rule mesh: wheel profile file -> {wheel}/mesh.nc (thin adapter around rollnoise.mesh)."""

import time

from rollnoise import datasets
from rollnoise.geometry import load_profile
from rollnoise.mesh import build_mesh
from rollnoise.progress import script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
start = time.perf_counter()
profile = load_profile(sm.input.profile)
mesh = build_mesh(profile, max_size=sm.params.config_slice["mesh"]["max_size"])
datasets.write(mesh, sm.output[0], sm.params.config_slice, [sm.input.profile])
log.info(f"{profile.name}: {mesh.sizes['node']} nodes, {mesh.sizes['element']} "
         f"{mesh.attrs['element_type']} elements, longest edge "
         f"{mesh.attrs['max_edge_length']:.4g} m (bound {mesh.attrs['max_size']:g} m), "
         f"{time.perf_counter() - start:.2f} s")
