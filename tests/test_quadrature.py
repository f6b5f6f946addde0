"""The response stage's frequency quadrature: exactness, Lorentzian peaks, break points,
coupled poles, and the adaptive rule against a fine uniform grid on the ring model."""

import numpy as np
import pytest
import xarray as xr

from ring_modes import ring_modes, ring_parameters
from rollnoise import bands, quadrature, roughness
from rollnoise import interaction as ia
from rollnoise import mobility as mb
from rollnoise.config import ConfigError
from test_response import DAMPING, N_MAX, _with_outputs

RNG = np.random.default_rng(11)
LOWER, UPPER = 20.0, 3000.0


def _random_poles(count=60, seed=5):
    rng = np.random.default_rng(seed)
    f = np.sort(rng.uniform(LOWER * 1.2, UPPER * 0.95, count))
    zeta = 10.0 ** rng.uniform(-4, -2, count)
    omega = 2 * np.pi * f
    return -zeta * omega + 1j * omega * np.sqrt(1 - zeta**2), f, zeta * f


def _lorentzian_integral(a, b, f, g):
    """∫_a^b 1/((x − f)² + g²) dx, analytic."""
    return (np.arctan((b - f) / g) - np.arctan((a - f) / g)) / g


def test_quadrature_integrates_constants_exactly_per_band():
    poles, _, _ = _random_poles()
    b = bands.third_octave_bands(25, 2500)
    breaks = np.concatenate([b["lower"], b["upper"], RNG.uniform(LOWER, UPPER, 17)])
    rule = quadrature.adaptive_quadrature(b["lower"][0], b["upper"][-1], poles, breaks)
    assert np.all(np.diff(rule.frequency) > 0) and np.all(rule.weight > 0)
    widths = rule.band_weights(b["lower"], b["upper"]) @ np.ones(rule.size)
    np.testing.assert_allclose(widths, b["upper"] - b["lower"], rtol=1e-12)
    # break points that differ in the last digits (edges computed twice) give no sliver panel
    twice = np.concatenate([breaks, np.nextafter(breaks, np.inf), breaks * (1 + 3e-16)])
    again = quadrature.adaptive_quadrature(b["lower"][0], b["upper"][-1], poles, twice)
    assert np.all(np.isfinite(again.weight)) and np.all(again.weight > 0)
    np.testing.assert_allclose(again.weight.sum(), b["upper"][-1] - b["lower"][0], rtol=1e-12)
    # no node on a break point: every node in exactly one band, even for shifted bands
    for shift in (0.0, 37.3, -512.6):
        w = rule.band_weights(b["lower"], b["upper"], shift)
        assert np.all(np.asarray(w.sum(axis=0)).ravel() <= rule.weight * (1 + 1e-12))


def _lorentzian_errors(rule, poles, f, g, amplitude, lower, upper):
    w = rule.band_weights(lower, upper)
    x = rule.frequency
    integrand = np.sum(amplitude[None, :] / ((x[:, None] - f[None, :]) ** 2 + g[None, :] ** 2),
                       axis=1)
    exact = np.sum(amplitude[None, :] * _lorentzian_integral(lower[:, None], upper[:, None],
                                                             f[None, :], g[None, :]), axis=1)
    return np.abs(10 * np.log10((w @ integrand) / exact))


def test_quadrature_integrates_lorentzian_peaks_to_0_005_db_and_detects_perturbed_weights():
    """Sums of sharp Lorentzians (ζ = 1e-4 … 1e-2, amplitudes over six decades) per band, to a
    quarter of the response stage's 0.02 dB target."""
    poles, f, g = _random_poles()
    amplitude = 10.0 ** RNG.uniform(-3, 3, f.size) * g**2
    b = bands.third_octave_bands(25, 2500)
    rule = quadrature.adaptive_quadrature(b["lower"][0], b["upper"][-1], poles,
                                          np.append(b["lower"], b["upper"][-1]))
    err = _lorentzian_errors(rule, poles, f, g, amplitude, b["lower"], b["upper"])
    assert err.max() < 0.005, err.max()
    # the check can fail: weights perturbed by 1 % (smoothly along the axis) are caught
    bent = quadrature.Quadrature(rule.frequency,
                                 rule.weight * (1 + 0.01 * np.sin(rule.frequency / 50.0)),
                                 "adaptive", rule.lower, rule.upper)
    assert _lorentzian_errors(bent, poles, f, g, amplitude, b["lower"], b["upper"]).max() > 0.005
    # a uniform grid with as many nodes misses the sharp peaks by far more
    uniform = quadrature.uniform_grid_quadrature(
        np.linspace(b["lower"][0], b["upper"][-1], rule.size))
    worst = _lorentzian_errors(uniform, poles, f, g, amplitude, b["lower"], b["upper"]).max()
    assert worst > 10 * err.max()


def test_quadrature_is_deterministic_and_needs_fewer_nodes_than_the_paper_grid():
    poles, _, _ = _random_poles()
    one = quadrature.adaptive_quadrature(LOWER, UPPER, poles, [100.0, 1000.0])
    two = quadrature.adaptive_quadrature(LOWER, UPPER, poles[::-1].copy(), [1000.0, 100.0])
    assert np.array_equal(one.frequency, two.frequency)
    assert np.array_equal(one.weight, two.weight)
    assert one.size < 0.25 * (UPPER - LOWER) / 0.1


def test_roughness_band_density_integrates_to_the_band_mean_square():
    """The exact roughness density on the adaptive rule: each wavelength band's mean square
    is recovered whatever the speed (the rule is cut at f = V/λ_edge)."""
    wl = bands.third_octave_bands(0.002, 0.5, reference=1.0)
    ms = RNG.uniform(1e-12, 1e-10, wl["lower"].size)
    for speed_kmh in (80.0, 280.0):
        v = speed_kmh / 3.6
        edges = np.append(wl["lower"], wl["upper"][-1])
        f_lo, f_hi = v / wl["upper"], v / wl["lower"]
        rule = quadrature.adaptive_quadrature(f_lo.min(), f_hi.max(), [],
                                              quadrature.roughness_breaks(speed_kmh, edges))
        g = roughness.band_density(rule.frequency, v, wl["lower"], wl["upper"], ms)
        per_band = rule.band_weights(f_lo[::-1], f_hi[::-1]) @ g
        np.testing.assert_allclose(per_band[::-1], ms, rtol=1e-12)


def _sdof_mobility(mass, stiffness, damping_ratio):
    """A one-mode wheel (vertical only) in the mobility dataset layout: receptance
    1/(m s² + c s + K) = Σ R_j/(s − λ_j), contact mobility s Σ R_j/(s − λ_j)."""
    c = 2 * damping_ratio * np.sqrt(stiffness * mass)
    lam = np.roots([mass, c, stiffness])
    residue = np.array([1.0, -1.0]) / (mass * (lam[0] - lam[1]))
    contact = np.zeros((1, 1, 2, 2, 2), complex)
    contact[0, 0, :, 0, 0] = residue
    return xr.Dataset({
        "poles": (("model", "n", "pole"), lam[None, None, :]),
        "contact_residue": (("model", "n", "pole", "direction", "force_direction"), contact),
        "rigid_body_inverse_mass": (("direction", "force_direction"), np.zeros((2, 2))),
        "velocity_frequency_offset": (("model", "n"), np.zeros((1, 1))),
    }, coords={"model": ["nonrotating"], "n": [0], "direction": ["radial", "axial"],
               "force_direction": ["radial", "axial"]})


def _contact_spring(k):
    """Y_t(f) of a vertical contact spring k (a stiff lateral direction with no root)."""
    def y_track(f):
        out = np.zeros((np.size(f), 2, 2), complex)
        out[:, 0, 0] = 2j * np.pi * np.asarray(f) / k
        out[:, 1, 1] = 1.0
        return out
    return y_track


def test_coupled_poles_of_a_mode_on_a_contact_spring_are_the_stiffened_oscillator():
    """A mode (m, K, ζ) in series with a contact spring k: the roots of det[Y_w + Y_t] are those
    of m s² + c s + (K + k) = 0 (the lateral direction is a stiff spring with no root)."""
    m, big_k, k = 20.0, 20.0 * (2 * np.pi * 1500.0) ** 2, 1.1e9
    mob = _sdof_mobility(m, big_k, 1e-4)

    y_track = _contact_spring(k)

    roots = ia.coupled_poles(mob, "nonrotating", y_track, 100.0, 10000.0)
    c = 2 * 1e-4 * np.sqrt(big_k * m)
    expected = np.roots([m, c, big_k + k])
    expected = expected[expected.imag > 0]
    assert roots.size == 1
    np.testing.assert_allclose(roots, expected, rtol=1e-9)
    assert abs(roots[0].imag / (2 * np.pi) - 1500.0) > 300      # 409 Hz from the free mode


def test_coupled_poles_of_a_degenerate_pair_are_the_coupled_root_alone():
    """The mode of the previous test split over ±n (half the residue each, the nonrotating
    wheel's degenerate pair): one combination couples (the stiffened oscillator), the other
    leaves the realisation an eigenvalue on the free pole, which is a pole of det Y, not a
    root, and must not be returned."""
    m, big_k, k = 20.0, 20.0 * (2 * np.pi * 1500.0) ** 2, 1.1e9
    one = _sdof_mobility(m, big_k, 1e-4)
    pair = xr.concat([one.assign_coords(n=[-1]), one.assign_coords(n=[1])], dim="n",
                     data_vars=["poles", "contact_residue", "velocity_frequency_offset"])
    pair["contact_residue"] = 0.5 * pair["contact_residue"]
    roots = ia.coupled_poles(pair, "nonrotating", _contact_spring(k), 100.0, 10000.0)
    expected = np.roots([m, 2 * 1e-4 * np.sqrt(big_k * m), big_k + k])
    np.testing.assert_allclose(roots, expected[expected.imag > 0], rtol=1e-9)


@pytest.mark.parametrize("coupled_hz", [1580.0, 1995.0, 2000.5, 2010.0, 2600.0])
def test_coupled_pole_is_found_once_wherever_it_falls_against_the_windows(coupled_hz):
    """The eigenvalue windows (one-third octaves from 100 Hz: edges at 1587, 2000, 2520 Hz)
    freeze the track at their centres; a coupled pole near or across a window edge from its
    free mode must still be found, once."""
    m, f0 = 20.0, 1500.0
    big_k = m * (2 * np.pi * f0) ** 2
    k = m * (2 * np.pi) ** 2 * (coupled_hz**2 - f0**2)
    mob = _sdof_mobility(m, big_k, 1e-4)

    y_track = _contact_spring(k)

    roots = ia.coupled_poles(mob, "nonrotating", y_track, 100.0, 10000.0)
    expected = np.roots([m, 2 * 1e-4 * np.sqrt(big_k * m), big_k + k])
    assert roots.size == 1
    np.testing.assert_allclose(roots, expected[expected.imag > 0], rtol=1e-9)



def _many_mode_mobility(count=160, seed=7, damping_ratio=1e-4):
    """A wheel of ``count`` unit-mass modes 100 Hz–12 kHz (density growing with f, as a
    wheel's), each with a random real contact shape φ (radial, axial): residues ±φφᵀ/(λ+ − λ−)
    at its two poles, every mode strongly coupled to a stiff contact."""
    rng = np.random.default_rng(seed)
    f0 = np.sqrt(rng.uniform(100.0**2, 12000.0**2, count))
    w0 = 2 * np.pi * f0
    lam_p = -damping_ratio * w0 + 1j * w0 * np.sqrt(1 - damping_ratio**2)
    lam_m = np.conj(lam_p)
    phi = rng.normal(size=(count, 2)) * 0.3
    outer = phi[:, :, None] * phi[:, None, :]
    gap = (lam_p - lam_m)[:, None, None]
    contact = np.concatenate([outer / gap, -outer / gap])[None, None]
    return xr.Dataset({
        "poles": (("model", "n", "pole"), np.concatenate([lam_p, lam_m])[None, None]),
        "contact_residue": (("model", "n", "pole", "direction", "force_direction"), contact),
        "rigid_body_inverse_mass": (("direction", "force_direction"), np.zeros((2, 2))),
        "velocity_frequency_offset": (("model", "n"), np.zeros((1, 1))),
    }, coords={"model": ["nonrotating"], "n": [0], "direction": ["radial", "axial"],
               "force_direction": ["radial", "axial"]})


def _whole_window_zeros(lam, a, b, d, low, high):
    """Reference: every eigenvalue of the whole realisation Λ − B D⁻¹ (A Λ)ᵀ (numpy's general
    eigensolver) with imaginary part in [low, high)."""
    values = np.linalg.eigvals(np.diag(lam) - b @ np.linalg.inv(d) @ (a * lam[:, None]).T)
    return values[(values.imag >= low) & (values.imag < high)]


@pytest.mark.parametrize("seed", [7, 8])
def test_window_zeros_in_pieces_are_the_eigenvalues_of_the_whole_realisation(seed):
    """_window_zeros (reduced realisations per piece, refined on det Y) returns the in-window
    eigenvalues of the whole realisation (reference: its full eigen-solve), each once, for
    150 lightly damped unit-mass modes (residues C_k = φφᵀ/(λ_k − λ̄_k), written a_k b_kᵀ)
    on a contact spring, with a degenerate pair of equal residues among them (its uncoupled
    combination is an eigenvalue on the free pole, not a zero of det Y: not in the
    reference)."""
    rng = np.random.default_rng(seed)
    f = np.sort(np.sqrt(rng.uniform(50.0**2, 12000.0**2, 150)))
    phi = rng.normal(size=(150, 2)) * 0.3
    pair = np.searchsorted(f, 8000.0)
    f[pair], phi[pair] = f[pair + 1], phi[pair + 1]          # the degenerate pair at 8 kHz
    lam = 2 * np.pi * f * (-1e-4 + 1j)
    scale = 1.0 / (lam - np.conj(lam))
    a = scale[:, None] * phi * phi[:, :1]                    # C_k[:, 0]
    b = phi / phi[:, :1]                                     # C_k[0, :]/C_k[0, 0]
    s0 = 2j * np.pi * 8000.0
    d = (s0 / 1.1e9 + 2e-6) * np.eye(2) + np.array([[0, 1e-6], [1e-6, s0 / 5e8]])
    low, high = 2 * np.pi * 6000.0, 2 * np.pi * 10000.0
    ref = _whole_window_zeros(lam, a, b, d, low, high)
    on_pole = np.abs(ref[:, None] - lam[None, :]).min(axis=1) < 1e-9 * np.abs(ref)
    assert on_pole.sum() == 1
    ref = np.sort_complex(ref[~on_pole])
    got = np.sort_complex(ia._window_zeros(lam, a, b, d, low, high))
    assert ref.size > 30 and got.size == ref.size
    np.testing.assert_allclose(got, ref, rtol=1e-12)


def test_coupled_poles_in_pieces_equal_those_of_the_whole_realisations(monkeypatch):
    """coupled_poles of a 160-mode wheel on the ring tests' track: the windows solved in
    pieces give the roots of the windows solved whole (each window's realisation by the full
    eigen-solve, _DIRECT_POLES above the pole count), and each is a root of det[Y_w + Y_t]."""
    mob = _many_mode_mobility()
    pieces = ia.coupled_poles(mob, "nonrotating", _track_function, 100.0, 10000.0)
    monkeypatch.setattr(ia, "_DIRECT_POLES", 10**6)
    whole = ia.coupled_poles(mob, "nonrotating", _track_function, 100.0, 10000.0)
    assert whole.size > 100
    assert pieces.size == whole.size
    np.testing.assert_allclose(pieces, whole, rtol=1e-10)
    poles, residues = ia._contact_terms(mob, "nonrotating")
    y_w = np.einsum("sk,kij->sij", pieces[:, None] / (pieces[:, None] - poles), residues)
    y = y_w + _track_function(pieces.imag / (2 * np.pi))
    det = y[:, 0, 0] * y[:, 1, 1] - y[:, 0, 1] * y[:, 1, 0]
    size = np.abs(y[:, 0, 0] * y[:, 1, 1]) + np.abs(y[:, 0, 1] * y[:, 1, 0])
    assert np.median(np.abs(det) / size) < 1e-3

@pytest.fixture(scope="module")
def ring():
    return _with_outputs(ring_modes(ring_parameters(coupling=0.3), n_max=N_MAX))


def _track_function(f):
    """Rail and contact mobility of the ring tests as functions of frequency (a smooth rail,
    a stiff contact spring and a creep damper)."""
    w = 2 * np.pi * np.asarray(f, dtype=float)
    y = np.zeros((w.size, 2, 2), complex)
    y[:, 0, 0] = 1e-4 / (1 + 1j * w / 2000) * (1 + 0.2j) + 1j * w / 1.1e9
    y[:, 1, 1] = 2e-4 / (1 + 1j * w / 1000) * (1 + 0.3j) + 1j * w / 0.9e9 + 1 / 1.5e5
    y[:, 0, 1] = y[:, 1, 0] = 0.2 * np.sqrt((y[:, 0, 0] - 1j * w / 1.1e9)
                                            * (y[:, 1, 1] - 1j * w / 0.9e9 - 1 / 1.5e5))
    return y


def test_coupled_poles_are_converged_and_each_found_once():
    """coupled_poles of the 160-mode wheel: the Newton iteration runs to convergence, so more
    steps do not move a root (within 1e-5 of its half-width |Re s|), and a root found by two
    overlapping windows is returned once (no two roots within 1e-3 half-widths)."""
    mob = _many_mode_mobility()
    roots = ia.coupled_poles(mob, "nonrotating", _track_function, 100.0, 10000.0)
    more = ia.coupled_poles(mob, "nonrotating", _track_function, 100.0, 10000.0,
                            iterations=80)
    assert roots.size > 100 and roots.size == more.size
    assert np.all(np.abs(roots - more) <= 1e-5 * np.abs(roots.real))
    gap = np.abs(roots[:, None] - roots[None, :]) / np.abs(roots.real)[:, None]
    np.fill_diagonal(gap, np.inf)
    assert gap.min() > 1e-3


def test_roots_found_before_equal_the_pairwise_comparison():
    """_found_before (neighbours in imaginary part only) against every pair: roots with twins
    displaced by less, and by more, than their tolerance, equal imaginary parts, and twins
    with another root between them in imaginary part."""
    rng = np.random.default_rng(3)
    s = -rng.uniform(1.0, 100.0, 300) + 1j * rng.uniform(0.0, 1e4, 300)
    twins = s[:120] + rng.uniform(-2.0, 2.0, 120) * 1e-4 * np.abs(s[:120].real)
    same = s[120:140].real * 0.5 + 1j * s[120:140].imag
    # a broad root between a root and its twin in imaginary part: the twin is two behind
    between = -500.0 + 1j * (s[140:160].imag + 0.5e-4 * np.abs(s[140:160].real))
    above = s[140:160] + 0.8e-4j * np.abs(s[140:160].real)
    s = np.concatenate([s, twins, same, between, above])
    s = s[np.lexsort((s.real, s.imag))]
    tolerance = 1e-4 * np.abs(s.real)
    close = np.abs(s[:, None] - s[None, :]) <= tolerance[:, None]
    expected = np.tril(close, -1).any(axis=1)
    assert 20 < expected.sum() < 120
    np.testing.assert_array_equal(ia._found_before(s, tolerance), expected)


def _ring_response(ring, mob, rule, band_set, speed, keep_modal=False, models=None):
    wl = bands.third_octave_bands(0.005, 2.0, reference=1.0)
    ms = 1e-12 * (wl["centre"] / 0.1) ** 2
    v = speed / 3.6
    g = (roughness.band_density(rule.frequency, v, wl["lower"], wl["upper"], ms)
         if rule.kind == "adaptive" else None)
    y = _track_function(rule.frequency)
    return ia.response_bands(mob, ring, rule, y, np.zeros_like(y), g, band_set=band_set,
                             keep_modal=keep_modal, models=models)


@pytest.mark.slow
def test_quadrature_ring_model_adaptive_equals_fine_uniform_to_0_02_db(ring):
    """Every model, band contact forces, mean squares per n and component and point values:
    the adaptive rule (poles + coupled poles) against midpoint bins of 0.01 Hz, in every band
    within 30 dB of the maximum. A rule with 1 % smoothly perturbed weights fails the check."""
    speed = 300.0
    mob = mb.wheel_mobility(ring, speed, models=mb.MODELS, damping=DAMPING)
    band_set = {k: v[3:-3] for k, v in bands.third_octave_bands(20, 2500).items()}
    span = (band_set["lower"][0], band_set["upper"][-1])
    wl = bands.third_octave_bands(0.005, 2.0, reference=1.0)
    edges = np.append(band_set["lower"], band_set["upper"][-1])
    offsets = mob["velocity_frequency_offset"].values / (2 * np.pi)
    breaks = np.concatenate([edges, quadrature.shifted_breaks(edges, offsets),
                             quadrature.roughness_breaks(speed, np.append(wl["lower"],
                                                                          wl["upper"][-1]))])
    extra = [ia.coupled_poles(mob, m, _track_function, *span) for m in mb.MODELS]
    poles = np.concatenate([mob["poles"].values.ravel(), *extra])
    rule = quadrature.adaptive_quadrature(*span, poles, breaks)
    step = 0.01
    count = int(round((span[1] - span[0]) / step))
    centres = span[0] + (span[1] - span[0]) / count * (np.arange(count) + 0.5)
    fine = quadrature.Quadrature(centres, np.full(count, (span[1] - span[0]) / count),
                                 "adaptive", *span)          # midpoint bins, exact density
    ref = _ring_response(ring, mob, fine, band_set, speed)
    names = ("contact_force", "mean_square_velocity", "point_mean_square_velocity")

    def worst(rule_, models=None):
        got = _ring_response(ring, mob, rule_, band_set, speed, models=models)
        out = 0.0
        for name in names:
            r = ref[name].sel(model=got["model"].values)
            r = np.moveaxis(r.values, r.dims.index("band"), -1)
            a = np.moveaxis(got[name].values, got[name].dims.index("band"), -1)
            keep = 10 * np.log10(r) > 10 * np.log10(r.max(axis=-1, keepdims=True)) - 30
            out = max(out, np.abs(10 * np.log10(a[keep] / r[keep])).max())
        return out

    assert rule.size < 0.05 * count
    assert worst(rule) < 0.02
    # the response stage's rules: one per group of models with the same poles, from the
    # group's own poles and coupled poles (interaction.group_rules)
    frequency = {"min_hz": 40.0, "max_hz": 1250.0, "grid": "adaptive"}
    groups = ia.group_rules(frequency, mob, speed, np.append(wl["lower"], wl["upper"][-1]),
                            _track_function)
    assert sorted(m for g, _, _ in groups for m in g) == sorted(mb.MODELS)
    for group, group_rule, group_bands in groups:
        np.testing.assert_array_equal(group_bands["nominal"], band_set["nominal"])
        assert group_rule.size < rule.size
        assert worst(group_rule, group) < 0.02
    bent = quadrature.Quadrature(rule.frequency,
                                 rule.weight * (1 + 0.01 * np.sin(rule.frequency / 50.0)),
                                 "adaptive", rule.lower, rule.upper)
    assert worst(bent) > 0.02


def test_modal_cross_spectra_on_the_adaptive_rule_equal_eq36_for_the_gram_form(ring):
    """The modal cross-spectra (radiation.model: modal) use the same adaptive rule, including
    the rotating-frame model's shifted bands: with R_n = ρ0c0σS(Γ_r + Γ_a)/2, σ_r = σ_z, the
    modal power equals eq. (36) from the mean squares of the same rule."""
    from rollnoise import soundpower as sw
    from test_response import _radiation

    speed = 250.0
    mob = mb.wheel_mobility(ring, speed, models=mb.MODELS, damping=DAMPING)
    band_set = {k: v[3:-3] for k, v in bands.third_octave_bands(20, 2500).items()}
    edges = np.append(band_set["lower"], band_set["upper"][-1])
    offsets = mob["velocity_frequency_offset"].values / (2 * np.pi)
    rule = quadrature.adaptive_quadrature(
        band_set["lower"][0], band_set["upper"][-1], mob["poles"].values,
        np.concatenate([edges, quadrature.shifted_breaks(edges, offsets)]))
    resp = _ring_response(ring, mob, rule, band_set, speed, keep_modal=True)
    centres = resp["band_centre"].values
    sigma = RNG.uniform(0.1, 1.0, (N_MAX + 1, centres.size))
    rad = _radiation(N_MAX, centres, sigma, sigma)
    area = 0.4
    gram = (ring["surface_gram_radial"] + ring["surface_gram_axial"]).values
    rad["radiation_resistance"] = (("n", "frequency", "mode", "mode2"),
                                   (1.2 * 343 * area * sigma[:, :, None, None]
                                    * gram[:, None] / 2).astype(complex))
    params = {"min_hz": 20.0, "max_hz": 2500.0, "step_hz": 1.0}
    eff = sw.swl_dataset([resp], rad, {"model": "efficiency"}, params,
                         areas={"radial": area, "axial": area})
    mod = sw.swl_dataset([resp], rad, {"model": "modal"}, params)
    np.testing.assert_allclose(mod["sound_power"].sum("component").values,
                               eff["sound_power"].sum("component").values, rtol=1e-10)


def test_frequency_config_errors_name_the_key():
    base = {"min_hz": 10.0, "max_hz": 10000.0, "step_hz": 0.1}
    with pytest.raises(ConfigError, match="frequency.grid"):
        quadrature.check_frequency({**base, "grid": "log"})
    with pytest.raises(ConfigError, match="frequency.adaptive.points_per_bandwidth"):
        quadrature.check_frequency({**base, "adaptive": {"points_per_bandwidth": 0}})
    with pytest.raises(ConfigError, match="frequency.adaptive.max_width"):
        quadrature.check_frequency({**base, "adaptive": {"max_width": 2.0}})
    quadrature.check_frequency(base)


def test_wheel_sums_equal_the_direct_sums_over_poles():
    """_wheel_sums (chunked Cauchy rows, the derivative from P² times −λ_k C_k) equals the
    straightforward sums Σ_k z C_k/(z − λ_k) and −Σ_k λ_k C_k/(z − λ_k)², written here per
    root, for roots spread over several chunks and a chunk size that does not divide them."""
    mob = _many_mode_mobility()
    poles, residues = ia._contact_terms(mob, "nonrotating")
    rng = np.random.default_rng(3)
    z = (-rng.uniform(1, 50, 37) + 2j * np.pi * rng.uniform(100, 10000, 37))
    y, dy = ia._wheel_sums(z, poles, residues.reshape(-1, 4), chunk=16)
    y_ref = np.array([np.einsum("k,kij->ij", s / (s - poles), residues) for s in z])
    dy_ref = np.array([np.einsum("k,kij->ij", -poles / (s - poles) ** 2, residues) for s in z])
    np.testing.assert_allclose(y, y_ref, rtol=0, atol=1e-13 * np.abs(y_ref).max())
    np.testing.assert_allclose(dy, dy_ref, rtol=0, atol=1e-13 * np.abs(dy_ref).max())
