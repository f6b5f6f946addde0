"""Rail vibration along the track: closed-form spatial integral and decay rate of the
Timoshenko two-layer track against independent numerical references and the wave limit."""

import numpy as np
import pytest
import yaml

from rollnoise import rail, track

TRACK = yaml.safe_load(open("config/config.yaml"))["track"]
FREQUENCIES = np.array([63.0, 250.0, 800.0, 2000.0, 5000.0])


@pytest.mark.parametrize("direction", ["vertical", "lateral"])
def test_transfer_receptance_at_the_force_is_the_point_receptance(direction):
    omega = 2 * np.pi * FREQUENCIES
    point = track.rail_point_mobility(FREQUENCIES, TRACK, direction) / (1j * omega)
    np.testing.assert_allclose(rail.transfer_receptance(FREQUENCIES, 0.0, TRACK, direction)[:, 0],
                               point, rtol=1e-12)


@pytest.mark.parametrize("direction", ["vertical", "lateral"])
def test_transfer_receptance_is_the_inverse_fourier_transform(direction):
    """α(x) against a direct numerical inverse transform of W(k) = (k² + c1)/(κGA D(k))."""
    x = np.array([0.3, 1.7, 6.0])
    for f in (250.0, 2000.0):
        omega = 2 * np.pi * f
        p = track.direction_parameters(TRACK, direction)
        s = track.support_stiffness(omega, **p.pop("support"))
        ei, kga, m, rho_i = (p["bending_stiffness"], p["shear_stiffness"],
                             p["mass_per_length"], p["rotational_inertia"])
        k = np.linspace(-400.0, 400.0, 2_000_001)
        w = (ei * k**2 + kga - rho_i * omega**2) / (
            kga * k**2 * (ei * k**2 - rho_i * omega**2)
            + (s - m * omega**2) * (ei * k**2 + kga - rho_i * omega**2))
        numeric = [np.trapezoid(w * np.exp(-1j * k * xi), k) / (2 * np.pi) for xi in x]
        closed = rail.transfer_receptance(f, x, TRACK, direction)[0]
        np.testing.assert_allclose(closed, numeric, rtol=2e-4, atol=1e-4 * abs(closed[0]))


@pytest.mark.parametrize("direction", ["vertical", "lateral"])
def test_integrated_squared_receptance_matches_a_numerical_integral_over_x(direction):
    x = np.linspace(0.0, 400.0, 400_001)
    numeric = [2 * np.trapezoid(np.abs(rail.transfer_receptance(f, x, TRACK, direction)[0]) ** 2,
                                x) for f in FREQUENCIES]
    closed = rail.integrated_squared_receptance(FREQUENCIES, TRACK, direction)
    np.testing.assert_allclose(closed, numeric, rtol=1e-5)
    assert np.all(closed > 0)


def test_decay_rate_tends_to_the_propagating_wave_decay():
    """Between the decay of the near field (≈ 3 kHz) and the cut-on of the second, shear-type
    wave of the Timoshenko rail (≈ 6 kHz) one propagating bending wave carries the response:
    DR → 20 lg(e) |Im k| of that wave."""
    f = np.array([3000.0, 4000.0, 5000.0])
    np.testing.assert_allclose(rail.decay_rate(f, TRACK, "vertical"),
                               track.wave_decay_rate(f, TRACK, "vertical"), rtol=0.02)


def test_decay_rate_grows_with_rail_damping_and_a_stiff_pad_couples_more():
    base = rail.decay_rate(FREQUENCIES, TRACK, "vertical")
    damped = rail.decay_rate(FREQUENCIES, dict(TRACK, rail_loss_factor=0.1), "vertical")
    assert np.all(damped > base)
    stiff = dict(TRACK, vertical=dict(TRACK["vertical"],
                                      pad_stiffness=4 * TRACK["vertical"]["pad_stiffness"]))
    centres, soft_bands = rail.band_decay_rate(TRACK, "vertical", 500.0, 1000.0)
    _, stiff_bands = rail.band_decay_rate(stiff, "vertical", 500.0, 1000.0)
    # above the cut-on of the rail on its pads a stiffer pad couples the rail to the damped
    # sleeper layer more strongly: the rail's vibration decays faster
    assert np.all(stiff_bands > 2 * soft_bands), (soft_bands, stiff_bands)
    assert list(centres) == [500.0, 630.0, 800.0, 1000.0]


@pytest.mark.parametrize("direction", ["vertical", "lateral"])
def test_sleeper_transmissibility_carries_the_support_force(direction):
    """The pad force s_p (w_r − w_s) = s_p (1 − T) w_r is the two-layer support stiffness of the
    track model times w_r; at 0 Hz T = s_p/(s_p + s_b) (the springs in series)."""
    f = np.array([0.0, 50.0, 120.0, 400.0, 3000.0])
    support = track.direction_parameters(TRACK, direction)["support"]
    t = rail.sleeper_transmissibility(f, TRACK, direction)
    s_p = support["pad_stiffness"] * (1 + 1j * support["pad_loss_factor"]) / \
        support["support_spacing"]
    np.testing.assert_allclose(s_p * (1 - t), track.support_stiffness(2 * np.pi * f, **support),
                               rtol=1e-12)
    s_b = support["ballast_stiffness"] * (1 + 1j * support["ballast_loss_factor"]) / \
        support["support_spacing"]
    assert abs(t[0] - s_p / (s_p + s_b)) < 1e-12


def _far_field_efficiency(f, a, b, c0=343.0):
    """σ from the far field: (k²S/4π²) ∫ over the hemisphere of |sinc(k_x a/2) sinc(k_y b/2)|²."""
    k = 2 * np.pi * f / c0
    th, wt = np.polynomial.legendre.leggauss(300)
    th, wt = (th + 1) * np.pi / 4, wt * np.pi / 4
    ph, wp = np.polynomial.legendre.leggauss(600)
    ph, wp = (ph + 1) * np.pi, wp * np.pi
    t, p = np.meshgrid(th, ph, indexing="ij")
    d = np.sinc(k * np.sin(t) * np.cos(p) * a / (2 * np.pi)) * \
        np.sinc(k * np.sin(t) * np.sin(p) * b / (2 * np.pi))
    return k**2 * a * b / (4 * np.pi**2) * np.sum(d**2 * np.sin(t) * wt[:, None] * wp[None, :])


SLEEPER_FACE = (1.25, 0.25)               # half a monobloc sleeper's top face (m)


def test_sleeper_piston_efficiency_equals_the_far_field_power():
    """Sleeper radiation model (a baffled rectangular piston): the near-field Rayleigh integral
    against the far-field power of the same piston (an independent formula)."""
    a, b = SLEEPER_FACE
    f = np.array([50.0, 200.0, 1000.0, 3000.0])
    sigma = rail.piston_radiation_efficiency(f, a, b)
    np.testing.assert_allclose(sigma, [_far_field_efficiency(x, a, b) for x in f], rtol=1e-9)


@pytest.mark.parametrize("frequency", [2.0, 5.0])
def test_sleeper_piston_efficiency_low_frequency_limit(frequency):
    """σ → k²S/(2π) for k√S ≪ 1 (a baffled piston small compared with the wavelength)."""
    a, b = SLEEPER_FACE
    k = 2 * np.pi * frequency / 343.0
    low = rail.piston_radiation_efficiency(frequency, a, b)[0]
    assert abs(low / (k**2 * a * b / (2 * np.pi)) - 1) < 1e-3


def test_sleeper_piston_efficiency_tends_to_one_at_high_ka():
    """σ → 1 for k·min(a, b) ≫ 1 (k b = 37–73 here)."""
    a, b = SLEEPER_FACE
    high = rail.piston_radiation_efficiency(np.array([8000.0, 10000.0, 16000.0]), a, b)
    assert np.all(np.abs(high - 1) < 0.01)
