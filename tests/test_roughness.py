"""Roughness: ISO 3095 limit, CSV input errors, energy-conserving conversion to frequency."""

import numpy as np
import pytest
import yaml

from rollnoise import bands, roughness
from rollnoise.config import ConfigError

ROUGHNESS = yaml.safe_load(open("config/config.yaml"))["roughness"]


def test_iso3095_limit_on_its_own_bands():
    ds = roughness.roughness_spectrum(ROUGHNESS)
    on = ds.sel(wavelength_band=[0.4, 0.1, 0.01, 0.00315], method="nearest")
    np.testing.assert_allclose(on.level_db, [17.1, 4.9, -8.0, -11.0], atol=1e-9)
    # constant extrapolation beyond 40 cm and below 0.315 cm
    assert float(ds.level_db.sel(wavelength_band=2.0)) == pytest.approx(17.1)
    assert float(ds.level_db.sel(wavelength_band=1e-3)) == pytest.approx(-11.0)
    assert ds.level_db.attrs["units"] == "dB re 1 um"


def test_slope_extrapolation_continues_end_segment():
    wavelength, level = roughness.iso3095_limit()
    centres = bands.exact_centres(bands.band_index([0.8, 1.6e-3], 1.0), 1.0)
    out = roughness.band_levels(wavelength, level, centres, "slope")
    # end segments: 0.315 -> 0.4 m: +2.1 dB per band; 0.315 -> 0.4 cm: +0.6 dB per band
    np.testing.assert_allclose(out, [17.1 + 3 * 2.1, -11.0 - 3 * 0.6], atol=1e-9)
    with pytest.raises(ConfigError, match="roughness.extrapolation"):
        roughness.band_levels(wavelength, level, [0.8], "none")


@pytest.mark.parametrize("speed_kmh", [10.0, 80.0, 160.0, 350.0, 500.0, 123.4])
def test_frequency_density_conserves_band_energy(speed_kmh):
    speed = speed_kmh / 3.6
    f = bands.frequency_grid(10.0, 10000.0, 0.1)
    ds = roughness.roughness_spectrum(ROUGHNESS)
    lower, upper = ds.wavelength_lower.values, ds.wavelength_upper.values
    density = roughness.frequency_density(f, speed, lower, upper, ds.mean_square.values)
    assert np.all(density >= 0)
    # integrate back over each mapped band V/λ_upper < f ≤ V/λ_lower (bins by their centre)
    inside = (f[None, :] > speed / upper[:, None]) & (f[None, :] <= speed / lower[:, None])
    energy = (inside * density[None, :]).sum(axis=1) * 0.1
    full = (speed / upper > f[0]) & (speed / lower < f[-1])  # mapped band wholly on the grid
    assert full.sum() >= 10
    np.testing.assert_allclose(energy[full], ds.mean_square.values[full], rtol=1e-10)
    # and the density is r²/bandwidth to within one bin of the band edges
    width = speed / lower - speed / upper
    centre_bins = np.abs(f - np.sqrt(speed**2 / (lower * upper))[:, None]).argmin(axis=1)
    np.testing.assert_allclose(density[centre_bins[full]],
                               ds.mean_square.values[full] / width[full], rtol=0.1 / 2.0)


def test_energetic_sum_of_components(tmp_path):
    path = tmp_path / "wheel.csv"
    path.write_text("wavelength_m,level_db\n0.001,-11.0\n0.5,17.1\n")
    params = dict(ROUGHNESS, wheel_file=str(path))
    ds = roughness.roughness_spectrum(params)
    np.testing.assert_allclose(
        10 ** (ds.level_db / 10), 10 ** (ds.level_main_db / 10) + 10 ** (ds.level_wheel_db / 10),
        rtol=1e-12)
    # equal spectra add 3.01 dB
    same = roughness.energetic_sum(np.array([1.0, -5.0]), np.array([1.0, -5.0]))
    np.testing.assert_allclose(same, np.array([1.0, -5.0]) + 10 * np.log10(2), rtol=1e-12)


@pytest.mark.parametrize("text, message", [
    ("wavelength_m,level_db\n0.01,1.0\n0.01,2.0\n",
     r"roughness.file = .*bad.csv: row 3, column wavelength_m: 0.01 is not larger"),
    ("wavelength_m,level_db\n0.02,1.0\n0.01,2.0\n",
     r"roughness.file = .*bad.csv: row 3, column wavelength_m: 0.01 is not larger"),
    ("wavelength_m,level_db\n0.01,1.0\n0.02,abc\n",
     r"roughness.file = .*bad.csv: row 3, column level_db: 'abc' is not a number"),
    ("lambda,L\n0.01,1.0\n0.02,2.0\n", r"row 1 must be the header"),
    ("wavelength_m,level_db\n0.01,1.0,3\n0.02,2.0\n", r"row 2 has 3 cells"),
])
def test_bad_csv_names_file_row_and_column(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ConfigError, match=message):
        roughness.roughness_spectrum(dict(ROUGHNESS, spectrum="file", file=str(path)))


def test_missing_file_and_coverage_errors(tmp_path):
    with pytest.raises(ConfigError, match="roughness.file is null"):
        roughness.roughness_spectrum(dict(ROUGHNESS, spectrum="file", file=None))
    with pytest.raises(ConfigError, match="cannot read"):
        roughness.read_spectrum_csv(tmp_path / "none.csv")
    with pytest.raises(ConfigError, match="roughness.wavelength_min_m"):
        roughness.check_wavelength_coverage(
            ROUGHNESS, {"min_hz": 10.0, "max_hz": 20000.0}, [5.0, 500.0])
    roughness.check_wavelength_coverage(ROUGHNESS, {"min_hz": 10.0, "max_hz": 10000.0},
                                        [10.0, 500.0])
