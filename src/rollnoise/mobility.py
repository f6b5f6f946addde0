"""Wheel mobilities per speed as exact pole–residue models (paper eqs. 27–29, §3.1, §5.3).

For every model and signed harmonic n the modal system of eq. (24) is diagonalised once, in the
scaled state space of :mod:`rollnoise.rotation` (eq. 26 with damping), so that the modal
amplitudes and the contact-point receptance are

    q_n(ω) = Σ_k r_k (l_k · φ_n^H f) / (iω − λ_k),      α_n(ω) = Σ_k R_k / (iω − λ_k),

with poles λ_k (rad/s), modal residues r_k, force residues l_k·φ^H e_d and contact residues
R_k = (φ_c · r_k)(l_k · φ_c^*). The contact mobility is Y(ω) = iω Σ_n α_n(ω) (+ rigid body).

Models (coordinate ``model``), all with modal damping C̃_n of eq. (25):

- ``nonrotating`` — eq. (28): Ω = 0.
- ``moving_load`` — eq. (29): the non-rotating wheel under a load moving round it; the
  receptance at ω is the non-rotating one at ω + nΩ (damping evaluated at i(ω + nΩ)), i.e. the
  poles of ``nonrotating`` shifted by −inΩ, same residues. Resonances at f0 ± |n|Ω/2π.
- ``eulerian`` — eq. (27), inertial frame with G and B (no K_Ω); damping evaluated at iω, the
  frequency of the inertial frame (paper eq. 27). With G = B = 0 it has exactly the undamped
  resonances of ``moving_load``; the damped responses differ only in iω versus i(ω + nΩ).
- ``eulerian_stress_stiffening`` — eq. (27) with K_Ω as well.
- ``moving_load_rotating_frame`` — the moving-load wheel observed in the rotating frame, as
  TWINS does (§5.3). The contact force at ω excites harmonic n at the wheel-frame frequency
  ω_L = ω + nΩ with the same modal amplitudes as ``moving_load``; the response of harmonic n
  is assigned to the frequency ω + nΩ and its velocities are i(ω + nΩ) q
  (``velocity_frequency_offset`` = nΩ). The contact-point mobility that enters the interaction
  (eq. 30), a point fixed in space, is that of ``moving_load``.

Directions are those of ``modes.contact_shape`` (radial = vertical, outward positive, i.e.
downwards at the contact; axial = lateral, along the wheel's +z).

Reciprocity: in the tilde form G̃_n = i·(real symmetric) so the modal dynamic stiffness of each
harmonic is complex symmetric, and the radial and axial contact components of the modes are
real; hence Y_vl = Y_lv for every model, rotating or not. Rotation breaks reciprocity only
between a circumferential (tangential) direction and the meridian-plane ones: Y_θr = −Y_rθ ≠ 0.
Passivity: for the non-rotating and Eulerian models Re Y_dd ≥ 0 per harmonic (the only
dissipation is ω² q^H C̃ q); for the moving-load models per-harmonic terms may be negative
below |n|Ω (the drive supplies power), the ±n sum is tested. The rigid-body modes of the free
``wheelset`` keep their inertial poles in the moving-load models (:func:`rigid_poles`): eq. (29)
would shift them to ±|n|Ω, a free-body resonance at Ω/2π with Re Y < 0 beside it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr

from rollnoise import rotation

MODELS = ("nonrotating", "moving_load", "eulerian", "eulerian_stress_stiffening",
          "moving_load_rotating_frame")

#: frame and effects of the modal system each model is built from
MODEL_SYSTEMS = {
    "nonrotating": ("lagrangian", (), False),
    "moving_load": ("lagrangian", (), True),
    "moving_load_rotating_frame": ("lagrangian", (), True),
    "eulerian": ("eulerian", ("gyroscopic", "centrifugal"), False),
    "eulerian_stress_stiffening": ("eulerian", rotation.EFFECTS, False),
}


def check_models(models: Sequence[str]) -> list[str]:
    unknown = [m for m in models if m not in MODELS]
    if unknown:
        raise ValueError(f"study.models: unknown {unknown}; allowed: {', '.join(MODELS)}")
    return list(models)


def contact_shape(modes: xr.Dataset, n: int) -> np.ndarray:
    """Physical mode shapes at the contact node (mode, direction) of signed n (−n: conj)."""
    shape = rotation.harmonic_values(modes, "contact_shape", n, ("mode", "direction"))
    return np.conj(shape) if n < 0 else shape


def pole_residue(system: rotation.ModalSystem, omega: float):
    """Poles λ_k (2m,), right modal residues r_k (2m, m) and left factors l_k (2m, m).

    From the scaled state matrix A (ω x = A x, x = (S q, ω q)) with damping: A = V Ω_k V⁻¹ and
    q(ω) = −S⁻¹ V_q (ω − ω_k)⁻¹ (V⁻¹)_{:,v} F, so with λ_k = iω_k:
    q = Σ_k r_k (l_k·F)/(iω − λ_k), r_k = −i S⁻¹ V[:m, k], l_k = (V⁻¹)[k, m:].
    Each pair is rescaled (r_k/c_k, c_k l_k, |c_k| = 1) so that the largest-magnitude component
    of r_k is real and positive: the stored residues do not depend on the eigen-solver's
    arbitrary eigenvector sign or phase (their products, the contact residues, never do).
    """
    a = rotation.state_matrix(system, omega)[0]
    values, vectors = np.linalg.eig(a)
    size = len(system.omega0)
    scale = rotation.state_scale(system.omega0)
    right = (-1j * vectors[:size, :] / scale[:, None]).T
    left = np.linalg.solve(vectors, np.eye(2 * size, size, -size))          # (V⁻¹)[:, m:]
    big = right[np.arange(right.shape[0]), np.argmax(np.abs(right), axis=1)]
    phase = np.where(big != 0, big / np.where(big != 0, np.abs(big), 1), 1)
    return 1j * values, right / phase[:, None], left * phase[:, None]


def decoupled_pole_residue(system: rotation.ModalSystem, omega: float):
    """:func:`pole_residue` of a system of uncoupled modes (M̃ = I and C_d, K_d diagonal: the
    non-rotating and moving-load models), in closed form; None if the modes couple.

    Mode j is the oscillator (iω)² + c_j iω + k_j with poles λ± = −c_j/2 ± √(c_j²/4 − k_j),
    and 1/((s − λ+)(s − λ−)) = [1/(s − λ+) − 1/(s − λ−)]/(λ+ − λ−), so r_k l_kᵀ =
    e_j e_jᵀ/(λ_k − λ_other). The unit state eigenvector (S_j e_j, ω_k e_j)/√(S_j² + |ω_k|²)
    (ω_k = −iλ_k) gives, with pole_residue's phase convention, r_k = e_j/√(S_j² + |ω_k|²) and
    l_k = √(S_j² + |ω_k|²) e_j/(λ_k − λ_other). Poles ordered (λ+ of every mode, then λ−).
    None as well for a double pole (λ+ = λ−), which has no pole–residue form
    (:func:`decomposition_error` then reports it).
    """
    if not np.allclose(system.mass, np.eye(len(system.mass))):
        return None
    c = system.velocity_matrix(omega)[0]
    k = system.stiffness_matrix(omega)[0]
    if np.count_nonzero(c - np.diag(np.diag(c))) or np.count_nonzero(k - np.diag(np.diag(k))):
        return None
    c, k = np.diag(c).astype(complex), np.diag(k).astype(complex)
    root = np.sqrt(c * c / 4 - k)
    root = np.where(root.imag < 0, -root, root)                      # λ+ the upper pole
    plus, minus = -c / 2 + root, -c / 2 - root
    if not np.all(plus != minus):       # a double pole (critical damping, f0 = 0): defective
        return None
    poles = np.concatenate([plus, minus])
    gap = np.concatenate([plus - minus, minus - plus])
    size = len(system.omega0)
    norm = np.sqrt(np.tile(rotation.state_scale(system.omega0), 2) ** 2 + np.abs(poles) ** 2)
    eye = np.tile(np.eye(size), (2, 1))
    return poles, eye / norm[:, None], eye * (norm / gap)[:, None]

#: Rigid-body modes (f0 < 1 Hz, free wheelset) get this natural frequency in the mobility models
#: so that no pole is defective (a free body's 1/(iω)² is a double pole). Relative error of the
#: response ≈ (f_reg/f)²: 1e-6 at 10 Hz.
RIGID_REGULARISATION_HZ = 0.01


def regularise_rigid_modes(system: rotation.ModalSystem,
                           frequency_hz: float = RIGID_REGULARISATION_HZ) -> rotation.ModalSystem:
    """The system with modes of f0 < 1 Hz given f0 = ``frequency_hz`` (see above)."""
    rigid = system.omega0 < rotation.RIGID_OMEGA
    if not rigid.any():
        return system
    stiffness = system.stiffness.copy()
    index = np.flatnonzero(rigid)
    stiffness[index, index] = (2 * np.pi * frequency_hz) ** 2
    return dataclasses.replace(system, stiffness=stiffness)


#: pole value of the padding after ``pole_count`` (zero residues; finite so sums stay finite)
PADDING_POLE = -1.0 + 0.0j


class DecompositionError(RuntimeError):
    """The pole–residue form does not reproduce the modal receptance (defective poles)."""


#: relative accuracy with which the pole–residue form must reproduce the modal receptance
#: (the decomposition reaches ~1e-12; a defective pole pair gives O(1) or worse)
DECOMPOSITION_TOLERANCE = 1e-6
#: frequencies (Hz) at which it is checked against a direct solve of eq. (24)
CHECK_FREQUENCIES_HZ = (3.7, 47.3, 613.1, 4271.9, 14683.3)


def decomposition_error(system: rotation.ModalSystem, omega: float, poles: np.ndarray,
                        right: np.ndarray, left: np.ndarray,
                        frequencies_hz=CHECK_FREQUENCIES_HZ) -> float:
    """Largest relative difference between Σ_k r_k l_kᵀ/(iω − λ_k) and the direct inverse of
    the modal dynamic stiffness (eq. 24) at ``frequencies_hz`` (max-norm per frequency)."""
    w = 2 * np.pi * np.asarray(frequencies_hz, dtype=float)
    exact = np.linalg.inv(system.dynamic_stiffness(omega, w))            # (f, m, m)
    kernel = 1.0 / (1j * w[:, None] - poles[None, :])                    # (f, pole)
    approx = (right.T[None, :, :] * kernel[:, None, :]) @ left
    scale = np.abs(exact).max(axis=(1, 2))
    return float(np.max(np.abs(approx - exact).max(axis=(1, 2)) / scale))


def model_pole_residue(modes: xr.Dataset, n: int, omega: float, model: str,
                       damping: Mapping[str, float] | None, cache: dict | None = None):
    """Poles, modal, force and contact residues of one model and signed harmonic.

    Only the modes below fmax (:func:`rollnoise.rotation.active_modes`) enter: 2·m_active
    poles; the modal residues are (pole, mode) over all stored modes with zero columns for the
    others.
    The decomposition is checked against direct solves (:func:`decomposition_error`); a
    defective or nearly defective pole set (left after the rigid-mode regularisation) raises
    :class:`DecompositionError` naming wheel, model, n and speed instead of returning
    inaccurate residues. ``cache`` (a dict kept by the caller for one speed) shares the
    decomposition of the three Lagrangian models (eq. 29 only shifts the poles).
    """
    frame, effects, moving = MODEL_SYSTEMS[model]
    cache = {} if cache is None else cache
    key = (frame, effects, int(n))
    if key not in cache:
        cache[key] = _frame_pole_residue(modes, n, omega, frame, effects, damping, model, cache)
    poles, modal, force, contact = cache[key]
    if moving:                        # eq. (29): ω → ω + nΩ, i.e. λ → λ − inΩ
        poles = poles - 1j * n * omega * ~rigid_poles(poles)
    return poles, modal, force, contact


def rigid_poles(poles) -> np.ndarray:
    """Poles of rigid-body modes (|λ| below rotation.RIGID_OMEGA; regularised to
    RIGID_REGULARISATION_HZ). The moving-load models leave them unshifted: a rigid-body motion
    is the same in both frames only with the Coriolis and centrifugal terms these models omit,
    and the wheelset's rigid-body motion belongs to the inertial frame (paper §3); shifted to
    nΩ they would put an almost undamped free-body resonance at Ω/2π, with Re Y < 0 beside it."""
    return np.abs(np.asarray(poles)) < rotation.RIGID_OMEGA


def _frame_pole_residue(modes, n, omega, frame, effects, damping, model, cache=None):
    """Poles and residues of one frame and set of effects (the moving-load models then shift
    the poles, eq. 29), from :func:`_frame_decomposition` of |n|."""
    cache = {} if cache is None else cache
    keep = _cached(cache, ("active", abs(int(n))), rotation.active_modes, modes, abs(int(n)))
    poles, right, left = _frame_decomposition(modes, n, omega, frame, effects, damping, model,
                                              cache)
    phi = _cached(cache, ("contact_shape", int(n)), contact_shape, modes, n)[keep]
    force = left @ np.conj(phi)                                       # (pole, force_dir)
    response = right @ phi                                            # (pole, direction)
    contact = response[:, :, None] * force[:, None, :]
    modal = np.zeros((right.shape[0], modes.sizes["mode"]), dtype=complex)
    modal[:, keep] = right
    return poles, modal, force, contact


def _frame_decomposition(modes, n, omega, frame, effects, damping, model, cache: dict):
    """(poles, right, left) of signed n, checked (:func:`decomposition_error`), solved once per
    |n|: the −n system is the complex conjugate of the +n one in the sense Z̃_{−n}(ω) =
    conj Z̃_n(−ω) (G̃, B̃, K̃_g conjugate, the Eulerian frame terms in·M̃ too, damping real), so
    its poles, right and left residues are the conjugates of those of +n; a real system (no
    rotation terms) is the same for ±n and keeps the same decomposition.
    :func:`decoupled_pole_residue` where the modes are uncoupled, else :func:`pole_residue`."""
    key = ("decomposition", frame, effects, abs(int(n)))
    if key not in cache:
        keep = _cached(cache, ("active", abs(int(n))), rotation.active_modes, modes, abs(int(n)))
        system = regularise_rigid_modes(rotation.restrict_modes(
            rotation.modal_system(modes, abs(n), frame, effects, damping), keep))
        frame_omega = 0.0 if frame == "lagrangian" else omega
        terms = decoupled_pole_residue(system, frame_omega)
        if terms is None:
            terms = pole_residue(system, frame_omega)
        error = decomposition_error(system, frame_omega, *terms)
        if not error <= DECOMPOSITION_TOLERANCE:          # also catches NaN
            raise DecompositionError(
                f"{modes.attrs.get('name', 'wheel')}, model {model}, n = {n}, "
                f"{rotation.train_speed_kmh(omega, float(modes.attrs['r0'])):g} km/h: the "
                f"pole-residue form misses the direct solve by {error:.1e} (relative; "
                f"tolerance {DECOMPOSITION_TOLERANCE:g}): defective or nearly repeated poles "
                f"(e.g. undamped rigid-body modes); check the modes (f0, damping) or use "
                f"direct_contact_mobility")
        real = not any(np.iscomplexobj(m) and np.any(m.imag) for m in (
            system.velocity_matrix(frame_omega), system.stiffness_matrix(frame_omega)))
        cache[key] = terms, real
    terms, real = cache[key]
    return terms if n >= 0 or real else tuple(np.conj(t) for t in terms)


def _cached(cache: dict, key, function, *args):
    """``function(*args)``, computed once per ``key`` of ``cache`` (one speed's wheel models)."""
    if key not in cache:
        cache[key] = function(*args)
    return cache[key]


def rigid_body_inverse_mass(mass: float, roll_inertia: float, half_spacing: float, r0: float,
                            axial_outward: bool = True) -> np.ndarray:
    """Wheelset rigid-body contact receptance times (iω)², (radial, axial)² (Newton–Euler of a
    free rigid wheelset).

    Free wheelset of mass M and roll inertia I_x, contact at lateral distance L from the centre
    and r0 below the axle: [[1/M + L²/I_x, c], [c, 1/M + r0²/I_x]], c = −s L r0/I_x, with
    radial outward (down at the contact) and s = +1 if the wheel's +z axis points away from
    the wheelset centre (s = −1 otherwise). Derivation: u = t + φ x̂ × p, M_x = (p × F)·x̂.
    """
    if mass <= 0 or roll_inertia <= 0:
        raise ValueError("wheelset: mass and roll_inertia must be > 0")
    sign = 1.0 if axial_outward else -1.0
    cross = -sign * half_spacing * r0 / roll_inertia
    return np.array([[1 / mass + half_spacing**2 / roll_inertia, cross],
                     [cross, 1 / mass + r0**2 / roll_inertia]])


def rigid_body_terms(params: Mapping, body: xr.Dataset | None = None) -> dict:
    """The wheelset rigid body of a hub-clamped wheel: config ``wheelset_rigid_body`` values
    (``params``, without apply_to), with a null mass or roll_inertia taken from ``body`` (a
    ``rigid_body.nc`` of the study's wheelset mesh, :func:`rollnoise.fe.rigid_body_dataset`).
    Adds ``source``: "config", or "wheelset mesh FILE" (per quantity if they differ)."""
    out = dict(params)
    sources = {}
    for key in ("mass", "roll_inertia"):
        if out.get(key) is not None:
            sources[key] = "config"
            continue
        if body is None:
            raise ValueError(f"wheelset_rigid_body.{key} is null and no wheelset rigid-body "
                             "dataset was given")
        out[key] = float(body[key])
        sources[key] = f"wheelset mesh {body.attrs.get('source', body.attrs.get('name', ''))}"
    if "source" in params and set(sources.values()) == {"config"}:
        return out                        # the config's own note (e.g. without_wheelset)
    out["source"] = (sources["mass"] if sources["mass"] == sources["roll_inertia"] else
                     "; ".join(f"{k}: {v}" for k, v in sources.items()))
    return out


def wheel_mobility(modes: xr.Dataset, speed_kmh: float, models: Sequence[str] = MODELS,
                   damping: Mapping[str, float] | None = None,
                   harmonics: Sequence[int] | None = None,
                   rigid_body: Mapping | None = None) -> xr.Dataset:
    """Pole–residue models of the wheel for every model and signed n at one train speed.

    ``damping``: ratios {n0, n1, n_ge2} of eq. (25) (None: undamped); ``rigid_body``: None or
    {mass, roll_inertia, contact_half_spacing, axial_outward[, source]} for hub-clamped wheels
    (:func:`rigid_body_terms`); attrs ``rigid_body_source`` ("none", "config" or the wheelset
    mesh file), ``rigid_body_mass``, ``rigid_body_roll_inertia`` (0 without) record it.
    """
    models = check_models(models)
    r0 = float(modes.attrs["r0"])
    omega = float(rotation.angular_speed(speed_kmh, r0))
    stored = [int(v) for v in modes["n"].values]
    harmonics = [int(v) for v in (harmonics if harmonics is not None
                                  else sorted({s * v for v in stored for s in (1, -1)}))]
    size = modes.sizes["mode"]
    directions = list(modes["contact_shape"]["direction"].values)
    nd = len(directions)
    cache: dict = {}
    npole = 2 * max(_cached(cache, ("active", abs(n)), rotation.active_modes, modes, abs(n)).size
                    for n in harmonics)
    shape = (len(models), len(harmonics), npole)
    poles = np.full(shape, PADDING_POLE, dtype=complex)
    count = np.zeros(shape[:2], dtype=np.int32)
    modal = np.zeros(shape + (size,), dtype=complex)
    force = np.zeros(shape + (nd,), dtype=complex)
    contact = np.zeros(shape + (nd, nd), dtype=complex)
    offset = np.zeros(shape[:2])
    for i, model in enumerate(models):
        for j, n in enumerate(harmonics):
            terms = model_pole_residue(modes, n, omega, model, damping, cache)
            k = count[i, j] = terms[0].size
            poles[i, j, :k], modal[i, j, :k], force[i, j, :k], contact[i, j, :k] = terms
            if model == "moving_load_rotating_frame":
                offset[i, j] = n * omega
    coords = {"model": models, "n": harmonics, "pole": np.arange(npole),
              "mode": modes["mode"].values, "direction": directions,
              "force_direction": directions}
    ds = xr.Dataset({
        "poles": (("model", "n", "pole"), poles, {
            "units": "rad s-1",
            "long_name": "poles lambda_k (response ~ 1/(i omega - lambda_k))"}),
        "pole_count": (("model", "n"), count, {
            "units": "1", "long_name": "number of poles (2 x modes below fmax); the poles "
            "after them are padding with zero residues"}),
        "modal_residue": (("model", "n", "pole", "mode"), modal, {
            "units": "rad s-1", "long_name": "right residue r_k of the modal amplitudes: "
            "q = sum_k r_k (force_residue . f)/(i omega - lambda_k)"}),
        "force_residue": (("model", "n", "pole", "force_direction"), force, {
            "units": "kg-1/2", "long_name": "left residue l_k . phi^H e_d of a unit contact "
            "force"}),
        "contact_residue": (("model", "n", "pole", "direction", "force_direction"), contact, {
            "units": "m N-1 rad s-1", "long_name": "contact receptance residues R_k: alpha = "
            "sum_k R_k/(i omega - lambda_k)"}),
        "velocity_frequency_offset": (("model", "n"), offset, {
            "units": "rad s-1", "long_name": "the response of harmonic n is assigned to omega + "
            "offset and its velocity is i (omega + offset) q (rotating-frame models)"}),
    }, coords=coords)
    inv_mass = np.zeros((nd, nd))
    if rigid_body:
        if directions[:2] != ["radial", "axial"]:
            raise ValueError("rigid body terms need contact directions (radial, axial)")
        inv_mass[:2, :2] = rigid_body_inverse_mass(
            rigid_body["mass"], rigid_body["roll_inertia"], rigid_body["contact_half_spacing"],
            r0, rigid_body.get("axial_outward", True))
    ds["rigid_body_inverse_mass"] = (("direction", "force_direction"), inv_mass, {
        "units": "kg-1", "long_name": "wheelset rigid-body receptance times (i omega)^2"})
    ds.attrs.update(speed_kmh=float(speed_kmh), omega=omega, r0=r0,
                    damping="none" if damping is None else repr(dict(damping)),
                    rigid_body_source=(str(rigid_body.get("source", "config")) if rigid_body
                                       else "none"),
                    rigid_body_mass=float(rigid_body["mass"]) if rigid_body else 0.0,
                    rigid_body_roll_inertia=(float(rigid_body["roll_inertia"]) if rigid_body
                                             else 0.0))
    return ds


def sample(mob: xr.Dataset, frequency, chunk: int = 32, per_harmonic: bool = False,
           rigid_body: bool = True) -> xr.DataArray:
    """Contact mobility Y (model, frequency, direction, force_direction) in m s-1 N-1.

    Y(ω) = iω [Σ_{n,k} R_k/(iω − λ_k) + rigid/(iω)²], evaluated in frequency chunks (memory
    ∝ chunk × poles) as one matrix product per chunk; small chunks keep the Cauchy matrix
    1/(iω − λ_k) in cache (32 rows: ~2.8× faster than 512). ``per_harmonic`` keeps n (no rigid
    body).
    """
    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    poles = mob["poles"].values                                      # (model, n, pole)
    res = mob["contact_residue"].values                              # (model, n, pole, d, d)
    nm, nn, npole = poles.shape
    nd = res.shape[-1]
    if per_harmonic:
        out = np.empty((nm, nn, len(frequency), nd, nd), dtype=complex)
    else:
        out = np.empty((nm, len(frequency), nd, nd), dtype=complex)
        flat_poles = poles.reshape(nm, nn * npole)
        flat_res = res.reshape(nm, nn * npole, nd * nd)
    inv_mass = mob["rigid_body_inverse_mass"].values.reshape(nd * nd)
    for start in range(0, len(frequency), chunk):
        sl = slice(start, start + chunk)
        iw = 2j * np.pi * frequency[sl]
        for i in range(nm):
            if per_harmonic:
                kernel = 1 / (iw[None, :, None] - poles[i][:, None, :])     # (n, f, pole)
                y = iw[None, :, None] * np.matmul(kernel, res[i].reshape(nn, npole, nd * nd))
                out[i, :, sl] = y.reshape(nn, -1, nd, nd)
            else:
                kernel = np.subtract(iw[:, None], flat_poles[i][None, :])     # (f, poles)
                np.reciprocal(kernel, out=kernel)
                y = np.matmul(kernel, flat_res[i])
                y *= iw[:, None]
                if rigid_body:
                    y = y + inv_mass[None, :] / iw[:, None]
                out[i, sl] = y.reshape(-1, nd, nd)
    dims = (("model", "n", "frequency", "direction", "force_direction") if per_harmonic
            else ("model", "frequency", "direction", "force_direction"))
    coords = {"model": mob["model"].values, "frequency": frequency,
              "direction": mob["direction"].values,
              "force_direction": mob["force_direction"].values}
    if per_harmonic:
        coords["n"] = mob["n"].values
    return xr.DataArray(out, dims=dims, coords=coords, name="mobility",
                        attrs={"units": "m s-1 N-1", "long_name": "wheel contact mobility"})


def direct_contact_mobility(modes: xr.Dataset, speed_kmh: float, model: str, frequency,
                            damping: Mapping[str, float] | None = None,
                            harmonics: Sequence[int] | None = None) -> np.ndarray:
    """Reference: batched per-frequency solve of eq. (27)/(28)/(29), summed over n (no rigid
    body), with the same modes as the pole–residue models
    (:func:`rollnoise.rotation.active_modes`):
    (frequency, direction, force_direction). For benchmarks and checks only."""
    frame, effects, moving = MODEL_SYSTEMS[check_models([model])[0]]
    r0 = float(modes.attrs["r0"])
    omega = float(rotation.angular_speed(speed_kmh, r0))
    w = 2 * np.pi * np.atleast_1d(np.asarray(frequency, dtype=float))
    stored = [int(v) for v in modes["n"].values]
    harmonics = harmonics if harmonics is not None else sorted(
        {s * v for v in stored for s in (1, -1)})
    total = 0
    for n in harmonics:
        keep = rotation.active_modes(modes, n)
        system = rotation.restrict_modes(rotation.modal_system(modes, n, frame, effects, damping),
                                         keep)
        shifted = w + n * omega if moving else w
        dyn = system.dynamic_stiffness(0.0 if frame == "lagrangian" else omega, shifted)
        phi = contact_shape(modes, n)[keep]
        q = np.linalg.solve(dyn, np.broadcast_to(np.conj(phi), dyn.shape[:1] + phi.shape))
        total = total + 1j * w[:, None, None] * np.einsum("md,fme->fde", phi, q)
    return total
