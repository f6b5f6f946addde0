"""Rule roughness: config roughness (+ CSV spectra) -> roughness.nc (rollnoise.roughness)."""

from rollnoise import datasets
from rollnoise.roughness import roughness_spectrum

sm = snakemake  # noqa: F821 (injected by Snakemake)
c = sm.params.config_slice
ds = roughness_spectrum(c["roughness"])
datasets.write(ds, sm.output[0], c, list(sm.input.spectra))
with open(sm.log[0], "w") as log:
    log.write(f"{ds.sizes['wavelength_band']} wavelength bands, spectrum "
              f"{ds.attrs['spectrum']}\n")
