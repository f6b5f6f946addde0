"""Contact forces (paper eq. 30) and the pole–residue wheel response kernel (eqs. 27, 31)."""

import numpy as np
import pytest

from ring_modes import ring_modes, ring_parameters
from rollnoise import interaction as ia
from rollnoise import mobility as mb
from rollnoise import quadrature as quad

DAMPING = {"n0": 1e-3, "n1": 1e-2, "n_ge2": 1e-4}
RNG = np.random.default_rng(11)


def _random_mobility(nf, scale):
    """Random complex 2x2 mobilities (freq, 2, 2), symmetric like a reciprocal structure."""
    a = scale * (RNG.normal(size=(nf, 2, 2)) + 1j * RNG.normal(size=(nf, 2, 2)))
    return 0.5 * (a + np.swapaxes(a, 1, 2))


@pytest.fixture(scope="module")
def ring():
    return ring_modes(ring_parameters(coupling=0.3), n_max=4)


@pytest.fixture(scope="module")
def ring_outputs():
    """The ring with the response-stage variables (surface Grams, point shapes)."""
    from test_response import _with_outputs  # test_response imports this module

    return _with_outputs(ring_modes(ring_parameters(coupling=0.3), n_max=4))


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


def _direct_contact_and_velocity(mob, model, out, freq, y_track):
    """Independent reference of the response kernel: per node, Y_w = iω Σ_k C_k/(iω − λ_k)
    + M/iω over every signed n, f_c = [Y_w + Y_t]⁻¹ {iω, 0}ᵀ (numpy.linalg.solve), and per
    signed n the projected modal velocities iω Σ_k (f_c iω · l_k) r_k Φ_n/(iω − λ_k) (node,
    column), Φ_n = [surface factor | point shapes, conjugated for −n]."""
    iw = 2j * np.pi * freq
    sel = mob.sel(model=model)
    y_w = mob["rigid_body_inverse_mass"].values.reshape(2, 2) / iw[:, None, None]
    terms = {}
    for n in (int(v) for v in mob["n"].values):
        s = sel.sel(n=n)
        count = int(s["pole_count"]) if "pole_count" in s else s.sizes["pole"]
        lam = s["poles"].values[:count]
        cauchy = 1.0 / (iw[:, None] - lam[None, :])
        y_w = y_w + iw[:, None, None] * np.einsum(
            "fk,kij->fij", cauchy, s["contact_residue"].values[:count])
        points = out.points[abs(n)] if n >= 0 else np.conj(out.points[abs(n)])
        terms[n] = (cauchy, s["force_residue"].values[:count], s["modal_residue"].values[:count]
                    @ np.concatenate([out.surfaces[abs(n)][0], points], axis=1))
    rhs = np.stack([iw, 0 * iw], axis=-1)[..., None]
    force = np.linalg.solve(y_w + y_track, rhs)[..., 0]
    return force, {n: ((force * iw[:, None]) @ left.T * cauchy) @ res
                   for n, (cauchy, left, res) in terms.items()}


def _kernel_responses(mob, model, ring, freq, y_track):
    """f_c (node, 2) and q (node, column) of :func:`ia.chunk_responses` over all chunks."""
    signed = [int(v) for v in mob["n"].values]
    n_abs = sorted({abs(n) for n in signed})
    out = ia.mobility_outputs(mob, ring)
    projection, weights = ia._projections(out, n_abs)
    kern = ia._group_kernel(mob, model, signed, n_abs, projection, weights, False)
    chunks = list(ia.chunk_responses(kern, freq, y_track,
                                     mob["rigid_body_inverse_mass"].values.reshape(4)))
    assert [c[0].start for c in chunks[1:]] == [c[0].stop for c in chunks[:-1]]
    return (kern, out, np.concatenate([c[1] for c in chunks]),
            np.concatenate([c[2] for c in chunks]))


@pytest.mark.parametrize("model", ["nonrotating", "moving_load", "eulerian"])
def test_far_pole_interpolation_equals_direct_pole_residue_sums(ring_outputs, model,
                                                                 monkeypatch):
    """The kernel with the far poles of every window interpolated (forced wherever a window
    has far poles) reproduces the direct sums over every pole at every node to 1e-9: contact
    forces and the projected modal velocities of every signed n."""
    used = []
    far_part = ia.far_part
    monkeypatch.setattr(ia, "_use_far", lambda kern, near, nodes, order=ia.FAR_ORDER:
                        not near[kern.term_pole_index].all())
    monkeypatch.setattr(ia, "far_part", lambda kern, far, *a, **k: used.append(
        int(far.sum())) or far_part(kern, far, *a, **k))
    freq = np.geomspace(20.0, 3000.0, 3000)
    y_track = _random_mobility(1, 1e-5)[0] + np.eye(2) * 1e-6 * (1 + 1j)
    y_track = np.broadcast_to(y_track, (freq.size, 2, 2))
    mob = mb.wheel_mobility(ring_outputs, 250.0, models=[model], damping=DAMPING,
                            rigid_body={"mass": 1300.0, "roll_inertia": 500.0,
                                        "contact_half_spacing": 0.75})
    kern, out, force, q = _kernel_responses(mob, model, ring_outputs, freq, y_track)
    assert len(used) >= 5 and min(used) > 0          # the far path ran, with far poles
    ref_force, ref_q = _direct_contact_and_velocity(mob, model, out, freq, y_track)
    assert np.abs(force - ref_force).max() < 1e-9 * np.abs(ref_force).max()
    for k, n in enumerate(int(v) for v in mob["n"].values):
        got = q[:, kern.column_slices[kern.term_of[k]]]
        scale = np.abs(ref_q[n]).max(axis=0)            # per column
        assert np.all(np.abs(got - ref_q[n]) <= 1e-9 * scale), (model, n)


def test_band_results_with_far_poles_interpolated_equal_every_pole_direct(ring_outputs,
                                                                          monkeypatch):
    """Every model (rotating-frame shifts included) and output variable of response_bands on
    the adaptive rule: far poles interpolated in every window that has them against every pole
    evaluated at every node, to 1e-9 in every band."""
    from test_quadrature import _ring_response  # imports test_response, which imports us

    mob = mb.wheel_mobility(ring_outputs, 300.0, damping=DAMPING,
                            rigid_body={"mass": 1300.0, "roll_inertia": 500.0,
                                        "contact_half_spacing": 0.75})
    rule, band_set = quad.response_quadrature({"min_hz": 100.0, "max_hz": 2500.0}, mob, 300.0,
                                              np.geomspace(0.005, 2.0, 30))
    used = []
    far_part = ia.far_part
    monkeypatch.setattr(ia, "far_part", lambda kern, far, *a, **k: used.append(
        int(far.sum())) or far_part(kern, far, *a, **k))
    runs = {}
    for name, use in (("far", lambda kern, near, nodes, order=ia.FAR_ORDER:
                        not near[kern.term_pole_index].all()),
                      ("direct", lambda kern, near, nodes, order=ia.FAR_ORDER: False)):
        monkeypatch.setattr(ia, "_use_far", use)
        runs[name] = _ring_response(ring_outputs, mob, rule, band_set, 300.0)
    assert len(used) >= 10 and min(used) > 0          # the far path ran, with far poles
    for v in runs["direct"].data_vars:
        ref, got = runs["direct"][v].values, runs["far"][v].values
        assert np.all(np.abs(got - ref) <= 1e-9 * np.abs(ref)), v        # every band
