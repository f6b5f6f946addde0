"""Sound power of the wheel per band, harmonic and component (paper eq. 36), SWL and LWA.

Two radiation models (config ``radiation.model``):

- ``efficiency`` — eq. (36): W_n,c = ρ0 c0 σ_c,n S_c ⟨v_c,n²⟩ per band, with the band
  mean-square normal velocity ⟨v²⟩ of the radiating surface (response stage) and the per-n
  efficiency σ at the band's exact centre frequency (BEM ``radiation.nc`` or a user table);
  components ``radial`` (tread, S_r) and ``axial`` (web + rim faces, S_z).
- ``modal`` — W_n = 2 Re tr(R_n M_n) per band, with R_n the modal radiation resistance at the
  band centre (W = q̇ᴴ R_n q̇ for e^{inθ} amplitudes) and M_n the band cross-spectral matrix of
  the modal velocities (response stage, ±n combined; the factor 2 turns a mean-square density
  into squared amplitudes, |R|² = 2 G_r df); one component ``total`` (whole surface).

SWL in dB re 1e-12 W. The overall A-weighted level LWA is the energetic sum of the A-weighted
bands that the response's frequency rule covers whole (``band_in_grid``): with the adaptive rule
every band whose nominal centre lies in [frequency.min_hz, max_hz] (10 Hz … 10 kHz by default;
the rule extends to the outer band edges 8.9 Hz and 11.2 kHz); with the uniform grid from
min_hz to max_hz the two end bands are only partly inside, flagged and left out.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from rollnoise import bands

REFERENCE_POWER = 1e-12
REFERENCE_MODEL = "eulerian"


#: level reported for exactly zero power (e.g. a band no harmonic reaches): a finite sentinel
LEVEL_FLOOR_DB = -300.0


def level_db(power, reference: float = REFERENCE_POWER):
    """10 log10(W / reference), floored at LEVEL_FLOOR_DB (exactly zero power stays finite)."""
    if not isinstance(power, xr.DataArray):
        power = np.asarray(power, dtype=float)
    floor = reference * 10.0 ** (LEVEL_FLOOR_DB / 10.0)
    return 10.0 * np.log10(np.maximum(power, floor) / reference)


def at_band_centres(data: xr.DataArray, centres) -> xr.DataArray:
    """``data`` (…, frequency, …) at the band centres: exact match, else linear in log f."""
    freq = data["frequency"].values
    centres = np.asarray(centres, dtype=float)
    idx = np.abs(np.log(freq[None, :] / centres[:, None])).argmin(axis=1)
    if np.allclose(freq[idx], centres, rtol=1e-6):
        out = data.isel(frequency=idx)
    else:
        out = data.interp(frequency=np.clip(centres, freq.min(), freq.max()), method="linear")
    return out.rename(frequency="band").assign_coords(band=np.arange(centres.size))


def efficiency_power(mean_square: xr.DataArray, sigma_radial: xr.DataArray,
                     sigma_axial: xr.DataArray, areas: Mapping[str, float], rho0: float,
                     c0: float) -> xr.DataArray:
    """Eq. (36) per n, band and component: ρ0 c0 σ_c,n(f_b) S_c ⟨v_c,n²⟩_b (W).

    ``mean_square`` (…, n, band, component); σ (n, band) already at the band centres.
    """
    sigma = xr.concat([sigma_radial, sigma_axial], dim="component").assign_coords(
        component=["radial", "axial"])
    sigma = sigma.sel(n=mean_square["n"].values).assign_coords(band=mean_square["band"].values)
    area = xr.DataArray([areas["radial"], areas["axial"]], dims="component",
                        coords={"component": ["radial", "axial"]})
    return rho0 * c0 * sigma * area * mean_square.sel(component=["radial", "axial"])


def modal_power(cross_spectrum: xr.DataArray, resistance: xr.DataArray, n_values
                ) -> xr.DataArray:
    """W_n = 2 Re tr(R_n M_n) (model, n, band, component ``total``) in W for |n| in
    ``n_values``, from the packed upper triangles of M (response variable
    ``modal_velocity_cross_spectrum``: the elements (pair_mode, pair_mode2) of |n| = pair_n)
    and R (n, band, mode, mode2) at the band centres: tr(R M) = Σ_ij R_ji M_ij, with
    M_ji = conj(M_ij) for the elements below the diagonal."""
    m = cross_spectrum.transpose("model", "band", "pair").values
    n_of, i, j = (cross_spectrum[c].values for c in ("pair_n", "pair_mode", "pair_mode2"))
    res = resistance.transpose("n", "band", "mode", "mode2")

    def position(dim, values):               # a dimension without coordinate: by position
        return res.indexes[dim].get_indexer(values) if dim in res.indexes else np.asarray(values)

    n_pos, i_pos, j_pos = position("n", n_of), position("mode", i), position("mode2", j)
    if np.any(n_pos < 0) or np.any(i_pos < 0) or np.any(j_pos < 0):
        raise ValueError("radiation: the radiation resistance lacks modes or harmonics of the "
                         "response's cross-spectra; rebuild radiation.nc from the same modes.nc")
    r = res.values
    off_diagonal = (i != j)[None, :]
    term = r[n_pos, :, j_pos, i_pos].T * m + np.where(
        off_diagonal, r[n_pos, :, i_pos, j_pos].T * np.conj(m), 0.0)   # (model, band, pair)
    per_n = (np.asarray(n_of)[:, None] == np.asarray(n_values)[None, :]).astype(float)
    w = 2.0 * (term.real @ per_n)                                   # (model, band, n)
    return xr.DataArray(w.transpose(0, 2, 1)[..., None], dims=("model", "n", "band",
                                                               "component"),
                        coords={"model": cross_spectrum["model"].values, "n": n_values,
                                "band": cross_spectrum["band"].values,
                                "component": ["total"]})


def overall_bands(response: xr.Dataset) -> np.ndarray:
    """Bands in the overall level: those the response's frequency rule covers whole
    (``band_in_grid``; the adaptive rule covers every analysis band, the uniform grid may
    leave the end bands partly outside)."""
    return response["band_in_grid"].values.astype(bool)


def a_weighted_overall(power_band: xr.DataArray, band_centre, include) -> xr.DataArray:
    """LWA (dB re 1e-12 W): energetic sum over the ``include``d bands of A-weighted band power."""
    gain = xr.DataArray(10.0 ** (bands.a_weighting(band_centre) / 10.0) * np.asarray(include),
                        dims="band", coords={"band": power_band["band"].values})
    return level_db((power_band * gain).sum("band"))


def swl_dataset(responses: Sequence[xr.Dataset], radiation: xr.Dataset, radiation_params: Mapping,
                frequency_params: Mapping, areas: Mapping[str, float] | None = None,
                wheel: str | None = None) -> xr.Dataset:
    """SWL per (model, speed_kmh, band, n, component), band totals, LWA and differences.

    ``responses``: response datasets of one wheel (one per speed); ``radiation``: radiation.nc
    or a user efficiency table (sigma_radial/axial on (n, frequency)); ``areas``: S_radial and
    S_axial (default: the response attributes, i.e. modes.nc).
    """
    model_kind = radiation_params.get("model", "efficiency")
    if model_kind not in ("efficiency", "modal"):
        raise ValueError(f"radiation.model: '{model_kind}' unknown; use efficiency or modal")
    rho0 = float(radiation_params.get("air_density", 1.2))
    c0 = float(radiation_params.get("sound_speed", 343.0))
    if not responses:
        raise ValueError("swl: no response datasets (config study.speeds_kmh is empty)")
    responses = sorted(responses, key=lambda r: r.attrs["speed_kmh"])
    first = responses[0]
    centres = first["band_centre"].values
    n_needed = first["n"].values
    have = radiation["n"].values
    if not set(n_needed) <= set(have):
        raise ValueError(f"radiation: harmonics {sorted(set(n_needed) - set(have))} missing "
                         "(config harmonics.max must match radiation.nc); rebuild radiation.nc")
    speeds = [float(r.attrs["speed_kmh"]) for r in responses]
    speed = xr.DataArray(speeds, dims="speed_kmh", name="speed_kmh")
    if any(not np.array_equal(r["band"].values, first["band"].values) for r in responses):
        raise ValueError("response: the speeds' datasets have different bands; rerun the "
                         "response stage with one config")
    if model_kind == "efficiency":
        ar = areas or {"radial": first.attrs["S_radial"], "axial": first.attrs["S_axial"]}
        if areas is None and any(r.attrs["S_radial"] != ar["radial"]
                                 or r.attrs["S_axial"] != ar["axial"] for r in responses):
            raise ValueError("response: the speeds' datasets have different surface areas "
                             "(S_radial, S_axial); rerun the response stage from one modes.nc")
        # every speed at once: the same element-wise products as one speed at a time
        mean_square = first["mean_square_velocity"].expand_dims(speed_kmh=speeds).copy(
            data=np.stack([r["mean_square_velocity"].values for r in responses]))
        power = efficiency_power(mean_square,
                                 at_band_centres(radiation["sigma_radial"], centres),
                                 at_band_centres(radiation["sigma_axial"], centres), ar, rho0, c0)
        power = power.assign_coords(speed_kmh=speed)
    else:
        if any("modal_velocity_cross_spectrum" not in r for r in responses):
            raise ValueError("response: no modal_velocity_cross_spectrum; rerun the response "
                             "stage with radiation.model: modal")
        resistance = at_band_centres(radiation["radiation_resistance"], centres)
        power = xr.concat([modal_power(r["modal_velocity_cross_spectrum"], resistance,
                                       n_needed) for r in responses], dim=speed)
    power = power.transpose("model", "speed_kmh", "band", "n", "component")
    band_power = power.sum(("n", "component"))
    # C order, as it is read back from swl.nc: LWA summed from the stored band powers (the
    # total-noise stage's wheel source) is then the same bit for bit
    band_power = band_power.copy(data=np.ascontiguousarray(band_power.values))
    include = overall_bands(first)
    lwa = a_weighted_overall(band_power, centres, include)
    ds = xr.Dataset(coords={
        "model": power["model"].values,
        "speed_kmh": ("speed_kmh", speeds, {"units": "km/h", "long_name": "train speed"}),
        "band": ("band", first["band"].values, first["band"].attrs),
        "band_centre": ("band", centres, {"units": "Hz", "long_name": "exact band centre"}),
        "n": ("n", n_needed, first["n"].attrs),
        "component": power["component"].values,
    })
    ds["sound_power"] = (power.dims, power.values, {
        "units": "W", "long_name": f"sound power per band, nodal diameter and component "
        f"({'eq. 36' if model_kind == 'efficiency' else 'modal radiation resistance'})"})
    ds["swl"] = (power.dims, level_db(power.values), {
        "units": "dB re 1e-12 W", "long_name": "sound power level per band, n and component"})
    ds["sound_power_band"] = (band_power.dims, band_power.values, {
        "units": "W", "long_name": "sound power per band (all n, components)"})
    ds["swl_band"] = (band_power.dims, level_db(band_power.values), {
        "units": "dB re 1e-12 W", "long_name": "sound power level per band (all n, components)"})
    ds["lwa"] = (lwa.dims, lwa.values, {
        "units": "dB(A) re 1e-12 W", "long_name": "overall A-weighted sound power level"})
    ds["band_in_overall"] = ("band", include.astype(np.int8), {
        "units": "1", "long_name": "band included in the overall level (covered whole by the "
        "frequency rule)"})
    if REFERENCE_MODEL in ds["model"].values:
        ref = ds.sel(model=REFERENCE_MODEL)
        ds["swl_band_difference"] = (band_power.dims,
                                     (ds["swl_band"] - ref["swl_band"]).transpose(
                                         *band_power.dims).values, {
            "units": "dB", "long_name": f"swl_band minus that of {REFERENCE_MODEL}"})
        ds["lwa_difference"] = (lwa.dims, (ds["lwa"] - ref["lwa"]).transpose(*lwa.dims).values,
                                {"units": "dB", "long_name": f"lwa minus that of "
                                 f"{REFERENCE_MODEL}"})
    ds.attrs.update(radiation_model=model_kind, air_density=rho0, sound_speed=c0,
                    frequency_rule=str(first.attrs.get("frequency_rule", "uniform")),
                    level_floor_db=LEVEL_FLOOR_DB,
                    overall="energetic sum of the A-weighted bands that the frequency rule "
                            "covers whole (band_in_overall)")
    for name, values in track_velocities(responses, power["model"].values).items():
        ds[name] = values
    if wheel is not None:
        ds.attrs["wheel"] = wheel
    return ds


#: the responses' track vibration, carried in swl.nc for the total-noise stage
TRACK_VELOCITIES = ("rail_integrated_mean_square_velocity", "sleeper_summed_mean_square_velocity")


def track_velocities(responses: Sequence[xr.Dataset], models) -> dict[str, xr.DataArray]:
    """The rail's ∫⟨v²⟩dx (model, speed_kmh, band, direction) and the sleepers' Σ⟨v²⟩
    (model, speed_kmh, band) of one wheel's response datasets (sorted by speed), every speed
    stacked at once; empty if a response lacks them (responses of the wheel alone)."""
    if any(name not in r for r in responses for name in TRACK_VELOCITIES):
        return {}
    speeds = [float(r.attrs["speed_kmh"]) for r in responses]
    out = {}
    for name in TRACK_VELOCITIES:
        first = responses[0][name].sel(model=models)
        dims = ("model", "band", *[d for d in first.dims if d not in ("model", "band")])
        values = np.stack([r[name].sel(model=models).transpose(*dims).values
                           for r in responses], axis=1)
        out[name] = xr.DataArray(values, dims=(dims[0], "speed_kmh", *dims[1:]),
                                 coords={"speed_kmh": speeds,
                                         **{d: first[d].values for d in dims[2:]}},
                                 attrs={**first.attrs, "long_name": first.attrs.get(
                                     "long_name", name.replace("_", " "))
                                     + " (the response stage's, per speed)"})
    return out


def study_dataset(per_wheel: Mapping[str, xr.Dataset]) -> xr.Dataset:
    """Study-level SWL: the wheels' datasets concatenated along ``wheel``."""
    names = list(per_wheel)
    parts = [per_wheel[w].drop_vars("band_in_overall") for w in names]
    ds = xr.concat(parts, dim=xr.DataArray(names, dims="wheel", name="wheel"),
                   join="outer", combine_attrs="drop_conflicts")
    ds["band_in_overall"] = per_wheel[names[0]]["band_in_overall"]
    return ds


def overall_table(study: xr.Dataset):
    """Rows (wheel, model, speed_kmh, LWA) as a pandas DataFrame."""
    df = study["lwa"].to_dataframe(name="LWA").reset_index()
    return df[["wheel", "model", "speed_kmh", "LWA"]].round({"LWA": 3})


def difference_table(study: xr.Dataset):
    """Rows (wheel, model, speed_kmh, LWA, LWA_eulerian, difference_dB) for every model."""
    df = study["lwa"].to_dataframe(name="LWA").reset_index()
    ref = study["lwa"].sel(model=REFERENCE_MODEL).to_dataframe(name="LWA_eulerian").reset_index()
    df = df.merge(ref[["wheel", "speed_kmh", "LWA_eulerian"]], on=["wheel", "speed_kmh"])
    df["difference_dB"] = df["LWA"] - df["LWA_eulerian"]
    return df[["wheel", "model", "speed_kmh", "LWA", "LWA_eulerian", "difference_dB"]].round(3)
