"""Total rolling noise (rollnoise.total): wheel + rail + sleeper sound power of one contact.

Synthetic response datasets (random positive band velocities of the shape the response stage
writes), the wheel's swl.nc from the sound-power stage's own function, and a synthetic
rail_radiation.nc with the BEM stage's variables."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
import yaml

from rollnoise import bands, datasets, soundpower, total, track
from rollnoise.config import ConfigError
from workflow_helpers import ROOT

MODELS = ["nonrotating", "eulerian"]
SPEEDS = [80.0, 160.0]
TRACK = {**yaml.safe_load((ROOT / "config/config.yaml").read_text())["track"]}
RADIATION = {"model": "efficiency", "air_density": 1.2, "sound_speed": 343.0}


def _bands():
    return bands.third_octave_bands(50.0, 5000.0)


def _response(speed, rng, rail_scale=1.0, sleeper_scale=1.0):
    b = _bands()
    nb = b["nominal"].size
    coords = {"model": MODELS, "n": [0, 1, 2], "band": b["nominal"],
              "band_centre": ("band", b["centre"]), "component": ["radial", "axial"],
              "direction": ["vertical", "lateral"]}
    ms = 10.0 ** rng.uniform(-9, -5, (2, 3, nb, 2))
    rail = rail_scale * 10.0 ** rng.uniform(-8, -4, (2, nb, 2))
    sleeper = sleeper_scale * 10.0 ** rng.uniform(-9, -5, (2, nb))
    return xr.Dataset({
        "mean_square_velocity": (("model", "n", "band", "component"), ms, {"units": "m2 s-2"}),
        "rail_integrated_mean_square_velocity": (("model", "band", "direction"), rail,
                                                 {"units": "m3 s-2"}),
        "sleeper_summed_mean_square_velocity": (("model", "band"), sleeper, {"units": "m2 s-2"}),
        "band_in_grid": ("band", np.ones(nb, np.int8)),
    }, coords=coords, attrs={"speed_kmh": speed, "S_radial": 0.05, "S_axial": 0.6})


def _wheel_radiation():
    b = _bands()
    sigma = np.clip((b["centre"] / 2000.0) ** 2, 0, 1)
    return xr.Dataset({
        "sigma_radial": (("n", "frequency"), np.tile(sigma, (3, 1))),
        "sigma_axial": (("n", "frequency"), np.tile(0.5 * sigma, (3, 1)))},
        coords={"n": [0, 1, 2], "frequency": b["centre"]})


def _rail_radiation(wavenumber_ratio=False):
    b = _bands()
    f = b["centre"]
    sigma = np.stack([np.clip((f / 800.0) ** 2, 0, 1.1), np.clip((f / 1200.0) ** 2, 0, 1.1)])
    coords = {"direction": ["vertical", "lateral"], "frequency": f}
    if wavenumber_ratio:
        beta = np.array([0.0, 0.2, 0.4, 0.6, 0.8, 0.9, 0.95, 1.01, 1.5, 3.0])
        coords["wavenumber_ratio"] = beta
        data = sigma[:, :, None] * (1.0 + beta)[None, None, :]
        eff = (("direction", "frequency", "wavenumber_ratio"), data)
    else:
        eff = (("direction", "frequency"), sigma)
    return xr.Dataset({"radiation_efficiency": (*eff, {"units": "1"}),
                       "radiating_width": ("direction", [0.15, 0.07], {"units": "m"})},
                      coords=coords)


TRACK_PARAMS = {**TRACK, "sleeper_radiation": {"length": 1.25, "width": 0.25}}


def _study(seed=0, **scales):
    rng = np.random.default_rng(seed)
    responses = [_response(v, rng, **scales) for v in SPEEDS]
    swl = soundpower.swl_dataset(responses, _wheel_radiation(), RADIATION, {}, wheel="w")
    return swl, responses


def _total(seed=0, rail_radiation=None, **scales):
    swl, responses = _study(seed, **scales)
    ds = total.total_swl_dataset({"w": swl}, rail_radiation if rail_radiation is not None
                                 else _rail_radiation(), TRACK_PARAMS, RADIATION)
    return ds, swl, responses


def test_total_swl_total_is_the_energy_sum():
    ds, _, _ = _total()
    p = ds["sound_power"]
    parts = p.sel(source="wheel") + p.sel(source="rail") + p.sel(source="sleeper")
    np.testing.assert_array_equal(p.sel(source="total").values, parts.values)
    level = 10 * np.log10(sum(10 ** (ds["swl"].sel(source=s) / 10)
                              for s in ("wheel", "rail", "sleeper")))
    np.testing.assert_allclose(ds["swl"].sel(source="total"), level, rtol=0, atol=1e-10)
    assert set(ds["lwa"].dims) == {"wheel", "model", "speed_kmh", "source"}
    assert ds["sound_power"].dims == ("wheel", "model", "speed_kmh", "band", "source")


def test_total_swl_rail_and_sleeper_follow_their_formulas():
    """W_rail = ρ0c0 Σ_d σ_d b_d ∫⟨v_d²⟩dx and W_sleeper = ρ0c0 σ_s S Σ⟨v²⟩, written out."""
    ds, _, responses = _total()
    rr = _rail_radiation()
    resp = responses[1]
    rho_c = 1.2 * 343.0
    sigma = rr["radiation_efficiency"].values                        # (direction, band)
    width = rr["radiating_width"].values
    v = resp["rail_integrated_mean_square_velocity"].sel(model="eulerian").values
    expect = rho_c * (sigma.T * width * v).sum(axis=1)
    got = ds["sound_power"].sel(wheel="w", model="eulerian", speed_kmh=160.0, source="rail")
    np.testing.assert_allclose(got, expect, rtol=1e-13)
    centres = _bands()["centre"]
    from rollnoise import rail
    sigma_s = rail.piston_radiation_efficiency(centres, 1.25, 0.25)
    s = resp["sleeper_summed_mean_square_velocity"].sel(model="eulerian").values
    got = ds["sound_power"].sel(wheel="w", model="eulerian", speed_kmh=160.0, source="sleeper")
    np.testing.assert_allclose(got, rho_c * sigma_s * 1.25 * 0.25 * s, rtol=1e-13)


def test_total_swl_source_switched_off_drops_out():
    ds, _, _ = _total(rail_scale=0.0)
    p = ds["sound_power"]
    assert np.all(p.sel(source="rail") == 0)
    assert np.all(ds["swl"].sel(source="rail") == soundpower.LEVEL_FLOOR_DB)
    np.testing.assert_array_equal(p.sel(source="total"),
                                  p.sel(source="wheel") + p.sel(source="sleeper"))
    quiet, _, _ = _total(rail_scale=0.0, sleeper_scale=0.0)
    np.testing.assert_array_equal(quiet["sound_power"].sel(source="total"),
                                  quiet["sound_power"].sel(source="wheel"))
    np.testing.assert_array_equal(quiet["lwa"].sel(source="total"),
                                  quiet["lwa"].sel(source="wheel"))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_total_swl_lwa_of_the_total_is_at_least_each_source(seed):
    ds, _, _ = _total(seed)
    lwa = ds["lwa"]
    for s in ("wheel", "rail", "sleeper"):
        assert np.all(lwa.sel(source="total") >= lwa.sel(source=s))
    # and at most the sum of three equal sources (+4.77 dB) above the loudest
    loudest = lwa.sel(source=["wheel", "rail", "sleeper"]).max("source")
    assert np.all(lwa.sel(source="total") <= loudest + 10 * np.log10(3) + 1e-9)


def test_total_swl_wheel_source_equals_the_wheel_swl_bit_for_bit(tmp_path):
    swl, responses = _study(3)
    path = datasets.write(swl, tmp_path / "swl.nc")
    swl = datasets.read(path)
    ds = total.total_swl_dataset({"w": swl}, _rail_radiation(), TRACK_PARAMS, RADIATION)
    wheel = ds.sel(wheel="w", source="wheel")
    np.testing.assert_array_equal(
        wheel["sound_power"].transpose("model", "speed_kmh", "band").values,
        swl["sound_power_band"].transpose("model", "speed_kmh", "band").values)
    np.testing.assert_array_equal(wheel["lwa"].transpose("model", "speed_kmh").values,
                                  swl["lwa"].transpose("model", "speed_kmh").values)
    np.testing.assert_array_equal(wheel["swl"].transpose("model", "speed_kmh", "band").values,
                                  swl["swl_band"].transpose("model", "speed_kmh", "band").values)
    np.testing.assert_array_equal(
        ds["lwa_difference"].sel(wheel="w", source="wheel").transpose("model", "speed_kmh"),
        swl["lwa_difference"].transpose("model", "speed_kmh"))
    out = datasets.write(ds, tmp_path / "total_swl.nc")      # labels and finiteness checked
    assert datasets.read(out)["sound_power"].attrs["units"] == "W"


def test_total_swl_every_variable_has_units_and_long_name():
    ds, _, _ = _total()
    datasets.check_labels(ds, "total_swl")
    datasets.check_finite(ds, "total_swl")


def test_total_swl_rail_efficiency_at_the_least_decaying_waves_ratio():
    """σ(β) = σ0 (1 + β) in the synthetic dataset (linear, so linear interpolation is exact):
    the stage must read it at the β of the track's least-decaying wave, held above the largest
    tabulated β < 1 (0.95) and 0 for a subsonic wave (β ≥ 1)."""
    ds, _, _ = _total(rail_radiation=_rail_radiation(wavenumber_ratio=True))
    centres = _bands()["centre"]
    plain = _rail_radiation()["radiation_efficiency"].values
    for i, d in enumerate(("vertical", "lateral")):
        beta = total.least_decaying_wavenumber_ratio(centres, TRACK, d, 343.0)
        expect = np.where(beta < 1, plain[i] * (1 + np.minimum(beta, 0.95)), 0.0)
        assert (beta < 1).any() and (beta >= 1).any()     # both cases are exercised
        np.testing.assert_allclose(ds["rail_radiation_efficiency"].sel(direction=d), expect,
                                   rtol=1e-12)
        np.testing.assert_allclose(ds["rail_wavenumber_ratio"].sel(direction=d), beta)


def test_total_swl_wavenumber_ratio_is_the_least_decaying_wave():
    f = np.geomspace(50, 5000, 30)
    for d in ("vertical", "lateral"):
        beta = total.least_decaying_wavenumber_ratio(f, TRACK, d, 343.0)
        k, _ = track.direction_waves(f, TRACK, d)
        # the wave read decays least: its decay is track.wave_decay_rate
        chosen = np.where(np.isclose(np.abs(k[0].real) / (2 * np.pi * f / 343.0), beta),
                          np.abs(k[0].imag), np.abs(k[1].imag))
        np.testing.assert_allclose(20 * np.log10(np.e) * chosen,
                                   track.wave_decay_rate(f, TRACK, d), rtol=1e-12)
        # the rail's bending wave is supersonic above its coincidence frequency
        # f_c = (c0²/2π) √(ρA/EI) (57 Hz vertical, 140 Hz lateral): β < 1 there
        ei = TRACK[d]["rail_bending_stiffness"]
        f_c = 343.0**2 / (2 * np.pi) * np.sqrt(TRACK["rail_mass_per_length"] / ei)
        assert np.all(beta[f > 2 * f_c] < 1) and np.all(beta[f < f_c / 2] > 1)


def test_total_swl_rejects_a_bad_sleeper_face():
    with pytest.raises(ConfigError, match="track.sleeper_radiation.width"):
        total.check_sleeper_radiation({"sleeper_radiation": {"length": 1.25, "width": 0}})
    with pytest.raises(ConfigError, match="track.sleeper_radiation is missing"):
        total.check_sleeper_radiation({})


def test_total_swl_needs_the_track_velocities():
    """swl.nc carries the responses' track vibration; without it the total stage names the
    variable and the stage to rerun."""
    _, responses = _study()
    stripped = [r.drop_vars("sleeper_summed_mean_square_velocity") for r in responses]
    swl = soundpower.swl_dataset(stripped, _wheel_radiation(), RADIATION, {}, wheel="w")
    assert not set(soundpower.TRACK_VELOCITIES) & set(swl.data_vars)
    with pytest.raises(ValueError, match="sleeper_summed_mean_square_velocity.*rule swl"):
        total.total_swl_dataset({"w": swl}, _rail_radiation(), TRACK_PARAMS, RADIATION)


def test_swl_carries_the_track_velocities_of_every_speed():
    """swl.nc holds each response's rail and sleeper velocities unchanged, per speed (the
    responses given out of speed order), with their units."""
    _, responses = _study(5)
    swl = soundpower.swl_dataset(responses[::-1], _wheel_radiation(), RADIATION, {}, wheel="w")
    for r in responses:
        for name in soundpower.TRACK_VELOCITIES:
            np.testing.assert_array_equal(
                swl[name].sel(speed_kmh=r.attrs["speed_kmh"]).transpose(*r[name].dims).values,
                r[name].values)
            assert swl[name].attrs["units"] == r[name].attrs["units"]
    assert swl["rail_integrated_mean_square_velocity"].dims == ("model", "speed_kmh", "band",
                                                                "direction")


def test_total_swl_figures_and_report_section(tmp_path):
    """The figure functions run on a study without the TWINS speeds (they fall back to its
    own) and the report's section quotes total_swl.nc's numbers."""
    import matplotlib

    matplotlib.use("Agg")
    from rollnoise.plots import total as plots_total
    from rollnoise.reports import results as results_report

    ds, _, _ = _total()
    for k, fig in enumerate([plots_total.plot_total_spectra(ds, "w"),
                             plots_total.plot_total_spectra(ds, "w", a_weighted=False),
                             plots_total.plot_total_difference_vs_speed(ds)]):
        fig.savefig(tmp_path / f"{k}.png", dpi=40)
        assert (tmp_path / f"{k}.png").stat().st_size > 1000
    text = "\n".join(results_report.total_section(ds))
    assert "## Total rolling noise" in text
    lwa = ds["lwa"].sel(wheel="w", model="eulerian", speed_kmh=80.0)
    row = next(line for line in text.splitlines() if line.startswith("| w | rail |"))
    assert f"{float(lwa.sel(source='rail')):.1f}" in row
    d = ds["lwa_difference"].sel(wheel="w", model="nonrotating", speed_kmh=80.0)
    row = next(line for line in text.splitlines() if "non-rotating − Eulerian" in line)
    assert f"{float(d.sel(source='wheel')):+.2f} → {float(d.sel(source='total')):+.2f}" in row


def test_total_swl_rotation_effect_fraction():
    ds, _, _ = _total()
    frac = total.rotation_effect_fraction(ds, "nonrotating", "w")
    d = ds["lwa_difference"].sel(wheel="w", model="nonrotating")
    np.testing.assert_allclose(frac, d.sel(source="total") / d.sel(source="wheel"))
    # with the same track vibration for both models the track adds the same power to each:
    # the total's difference is smaller than the wheel's and of the same sign
    _, responses = _study()
    same = []
    for r in responses:
        r = r.copy(deep=True)
        for name in ("rail_integrated_mean_square_velocity",
                     "sleeper_summed_mean_square_velocity"):
            r[name].loc[{"model": "nonrotating"}] = r[name].sel(model="eulerian")
        same.append(r)
    swl = soundpower.swl_dataset(same, _wheel_radiation(), RADIATION, {}, wheel="w")
    ds = total.total_swl_dataset({"w": swl}, _rail_radiation(), TRACK_PARAMS, RADIATION)
    d = ds["lwa_difference"].sel(wheel="w", model="nonrotating")
    frac = total.rotation_effect_fraction(ds, "nonrotating", "w")
    assert np.all((frac >= 0) & (frac <= 1)), frac.values


@pytest.mark.workflow
@pytest.mark.slow
def test_total_swl_tiny_study_produces_the_dataset_figures_and_report(tiny_study):
    repo, _ = tiny_study
    ds = datasets.read(repo / "results/total_swl.nc")
    swl = datasets.read(repo / "results/straight_web/swl.nc")
    assert list(ds["source"].values) == list(total.SOURCES)
    wheel = ds.sel(wheel="straight_web", source="wheel")
    np.testing.assert_array_equal(wheel["lwa"].transpose("model", "speed_kmh"),
                                  swl["lwa"].transpose("model", "speed_kmh"))
    np.testing.assert_array_equal(wheel["swl"].transpose("model", "speed_kmh", "band"),
                                  swl["swl_band"].transpose("model", "speed_kmh", "band"))
    for name in ("total_swl_spectra_straight_web", "total_lwa_difference_vs_speed"):
        assert (repo / f"results/figures/{name}.png").stat().st_size > 10_000, name
    text = (repo / "results/results.md").read_text()
    section = text[text.index("## Total rolling noise"):]
    v = float(ds["speed_kmh"][0])
    lwa = ds["lwa"].sel(wheel="straight_web", model="eulerian", speed_kmh=v)
    for source in total.SOURCES:
        row = next(line for line in section.splitlines()
                   if line.startswith(f"| straight_web | {source} |"))
        assert f"{float(lwa.sel(source=source)):.1f}" in row, (source, row)
    assert "non-rotating − Eulerian" in section
