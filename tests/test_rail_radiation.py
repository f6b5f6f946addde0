"""Checks of the 2.5-D boundary-element model of the rail section (rollnoise.rail_radiation):
circular cylinders against the exact 2-D and 2.5-D efficiencies, CHIEF at the irregular
frequencies, mesh convergence, the rigid ground plane, the rail section's limits, the two power
routes, the dataset of rule rail_radiation, the profile file and the config checks.

Every test name contains ``rail_radiation`` (``pytest -k rail_radiation`` selects them)."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import scipy.optimize
import scipy.special as sp
import yaml

from rollnoise import datasets, rail_profile
from rollnoise import rail_radiation as rr
from rollnoise.config import ConfigError, check_config_files, validate_config

ROOT = Path(__file__).resolve().parents[1]
PROFILE = ROOT / "config/rails/60E1.csv"
A = 0.1  # cylinder radius (m)
J0_ZEROS = sp.jn_zeros(0, 3)  # irregular frequencies of the pulsating cylinder
J1_ZEROS = sp.jn_zeros(1, 2)  # ... of the oscillating one
KA = np.sort(np.concatenate([[0.1, 0.2, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 15.0, 20.0],
                             J0_ZEROS, J1_ZEROS]))


def _motions(section):
    """Element-wise v_n of the pulsating (v_n = 1) and oscillating (lateral, v_n = n_y = cos θ)
    cylinder, (E, 3, 2)."""
    n = rr.node_normals(section)
    return np.stack([np.ones_like(n[..., 0]), n[..., 0]], axis=-1)


def _sigma(problem, ka, beta=0.0, radius=A):
    k = ka / radius
    return rr.radiation_efficiency(problem, k, beta * k, _motions(problem.section))[0]


def _exact(ka):
    return np.array([rr.cylinder_efficiency(0, ka), rr.cylinder_efficiency(1, ka)])


@pytest.fixture(scope="module")
def cylinder():
    """128 curved elements (6.4 per wavelength at ka = 20) with 16 CHIEF points."""
    return rr.build_problem(rr.circle_section(A, 128), chief=16)


def test_rail_radiation_reference_cylinder_formula_limits():
    """The reference itself: σ_0 → πka/2 and σ_1 → π(ka)³/2 for ka → 0 (small-argument
    Hankel functions), σ_n → 1 for ka → ∞."""
    x = 1e-3
    assert rr.cylinder_efficiency(0, x) == pytest.approx(np.pi * x / 2, rel=1e-3)
    assert rr.cylinder_efficiency(1, x) == pytest.approx(np.pi * x ** 3 / 2, rel=1e-3)
    assert rr.cylinder_efficiency(0, 1e4) == pytest.approx(1.0, rel=1e-4)
    assert rr.cylinder_efficiency(1, 1e4) == pytest.approx(1.0, rel=1e-4)


def test_rail_radiation_cylinder_2d_matches_exact_including_irregular_frequencies(cylinder):
    """Pulsating and oscillating cylinder, ka = 0.1 … 20 and at the zeros of J0 and J1 (the
    interior Dirichlet eigenvalues): σ_n = 2/(π ka |H_n^(2)′(ka)|²) within 2 % (measured
    ≤ 2e-5)."""
    errors = np.array([np.abs(_sigma(cylinder, ka) / _exact(ka) - 1.0) for ka in KA])
    assert errors.max() < 0.02, dict(zip(KA.round(3), errors.max(axis=1), strict=True))


def _plain_irregular_ka(problem, zero):
    """The discrete irregular frequency of the plain formulation next to the zero ``zero``:
    the minimum of the smallest singular value of its collocation matrix."""
    v = _motions(problem.section)

    def smallest(ka):
        (A_, _), = rr.system(problem, ka / A, 0.0, v)[0]
        return np.linalg.svd(A_, compute_uv=False)[-1]

    res = scipy.optimize.minimize_scalar(smallest, bounds=(zero - 0.02, zero + 0.02),
                                         method="bounded", options={"xatol": 1e-9})
    return res.x


def test_rail_radiation_chief_removes_the_irregular_frequencies():
    """At the plain formulation's own irregular frequencies (next to J0(ka) = 0 and
    J1(ka) = 0) its σ is wrong by far more than 2 %; the same mesh with CHIEF points is within
    2 % there. So the 2 % check above can fail, and CHIEF is what passes it."""
    section = rr.circle_section(A, 48)
    plain = rr.build_problem(section, chief=0)
    chief = rr.build_problem(section, chief=12)
    for n, zero in ((0, J0_ZEROS[0]), (0, J0_ZEROS[1]), (1, J1_ZEROS[0])):
        ka = _plain_irregular_ka(plain, zero)
        assert abs(ka - zero) < 1e-3, (n, zero, ka)
        exact = rr.cylinder_efficiency(n, ka)
        err_plain = abs(_sigma(plain, ka)[n] / exact - 1.0)
        err_chief = abs(_sigma(chief, ka)[n] / exact - 1.0)
        assert err_plain > 0.1, (n, zero, err_plain)
        assert err_chief < 0.02, (n, zero, err_chief)


@pytest.mark.parametrize("beta", [0.3, 0.6, 0.9, 0.99])
def test_rail_radiation_cylinder_25d_is_2d_at_kappa_a_over_root(beta):
    """Cylinder with v_n = V cos(nθ) e^{−ik_x x}: σ(β) = σ_n(κa)/√(1 − β²), κ = k√(1 − β²)
    (the pressure H_n(κr) and the factor k/κ of the oblique intensity), within 2 %."""
    problem = rr.build_problem(rr.circle_section(A, 48), chief=12)
    for ka in (0.5, 2.0, 5.0):
        expected = [rr.cylinder_efficiency_25d(n, ka, beta) for n in (0, 1)]
        got = _sigma(problem, ka, beta)
        assert np.allclose(got, expected, rtol=0.02, atol=0), (ka, got, expected)
    # the factor matters: the 2-D efficiency at κa alone is off by 1/√(1 − β²) − 1 ≥ 4.8 %
    assert 1 / np.sqrt(1 - beta ** 2) - 1 > 0.04


@pytest.mark.parametrize("beta", [1.01, 1.5, 3.0])
def test_rail_radiation_subsonic_wave_radiates_nothing(beta):
    """k_x > k: the K0 kernel is real and q = −ikρ0c0 v_n imaginary, so P is in quadrature with
    v_n and ½ Re ∮ P v_n* ds = 0 (measured exactly 0) although the near field is not."""
    problem = rr.build_problem(rr.circle_section(A, 48), chief=12)
    ka = 2.0
    (p, _, _), = rr.solve(problem, ka / A, beta * ka / A, _motions(problem.section))
    assert np.abs(p).max() > 1.0                        # a real near field (Pa per m/s)
    assert np.all(np.abs(_sigma(problem, ka, beta)) < 1e-12)


def test_rail_radiation_error_falls_with_elements_per_wavelength_at_third_order():
    """Cylinder at ka = 10 (the CHIEF mesh), 1.6 … 6.4 elements per wavelength: the error
    falls monotonically at order ≥ 3 (quadratic elements interpolate geometry and pressure to
    O(h³); measured slopes 3.4 and 3.5)."""
    ka = 10.0
    counts = np.array([16, 24, 32, 48, 64])
    errors = np.array([np.abs(_sigma(rr.build_problem(rr.circle_section(A, m), chief=12), ka)
                              / _exact(ka) - 1.0) for m in counts])      # (mesh, n)
    per_wavelength = counts / ka
    assert np.all(np.diff(errors, axis=0) < 0), errors
    for n in (0, 1):
        slope = -np.polyfit(np.log(per_wavelength), np.log(errors[:, n]), 1)[0]
        assert slope >= 3.0, (n, slope, errors[:, n])


@pytest.mark.parametrize("beta", [0.0, 0.6])
def test_rail_radiation_ground_plane_line_monopole(beta):
    """A small pulsating cylinder (κa ≤ 0.05) at height h over the rigid plane: W/W_free =
    1 + J0(2κh) (the line monopole and its in-phase image) within 1 % (measured ≤ 0.25 %),
    h = 0.02 … 0.4 m, 2κh = 0.3 … 8."""
    a, k = 0.005, 10.0
    for h in (0.02, 0.05, 0.1, 0.2, 0.4):
        section = rr.circle_section(a, 16, centre=(0.0, h))
        problem = rr.build_problem(section, ground_z=[None, 0.0])
        power = rr.radiated_power(problem, k, beta * k, np.ones((16, 3, 1)))[:, 0]
        kappa = k * np.sqrt(1 - beta ** 2)
        expected = rr.line_monopole_ground_ratio(kappa * h)
        assert power[1] / power[0] == pytest.approx(expected, rel=0.01), (h, beta)


@pytest.mark.parametrize("direction", ["vertical", "lateral"])
def test_rail_radiation_ground_plane_line_dipoles(direction):
    """A small oscillating cylinder (a = 2.5 mm, ka = 0.025) at height h = 0.02 … 0.4 m over
    the rigid plane: the lateral dipole and its image add, W/W_free = 1 + J0(2κh) + J2(2κh);
    the vertical one's image is reversed, W/W_free = 1 − J0(2κh) + J2(2κh) (the two-dipole far
    field integrated over angle), within 2 % (measured ≤ 0.9 %, the blockage of the plane,
    O((a/h)²): 3.6 % with a = 5 mm at h = 2 cm)."""
    a, k = 0.0025, 10.0
    for h in (0.02, 0.05, 0.1, 0.2, 0.4):
        section = rr.circle_section(a, 16, centre=(0.0, h))
        problem = rr.build_problem(section, ground_z=[None, 0.0])
        vel = rr.rigid_velocity(section, np.ones(16, bool), (direction,))
        power = rr.radiated_power(problem, k, 0.0, vel)[:, 0]
        expected = rr.line_dipole_ground_ratio(k * h, direction)
        assert power[1] / power[0] == pytest.approx(expected, rel=0.02), (h, direction)


def test_rail_radiation_ground_plane_below_the_section_only():
    section = rr.circle_section(A, 16)
    with pytest.raises(ValueError, match="below the section"):
        rr.build_problem(section, ground_z=-0.05)


def test_rail_radiation_free_term_at_corners_and_inside():
    """C = 1 + ∮ ∂G_s/∂n ds: ½ on edges, ¾ at the convex right-angled corners of a square, ¼
    at the re-entrant corner of an L, 0 inside (the CHIEF rows), within 1e-6 (the quadrature
    of the dynamic kernel; measured 1.2e-7)."""
    square = rr.section_from_polygon([[0, 0], [1, 0], [1, 1], [0, 1]], ["s"] * 4, 0.25)
    rule = rr.pair_rule(square, np.stack([square.y, square.z], -1))
    c = rr.free_term(rule)
    corner = np.isin(np.round(square.y, 9) % 1 + np.round(square.z, 9) % 1, [0.0])
    assert np.allclose(c[corner], 0.75, atol=1e-6)
    assert np.allclose(c[~corner], 0.5, atol=1e-6)
    ell = rr.section_from_polygon([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]],
                                  ["s"] * 6, 0.25)
    rows = np.array([[1.0, 1.0], [0.5, 0.5], [1.5, 0.4]])
    c = rr.free_term(rr.pair_rule(ell, rows))
    assert c[0] == pytest.approx(0.25, abs=1e-6)
    assert np.allclose(c[1:], 0.0, atol=1e-6)


# --------------------------------------------------------------------------- the rail
@pytest.fixture(scope="module")
def rail():
    return rail_profile.read_profile(PROFILE)


def test_rail_radiation_default_profile_has_the_60e1_dimensions(rail):
    """Height 172 mm, head 72 mm, foot 150 mm, web 16.5 mm, area 76.70 cm² (EN 13674-1)
    within 0.5 %; counter-clockwise, four tags."""
    v, tags = rail
    y, z = v.T
    assert z.max() - z.min() == pytest.approx(0.172, abs=1e-6)
    assert y.max() - y.min() == pytest.approx(0.150, abs=1e-6)
    head = z > 0.13
    assert y[head].max() - y[head].min() == pytest.approx(0.072, abs=1e-6)
    web = (z > 0.03) & (z < 0.125)
    assert y[web].max() - y[web].min() == pytest.approx(0.0165, abs=1e-6)
    assert rail_profile.signed_area(v) == pytest.approx(7.670e-3, rel=0.005)
    assert set(tags) == set(rail_profile.PROFILE_TAGS)


def test_rail_radiation_rail_tends_to_one_at_high_frequency(rail):
    """k·height = 39 … 63 (12.5–20 kHz): σ within 10 % of 1 for both motions, free field
    (measured 0.935–1.024)."""
    v, tags = rail
    sigma, elements, _ = rr.efficiency_tables(v, tags, [12500.0, 16000.0, 20000.0], [0.0])
    assert np.all(np.abs(sigma[0, :, :, 0] - 1.0) < 0.10), sigma[0, :, :, 0]
    assert elements.max() >= 6 * 20000.0 / 343.0 * 0.68 / 1.1     # ≥ 6 per wavelength


def test_rail_radiation_rail_is_a_2d_dipole_at_low_frequency(rail):
    """Free field, 5–40 Hz (k·height ≤ 0.13): σ ∝ (ka)³ for both rigid translations (a 2-D
    dipole: the cylinder's σ_1 ≈ π(ka)³/2); log–log slope 3 ± 0.05 per octave step, at β = 0
    and 0.5. Over the rigid plane 5 cm below the foot the lateral dipole and its image add
    (W/W_free ≥ 2; measured 2.47, more than the point dipoles' 2 as the plane so close also
    adds blockage) and the vertical ones cancel (a quadrupole: W/W_free < 0.01, σ ∝ (ka)⁵,
    slope 5 ± 0.05)."""
    v, tags = rail
    f = np.array([5.0, 10.0, 20.0, 40.0])
    sigma, _, _ = rr.efficiency_tables(v, tags, f, [0.0, 0.5], gaps=(None, 0.05))
    slopes = np.diff(np.log(sigma), axis=2) / np.log(2.0)        # (ground, direction, step, β)
    assert np.all(np.abs(slopes[0] - 3.0) < 0.05), slopes[0]
    assert np.all(np.abs(slopes[1, 0] - 5.0) < 0.05), slopes[1, 0]
    assert np.all(np.abs(slopes[1, 1] - 3.0) < 0.05), slopes[1, 1]
    ratio = sigma[1, :, 0, 0] / sigma[0, :, 0, 0]
    assert 2.0 <= ratio[1] < 3.0
    assert ratio[0] < 0.01


def test_rail_radiation_rail_mesh_is_converged(rail):
    """The default mesh (6 elements per wavelength, at most 1 cm) against one twice as fine, at
    100 Hz … 10 kHz, β = 0 and 0.8, free field and over the plane: within 1 % (measured
    0.5 %)."""
    v, tags = rail
    f = [100.0, 1000.0, 3150.0, 6300.0, 10000.0]
    default, _, _ = rr.efficiency_tables(v, tags, f, [0.0, 0.8], gaps=(None, 0.05))
    fine, _, _ = rr.efficiency_tables(v, tags, f, [0.0, 0.8], gaps=(None, 0.05),
                                      elements_per_wavelength=12, max_length=0.005)
    assert np.abs(default / fine - 1.0).max() < 0.01


def test_rail_radiation_table_does_not_depend_on_the_number_of_workers(rail):
    """Frequency chunks in 1 or 2 processes give the identical table (one CHIEF set per mesh)."""
    v, tags = rail
    f = [100.0, 400.0, 1000.0, 8000.0, 10000.0]
    one = rr.efficiency_tables(v, tags, f, [0.0, 1.5], max_length=0.02, workers=1)
    two = rr.efficiency_tables(v, tags, f, [0.0, 1.5], max_length=0.02, workers=2)
    for a, b in zip(one, two, strict=True):
        assert np.array_equal(a, b)


def test_rail_radiation_far_field_and_surface_power_agree(rail):
    """Two routes to W′: the far field (used) and ½ Re ∮ P v_n* ds, for the rail in free field
    and over the plane at 200 Hz, 1 kHz, 4 kHz and β = 0, 0.7: within 1e-3."""
    v, tags = rail
    section = rr.section_from_polygon(v, tags, rr.element_length(4000.0))
    problem = rr.build_problem(section, ground_z=[None, -0.05], chief=12)
    vel = rr.rigid_velocity(section, np.ones(section.n_elements, bool))
    for f in (200.0, 1000.0, 4000.0):
        k = 2 * np.pi * f / rr.SOUND_SPEED
        for beta in (0.0, 0.7):
            far = rr.radiated_power(problem, k, beta * k, vel)
            for g, (_, pe, _) in enumerate(rr.solve(problem, k, beta * k, vel)):
                surface = rr.surface_power(problem.points, pe, vel.astype(complex))
                assert np.allclose(far[g], surface, rtol=1e-3), (f, beta, g, far[g], surface)


def _edge_width(v, direction):
    """∮ (n·e)² ds of the polygon, edge by edge (independent of the element code)."""
    d = np.roll(v, -1, axis=0) - v
    length = np.hypot(*d.T)
    n = np.stack([d[:, 1], -d[:, 0]], -1) / length[:, None]
    return float(np.sum(length * n[:, 1 if direction == "vertical" else 0] ** 2))


def test_rail_radiation_dataset_variables_and_labels(rail, tmp_path):
    """The dataset of the rule: labelled variables, the configured ground option as
    radiation_efficiency, β = 0 as the 2-D result, zeros above β = 1, the radiating width
    ∮(n·e)²ds from the polygon's edges; written by datasets.write."""
    params = {"profile": str(PROFILE), "wavenumber_ratios": [0.5, 1.5],
              "max_element_length": 0.02, "comparison_ground_distance": 0.05}
    ds = rr.rail_radiation_dataset(params, [100.0, 1000.0], band_nominal=[100.0, 1000.0])
    datasets.check_labels(ds)
    assert ds["radiation_efficiency"].dims == ("direction", "frequency", "wavenumber_ratio")
    assert list(ds["wavenumber_ratio"].values) == [0.0, 0.5, 1.5]
    assert np.array_equal(ds["radiation_efficiency"], ds["radiation_efficiency_free_field"])
    assert np.array_equal(ds["radiation_efficiency_2d"],
                          ds["radiation_efficiency"].sel(wavenumber_ratio=0.0))
    assert np.all(ds["radiation_efficiency"].sel(wavenumber_ratio=1.5) == 0.0)
    assert np.all(ds["radiation_efficiency"].sel(wavenumber_ratio=0.5) > 0.0)
    v, _ = rail
    for d in ("vertical", "lateral"):
        assert float(ds["radiating_width"].sel(direction=d)) == pytest.approx(
            _edge_width(v, d), rel=1e-9)
    assert ds.attrs["ground"] == "free field" and ds.attrs["element_count"] > 0
    ground = rr.rail_radiation_dataset({**params, "ground_distance": 0.05}, [100.0, 1000.0])
    assert np.array_equal(ground["radiation_efficiency"], ds["radiation_efficiency_ground_plane"])
    assert "0.05 m below" in ground.attrs["ground"]
    datasets.write(ds, tmp_path / "rail_radiation.nc", params, [PROFILE])


def test_rail_radiation_underside_held_still_is_not_a_dipole(rail):
    """Holding the foot underside still (radiating_tags without it) breaks the rigid motion:
    the vertical motion then pumps volume and radiates as a monopole (σ ∝ ka, slope 1, not 3)
    at low frequency; the radiating width loses the underside's 0.15 m."""
    v, tags = rail
    f = np.array([10.0, 20.0])
    some = [t for t in rail_profile.PROFILE_TAGS if t != "foot_underside"]
    sigma, _, _ = rr.efficiency_tables(v, tags, f, [0.0], radiating_tags=some)
    slope = np.log(sigma[0, 0, 1, 0] / sigma[0, 0, 0, 0]) / np.log(2.0)
    assert abs(slope - 1.0) < 0.1, slope
    section = rr.section_from_polygon(v, tags, 0.01)
    full = rr.radiating_width(section, section.mask(rail_profile.PROFILE_TAGS), "vertical")
    part = rr.radiating_width(section, section.mask(some), "vertical")
    assert full - part == pytest.approx(0.150, rel=1e-9)


def test_rail_radiation_interpolation_in_the_wavenumber_ratio():
    ratios = np.array([0.0, 0.5, 0.9, 1.2])
    sigma = np.array([[1.0, 2.0, 4.0, 0.0], [0.1, 0.2, 0.3, 0.0]])     # (direction, ratio)
    got = rr.interpolate_efficiency(sigma, ratios, np.array([0.25, 0.95]))
    assert np.allclose(got, [1.5, 0.3])                  # linear; held beyond 0.9 up to 1
    assert np.all(rr.interpolate_efficiency(sigma, ratios, 1.0) == 0.0)
    assert np.all(rr.interpolate_efficiency(sigma, ratios, 3.0) == 0.0)


# --------------------------------------------------------------------------- profile, config
def _write(tmp_path, text, name="rail.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("text, match", [
    ("y_m,z_m,tag\n0,0,a\n1,0,a\n", "at least 3 vertices"),
    ("y_m,z_m,tag\n0,0,a\n1,1,a\n1,0,a\n0,1,a\n", "cross"),
    ("y,z,tag\n0,0,a\n1,0,a\n1,1,a\n", "header y_m,z_m,tag"),
    ("y_m,z_m,tag\n0,0,a\n1,x,a\n1,1,a\n", "must be numbers"),
    ("y_m,z_m,tag\n0,0,a\n1,0,a\n1,0,a\n0,1,a\n", "coincide"),
    ("y_m,z_m,tag\n0,0,a\n1,0,\n1,1,a\n", "needs a tag"),
])
def test_rail_radiation_bad_profiles_are_refused_naming_the_file(tmp_path, text, match):
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError, match=match) as info:
        rail_profile.read_profile(path)
    assert str(path) in str(info.value)


def test_rail_radiation_clockwise_profile_is_reversed_with_its_tags(tmp_path):
    path = _write(tmp_path, "y_m,z_m,tag\n0,0,left\n0,1,top\n1,1,right\n1,0,bottom\n")
    v, tags = rail_profile.read_profile(path)
    assert rail_profile.signed_area(v) == pytest.approx(1.0)
    edges = {t: (tuple(a), tuple(b)) for a, b, t in zip(v, np.roll(v, -1, 0), tags,
                                                         strict=True)}
    assert set(edges["left"]) == {(0.0, 0.0), (0.0, 1.0)}
    assert set(edges["bottom"]) == {(1.0, 0.0), (0.0, 0.0)}


def _config():
    return yaml.safe_load((ROOT / "config/config.yaml").read_text())


def test_rail_radiation_config_checks_name_key_and_allowed_values(tmp_path):
    conf = _config()
    rail_profile.check_rail_radiation(conf, "config/config.yaml")   # the default is valid
    bad_tag = copy.deepcopy(conf)
    bad_tag["rail_radiation"]["radiating_tags"] = ["head", "crown"]
    with pytest.raises(ConfigError, match=r"radiating_tags\[1\] = 'crown'.*"
                                          r"allowed: foot_underside, foot, web, head"):
        rail_profile.check_rail_radiation(bad_tag, "x.yaml")
    sonic = copy.deepcopy(conf)
    sonic["rail_radiation"]["wavenumber_ratios"] = [0.0, 1.0]
    with pytest.raises(ConfigError, match=r"wavenumber_ratios\[1\] = 1.0 is not allowed"):
        rail_profile.check_rail_radiation(sonic, "x.yaml")
    bad_file = copy.deepcopy(conf)
    bad_file["rail_radiation"]["profile"] = str(_write(tmp_path, "y_m,z_m,tag\n0,0,a\n"))
    with pytest.raises(ConfigError, match="rail_radiation.profile: .*at least 3 vertices"):
        rail_profile.check_rail_radiation(bad_file, "x.yaml")


def test_rail_radiation_missing_profile_file_stops_at_parse_time(tmp_path):
    conf = _config()
    conf["rail_radiation"]["profile"] = str(tmp_path / "none.csv")
    with pytest.raises(ConfigError, match=r"rail_radiation.profile = .*no such file"):
        check_config_files(conf, "config/config.yaml")


@pytest.mark.parametrize("key, value, match", [
    ("ground_distance", -0.1, "out of range"),
    ("max_element_length", 0.0, "out of range"),
    ("elements_per_wavelength", 1, "out of range"),
    ("wavenumber_ratios", [-0.5], "out of range"),
    ("radiating_tags", [], "is empty"),
    ("ground", 0.1, "unknown key"),
])
def test_rail_radiation_schema_refuses_bad_values(key, value, match):
    conf = _config()
    conf["rail_radiation"][key] = value
    with pytest.raises(ConfigError, match=match):
        validate_config(conf, ROOT / "workflow/schemas/config.schema.yaml")
