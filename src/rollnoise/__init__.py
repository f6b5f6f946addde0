"""rollnoise: rolling noise of rotating railway wheels and wheelsets.

The library holds all physics and numerics; the Snakemake workflow (``Snakefile``,
``workflow/``) only adapts it to files. Every stage returns a labelled
:class:`xarray.Dataset` that :mod:`rollnoise.datasets` writes as self-describing NetCDF.
"""

__version__ = "0.1.0"
