"""Contact filter validation: linear limits (Hertz-pressure bed, analytic filter), the
two-dimensional nonlinear DPRS (bed calibration, small-amplitude limit, long wavelengths,
convergence, contact-length scaling, CNOSSOS-EU comparison, determinism), the table method and
config errors."""

import copy
from pathlib import Path

import numpy as np
import pytest
import scipy.special
import yaml

from rollnoise import bands, contact, datasets, dprs, roughness
from rollnoise import contact_filter as cf
from rollnoise.config import ConfigError

CONFIG = yaml.safe_load(open("config/config.yaml"))
CONTACT, MATERIAL = CONFIG["contact"], CONFIG["material"]
D2 = CONTACT["filter"]["dprs_2d"]
ROUGH = roughness.roughness_spectrum(CONFIG["roughness"])
CNOSSOS_CSV = Path("config/contact_filters/cnossos_eu_920mm_50kN.csv")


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


def test_contact_filter_linear_fully_correlated_matches_analytic_filter():
    h = contact.wheel_rail_hertz(CONTACT, MATERIAL)
    # the Hertz-pressure bed carries the Hertz stiffness k_H = 3P/(2δ) (pressure integral)
    x, y, w = cf.spring_bed(h, 801)
    assert abs(w.sum() / h.stiffness - 1) < 1e-3
    filt = CONTACT["filter"]
    dprs = cf.band_filter(lambda k: cf.dprs_filter(k, h, filt["grid"]),
                               WAVELENGTHS["lower"], WAVELENGTHS["upper"])
    analytic = band_average(lambda k: analytic_reference(k, h.a))
    difference = 10 * np.log10(dprs / analytic)
    assert np.max(np.abs(difference)) < 0.5, difference
    # the library's analytic filter equals the reference (including its small-q series)
    k = np.geomspace(0.1, 1e5, 500) / h.a
    np.testing.assert_allclose(cf.analytic_filter(k, h.a), analytic_reference(k, h.a),
                               rtol=1e-6)
    q = np.array([1e-6, 1e-4, 1e-3])
    np.testing.assert_allclose(cf.analytic_filter(q / h.a, h.a), 1 - q**2 / 5, rtol=1e-12)


@pytest.mark.parametrize("correlation, length", [("fully_correlated", None),
                                                 ("isotropic", 2.0)])
def test_linear_contact_filter_tends_to_one_for_long_wavelengths(correlation, length):
    h = contact.wheel_rail_hertz(CONTACT, MATERIAL)
    k = 2 * np.pi / np.array([0.5, 1.0, 4.0])  # λ ≫ a = 5.5 mm
    values = cf.dprs_filter(k, h, 201, correlation, length)
    assert np.all(np.abs(10 * np.log10(values)) < 0.05)
    assert abs(10 * np.log10(cf.dprs_filter([1e-3], h, 201, correlation, length)[0])) < 1e-3


@pytest.mark.parametrize("correlation, length", [("fully_correlated", None),
                                                 ("isotropic", 0.005)])
def test_linear_contact_filter_decays_monotonically_at_short_wavelengths(correlation, length):
    """For λ ≤ 4 mm (bands holding at least one lobe of H, q = 2πa/λ > 8.7) each shorter band
    is lower; tolerance 0.1 dB."""
    h = contact.wheel_rail_hertz(CONTACT, MATERIAL)
    short = WAVELENGTHS["nominal"] <= 4.01e-3
    values = cf.band_filter(lambda k: cf.dprs_filter(k, h, CONTACT["filter"]["grid"],
                                                     correlation, length),
                            WAVELENGTHS["lower"][short], WAVELENGTHS["upper"][short])
    db = 10 * np.log10(values)          # ascending λ
    assert db.size >= 12
    assert np.all(np.diff(db) > -0.1), db


def test_linear_contact_filter_isotropic_attenuates_more_than_fully_correlated():
    h = contact.wheel_rail_hertz(CONTACT, MATERIAL)
    lo, hi = WAVELENGTHS["lower"], WAVELENGTHS["upper"]
    full = cf.band_filter(lambda k: cf.dprs_filter(k, h, 201), lo, hi)
    iso = cf.band_filter(lambda k: cf.dprs_filter(k, h, 201, "isotropic", 0.01), lo, hi)
    # lateral averaging lowers every band, except that it partly fills the first null of H
    # (q = 4.49, λ = 7.7 mm, the 8 mm band)
    null = np.isclose(WAVELENGTHS["nominal"], 8e-3)
    assert np.all(iso[~null] < full[~null])
    assert abs(10 * np.log10(iso[null] / full[null])[0]) < 1.0


# ------------------------------------------------------------------ two-dimensional DPRS

COARSE = [dprs.Level(2.5e-4, 1.0)]      # the default's coarse grid: bands 1-100 mm
CNOSSOS_CONTACT = dict(CONTACT, wheel_rolling_radius=cf.CNOSSOS_WHEEL_RADIUS,
                       load=cf.CNOSSOS_LOAD)


def hertz(params=CONTACT):
    return contact.wheel_rail_hertz(params, MATERIAL)


def run_2d(h, levels=COARSE, realisations=8, decay=D2["coherence_decay"], scale=1.0,
           seed=D2["seed"]):
    wl = ROUGH
    return dprs.dprs_2d_filter(h.a, h.b, h.approach, h.load, wl.wavelength_lower.values,
                               wl.wavelength_upper.values, wl.mean_square.values * scale, levels,
                               realisations, decay, seed)


def uniform_ellipse_filter(k, a):
    """[2 J1(ka)/(ka)]²: uniform weight over an ellipse, fully correlated across the width."""
    q = np.maximum(np.abs(k) * a, 1e-12)
    return (2 * scipy.special.j1(q) / q) ** 2


def test_contact_filter_winkler_bed_calibrated_to_hertz():
    h = hertz()
    rx, ry = dprs.winkler_radii(h.a, h.b, h.approach)
    assert rx == pytest.approx(h.a**2 / (2 * h.approach)) and ry == pytest.approx(
        h.b**2 / (2 * h.approach))
    bed = dprs.winkler_bed(h.a, h.b, h.approach, h.load, 2e-5)
    # force at the Hertz approach is the load, by construction of the stiffness
    force = bed.stiffness * np.clip(bed.approach - bed.gap, 0, None).sum()
    assert force == pytest.approx(h.load, rel=1e-12)
    # contact area at δ = the Hertz ellipse πab (grid count), tangent stiffness 2P/δ
    area = np.count_nonzero(bed.nominal) * bed.spacing**2
    assert area == pytest.approx(np.pi * h.a * h.b, rel=2e-3)
    assert bed.stiffness * np.count_nonzero(bed.nominal) == pytest.approx(
        2 * h.load / h.approach, rel=2e-3)
    # sphere on a plane (equal curvatures): Hertz a² = Rδ, so the bed's radius is R/2
    r = 0.46
    s = contact.wheel_rail_hertz(dict(CONTACT, wheel_rolling_radius=r, rail_head_radius=r),
                                 MATERIAL)
    assert dprs.winkler_radii(s.a, s.b, s.approach)[0] == pytest.approx(r / 2, rel=1e-6)


def test_contact_filter_winkler_linear_limit_is_uniform_ellipse():
    """Small-roughness, fully correlated limit of the bed: the uniform-weight ellipse."""
    h = hertz()
    bed = dprs.winkler_bed(h.a, h.b, h.approach, h.load, 5e-5)
    keep = WAVELENGTHS["lower"] >= 20 * bed.spacing          # bands from 1.25 mm
    lo, hi = WAVELENGTHS["lower"][keep], WAVELENGTHS["upper"][keep]
    grid = cf.band_filter(lambda k: dprs.linear_filter(k, bed, 0.0), lo, hi)
    exact = band_average(lambda k: uniform_ellipse_filter(k, h.a))[keep]
    difference = 10 * np.log10(grid / exact)
    assert np.max(np.abs(difference)) < 0.5, difference


def test_contact_filter_small_amplitude_fully_correlated_is_linear_limit():
    """Roughness × 1e-3, α = 0: the nonlinear bed's r_eq is the uniform mean over the nominal
    springs (space domain), and its band filter the linear filter of the same bed."""
    h = hertz()
    lv = COARSE[0]
    rng = np.random.default_rng(7)
    wl = ROUGH
    k_lo, k_hi = 2 * np.pi / wl.wavelength_upper.values, 2 * np.pi / wl.wavelength_lower.values
    lines = np.arange(-40, 41) * lv.spacing
    field = dprs.synthesise_roughness(
        rng, 4000, lv.spacing, lines,
        lambda k: dprs.band_density(k, k_lo, k_hi, wl.mean_square.values * 1e-6), 0.0)
    assert np.allclose(field, field[:, :1])             # α = 0: identical lines
    bed = dprs.winkler_bed(h.a, h.b, h.approach, h.load, lv.spacing, 4 * np.ptp(field))
    solved = dprs.rolling_equivalent_roughness(field, bed, 40)
    linear = dprs.nominal_mean(field, dprs.winkler_bed(h.a, h.b, h.approach, h.load,
                                                       lv.spacing), 40)
    assert np.max(np.abs(solved.equivalent - linear)) < 1e-3 * field.std()
    assert solved.contact_fraction == pytest.approx(1.0, abs=1e-3)
    # band filter at 1e-3 amplitude vs the same estimator on the linear r_eq of the same
    # realisations (ratio of averaged band spectra, identical random numbers)
    result = run_2d(h, realisations=4, decay=0.0, scale=1e-6)
    half = int(np.floor(dprs.LATERAL_EXTENT * h.b / lv.spacing)) + 1
    lines = np.arange(-half, half + 1) * lv.spacing
    smooth = dprs.winkler_bed(h.a, h.b, h.approach, h.load, lv.spacing)
    e_lin, e_0 = 0.0, 0.0
    for r in range(4):
        field = dprs.synthesise_roughness(
            np.random.default_rng([D2["seed"], 0, r]), lv.points, lv.spacing, lines,
            lambda k: dprs.band_density(k, k_lo, k_hi, wl.mean_square.values * 1e-6), 0.0)
        e_lin = e_lin + dprs.band_energy(dprs.nominal_mean(field, smooth, half), lv.spacing,
                                         k_lo, k_hi)
        e_0 = e_0 + dprs.band_energy(field[:, half], lv.spacing, k_lo, k_hi)
    covered = result.level >= 0
    difference = 10 * np.log10(result.filter[covered] / e_lin[covered] * e_0[covered])
    assert covered.sum() >= 20
    assert np.max(np.abs(difference)) < 0.01, difference


@pytest.fixture(scope="module")
def cnossos_case():
    """The default configuration on the CNOSSOS-EU contact (920 mm wheel, 50 kN)."""
    return cf.contact_filter_dataset(CNOSSOS_CONTACT, MATERIAL, ROUGH)


def test_contact_filter_2d_long_wavelengths_tend_to_zero_db(cnossos_case):
    """|H|² → 1 for λ ≫ a, b. With the exponential coherence the approach is linear in k:
    1 − |H|² ≈ α k E|y − y'| (y, y' two nominal springs), the k² term of x is ~50 times
    smaller at λ ≥ 2 m."""
    ds = cnossos_case
    assert np.all(np.abs(ds.dprs2d_db.where(ds.wavelength_band >= 1.0, drop=True)) < 0.05)
    db = ds.dprs2d_db.where(ds.wavelength_band >= 0.1, drop=True).values
    assert np.all(np.diff(db) > 0) and db[-1] < 0, db      # rising monotonically towards 0
    h = hertz(CNOSSOS_CONTACT)
    bed = dprs.winkler_bed(h.a, h.b, h.approach, h.load, 2.5e-4)
    y = bed.y[bed.nominal]
    mean_separation = np.abs(y[:, None] - y[None, :]).mean()
    # the lateral marginal of a uniform ellipse is the semicircle (2/π)√(1 − u²), u = y/b
    u = np.linspace(-1, 1, 4001)
    p = np.sqrt(1 - u**2)
    p /= p.sum()
    semicircle = h.b * (p[:, None] * p[None, :] * np.abs(u[:, None] - u[None, :])).sum()
    assert mean_separation == pytest.approx(semicircle, rel=0.01)
    long = ds.wavelength_band >= 2.0
    k_mean = np.pi * (1 / ds.wavelength_lower + 1 / ds.wavelength_upper)   # band mean of k
    expected = (ds.attrs["coherence_decay"] * k_mean * mean_separation).where(long, drop=True)
    loss = (1 - 10 ** (ds.dprs2d_db / 10)).where(long, drop=True)
    np.testing.assert_allclose(loss, expected, rtol=0.05)
    # where the nonlinear estimate hands over to its small-roughness limit (λ > 100 mm) the
    # two agree: bands 40-100 mm of the nonlinear estimate against the limit
    handover = (ds.wavelength_band >= 0.04) & (ds.wavelength_band <= 0.1)
    gap = (ds.dprs2d_db - ds.dprs2d_linear_db).where(handover, drop=True)
    assert np.all(np.abs(gap) < 0.6), gap.values


def test_contact_filter_2d_against_cnossos_is_closer_than_linear(cnossos_case):
    ds = cnossos_case
    ref = ds.cnossos_db
    band = (ds.wavelength_band >= 2e-3) & (ds.wavelength_band <= 0.1) & np.isfinite(ref)

    def rms(name):
        return float(np.sqrt(((ds[name] - ref).where(band, drop=True) ** 2).mean()))

    assert rms("dprs2d_db") < rms("dprs_linear_db") - 1.0, (rms("dprs2d_db"),
                                                             rms("dprs_linear_db"))


@pytest.mark.xfail(strict=True, reason="measured rms 5.5 dB, max 14.0 dB (2 mm) over 2-80 mm: "
                   "the published DPRS with the ISO 3095 roughness attenuates 6-14 dB more "
                   "than the CNOSSOS-EU curve below 5 mm (docs/validation.md)")
def test_contact_filter_2d_matches_cnossos_within_3db_rms_6db_max(cnossos_case):
    ds = cnossos_case
    band = (ds.wavelength_band >= 2e-3) & (ds.wavelength_band <= 0.1) & np.isfinite(
        ds.cnossos_db)
    diff = (ds.dprs2d_db - ds.cnossos_db).where(band, drop=True)
    assert float(np.sqrt((diff**2).mean())) <= 3.0 and float(np.abs(diff).max()) <= 6.0


def test_contact_filter_2d_converges_in_realisations_grid_and_length():
    """Bands 2-100 mm on the default coarse grid (0.25 mm, 1 m, 16 realisations): standard
    error < 0.5 dB per band; 8 -> 16 realisations, spacing halved (bands 2-20 mm) and record
    length doubled each change every band by < 1 dB (measured ≤ 0.6, 0.6, 0.7 dB; a 0.5 mm
    grid changes the 2.5 mm band by 1.1 dB)."""
    h = hertz(CNOSSOS_CONTACT)
    mid = (WAVELENGTHS["nominal"] >= 2e-3) & (WAVELENGTHS["nominal"] <= 0.1)
    base = run_2d(h, realisations=16)
    se = base.standard_error_db[0][mid]
    assert np.all(np.isfinite(se)) and np.max(se) < 0.5, se
    running = 10 * np.log10(base.running[0][:, mid])
    assert np.max(np.abs(running[15] - running[7])) < 1.0, running[15] - running[7]
    for levels, bands_ in (([dprs.Level(1.25e-4, 0.5)], mid & (WAVELENGTHS["nominal"] <= 0.02)),
                           ([dprs.Level(2.5e-4, 2.0)], mid)):
        other = run_2d(h, levels=levels, realisations=16)
        change = 10 * np.log10(other.filter[bands_] / base.filter[bands_])
        assert np.max(np.abs(change)) < 1.0, (levels, change)


def _crossing(filter_db, wavelength, level=-10.0):
    """Wavelength (log-interpolated) where the filter first rises through ``level`` dB."""
    i = np.flatnonzero((filter_db[:-1] < level) & (filter_db[1:] >= level))[-1]
    t = (level - filter_db[i]) / (filter_db[i + 1] - filter_db[i])
    return wavelength[i] * (wavelength[i + 1] / wavelength[i]) ** t


def test_contact_filter_2d_moves_with_contact_length():
    """Eight times the load doubles a (Hertz a ∝ P^(1/3)): the −10 dB wavelength doubles."""
    small, large = hertz(CONTACT), hertz(dict(CONTACT, load=8 * CONTACT["load"]))
    assert large.a / small.a == pytest.approx(2.0, rel=1e-6)
    wl = WAVELENGTHS["centre"]
    lam = [_crossing(10 * np.log10(run_2d(h).filter), wl) for h in (small, large)]
    assert lam[1] / lam[0] == pytest.approx(large.a / small.a, rel=0.15), lam
    # a larger wheel radius: longer a, longer crossing
    big_wheel = hertz(dict(CONTACT, wheel_rolling_radius=1.0))
    lam_r = _crossing(10 * np.log10(run_2d(big_wheel).filter), wl)
    assert lam_r / lam[0] == pytest.approx(big_wheel.a / small.a, rel=0.15), (lam_r, lam[0])


def test_contact_filter_2d_is_deterministic():
    h = hertz()
    levels = [dprs.Level(2.5e-4, 0.25)]
    one, two = (run_2d(h, levels, realisations=2) for _ in range(2))
    np.testing.assert_array_equal(one.filter, two.filter)
    other = run_2d(h, levels, realisations=2, seed=D2["seed"] + 1)
    assert not np.array_equal(np.nan_to_num(one.filter), np.nan_to_num(other.filter))


def test_contact_filter_2d_does_not_depend_on_the_number_of_workers():
    """Realisations of two grids in two forked processes: every estimate and diagnostic bit
    for bit that of one process (the sums run in realisation order)."""
    h = hertz()
    levels = [dprs.Level(4e-5, 0.0064), dprs.Level(2.5e-4, 0.25)]
    wl = ROUGH
    serial, parallel = (dprs.dprs_2d_filter(
        h.a, h.b, h.approach, h.load, wl.wavelength_lower.values, wl.wavelength_upper.values,
        wl.mean_square.values, levels, 3, D2["coherence_decay"], D2["seed"], workers=workers)
        for workers in (1, 2))
    for name in ("filter", "level", "level_filter", "running", "standard_error_db",
                 "iterations", "contact_fraction", "springs"):
        np.testing.assert_array_equal(getattr(serial, name), getattr(parallel, name), name)


def exact_wheel_position(field, bed, line_offset):
    """w solving Σ_s max(c_s − w, 0) = P/k at every position, by sorting the c_s (independent
    of the Newton solve): with the m highest springs in contact, w = (Σ_{top m} c − P/k)/m, and
    the right m is the one for which exactly those m lie above w."""
    points = field.shape[0]
    c = field[(np.arange(points)[:, None] + bed.ix) % points, bed.iy + line_offset] - bed.gap
    c = -np.sort(-c, axis=1)
    w = (np.cumsum(c, axis=1) - bed.load / bed.stiffness) / np.arange(1, c.shape[1] + 1)
    below = np.concatenate([c[:, 1:], np.full((points, 1), -np.inf)], axis=1)
    right = (w < c) & (w >= below)
    assert np.all(right.sum(axis=1) == 1)
    return w[right], c


def test_contact_filter_rolling_solve_equals_sorted_exact_solution():
    """The Newton solve, which iterates only on the rim of the contact and takes the springs
    that cannot separate as a chord sum, equals the exact constant-load solution over every
    spring of the bed; those springs are indeed compressed at every position."""
    h = hertz()
    spacing, lines = 1e-4, np.arange(-80, 81) * 1e-4
    wl = ROUGH
    k_lo, k_hi = 2 * np.pi / wl.wavelength_upper.values, 2 * np.pi / wl.wavelength_lower.values
    field = dprs.synthesise_roughness(
        np.random.default_rng(11), 256, spacing, lines,
        lambda k: dprs.band_density(k, k_lo, k_hi, 4 * wl.mean_square.values), 0.5)
    bed = dprs.winkler_bed(h.a, h.b, h.approach, h.load, spacing, 0.5 * h.approach)
    solved = dprs.rolling_equivalent_roughness(field, bed, 80, chunk_elements=20_000)
    exact, _ = exact_wheel_position(field, bed, 80)
    np.testing.assert_allclose(solved.equivalent - h.approach, exact, rtol=0,
                               atol=1e-12 * h.approach)
    assert solved.contact_fraction < 0.99            # springs do separate at the rim
    sure = dprs.sure_contact(bed, dprs.height_range(field, bed, 80))
    assert 0.5 < sure.sum() / bed.nominal.sum() < 0.95
    c = field[(np.arange(256)[:, None] + bed.ix[sure]) % 256, bed.iy[sure] + 80]
    assert np.all(c - bed.gap[sure] > exact[:, None])
    np.testing.assert_allclose(dprs.chord_sum(field, bed.ix[sure], bed.iy[sure], 80),
                               c.sum(axis=1), rtol=1e-12, atol=1e-12 * np.abs(c).max())


def test_contact_filter_linear_limit_closed_form_equals_spring_sum():
    """Small-roughness limit of the bed: the chords' closed-form transforms and the recursion
    over the lines' coherence equal the double sum over springs and lines, also where
    k·spacing is a multiple of 2π."""
    h = hertz()
    bed = dprs.winkler_bed(h.a, h.b, h.approach, h.load, 2.5e-4)
    k = np.concatenate([2 * np.pi / np.geomspace(1e-3, 16, 40),
                        2 * np.pi * np.array([1, 2]) / bed.spacing])
    nominal = bed.nominal
    x, iy = bed.x[nominal], bed.iy[nominal]
    ids = np.unique(iy)
    phase = np.exp(1j * k[:, None] * x[None, :]) / x.size
    w = np.stack([phase[:, iy == j].sum(axis=1) for j in ids], axis=1)
    y = ids * bed.spacing
    for decay in (0.0, 0.5):
        gamma = np.exp(-decay * k[:, None, None] * np.abs(y[:, None] - y[None, :])[None])
        reference = np.einsum("kj,kl,kjl->k", w, w.conj(), gamma).real
        np.testing.assert_allclose(dprs.linear_filter(k, bed, decay), reference, rtol=1e-9,
                                   atol=1e-15)


def _small_params(**filter_changes):
    params = copy.deepcopy(CONTACT)
    params["filter"]["dprs_2d"].update(realisations=1, levels=[
        {"spacing": 4e-5, "length": 0.0064}, {"spacing": 5e-4, "length": 0.128}])
    params["filter"].update(filter_changes)
    return params


def test_contact_filter_dataset_contract(tmp_path):
    ds = cf.contact_filter_dataset(_small_params(), MATERIAL, ROUGH)
    np.testing.assert_array_equal(ds.wavelength_band, ROUGH.wavelength_band)
    np.testing.assert_array_equal(ds.wavelength_lower, ROUGH.wavelength_lower)
    np.testing.assert_array_equal(ds.filter_db, ds.dprs2d_db)
    for name in ("dprs2d_linear_db", "dprs_linear_db", "analytic_db", "cnossos_db",
                 "dprs2d_level_db", "dprs2d_running_db"):
        assert name in ds
    assert np.all(np.isfinite(ds.filter_db))
    datasets.write(ds, tmp_path / "contact_filter.nc", {"contact": CONTACT}, [])
    analytic = cf.contact_filter_dataset(_small_params(method="analytic"), MATERIAL, ROUGH)
    np.testing.assert_array_equal(analytic.filter_db, analytic.analytic_db)


def test_contact_filter_table_method_and_shipped_cnossos_table():
    wavelength, level = cf.read_filter_table(CNOSSOS_CSV)
    assert dict(zip(np.round(wavelength, 6), level, strict=True)) == cf.CNOSSOS_A3_FILTER
    ds = cf.contact_filter_dataset(_small_params(method="table", table=str(CNOSSOS_CSV)),
                                   MATERIAL, ROUGH)
    on = np.isfinite(ds.cnossos_db)
    np.testing.assert_allclose(ds.filter_db.where(on, drop=True),
                               ds.cnossos_db.where(on, drop=True), atol=1e-9)
    # constant extrapolation: the end values hold outside 1.6-80 mm
    assert float(ds.filter_db.sel(wavelength_band=2e-4)) == pytest.approx(-27.3)
    assert float(ds.filter_db.sel(wavelength_band=16.0)) == pytest.approx(-0.3)


def test_contact_filter_bad_table_names_file_key_and_row(tmp_path):
    bad = tmp_path / "filter.csv"
    bad.write_text("wavelength_m,filter_db\n0.01,-10\n0.005,-20\n")
    params = _small_params(method="table", table=str(bad))
    with pytest.raises(ConfigError, match=rf"contact.filter.table = {bad}: row 3, column "
                                          "wavelength_m"):
        cf.check_contact_filter(params, "c.yaml")
    bad.write_text("lambda,db\n0.01,-10\n0.02,-5\n")
    with pytest.raises(ConfigError, match="row 1 must be the header 'wavelength_m,filter_db'"):
        cf.check_contact_filter(params, "c.yaml")
    with pytest.raises(ConfigError, match=r"c.yaml: contact.filter.table = .*no.csv: cannot "
                                          "read the file"):
        cf.check_contact_filter(_small_params(method="table", table=str(tmp_path / "no.csv")),
                                "c.yaml")
    with pytest.raises(ConfigError, match="c.yaml: contact.filter.table is null"):
        cf.check_contact_filter(_small_params(method="table", table=None), "c.yaml")
    bad.write_text("wavelength_m,filter_db\n0.01,-10\n0.02,-5\n")
    with pytest.raises(ConfigError, match="contact.filter.table_extrapolation"):
        cf.contact_filter_dataset(_small_params(method="table", table=str(bad),
                                                table_extrapolation="none"), MATERIAL, ROUGH)


def test_contact_filter_bad_config_names_key():
    with pytest.raises(ConfigError, match="c.yaml: contact.filter.method = 'dprs' does not "
                                          "say which DPRS filter.*dprs_linear.*dprs_2d"):
        cf.check_contact_filter(_small_params(method="dprs"), "c.yaml")
    params = _small_params(lateral_correlation="isotropic", correlation_length=None)
    with pytest.raises(ConfigError, match="c.yaml: contact.filter.correlation_length"):
        cf.check_contact_filter(params, "c.yaml")
    params = _small_params()
    params["filter"]["dprs_2d"]["coherence_decay"] = -1
    with pytest.raises(ConfigError, match="contact.filter.dprs_2d.coherence_decay"):
        cf.check_contact_filter(params, "c.yaml")
    params = _small_params()
    params["filter"]["dprs_2d"]["levels"] = [{"spacing": 1e-4, "length": 0.1}]
    with pytest.raises(ConfigError, match="c.yaml: contact.filter.dprs_2d.levels: finest "
                                          "spacing 0.0001 m does not resolve"):
        cf.check_dprs_coverage(params, CONFIG["roughness"], "c.yaml")
