"""Rule contact_filter: config contact/material -> contact_filter.nc (rollnoise.contact)."""

import time

from rollnoise import datasets
from rollnoise.contact import contact_filter

sm = snakemake  # noqa: F821 (injected by Snakemake)
start = time.perf_counter()
c = sm.params.config_slice
ds = contact_filter(c["contact"], c["material"], sm.params.wavelength_range)
datasets.write(ds, sm.output[0], {**c, "wavelength_range": dict(sm.params.wavelength_range)}, [])
with open(sm.log[0], "w") as log:
    log.write(f"{ds.sizes['wavelength_band']} wavelength bands, method {ds.attrs['method']}, "
              f"{ds.attrs['lateral_correlation']}; {time.perf_counter() - start:.2f} s\n")
