"""A synthetic ``modes.nc``: a thin ring on an elastic foundation, three DOFs per harmonic.

Used to test the rotation and mobility code before (and independently of) the FE modal basis.
Per harmonic n the ring has radial w, circumferential v and axial c displacement amplitudes
(u ∝ e^{inθ}); energies per unit angle of a thin ring of radius R (Love):
membrane strain ε = (v' + w)/R, in-plane bending κ = (v' − w'')/R², out-of-plane bending c''/R²,
foundation springs k_r, k_t, k_z per unit length, hoop pre-tension T = ρA R² Ω² of a free ring
(geometric stiffness T ∫ ψ² ds with ψ = (w' − v)/R and c'/R).

``physical_matrices`` gives the complex physical matrices of harmonic n (∂/∂θ → in);
``ring_modes`` builds the Dataset of docs/architecture.md from the real tilde form
(u_θ = i ũ_θ), exactly as the FE stage does: mass-normalised real modes, modal G̃, B̃, K̃_g.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import xarray as xr

STEEL = {"E": 2.1e11, "rho": 7850.0}


def ring_parameters(radius=0.5, width=0.05, height=0.05, foundation=7e7, extension_factor=1.0,
                    coupling=0.0):
    """Section properties of a rectangular ring (height radial, width axial) and springs;
    ``coupling`` × foundation is a radial–axial foundation coupling (couples w and c)."""
    area = width * height
    return {
        "R": radius,
        "rhoA": STEEL["rho"] * area,
        "EA": STEEL["E"] * area * extension_factor,
        "EI": STEEL["E"] * width * height**3 / 12,      # in-plane bending
        "EIz": STEEL["E"] * height * width**3 / 12,     # out-of-plane bending
        "k_r": foundation, "k_t": foundation, "k_z": foundation, "k_rz": coupling * foundation,
    }


def physical_matrices(p: dict, n: int) -> dict:
    """Physical complex matrices of signed harmonic n, DOFs (w, v, c); factor 2πR included."""
    R, n = p["R"], int(n)
    length = 2 * np.pi * R
    membrane = np.array([1, 1j * n, 0]) / R
    bending = np.array([n**2, 1j * n, 0]) / R**2
    rotation = np.array([1j * n, -1, 0]) / R
    axial = np.array([0, 0, -(n**2)]) / R**2
    slope = np.array([0, 0, 1j * n]) / R

    def outer(b):
        return np.outer(b.conj(), b)

    K = length * (p["EA"] * outer(membrane) + p["EI"] * outer(bending)
                  + p["EIz"] * outer(axial) + np.diag([p["k_r"], p["k_t"], p["k_z"]])
                  + p["k_rz"] * (np.eye(3)[[0, 2]][::-1].T @ np.eye(3)[[0, 2]]))
    M = length * p["rhoA"] * np.eye(3)
    J = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    G = length * p["rhoA"] * J
    B = length * p["rhoA"] * np.diag([1.0, 1.0, 0.0])
    tension = p["rhoA"] * R**2          # hoop force for Ω = 1 rad/s
    Kg = length * tension * (outer(rotation) + outer(slope))
    return {"M": M, "K": K.astype(complex), "G": G, "B": B, "Kg": Kg.astype(complex)}


def ring_modes(p: dict | None = None, n_max: int = 6) -> xr.Dataset:
    """The modes Dataset of the ring for n = 0..n_max (3 modes per n)."""
    p = p or ring_parameters()
    S = np.diag([1.0, 1j, 1.0])
    f0, gyro, cent, geom, contact, labels, fractions = [], [], [], [], [], [], []
    for n in range(n_max + 1):
        mats = physical_matrices(p, n)
        tilde = {k: S.conj().T @ v @ S for k, v in mats.items()}
        K, M = tilde["K"], tilde["M"]
        assert np.allclose(K.imag, 0) and np.allclose(K, K.T)
        w2, phi_t = scipy.linalg.eigh(K.real, M.real)
        phi_t = phi_t * np.sign(phi_t[np.argmax(np.abs(phi_t), axis=0), np.arange(3)])
        f0.append(np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi))
        phi = S @ phi_t                                   # physical, complex
        gyro.append(phi.conj().T @ mats["G"] @ phi)
        cent.append(phi.conj().T @ mats["B"] @ phi)
        geom.append(phi.conj().T @ mats["Kg"] @ phi)
        contact.append(np.stack([phi[0], phi[2]], axis=1))  # radial, axial
        frac = np.abs(phi) ** 2 / np.sum(np.abs(phi) ** 2, axis=0)
        fractions.append(frac.T)
        labels.append(np.array(["radial", "circumferential", "axial"])[np.argmax(frac, axis=0)])
    coords = {"n": np.arange(n_max + 1), "mode": np.arange(3), "mode2": np.arange(3),
              "direction": ["radial", "axial"],
              "component": ["radial", "circumferential", "axial"]}
    ds = xr.Dataset(coords=coords)

    def put(name, dims, data, units, long_name):
        ds[name] = (dims, np.asarray(data), {"units": units, "long_name": long_name})

    put("f0", ("n", "mode"), f0, "Hz", "non-rotating natural frequency")
    put("below_fmax", ("n", "mode"), np.ones((n_max + 1, 3), dtype=np.int8), "1", "below fmax")
    put("gyroscopic", ("n", "mode", "mode2"), gyro, "kg", "modal gyroscopic matrix")
    put("centrifugal", ("n", "mode", "mode2"), cent, "kg", "modal centrifugal matrix")
    put("geometric_stiffness", ("n", "mode", "mode2"), geom, "kg",
        "modal geometric stiffness for Omega = 1 rad/s")
    put("contact_shape", ("n", "mode", "direction"), contact, "kg-1/2", "mode shape at contact")
    put("kinetic_fraction", ("n", "mode", "component"), fractions, "1", "kinetic fraction")
    put("label", ("n", "mode"), np.array(labels), "1", "dominant direction")
    ds.attrs["r0"] = p["R"]
    return ds
