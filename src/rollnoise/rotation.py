"""Rotating wheel in modal coordinates: Lagrangian and Eulerian equations of motion (paper §2).

For a signed harmonic n (u ∝ e^{inθ}; n > 0 backward, n < 0 forward wave) the modal equation of
motion of paper eq. (24) is

    (−ω² M̃ + iω (C̃_n + 2Ω G̃_n) + K̃_n + Ω² K̃_g − Ω² B̃_n) q = φ_n^H f,

with the non-rotating, mass-normalised modes φ_n of ``modes.nc`` as the basis. In the
``lagrangian`` (rotating) frame G̃_n = G̃ and B̃_n = B̃ (eq. 14); in the ``eulerian`` (inertial)
frame the frame terms of eq. (21) are added: G̃_n = G̃ + in M̃ and B̃_n = B̃ − 2in G̃ − (in)² M̃.
Each rotation effect is switchable: ``gyroscopic`` (G), ``centrifugal`` (B, spin softening),
``stress_stiffening`` (K_Ω = Ω² K_g); the frame terms are kinematics and always present.

Modal matrices of ``modes.nc`` are stored for n ≥ 0; the −n basis is the complex conjugate of
the +n basis (docs/architecture.md), so X̃_{−n} = conj(X̃_n).

Free response (eq. 26): with λ = iω and the scaled state x = (S q, ω q), S = diag(max(ω0, ω_s)),
the undamped problem is the ordinary eigenproblem ω x = A x with

    A = [[0, S], [K_d S⁻¹, i C_d]],   K_d = K̃_n + Ω² K̃_g − Ω² B̃_n,   C_d = C̃_n + 2Ω G̃_n,

which is eq. (26) multiplied by the inverse of its (non-singular) leading matrix. The scaling
keeps every entry of order ω, so frequencies are accurate to machine precision relative to the
largest one. All speeds of one harmonic are solved in one stacked call: a real symmetric
``eigh`` where the undamped Lagrangian problem allows it (without gyroscopic coupling the
m×m K_d, :func:`nongyroscopic_state_eigen`; with it and K_d positive definite a 2m
symmetric form, :func:`symmetric_state_eigen`), else the general ``numpy.linalg.eig``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import xarray as xr

EFFECTS = ("gyroscopic", "centrifugal", "stress_stiffening")
FRAMES = ("lagrangian", "eulerian")

#: Effect combinations of the paper's §4 (Figs 2–4) and of the rolling-noise models.
CASES: dict[str, tuple[str, ...]] = {
    "none": (),
    "gyroscopic": ("gyroscopic",),
    "centrifugal": ("centrifugal",),
    "gyroscopic_centrifugal": ("gyroscopic", "centrifugal"),
    "centrifugal_stress_stiffening": ("centrifugal", "stress_stiffening"),
    "all": ("gyroscopic", "centrifugal", "stress_stiffening"),
}

#: Reference angular velocity (rad/s) below which a mode counts as rigid-body (f0 ≈ 0).
RIGID_OMEGA = 2 * np.pi * 1.0


# --------------------------------------------------------------------------------------------
# Speeds, effects, damping
# --------------------------------------------------------------------------------------------
def angular_speed(speed_kmh, r0: float):
    """Wheel angular velocity Ω = V / r0 (rad/s) for train speed V given in km/h."""
    return np.asarray(speed_kmh, dtype=float) / 3.6 / float(r0)


def train_speed_kmh(omega, r0: float):
    """Train speed (km/h) at which a wheel of rolling radius r0 turns at Ω (rad/s)."""
    return np.asarray(omega, dtype=float) * float(r0) * 3.6


def check_effects(effects: Iterable[str]) -> frozenset[str]:
    """The set of rotation effects, with a ValueError naming any unknown one."""
    effects = frozenset(effects)
    unknown = sorted(effects - set(EFFECTS))
    if unknown:
        raise ValueError(f"rotation effects: unknown {unknown}; allowed: {', '.join(EFFECTS)}")
    return effects


def check_frame(frame: str) -> str:
    if frame not in FRAMES:
        raise ValueError(f"frame: unknown '{frame}'; allowed: {', '.join(FRAMES)}")
    return frame


def damping_ratio(n: int, damping: Mapping[str, float]) -> float:
    """Modal damping ratio ξ_n per |n| (paper §3.1; config keys n0, n1, n_ge2)."""
    try:
        return float({0: damping["n0"], 1: damping["n1"]}.get(abs(int(n)), damping["n_ge2"]))
    except KeyError as exc:
        raise ValueError(f"damping: missing key {exc}; give n0, n1 and n_ge2") from None


# --------------------------------------------------------------------------------------------
# Modal matrices for a signed harmonic (paper eqs. 24, 25)
# --------------------------------------------------------------------------------------------
def harmonic_values(modes: xr.Dataset, name: str, n: int, dims=None) -> np.ndarray:
    """Variable ``name`` of the modes dataset at harmonic |n|, its other dimensions in stored
    order or in ``dims``: one variable is indexed, not the whole dataset (``modes.sel(n=…)``
    indexes every variable, ~1 ms a call)."""
    stored = modes.get_index("n")
    if abs(int(n)) not in stored:
        raise ValueError(f"modes: harmonic |n| = {abs(int(n))} not stored (have n = "
                         f"{stored.min()}..{stored.max()}); recompute modes with harmonics.max "
                         f"≥ {abs(int(n))}")
    var = modes.variables[name] if dims is None else modes.variables[name].transpose("n", *dims)
    return np.take(var.values, stored.get_loc(abs(int(n))), axis=var.dims.index("n"))


def _signed(matrix: np.ndarray, n: int) -> np.ndarray:
    """X̃_{−n} = conj(X̃_n): the −n basis is the complex conjugate of the +n basis."""
    matrix = np.asarray(matrix)
    return np.conj(matrix) if n < 0 else matrix


def modal_mass(modes: xr.Dataset, n: int) -> np.ndarray:
    """Modal mass M̃ = φ_n^H M φ_n = I (modes are mass-normalised, docs/architecture.md)."""
    return np.eye(modes.sizes["mode"])


def natural_angular_frequencies(modes: xr.Dataset, n: int) -> np.ndarray:
    """Non-rotating natural angular frequencies ω0 = 2π f0 (rad/s) of harmonic n."""
    return 2 * np.pi * harmonic_values(modes, "f0", n).astype(float)


def modal_stiffness(modes: xr.Dataset, n: int) -> np.ndarray:
    """Modal stiffness K̃_n = diag(ω0²) of the mass-normalised non-rotating modes."""
    return np.diag(natural_angular_frequencies(modes, n) ** 2)


def modal_damping(modes: xr.Dataset, n: int, damping: Mapping[str, float] | None) -> np.ndarray:
    """Modal damping C̃_n, paper eq. (25): c_ij = 2 ξ_n √(m_ij k_ij) (zero if damping is None)."""
    size = modes.sizes["mode"]
    if damping is None:
        return np.zeros((size, size))
    product = modal_mass(modes, n) * modal_stiffness(modes, n)
    return 2 * damping_ratio(n, damping) * np.sqrt(np.clip(product, 0, None))


def modal_gyroscopic(modes: xr.Dataset, n: int) -> np.ndarray:
    """Modal gyroscopic matrix G̃ = φ_n^H G φ_n of signed harmonic n (Lagrangian, eq. 14)."""
    return _signed(harmonic_values(modes, "gyroscopic", n), n)


def modal_centrifugal(modes: xr.Dataset, n: int) -> np.ndarray:
    """Modal centrifugal (spin-softening) matrix B̃ = φ_n^H B φ_n (Lagrangian, eq. 14)."""
    return _signed(harmonic_values(modes, "centrifugal", n), n)


def modal_geometric_stiffness(modes: xr.Dataset, n: int) -> np.ndarray:
    """Modal geometric stiffness K̃_g = φ_n^H K_g(n) φ_n for Ω = 1 rad/s (eq. 11)."""
    return _signed(harmonic_values(modes, "geometric_stiffness", n), n)


def frame_gyroscopic(gyroscopic: np.ndarray, mass: np.ndarray, n: int, frame: str,
                     effects: frozenset[str]) -> np.ndarray:
    """G̃_n of eq. (23): [G on]·G̃ (Lagrangian, eq. 14) plus in M̃ in the Eulerian frame (eq. 21)."""
    out = gyroscopic if "gyroscopic" in effects else np.zeros_like(gyroscopic)
    if check_frame(frame) == "eulerian":
        out = out + 1j * n * mass
    return out


def frame_centrifugal(centrifugal: np.ndarray, gyroscopic: np.ndarray, mass: np.ndarray, n: int,
                      frame: str, effects: frozenset[str]) -> np.ndarray:
    """B̃_n of eq. (23): [B on]·B̃, minus 2in[G on]·G̃ − (in)² M̃ in the Eulerian frame (eq. 21)."""
    out = centrifugal if "centrifugal" in effects else np.zeros_like(centrifugal)
    out = out.astype(complex)
    if check_frame(frame) == "eulerian":
        if "gyroscopic" in effects:
            out = out - 2j * n * gyroscopic
        out = out - (1j * n) ** 2 * mass
    return out


def stress_stiffness(geometric_stiffness: np.ndarray, omega) -> np.ndarray:
    """Stress-stiffening matrix K̃_Ω = Ω² K̃_g (paper §2.1, after eq. 11), stacked over Ω."""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    return omega[:, None, None] ** 2 * geometric_stiffness[None]


@dataclass(frozen=True)
class ModalSystem:
    """Modal matrices of eq. (24) for one signed harmonic n, one frame and a set of effects.

    ``gyroscopic`` and ``centrifugal`` are G̃_n and B̃_n of eq. (23) (frame terms included, the
    factors 2Ω and Ω² not); ``geometric_stiffness`` is K̃_g (zero if stress stiffening is off).
    """

    n: int
    frame: str
    effects: frozenset[str]
    omega0: np.ndarray
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    gyroscopic: np.ndarray
    centrifugal: np.ndarray
    geometric_stiffness: np.ndarray

    def velocity_matrix(self, omega) -> np.ndarray:
        """C_d = C̃_n + 2Ω G̃_n, stacked over Ω: (speed, mode, mode2)."""
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        return self.damping[None] + 2 * omega[:, None, None] * self.gyroscopic[None]

    def stiffness_matrix(self, omega) -> np.ndarray:
        """K_d = K̃_n + Ω² K̃_g − Ω² B̃_n, stacked over Ω: (speed, mode, mode2)."""
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        return (self.stiffness[None] + stress_stiffness(self.geometric_stiffness, omega)
                - omega[:, None, None] ** 2 * self.centrifugal[None])

    def dynamic_stiffness(self, omega: float, frequency) -> np.ndarray:
        """Modal dynamic stiffness of eq. (24) at one Ω and angular frequencies ω: (freq, m, m)."""
        w = np.atleast_1d(np.asarray(frequency, dtype=float))[:, None, None]
        return (-w ** 2 * self.mass[None] + 1j * w * self.velocity_matrix(omega)
                + self.stiffness_matrix(omega))


def modal_system(modes: xr.Dataset, n: int, frame: str = "lagrangian",
                 effects: Iterable[str] = ("gyroscopic", "centrifugal"),
                 damping: Mapping[str, float] | None = None) -> ModalSystem:
    """The modal matrices of eq. (24) for signed harmonic n in ``frame`` with ``effects``."""
    effects = check_effects(effects)
    n = int(n)
    mass = modal_mass(modes, n)
    gyro = modal_gyroscopic(modes, n)
    zeros = np.zeros_like(mass)
    return ModalSystem(
        n=n, frame=check_frame(frame), effects=effects,
        omega0=natural_angular_frequencies(modes, n),
        mass=mass,
        damping=modal_damping(modes, n, damping),
        stiffness=modal_stiffness(modes, n),
        gyroscopic=frame_gyroscopic(gyro, mass, n, frame, effects),
        centrifugal=frame_centrifugal(modal_centrifugal(modes, n), gyro, mass, n, frame, effects),
        geometric_stiffness=(modal_geometric_stiffness(modes, n)
                             if "stress_stiffening" in effects else zeros),
    )


def active_modes(modes: xr.Dataset, n: int) -> np.ndarray:
    """Indices of the modes of |n| that enter a model: those flagged ``below_fmax`` (all when
    the flag is absent). modes.nc pads every n to the same number of modes; the padding (and
    any mode above fmax) is not part of the wheel's model."""
    if "below_fmax" not in modes:
        return np.arange(modes.sizes["mode"])
    return np.flatnonzero(harmonic_values(modes, "below_fmax", n).astype(bool))


def restrict_modes(system: ModalSystem, keep: np.ndarray) -> ModalSystem:
    """The modal system of eq. (24) truncated to the modes ``keep``."""
    square = {name: getattr(system, name)[np.ix_(keep, keep)] for name in (
        "mass", "damping", "stiffness", "gyroscopic", "centrifugal", "geometric_stiffness")}
    return replace(system, omega0=system.omega0[keep], **square)


def active_system(modes: xr.Dataset, n: int, frame: str = "lagrangian",
                  effects: Iterable[str] = ("gyroscopic", "centrifugal")) -> ModalSystem:
    """The undamped modal system of signed n over its active modes (:func:`active_modes`)."""
    return restrict_modes(modal_system(modes, n, frame, effects), active_modes(modes, n))


def all_modes(branches: np.ndarray, keep: np.ndarray, fill: np.ndarray) -> np.ndarray:
    """(mode, …) over every stored mode: ``branches`` at the active modes ``keep``, the
    non-rotating ``fill`` (mode,) of the padding, which has no branch."""
    out = np.broadcast_to(fill.reshape(-1, *[1] * (branches.ndim - 1)),
                          (fill.size, *branches.shape[1:])).astype(branches.dtype)
    out[keep] = branches
    return out


# --------------------------------------------------------------------------------------------
# State-space eigenproblem (eq. 26)
# --------------------------------------------------------------------------------------------
def state_scale(omega0: np.ndarray) -> np.ndarray:
    """Scaling S = diag(max(ω0, 2π·1 Hz)) of the state (S q, ω q); rigid modes get 2π·1 Hz."""
    return np.maximum(np.abs(omega0), RIGID_OMEGA)


def state_matrix(system: ModalSystem, omega) -> np.ndarray:
    """First-order matrix A of eq. (26) with λ = iω, scaled: ω x = A x, x = (S q, ω q).

    Requires mass-normalised modes (M̃ = I). Returned stacked over Ω: (speed, 2m, 2m); real
    when the modal matrices are real in the tilde form (G̃ imaginary, K̃, B̃, K̃_g real).
    """
    if not np.allclose(system.mass, np.eye(len(system.mass))):
        raise ValueError("modes: modal mass is not the identity; the modes must be "
                         "mass-normalised (docs/architecture.md)")
    scale = state_scale(system.omega0)
    k_d = system.stiffness_matrix(omega)
    c_d = system.velocity_matrix(omega)
    size = len(scale)
    a = np.zeros((k_d.shape[0], 2 * size, 2 * size), dtype=complex)
    a[:, :size, size:] = np.diag(scale)
    a[:, size:, :size] = k_d / scale[None, None, :]
    a[:, size:, size:] = 1j * c_d
    imag = np.abs(a.imag).max(initial=0.0)
    if imag <= 1e-13 * np.abs(a).max(initial=1.0):
        return a.real
    return a


def state_eigen(system: ModalSystem, omega) -> tuple[np.ndarray, np.ndarray]:
    """Complex angular frequencies ω_k (speed, 2m) and unit state eigenvectors (speed, 2m, 2m).

    Eigenvalues of eq. (26) are λ_k = i ω_k; real ω_k for an undamped, stable system.
    """
    values, vectors = np.linalg.eig(state_matrix(system, omega))
    return values.astype(complex), vectors.astype(complex)


def _real_part(matrix: np.ndarray) -> np.ndarray | None:
    """The real part of a matrix whose imaginary part is at rounding level, else None."""
    matrix = np.asarray(matrix)
    if np.iscomplexobj(matrix):
        if np.abs(matrix.imag).max(initial=0.0) > 1e-13 * np.abs(matrix).max(initial=1.0):
            return None
        return matrix.real
    return matrix


def symmetric_state_eigen(system: ModalSystem, omega) -> tuple[np.ndarray, np.ndarray] | None:
    """Undamped Lagrangian free response via a real symmetric eigenproblem, or None.

    In the tilde form G̃ = iR with R real symmetric, so eq. (26) without damping is the
    quadratic eigenproblem (−ω² I − 2ΩωR + K_d) q = 0 with real symmetric K_d. Where K_d is
    positive definite, K_d = LLᵀ (Cholesky), its 2m roots are the eigenvalues of the real
    symmetric matrix [[0, Lᵀ], [L, −2ΩR]] with eigenvectors (Lᵀq/ω, q): check
    Lᵀq = ω y₁ and L y₁ − 2ΩRq = ωq give K_d q − 2ΩωRq − ω²q = 0. This is ~7× cheaper than
    the general eigenproblem of :func:`state_matrix`, and stable roots are real by
    construction. Returns (ω (speed, 2m), complex dtype; q (speed, m, 2m), real: the tilde
    eigenvectors of an undamped system are real, so tracking runs in real arithmetic); None
    when the system is damped,
    not in the Lagrangian frame, not real in the tilde form or K_d is not positive definite at
    every Ω (spin softening of rigid-body modes, instability), where :func:`state_eigen` applies.
    """
    if system.frame != "lagrangian" or np.any(system.damping):
        return None
    if not np.allclose(system.mass, np.eye(len(system.mass))):
        return None
    gyro = _real_part(1j * system.gyroscopic)          # −R
    k_d = _real_part(system.stiffness_matrix(omega))
    if gyro is None or k_d is None:
        return None
    try:
        lower = np.linalg.cholesky(k_d)
    except np.linalg.LinAlgError:
        return None
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    size = len(system.omega0)
    h = np.zeros((len(omega), 2 * size, 2 * size))
    h[:, :size, size:] = np.swapaxes(lower, 1, 2)
    h[:, size:, :size] = lower
    h[:, size:, size:] = 2 * omega[:, None, None] * gyro[None]
    values, vectors = np.linalg.eigh(h)
    return values.astype(complex), vectors[:, size:, :]


def nongyroscopic_state_eigen(system: ModalSystem,
                              omega) -> tuple[np.ndarray, np.ndarray] | None:
    """Undamped Lagrangian free response without gyroscopic coupling, or None.

    With G̃_n = 0 and no damping eq. (26) is ω² q = K_d q with real symmetric K_d: the m
    eigenpairs (λ_k, q_k) of K_d (``eigh``, m×m instead of the 2m state problem) give the 2m
    roots ω = +√λ_k (columns k) and −√λ_k (columns m + k), both with eigenvector q_k; a
    negative λ_k (spin softening beyond the stiffness) gives the unstable pair ±i√(−λ_k),
    +i first as in the general solver's conjugate pairs. λ_k is taken as the Rayleigh quotient
    q_kᵀ K_d q_k: the eigenvector error of ``eigh`` enters it squared, so small λ_k (rigid-body
    modes, |λ| ≪ ‖K_d‖) keep their relative accuracy, which the eigenvalues of ``eigh``
    (absolute error ε‖K_d‖) and their square roots lose. Returns (ω (speed, 2m), complex;
    q (speed, m, 2m), real); None when the system is damped, gyroscopic, not in the
    Lagrangian frame or not real in the tilde form.
    """
    if system.frame != "lagrangian" or np.any(system.damping) or np.any(system.gyroscopic):
        return None
    if not np.allclose(system.mass, np.eye(len(system.mass))):
        return None
    k_d = _real_part(system.stiffness_matrix(omega))
    if k_d is None:
        return None
    _, q = np.linalg.eigh(k_d)
    rayleigh = np.sum(q * (k_d @ q), axis=1)                          # (speed, m)
    root = np.sqrt(rayleigh.astype(complex))
    return np.concatenate([root, -root], axis=1), np.concatenate([q, q], axis=2)


def lagrangian_modal_eigen(system: ModalSystem, omega) -> tuple[np.ndarray, np.ndarray]:
    """Lagrangian ω_k (speed, 2m) and modal eigenvectors q (speed, m, 2m) of eq. (26).

    :func:`nongyroscopic_state_eigen` or :func:`symmetric_state_eigen` where one applies,
    else :func:`state_eigen`.
    """
    for fast_eigen in (nongyroscopic_state_eigen, symmetric_state_eigen):
        fast = fast_eigen(system, omega)
        if fast is not None:
            return fast
    values, vectors = state_eigen(system, omega)
    size = len(system.omega0)
    return values, vectors[:, :size, :] / state_scale(system.omega0)[None, :, None]


def frame_frequencies(values: np.ndarray, n: int, omega, frame: str) -> np.ndarray:
    """Frequencies (speed, 2m) in ``frame`` from Lagrangian ones.

    The Eulerian equations (eq. 21) are the Lagrangian ones (eq. 14) with ω_L = ω_E + nΩ
    (substitute and expand: the frame terms cancel), so both frames have the same modal
    eigenvectors q and ω_E = ω_L − nΩ; only the state (S q, ω q) differs.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    return values - n * omega[:, None] if check_frame(frame) == "eulerian" else values


def reference_pairs(omega0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The non-rotating modes as eigenpairs (ω (2m,), q (m, 2m)): m forward-time (+ω0, e_k),
    then m (−ω0, e_k); rigid modes (|ω0| < 2π·1 Hz) with ±2π·1 Hz.

    Column k is the branch continuing +ω0_k of harmonic n; column m + k, whose negative
    frequency is the −n wave of the same mode.
    """
    w = np.where(np.abs(omega0) >= RIGID_OMEGA, omega0, RIGID_OMEGA).real
    eye = np.eye(len(omega0))
    return np.concatenate([w, -w]), np.hstack([eye, eye])


def modal_assurance(reference: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """MAC_jk = |r_j^H v_k|² / (|r_j|² |v_k|²) between columns of two vector sets."""
    num = np.abs(reference.conj().T @ vectors) ** 2
    den = (np.linalg.norm(reference, axis=0)[:, None] ** 2
           * np.linalg.norm(vectors, axis=0)[None, :] ** 2)
    return num / den


def _overlaps(left: np.ndarray, right: np.ndarray, weight: np.ndarray) -> tuple[np.ndarray,
                                                                                np.ndarray]:
    """(leftᴴ diag(weight) right, leftᴴ right), stacked; each product once for the columns
    k and m + k that share their eigenvector (:func:`nongyroscopic_state_eigen`)."""
    half = left.shape[-1] // 2
    if (left.shape[-1] % 2 == 0 and right.shape[-1] == left.shape[-1]
            and np.array_equal(left[..., :half], left[..., half:])
            and np.array_equal(right[..., :half], right[..., half:])):
        weighted, plain = _overlaps(left[..., :half], right[..., :half], weight)
        return np.tile(weighted, (2, 2)), np.tile(plain, (2, 2))
    adjoint = np.conj(np.swapaxes(left, -1, -2))
    return adjoint @ (weight[:, None] * right), adjoint @ right


def modal_step_assurance(values: Sequence[np.ndarray], q: np.ndarray, omega0: np.ndarray,
                         chunk: int = 32) -> list[np.ndarray]:
    """MAC of each speed's unit states x = (S q, ω q)/‖·‖ of eigenpairs (ω, q) with those of
    the speed before (the first speed with :func:`reference_pairs`), (speed, previous, state),
    where MAC_jk of :func:`modal_assurance` is |x_j^H x_k|², for several frequency sets
    ``values`` (speed, 2m) that share the eigenvectors q (speed, m, 2m) (the frames,
    :func:`frame_frequencies`).

    x_jᴴ x_k = (q_jᴴ S² q_k + conj(ω_j) ω_k q_jᴴ q_k) / (‖x_j‖ ‖x_k‖) with
    ‖x‖² = ‖S q‖² + |ω|² ‖q‖²: the two m-row products serve every frame, where the states
    would need one 2m-row product per frame. Chunks of speeds bound the memory.
    """
    w_ref, q_ref = reference_pairs(omega0)
    square = state_scale(omega0) ** 2
    speeds = q.shape[0]
    left_q = np.concatenate([q_ref[None], q[:-1]])
    left_w = [np.concatenate([w_ref[None], w[:-1]]) for w in values]
    scaled_sq, plain_sq = (np.einsum("i,sik->sk", square, np.abs(q) ** 2),
                           np.sum(np.abs(q) ** 2, axis=1))
    ref_sq = (square @ np.abs(q_ref) ** 2, np.sum(np.abs(q_ref) ** 2, axis=0))
    left_sq = (np.concatenate([ref_sq[0][None], scaled_sq[:-1]]),
               np.concatenate([ref_sq[1][None], plain_sq[:-1]]))
    if not np.iscomplexobj(q) and not any(np.any(w.imag) for w in values):
        values, left_w = [w.real for w in values], [w.real for w in left_w]
    out = [np.empty((speeds, q_ref.shape[1], q.shape[2])) for _ in values]
    for start in range(0, speeds, chunk):
        cut = slice(start, min(start + chunk, speeds))
        weighted, plain = _overlaps(left_q[cut], q[cut], square)
        for mac, w, lw in zip(out, values, left_w, strict=True):
            norm_right = scaled_sq[cut] + np.abs(w[cut]) ** 2 * plain_sq[cut]
            norm_left = left_sq[0][cut] + np.abs(lw[cut]) ** 2 * left_sq[1][cut]
            product = np.conj(lw[cut])[:, :, None] * w[cut][:, None, :]
            product *= plain
            product += weighted
            power = np.square(product) if product.dtype.kind == "f" else np.abs(product) ** 2
            power /= norm_left[:, :, None]
            power /= norm_right[:, None, :]
            mac[cut] = power
    return out


def dominant_assignment(mac: np.ndarray, margin: float = 1e-9) -> np.ndarray:
    """Per speed, the row-wise maximum of ``mac`` (speed, row, column) where it alone solves
    the assignment problem, else −1 (speed, row).

    If the row maxima lie in distinct columns, each beating the row's second value by more
    than ``margin``, that permutation is the unique maximiser of the total MAC (every other
    assignment misses some row's maximum), so it is what linear_sum_assignment returns.
    Whether this holds does not depend on the order of the rows.
    """
    best = np.argmax(mac, axis=2)
    if mac.shape[1] != mac.shape[2]:
        return np.full_like(best, -1)
    top = np.take_along_axis(mac, best[..., None], axis=2)
    alone = np.all(np.count_nonzero(mac >= top - margin, axis=2) == 1, axis=1)
    distinct = np.all(np.sort(best, axis=1) == np.arange(mac.shape[2]), axis=1)
    return np.where((alone & distinct)[:, None], best, -1)


def assign_branches(mac: np.ndarray) -> np.ndarray:
    """Branch order (speed, branch) from the MAC of every speed with the speed before
    (:func:`modal_step_assurance`: rows in the previous speed's eigenvector order, the first
    speed's rows the reference): at each speed the assignment maximising the total MAC, with
    the previous speed's branches as rows, so branches follow eigenvector continuity, not sort
    order. linear_sum_assignment runs only where the row maxima
    are not the unique optimum (:func:`dominant_assignment`)."""
    dominant = dominant_assignment(mac)
    order = np.empty(mac.shape[::2], dtype=int)
    rows = np.arange(mac.shape[1])
    for s in range(mac.shape[0]):
        if dominant[s, 0] >= 0:
            order[s] = dominant[s][rows]
        else:
            import scipy.optimize  # deferred: costs ~0.5 s of import in every mobility job

            _, order[s] = scipy.optimize.linear_sum_assignment(-mac[s][rows])
        rows = order[s]
    return order


def _tracking_grid(omega: np.ndarray, max_step: float) -> tuple[np.ndarray, np.ndarray]:
    """Increasing grid from 0 through every requested Ω with steps ≤ max_step; indices of Ω."""
    targets = np.unique(np.concatenate([[0.0], np.abs(omega)]))
    pieces = [np.zeros(1)]
    for lo, hi in zip(targets[:-1], targets[1:], strict=True):
        count = max(int(np.ceil((hi - lo) / max_step)), 1)
        pieces.append(np.linspace(lo, hi, count + 1)[1:])
    grid = np.concatenate(pieces)
    return grid, np.searchsorted(grid, np.abs(omega))


def harmonic_branches(modes: xr.Dataset, n_abs: int, omega, frame, effects,
                      max_step: float) -> dict:
    """Tracked free-response branches of harmonics +|n| and −|n| from one stacked eigensolve.

    The +|n| problem yields 2m eigenvalues; the m continuing +ω0 are the +|n| waves, the m
    continuing −ω0 are the complex conjugates of the −|n| waves (matrices of −n are conj of +n),
    so f_{−|n|} = −ω/2π of those. Returns {n: {omega (mode, speed), mac (mode, speed)}}; with a
    tuple of frames, {frame: that dict} (one eigensolve serves every frame, see
    :func:`frame_frequencies`; each frame is tracked with its own states). Only the active modes
    (:func:`active_modes`) are solved; padding modes keep ω = 2π f0 and MAC 0.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if np.any(omega < 0):
        raise ValueError("omega: angular velocities must be ≥ 0 (the sign is in the harmonic n)")
    frames = (frame,) if isinstance(frame, str) else tuple(frame)
    keep = active_modes(modes, n_abs)
    omega0 = natural_angular_frequencies(modes, n_abs).astype(complex)
    nothing = np.zeros(omega0.size)
    if keep.size == 0:
        padding = {"omega": all_modes(np.zeros((0, omega.size), complex), keep, omega0),
                   "mac": all_modes(np.zeros((0, omega.size)), keep, nothing)}
        out = {s * n_abs: padding for s in ((1, -1) if n_abs else (1,))}
        return out if isinstance(frame, str) else {name: out for name in frames}
    system = active_system(modes, n_abs, "lagrangian", effects)
    grid, index = _tracking_grid(omega, max_step)
    lag_values, q_all = lagrangian_modal_eigen(system, grid)
    size = len(system.omega0)
    by_frame = [frame_frequencies(lag_values, n_abs, grid, name) for name in frames]
    macs = modal_step_assurance(by_frame, q_all, system.omega0)
    result = {}
    for name, values, step_mac in zip(frames, by_frame, macs, strict=True):
        order = assign_branches(step_mac)[index]
        picked = np.take_along_axis(values[index], order, axis=1)               # (speed, 2m)
        q = np.take_along_axis(q_all[index], order[:, None, :], axis=2)         # (s, m, 2m)
        mac = np.abs(q) ** 2 / np.sum(np.abs(q) ** 2, axis=1, keepdims=True)
        diag = np.concatenate([mac[:, np.arange(size), np.arange(size)],
                               mac[:, np.arange(size), size + np.arange(size)]], axis=1)
        out = {n_abs: {"omega": all_modes(picked[:, :size].T, keep, omega0),
                       "mac": all_modes(diag[:, :size].T, keep, nothing)}}
        if n_abs != 0:
            out[-n_abs] = {"omega": all_modes(-np.conj(picked[:, size:].T), keep, omega0),
                           "mac": all_modes(diag[:, size:].T, keep, nothing)}
        result[name] = out
    return result[frame] if isinstance(frame, str) else result


def natural_frequencies(modes: xr.Dataset, speeds_kmh: Sequence[float] | None = None,
                        omega: Sequence[float] | None = None, frame: str = "lagrangian",
                        effects: Iterable[str] = ("gyroscopic", "centrifugal"),
                        harmonics: Sequence[int] | None = None,
                        max_step: float = 2 * np.pi) -> xr.Dataset:
    """Natural frequencies of the rotating wheel versus speed (paper eq. 26, §4).

    Parameters: ``speeds_kmh`` (train speeds; Ω = V/r0 with r0 = ``modes.attrs['r0']``) or
    ``omega`` (rad/s); ``frame`` 'lagrangian' (rotating) or 'eulerian' (inertial); ``effects``
    any subset of ``EFFECTS``; ``harmonics`` signed n (default all ±n stored); ``max_step`` the
    largest Ω step (rad/s) of the internal grid along which branches are tracked.

    Returns a Dataset with ``f`` (n, mode, speed_kmh) in Hz: each frequency continues the
    non-rotating mode ``mode`` of harmonic n (tracked by eigenvector correlation from Ω = 0), so
    f may pass through zero and become negative above a critical speed in the inertial frame.
    """
    effects = check_effects(effects)
    check_frame(frame)
    if (speeds_kmh is None) == (omega is None):
        raise ValueError("natural_frequencies: give exactly one of speeds_kmh and omega")
    r0 = float(modes.attrs["r0"])
    omega = (angular_speed(speeds_kmh, r0) if omega is None
             else np.atleast_1d(np.asarray(omega, dtype=float)))
    stored = [int(v) for v in modes["n"].values]
    if harmonics is None:
        harmonics = sorted({s * v for v in stored for s in (1, -1)})
    harmonics = [int(v) for v in harmonics]
    return _frequency_datasets(modes, omega, (frame,), effects, harmonics, max_step)[frame]


def _frequency_datasets(modes: xr.Dataset, omega: np.ndarray, frames: Sequence[str],
                        effects: frozenset[str], harmonics: list[int],
                        max_step: float) -> dict[str, xr.Dataset]:
    """natural_frequencies for several frames from one eigensolve per |n|: {frame: Dataset}."""
    per_frame: dict[str, dict[int, dict[str, np.ndarray]]] = {f: {} for f in frames}
    for n_abs in sorted({abs(v) for v in harmonics}):
        for name, part in harmonic_branches(modes, n_abs, omega, tuple(frames), effects,
                                            max_step).items():
            per_frame[name].update(part)
    return {frame: _frequency_dataset(modes, omega, frame, effects, harmonics, branches)
            for frame, branches in per_frame.items()}


def _frequency_dataset(modes, omega, frame, effects, harmonics, branches) -> xr.Dataset:
    r0 = float(modes.attrs["r0"])
    w = np.stack([branches[n]["omega"] for n in harmonics])
    mac = np.stack([branches[n]["mac"] for n in harmonics])
    coords = {"n": harmonics, "mode": modes["mode"].values,
              "speed_kmh": train_speed_kmh(omega, r0)}
    ds = xr.Dataset(coords=coords)
    ds["omega"] = ("speed_kmh", omega, {"units": "rad s-1",
                                        "long_name": "wheel angular velocity Omega = V/r0"})
    ds["f"] = (("n", "mode", "speed_kmh"), w.real / (2 * np.pi),
               {"units": "Hz", "long_name": f"natural frequency ({frame} frame)"})
    ds["growth_rate"] = (("n", "mode", "speed_kmh"), -w.imag,
                         {"units": "s-1", "long_name": "modal growth rate Re(lambda) "
                          "(0 for a stable undamped system)"})
    ds["mac_to_nonrotating"] = (("n", "mode", "speed_kmh"), mac,
                                {"units": "1", "long_name": "modal assurance criterion of the "
                                 "modal amplitudes with the non-rotating mode"})
    absn = np.abs(np.asarray(harmonics))
    ds["f0"] = (("n", "mode"), modes["f0"].sel(n=xr.DataArray(absn, dims="n")).values,
                {"units": "Hz", "long_name": "non-rotating natural frequency"})
    for name in ("label", "nodal_circles", "below_fmax"):
        if name in modes:
            values = modes[name].sel(n=xr.DataArray(absn, dims="n")).values
            ds[name] = (("n", "mode"), values,
                        {"units": "1", "long_name": modes[name].attrs.get("long_name", name)})
    ds.attrs.update(frame=frame, effects=",".join(sorted(effects)), r0=r0)
    return ds


# --------------------------------------------------------------------------------------------
# Critical speed
# --------------------------------------------------------------------------------------------
def critical_angular_speeds(system: ModalSystem) -> tuple[np.ndarray, np.ndarray]:
    """All Ω > 0 at which the undamped Eulerian system of harmonic n has a zero frequency.

    At ω = 0 the Eulerian equation of motion (eq. 24 with eq. 21) reduces to
    (K̃_n + Ω² K̃_g − Ω² B̃_n) q = 0, the generalized eigenproblem K̃_n q = Ω² (B̃_n − K̃_g) q
    in Ω² (real symmetric matrices in the tilde form). Solved by QZ on the pencil scaled by
    S = diag(max(ω0, 2π·1 Hz)) (rigid-body modes make K̃_n nearly singular). Returns the real
    positive roots Ω (sorted) and their null vectors q (mode, root).
    """
    if system.frame != "eulerian":
        raise ValueError("critical_angular_speeds: needs the eulerian modal system")
    scale = state_scale(system.omega0)
    outer = scale[:, None] * scale[None, :]
    stiffness = system.stiffness / outer
    load = (system.centrifugal - system.geometric_stiffness) / outer
    import scipy.linalg  # deferred (import cost in the mobility jobs)

    alpha_beta, vectors = scipy.linalg.eig(stiffness, load, homogeneous_eigvals=True)
    alpha, beta = alpha_beta
    with np.errstate(divide="ignore", invalid="ignore"):
        omega_sq = alpha / beta
    keep = (np.isfinite(omega_sq) & (omega_sq.real > 0)
            & (np.abs(omega_sq.imag) <= 1e-9 * np.abs(omega_sq)))
    roots = np.sqrt(omega_sq[keep].real)
    order = np.argsort(roots)
    return roots[order], (vectors[:, keep] / scale[:, None])[:, order]


def critical_speeds(modes: xr.Dataset, effects: Iterable[str] = ("gyroscopic", "centrifugal"),
                    harmonics: Sequence[int] | None = None, max_speed_kmh: float = 4000.0,
                    step_kmh: float = 10.0, rigid_below_hz: float = 1.0) -> xr.Dataset:
    """Train speeds at which backward waves (n > 0) reach zero frequency in the inertial frame.

    The candidate speeds are found directly, all at once, as the roots of the ω = 0 eigenproblem
    (:func:`critical_angular_speeds`). Each is assigned to the elastic mode (f0 ≥
    ``rigid_below_hz``) whose Eulerian branch (eq. 21, tracked by eigenvector correlation from
    Ω = 0 on a grid of ``step_kmh``) first changes sign in the grid interval that holds the root;
    if the interval holds several roots, the one whose null vector correlates best with the
    branch's modal vector at the interval ends. The grid ends at the largest root below
    ``max_speed_kmh`` (no branch can cross zero elsewhere). Above the critical speed the wave
    runs forward in the inertial frame (paper §4.1.3). Where no crossing occurs up to
    ``max_speed_kmh`` (and for rigid-body modes) ``critical_speed_found`` is 0 and
    ``critical_speed_kmh`` holds ``max_speed_kmh`` (a lower bound), never NaN.
    """
    effects = check_effects(effects)
    r0 = float(modes.attrs["r0"])
    stored = [int(v) for v in modes["n"].values if v > 0]
    harmonics = [int(v) for v in (harmonics or stored)]
    if any(v <= 0 for v in harmonics):
        raise ValueError("critical_speeds: harmonics must be > 0 (backward waves)")
    full_grid = angular_speed(np.arange(0.0, max_speed_kmh + step_kmh / 2, step_kmh), r0)
    max_omega = float(angular_speed(max_speed_kmh, r0))
    result = np.full((len(harmonics), modes.sizes["mode"]), np.nan)
    for i, n in enumerate(harmonics):
        keep = active_modes(modes, n)
        if keep.size == 0:
            continue
        system = active_system(modes, n, "eulerian", effects)
        roots, null = critical_angular_speeds(system)
        roots_in, null = roots[roots <= max_omega], null[:, roots <= max_omega]
        if roots_in.size == 0:
            continue
        grid = full_grid[:min(int(np.searchsorted(full_grid, roots_in[-1])) + 1, full_grid.size)]
        size = len(system.omega0)
        lagrangian = active_system(modes, n, "lagrangian", effects)
        values, q_all = lagrangian_modal_eigen(lagrangian, grid)
        values = frame_frequencies(values, n, grid, "eulerian")
        step_mac, = modal_step_assurance([values], q_all, system.omega0)
        order = assign_branches(step_mac)[:, :size]
        freq = np.take_along_axis(values, order, axis=1).real                 # (grid, mode)
        for k in range(size):
            if system.omega0[k] < 2 * np.pi * rigid_below_hz:
                continue
            below = np.flatnonzero(freq[:, k] <= 0)
            if below.size == 0:
                continue
            j = below[0]
            lo, hi = grid[j - 1], grid[j]
            inside = np.flatnonzero((roots_in >= lo * (1 - 1e-9)) & (roots_in <= hi * (1 + 1e-9)))
            if inside.size:
                ends = np.stack([q_all[j - 1][:, order[j - 1, k]], q_all[j][:, order[j, k]]],
                                axis=1)
                score = modal_assurance(ends, null[:, inside]).sum(axis=0)
                root = roots_in[inside[np.argmax(score)]]
            else:   # no root in the interval (tracking swapped branches): interpolate
                f_lo, f_hi = freq[j - 1, k], freq[j, k]
                root = lo + (hi - lo) * f_lo / (f_lo - f_hi)
            result[i, keep[k]] = train_speed_kmh(root, r0)
    ds = xr.Dataset(coords={"n": harmonics, "mode": modes["mode"].values})
    found = np.isfinite(result)
    ds["critical_speed_kmh"] = (("n", "mode"), np.where(found, result, max_speed_kmh), {
        "units": "km h-1", "long_name": "train speed at which the backward wave's inertial-frame "
        "frequency reaches zero (where critical_speed_found = 0: none up to this search limit)"})
    ds["critical_speed_found"] = (("n", "mode"), found.astype(np.int8), {
        "units": "1", "long_name": "1 if a critical speed was found below the search limit, 0 "
        "if none (or a rigid-body mode)"})
    ds["f0"] = (("n", "mode"), modes["f0"].sel(n=harmonics).values,
                {"units": "Hz", "long_name": "non-rotating natural frequency"})
    ds.attrs.update(effects=",".join(sorted(effects)), max_speed_kmh=max_speed_kmh,
                    step_kmh=step_kmh)
    return ds




# --------------------------------------------------------------------------------------------
# Campbell stage
# --------------------------------------------------------------------------------------------
def campbell(modes: xr.Dataset, speeds_kmh: Sequence[float],
             cases: Mapping[str, Sequence[str]] | None = None,
             frames: Sequence[str] = FRAMES,
             critical_case: str = "gyroscopic_centrifugal",
             critical_max_speed_kmh: float = 4000.0,
             critical_step_kmh: float = 10.0) -> xr.Dataset:
    """Natural frequencies (case, frame, n, mode, speed_kmh) for effect ``cases`` (default
    ``CASES``: those of the paper's Figs 2–4) and the critical speeds of ``critical_case``."""
    cases = dict(CASES if cases is None else cases)
    if critical_case not in cases:
        raise ValueError(f"campbell: critical_case '{critical_case}' is not one of the cases "
                         f"{', '.join(cases)}")
    omega = angular_speed(speeds_kmh, float(modes.attrs["r0"]))
    harmonics = sorted({s * int(v) for v in modes["n"].values for s in (1, -1)})
    for frame in frames:
        check_frame(frame)
    parts = []
    for effects in cases.values():
        by_frame = _frequency_datasets(modes, omega, tuple(frames), check_effects(effects),
                                       harmonics, 2 * np.pi)
        parts.append([by_frame[frame] for frame in frames])
    first = parts[0][0]
    ds = xr.Dataset(coords={"case": list(cases), "frame": list(frames), "n": first["n"].values,
                            "mode": first["mode"].values,
                            "speed_kmh": first["speed_kmh"].values})
    dims = ("case", "frame", "n", "mode", "speed_kmh")
    for name in ("f", "growth_rate", "mac_to_nonrotating"):
        attrs = dict(first[name].attrs)
        if name == "f":
            attrs["long_name"] = "natural frequency in the given frame"
        ds[name] = (dims, np.array([[p[name].values for p in row] for row in parts]), attrs)
    ds["omega"] = first["omega"]
    for name in ("f0", "label", "nodal_circles", "below_fmax"):
        if name in first:
            ds[name] = first[name]
    ds["case_effects"] = ("case", [",".join(cases[c]) or "none" for c in cases],
                          {"units": "1", "long_name": "rotation effects of the case"})
    crit = critical_speeds(modes, effects=cases[critical_case],
                           max_speed_kmh=critical_max_speed_kmh, step_kmh=critical_step_kmh)
    ds = ds.assign_coords(n_backward=crit["n"].values)
    for name in ("critical_speed_kmh", "critical_speed_found"):
        ds[name] = (("n_backward", "mode"), crit[name].values, crit[name].attrs)
    ds.attrs.update(r0=float(modes.attrs["r0"]), critical_case=critical_case,
                    critical_max_speed_kmh=critical_max_speed_kmh,
                    critical_step_kmh=critical_step_kmh)
    return ds


def critical_speed_summary(campbell_ds: xr.Dataset) -> dict:
    """Lowest critical speed of a campbell Dataset with its n, mode, f0 and label (NaN speed
    and n = −1 if no mode has one below the search limit)."""
    found = campbell_ds["critical_speed_found"].values.astype(bool)
    crit = np.where(found, campbell_ds["critical_speed_kmh"].values, np.inf)
    row = {"case": campbell_ds.attrs.get("critical_case", ""),
           "critical_speed_kmh": np.nan, "n": -1, "mode": -1, "f0_hz": np.nan, "label": ""}
    if not found.any():
        return row
    i, k = np.unravel_index(np.argmin(crit), crit.shape)
    n = int(campbell_ds["n_backward"][i])
    row.update(critical_speed_kmh=float(crit[i, k]), n=n, mode=int(campbell_ds["mode"][k]),
               f0_hz=float(campbell_ds["f0"].sel(n=n).values[k]))
    if "label" in campbell_ds:
        row["label"] = str(campbell_ds["label"].sel(n=n).values[k])
    return row


def shift_summary(campbell_ds: xr.Dataset, speed_kmh: float = 500.0,
                  harmonics: Sequence[int] = (1, 2, 3, 4, 5), fmax_hz: float = 6000.0,
                  rigid_below_hz: float = 1.0) -> dict:
    """Measured frequency shifts of the paper's §4 at one speed (Lagrangian frame), over the
    elastic modes (rigid_below_hz ≤ f0 < fmax_hz).

    - ``split``: per label and |n|, the largest half split (f_{+n} − f_{−n})/2 of the modes
      below fmax (case gyroscopic_centrifugal) relative to Ω/2π, with its sign (> 0: backward
      wave higher, as radial modes);
    - ``spin_softening_hz``: largest |f − f0| of case centrifugal;
    - ``stress_stiffening_hz``: largest f − f0 of case centrifugal_stress_stiffening (Fig. 3);
    - the same with suffix ``_figure`` over the harmonics of the paper's figures only.
    """
    lag = campbell_ds.sel(frame="lagrangian").sel(speed_kmh=speed_kmh, method="nearest")
    rot_hz = float(lag["omega"]) / (2 * np.pi)
    out = {"speed_kmh": float(lag["speed_kmh"]), "rotation_hz": rot_hz, "split": {}}
    gc = lag["f"].sel(case="gyroscopic_centrifugal")
    for n in harmonics:
        f0 = campbell_ds["f0"].sel(n=n).values
        labels = campbell_ds["label"].sel(n=n).values.astype(str)
        half = (gc.sel(n=n).values - gc.sel(n=-n).values) / 2 / rot_hz
        for label in np.unique(labels):
            sel = (labels == label) & (f0 < fmax_hz) & (f0 >= rigid_below_hz)
            if sel.any():
                k = np.flatnonzero(sel)[np.argmax(np.abs(half[sel]))]
                out["split"][(label, n)] = (float(half[k]), float(f0[k]))
    below = (campbell_ds["f0"] < fmax_hz) & (campbell_ds["f0"] >= rigid_below_hz)
    in_figure = np.isin(np.abs(campbell_ds["n"]), list(harmonics))
    for key, case in (("spin_softening_hz", "centrifugal"),
                      ("stress_stiffening_hz", "centrifugal_stress_stiffening")):
        shift = (lag["f"].sel(case=case) - campbell_ds["f0"]).where(below)
        for suffix, values in (("", shift.values), ("_figure", shift.values[in_figure])):
            out[key + suffix] = (float(np.nanmax(np.abs(values))) if key == "spin_softening_hz"
                                 else float(np.nanmax(values)))
    return out
