"""Rule results_rotation: campbell.nc of every wheel -> results/reports/results_rotation.md
(rollnoise.reports.rotation).

Snakemake adapter or command line:
    python workflow/scripts/results_rotation.py OUT.md WHEEL=PATH/campbell.nc ...
"""
import sys

from rollnoise.progress import script_logger
from rollnoise.reports.rotation import rotation_markdown

if __name__ == "__main__" and "snakemake" not in globals():
    out, *pairs = sys.argv[1:]
    text = rotation_markdown(dict(p.split("=", 1) for p in pairs))
else:
    sm = snakemake  # noqa: F821
    out = sm.output[0]
    text = rotation_markdown(dict(zip(sm.params.wheels, sm.input.campbell, strict=True)))
with open(out, "w") as fh:
    fh.write(text)
if "snakemake" in globals():
    script_logger(sm).info(f"wrote {out}")
