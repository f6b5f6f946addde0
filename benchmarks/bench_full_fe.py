"""Benchmark: contact receptance of one harmonic, pole–residue modal model vs a sparse LU solve of
the unreduced FE system at 1000 frequencies (straight_web at 1 cm, n = 2, Eulerian, 350 km/h).

FE: (−ω²M + iω·2ΩG_n + K(n)(1 + iη) − Ω²B_n) u = f per frequency (physical complex form, eq. 21
frame terms, constraint basis T), one sparse LU (SuperLU) per frequency; hysteretic damping
η = 2ξ_n equals the modal viscous damping 2ξω0 of eq. (25) at each resonance.
Modal: the same harmonic from `modes.modal_basis` (every mode below 15 kHz), evaluated as
(1) pole–residue (`mobility.wheel_mobility` + `sample`, the study's viscous eq. 25 damping) and
(2) the modal equations with the FE's hysteretic damping solved per frequency, which isolates
the modal truncation error from the damping-model difference.
Prints times, the speed-up ratio and the differences (no asserts).
Run: PYTHONPATH=src python benchmarks/bench_full_fe.py
"""

import os
import sys
import time
from pathlib import Path

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402

from rollnoise import fe, mobility, modes, rotation  # noqa: E402
from rollnoise.geometry import load_profile  # noqa: E402
from rollnoise.mesh import build_mesh  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
N, SPEED_KMH, XI = 2, 350.0, 1e-4
DAMPING = {"n0": XI, "n1": XI, "n_ge2": XI}
FREQ = np.linspace(10.0, 10000.0, 1000)


def fe_receptance(mats, contact: int, omega: float, w: np.ndarray) -> np.ndarray:
    """Radial contact receptance of harmonic N from the full FE system, one LU per frequency."""
    T = fe.constraint_basis(mats, N, "physical")

    def reduced(A):
        return (T.conj().T @ A @ T).tocsc()

    M = reduced(fe.mass(mats))
    G = fe.gyroscopic(mats)
    Gn = reduced(G + 1j * N * fe.mass(mats))                                  # eq. (21)
    Bn = reduced(fe.centrifugal(mats) - 2j * N * G - (1j * N) ** 2 * fe.mass(mats))
    K = reduced(fe.stiffness(mats, N, form="physical", constrained=False))
    a0 = (K * (1 + 2j * XI) - omega**2 * Bn).tocsc()
    a1 = (2j * omega * Gn).tocsc()
    e = np.zeros(3 * int(mats.sizes["node"]))
    e[3 * contact] = 1.0
    force = T.conj().T @ e
    pick = T[3 * contact].toarray().ravel()
    out = np.empty(w.size, complex)
    for i, wi in enumerate(w):
        D = (a0 + wi * a1 - wi**2 * M).tocsc()
        lu = spla.splu(D, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.1,
                       options={"SymmetricMode": True})       # structurally symmetric
        out[i] = pick @ lu.solve(force.astype(complex))
    return out


def modal_hysteretic(basis, omega: float, w: np.ndarray) -> np.ndarray:
    """The modal equations (eq. 24, Eulerian) with the FE's hysteretic damping, per frequency."""
    system = rotation.modal_system(basis, N, "eulerian", ("gyroscopic", "centrifugal"))
    k = system.stiffness_matrix(omega)[0] + 2j * XI * system.stiffness
    c = system.velocity_matrix(omega)[0]
    dyn = -(w**2)[:, None, None] * system.mass + 1j * w[:, None, None] * c + k
    phi = mobility.contact_shape(basis, N)[:, 0]
    rhs = np.broadcast_to(np.conj(phi)[:, None], (w.size, phi.size, 1))
    return np.linalg.solve(dyn, rhs)[..., 0] @ phi


def main():
    mesh = build_mesh(load_profile(ROOT / "config" / "wheels" / "straight_web.yaml"), 0.01)
    mats = fe.assemble(mesh, fe.Material(2.1e11, 0.3, 7850.0), stress_stiffening=False)
    basis = modes.modal_basis(mesh, mats, harmonics=[N], fmax=15000.0)
    omega = float(rotation.angular_speed(SPEED_KMH, float(mesh.attrs["r0"])))
    w = 2 * np.pi * FREQ
    contact = int(mesh.attrs["contact_node"])

    t = time.perf_counter()
    mob = mobility.wheel_mobility(basis, SPEED_KMH, models=["eulerian"], damping=DAMPING,
                                  harmonics=[N])
    alpha_modal = (mobility.sample(mob, FREQ, per_harmonic=True).values[0, 0, :, 0, 0]
                   / (1j * w))
    t_modal = time.perf_counter() - t
    t = time.perf_counter()
    alpha_fe = fe_receptance(mats, contact, omega, w)
    t_fe = time.perf_counter() - t
    alpha_hyst = modal_hysteretic(basis, omega, w)

    # residual compliance of the truncated modes: static (ω = 0) FE minus static modal
    residual = (fe_receptance(mats, contact, omega, np.zeros(1))
                - modal_hysteretic(basis, omega, np.zeros(1)))[0]

    def rel(a, b):
        return np.abs(a - b) / np.abs(b)

    scale = np.abs(alpha_fe)
    print(f"straight_web n = {N}, {SPEED_KMH:g} km/h (Eulerian), {mats.attrs['n_dof']} dofs, "
          f"{basis.sizes['mode']} modes below 15 kHz, {FREQ.size} frequencies 10 Hz-10 kHz")
    print(f"pole-residue (build + sample) {t_modal * 1e3:.1f} ms | sparse LU of the full FE "
          f"system {t_fe:.1f} s ({t_fe / FREQ.size * 1e3:.1f} ms per frequency)")
    print(f"speed-up pole-residue vs full FE: {t_fe / t_modal:.0f}")
    truncation = rel(alpha_hyst, alpha_fe)
    print(f"modal truncation (same hysteretic damping) vs full FE: |diff|/|FE| median "
          f"{np.median(truncation):.2e}, max {truncation.max():.2e}; |diff| <= "
          f"{np.abs(alpha_hyst - alpha_fe).max():.2e} m/N = "
          f"{np.abs(alpha_hyst - alpha_fe).max() / scale.max():.2e} of max |FE|")
    print(f"  residual compliance of the modes above 15 kHz (static FE - static modal): "
          f"{residual.real:.3e} m/N ({residual.real / abs(alpha_fe[0]):.1%} of the 10 Hz "
          f"receptance)")
    corrected = rel(alpha_hyst + residual, alpha_fe)
    print(f"  modal + that constant vs full FE: median {np.median(corrected):.2e}, "
          f"max {corrected.max():.2e}")
    damping = rel(alpha_modal, alpha_hyst)
    print(f"viscous eq. (25) vs hysteretic damping, same modes: median {np.median(damping):.2e}, "
          f"max {damping.max():.2e}")
    total = np.abs(alpha_modal - alpha_fe)
    print(f"study modal model vs full FE: |diff| median {np.median(total / scale):.2e} of |FE|, "
          f"max {total.max() / scale.max():.2e} of max |FE|")
    return 0


if __name__ == "__main__":
    sys.exit(main())
