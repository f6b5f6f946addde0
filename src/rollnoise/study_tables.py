"""Comparison tables of a parameter study (rules study_table and study_bands; the figure is
:mod:`rollnoise.plots.studies`): the overall and band sound power of every variant and wheel,
with the difference to the study's reference variant (:attr:`rollnoise.studies.Study.reference`).
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd
import xarray as xr


def _with_difference(table: pd.DataFrame, value: str, reference: str | None,
                     keys: list[str]) -> pd.DataFrame:
    """``table`` with ``difference_db`` = value − the reference variant's value at the same
    ``keys`` (NaN where the reference has no such row, e.g. a wheel it leaves out)."""
    if reference is None:
        return table
    ref = table[table["variant"] == reference][[*keys, value]].rename(columns={value: "_ref"})
    out = table.merge(ref, on=keys, how="left")
    out["difference_db"] = out[value] - out.pop("_ref")
    return out


#: sources of the total-noise datasets a comparison adds beside the wheel's own swl.nc
TOTAL_SOURCES = ("rail", "sleeper", "total")


def compare_swl(swls: Mapping[tuple[str, str], xr.Dataset],
                reference: str | None = None,
                totals: Mapping[str, xr.Dataset] | None = None) -> pd.DataFrame:
    """Overall A-weighted sound power level ``lwa`` (dB(A) re 1 pW) per variant, wheel and the
    dims of ``lwa`` in each wheel's swl dataset (model, speed_kmh); with ``reference`` (a
    variant) also ``difference_db``, the level minus the reference variant's. With ``totals``
    (variant -> total_swl.nc, :mod:`rollnoise.total`) a column ``source``: ``wheel`` for the
    rows of the swl datasets, and the rail, sleeper and total rows of each variant's total
    (its wheels that ``swls`` compares)."""
    frames = []
    for (variant, wheel), ds in swls.items():
        df = ds["lwa"].to_dataframe(name="lwa_db").reset_index()
        df = df[[c for c in df.columns if c in ds["lwa"].dims or c == "lwa_db"]]
        df.insert(0, "wheel", wheel)
        df.insert(0, "variant", variant)
        frames.append(df)
    keys = ["wheel", "model", "speed_kmh"]
    if totals is not None:
        for df in frames:
            df["source"] = "wheel"
        compared = {(v, w) for v, w in swls}
        for variant, ds in totals.items():
            df = ds["lwa"].sel(source=list(TOTAL_SOURCES)).to_dataframe(
                name="lwa_db").reset_index()
            df.insert(0, "variant", variant)
            df = df[[(v, w) in compared for v, w in zip(df["variant"], df["wheel"],
                                                        strict=True)]]
            frames.append(df[["variant", "wheel", "model", "speed_kmh", "source", "lwa_db"]])
        keys.append("source")
    table = pd.concat(frames, ignore_index=True)
    if totals is not None:
        table = table[["variant", "wheel", "source", "model", "speed_kmh", "lwa_db"]]
    return _with_difference(table, "lwa_db", reference, keys)


#: train speeds (km/h) of the band comparison of a study (paper Figs 9-10 use 80-350 km/h)
BAND_SPEEDS_KMH = (80.0, 160.0, 350.0)


def band_speeds(speeds, preferred=BAND_SPEEDS_KMH) -> list[float]:
    """The ``preferred`` speeds the study computes, else its lowest, middle and highest."""
    speeds = sorted(float(v) for v in speeds)
    have = [v for v in preferred if v in speeds]
    return have or sorted({speeds[0], speeds[len(speeds) // 2], speeds[-1]})


def compare_swl_bands(swls: Mapping[tuple[str, str], xr.Dataset],
                      reference: str | None = None) -> pd.DataFrame:
    """Band sound power levels ``swl_band`` (dB re 1 pW) per variant, wheel, model, speed
    (:func:`band_speeds` of each dataset) and one-third-octave band, with ``difference_db``
    to the reference variant as in :func:`compare_swl`."""
    frames = []
    for (variant, wheel), ds in swls.items():
        speeds = band_speeds(ds["speed_kmh"].values)
        df = ds["swl_band"].sel(speed_kmh=speeds).to_dataframe(name="swl_db").reset_index()
        df = df[["model", "speed_kmh", "band", "swl_db"]].rename(columns={"band": "band_hz"})
        df.insert(0, "wheel", wheel)
        df.insert(0, "variant", variant)
        frames.append(df)
    table = pd.concat(frames, ignore_index=True)
    return _with_difference(table, "swl_db", reference,
                            ["wheel", "model", "speed_kmh", "band_hz"])
