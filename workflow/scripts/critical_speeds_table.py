"""Adapter of rule critical_speeds_table: campbell.nc of every wheel -> critical_speeds.csv."""
from pathlib import Path

import pandas as pd

from rollnoise import datasets, rotation
from rollnoise.progress import script_logger
from rollnoise.reports.rotation import PAPER

sm = snakemake  # noqa: F821
log = script_logger(sm)
rows = []
for wheel, path in zip(sm.params.wheels, sm.input.campbell, strict=True):
    row = {"wheel": wheel, **rotation.critical_speed_summary(datasets.read(path))}
    row["paper_kmh"] = PAPER.get(wheel, float("nan"))
    rows.append(row)
Path(sm.output[0]).parent.mkdir(parents=True, exist_ok=True)
pd.DataFrame(rows).to_csv(sm.output[0], index=False, float_format="%.6g")
log.info(f"wrote {sm.output[0]}: {len(rows)} wheels")
