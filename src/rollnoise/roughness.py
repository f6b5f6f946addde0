"""Roughness spectra in one-third-octave wavelength bands and their frequency density at a speed.

Levels are dB re 1 µm (band mean square r² = (1e-6 m)² 10^(L/10)).
Wavelength bands are the IEC 61260-1 base-10 bands with reference 1 m
(:func:`rollnoise.bands.third_octave_bands` with ``reference=1.0``).

Interpolation of a given spectrum to band centres: linear in dB versus log10(λ).
Extrapolation outside the given wavelengths (config ``roughness.extrapolation``):
``constant`` (end levels), ``slope`` (continue the end segment's dB per decade) or ``none``
(an error if a band lies outside).
"""

from __future__ import annotations

import csv
import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rollnoise import bands
from rollnoise.config import ConfigError

if TYPE_CHECKING:  # xarray is imported where a dataset is built (the Snakefile imports the
    import xarray as xr  # config checks of this module)

REFERENCE_ROUGHNESS = 1e-6  # m
EXTRAPOLATIONS = ("constant", "slope", "none")

# ISO 3095:2013 rail roughness limit, wavelength in cm, level dB re 1 µm
ISO3095_2013_WAVELENGTH_CM = (40, 31.5, 25, 20, 16, 12.5, 10, 8, 6.3, 5, 4, 3.15, 2.5, 2, 1.6,
                              1.25, 1, 0.8, 0.63, 0.5, 0.4, 0.315)
ISO3095_2013_LEVEL_DB = (17.1, 15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9, -1.1, -3.2, -5.0, -5.6,
                         -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8, -10.4, -11.0)
CSV_COLUMNS = ("wavelength_m", "level_db")


def iso3095_limit() -> tuple[np.ndarray, np.ndarray]:
    """ISO 3095:2013 limit as (wavelength_m ascending, level_db)."""
    wavelength = np.asarray(ISO3095_2013_WAVELENGTH_CM[::-1], dtype=float) / 100.0
    return wavelength, np.asarray(ISO3095_2013_LEVEL_DB[::-1], dtype=float)


def read_spectrum_csv(path: str | os.PathLike, key: str = "roughness.file",
                      columns: tuple[str, str] = CSV_COLUMNS) -> tuple[np.ndarray, np.ndarray]:
    """Read a CSV with header ``wavelength_m,level_db`` (or ``columns``); wavelengths strictly
    increasing, > 0.

    Raises :class:`ConfigError` naming the config key, the file, the row and the column.
    """
    path = Path(path)
    where = f"{key} = {path}"
    try:
        text = path.read_text()
    except OSError as exc:
        raise ConfigError(f"{where}: cannot read the file ({exc.strerror})") from None
    rows = [row for row in csv.reader(text.splitlines()) if any(cell.strip() for cell in row)]
    if not rows or tuple(cell.strip() for cell in rows[0]) != columns:
        raise ConfigError(f"{where}: row 1 must be the header '{','.join(columns)}'")
    if len(rows) < 3:
        raise ConfigError(f"{where}: needs at least two data rows")
    values = np.empty((len(rows) - 1, 2))
    for r, row in enumerate(rows[1:], start=2):
        if len(row) != 2:
            raise ConfigError(f"{where}: row {r} has {len(row)} cells; expected 2 "
                              f"({','.join(columns)})")
        for c, cell in enumerate(row):
            try:
                values[r - 2, c] = float(cell)
            except ValueError:
                raise ConfigError(f"{where}: row {r}, column {columns[c]}: {cell.strip()!r} "
                                  "is not a number") from None
            if not np.isfinite(values[r - 2, c]):
                raise ConfigError(f"{where}: row {r}, column {columns[c]}: {cell.strip()!r} "
                                  "is not finite")
    wavelength, level = values[:, 0], values[:, 1]
    if wavelength[0] <= 0:
        raise ConfigError(f"{where}: row 2, column wavelength_m: {wavelength[0]} must be > 0")
    bad = np.flatnonzero(np.diff(wavelength) <= 0)
    if bad.size:
        r = bad[0] + 3
        raise ConfigError(f"{where}: row {r}, column wavelength_m: {wavelength[bad[0] + 1]} is "
                          f"not larger than the previous {wavelength[bad[0]]}; wavelengths must "
                          "increase strictly down the file")
    return wavelength, level


def snap_to_band_centres(log_wavelength):
    """Nominal band labels (e.g. 0.315 cm) to the exact centres 10^(x/10) m (0.3162 cm).

    A given wavelength within 0.005 decades (1.2 %, more than any R10 rounding) of an exact
    centre is taken as that band's centre, so a spectrum tabulated at nominal wavelengths
    keeps its values exactly on its bands.
    """
    x = 10.0 * np.asarray(log_wavelength, dtype=float)
    nearest = np.rint(x)
    return np.where(np.abs(x - nearest) < 0.05, nearest, x) / 10.0


def band_levels(wavelength, level_db, centres, extrapolation: str = "constant",
                source: str = "roughness", key: str = "roughness.extrapolation") -> np.ndarray:
    """Levels at band-centre wavelengths: linear in dB versus log10 λ, with ``extrapolation``.

    Given wavelengths at nominal band labels are first snapped to exact centres
    (:func:`snap_to_band_centres`).
    """
    if extrapolation not in EXTRAPOLATIONS:
        raise ConfigError(f"{source}: {key} = {extrapolation!r}; use one of "
                          f"{EXTRAPOLATIONS}")
    x = snap_to_band_centres(np.log10(np.asarray(wavelength, dtype=float)))
    y = np.asarray(level_db, dtype=float)
    xc = np.log10(np.asarray(centres, dtype=float))
    tol = 0.05  # decades = half a band: a band centre this close to the data is not outside
    out = np.interp(xc, x, y)
    below, above = xc < x[0] - 1e-9, xc > x[-1] + 1e-9
    if extrapolation == "none" and (np.any(xc < x[0] - tol) or np.any(xc > x[-1] + tol)):
        raise ConfigError(f"{source}: the spectrum covers {10**x[0]:.4g}-{10**x[-1]:.4g} m but "
                          f"bands {10**xc.min():.4g}-{10**xc.max():.4g} m are needed; set "
                          f"{key} to constant or slope, or extend the spectrum")
    if extrapolation == "slope":
        lo_slope = (y[1] - y[0]) / (x[1] - x[0])
        hi_slope = (y[-1] - y[-2]) / (x[-1] - x[-2])
        out = np.where(below, y[0] + lo_slope * (xc - x[0]), out)
        out = np.where(above, y[-1] + hi_slope * (xc - x[-1]), out)
    return out


def energetic_sum(*levels_db) -> np.ndarray:
    """Combined level 10 log10 Σ 10^(L_i/10) of independent spectra (dB)."""
    return 10.0 * np.log10(np.sum([10.0 ** (np.asarray(lv) / 10.0) for lv in levels_db], axis=0))


def band_mean_square(level_db) -> np.ndarray:
    """Band mean-square roughness r² = (1e-6)² 10^(L/10) (m²)."""
    return REFERENCE_ROUGHNESS**2 * 10.0 ** (np.asarray(level_db, dtype=float) / 10.0)


def mapped_bins(frequency, speed: float, wavelength_lower, wavelength_upper):
    """Grid bins of each wavelength band mapped to frequency f = V/λ at ``speed`` (m/s).

    Bands must be contiguous and ascending in λ. Bin j (centre f_0 + jΔf, on the uniform grid
    extended without bounds) belongs to band b when V/λ_upper,b < f_j ≤ V/λ_lower,b, decided by
    integer arithmetic on j so that the bands partition the grid exactly.
    Returns (first, last): inclusive j-ranges per band (last < first: no bin).
    """
    frequency = np.asarray(frequency, dtype=float)
    step = bands._uniform_step(frequency)
    edges = np.append(np.asarray(wavelength_lower, dtype=float),
                      np.asarray(wavelength_upper, dtype=float)[-1])
    top = np.floor((speed / edges - frequency[0]) / step).astype(np.int64)  # last j ≤ V/λ_edge
    return top[1:] + 1, top[:-1]


def frequency_density(frequency, speed: float, wavelength_lower, wavelength_upper,
                      mean_square) -> np.ndarray:
    """Roughness spectral density (m²/Hz) on a uniform frequency grid at ``speed`` (m/s).

    Each band's mean square is spread uniformly over the grid bins its wavelengths map to
    (:func:`mapped_bins`), density r_b²/(N_b Δf): summing density·Δf over a band's bins gives
    r_b² exactly at any speed, for bands wholly on the grid. Bins that no band maps to are 0.
    """
    frequency = np.asarray(frequency, dtype=float)
    step = bands._uniform_step(frequency)
    first, last = mapped_bins(frequency, speed, wavelength_lower, wavelength_upper)
    count = last - first + 1
    density_band = np.where(count > 0, np.asarray(mean_square) / (np.maximum(count, 1) * step), 0)
    j = np.arange(frequency.size)
    # bands descend in frequency as λ ascends: band index per bin by searching the first bins
    order = np.argsort(first)
    position = np.searchsorted(first[order], j, side="right") - 1
    band = order[np.clip(position, 0, None)]
    inside = (position >= 0) & (j <= last[band]) & (j >= first[band])
    return np.where(inside, density_band[band], 0.0)


def band_density(frequency, speed: float, wavelength_lower, wavelength_upper,
                 mean_square) -> np.ndarray:
    """Roughness spectral density (m²/Hz) at any frequencies, at ``speed`` (m/s): band b's mean
    square spread uniformly over its frequency interval (V/λ_upper,b, V/λ_lower,b], i.e.
    r_b²/(V/λ_lower,b − V/λ_upper,b); 0 outside every band. Its integral over a band's interval
    is r_b² exactly (the adaptive rule puts panel ends at those edges)."""
    frequency = np.asarray(frequency, dtype=float)
    lower = np.asarray(wavelength_lower, dtype=float)
    upper = np.asarray(wavelength_upper, dtype=float)
    width = speed / lower - speed / upper
    wavelength = speed / frequency
    band = np.searchsorted(upper, wavelength, side="left")      # first band with λ ≤ upper
    inside = band < lower.size
    inside[inside] &= wavelength[inside] > lower[band[inside]]
    out = np.zeros(frequency.size)
    out[inside] = np.asarray(mean_square, dtype=float)[band[inside]] / width[band[inside]]
    return out


def check_wavelength_coverage(params: Mapping, frequency: Mapping, speeds_kmh,
                              source: str = "config") -> None:
    """The wavelength bands must cover V/f for all study speeds and analysis frequencies."""
    wl = wavelength_bands(params)
    speeds = np.asarray(speeds_kmh, dtype=float) / 3.6
    shortest = speeds.min() / frequency["max_hz"]
    longest = speeds.max() / frequency["min_hz"]
    if shortest < wl["lower"][0] or longest > wl["upper"][-1]:
        raise ConfigError(
            f"{source}: roughness.wavelength_min_m/wavelength_max_m = "
            f"{params['wavelength_min_m']}/{params['wavelength_max_m']} m do not cover the "
            f"wavelengths V/f = {shortest:.3g}-{longest:.3g} m of study.speeds_kmh and "
            "frequency; widen the range")


def wavelength_bands(params: Mapping) -> dict:
    """Wavelength bands (reference 1 m) from ``roughness.wavelength_min_m/max_m`` (nominal)."""
    return bands.third_octave_bands(params["wavelength_min_m"], params["wavelength_max_m"],
                                    reference=1.0)


def _spectrum(name: str, file, params: Mapping, centres, source: str, key: str):
    if name == "iso3095_2013":
        wavelength, level = iso3095_limit()
    elif name == "file":
        if not file:
            raise ConfigError(f"{source}: {key} is null but roughness.spectrum is 'file'; give "
                              "a CSV path (wavelength_m, level_db)")
        wavelength, level = read_spectrum_csv(file, key)
    else:
        raise ConfigError(f"{source}: roughness.spectrum = {name!r}; use iso3095_2013 or file")
    return band_levels(wavelength, level, centres, params["extrapolation"], source)


def roughness_spectrum(params: Mapping, source: str = "config") -> xr.Dataset:
    """Combined roughness per wavelength band (config ``roughness``), with its components.

    The main spectrum (``spectrum``: the ISO 3095:2013 limit, used by the paper as the combined
    wheel + rail roughness, or a CSV ``file``) and, if given, a second spectrum ``wheel_file``
    are added energetically.
    """
    import xarray as xr

    wl = wavelength_bands(params)
    main = _spectrum(params["spectrum"], params.get("file"), params, wl["centre"], source,
                     "roughness.file")
    components = {"main": main}
    if params.get("wheel_file"):
        components["wheel"] = _spectrum("file", params["wheel_file"], params, wl["centre"],
                                        source, "roughness.wheel_file")
    combined = energetic_sum(*components.values())
    coords = bands.wavelength_band_coords(wl)
    data = {"level_db": ("wavelength_band", combined, {
        "units": "dB re 1 um", "long_name": "combined roughness level (energetic sum)"})}
    for name, level in components.items():
        data[f"level_{name}_db"] = ("wavelength_band", level, {
            "units": "dB re 1 um", "long_name": f"roughness level, {name} spectrum"})
    data["mean_square"] = ("wavelength_band", band_mean_square(combined), {
        "units": "m2", "long_name": "band mean-square combined roughness"})
    return xr.Dataset(data, coords=coords, attrs={
        "spectrum": params["spectrum"], "extrapolation": params["extrapolation"],
        "interpolation": "linear in dB versus log10(wavelength)"})
