"""Rule roughness: config roughness (+ CSV spectra) -> roughness.nc (rollnoise.roughness)."""

from rollnoise import datasets
from rollnoise.progress import script_logger
from rollnoise.roughness import roughness_spectrum

sm = snakemake  # noqa: F821 (injected by Snakemake)
log = script_logger(sm)
c = sm.params.config_slice
ds = roughness_spectrum(c["roughness"])
datasets.write(ds, sm.output[0], c, list(sm.input.spectra))
log.info(f"{ds.sizes['wavelength_band']} wavelength bands, spectrum {ds.attrs['spectrum']}")
