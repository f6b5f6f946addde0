"""Wheel mobility pole–residue models (paper eqs. 27–29) against direct solves and limits."""

import numpy as np
import pytest
import xarray as xr

from ring_modes import ring_modes, ring_parameters
from rollnoise import mobility as mb

DAMPING = {"n0": 1e-3, "n1": 1e-2, "n_ge2": 1e-4}
RNG = np.random.default_rng(5)
FREQ = RNG.uniform(10.0, 10000.0, 200)


@pytest.fixture(scope="module")
def ring():
    return ring_modes(ring_parameters(coupling=0.3), n_max=5)


def _direct(modes, speed_kmh, model, freq, damping=DAMPING, effects_override=None):
    """Independent reference: eqs. (27)-(29) assembled from the Dataset arrays and solved at
    each frequency (no use of rotation.modal_system)."""
    omega = speed_kmh / 3.6 / modes.attrs["r0"]
    w = 2 * np.pi * freq
    xi = {0: damping["n0"], 1: damping["n1"]}
    total = 0
    for n in range(-int(modes.n.max()), int(modes.n.max()) + 1):
        h = modes.sel(n=abs(n))
        cj = np.conj if n < 0 else (lambda x: x)
        w0 = 2 * np.pi * h["f0"].values
        eye = np.eye(len(w0))
        k = np.diag(w0**2)
        c = np.diag(2 * xi.get(abs(n), damping["n_ge2"]) * w0)
        g, b, kg = (cj(h[v].values) for v in ("gyroscopic", "centrifugal", "geometric_stiffness"))
        phi = cj(h["contact_shape"].transpose("mode", "direction").values)
        if model in ("nonrotating", "moving_load", "moving_load_rotating_frame"):
            # eq. (29): each flexible mode at ω + nΩ; rigid-body modes (f0 < 1 Hz) stay at ω
            shift = n * omega * (w0 >= 2 * np.pi) if model != "nonrotating" else 0 * w0
            ws = w[:, None] + shift[None, :]                      # (freq, mode)
            dyn = eye * (-ws**2 + 1j * ws * np.diag(c) + np.diag(k))[:, None, :]
        else:
            effects = effects_override if effects_override is not None else (
                {"g", "b", "k"} if model == "eulerian_stress_stiffening" else {"g", "b"})
            g = g if "g" in effects else 0 * g
            b = b if "b" in effects else 0 * b
            kg = kg if "k" in effects else 0 * kg
            g_n = g + 1j * n * eye                               # eq. (21)
            b_n = b - 2j * n * g - (1j * n) ** 2 * eye
            dyn = (-w[:, None, None] ** 2 * eye + 1j * w[:, None, None] * (c + 2 * omega * g_n)
                   + k + omega**2 * kg - omega**2 * b_n)
        alpha = np.einsum("md,fme->fde", phi, np.linalg.inv(dyn) @ np.conj(phi))
        total = total + 1j * w[:, None, None] * alpha
    return total


@pytest.mark.parametrize("speed", [0.0, 80.0, 500.0])
def test_pole_residue_equals_direct_solve(ring, speed):
    mob = mb.wheel_mobility(ring, speed, damping=DAMPING)
    y = mb.sample(mob, FREQ, chunk=64, rigid_body=False)
    for model in mb.MODELS:
        ref = _direct(ring, speed, model, FREQ)
        got = y.sel(model=model).values
        err = np.abs(got - ref) / np.abs(ref).max()
        assert err.max() < 1e-8, (model, speed, err.max())


def test_zero_speed_limit_is_nonrotating(ring):
    mob = mb.wheel_mobility(ring, 1e-6, damping=DAMPING)
    y = mb.sample(mob, FREQ)
    ref = y.sel(model="nonrotating").values
    for model in mb.MODELS:
        np.testing.assert_allclose(y.sel(model=model).values, ref, rtol=1e-6,
                                   atol=1e-6 * np.abs(ref).max())


def test_moving_load_resonances_at_f0_shifted(ring):
    speed = 300.0
    mob = mb.wheel_mobility(ring, speed, models=["moving_load"], damping=None)
    omega = mob.attrs["omega"]
    for n in mob["n"].values:
        f0 = ring["f0"].sel(n=abs(n)).values
        res = np.sort(mob["poles"].sel(model="moving_load", n=n).values.imag / (2 * np.pi))
        expected = np.sort(np.concatenate([f0, -f0]) - n * omega / (2 * np.pi))
        np.testing.assert_allclose(res, expected, rtol=0, atol=1e-9 * f0.max())
        # positive resonances are f0 ± |n|Ω/2π: backward lower, forward higher
        np.testing.assert_allclose(np.sort(res[res > 0]) if n == 0 else
                                   np.sort(res[len(f0):]), np.sort(f0 - n * omega / (2 * np.pi)),
                                   atol=1e-9 * f0.max())


def test_eulerian_without_inertial_terms_has_moving_load_undamped_resonances(ring):
    """G = B = 0: eq. (27) poles equal eq. (29) poles when undamped (damping convention: the
    Eulerian model evaluates C at iω, the moving load at i(ω + nΩ)); damped responses match
    their own direct solves."""
    from rollnoise import rotation

    speed = 400.0
    omega = float(rotation.angular_speed(speed, ring.attrs["r0"]))
    for n in (-3, 2, 5):
        sys_e = rotation.modal_system(ring, n, "eulerian", (), None)
        poles_e = mb.pole_residue(sys_e, omega)[0]
        ml = mb.model_pole_residue(ring, n, omega, "moving_load", None)[0]
        np.testing.assert_allclose(np.sort_complex(poles_e), np.sort_complex(ml), rtol=0,
                                   atol=1e-9 * np.abs(ml).max())
    # damped: the Eulerian model with effects off differs from the moving load (damping
    # evaluated at iω instead of i(ω+nΩ)), and each equals its own direct solve
    mob_e = xr.Dataset()
    sys_d = {n: rotation.modal_system(ring, n, "eulerian", (), DAMPING) for n in range(-5, 6)}
    y_e = 0
    w = 2 * np.pi * FREQ
    for n, s in sys_d.items():
        poles, right, left = mb.pole_residue(s, omega)
        phi = mb.contact_shape(ring, n)
        res = (right @ phi)[:, :, None] * (left @ np.conj(phi))[:, None, :]
        y_e = y_e + 1j * w[:, None, None] * np.einsum("fk,kde->fde",
                                                      1 / (1j * w[:, None] - poles), res)
    del mob_e
    ref = _direct(ring, speed, "eulerian", FREQ, effects_override=set())
    np.testing.assert_allclose(y_e, ref, rtol=1e-8, atol=1e-8 * np.abs(ref).max())
    ml = _direct(ring, speed, "moving_load", FREQ)
    assert np.abs(y_e - ml).max() > 1e-6 * np.abs(ml).max()


def test_reciprocity_vertical_lateral_all_models(ring):
    mob = mb.wheel_mobility(ring, 500.0, damping=DAMPING)
    y = mb.sample(mob, FREQ)
    vl = y.sel(direction="radial", force_direction="axial").values
    lv = y.sel(direction="axial", force_direction="radial").values
    np.testing.assert_allclose(vl, lv, rtol=1e-9, atol=1e-9 * np.abs(vl).max())
    assert np.abs(vl).max() > 0


def test_rotation_makes_circumferential_coupling_antisymmetric():
    """With a circumferential contact direction: reciprocal (Y_θr = Y_rθ = 0) without rotation,
    antisymmetric and non-zero under rotation (gyroscopic non-reciprocity)."""
    modes = ring_modes(n_max=4)
    S = np.array([1.0, 1j, 1.0])
    # physical shapes (radial, circumferential, axial) from the ring construction
    shape = modes["contact_shape"].values
    circ = []
    for n in modes["n"].values:
        import scipy.linalg

        from ring_modes import physical_matrices, ring_parameters
        mats = physical_matrices(ring_parameters(), n)
        k_t = (np.diag(S.conj()) @ mats["K"] @ np.diag(S)).real
        _, v = scipy.linalg.eigh(k_t, np.diag(S.conj()) @ mats["M"] @ np.diag(S))
        v = v * np.sign(v[np.argmax(np.abs(v), axis=0), np.arange(3)])
        circ.append((S[:, None] * v)[1])
    full = np.concatenate([shape[:, :, :1], np.array(circ)[:, :, None], shape[:, :, 1:]], axis=2)
    modes = modes.drop_vars("contact_shape").drop_dims("direction")
    modes["contact_shape"] = (("n", "mode", "direction"), full,
                              {"units": "1", "long_name": "contact shape"})
    modes = modes.assign_coords(direction=["radial", "circumferential", "axial"])
    for speed in (0.0, 300.0):
        mob = mb.wheel_mobility(modes, speed, damping=DAMPING)
        y = mb.sample(mob, FREQ)
        rt = y.sel(direction="radial", force_direction="circumferential").values
        tr = y.sel(direction="circumferential", force_direction="radial").values
        scale = np.abs(y.sel(direction="radial", force_direction="radial").values).max()
        if speed == 0.0:
            assert np.abs(rt).max() < 1e-12 * scale and np.abs(tr).max() < 1e-12 * scale
        else:
            np.testing.assert_allclose(tr, -rt, rtol=1e-9, atol=1e-12 * scale)
            assert np.abs(rt).max() > 1e-6 * scale


@pytest.mark.parametrize("speed", [10.0, 80.0, 500.0])
def test_passivity(ring, speed):
    mob = mb.wheel_mobility(ring, speed, damping=DAMPING)
    f = np.arange(10.0, 10000.0, 0.5)
    y = mb.sample(mob, f)
    for d in ("radial", "axial"):
        assert np.all(y.sel(direction=d, force_direction=d).values.real >= 0), (speed, d)


@pytest.mark.parametrize("speed", [10.0, 160.0, 350.0, 500.0])
def test_passivity_of_a_free_wheel_at_every_pole(speed):
    """A free ring (rigid-body modes at n = 0, ±1): Re Y_vv, Re Y_ll ≥ 0 for every model,
    sampled across every pole of every model (f_k ± 5 half-widths) as well as on a grid, so that
    narrow features cannot hide between samples. The moving-load models keep the rigid-body
    modes unshifted; shifted to nΩ they give Re Y < 0 beside Ω/2π."""
    free = ring_modes(ring_parameters(foundation=0.0), n_max=3)
    assert np.sum(free["f0"].values < 1.0) >= 3
    mob = mb.wheel_mobility(free, speed, damping=DAMPING)
    lam = mob["poles"].values.ravel()
    lam = lam[(lam.imag > 0) & (lam.imag / (2 * np.pi) < 10000.0)]
    peaks = (lam.imag[:, None] + np.linspace(-5, 5, 41)[None, :] * np.abs(lam.real)[:, None])
    f = np.concatenate([peaks.ravel() / (2 * np.pi), np.arange(1.0, 10000.0, 0.5)])
    f = np.unique(f[f > 0.5])
    y = mb.sample(mob, f)
    for d in ("radial", "axial"):
        real = y.sel(direction=d, force_direction=d).values.real
        scale = np.abs(y.sel(direction=d, force_direction=d).values).max()
        assert np.all(real >= -1e-12 * scale), (speed, d, real.min() / scale)


@pytest.fixture(scope="module")
def default_wheels():
    """The default study's wheels (config/config.yaml profiles, material, damping) on a coarse
    mesh (4 cm, |n| ≤ 4, modes below 4 kHz), and the wheelset rigid body of the hub-clamped
    wheels from the wheelset's mesh, as the default study builds them."""
    import yaml

    from rollnoise import config as rn_config
    from rollnoise import fe, geometry, mesh, modes

    cfg = yaml.safe_load(open("config/config.yaml"))
    material = fe.Material.from_config(cfg["material"])
    out, meshes = {}, {}
    for wheel in cfg["study"]["wheels"]:
        meshes[wheel] = mesh.build_mesh(geometry.load_profile(f"config/wheels/{wheel}.yaml"),
                                        max_size=0.04)
        out[wheel] = modes.modal_basis(meshes[wheel], fe.assemble(meshes[wheel], material),
                                       harmonics=range(5), fmax=4000.0)
    rigid = {}
    for wheel in out:
        params = rn_config.rigid_body_params(cfg, wheel)
        source = rn_config.rigid_body_mesh_wheel(cfg, wheel)
        body = (fe.rigid_body_dataset(meshes[source], cfg["material"]["density"]) if source
                else None)
        rigid[wheel] = mb.rigid_body_terms(params, body) if params else None
    return out, rigid, cfg


@pytest.mark.parametrize("speed", [10.0, 160.0, 350.0, 500.0])
def test_passivity_of_every_default_wheel_and_model(default_wheels, speed):
    """Re Y_vv, Re Y_ll ≥ 0 for every wheel of the default study (hub-clamped wheels with the
    wheelset rigid body; the free wheelset with its rigid-body modes), every model, sampled
    across every pole (±5 half-widths) and on a 0.5 Hz grid up to 4 kHz."""
    wheels, rigid, cfg = default_wheels
    assert (wheels["wheelset"]["f0"].values < 1.0).sum() >= 3      # free: rigid-body modes
    for wheel, modes in wheels.items():
        mob = mb.wheel_mobility(modes, speed, damping=cfg["damping"], rigid_body=rigid[wheel])
        assert (mob["rigid_body_inverse_mass"].values != 0).any() == (wheel != "wheelset")
        lam = mob["poles"].values.ravel()
        lam = lam[(lam.imag > 0) & (lam.imag / (2 * np.pi) < 4000.0)]
        peaks = lam.imag[:, None] + np.linspace(-5, 5, 41)[None, :] * np.abs(lam.real)[:, None]
        f = np.concatenate([peaks.ravel() / (2 * np.pi), np.arange(1.0, 4000.0, 0.5)])
        y = mb.sample(mob, np.unique(f[f > 0.5]))
        for d in ("radial", "axial"):
            ydd = y.sel(direction=d, force_direction=d).values
            scale = np.abs(ydd).max(axis=1, keepdims=True)          # per model
            assert np.all(ydd.real >= -1e-12 * scale), (
                wheel, speed, d, (ydd.real / scale).min(axis=1))


def test_rigid_body_receptance_signs():
    """Free rigid wheelset: receptance from Newton-Euler for a contact at (y = L, Z = -r0)
    with +z axial outward equals rigid_body_inverse_mass / (iω)²."""
    mass, inertia, L, r0 = 1200.0, 500.0, 0.75, 0.435
    # generalized coordinates (t_y, t_Z, phi); contact displacement u = T q
    T = np.array([[1.0, 0.0, r0], [0.0, 1.0, L]])        # rows: u_y, u_Z
    minv = np.diag([1 / mass, 1 / mass, 1 / inertia])
    alpha_global = T @ minv @ T.T                        # times (iω)^-2; (y, Z)
    # wheel directions: radial outward = -Z (down), axial = +y (outward for the wheel at +L)
    P = np.array([[0.0, -1.0], [1.0, 0.0]])              # (radial, axial) from (y, Z)
    expected = P @ alpha_global @ P.T
    np.testing.assert_allclose(mb.rigid_body_inverse_mass(mass, inertia, L, r0, True), expected)
    flip = np.diag([1.0, -1.0])
    np.testing.assert_allclose(mb.rigid_body_inverse_mass(mass, inertia, L, r0, False),
                               flip @ expected @ flip)


def test_sample_chunking_and_per_harmonic_sum(ring):
    mob = mb.wheel_mobility(ring, 200.0, damping=DAMPING)
    a = mb.sample(mob, FREQ, chunk=7, rigid_body=False)
    b = mb.sample(mob, FREQ, chunk=4096, rigid_body=False)
    c = mb.sample(mob, FREQ, per_harmonic=True).sum("n")
    np.testing.assert_allclose(a.values, b.values, rtol=1e-12)
    np.testing.assert_allclose(c.transpose(*b.dims).values, b.values, rtol=1e-10,
                               atol=1e-14 * np.abs(b.values).max())


def test_unknown_model_error(ring):
    with pytest.raises(ValueError, match="unknown"):
        mb.wheel_mobility(ring, 100.0, models=["rotating"])


def test_free_ring_rigid_modes_regularised():
    """A free ring (no foundation) has rigid-body modes (n = 0 rotation, n = 1 translation,
    f0 = 0, defective double poles); they get f0 = 0.01 Hz in the mobility, so the
    pole–residue samples match the exact direct solve to ≈ (0.01 Hz / f)² ≤ 1e-6."""
    modes = ring_modes(ring_parameters(foundation=0.0, coupling=0.0), n_max=3)
    assert (modes["f0"].values < 1e-3).sum() >= 2
    for speed in (0.0, 300.0):
        mob = mb.wheel_mobility(modes, speed, damping=DAMPING)
        y = mb.sample(mob, FREQ, rigid_body=False)
        for model in mb.MODELS:
            ref = _direct(modes, speed, model, FREQ)
            err = np.abs(y.sel(model=model).values - ref) / np.abs(ref).max()
            assert err.max() < 1e-5, (model, speed, err.max())


def test_decomposition_check_detects_wrong_residues(ring):
    """The pole–residue check compares with its own direct inverse of eq. (24): exact residues
    pass at rounding level, residues off by 1e-4 (relative) fail it."""
    from rollnoise import rotation

    system = rotation.modal_system(ring, 2, "eulerian", rotation.EFFECTS, DAMPING)
    omega = rotation.angular_speed(300.0, ring.attrs["r0"])
    poles, right, left = mb.pole_residue(system, omega)
    assert mb.decomposition_error(system, omega, poles, right, left) < 1e-10
    wrong = right * (1 + 1e-4 * RNG.standard_normal(right.shape))
    assert mb.decomposition_error(system, omega, poles, wrong, left) > 1e-6


def test_defective_poles_are_an_error_not_garbage(monkeypatch):
    """Without the rigid-mode regularisation the free ring's f0 = 0 modes give defective double
    poles (errors of 1e276 in the samples): wheel_mobility must stop naming model, n, speed."""
    modes = ring_modes(ring_parameters(foundation=0.0, coupling=0.0), n_max=2)
    modes.attrs["name"] = "free_ring"
    monkeypatch.setattr(mb, "regularise_rigid_modes", lambda system: system)
    with pytest.raises(mb.DecompositionError,
                       match=r"free_ring, model nonrotating, n = -1, 0 km/h: the pole-residue "
                             r"form misses the direct solve"):
        mb.wheel_mobility(modes, 0.0, damping=DAMPING)


def test_residues_do_not_depend_on_eigenvector_phases(ring, monkeypatch):
    """Random phases of the eigen-solver's eigenvectors leave every stored residue unchanged
    (largest component of r_k real positive); without the rule modal_residue would change."""
    ref = mb.wheel_mobility(ring, 300.0, damping=DAMPING)
    real_eig = np.linalg.eig
    rng = np.random.default_rng(11)

    def rephased(a):
        values, vectors = real_eig(a)
        return values, vectors * np.exp(2j * np.pi * rng.uniform(size=vectors.shape[1]))

    monkeypatch.setattr(mb.np.linalg, "eig", rephased)
    other = mb.wheel_mobility(ring, 300.0, damping=DAMPING)
    for name in ("poles", "modal_residue", "force_residue", "contact_residue"):
        scale = np.abs(ref[name].values).max()
        np.testing.assert_allclose(other[name].values, ref[name].values, rtol=0,
                                   atol=1e-10 * scale, err_msg=name)


def test_only_modes_below_fmax_enter_the_models(ring):
    """Modes flagged above fmax (the fillers that keep modes.nc rectangular) are not part of
    the model: the pole–residue mobility equals the direct eq. (27) solve on the kept modes
    (independent reference on the Dataset with those modes removed), their residues are zero
    and each n has 2 x (kept modes) poles."""
    flagged = ring.copy(deep=True)
    below = np.ones((ring.sizes["n"], ring.sizes["mode"]), np.int8)
    below[2:, 2] = 0                                   # n >= 2: the third mode lies above fmax
    flagged["below_fmax"] = (("n", "mode"), below)
    speed = 250.0
    mob = mb.wheel_mobility(flagged, speed, damping=DAMPING)
    counts = mob["pole_count"].sel(model="eulerian").values
    expected = [2 * int(below[abs(n)].sum()) for n in mob["n"].values]
    assert counts.tolist() == expected
    for j, n in enumerate(mob["n"].values):
        k = counts[j]
        assert np.all(mob["modal_residue"].isel(n=j, pole=slice(k, None)).values == 0)
        if abs(n) >= 2:                                # no residue on the dropped mode
            assert np.all(mob["modal_residue"].isel(n=j).sel(mode=2).values == 0)
    y = mb.sample(mob, FREQ, rigid_body=False)
    # reference: harmonics 0, ±1 with all three modes plus ±2.. with modes 0, 1 only
    low = ring.sel(n=[0, 1])
    high = ring.isel(mode=[0, 1], mode2=[0, 1])
    for model in mb.MODELS:
        ref = _direct(low, speed, model, FREQ) + _direct(high, speed, model, FREQ) \
            - _direct(high.sel(n=[0, 1]), speed, model, FREQ)
        err = np.abs(y.sel(model=model).values - ref) / np.abs(ref).max()
        assert err.max() < 1e-8, (model, err.max())


@pytest.mark.parametrize("n", [0, 1, -3, 5])
def test_closed_form_of_uncoupled_modes_equals_the_general_eigensolution(ring, n):
    """decoupled_pole_residue (each mode an oscillator, closed form) has the poles, the residue
    products r_k l_kᵀ and the phase-normalised r_k of pole_residue's eigen-solve of the state
    matrix (the reference), and declines for a system whose modes couple."""
    from rollnoise import rotation

    system = mb.regularise_rigid_modes(rotation.modal_system(ring, n, "lagrangian", (), DAMPING))
    fast = mb.decoupled_pole_residue(system, 0.0)
    assert fast is not None
    poles, right, left = mb.pole_residue(system, 0.0)
    match = np.abs(poles[:, None] - fast[0][None, :]).argmin(axis=1)
    assert np.unique(match).size == poles.size
    np.testing.assert_allclose(fast[0][match], poles, rtol=1e-12)
    product = right[:, :, None] * left[:, None, :]
    fast_product = fast[1][match][:, :, None] * fast[2][match][:, None, :]
    np.testing.assert_allclose(fast_product, product, rtol=0, atol=1e-10 * np.abs(product).max())
    np.testing.assert_allclose(fast[1][match], right, rtol=0, atol=1e-10 * np.abs(right).max())
    coupled = rotation.modal_system(ring, n, "eulerian", rotation.EFFECTS, DAMPING)
    assert mb.decoupled_pole_residue(coupled, 100.0) is None


@pytest.mark.parametrize("n", [0, 2])
def test_left_factors_are_the_velocity_columns_of_the_inverse_eigenvectors(ring, n):
    """pole_residue's left factors l_k (solved for the velocity columns of V⁻¹ only) equal
    those columns of the full inverse of the eigenvector matrix, written here (the Eulerian
    ring system with stress stiffening at 500 km/h, coupled, damped), and l_k r_k reproduce
    the modal receptance: Σ_k r_k l_kᵀ/(iω − λ_k) against a direct solve of eq. (24)."""
    from rollnoise import rotation

    omega = float(rotation.angular_speed(500.0, ring.attrs["r0"]))
    system = rotation.modal_system(ring, n, "eulerian", rotation.EFFECTS, DAMPING)
    poles, right, left = mb.pole_residue(system, omega)
    values, vectors = np.linalg.eig(rotation.state_matrix(system, omega)[0])
    size = len(system.omega0)
    raw = (-1j * vectors[:size] / rotation.state_scale(system.omega0)[:, None]).T
    big = raw[np.arange(raw.shape[0]), np.argmax(np.abs(raw), axis=1)]
    phase = big / np.abs(big)
    np.testing.assert_allclose(right, raw / phase[:, None], rtol=0, atol=1e-14)
    reference = np.linalg.inv(vectors)[:, size:] * phase[:, None]
    np.testing.assert_allclose(left, reference, rtol=0, atol=1e-13 * np.abs(reference).max())
    assert mb.decomposition_error(system, omega, poles, right, left) < 1e-10


@pytest.mark.parametrize("model", ["eulerian", "eulerian_stress_stiffening"])
def test_negative_harmonics_have_the_eigensolution_of_their_own_system(ring, model):
    """wheel_mobility takes the −n decomposition as the conjugate of the +n one; the reference
    is pole_residue of the −n system itself (its own eigen-solve): same poles, residue products
    and contact residues."""
    from rollnoise import rotation

    speed = 500.0
    omega = float(rotation.angular_speed(speed, ring.attrs["r0"]))
    mob = mb.wheel_mobility(ring, speed, models=[model], damping=DAMPING)
    frame, effects, _ = mb.MODEL_SYSTEMS[model]
    for n in (-1, -2, -5):
        system = mb.regularise_rigid_modes(rotation.modal_system(ring, n, frame, effects,
                                                                 DAMPING))
        poles, right, left = mb.pole_residue(system, omega)
        sel = mob.sel(model=model, n=n)
        count = int(sel["pole_count"])
        stored = sel["poles"].values[:count]
        match = np.abs(poles[:, None] - stored[None, :]).argmin(axis=1)
        assert np.unique(match).size == poles.size
        np.testing.assert_allclose(stored[match], poles, rtol=1e-11)
        product = right[:, :, None] * left[:, None, :]
        modal = sel["modal_residue"].values[:count][match]
        phi = mb.contact_shape(ring, n)
        stored_left = sel["force_residue"].values[:count][match]
        np.testing.assert_allclose(modal[:, :, None] * stored_left[:, None, :],
                                   product @ np.conj(phi), rtol=0,
                                   atol=1e-10 * np.abs(product @ np.conj(phi)).max())
        contact = (right @ phi)[:, :, None] * (left @ np.conj(phi))[:, None, :]
        np.testing.assert_allclose(sel["contact_residue"].values[:count][match], contact,
                                   rtol=0, atol=1e-10 * np.abs(contact).max())
