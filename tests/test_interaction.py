"""Contact forces (paper eq. 30) and the pole–residue wheel response kernel (eqs. 27, 31)."""

import numpy as np
import pytest

from ring_modes import ring_modes, ring_parameters
from rollnoise import interaction as ia
from rollnoise import mobility as mb

DAMPING = {"n0": 1e-3, "n1": 1e-2, "n_ge2": 1e-4}
RNG = np.random.default_rng(11)


def _random_mobility(nf, scale):
    """Random complex 2x2 mobilities (freq, 2, 2), symmetric like a reciprocal structure."""
    a = scale * (RNG.normal(size=(nf, 2, 2)) + 1j * RNG.normal(size=(nf, 2, 2)))
    return 0.5 * (a + np.swapaxes(a, 1, 2))


@pytest.fixture(scope="module")
def ring():
    return ring_modes(ring_parameters(coupling=0.3), n_max=4)


def test_contact_forces_satisfy_eq30_exactly(ring):
    freq = np.sort(RNG.uniform(10.0, 10000.0, 300))
    mob = mb.wheel_mobility(ring, 160.0, damping=DAMPING,
                            rigid_body={"mass": 1300.0, "roll_inertia": 500.0,
                                        "contact_half_spacing": 0.75})
    y_w = mb.sample(mob, freq).values                                 # (model, F, 2, 2)
    y_r, y_c = _random_mobility(freq.size, 1e-5), _random_mobility(freq.size, 1e-6)
    rough = RNG.normal(size=freq.size) + 1j * RNG.normal(size=freq.size)
    f = ia.contact_forces(freq, y_w, y_r, y_c, roughness_amplitude=rough)
    lhs = np.einsum("mfij,mfj->mfi", y_w + y_r + y_c, f)
    rhs = np.zeros_like(lhs)
    rhs[..., 0] = 2j * np.pi * freq * rough
    residual = np.abs(lhs - rhs).max(axis=-1) / np.abs(rhs[..., 0])
    assert residual.max() < 1e-10


def test_blocked_wheel_limit():
    freq = np.linspace(10.0, 10000.0, 200)
    y_r, y_c = _random_mobility(freq.size, 1e-5), _random_mobility(freq.size, 1e-6)
    rhs = np.stack([2j * np.pi * freq, 0 * freq], axis=-1)
    reference = np.linalg.solve(y_r + y_c, rhs[..., None])[..., 0]   # independent solve
    np.testing.assert_allclose(ia.contact_forces(freq, np.zeros_like(y_r), y_r, y_c), reference,
                               rtol=1e-12, atol=0)
    np.testing.assert_allclose(ia.blocked_wheel_forces(freq, y_r, y_c), reference, rtol=1e-12)
    # and continuously: a vanishing wheel mobility tends to the blocked wheel
    tiny = ia.contact_forces(freq, 1e-9 * _random_mobility(freq.size, 1e-5), y_r, y_c)
    np.testing.assert_allclose(tiny, reference, rtol=1e-6)


def test_rail_cross_sign_flips_only_cross_terms():
    y = _random_mobility(5, 1.0)
    flipped = ia.rail_in_wheel_axes(y, -1)
    np.testing.assert_array_equal(flipped[:, [0, 1], [0, 1]], y[:, [0, 1], [0, 1]])
    np.testing.assert_array_equal(flipped[:, 0, 1], -y[:, 0, 1])
    with pytest.raises(ValueError, match="rail_cross_sign"):
        ia.rail_in_wheel_axes(y, 0.5)


def _direct_modal_velocity(modes, speed_kmh, model, n, freq, force):
    """Independent reference: eqs. (27)-(29) from the Dataset arrays, solved per frequency."""
    omega = speed_kmh / 3.6 / modes.attrs["r0"]
    w = 2 * np.pi * freq
    h = modes.sel(n=abs(n))
    cj = np.conj if n < 0 else (lambda x: x)
    w0 = 2 * np.pi * h["f0"].values
    eye = np.eye(len(w0))
    xi = {0: DAMPING["n0"], 1: DAMPING["n1"]}.get(abs(n), DAMPING["n_ge2"])
    c, k = np.diag(2 * xi * w0), np.diag(w0**2)
    g, b = cj(h["gyroscopic"].values), cj(h["centrifugal"].values)
    phi = cj(h["contact_shape"].transpose("mode", "direction").values)
    if model in ("nonrotating", "moving_load", "moving_load_rotating_frame"):
        ws = w if model == "nonrotating" else w + n * omega
        dyn = -ws[:, None, None] ** 2 * eye + 1j * ws[:, None, None] * c + k
    else:                                               # eulerian (G, B; eq. 21)
        g_n, b_n = g + 1j * n * eye, b - 2j * n * g + n**2 * eye
        dyn = (-w[:, None, None] ** 2 * eye + 1j * w[:, None, None] * (c + 2 * omega * g_n)
               + k - omega**2 * b_n)
    q = np.linalg.solve(dyn, (np.conj(phi) @ force.T).T[..., None])[..., 0]
    vel_w = w + n * omega if model == "moving_load_rotating_frame" else w
    return 1j * vel_w[:, None] * q


@pytest.mark.parametrize("model", ["nonrotating", "moving_load", "eulerian",
                                   "moving_load_rotating_frame"])
def test_pole_residue_kernel_equals_direct_eq27(ring, model):
    freq = np.sort(RNG.uniform(10.0, 5000.0, 40))
    force = RNG.normal(size=(freq.size, 2)) + 1j * RNG.normal(size=(freq.size, 2))
    mob = mb.wheel_mobility(ring, 250.0, models=[model], damping=DAMPING)
    for n in (-3, -1, 0, 2, 4):
        got = ia.harmonic_velocity(mob, model, n, freq, force)
        ref = _direct_modal_velocity(ring, 250.0, model, n, freq, force)
        assert np.abs(got - ref).max() < 1e-9 * np.abs(ref).max(), (model, n)


def test_joint_gram_factor_reproduces_both_grams():
    """One factor F and weights D with F diag(D_c) Fᵀ = Γ_c for both (rank-deficient) Grams."""
    a, b = RNG.normal(size=(7, 3)), RNG.normal(size=(7, 2))
    grams = [a @ a.T, b @ b.T]                         # rank 3 and 2; the sum has rank 5
    factor, weights = ia.joint_gram_factor(*grams)
    assert factor.shape == (7, 5) and weights.shape == (5, 2)
    for c, gram in enumerate(grams):
        np.testing.assert_allclose(factor @ np.diag(weights[:, c]) @ factor.T, gram,
                                   atol=1e-12 * np.abs(gram).max())
    q = RNG.normal(size=7) + 1j * RNG.normal(size=7)
    for c, gram in enumerate(grams):                   # the quadratic forms the kernel uses
        assert abs(weights[:, c] @ np.abs(factor.T @ q) ** 2 - (q.conj() @ gram @ q).real) \
            < 1e-12 * np.abs(q.conj() @ gram @ q)
