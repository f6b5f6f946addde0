"""Rotation: frames, effects, tracking, analytic ring results, critical speed (paper §2, §4)."""

import itertools

import numpy as np
import pytest
import scipy.linalg

from ring_modes import physical_matrices, ring_modes, ring_parameters
from rollnoise import rotation as rot

SPEEDS = np.arange(0.0, 501.0, 25.0)
ALL_SUBSETS = [c for k in range(4) for c in itertools.combinations(rot.EFFECTS, k)]


@pytest.fixture(scope="module")
def ring():
    return ring_modes(n_max=5)


def test_effects_off_lagrangian_is_f0_and_eulerian_is_shifted(ring):
    for frame in rot.FRAMES:
        ds = rot.natural_frequencies(ring, speeds_kmh=SPEEDS, frame=frame, effects=())
        f0 = ds["f0"].values[:, :, None]
        expected = f0 if frame == "lagrangian" else (
            f0 - ds["n"].values[:, None, None] * ds["omega"].values / (2 * np.pi))
        error = np.abs(ds["f"].values - expected)
        assert np.all(error <= 1e-9 * f0), error.max()   # relative to each mode's f0


@pytest.mark.parametrize("effects", ALL_SUBSETS, ids=lambda c: "+".join(c) or "none")
def test_eulerian_equals_lagrangian_minus_n_omega(ring, effects):
    """ω_E = ω_L − nΩ (eq. 22), each frame solved from its own equations (eqs. 14 and 21)."""
    lag = rot.natural_frequencies(ring, speeds_kmh=SPEEDS, frame="lagrangian", effects=effects)
    eul = rot.natural_frequencies(ring, speeds_kmh=SPEEDS, frame="eulerian", effects=effects)
    n = lag["n"].values[:, None, None]
    expected = lag["f"].values - n * lag["omega"].values / (2 * np.pi)
    scale = np.abs(lag["f"].values).max()
    np.testing.assert_allclose(eul["f"].values, expected, rtol=0, atol=1e-6 * scale)


def _physical_roots(p, n, omega, frame, effects):
    """Independent reference: eq. (26) for the physical (not modal) complex ring matrices."""
    m = physical_matrices(p, n)
    g = m["G"] if "gyroscopic" in effects else 0 * m["G"]
    b = m["B"] if "centrifugal" in effects else 0 * m["B"]
    kg = m["Kg"] if "stress_stiffening" in effects else 0 * m["Kg"]
    if frame == "eulerian":                       # eq. (21)
        b = b - 2j * n * g - (1j * n) ** 2 * m["M"]
        g = g + 1j * n * m["M"]
    k = m["K"] + omega**2 * (kg - b)
    z = np.zeros_like(m["M"])
    lhs = np.block([[2 * omega * g, m["M"]], [m["M"], z]])
    rhs = np.block([[k, z], [z, -m["M"]]])
    lam = scipy.linalg.eigvals(-rhs, lhs)         # λ A x + B x = 0
    return np.sort((lam / 1j).real)


@pytest.mark.parametrize("frame", rot.FRAMES)
@pytest.mark.parametrize("effects", [("gyroscopic",), ("gyroscopic", "centrifugal"),
                                     rot.EFFECTS])
def test_frequencies_match_physical_state_space_roots(frame, effects):
    p = ring_parameters()
    modes = ring_modes(p, n_max=4)
    speeds = np.array([80.0, 350.0, 500.0])
    ds = rot.natural_frequencies(modes, speeds_kmh=speeds, frame=frame, effects=effects)
    for n in range(-4, 5):
        for s, omega in enumerate(ds["omega"].values):
            roots = _physical_roots(p, n, omega, frame, effects)
            ours = ds["f"].sel(n=n).values[:, s] * 2 * np.pi
            # every tracked branch is a root of the physical problem
            err = np.min(np.abs(roots[None, :] - ours[:, None]), axis=1)
            assert np.all(err < 1e-8 * np.abs(roots).max()), (n, omega, err)
            # and the branches are distinct roots (no root taken twice)
            assert len(np.unique(np.round(ours, 6))) == len(ours)


def test_bryan_inextensional_ring_split():
    """Bryan (1890): a thin inextensional ring spinning at Ω; flexural waves in the rotating
    frame split by ±2nΩ/(n²+1) about ω0 (exactly ω = ±a + √(ω0² + a²), a = 2nΩ/(n²+1))."""
    p = ring_parameters(foundation=0.0, extension_factor=1e6)   # inextensional limit
    modes = ring_modes(p, n_max=5)
    speed = 500.0
    ds = rot.natural_frequencies(modes, speeds_kmh=[speed], frame="lagrangian",
                                 effects=("gyroscopic",), harmonics=[-5, -4, -3, -2, 2, 3, 4, 5])
    omega = float(ds["omega"][0])
    for n in (2, 3, 4, 5):
        k = int(np.argmin(ds["f0"].sel(n=n).values))         # flexural mode is the lowest
        w0 = 2 * np.pi * float(ds["f0"].sel(n=n, mode=k))
        a = 2 * n * omega / (n**2 + 1)
        backward = 2 * np.pi * float(ds["f"].sel(n=n, mode=k)[0])
        forward = 2 * np.pi * float(ds["f"].sel(n=-n, mode=k)[0])
        np.testing.assert_allclose(backward, a + np.sqrt(w0**2 + a**2), rtol=1e-5)
        np.testing.assert_allclose(forward, -a + np.sqrt(w0**2 + a**2), rtol=1e-5)


def test_rotating_ring_with_centrifugal_and_hoop_stress():
    """Endo et al. (1984), Huang & Soedel (1987): inextensional ring with Coriolis, centrifugal
    and hoop-stress terms, rotating frame: ω = [2nΩ + √((n²+1)²ω0² + n²(n²−1)²Ω²)]/(n²+1)
    (backward; forward with −2nΩ)."""
    p = ring_parameters(foundation=0.0, extension_factor=1e6)
    modes = ring_modes(p, n_max=4)
    ds = rot.natural_frequencies(modes, speeds_kmh=[300.0, 500.0], frame="lagrangian",
                                 effects=rot.EFFECTS, harmonics=[-4, -3, -2, 2, 3, 4])
    for n in (2, 3, 4):
        k = int(np.argmin(ds["f0"].sel(n=n).values))
        w0 = 2 * np.pi * float(ds["f0"].sel(n=n, mode=k))
        for s, om in enumerate(ds["omega"].values):
            root = np.sqrt((n**2 + 1) ** 2 * w0**2 + n**2 * (n**2 - 1) ** 2 * om**2)
            for sign in (1, -1):
                expected = (sign * 2 * n * om + root) / (n**2 + 1)
                got = 2 * np.pi * float(ds["f"].sel(n=sign * n, mode=k)[s])
                np.testing.assert_allclose(got, expected, rtol=1e-5)


def test_tracking_follows_eigenvectors_through_crossings(ring):
    """The axial mode is uncoupled from the in-plane ones in the ring: with G only its
    Eulerian frequency is exactly f0 − nΩ/2π, even where it crosses in-plane branches (which
    sort order would swap)."""
    speeds = np.arange(0.0, 3001.0, 50.0)
    ds = rot.natural_frequencies(ring, speeds_kmh=speeds, frame="eulerian",
                                 effects=("gyroscopic",))
    axial = ds["label"] == "axial"
    n = ds["n"].values[:, None]
    crossings = 0
    for i, k in zip(*np.nonzero(axial.values), strict=True):
        f = ds["f"].values[i, k]
        expected = ds["f0"].values[i, k] - n[i] * ds["omega"].values / (2 * np.pi)
        np.testing.assert_allclose(f, expected, rtol=0, atol=1e-8 * ds["f0"].values.max())
        others = np.delete(ds["f"].values[i], k, axis=0)
        crossings += np.count_nonzero(np.diff(np.sign(others - f), axis=1))
    assert crossings > 0      # the test really passes through crossings


def test_critical_speed_matches_direct_singular_stiffness():
    """At the critical speed the Eulerian static stiffness K + Ω²(K_g − B_n) is singular:
    K v = Ω² (B_n − K_g) v, a generalized eigenproblem in Ω² solved with physical matrices."""
    p = ring_parameters()
    modes = ring_modes(p, n_max=4)
    effects = ("gyroscopic", "centrifugal")
    crit = rot.critical_speeds(modes, effects=effects, max_speed_kmh=5000.0, step_kmh=25.0)
    r0 = modes.attrs["r0"]
    for n in crit["n"].values:
        m = physical_matrices(p, n)
        b_n = m["B"] - 2j * n * m["G"] - (1j * n) ** 2 * m["M"]
        mu = scipy.linalg.eigvals(m["K"], b_n)
        mu = mu[(np.abs(mu.imag) < 1e-9 * np.abs(mu)) & (mu.real > 0)].real
        speeds = np.sort(rot.train_speed_kmh(np.sqrt(mu), r0))
        found = crit["critical_speed_found"].sel(n=n).values.astype(bool)
        ours = crit["critical_speed_kmh"].sel(n=n).values[found]
        # no NaN: modes without a crossing below the limit hold the limit (a lower bound)
        np.testing.assert_array_equal(crit["critical_speed_kmh"].sel(n=n).values[~found],
                                      5000.0)
        assert len(ours) > 0
        for v in ours:
            assert np.min(np.abs(speeds - v)) < 1e-7 * v
        # the lowest root below the search limit is found
        np.testing.assert_allclose(ours.min(), speeds[speeds < 5000].min(), rtol=1e-7)


def test_labels_and_signed_conjugate_symmetry(ring):
    ds = rot.natural_frequencies(ring, speeds_kmh=[0.0, 200.0], frame="lagrangian")
    assert (ds["label"].sel(n=-3) == ds["label"].sel(n=3)).all()
    np.testing.assert_allclose(ds["f"].sel(speed_kmh=0.0).values, ds["f0"].values, rtol=1e-12)
    # Ω = V/r0
    np.testing.assert_allclose(float(ds["omega"][1]), 200 / 3.6 / ring.attrs["r0"])


def test_bad_input_errors(ring):
    with pytest.raises(ValueError, match="unknown"):
        rot.natural_frequencies(ring, speeds_kmh=[10], effects=("coriolis",))
    with pytest.raises(ValueError, match="frame"):
        rot.natural_frequencies(ring, speeds_kmh=[10], frame="inertial")
    with pytest.raises(ValueError, match="harmonic"):
        rot.natural_frequencies(ring, speeds_kmh=[10], harmonics=[9])
    with pytest.raises(ValueError, match="exactly one"):
        rot.natural_frequencies(ring)


def test_modal_damping_eq25(ring):
    c = rot.modal_damping(ring, -1, {"n0": 1e-3, "n1": 1e-2, "n_ge2": 1e-4})
    w0 = 2 * np.pi * ring["f0"].sel(n=1).values
    np.testing.assert_allclose(c, np.diag(2 * 1e-2 * w0))
