"""Analytic validation of the FE model and modal basis.

The cross-sections are meshed "as a polygon" with ``rollnoise.mesh`` when the mesh module is
available, otherwise with the structured quad8 mesher of ``tests/structured_mesh.py``.
"""

import numpy as np
import pytest
from scipy import optimize, special

from rollnoise import fe, modes
from structured_mesh import rectangle_mesh

E, NU, RHO = 2.1e11, 0.3, 7850.0
STEEL = fe.Material(E, NU, RHO)


def polygon_mesh(r0, r1, z0, z1, size, clamped_inner=False, name="polygon"):
    """Rectangle in (r, z) as a tagged polygon through rollnoise.mesh, or the structured mesher."""
    try:
        from rollnoise.geometry import Profile
        from rollnoise.mesh import build_mesh
    except ImportError:
        nr = max(1, round((r1 - r0) / size))
        nz = max(1, round((z1 - z0) / size))
        return rectangle_mesh(r0, r1, z0, z1, nr, nz, clamped=(3,) if clamped_inner else (),
                              name=name)
    points = [(r0, z0), (r1, z0), (r1, z1), (r0, z1)]
    profile = Profile.from_polygon(points, clamped_edges=(3,) if clamped_inner else (),
                                   contact_point=(r1, 0.5 * (z0 + z1)), name=name,
                                   edge_tags=("web_face", "tread", "web_face", "bore"),
                                   web_centre_point=(0.5 * (r0 + r1), z1))
    return build_mesh(profile, max_size=size)


# ---- Kirchhoff annular plate, clamped inside, free outside --------------------------------------
A_OUT, B_IN, H = 0.4, 0.1, 0.005


def _plate_determinant(k, n):
    """Clamped (r = b: w = w' = 0) / free (r = a: M_r = V_r = 0) frequency determinant."""
    cols = []
    for deriv, s in ((special.jvp, -1), (special.yvp, -1), (special.ivp, 1), (special.kvp, 1)):
        def F(x, d=0, deriv=deriv):
            return deriv(n, x, d)
        xb, xa, a = k * B_IN, k * A_OUT, A_OUT
        cols.append([
            F(xb), k * F(xb, 1),
            k**2 * F(xa, 2) + NU * (k * F(xa, 1) / a - n**2 * F(xa) / a**2),
            s * k**3 * F(xa, 1) - (1 - NU) * n**2 / a**2 * (k * F(xa, 1) - F(xa) / a)])
    return np.linalg.det(np.array(cols).T)


def plate_frequencies(n, count=2):
    """Exact Kirchhoff frequencies (Hz): w = A J_n + B Y_n + C I_n + D K_n (kr), k⁴ = ρhω²/D."""
    ks = np.linspace(0.5, 40.0, 4000) / A_OUT
    det = np.array([_plate_determinant(k, n) for k in ks])
    roots = [optimize.brentq(_plate_determinant, ks[i], ks[i + 1], args=(n,))
             for i in np.flatnonzero(np.sign(det[:-1]) != np.sign(det[1:]))]
    rigidity = E * H**3 / (12 * (1 - NU**2))
    return np.array(roots[:count]) ** 2 * np.sqrt(rigidity / (RHO * H)) / (2 * np.pi)


@pytest.fixture(scope="module")
def plate_modes():
    mesh = polygon_mesh(B_IN, A_OUT, 0.0, H, 0.005, clamped_inner=True, name="annular_plate")
    mats = fe.assemble(mesh, STEEL, stress_stiffening=False)
    return modes.modal_basis(mesh, mats, harmonics=range(5), fmax=1500.0)


@pytest.mark.parametrize("n", range(5))
def test_annular_plate_first_two_modes(plate_modes, n):
    md = plate_modes.sel(n=n)
    axial = md["label"].values == "axial"
    f_fe = md["f0"].values[axial][:2]
    f_ref = plate_frequencies(n)
    np.testing.assert_allclose(f_fe, f_ref, rtol=0.015)
    # first two bending modes: 0 and 1 nodal circles
    assert list(md["nodal_circles"].values[axial][:2]) == [0, 1]


# ---- thin free ring, in-plane flexure ----------------------------------------------------------
def test_free_ring_in_plane_flexure():
    R, t = 0.5, 0.01
    mesh = polygon_mesh(R - t / 2, R + t / 2, -t / 2, t / 2, t / 4, name="ring")
    mats = fe.assemble(mesh, STEEL, stress_stiffening=False)
    md = modes.modal_basis(mesh, mats, harmonics=range(2, 7), fmax=500.0)
    area, inertia = t * t, t**4 / 12
    for n in range(2, 7):
        sel = md.sel(n=n)
        in_plane = sel["label"].values != "axial"
        f_fe = sel["f0"].values[in_plane][0]
        f_ref = np.sqrt(E * inertia * n**2 * (n**2 - 1) ** 2
                        / (RHO * area * R**4 * (n**2 + 1))) / (2 * np.pi)
        assert f_fe == pytest.approx(f_ref, rel=0.015), n


# ---- centrifugal stress of a thin rotating annulus ------------------------------------
def test_rotating_annulus_plane_stress():
    a, b, h = 0.1, 0.4, 0.004
    mesh = polygon_mesh(a, b, -h / 2, h / 2, 0.004, name="thin_disc")
    mats = fe.assemble(mesh, STEEL, stress_stiffening=False)
    assert not mats["clamped"].values.any()
    u0 = fe.centrifugal_displacement(mats)
    sigma = fe.prestress(mesh, STEEL, u0)
    r = sigma["r"].values.ravel()
    c = (3 + NU) / 8 * RHO  # Ω = 1 rad/s (Timoshenko & Goodier, rotating annular disc)
    ref_r = c * (a**2 + b**2 - a**2 * b**2 / r**2 - r**2)
    ref_t = c * (a**2 + b**2 + a**2 * b**2 / r**2 - (1 + 3 * NU) / (3 + NU) * r**2)
    middle = (r > a + 0.1 * (b - a)) & (r < b - 0.1 * (b - a))
    fe_r = sigma.sel(stress="sigma_r").values.ravel()
    fe_t = sigma.sel(stress="sigma_theta").values.ravel()
    np.testing.assert_allclose(fe_t[middle], ref_t[middle], rtol=0.02)
    np.testing.assert_allclose(fe_r[middle], ref_r[middle], rtol=0.02)
    # plane stress: sigma_z and tau_rz negligible against the hoop stress
    peak = np.abs(ref_t).max()
    for name in ("sigma_z", "tau_rz", "tau_rtheta", "tau_thetaz"):
        assert np.abs(sigma.sel(stress=name).values).max() < 0.02 * peak


def test_geometric_stiffness_properties():
    """K_g(n) Hermitian, real symmetric in tilde form; a rigid translation (n = 1) has no
    geometric strain energy (the displacement gradient of a translation is zero)."""
    mesh = polygon_mesh(0.1, 0.3, -0.01, 0.01, 0.01, name="disc")
    mats = fe.assemble(mesh, STEEL)
    for n in (0, 1, 2, 5):
        Kg = fe.geometric_stiffness(mats, n=n)
        scale = np.abs(Kg).max()
        assert scale > 0
        assert np.abs(Kg - Kg.conj().T).max() <= 1e-13 * scale
        Kt = fe.geometric_stiffness(mats, n=n, form="tilde")
        assert np.abs(Kt - Kt.T).max() <= 1e-13 * scale
    u = np.zeros(mats.attrs["n_dof"], complex)
    u[0::3], u[1::3] = 1.0, 1j  # n = +1 translation: u_theta = i u_r
    Kg1 = fe.geometric_stiffness(mats, n=1)
    assert np.abs(Kg1 @ u).max() <= 1e-10 * np.abs(Kg1).max()
    assert np.abs(fe.geometric_stiffness(mats, n=-1) @ u.conj()).max() <= 1e-10 * np.abs(Kg1).max()
