"""Contact validation: Hertz (PHYSICS.md reference values, circular limit) and contact filter."""

import copy

import numpy as np
import pytest
import yaml

from rollnoise import bands, contact
from rollnoise.config import ConfigError

CONFIG = yaml.safe_load(open("config/config.yaml"))
CONTACT, MATERIAL = CONFIG["contact"], CONFIG["material"]


def test_hertz_ellipse_matches_physics_md_reference():
    h = contact.wheel_rail_hertz(CONTACT, MATERIAL)
    reference = {"a": 5.531e-3, "b": 4.318e-3, "approach": 66.25e-6, "peak_pressure": 0.999e9}
    for name, value in reference.items():
        assert abs(getattr(h, name) / value - 1) < 0.005, name
    assert abs(h.stiffness / 1.132e9 - 1) < 0.005
    # Hertz load balance P = (2/3) π a b p0 holds by construction; the pressure integral of the
    # DPRS bed must reproduce it (cells over the patch)
    x, y, w = contact.spring_bed(h, 801)
    assert abs(w.sum() / h.stiffness - 1) < 1e-3


def test_lateral_contact_values():
    h = contact.wheel_rail_hertz(CONTACT, MATERIAL)
    k_t = contact.lateral_contact_stiffness(h, MATERIAL)
    assert abs(k_t / 0.93e9 - 1) < 0.01  # PHYSICS.md ≈ 0.93e9 N/m
    ds = contact.contact_mobilities([100.0, 1000.0], CONTACT, MATERIAL)
    y = contact.contact_mobility_from_dataset(ds, 200.0)
    g = MATERIAL["youngs_modulus"] / (2 * (1 + MATERIAL["poisson_ratio"]))
    c_y = g * h.a * h.b * CONTACT["creep_coefficient_c22"] / (200 / 3.6)
    omega = 2 * np.pi * np.array([100.0, 1000.0])
    np.testing.assert_allclose(y[:, 1, 1], 1j * omega * (1 / k_t + 1 / (1j * omega * c_y)))
    np.testing.assert_allclose(y[:, 0, 0], 1j * omega / (1.5 * CONTACT["load"] / h.approach))
    assert np.all(y[:, 0, 1] == 0) and np.all(y[:, 1, 0] == 0)


@pytest.mark.parametrize("radius", [0.3, 0.435, 1.0])
def test_circular_limit_equals_closed_form_circular_hertz(radius):
    params = dict(CONTACT, wheel_rolling_radius=radius, rail_head_radius=radius)
    h = contact.wheel_rail_hertz(params, MATERIAL)
    e_star = MATERIAL["youngs_modulus"] / (2 * (1 - MATERIAL["poisson_ratio"] ** 2))
    r_eff = radius  # crossed cylinders of equal radius R: A = B = 1/(2R), a sphere R on a plane
    a = (3 * CONTACT["load"] * r_eff / (4 * e_star)) ** (1 / 3)
    for value, ref in ((h.a, a), (h.b, a), (h.approach, a**2 / r_eff),
                       (h.peak_pressure, 3 * CONTACT["load"] / (2 * np.pi * a**2))):
        assert abs(value / ref - 1) < 1e-6
    # approaching the circle continuously through the elliptic solution
    near = contact.wheel_rail_hertz(dict(params, rail_head_radius=radius * (1 - 1e-7)), MATERIAL)
    assert abs(near.a / a - 1) < 1e-6 and abs(near.approach / (a**2 / r_eff) - 1) < 1e-6


def test_swapped_curvatures_swap_axes():
    h = contact.hertz_ellipse(5e4, 1.0, 2.0, 1e11)
    g = contact.hertz_ellipse(5e4, 2.0, 1.0, 1e11)
    assert h.a > h.b
    np.testing.assert_allclose([g.a, g.b, g.approach], [h.b, h.a, h.approach], rtol=1e-12)


def analytic_reference(k, a):
    q = k * a
    return (3 * (np.sin(q) - q * np.cos(q)) / q**3) ** 2


WAVELENGTHS = bands.third_octave_bands(2e-4, 16, reference=1.0)


def band_average(function, samples=64):
    """Band average uniform in wavenumber: composite midpoint rule (independent of the
    library's Gauss–Legendre)."""
    out = []
    for lo, hi in zip(WAVELENGTHS["lower"], WAVELENGTHS["upper"], strict=True):
        k_lo, k_hi = 2 * np.pi / hi, 2 * np.pi / lo
        k = k_lo + (np.arange(4 * samples) + 0.5) * (k_hi - k_lo) / (4 * samples)
        out.append(function(k).mean())
    return np.array(out)


def test_dprs_linear_fully_correlated_matches_analytic_filter():
    h = contact.wheel_rail_hertz(CONTACT, MATERIAL)
    filt = CONTACT["filter"]
    dprs = contact.band_filter(lambda k: contact.dprs_filter(k, h, filt["grid"]),
                               WAVELENGTHS["lower"], WAVELENGTHS["upper"])
    analytic = band_average(lambda k: analytic_reference(k, h.a))
    difference = 10 * np.log10(dprs / analytic)
    assert np.max(np.abs(difference)) < 0.5, difference
    # the library's analytic filter equals the reference (including its small-q series)
    k = np.geomspace(0.1, 1e5, 500) / h.a
    np.testing.assert_allclose(contact.analytic_filter(k, h.a), analytic_reference(k, h.a),
                               rtol=1e-6)
    q = np.array([1e-6, 1e-4, 1e-3])
    np.testing.assert_allclose(contact.analytic_filter(q / h.a, h.a), 1 - q**2 / 5, rtol=1e-12)


@pytest.mark.parametrize("correlation, length", [("fully_correlated", None),
                                                 ("isotropic", 2.0)])
def test_filter_tends_to_one_for_long_wavelengths(correlation, length):
    h = contact.wheel_rail_hertz(CONTACT, MATERIAL)
    k = 2 * np.pi / np.array([0.5, 1.0, 4.0])  # λ ≫ a = 5.5 mm
    values = contact.dprs_filter(k, h, 201, correlation, length)
    assert np.all(np.abs(10 * np.log10(values)) < 0.05)
    assert abs(10 * np.log10(contact.dprs_filter([1e-3], h, 201, correlation, length)[0])) < 1e-3


@pytest.mark.parametrize("correlation, length", [("fully_correlated", None),
                                                 ("isotropic", 0.005)])
def test_band_averaged_filter_decays_monotonically_at_short_wavelengths(correlation, length):
    """For λ ≤ 4 mm (bands holding at least one lobe of H, q = 2πa/λ > 8.7) each shorter band
    is lower; tolerance 0.1 dB."""
    h = contact.wheel_rail_hertz(CONTACT, MATERIAL)
    ds = contact.contact_filter(dict(CONTACT, filter=dict(
        CONTACT["filter"], lateral_correlation=correlation, correlation_length=length)),
        MATERIAL, {"wavelength_min_m": 2e-4, "wavelength_max_m": 16.0})
    short = ds.dprs_db.where(ds.wavelength_band <= 4.01e-3, drop=True).values  # ascending λ
    assert short.size >= 12
    assert np.all(np.diff(short) > -0.1), short
    assert ds.attrs["a"] == pytest.approx(h.a)


def test_isotropic_filter_attenuates_more_than_fully_correlated():
    h = contact.wheel_rail_hertz(CONTACT, MATERIAL)
    lo, hi = WAVELENGTHS["lower"], WAVELENGTHS["upper"]
    full = contact.band_filter(lambda k: contact.dprs_filter(k, h, 201), lo, hi)
    iso = contact.band_filter(lambda k: contact.dprs_filter(k, h, 201, "isotropic", 0.01), lo, hi)
    # lateral averaging lowers every band, except that it partly fills the first null of H
    # (q = 4.49, λ = 7.7 mm, the 8 mm band)
    null = np.isclose(WAVELENGTHS["nominal"], 8e-3)
    assert np.all(iso[~null] < full[~null])
    assert abs(10 * np.log10(iso[null] / full[null])[0]) < 1.0


def test_bad_contact_filter_config_names_key():
    params = copy.deepcopy(CONTACT)
    params["filter"]["lateral_correlation"] = "isotropic"
    params["filter"]["correlation_length"] = None
    with pytest.raises(ConfigError, match="c.yaml: contact.filter.correlation_length"):
        contact.check_contact(params, "c.yaml")
    with pytest.raises(ConfigError, match="contact.load"):
        contact.check_contact(dict(CONTACT, load=-1.0), "c.yaml")
