"""Total rolling noise of one wheel–rail contact: wheel + rail + sleeper sound power.

The wheel's sound power is the sound-power stage's (:mod:`rollnoise.soundpower`, eq. 36);
the track's follows from the vibration the response stage already integrates
(:func:`rollnoise.interaction.wheel_response`; the sound-power stage carries it into each
wheel's swl.nc) and a radiation efficiency per source, in the form of eq. (36)
(docs/physics.md, "Total rolling noise"):

- **rail** per direction d (vertical, lateral), summed over the two directions:
  W_rail,d = ρ0 c0 σ_d b_d ∫⟨v_d²⟩dx, with ∫⟨v_d²⟩dx the band mean-square velocity of the
  rail integrated along its whole length (both sides of the contact; response variable
  ``rail_integrated_mean_square_velocity``), b_d the radiating width and σ_d the rail's
  radiation efficiency at the band centre (``rail_radiation.nc`` of the 2.5-D BEM). When σ
  depends on the axial wavenumber ratio β = k_x/k it is taken at β = Re k_x/k of the track's
  least-decaying wave in that direction (:func:`least_decaying_wavenumber_ratio`);
- **sleepers** (the half sleepers under this rail): W_sleeper = ρ0 c0 σ_s S Σ⟨v²⟩, with
  Σ⟨v²⟩ the vertical band mean-square velocity summed over all sleepers (response variable
  ``sleeper_summed_mean_square_velocity``, continuous-support equivalent), S = l w the
  radiating top face per rail (config ``track.sleeper_radiation``) and σ_s the baffled
  rectangular piston's efficiency (:func:`rollnoise.rail.piston_radiation_efficiency`) at the
  exact band centre, as the wheel's σ in eq. (36);
- **total**: W_total = W_wheel + W_rail + W_sleeper (incoherent sources: energy sum).

All velocities are time mean squares ⟨v²⟩ (the band integral of |v/r|² G_r with G_r the
roughness mean-square density), the same convention as the wheel's ``mean_square_velocity``,
so no factor ½ enters. Levels and LWA reuse :func:`rollnoise.soundpower.level_db` and
:func:`rollnoise.soundpower.a_weighted_overall` over the bands of the wheel's ``swl.nc``
(``band_in_overall``), so the wheel source of :func:`total_swl_dataset` equals the
wheel-only ``swl.nc`` bit for bit.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr

from rollnoise import rail, soundpower, track
from rollnoise.rail_radiation import interpolate_efficiency

SOURCES = ("wheel", "rail", "sleeper", "total")
DIRECTIONS = ("vertical", "lateral")
#: config keys of the sleepers' radiating face (``track.sleeper_radiation``)
SLEEPER_KEYS = ("length", "width")


def check_sleeper_radiation(params: Mapping, source: str = "config") -> None:
    """Raise :class:`rollnoise.config.ConfigError` for a missing or non-positive
    ``track.sleeper_radiation`` length or width (one sentence naming file and key)."""
    from rollnoise.config import ConfigError

    face = params.get("sleeper_radiation")
    if not isinstance(face, Mapping):
        raise ConfigError(f"{source}: track.sleeper_radiation is missing (a mapping of length "
                          "and width of the sleepers' radiating top face per rail, m)")
    for key in SLEEPER_KEYS:
        value = face.get(key)
        if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
            raise ConfigError(f"{source}: track.sleeper_radiation.{key} = {value!r} must be a "
                              "number > 0 (m; e.g. 1.25 and 0.25 for half a monobloc sleeper)")


def rail_sound_power(integrated_mean_square: xr.DataArray, efficiency: xr.DataArray,
                     width: xr.DataArray, rho0: float, c0: float) -> xr.DataArray:
    """W_rail,d = ρ0 c0 σ_d b_d ∫⟨v_d²⟩dx (W) per band and direction d (module docstring;
    eq. 36 of the wheel with the surface average replaced by the rail's length integral).

    ``integrated_mean_square`` (…, band, direction) m³ s⁻²; ``efficiency`` (direction, band)
    or (…, band, direction); ``width`` (direction,) m."""
    return rho0 * c0 * efficiency * width * integrated_mean_square


def sleeper_sound_power(summed_mean_square: xr.DataArray, efficiency: xr.DataArray,
                        area: float, rho0: float, c0: float) -> xr.DataArray:
    """W_sleeper = ρ0 c0 σ_s S Σ⟨v²⟩ (W) per band (module docstring): ``summed_mean_square``
    (…, band) m² s⁻², the sleepers' ⟨v²⟩ summed over all sleepers; ``efficiency`` σ_s (band,);
    ``area`` S, the radiating top face of one (half) sleeper per rail, m²."""
    return rho0 * c0 * efficiency * area * summed_mean_square


def total_sound_power(*powers: xr.DataArray) -> xr.DataArray:
    """W_total = Σ_s W_s (W): incoherent sources add in energy."""
    out = powers[0]
    for p in powers[1:]:
        out = out + p
    return out


def source_lwa(power_band: xr.DataArray, band_centre, include) -> xr.DataArray:
    """LWA per source (dB(A) re 1e-12 W): :func:`rollnoise.soundpower.a_weighted_overall`
    of the band powers (…, band) over the ``include``d bands."""
    return soundpower.a_weighted_overall(power_band, band_centre, include)


def sleeper_radiation_efficiency(band_centre, length: float, width: float,
                                 c0: float) -> np.ndarray:
    """σ_s at the exact band centres (band,): the baffled rectangular piston ``length`` ×
    ``width`` (:func:`rollnoise.rail.piston_radiation_efficiency`)."""
    return rail.piston_radiation_efficiency(band_centre, length, width, sound_speed=c0)


def least_decaying_wavenumber_ratio(frequency, track_params: Mapping, direction: str,
                                    c0: float) -> np.ndarray:
    """β = |Re k_x| / k (freq,) of the rail wave with the smallest |Im k_x| in ``direction``
    (:func:`rollnoise.track.direction_waves`), k = ω/c0: the axial trace-wavenumber ratio at
    which the rail's 2.5-D radiation efficiency is read."""
    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    k, _ = track.direction_waves(frequency, track_params, direction)
    least = np.abs(k.imag).argmin(axis=0)
    kx = np.take_along_axis(k, least[None, :], axis=0)[0]
    return np.abs(kx.real) / (2 * np.pi * frequency / c0)


def rail_radiation_efficiency(rail_radiation: xr.Dataset, band_centre,
                              track_params: Mapping | None, c0: float) -> xr.DataArray:
    """σ_d at the band centres (direction, band) from a ``rail_radiation.nc``: exact centres or
    linear in log f (:func:`rollnoise.soundpower.at_band_centres`); with a
    ``wavenumber_ratio`` dimension, at β = :func:`least_decaying_wavenumber_ratio` per
    direction and band by :func:`rollnoise.rail_radiation.interpolate_efficiency` (linear in β
    below 1, held above the largest tabulated β < 1, 0 for a subsonic wave, β ≥ 1)."""
    sigma = rail_radiation["radiation_efficiency"]
    sigma = sigma.drop_vars([c for c in sigma.coords if c not in sigma.dims])
    centres = np.asarray(band_centre, dtype=float)
    banded = soundpower.at_band_centres(sigma, centres)
    if "wavenumber_ratio" not in banded.dims:
        return banded.transpose("direction", "band")
    if track_params is None:
        raise ValueError("rail_radiation.nc has a wavenumber_ratio dimension: the track "
                         "parameters are needed to find the rail wave's β")
    banded = banded.transpose("direction", "band", "wavenumber_ratio")
    beta = np.stack([least_decaying_wavenumber_ratio(centres, track_params, str(d), c0)
                     for d in banded["direction"].values])
    values = interpolate_efficiency(banded.values, banded["wavenumber_ratio"].values, beta)
    return xr.DataArray(values, dims=("direction", "band"),
                        coords={"direction": banded["direction"].values,
                                "band": banded["band"].values})


def rail_wavenumber_ratio(band_centre, track_params: Mapping, c0: float) -> xr.DataArray:
    """β of :func:`least_decaying_wavenumber_ratio` (direction, band) at the band centres."""
    centres = np.asarray(band_centre, dtype=float)
    return xr.DataArray(np.stack([least_decaying_wavenumber_ratio(centres, track_params, d, c0)
                                  for d in DIRECTIONS]), dims=("direction", "band"))


def wheel_band_power(swl: xr.Dataset) -> xr.DataArray:
    """The wheel's band sound power (model, speed_kmh, band), W: ``sound_power_band`` of a
    ``swl.nc``, the array its ``swl_band`` and ``lwa`` are computed from
    (:func:`rollnoise.soundpower.swl_dataset`)."""
    if "sound_power_band" not in swl:
        raise ValueError("swl.nc has no sound_power_band; rerun the sound-power stage")
    return swl["sound_power_band"].transpose("model", "speed_kmh", "band")


def _track_velocities(swl: xr.Dataset, wheel: str):
    """(rail ∫⟨v²⟩dx (model, speed_kmh, band, direction), sleepers Σ⟨v²⟩ (model, speed_kmh,
    band)) of one wheel: the responses' track vibration that its swl.nc carries
    (:func:`rollnoise.soundpower.track_velocities`)."""
    names = soundpower.TRACK_VELOCITIES
    missing = [name for name in names if name not in swl]
    if missing:
        raise ValueError(f"total_swl: {wheel} swl.nc has no {', '.join(missing)}; rerun the "
                         "sound-power stage (rule swl) from the response stage's datasets")
    rail = swl[names[0]].sel(direction=list(DIRECTIONS)).transpose(
        "model", "speed_kmh", "band", "direction")
    sleeper = swl[names[1]].transpose("model", "speed_kmh", "band")
    keep = ("model", "speed_kmh", "band", "direction")
    return tuple(v.drop_vars([c for c in v.coords if c not in keep]) for v in (rail, sleeper))


def wheel_total(swl: xr.Dataset, rail_sigma: xr.DataArray,
                rail_width: xr.DataArray, sleeper_sigma: np.ndarray, sleeper_area: float,
                rho0: float, c0: float, wheel: str = "wheel") -> dict[str, xr.DataArray]:
    """Band sound powers (W) of one wheel: ``power`` (model, speed_kmh, band, source), the
    rail's per direction ``rail_direction`` (model, speed_kmh, band, direction) and ``lwa``
    (model, speed_kmh, source). Each source's LWA is summed from a (model, speed_kmh, band)
    array as the sound-power stage sums the wheel's, so the wheel's equals swl.nc bit for
    bit."""
    w_wheel = wheel_band_power(swl)
    rail_ms, sleeper_ms = _track_velocities(swl, wheel)
    sigma = rail_sigma.assign_coords(band=swl["band"].values)
    w_rail_d = rail_sound_power(rail_ms, sigma.transpose("band", "direction"), rail_width,
                                rho0, c0).transpose("model", "speed_kmh", "band", "direction")
    w_rail = w_rail_d.sum("direction")
    s_sigma = xr.DataArray(np.asarray(sleeper_sigma, dtype=float), dims="band",
                           coords={"band": swl["band"].values})
    w_sleeper = sleeper_sound_power(sleeper_ms, s_sigma, sleeper_area, rho0, c0)
    parts = [w_wheel, w_rail, w_sleeper]
    parts = [p.drop_vars([c for c in p.coords if c not in ("model", "speed_kmh", "band")])
             .transpose("model", "speed_kmh", "band") for p in parts]
    parts.append(total_sound_power(*parts))
    axis = xr.DataArray(list(SOURCES), dims="source", name="source")
    include = swl["band_in_overall"].values.astype(bool)
    centres = swl["band_centre"].values
    lwa = xr.concat([source_lwa(p.copy(data=np.ascontiguousarray(p.values)), centres, include)
                     for p in parts], dim=axis)
    power = xr.concat(parts, dim=axis)
    return {"power": power.transpose("model", "speed_kmh", "band", "source"),
            "lwa": lwa.transpose("model", "speed_kmh", "source"),
            "rail_direction": w_rail_d.drop_vars(
                [c for c in w_rail_d.coords
                 if c not in ("model", "speed_kmh", "band", "direction")])}


def total_swl_dataset(swls: Mapping[str, xr.Dataset], rail_radiation: xr.Dataset,
                      track_params: Mapping, radiation_params: Mapping) -> xr.Dataset:
    """``total_swl.nc``: band sound power and level per (wheel, model, speed_kmh, band, source
    ∈ wheel, rail, sleeper, total), LWA per (wheel, model, speed_kmh, source), the rail's power
    per direction, the efficiencies used and (with ``eulerian``) LWA differences to it.

    ``swls``: each wheel's ``swl.nc`` (with the responses' track vibration,
    :func:`rollnoise.soundpower.track_velocities`); ``rail_radiation``:
    ``radiation_efficiency`` (direction, frequency[, wavenumber_ratio]) and
    ``radiating_width`` (direction), as written by rule rail_radiation; ``track_params``:
    config ``track`` (with ``sleeper_radiation``); ``radiation_params``: ``air_density``,
    ``sound_speed``."""
    check_sleeper_radiation(track_params)
    rho0 = float(radiation_params.get("air_density", 1.2))
    c0 = float(radiation_params.get("sound_speed", 343.0))
    wheels = list(swls)
    if not wheels:
        raise ValueError("total_swl: no wheel swl.nc (config study.wheels is empty)")
    first = swls[wheels[0]]
    for w in wheels[1:]:
        if not np.array_equal(swls[w]["band"].values, first["band"].values):
            raise ValueError(f"total_swl: {w} swl.nc has other bands than {wheels[0]}")
    for name in ("radiation_efficiency", "radiating_width"):
        if name not in rail_radiation:
            raise ValueError(f"total_swl: rail_radiation.nc has no {name}; rerun rail_radiation")
    centres = first["band_centre"].values
    rail_sigma = rail_radiation_efficiency(rail_radiation, centres, track_params, c0)
    rail_width = rail_radiation["radiating_width"].sel(direction=list(DIRECTIONS))
    rail_width = rail_width.drop_vars([c for c in rail_width.coords if c != "direction"])
    rail_sigma = rail_sigma.sel(direction=list(DIRECTIONS))
    face = track_params["sleeper_radiation"]
    area = float(face["length"]) * float(face["width"])
    sleeper_sigma = sleeper_radiation_efficiency(centres, face["length"], face["width"], c0)
    per_wheel = {w: wheel_total(swls[w], rail_sigma, rail_width, sleeper_sigma, area, rho0, c0,
                                w) for w in wheels}
    axis = xr.DataArray(wheels, dims="wheel", name="wheel")
    power = xr.concat([per_wheel[w]["power"] for w in wheels], dim=axis, join="outer",
                      fill_value=0.0).transpose("wheel", "model", "speed_kmh", "band", "source")
    rail_d = xr.concat([per_wheel[w]["rail_direction"] for w in wheels], dim=axis,
                       join="outer", fill_value=0.0).transpose(
        "wheel", "model", "speed_kmh", "band", "direction")
    include = first["band_in_overall"].values.astype(bool)
    lwa = xr.concat([per_wheel[w]["lwa"] for w in wheels], dim=axis, join="outer",
                    fill_value=soundpower.LEVEL_FLOOR_DB).transpose("wheel", "model",
                                                                    "speed_kmh", "source")
    ds = xr.Dataset(coords={
        "wheel": ("wheel", wheels, {"long_name": "wheel geometry"}),
        "model": ("model", power["model"].values, {"long_name": "wheel model"}),
        "speed_kmh": ("speed_kmh", power["speed_kmh"].values,
                      {"units": "km/h", "long_name": "train speed"}),
        "band": ("band", first["band"].values, first["band"].attrs),
        "band_centre": ("band", centres, {"units": "Hz", "long_name": "exact band centre"}),
        "source": ("source", list(SOURCES), {"long_name": "radiating source (total: energy "
                                                          "sum of wheel, rail and sleeper)"}),
        "direction": ("direction", list(DIRECTIONS), {"long_name": "rail bending direction"}),
    })
    ds["sound_power"] = (power.dims, power.values, {
        "units": "W", "long_name": "sound power per band and source of one wheel-rail contact "
        "(wheel: swl.nc; rail: rho0 c0 sigma b int<v^2>dx; sleeper: rho0 c0 sigma_s S "
        "sum<v^2>)"})
    ds["swl"] = (power.dims, soundpower.level_db(power.values), {
        "units": "dB re 1e-12 W", "long_name": "sound power level per band and source"})
    ds["lwa"] = (lwa.dims, lwa.values, {
        "units": "dB(A) re 1e-12 W", "long_name": "overall A-weighted sound power level per "
        "source"})
    ds["rail_sound_power"] = (rail_d.dims, rail_d.values, {
        "units": "W", "long_name": "rail sound power per band and bending direction"})
    ds["rail_radiation_efficiency"] = (("direction", "band"), rail_sigma.values, {
        "units": "1", "long_name": "rail radiation efficiency at the band centres (at the "
        "least-decaying wave's wavenumber ratio where rail_radiation.nc resolves it)"})
    if "wavenumber_ratio" in rail_radiation["radiation_efficiency"].dims:
        ds["rail_wavenumber_ratio"] = (("direction", "band"), rail_wavenumber_ratio(
            centres, track_params, c0).values, {
            "units": "1", "long_name": "beta = Re k_x/k of the least-decaying rail wave, at "
            "which rail_radiation_efficiency is read"})
    ds["rail_radiating_width"] = (("direction",), rail_width.values, {
        "units": "m", "long_name": "rail radiating width b per direction"})
    ds["sleeper_radiation_efficiency"] = (("band",), np.asarray(sleeper_sigma), {
        "units": "1", "long_name": "sleeper radiation efficiency (baffled rectangular piston) "
        "at the exact band centres"})
    ds["band_in_overall"] = ("band", include.astype(np.int8), first["band_in_overall"].attrs)
    if soundpower.REFERENCE_MODEL in ds["model"].values:
        diff = ds["lwa"] - ds["lwa"].sel(model=soundpower.REFERENCE_MODEL)
        ds["lwa_difference"] = (lwa.dims, diff.transpose(*lwa.dims).values, {
            "units": "dB", "long_name": f"lwa minus that of {soundpower.REFERENCE_MODEL}"})
    ds.attrs.update(air_density=rho0, sound_speed=c0, sleeper_area=area,
                    sleeper_length=float(face["length"]), sleeper_width=float(face["width"]),
                    level_floor_db=soundpower.LEVEL_FLOOR_DB,
                    sleeper_efficiency="baffled rectangular piston at the exact band centres",
                    rail_efficiency="rail_radiation.nc at the band centres",
                    overall=first.attrs.get("overall", "energetic sum of the A-weighted bands"))
    return ds


def rotation_effect_fraction(total: xr.Dataset, model: str, wheel: str) -> xr.DataArray:
    """ΔLWA_total / ΔLWA_wheel (``model`` − Eulerian) per speed (speed_kmh,): the fraction of
    the wheel's rotation effect on LWA that is left in the total of wheel, rail and sleepers
    (NaN where the wheel's difference is below 0.01 dB and the ratio means nothing)."""
    d = total["lwa_difference"].sel(wheel=wheel, model=model)
    wheel_d = d.sel(source="wheel")
    return (d.sel(source="total") / wheel_d).where(np.abs(wheel_d) >= 0.01)
