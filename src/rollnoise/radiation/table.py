"""User radiation efficiencies from a CSV table (config radiation.table).
"""

from __future__ import annotations

import numpy as np
import xarray as xr


def read_efficiency_table(path) -> xr.Dataset:
    """User radiation efficiencies (config ``radiation.table``) as ``sigma_radial``/``sigma_axial``
    (n, frequency), the variables of :func:`wheel_radiation` that eq. (36) uses.

    CSV with header ``n,frequency_hz,sigma_radial,sigma_axial``, one row per (n, frequency), the
    same frequencies for every n; σ ≥ 0.
    """
    import pandas as pd

    where = f"{path} (config radiation.table)"
    try:
        table = pd.read_csv(path)
    except FileNotFoundError:
        raise ValueError(f"{where}: file not found") from None
    columns = ["n", "frequency_hz", "sigma_radial", "sigma_axial"]
    if list(table.columns) != columns:
        raise ValueError(f"{where}: header must be '{','.join(columns)}', got "
                         f"'{','.join(map(str, table.columns))}'")
    for col in columns:
        bad = pd.to_numeric(table[col], errors="coerce").isna()
        if bad.any():
            row = int(np.argmax(bad.values)) + 2
            raise ValueError(f"{where}: row {row}, column '{col}': not a number")
    table = table.astype(float)
    if (table[["sigma_radial", "sigma_axial"]] < 0).any().any() or (table.frequency_hz <= 0).any():
        raise ValueError(f"{where}: sigma must be >= 0 and frequency_hz > 0")
    if table.duplicated(["n", "frequency_hz"]).any():
        raise ValueError(f"{where}: duplicate (n, frequency_hz) rows")
    grid = table.set_index(["n", "frequency_hz"]).sort_index()
    ds = xr.Dataset.from_dataframe(grid).rename(frequency_hz="frequency")
    if any(bool(ds[v].isnull().any()) for v in ("sigma_radial", "sigma_axial")):
        raise ValueError(f"{where}: every n needs the same frequencies")
    ds = ds.assign_coords(n=ds["n"].values.astype(int))
    ds["frequency"].attrs = {"units": "Hz", "long_name": "frequency"}
    ds["sigma_radial"].attrs = {"units": "1", "long_name": "radiation efficiency, radial (user)"}
    ds["sigma_axial"].attrs = {"units": "1", "long_name": "radiation efficiency, axial (user)"}
    return ds
