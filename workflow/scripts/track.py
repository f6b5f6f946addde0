"""Rule track: config track/contact/material/frequency -> track.nc (adapter of rollnoise.track
and the decay rates of rollnoise.rail)."""

import time

import numpy as np

from rollnoise import datasets, rail
from rollnoise.bands import frequency_grid
from rollnoise.progress import script_logger
from rollnoise.track import track_dataset

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
start = time.perf_counter()
c = sm.params.config_slice
freq = c["frequency"]
f = frequency_grid(freq["min_hz"], freq["max_hz"], freq["step_hz"])
plot_f = np.geomspace(freq["min_hz"], freq["max_hz"], 800)
ds = track_dataset(f, c["track"], c["contact"], c["material"], plot_f)
ds = ds.merge(rail.decay_rate_dataset(c["track"]), combine_attrs="override")
datasets.write(ds, sm.output[0], c, [])
log.info(f"{f.size} frequencies; Hertz a = {float(ds.semi_axis_rolling) * 1e3:.4f} mm, "
         f"b = {float(ds.semi_axis_lateral) * 1e3:.4f} mm, delta = "
         f"{float(ds.approach) * 1e6:.3f} um, k_H = "
         f"{float(ds.contact_stiffness_vertical):.4g} N/m; {time.perf_counter() - start:.2f} s")
