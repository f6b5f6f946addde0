import numpy as np
import pytest

from rollnoise import bands


def test_nominal_labels_10hz_to_10khz():
    expected = [10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80, 100, 125, 160, 200, 250, 315, 400,
                500, 630, 800, 1000, 1250, 1600, 2000, 2500, 3150, 4000, 5000, 6300, 8000, 10000]
    b = bands.third_octave_bands(10, 10000)
    np.testing.assert_array_equal(b["nominal"], expected)
    # IEC 61260-1 base 10: f_m = 1000 * 10^(x/10), edges f_m 10^(±1/20), contiguous
    x = np.arange(-20, 11)
    np.testing.assert_allclose(b["centre"], 1000 * 10.0 ** (x / 10), rtol=1e-14)
    np.testing.assert_allclose(b["upper"][:-1], b["lower"][1:], rtol=1e-14)
    np.testing.assert_allclose(b["upper"] / b["lower"], 10 ** 0.1, rtol=1e-14)
    # every nominal label lies within 2 % of the exact centre
    np.testing.assert_allclose(b["nominal"], b["centre"], rtol=0.02)


def test_a_weighting_reference_values():
    # IEC 61672-1 Table 3 (rounded to 0.1 dB)
    np.testing.assert_allclose(bands.a_weighting([100.0, 1000.0, 10000.0]), [-19.1, 0.0, -2.5],
                               atol=0.05)
    assert abs(bands.a_weighting(1000.0)) < 1e-3


@pytest.mark.parametrize("step", [0.1, 0.37])
def test_band_integration_conserves_energy_and_splits_bins(step):
    rng = np.random.default_rng(3)
    f = bands.frequency_grid(10.0, 10000.0, step)
    density = rng.random((2, f.size))
    b = bands.third_octave_bands(12.5, 8000)
    energy = bands.integrate_bands(density, f, b["lower"], b["upper"])
    # independent reference: exact integral of the piecewise-constant density between the
    # outer band edges, from the cumulative integral at bin edges
    edges = np.concatenate([[f[0] - step / 2], f + step / 2])
    cumulative = np.concatenate([np.zeros((2, 1)), np.cumsum(density * step, axis=1)], axis=1)
    total = np.array([np.interp(b["upper"][-1], edges, c) - np.interp(b["lower"][0], edges, c)
                      for c in cumulative])
    np.testing.assert_allclose(energy.sum(axis=1), total, rtol=1e-10)
    # each band: same reference band by band
    per_band = np.array([np.interp(b["upper"], edges, c) - np.interp(b["lower"], edges, c)
                         for c in cumulative])
    np.testing.assert_allclose(energy, per_band, rtol=1e-10)


def test_band_integration_of_chunks_adds_up():
    f = bands.frequency_grid(10.0, 2000.0, 0.1)
    density = np.cos(f) ** 2
    b = bands.third_octave_bands(12.5, 1600)
    whole = bands.integrate_bands(density, f, b["lower"], b["upper"])
    parts = sum(bands.integrate_bands(density[s], f[s], b["lower"], b["upper"])
                for s in (slice(0, 7777), slice(7777, None)))
    np.testing.assert_allclose(parts, whole, rtol=1e-12)


def test_band_integration_rejects_non_uniform_grid():
    with pytest.raises(ValueError, match="uniform"):
        bands.band_weights(np.array([1.0, 2.0, 4.0]), [1.0], [2.0])
