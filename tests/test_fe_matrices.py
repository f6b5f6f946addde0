"""FE matrices: mass, symmetry/definiteness, tilde form, axis conditions, rigid-body modes, and
an independent Cartesian strain-energy check of K(n) and K_g(n)."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from rollnoise import fe
from structured_mesh import rectangle_mesh

STEEL = fe.Material(2.1e11, 0.3, 7850.0)


@pytest.fixture(scope="module")
def annulus():
    mesh = rectangle_mesh(0.2, 0.35, -0.04, 0.03, 6, 3, clamped=(3,))
    return mesh, fe.assemble(mesh, STEEL)


@pytest.fixture(scope="module")
def cylinder():
    """Free solid cylinder (nodes on the axis), as the wheelset's axle."""
    mesh = rectangle_mesh(0.0, 0.08, 0.0, 0.3, 3, 8, tags=("other", "other", "other", "axis"))
    return mesh, fe.assemble(mesh, STEEL)


def test_total_mass_equals_polygon_value(annulus, cylinder):
    for (r0, r1, z0, z1), (_, mats) in (((0.2, 0.35, -0.04, 0.03), annulus),
                                        ((0.0, 0.08, 0.0, 0.3), cylinder)):
        exact = STEEL.rho * np.pi * (r1**2 - r0**2) * (z1 - z0)
        M = fe.mass(mats)
        for comp in range(3):
            u = np.zeros(M.shape[0])
            u[comp::3] = 1.0
            assert u @ M @ u == pytest.approx(exact, rel=1e-10)


@pytest.mark.parametrize("which", ["annulus", "cylinder"])
def test_matrix_properties_random_n(which, annulus, cylinder):
    mesh, mats = {"annulus": annulus, "cylinder": cylinder}[which]
    rng = np.random.default_rng(7)
    M = fe.mass(mats).toarray()
    assert np.allclose(M, M.T, rtol=0, atol=1e-14 * abs(M).max())
    assert np.linalg.eigvalsh(M).min() > 0
    G = fe.gyroscopic(mats).toarray()
    assert np.abs(G + G.T).max() <= 1e-14 * abs(G).max()
    for n in rng.integers(-10, 11, size=4):
        K = fe.stiffness(mats, int(n), constrained=False).toarray()
        scale = abs(K).max()
        assert np.abs(K - K.conj().T).max() <= 1e-13 * scale
        lam = np.linalg.eigvalsh(K)
        assert lam.min() >= -1e-9 * lam.max()
        Kt = fe.stiffness(mats, int(n), form="tilde", constrained=False).toarray()
        S = fe.tilde_transform(K.shape[0]).toarray()
        assert np.abs(S.conj().T @ K @ S - Kt).max() <= 1e-13 * scale
        assert np.abs(Kt - Kt.T).max() <= 1e-13 * scale
        # conj(K(n)) = K(-n): the -n basis is the complex conjugate of the +n basis
        Km = fe.stiffness(mats, -int(n), constrained=False).toarray()
        assert np.abs(Km - K.conj()).max() <= 1e-13 * scale


def _zero_and_first(mats, n, k=8):
    T = fe.constraint_basis(mats, n, "tilde")
    K = T.T @ fe.stiffness(mats, n, form="tilde", constrained=False) @ T
    M = T.T @ fe.mass(mats) @ T
    lam = np.sort(spla.eigsh(K.tocsc(), k, M.tocsc(), sigma=-1.0, which="LM")[0])
    f = np.sqrt(np.abs(lam)) / (2 * np.pi)
    return f


@pytest.mark.parametrize("which", ["free_annulus", "cylinder"])
def test_free_structure_rigid_body_modes(which, cylinder):
    if which == "cylinder":
        mats = cylinder[1]
    else:
        mats = fe.assemble(rectangle_mesh(0.2, 0.35, -0.04, 0.03, 6, 3), STEEL)
    expected = {0: 2, 1: 2, 2: 0, 3: 0}
    for n, count in expected.items():
        f = _zero_and_first(mats, n)
        first_elastic = f[count]
        assert np.all(f[:count] < 1e-3 * first_elastic), (n, f[:count + 1])
        assert np.all(f[count:] > 1e-3 * first_elastic)
    # negative n (physical complex form, axis tie u_theta = -i u_r) has the same zero modes
    T = fe.constraint_basis(mats, -1, "physical")
    K = (T.conj().T @ fe.stiffness(mats, -1, constrained=False) @ T).toarray()
    M = (T.conj().T @ fe.mass(mats) @ T).toarray()
    import scipy.linalg as sla
    f = np.sqrt(np.abs(sla.eigh(K, M, eigvals_only=True)[:3])) / (2 * np.pi)
    assert np.all(f[:2] < 1e-3 * f[2])


def test_axis_tie_sign_matters(cylinder):
    """A wrong sign of u_theta = ±i u_r on the axis blocks the n = 1 rigid motions."""
    mats = cylinder[1]
    T = fe.constraint_basis(mats, 1, "tilde").tolil()
    rows = np.flatnonzero(np.repeat(mats["axis"].values.astype(bool), 3)) [1::3]
    T[rows, :] = -T[rows, :]
    T = T.tocsr()
    K = T.T @ fe.stiffness(mats, 1, form="tilde", constrained=False) @ T
    M = T.T @ fe.mass(mats) @ T
    lam = np.sort(spla.eigsh(K.tocsc(), 4, M.tocsc(), sigma=-1.0, which="LM")[0])
    good = _zero_and_first(mats, 1, 4) * 2 * np.pi
    assert np.sqrt(abs(lam[0])) > 1e3 * good[0]


# ---- independent Cartesian energy check --------------------------------------------------------
R0, R1, Z0, Z1 = 0.2, 0.3, 0.0, 0.1


def _field(r, z):
    """Complex quadratic amplitudes (u_r, u_theta, u_z) of a harmonic: exact in quad8."""
    return np.array([1.0 + 2.0 * r - 3.0 * z**2 + 1j * (0.5 * r * z),
                     0.3 - 1j * (1.0 + r**2) + 2.0 * z,
                     -0.7 * r * z + 1j * (0.2 - z) + r**2])


def _cyl_stress(r, z):
    """An arbitrary smooth axisymmetric stress field (sigma_r, sigma_theta, sigma_z, tau_rz)."""
    return np.array([1.0 + r, 2.0 - z, 0.5 + r * z, 0.3 * (1 + r)]) * 1e6


def _cartesian_energies(n, mat):
    """∫_V ε:C:ε dV and ∫_V Σ_k ∇U_k·σ∇U_k dV of the real field Re(u_n e^{inθ}) in Cartesian."""
    xr_, wr = np.polynomial.legendre.leggauss(10)
    r = 0.5 * (R1 + R0) + 0.5 * (R1 - R0) * xr_
    z = 0.5 * (Z1 + Z0) + 0.5 * (Z1 - Z0) * xr_
    wrz = np.outer(wr, wr) * 0.25 * (R1 - R0) * (Z1 - Z0)
    theta = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    Rg, Zg, Tg = np.meshgrid(r, z, theta, indexing="ij")
    X, Y = Rg * np.cos(Tg), Rg * np.sin(Tg)

    def U(x, y, zz):  # Cartesian real displacement field
        rr, th = np.hypot(x, y), np.arctan2(y, x)
        ur, ut, uz = _field(rr, zz) * np.exp(1j * n * th)
        return np.real(np.array([ur * np.cos(th) - ut * np.sin(th),
                                 ur * np.sin(th) + ut * np.cos(th), uz]))

    h = 1e-6
    grad = np.zeros((3, 3, *X.shape))  # grad[k, j] = dU_k/dx_j
    for j in range(3):
        d = np.zeros(3)
        d[j] = h
        grad[:, j] = (U(X + d[0], Y + d[1], Zg + d[2]) - U(X - d[0], Y - d[1], Zg - d[2])) / (2 * h)
    eps = 0.5 * (grad + grad.transpose(1, 0, 2, 3, 4))
    lam = mat.E * mat.nu / ((1 + mat.nu) * (1 - 2 * mat.nu))
    mu = mat.E / (2 * (1 + mat.nu))
    tr = np.einsum("kk...->...", eps)
    w_el = lam * tr**2 + 2 * mu * np.einsum("ij...,ij...->...", eps, eps)
    s = _cyl_stress(Rg, Zg)
    c, si = np.cos(Tg), np.sin(Tg)
    zero = 0 * c
    er, et, ez = np.array([c, si, zero]), np.array([-si, c, zero]), np.array([zero, zero, 1 + zero])

    def outer(a, b):
        return np.einsum("i...,j...->ij...", a, b)

    sig = (s[0] * outer(er, er) + s[1] * outer(et, et) + s[2] * outer(ez, ez)
           + s[3] * (outer(er, ez) + outer(ez, er)))
    w_g = np.einsum("ki...,ij...,kj...->...", grad, sig, grad)
    dv = wrz[:, :, None] * Rg * (2 * np.pi / theta.size)
    return float(np.sum(w_el * dv)), float(np.sum(w_g * dv))


@pytest.mark.parametrize("n", [1, 2, -3])
def test_stiffness_and_geometric_stiffness_match_cartesian_energy(n):
    mesh = rectangle_mesh(R0, R1, Z0, Z1, 8, 8)
    mats = fe.assemble(mesh, STEEL, stress_stiffening=False)
    u = _field(mesh["r"].values, mesh["z"].values).T.ravel()
    conn = mesh["connectivity"].values
    xy = np.column_stack([mesh["r"].values, mesh["z"].values])
    bs = fe.basis(xy[conn], "quad8")
    stress = np.zeros((*bs.r.shape, 6))
    stress[..., :4] = np.moveaxis(_cyl_stress(bs.r, bs.z), 0, -1)
    Kg = fe.geometric_stiffness(mesh, stress, n)
    K = fe.stiffness(mats, n, constrained=False)
    elastic, geometric = _cartesian_energies(n, STEEL)
    # u^H K u = 2π∫ r ε^H D ε dA = 2 ∫_V ε(U):C:ε(U) dV for the real field U = Re(u e^{inθ})
    assert np.real(u.conj() @ K @ u) == pytest.approx(2 * elastic, rel=1e-6)
    assert np.real(u.conj() @ Kg @ u) == pytest.approx(2 * geometric, rel=1e-6)
    assert abs(np.imag(u.conj() @ Kg @ u)) < 1e-10 * abs(geometric)
    assert np.abs(Kg - Kg.conj().T).max() <= 1e-13 * np.abs(Kg).max()


def test_free_polygon_static_solve_is_finite_and_unconstrained_solve_is_an_error(monkeypatch):
    """A free polygon (no clamp, no axis) has two n = 0 rigid motions (axial translation,
    torsion): the static solve fixes them (rigid_body_fix) and gives a finite ū0 with
    K0 ū0 = c0 on the free dofs; with nothing constrained it stops with a clear error, not NaN."""
    mesh = rectangle_mesh(0.15, 0.3, -0.02, 0.02, 6, 2, clamped=(), name="free_polygon")
    mats = fe.assemble(mesh, STEEL)
    u0 = mats["static_displacement"].values
    assert np.isfinite(u0).all() and np.abs(u0).max() > 0
    fixed = fe.rigid_body_fix(mats)
    free = ~fixed
    residual = (fe.matrix(mats, "K0") @ u0 - mats["c0"].values)[free]
    assert np.abs(residual).max() < 1e-9 * np.abs(mats["c0"].values).max()
    monkeypatch.setattr(fe, "rigid_body_fix", lambda m: None)
    with pytest.raises(fe.SingularStiffnessError,
                       match=r"free_polygon: the static centrifugal solve .* is singular: a "
                             r"rigid-body motion is not constrained \(0 clamped nodes, 0 axis"):
        fe.assemble(mesh, STEEL)
