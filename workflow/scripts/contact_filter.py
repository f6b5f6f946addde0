"""Rule contact_filter: config contact/material + roughness.nc -> contact_filter.nc
(rollnoise.contact_filter)."""

import resource
import time

from rollnoise import datasets
from rollnoise.contact_filter import contact_filter_dataset

sm = snakemake  # noqa: F821 (injected by Snakemake)
start = time.perf_counter()
c = sm.params.config_slice
with open(sm.log[0], "w") as log:
    def progress(message):
        log.write(f"{time.perf_counter() - start:7.2f} s  {message}\n")
        log.flush()

    seconds = {}
    ds = contact_filter_dataset(c["contact"], c["material"], datasets.read(sm.input.roughness),
                                progress=progress, timings=seconds)
    inputs = [sm.input.roughness, *([sm.input.table] if "table" in sm.input.keys() else [])]
    datasets.write(ds, sm.output[0], c, inputs)
    log.write(f"{ds.sizes['wavelength_band']} wavelength bands, method {ds.attrs['method']}; "
              f"linear filters {seconds['linear']:.2f} s, 2-D DPRS "
              f"{seconds['dprs_2d']:.2f} s (Newton iterations per grid "
              f"{ds.attrs['dprs2d_newton_iterations']}, springs {ds.attrs['dprs2d_springs']}, "
              f"mean share of nominal springs in contact {ds.attrs['dprs2d_contact_fraction']}); "
              f"total {time.perf_counter() - start:.2f} s, peak memory "
              f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB\n")
