"""The fast rotation paths reproduce the general ones they replace.

- ``symmetric_state_eigen`` (real symmetric 2m problem) has the roots of the general state
  matrix of eq. (26), and declines (None) where K_d is not positive definite;
- natural frequencies from one Lagrangian eigensolve per |n| (Eulerian by ω_E = ω_L − nΩ)
  equal those tracked with each frame's own general eigenproblem;
- the direct critical speeds (ω = 0 eigenproblem in Ω²) equal the bracket + Brent search on
  the tracked Eulerian branches that they replace;
- ``nongyroscopic_state_eigen`` (m×m ``eigh`` of K_d) has the roots of the state matrix, small
  roots to full relative accuracy (extended-precision Jacobi reference);
- the modal-form MAC equals the MAC of the explicit states, and the row-maximum assignment
  equals linear_sum_assignment at every step.
References are implemented here with numpy's general eigensolver and scipy's brentq and
linear_sum_assignment.
"""

import numpy as np
import pytest
import xarray as xr
from scipy.optimize import brentq

from rollnoise import rotation as rot

R0 = 0.45


def coupled_modes(n_max=4, size=8, seed=3, rigid=False, fmin=30.0):
    """Modal data with strong gyroscopic, centrifugal and geometric coupling between modes:
    G̃ = i·(real symmetric), B̃ symmetric with 0 ≤ B̃ ≤ I, K̃_g symmetric; f0 30 Hz–2 kHz so
    that many backward waves cross zero below 4000 km/h (with fmin = 30 Hz spin softening
    makes the lowest modes diverge in the rotating frame at 500 km/h: K_d indefinite).
    ``rigid``: mode 0 of n = 0, 1 has f0 ≈ 0."""
    rng = np.random.default_rng(seed)
    f0 = np.sort(rng.uniform(fmin, 2000.0, (n_max + 1, size)), axis=1)
    if rigid:
        f0[:2, 0] = 1e-3
    gyro = np.empty((n_max + 1, size, size), complex)
    cent = np.empty_like(gyro)
    geom = np.empty_like(gyro)
    for n in range(n_max + 1):
        a = rng.standard_normal((size, size))
        q, _ = np.linalg.qr(a)
        cent[n] = q @ np.diag(rng.uniform(0.2, 1.0, size)) @ q.T
        r = rng.standard_normal((size, size)) * 0.3
        gyro[n] = 1j * (r + r.T) / 2
        g = rng.standard_normal((size, size)) * 0.5
        geom[n] = (g + g.T) / 2 + np.eye(size)
    ds = xr.Dataset(coords={"n": np.arange(n_max + 1), "mode": np.arange(size),
                            "mode2": np.arange(size)})
    ds["f0"] = (("n", "mode"), f0)
    ds["gyroscopic"] = (("n", "mode", "mode2"), gyro)
    ds["centrifugal"] = (("n", "mode", "mode2"), cent)
    ds["geometric_stiffness"] = (("n", "mode", "mode2"), geom)
    ds.attrs["r0"] = R0
    return ds


EFFECT_SETS = [(), ("gyroscopic",), ("centrifugal",), ("gyroscopic", "centrifugal"),
               ("centrifugal", "stress_stiffening"), rot.EFFECTS]


@pytest.mark.parametrize("effects", EFFECT_SETS)
def test_symmetric_state_eigen_has_the_roots_of_the_state_matrix(effects):
    modes = coupled_modes(fmin=200.0)
    omega = rot.angular_speed(np.array([0.0, 250.0, 500.0]), R0)
    for n in range(5):
        system = rot.modal_system(modes, n, "lagrangian", effects)
        fast = rot.symmetric_state_eigen(system, omega)
        assert fast is not None
        values, q = fast
        ref = np.linalg.eigvals(rot.state_matrix(system, omega))
        scale = np.abs(ref).max()
        np.testing.assert_allclose(np.sort(values.real, axis=1), np.sort(ref.real, axis=1),
                                   rtol=0, atol=1e-12 * scale)
        assert np.abs(ref.imag).max() < 1e-9 * scale
        # eigenvectors solve the quadratic eigenproblem (−ω² I + iω C_d + K_d) q = 0
        for s in range(len(omega)):
            w = values[s]
            residual = (-(w**2)[None, :] * q[s] + 1j * w[None, :] * (
                system.velocity_matrix(omega[s])[0] @ q[s])
                + system.stiffness_matrix(omega[s])[0] @ q[s])
            assert np.abs(residual).max() < 1e-9 * scale**2 * np.abs(q[s]).max()


def test_symmetric_state_eigen_declines_where_not_applicable():
    modes = coupled_modes(rigid=True)
    omega = rot.angular_speed(np.array([0.0, 300.0]), R0)
    spun = rot.modal_system(modes, 1, "lagrangian", ("centrifugal",))
    assert rot.symmetric_state_eigen(spun, omega) is None      # rigid mode: K_d indefinite
    damped = rot.modal_system(modes, 2, "lagrangian", (), {"n0": 0.01, "n1": 0.01,
                                                           "n_ge2": 0.01})
    assert rot.symmetric_state_eigen(damped, omega) is None
    eulerian = rot.modal_system(modes, 2, "eulerian", ())
    assert rot.symmetric_state_eigen(eulerian, omega) is None
    # the fallback of lagrangian_modal_eigen still gives the general roots
    values, _ = rot.lagrangian_modal_eigen(spun, omega)
    ref = np.linalg.eigvals(rot.state_matrix(spun, omega))
    np.testing.assert_allclose(np.sort_complex(values), np.sort_complex(ref), rtol=1e-12,
                               atol=1e-12 * np.abs(ref).max())


def _reference_states(omega0):
    """Unit scaled states (S q, ω q) of the non-rotating modes (rot.reference_pairs)."""
    w, q = rot.reference_pairs(omega0)
    ref = np.vstack([rot.state_scale(omega0)[:, None] * q, w[None, :] * q]).astype(complex)
    return ref / np.linalg.norm(ref, axis=0)


def _track_branches(vectors, reference):
    """Reference tracking of state vectors (speed, state, eigenpair): at every speed
    linear_sum_assignment on the MAC with the previous speed's tracked vectors."""
    from scipy.optimize import linear_sum_assignment

    order = np.empty(vectors.shape[:2], dtype=int)
    previous = reference
    for s, v in enumerate(vectors):
        _, order[s] = linear_sum_assignment(-rot.modal_assurance(previous, v))
        previous = v[:, order[s]]
    return order


def _reference_branches(modes, n_abs, omega, frame, effects, max_step=2 * np.pi):
    """Reference algorithm: general eig of each frame's own state matrix."""
    system = rot.modal_system(modes, n_abs, frame, effects)
    grid, index = rot._tracking_grid(omega, max_step)
    values, vectors = np.linalg.eig(rot.state_matrix(system, grid))
    order = _track_branches(vectors.astype(complex), _reference_states(system.omega0))[index]
    picked = np.take_along_axis(values.astype(complex)[index], order, axis=1)
    size = len(system.omega0)
    out = {n_abs: picked[:, :size].T}
    if n_abs:
        out[-n_abs] = -np.conj(picked[:, size:].T)
    return out


@pytest.mark.parametrize("rigid", [False, True])
@pytest.mark.parametrize("effects", EFFECT_SETS)
def test_frequencies_equal_the_per_frame_general_eigensolve(effects, rigid):
    modes = coupled_modes(rigid=rigid)
    speeds = np.arange(0.0, 501.0, 10.0)
    omega = rot.angular_speed(speeds, R0)
    for frame in rot.FRAMES:
        ds = rot.natural_frequencies(modes, speeds_kmh=speeds, frame=frame, effects=effects)
        for n_abs in range(5):
            ref = _reference_branches(modes, n_abs, omega, frame, effects)
            for n, w in ref.items():
                got = 2 * np.pi * ds["f"].sel(n=n).values
                np.testing.assert_allclose(got, w.real, rtol=0,
                                           atol=1e-9 * np.abs(w.real).max())
                np.testing.assert_allclose(ds["growth_rate"].sel(n=n).values, -w.imag,
                                           rtol=0, atol=1e-6 * np.abs(w).max())


def _reference_critical_speeds(modes, effects, max_speed_kmh, step_kmh, rigid_below_hz=1.0):
    """Reference search: track the Eulerian branches (general eig) on the grid,
    bracket the first sign change, refine with brentq on the branch picked by correlation."""
    grid = rot.angular_speed(np.arange(0.0, max_speed_kmh + step_kmh / 2, step_kmh), R0)
    out = {}
    for n in range(1, modes.sizes["n"]):
        system = rot.modal_system(modes, n, "eulerian", effects)
        size = len(system.omega0)
        values, vectors = np.linalg.eig(rot.state_matrix(system, grid))
        values, vectors = values.astype(complex), vectors.astype(complex)
        order = _track_branches(vectors, _reference_states(system.omega0))[:, :size]
        freq = np.take_along_axis(values, order, axis=1).real
        result = np.full(size, np.nan)
        for k in range(size):
            if system.omega0[k] < 2 * np.pi * rigid_below_hz:
                continue
            below = np.flatnonzero(freq[:, k] <= 0)
            if below.size == 0:
                continue
            j = below[0]
            left = vectors[j - 1][:, order[j - 1, k]]

            def branch(om, left=left, system=system):
                vals, vecs = np.linalg.eig(rot.state_matrix(system, om)[0])
                return vals[np.argmax(rot.modal_assurance(left[:, None], vecs)[0])].real

            assert branch(grid[j - 1]) > 0 >= branch(grid[j])
            root = brentq(branch, grid[j - 1], grid[j], xtol=1e-12 * grid[j], rtol=1e-14)
            result[k] = rot.train_speed_kmh(root, R0)
        out[n] = result
    return out


def _critical_or_nan(crit, n):
    """Critical speeds of harmonic n, NaN where ``critical_speed_found`` says none was found."""
    found = crit["critical_speed_found"].sel(n=n).values.astype(bool)
    return np.where(found, crit["critical_speed_kmh"].sel(n=n).values, np.nan)


@pytest.mark.parametrize("rigid", [False, True])
@pytest.mark.parametrize("effects", [("gyroscopic", "centrifugal"), rot.EFFECTS, ()])
def test_direct_critical_speeds_equal_bracket_and_brent(effects, rigid):
    modes = coupled_modes(rigid=rigid)
    crit = rot.critical_speeds(modes, effects=effects, max_speed_kmh=4000.0, step_kmh=10.0)
    ref = _reference_critical_speeds(modes, effects, 4000.0, 10.0)
    found = 0
    for n, expected in ref.items():
        got = _critical_or_nan(crit, n)
        np.testing.assert_array_equal(np.isnan(got), np.isnan(expected))
        np.testing.assert_allclose(got, expected, rtol=1e-9)
        found += np.count_nonzero(np.isfinite(expected))
    assert found >= 10          # the test really compares many crossings


def test_critical_speeds_without_effects_are_f0_over_n():
    """With no rotation effect the Eulerian branch is exactly f0 − nΩ/2π: Ω_c = ω0/n."""
    modes = coupled_modes()
    crit = rot.critical_speeds(modes, effects=(), max_speed_kmh=4000.0)
    for n in crit["n"].values:
        omega_c = 2 * np.pi * modes["f0"].sel(n=n).values / n
        expected = rot.train_speed_kmh(omega_c, R0)
        expected = np.where(expected <= 4000.0, expected, np.nan)
        np.testing.assert_allclose(_critical_or_nan(crit, n), expected,
                                   rtol=1e-12)


# --------------------------------------------------------------------------------------------
# Non-gyroscopic eigenpairs, modal-form MAC, dominant assignments
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("effects", [(), ("centrifugal",), ("centrifugal", "stress_stiffening")])
def test_nongyroscopic_state_eigen_has_the_roots_of_the_state_matrix(effects):
    """ω² q = K_d q from the m×m eigh equals the general 2m state problem, also with the
    unstable pair ±i√(−λ) of spun rigid-body modes (K_d indefinite); +√λ in columns k."""
    modes = coupled_modes(rigid=True)
    omega = rot.angular_speed(np.array([0.0, 120.0, 500.0]), R0)
    for n in range(5):
        system = rot.modal_system(modes, n, "lagrangian", effects)
        values, q = rot.nongyroscopic_state_eigen(system, omega)
        ref = np.linalg.eigvals(rot.state_matrix(system, omega))
        scale = np.abs(ref).max()
        for s in range(len(omega)):
            # every general root has a fast root within round-off (and vice versa: 2m each)
            gap = np.abs(ref[s][:, None] - values[s][None, :])
            assert gap.min(axis=1).max() < 1e-12 * scale
            assert gap.min(axis=0).max() < 1e-12 * scale
            k_d = system.stiffness_matrix(omega[s])[0]
            residual = -(values[s] ** 2)[None, :] * q[s] + k_d @ q[s]
            assert np.abs(residual).max() < 1e-12 * scale**2
        size = len(system.omega0)
        np.testing.assert_array_equal(values[:, size:], -values[:, :size])
        assert np.all(values[:, :size].imag >= 0) and np.all(values[:, :size].real >= 0)
    spun = rot.modal_system(modes, 1, "lagrangian", ("centrifugal",))
    assert np.abs(rot.nongyroscopic_state_eigen(spun, omega[1:])[0].imag).max() > 0
    assert rot.nongyroscopic_state_eigen(rot.modal_system(modes, 1, "lagrangian"), omega) is None


def _jacobi_eigenvalues(matrix, sweeps=30):
    """Eigenvalues of a real symmetric matrix by cyclic Jacobi rotations in extended
    precision (np.longdouble): the reference for graded matrices."""
    a = np.array(matrix, dtype=np.longdouble)
    size = len(a)
    for _ in range(sweeps):
        for p in range(size - 1):
            for r in range(p + 1, size):
                if a[p, r] == 0:
                    continue
                theta = (a[r, r] - a[p, p]) / (2 * a[p, r])
                t = np.sign(theta) / (abs(theta) + np.sqrt(theta * theta + 1)) if theta else 1
                c = 1 / np.sqrt(t * t + 1)
                rotation = np.eye(size, dtype=np.longdouble)
                rotation[p, p] = rotation[r, r] = c
                rotation[p, r], rotation[r, p] = t * c, -t * c
                a = rotation.T @ a @ rotation
    return np.sort(np.diag(a))


def test_nongyroscopic_state_eigen_keeps_small_roots_accurate():
    """Graded K_d = G C G (G = diag(1e-2 … 1e4), C well conditioned: λ from 6e-5 to 1e8, as
    rigid-body modes beside stiff ones): the roots √λ equal those of an extended-precision
    Jacobi solve to 1e-12 of themselves; √ of the eigh eigenvalue misses the smallest by
    more than 1e-9."""
    rng = np.random.default_rng(2)
    grading = np.geomspace(1e-2, 1e4, 6)
    coupling = rng.standard_normal((6, 6)) * 0.3
    k_d = grading[:, None] * ((coupling + coupling.T) / 2 + np.eye(6)) * grading[None, :]
    exact = np.sqrt(_jacobi_eigenvalues(k_d).astype(float))
    modes = coupled_modes(n_max=0, size=6)
    system = rot.replace(rot.modal_system(modes, 0, "lagrangian", ()), stiffness=k_d)
    values, _ = rot.nongyroscopic_state_eigen(system, 0.0)
    np.testing.assert_allclose(np.sort(values[0, :6].real), exact, rtol=1e-12)
    plain = np.sqrt(np.linalg.eigvalsh(k_d))
    assert abs(plain[0] / exact[0] - 1) > 1e-9                 # the test can fail


def _explicit_states(values, q, omega0):
    """Unit scaled states (S q, ω q)/‖·‖, written out: (speed, 2m, 2m)."""
    scale = rot.state_scale(omega0)
    states = np.concatenate([scale[None, :, None] * q, values[:, None, :] * q], axis=1)
    return states / np.linalg.norm(states, axis=1, keepdims=True)


@pytest.mark.parametrize("effects", [(), ("centrifugal",), ("gyroscopic", "centrifugal"),
                                     rot.EFFECTS])
def test_modal_step_assurance_equals_the_mac_of_explicit_states(effects):
    """MAC from the two m-row products (shared by both frames) equals the MAC of the explicit
    unit states of consecutive speeds, for real (eigh), duplicated (non-gyroscopic) and
    complex (general eig, spun rigid modes) eigenvectors."""
    modes = coupled_modes(rigid=True)
    grid = rot.angular_speed(np.linspace(0.0, 500.0, 12), R0)
    for n in (0, 1, 3):
        system = rot.modal_system(modes, n, "lagrangian", effects)
        values, q = rot.lagrangian_modal_eigen(system, grid)
        frames = [rot.frame_frequencies(values, n, grid, f) for f in rot.FRAMES]
        for chunk in (1, 5):
            got = rot.modal_step_assurance(frames, q, system.omega0, chunk=chunk)
            for w, mac in zip(frames, got, strict=True):
                states = _explicit_states(w, q, system.omega0)
                previous = [_reference_states(system.omega0)] + list(states[:-1])
                expected = np.stack([rot.modal_assurance(p, v)
                                     for p, v in zip(previous, states, strict=True)])
                np.testing.assert_allclose(mac, expected, rtol=0, atol=1e-12)


def _lsa_order(mac):
    """Branch order by linear_sum_assignment at every speed, rows = previous branches."""
    from scipy.optimize import linear_sum_assignment

    order, rows = [], np.arange(mac.shape[1])
    for step in mac:
        rows = linear_sum_assignment(-step[rows])[1]
        order.append(rows)
    return np.array(order)


def test_assign_branches_equals_linear_sum_assignment_at_every_speed():
    """The row-maximum shortcut returns linear_sum_assignment's order at every step: random
    near-permutation MAC matrices, with steps where two rows want one column, exact ties and
    maxima closer than the margin (those must go to linear_sum_assignment)."""
    rng = np.random.default_rng(7)
    size, speeds = 9, 40
    mac = rng.uniform(0.0, 0.3, (speeds, size, size))
    for s in range(speeds):
        mac[s, np.arange(size), rng.permutation(size)] += 0.6
    mac[5, 2] = mac[5, 3]                    # exact tie of two rows
    mac[9, 4, :] = 0.5                       # a flat row
    best = mac[13, 1].argmax()
    mac[13, 1, (best + 1) % size] = mac[13, 1, best] - 1e-12
    dominant = rot.dominant_assignment(mac)
    assert np.all(dominant[[5, 9, 13], 0] == -1)
    assert np.count_nonzero(dominant[:, 0] >= 0) >= speeds - 3
    np.testing.assert_array_equal(rot.assign_branches(mac), _lsa_order(mac))
    # the shortcut alone (without the fallback) would differ where it declines
    greedy = np.argmax(mac, axis=2)
    assert len({tuple(r) for r in greedy[5:6]}) == 1 and len(set(greedy[5])) < size
