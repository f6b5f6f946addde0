"""Rule contact_filter: config contact/material + roughness.nc -> contact_filter.nc
(rollnoise.contact_filter)."""

import time

from rollnoise import datasets
from rollnoise.contact_filter import contact_filter_dataset
from rollnoise.progress import peak_memory_mb, script_logger

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
start = time.perf_counter()
c = sm.params.config_slice


def progress(message):
    log.info(f"{time.perf_counter() - start:7.2f} s  {message}")


seconds = {}
ds = contact_filter_dataset(c["contact"], c["material"], datasets.read(sm.input.roughness),
                            progress=progress, timings=seconds, workers=sm.threads)
inputs = [sm.input.roughness, *([sm.input.table] if "table" in sm.input.keys() else [])]
datasets.write(ds, sm.output[0], c, inputs)
log.info(f"{ds.sizes['wavelength_band']} wavelength bands, method {ds.attrs['method']}; "
         f"linear filters {seconds['linear']:.2f} s, 2-D DPRS "
         f"{seconds['dprs_2d']:.2f} s on {sm.threads} processes (Newton iterations per grid "
         f"{ds.attrs['dprs2d_newton_iterations']}, springs {ds.attrs['dprs2d_springs']}, "
         f"mean share of nominal springs in contact {ds.attrs['dprs2d_contact_fraction']}); "
         f"total {time.perf_counter() - start:.2f} s, peak memory {peak_memory_mb():.0f} MB")
