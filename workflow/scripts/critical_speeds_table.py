"""Adapter of rule critical_speeds_table: campbell.nc of every wheel -> critical_speeds.csv."""
from pathlib import Path

import pandas as pd

from rollnoise import datasets, rotation

sm = snakemake  # noqa: F821
PAPER_KMH = {"straight_web": 1836.0, "wheelset": 591.0}   # paper §4.1.3 (their geometry)
rows = []
for wheel, path in zip(sm.params.wheels, sm.input.campbell, strict=True):
    row = {"wheel": wheel, **rotation.critical_speed_summary(datasets.read(path))}
    row["paper_kmh"] = PAPER_KMH.get(wheel, float("nan"))
    rows.append(row)
Path(sm.output[0]).parent.mkdir(parents=True, exist_ok=True)
pd.DataFrame(rows).to_csv(sm.output[0], index=False, float_format="%.6g")
