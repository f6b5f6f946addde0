"""Axisymmetric finite elements with Fourier harmonics (paper §2, Appendix A).

The cross-section in (r, z) is meshed with quadratic elements (``quad8`` serendipity or
``tri6``); the displacement of harmonic n is ``u_n(r, z) e^{inθ}`` with components
(u_r, u_θ, u_z) at every node (``dof = 3*node + component``).

Layers, as in scikit-fem: *element* (reference shape functions and quadrature), *basis*
(shape functions mapped to a chunk of elements at their Gauss points), *forms* (the element
matrices of Appendix A as einsum contractions) and *assembly* onto one shared sparse pattern.
Everything is vectorised over elements; elements are processed in chunks to bound memory.

Conventions (docs/architecture.md):

* strain ε(n) = (B0 + in B1) u_n, so K(n) = ∫ B(n)^H D B(n) = K0 + in K1 + (in)² K2 with
  K1 = ∫(B0ᵀDB1 − B1ᵀDB0) skew and K2 = −∫B1ᵀDB1 (paper A.6–A.9). K(n) is Hermitian.
* "tilde" (real) form: u_θ = i ũ_θ, i.e. u = S ũ with S = diag(1, i, 1) per node. S^H K(n) S
  and S^H M S = M are real symmetric; S^H G S = −i·(real symmetric).
* K(−n) = conj(K(n)), so the −n solution is the complex conjugate of the +n one.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import xarray as xr

from rollnoise.gauss import gauss_legendre

TWO_PI = 2.0 * np.pi
COMPONENTS = ("radial", "circumferential", "axial")
CHUNK = 1024  # elements per vectorised block (bounds memory: ~CHUNK*9*24*24*8 B per array)


# --------------------------------------------------------------------------------------------
# Material
# --------------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Material:
    """Isotropic linear-elastic material: Young's modulus E (Pa), Poisson ratio nu, density rho."""

    E: float
    nu: float
    rho: float

    def __post_init__(self):
        if not self.E > 0 or not self.rho > 0 or not -1.0 < self.nu < 0.5:
            raise ValueError(
                f"Material(E={self.E}, nu={self.nu}, rho={self.rho}): need E > 0, rho > 0 and "
                "-1 < nu < 0.5 (config key 'material'; steel: E=2.1e+11, nu=0.3, rho=7850)")

    @classmethod
    def from_config(cls, material: Mapping) -> Material:
        """From the config slice ``material: {youngs_modulus, poisson_ratio, density}``."""
        return cls(float(material["youngs_modulus"]), float(material["poisson_ratio"]),
                   float(material["density"]))

    def elasticity(self) -> np.ndarray:
        """Elastic moduli D (paper A.10); strain order (ε_r, ε_θ, ε_z, γ_zr, γ_rθ, γ_θz)."""
        E, nu = self.E, self.nu
        c = E / ((1.0 + nu) * (1.0 - 2.0 * nu))
        D = np.zeros((6, 6))
        D[:3, :3] = c * nu
        D[[0, 1, 2], [0, 1, 2]] = c * (1.0 - nu)
        D[[3, 4, 5], [3, 4, 5]] = c * (0.5 - nu)
        return D

    def attrs(self) -> dict:
        return {"youngs_modulus": self.E, "poisson_ratio": self.nu, "density": self.rho}


# --------------------------------------------------------------------------------------------
# Reference elements and quadrature
# --------------------------------------------------------------------------------------------
def gauss_quad(order: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """Tensor Gauss rule on [−1, 1]²: points (g, 2), weights (g,). Exact to degree 2·order−1."""
    x, w = gauss_legendre(order)
    xi, eta = np.meshgrid(x, x, indexing="ij")
    return np.column_stack([xi.ravel(), eta.ravel()]), np.outer(w, w).ravel()


def gauss_triangle() -> tuple[np.ndarray, np.ndarray]:
    """7-point degree-5 rule on the reference triangle (0,0), (1,0), (0,1) (area 1/2)."""
    s = np.sqrt(15.0)
    a, b = (6.0 - s) / 21.0, (6.0 + s) / 21.0
    wa, wb = (155.0 - s) / 1200.0, (155.0 + s) / 1200.0
    pts = np.array([[1 / 3, 1 / 3], [a, a], [1 - 2 * a, a], [a, 1 - 2 * a],
                    [b, b], [1 - 2 * b, b], [b, 1 - 2 * b]])
    w = np.array([9 / 40, wa, wa, wa, wb, wb, wb]) * 0.5
    return pts, w


_QUAD8_NODES = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1],
                         [0, -1], [1, 0], [0, 1], [-1, 0]], dtype=float)


def quad8_shape(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Serendipity 8-node quadrilateral: N (g, 8) and dN/d(ξ, η) (g, 8, 2).

    Node order: corners counter-clockwise, then mid-sides (side i joins corner i and i+1).
    """
    xi, eta = points[:, 0:1], points[:, 1:2]
    xa, ea = _QUAD8_NODES[:, 0], _QUAD8_NODES[:, 1]
    corner = np.arange(8) < 4
    N = np.where(corner, 0.25 * (1 + xi * xa) * (1 + eta * ea) * (xi * xa + eta * ea - 1),
                 np.where(xa == 0, 0.5 * (1 - xi**2) * (1 + eta * ea),
                          0.5 * (1 + xi * xa) * (1 - eta**2)))
    dxi = np.where(corner, 0.25 * xa * (1 + eta * ea) * (2 * xi * xa + eta * ea),
                   np.where(xa == 0, -xi * (1 + eta * ea), 0.5 * xa * (1 - eta**2)))
    deta = np.where(corner, 0.25 * ea * (1 + xi * xa) * (xi * xa + 2 * eta * ea),
                    np.where(xa == 0, 0.5 * (1 - xi**2) * ea, -eta * (1 + xi * xa)))
    return N, np.stack([dxi, deta], axis=-1)


def tri6_shape(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """6-node triangle: N (g, 6), dN/d(ξ, η) (g, 6, 2); corners, then mid-sides 01, 12, 20."""
    xi, eta = points[:, 0], points[:, 1]
    L = np.stack([1 - xi - eta, xi, eta], axis=1)  # (g, 3)
    dL = np.array([[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]])  # (3, 2)
    i, j = np.array([0, 1, 2]), np.array([1, 2, 0])
    N = np.concatenate([L * (2 * L - 1), 4 * L[:, i] * L[:, j]], axis=1)
    dcorner = (4 * L - 1)[:, :, None] * dL[None]
    dmid = 4 * (L[:, j, None] * dL[i][None] + L[:, i, None] * dL[j][None])
    return N, np.concatenate([dcorner, dmid], axis=1)


ELEMENTS = {
    "quad8": (quad8_shape, lambda: gauss_quad(3)),
    "tri6": (tri6_shape, gauss_triangle),
}


def element_type(mesh: xr.Dataset) -> str:
    kind = str(mesh.attrs.get("element_type", "quad8"))
    nodes = mesh.sizes["local_node"]
    if kind not in ELEMENTS or {"quad8": 8, "tri6": 6}[kind] != nodes:
        raise ValueError(f"mesh '{mesh.attrs.get('name', '?')}': element_type '{kind}' with "
                         f"{nodes} local nodes is not supported (use quad8 or tri6)")
    return kind


# --------------------------------------------------------------------------------------------
# Basis: shape functions mapped to elements at Gauss points
# --------------------------------------------------------------------------------------------
@dataclasses.dataclass
class Basis:
    """Mapped shape functions of a chunk of elements at their Gauss points.

    N (g, a); dNdr, dNdz (e, g, a); r, z (e, g); weight (e, g) = 2π r |J| w_g, so that
    Σ weight·f = 2π ∫ r f dr dz.
    """

    N: np.ndarray
    dNdr: np.ndarray
    dNdz: np.ndarray
    r: np.ndarray
    z: np.ndarray
    weight: np.ndarray


def basis(coords: np.ndarray, kind: str = "quad8") -> Basis:
    """Map the reference element to elements with node coordinates ``coords`` (e, a, 2)."""
    shape, rule = ELEMENTS[kind]
    pts, w = rule()
    N, dN = shape(pts)
    J = np.einsum("eai,gaj->egij", coords, dN)  # J_ij = ∂x_i/∂ξ_j
    det = J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]
    if np.any(det <= 0):
        bad = int(np.argwhere(det <= 0)[0, 0])
        raise ValueError(f"element {bad} (of this chunk) is inverted or degenerate: corners must "
                         "be counter-clockwise in (r, z) (mesh 'connectivity')")
    # rows of J^{-1}: ∂ξ/∂r = J11/det, ∂η/∂r = −J10/det, ∂ξ/∂z = −J01/det, ∂η/∂z = J00/det
    dNdr = (dN[None, :, :, 0] * J[:, :, None, 1, 1] - dN[None, :, :, 1] * J[:, :, None, 1, 0]) \
        / det[:, :, None]
    dNdz = (-dN[None, :, :, 0] * J[:, :, None, 0, 1] + dN[None, :, :, 1] * J[:, :, None, 0, 0]) \
        / det[:, :, None]
    r = np.einsum("ga,ea->eg", N, coords[..., 0])
    z = np.einsum("ga,ea->eg", N, coords[..., 1])
    return Basis(N, dNdr, dNdz, r, z, TWO_PI * r * det * w)


def _nodal_operator(n_rows: int, bs: Basis, entries) -> np.ndarray:
    """Operator (e, g, n_rows, 3a) from entries [(row, component, values (e, g, a))]."""
    e, g, a = bs.dNdr.shape
    op = np.zeros((e, g, n_rows, a, 3))
    for row, comp, values in entries:
        op[:, :, row, :, comp] += values
    return op.reshape(e, g, n_rows, 3 * a)


def strain_operators(bs: Basis) -> tuple[np.ndarray, np.ndarray]:
    """B0, B1 of paper A.9 (e, g, 6, 3a): ε(n) = (B0 + in B1) u_n.

    ε = (ε_r, ε_θ, ε_z, γ_zr, γ_rθ, γ_θz) with ε_θ = (u_r + ∂u_θ/∂θ)/r,
    γ_rθ = ∂u_r/∂θ/r + ∂u_θ/∂r − u_θ/r, γ_θz = ∂u_z/∂θ/r + ∂u_θ/∂z and ∂/∂θ → in.
    """
    Nr = np.broadcast_to(bs.N[None], bs.dNdr.shape) / bs.r[:, :, None]
    B0 = _nodal_operator(6, bs, [(0, 0, bs.dNdr), (1, 0, Nr), (2, 2, bs.dNdz),
                                 (3, 0, bs.dNdz), (3, 2, bs.dNdr),
                                 (4, 1, bs.dNdr - Nr), (5, 1, bs.dNdz)])
    B1 = _nodal_operator(6, bs, [(1, 1, Nr), (4, 0, Nr), (5, 2, Nr)])
    return B0, B1


def gradient_operators(bs: Basis) -> tuple[np.ndarray, np.ndarray]:
    """G0, G1 (e, g, 9, 3a): displacement gradient in cylindrical coordinates, (G0 + in G1) u_n.

    Rows (component k = r, θ, z) × (∂/∂r, (1/r)∂/∂θ with the coupling terms, ∂/∂z):
    H_rθ = (in u_r − u_θ)/r, H_θθ = (in u_θ + u_r)/r, H_zθ = in u_z / r (used
    instead of the garbled printed B2 of paper A.13).
    """
    Nr = np.broadcast_to(bs.N[None], bs.dNdr.shape) / bs.r[:, :, None]
    G0 = _nodal_operator(9, bs, [(0, 0, bs.dNdr), (1, 1, -Nr), (2, 0, bs.dNdz),
                                 (3, 1, bs.dNdr), (4, 0, Nr), (5, 1, bs.dNdz),
                                 (6, 2, bs.dNdr), (8, 2, bs.dNdz)])
    G1 = _nodal_operator(9, bs, [(1, 0, Nr), (4, 1, Nr), (7, 2, Nr)])
    return G0, G1


# --------------------------------------------------------------------------------------------
# Element forms (paper Appendix A); each returns element matrices (e, 3a, 3a) or vectors
# --------------------------------------------------------------------------------------------
def _weighted(A: np.ndarray, C: np.ndarray, Bm: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Σ_g w Aᵀ C B for operators A, B (e, g, m, p) and C (m, m) or (e, g, m, m)."""
    CB = np.matmul(C, Bm)                                         # (e, g, m, q)
    e, g, m, p = A.shape
    weighted = (A * w[:, :, None, None]).reshape(e, g * m, p)
    # batched matmul over elements: (p, g·m) @ (g·m, q), ~10× faster than the einsum
    return np.matmul(weighted.transpose(0, 2, 1), CB.reshape(e, g * m, -1))


def scalar_mass(bs: Basis, rho: float) -> np.ndarray:
    """2π ∫ ρ r N_a N_b dr dz per element (e, a, a)."""
    return rho * np.einsum("ga,gb,eg->eab", bs.N, bs.N, bs.weight, optimize=True)


def _kron3(scalar: np.ndarray, block: np.ndarray) -> np.ndarray:
    e, a, _ = scalar.shape
    return np.einsum("eab,ij->eaibj", scalar, block).reshape(e, 3 * a, 3 * a)


J_ROTATION = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])  # paper eq. (2)
E_PROJECTION = np.diag([1.0, 1.0, 0.0])  # paper eq. (4), E = JᵀJ


def mass_form(m: np.ndarray) -> np.ndarray:
    """Element mass matrix m^e = 2π∫ρ r NᵀN (A.1)."""
    return _kron3(m, np.eye(3))


def gyroscopic_form(m: np.ndarray) -> np.ndarray:
    """Element gyroscopic matrix g^e = 2π∫ρ r NᵀJN (A.2); real skew-symmetric."""
    return _kron3(m, J_ROTATION)


def centrifugal_form(m: np.ndarray) -> np.ndarray:
    """Element centrifugal (spin-softening) matrix b^e = 2π∫ρ r NᵀEN (A.3)."""
    return _kron3(m, E_PROJECTION)


def centrifugal_force_form(bs: Basis, rho: float) -> np.ndarray:
    """Element centrifugal force vector c0^e = 2π∫ρ r² Nᵀ(1, 0, 0)ᵀ for Ω = 1 (A.4); (e, 3a)."""
    e, _, a = bs.dNdr.shape
    c = np.zeros((e, a, 3))
    c[:, :, 0] = rho * np.einsum("ga,eg->ea", bs.N, bs.weight * bs.r)
    return c.reshape(e, 3 * a)


def stiffness_forms(B0: np.ndarray, B1: np.ndarray, D: np.ndarray, w: np.ndarray):
    """Element stiffness matrices k0, k1, k2 (A.6–A.8): k(n) = k0 + in k1 + (in)² k2."""
    k0 = _weighted(B0, D, B0, w)
    k01 = _weighted(B0, D, B1, w)
    k1 = k01 - k01.transpose(0, 2, 1)
    k2 = -_weighted(B1, D, B1, w)
    return k0, k1, k2


def stress_matrix(stress: np.ndarray) -> np.ndarray:
    """S (e, g, 9, 9) = blockdiag(s, s, s) of A.15 from σ (e, g, 6) ordered like the strain.

    s = [[σ_r, 0, τ_rz], [0, σ_θ, 0], [τ_rz, 0, σ_z]]: the axisymmetric pre-stress has only
    σ_r, σ_θ, σ_z, τ_rz (A.16); the rows of s follow the gradient order (r, θ, z).
    """
    s = np.zeros((*stress.shape[:2], 3, 3))
    s[..., 0, 0], s[..., 1, 1], s[..., 2, 2] = stress[..., 0], stress[..., 1], stress[..., 2]
    s[..., 0, 2] = s[..., 2, 0] = stress[..., 3]
    S = np.zeros((*stress.shape[:2], 9, 9))
    for k in range(3):
        S[..., 3 * k:3 * k + 3, 3 * k:3 * k + 3] = s
    return S


def geometric_stiffness_forms(G0: np.ndarray, G1: np.ndarray, stress: np.ndarray,
                              w: np.ndarray):
    """kg0, kg1, kg2 with k_g(n) = 2π∫ r G(n)^H S G(n) = kg0 + in kg1 + n² kg2 (A.12, corrected).

    G(n) = G0 + in G1, so kg0 = ∫G0ᵀSG0, kg1 = ∫(G0ᵀSG1 − G1ᵀSG0) (skew), kg2 = ∫G1ᵀSG1.
    """
    S = stress_matrix(stress)
    kg0 = _weighted(G0, S, G0, w)
    kg01 = _weighted(G0, S, G1, w)
    return kg0, kg01 - kg01.transpose(0, 2, 1), _weighted(G1, S, G1, w)


# --------------------------------------------------------------------------------------------
# Rigid-body properties of the axisymmetric solid
# --------------------------------------------------------------------------------------------
def rigid_body_properties(mesh: xr.Dataset, density: float) -> dict:
    """Mass and inertias of the solid of revolution meshed by ``mesh`` (axis z), density ρ:

    mass M = 2π∫ρ r dA, centre z_c = 2π∫ρ z r dA / M, spin inertia (about the z axis)
    I_z = 2π∫ρ r³ dA and the inertia about a transverse axis through the centre of mass
    I_t = 2π∫ρ (r²/2 + (z − z_c)²) r dA (the mean of r² sin²θ over θ is r²/2). For a wheelset
    (axle along z = the track's lateral axis) I_t is the roll inertia about the track's
    longitudinal axis, the one of ``mobility.rigid_body_inverse_mass`` (and also the yaw
    inertia). Gauss rule of the elements (exact for straight-sided elements: the integrands
    are polynomials of degree ≤ 3 in r and 2 in z)."""
    conn, xy = _coords(mesh)
    kind = element_type(mesh)
    moments = np.zeros(4)          # ∫ρ dV, ∫ρ z dV, ∫ρ z² dV, ∫ρ r² dV (dV = 2π r dA)
    for sl in _chunks(conn.shape[0]):
        bs = basis(xy[conn[sl]], kind)
        w = density * bs.weight
        moments += [w.sum(), (w * bs.z).sum(), (w * bs.z**2).sum(), (w * bs.r**2).sum()]
    mass, first, second, radial = moments[:4]
    centre = first / mass
    return {"mass": float(mass), "centre_z": float(centre),
            "spin_inertia": float(radial),
            "transverse_inertia": float(radial / 2 + second - mass * centre**2)}


def rigid_body_dataset(mesh: xr.Dataset, density: float, source: str = "mesh") -> xr.Dataset:
    """``{wheel}/rigid_body.nc``: :func:`rigid_body_properties` as scalar variables ``mass``,
    ``roll_inertia`` (the transverse inertia about the centre of mass), ``spin_inertia``,
    ``centre_z``; attrs ``name`` (the mesh's), ``density`` and ``source`` (the mesh file)."""
    props = rigid_body_properties(mesh, density)
    ds = xr.Dataset({
        "mass": ((), props["mass"], {"units": "kg", "long_name": "mass 2 pi int rho r dA"}),
        "roll_inertia": ((), props["transverse_inertia"], {
            "units": "kg m2", "long_name": "inertia about a transverse axis (for a wheelset: "
            "the track's longitudinal axis) through the centre of mass"}),
        "spin_inertia": ((), props["spin_inertia"], {
            "units": "kg m2", "long_name": "inertia about the axis of revolution"}),
        "centre_z": ((), props["centre_z"], {"units": "m", "long_name": "centre of mass z"}),
    })
    ds.attrs.update(name=str(mesh.attrs.get("name", "")), density=float(density),
                    source=str(source))
    return ds


# --------------------------------------------------------------------------------------------
# Assembly
# --------------------------------------------------------------------------------------------
def _coords(mesh: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    conn = np.asarray(mesh["connectivity"].values, dtype=np.int64)
    xy = np.column_stack([mesh["r"].values, mesh["z"].values]).astype(float)
    if np.any(xy[:, 0] < -1e-12):
        raise ValueError(f"mesh '{mesh.attrs.get('name', '?')}': node coordinate r < 0")
    return conn, xy


def sparsity(conn: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Shared dof pattern (row, col over nnz, CSR order) and element → nnz map (e, 3a, 3a)."""
    e, a = conn.shape
    ldof = (3 * conn[:, :, None] + np.arange(3)).reshape(e, 3 * a)
    n_dof = 3 * (int(conn.max()) + 1)
    key = ldof[:, :, None] * n_dof + ldof[:, None, :]
    unique, inverse = np.unique(key, return_inverse=True)
    return unique // n_dof, unique % n_dof, inverse.reshape(key.shape)


def _chunks(n_elements: int):
    for start in range(0, n_elements, CHUNK):
        yield slice(start, min(start + CHUNK, n_elements))


def _add(values: np.ndarray, index: np.ndarray, local: np.ndarray) -> None:
    values += np.bincount(index.ravel(), weights=local.ravel(), minlength=values.size)


def mesh_info(mesh: xr.Dataset) -> dict:
    """Node masks the constraints need (clamped, axis) with the axis found from r = 0."""
    r = mesh["r"].values
    scale = max(float(np.ptp(r)), float(np.ptp(mesh["z"].values)), 1e-300)
    axis = np.abs(r) <= 1e-9 * scale
    if "axis" in mesh:
        axis |= mesh["axis"].values.astype(bool)
    clamped = mesh["clamped"].values.astype(bool) if "clamped" in mesh else np.zeros_like(axis)
    return {"clamped": clamped, "axis": axis}


def assemble(mesh: xr.Dataset, material: Material, stress_stiffening: bool = True) -> xr.Dataset:
    """Global matrices of the axisymmetric model (paper A.1–A.10) on one shared sparse pattern.

    Returns a Dataset with ``row``, ``col`` (nnz); ``M``, ``G``, ``B``, ``K0``, ``K1``, ``K2``
    (nnz); ``c0`` (dof, Ω = 1). With ``stress_stiffening`` also the static centrifugal
    displacement ``static_displacement`` (dof, eq. 11 for Ω = 1) and the parts ``Kg0``, ``Kg1``,
    ``Kg2`` of the geometric stiffness K_g(n) = Kg0 + in Kg1 + n² Kg2 for that pre-stress.
    Node masks ``clamped`` and ``axis`` are copied for the constraint helpers.
    """
    kind = element_type(mesh)
    conn, xy = _coords(mesh)
    n_dof = 3 * xy.shape[0]
    row, col, index = sparsity(conn)
    D = material.elasticity()
    names = ("M", "G", "B", "K0", "K1", "K2")
    values = {k: np.zeros(row.size) for k in names}
    c0 = np.zeros(n_dof)
    for chunk in _chunks(conn.shape[0]):
        bs = basis(xy[conn[chunk]], kind)
        m = scalar_mass(bs, material.rho)
        idx = index[chunk]
        _add(values["M"], idx, mass_form(m))
        _add(values["G"], idx, gyroscopic_form(m))
        _add(values["B"], idx, centrifugal_form(m))
        B0, B1 = strain_operators(bs)
        for name, k in zip(("K0", "K1", "K2"), stiffness_forms(B0, B1, D, bs.weight),
                           strict=True):
            _add(values[name], idx, k)
        ldof = (3 * conn[chunk][:, :, None] + np.arange(3)).ravel()
        c0 += np.bincount(ldof, weights=centrifugal_force_form(bs, material.rho).ravel(),
                          minlength=n_dof)
    info = mesh_info(mesh)
    long = {
        "M": ("mass matrix (A.1)", "kg"),
        "G": ("gyroscopic matrix (A.2), real skew", "kg"),
        "B": ("centrifugal (spin-softening) matrix (A.3)", "kg"),
        "K0": ("stiffness matrix K0 (A.6)", "N m-1"),
        "K1": ("stiffness matrix K1 (A.7), real skew; K(n) = K0 + in K1 + (in)^2 K2", "N m-1"),
        "K2": ("stiffness matrix K2 (A.8)", "N m-1"),
    }
    data = {k: ("nnz", values[k], {"long_name": long[k][0], "units": long[k][1]}) for k in names}
    data["row"] = ("nnz", row, {"long_name": "row dof of the shared sparse pattern", "units": "1"})
    data["col"] = ("nnz", col, {"long_name": "column dof of the shared sparse pattern",
                                "units": "1"})
    data["c0"] = ("dof", c0, {"long_name": "centrifugal force vector for unit spin (A.4)",
                              "units": "N s2"})
    for name in ("clamped", "axis"):
        data[name] = ("node", info[name].astype(np.int8),
                      {"long_name": f"{name} node mask", "units": "1"})
    mats = xr.Dataset(data, attrs={**material.attrs(), "n_dof": n_dof, "element_type": kind,
                                   "name": mesh.attrs.get("name", "")})
    if stress_stiffening:
        u0 = centrifugal_displacement(mats)
        parts = geometric_stiffness_parts(mesh, prestress(mesh, material, u0), index=index)
        mats["static_displacement"] = ("dof", u0, {
            "long_name": "static centrifugal displacement for unit spin (eq. 11)",
            "units": "m s2"})
        for name, v in zip(("Kg0", "Kg1", "Kg2"), parts, strict=True):
            mats[name] = ("nnz", v, {
                "long_name": f"geometric stiffness part {name} for unit spin; "
                             "K_g(n) = Kg0 + in Kg1 + n^2 Kg2 (A.12 with corrected B2)",
                "units": "kg"})
    return mats


# --------------------------------------------------------------------------------------------
# Sparse matrices for a harmonic n; constraints
# --------------------------------------------------------------------------------------------
def matrix(mats: xr.Dataset, name: str) -> sp.csr_matrix:
    """One stored matrix (real) as scipy.sparse CSR."""
    n = int(mats.attrs["n_dof"])
    return sp.csr_matrix((mats[name].values, (mats["row"].values, mats["col"].values)),
                         shape=(n, n))


def tilde_transform(n_dof: int) -> sp.dia_matrix:
    """S = diag(1, i, 1) per node: physical u = S ũ (u_θ = i ũ_θ)."""
    s = np.ones(n_dof, dtype=complex)
    s[1::3] = 1j
    return sp.diags(s)


def _tilde(A: sp.spmatrix) -> sp.csr_matrix:
    S = tilde_transform(A.shape[0])
    return (S.conj().T @ A @ S).tocsr()


def constraint_basis(mats: xr.Dataset, n: int, form: str = "tilde",
                     extra_fixed: np.ndarray | None = None) -> sp.csr_matrix:
    """Sparse basis T (dof × free) of the admissible displacements of harmonic n: u = T q.

    Clamped nodes: all components zero. Nodes on the axis r = 0 (regularity of a harmonic):
    n = 0 → u_r = u_θ = 0; |n| = 1 → u_z = 0 and u_θ = i·sign(n)·u_r (a rigid x-translation
    u_r = cos θ, u_θ = −sin θ has +1 amplitudes u_r = 1/2, u_θ = i/2), i.e. ũ_θ = sign(n)·u_r
    in tilde form; |n| ≥ 2 → all zero. ``extra_fixed`` (dof mask) fixes more dofs.
    Reduced matrices are T^H A T.
    """
    if form not in ("tilde", "physical"):
        raise ValueError(f"form must be 'tilde' or 'physical', not {form!r}")
    n_dof = int(mats.attrs["n_dof"])
    clamped = mats["clamped"].values.astype(bool)
    axis = mats["axis"].values.astype(bool) & ~clamped
    fixed = np.repeat(clamped, 3)
    if extra_fixed is not None:
        fixed |= np.asarray(extra_fixed, dtype=bool)
    nodes = np.flatnonzero(axis)
    tied = np.zeros(n_dof, dtype=bool)
    if n == 0:
        fixed[3 * nodes] = fixed[3 * nodes + 1] = True
    elif abs(n) == 1:
        fixed[3 * nodes + 2] = True
        tied[3 * nodes + 1] = ~fixed[3 * nodes] & ~fixed[3 * nodes + 1]
        fixed[3 * nodes + 1] = True
    else:
        fixed[3 * nodes[:, None] + np.arange(3)] = True
    free = np.flatnonzero(~fixed)
    column = np.full(n_dof, -1)
    column[free] = np.arange(free.size)
    rows, cols = [free], [np.arange(free.size)]
    vals = [np.ones(free.size, dtype=complex)]
    theta = np.flatnonzero(tied)
    if theta.size:
        rows.append(theta)
        cols.append(column[theta - 1])
        vals.append(np.full(theta.size, np.sign(n) * (1j if form == "physical" else 1.0)))
    T = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n_dof, free.size))
    return T.real.tocsr() if form == "tilde" else T


def _reduce(A: sp.spmatrix, mats: xr.Dataset, n: int | None, form: str) -> sp.csr_matrix:
    if n is None:
        return A.tocsr()
    T = constraint_basis(mats, n, form)
    return (T.conj().T @ A @ T).tocsr()


def _formed(A: sp.spmatrix, form: str):
    if form == "physical":
        return A
    if form == "tilde":
        return _tilde(A)
    raise ValueError(f"form must be 'tilde' or 'physical', not {form!r}")


def mass(mats: xr.Dataset, n: int | None = None, form: str = "physical") -> sp.csr_matrix:
    """Mass matrix M (A.1), reduced by the constraints of harmonic n when n is given."""
    M = matrix(mats, "M")
    return _reduce(M if form == "physical" else _formed(M, form).real, mats, n, form)


def gyroscopic(mats: xr.Dataset, n: int | None = None, form: str = "physical") -> sp.csr_matrix:
    """Gyroscopic matrix G (A.2): real skew; in tilde form S^H G S (imaginary symmetric)."""
    return _reduce(_formed(matrix(mats, "G"), form), mats, n, form)


def centrifugal(mats: xr.Dataset, n: int | None = None, form: str = "physical") -> sp.csr_matrix:
    """Centrifugal (spin-softening) matrix B (A.3); unchanged by the tilde substitution."""
    B = matrix(mats, "B")
    return _reduce(B if form == "physical" else _formed(B, form).real, mats, n, form)


def stiffness(mats: xr.Dataset, n: int, form: str = "physical",
              constrained: bool = True) -> sp.csr_matrix:
    """K(n) = K0 + in K1 + (in)² K2 (eq. 14). Physical: Hermitian; tilde: real symmetric."""
    K = matrix(mats, "K0") + 1j * n * matrix(mats, "K1") - n**2 * matrix(mats, "K2")
    if form == "tilde":
        K = _tilde(K).real
    elif form != "physical":
        raise ValueError(f"form must be 'tilde' or 'physical', not {form!r}")
    return _reduce(K, mats, n if constrained else None, form)


# --------------------------------------------------------------------------------------------
# Stress stiffening (eq. 11, A.11–A.16)
# --------------------------------------------------------------------------------------------
def rigid_body_fix(mats: xr.Dataset) -> np.ndarray | None:
    """Dofs to fix for the n = 0 static solve when nothing is clamped (dof mask or None).

    Free n = 0 rigid-body motions are the axial translation (u_z = const) and torsion
    (u_θ = r·const, which the axis conditions do not remove); fixing u_z and u_θ of one
    off-axis node removes both. The centrifugal load c0 is radial, so it does no work on them
    and the fix adds no reaction force.
    """
    if mats["clamped"].values.any():
        return None
    candidates = np.flatnonzero(~mats["axis"].values.astype(bool))
    node = int(candidates[0])
    fixed = np.zeros(int(mats.attrs["n_dof"]), dtype=bool)
    fixed[[3 * node + 1, 3 * node + 2]] = True
    return fixed


class SingularStiffnessError(ValueError):
    """A static solve is singular: the constraints leave a rigid-body motion free."""


#: smallest/largest LU pivot below which a stiffness matrix is taken as singular (a rigid-body
#: motion left free gives ~1e-17, a constrained wheel ~1e-4)
SINGULAR_PIVOT_RATIO = 1e-12


def centrifugal_displacement(mats: xr.Dataset) -> np.ndarray:
    """Static displacement ū0 = K0⁻¹ c0 for Ω = 1 rad/s (paper eq. 11), n = 0 constraints.

    Raises :class:`SingularStiffnessError` (naming the wheel) instead of returning NaN or an
    arbitrary rigid-body displacement when the constrained K0 is singular.
    """
    T = constraint_basis(mats, 0, "tilde", extra_fixed=rigid_body_fix(mats))
    K = (T.T @ matrix(mats, "K0") @ T).tocsc()
    pivots = np.zeros(1)
    try:
        # symmetric (semi-)definite K: symmetric ordering, diagonal pivots (~4× faster than
        # the default COLAMD with partial pivoting; the pivots still reveal a singular K)
        lu = spla.splu(K, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
        pivots = np.abs(lu.U.diagonal())
    except RuntimeError:      # SuperLU: "Factor is exactly singular"
        pass
    if not pivots.size or not pivots.min() > SINGULAR_PIVOT_RATIO * pivots.max():
        raise SingularStiffnessError(
            f"{mats.attrs.get('name') or 'wheel'}: the static centrifugal solve K0 u0 = c0 "
            f"(n = 0, eq. 11) is singular: a rigid-body motion is not constrained "
            f"({int(mats['clamped'].values.sum())} clamped nodes, "
            f"{int(mats['axis'].values.sum())} axis nodes); clamp an edge (profile "
            f"clamped_edges) or check the mesh")
    q = lu.solve(T.T @ mats["c0"].values)
    if not np.isfinite(q).all():
        raise SingularStiffnessError(
            f"{mats.attrs.get('name') or 'wheel'}: the static centrifugal solve gave NaN/inf")
    return T @ q


def prestress(mesh: xr.Dataset, material: Material, displacement: np.ndarray) -> xr.DataArray:
    """Pre-stress σ0 = D B0 ū0 at the Gauss points (A.11), (element, gauss, stress).

    Stress order (σ_r, σ_θ, σ_z, τ_rz, τ_rθ, τ_θz); coordinates r, z of the Gauss points.
    """
    kind = element_type(mesh)
    conn, xy = _coords(mesh)
    D = material.elasticity()
    u = np.asarray(displacement, dtype=float).reshape(-1, 3)
    out, rg, zg = [], [], []
    for chunk in _chunks(conn.shape[0]):
        bs = basis(xy[conn[chunk]], kind)
        B0, _ = strain_operators(bs)
        ue = u[conn[chunk]].reshape(conn[chunk].shape[0], -1)
        out.append(np.einsum("ij,egjp,ep->egi", D, B0, ue, optimize=True))
        rg.append(bs.r)
        zg.append(bs.z)
    return xr.DataArray(
        np.concatenate(out), dims=("element", "gauss", "stress"),
        coords={"stress": ["sigma_r", "sigma_theta", "sigma_z", "tau_rz", "tau_rtheta",
                           "tau_thetaz"],
                "r": (("element", "gauss"), np.concatenate(rg)),
                "z": (("element", "gauss"), np.concatenate(zg))},
        attrs={"long_name": "pre-stress at Gauss points (A.11)", "units": "Pa"})


def geometric_stiffness_parts(mesh: xr.Dataset, stress, index: np.ndarray | None = None):
    """Values (nnz) of Kg0, Kg1, Kg2 on the shared pattern for a pre-stress (element, gauss, 6)."""
    kind = element_type(mesh)
    conn, xy = _coords(mesh)
    if index is None:
        index = sparsity(conn)[2]
    sigma = np.asarray(stress)
    parts = [np.zeros(int(index.max()) + 1) for _ in range(3)]
    for chunk in _chunks(conn.shape[0]):
        bs = basis(xy[conn[chunk]], kind)
        G0, G1 = gradient_operators(bs)
        for values, k in zip(parts, geometric_stiffness_forms(G0, G1, sigma[chunk], bs.weight),
                             strict=True):
            _add(values, index[chunk], k)
    return parts


def geometric_stiffness(mats_or_mesh: xr.Dataset, stress=None, n: int = 0,
                        form: str = "physical", constrained: bool = False) -> sp.csr_matrix:
    """Geometric stiffness K_g(n) = 2π∫ r G(n)^H S G(n) dA (A.12, corrected B2), Hermitian.

    Either the matrices Dataset of :func:`assemble` (stored parts for the unit-spin
    centrifugal pre-stress; ``stress`` None) or a mesh with a pre-stress (element, gauss, 6).
    K_Ω = Ω² K_g. Constraints (``constrained``) need the matrices Dataset.
    """
    ds = mats_or_mesh
    if stress is None:
        if "Kg0" not in ds:
            raise ValueError("geometric_stiffness: the dataset holds no Kg0/Kg1/Kg2 (assemble "
                             "with stress_stiffening=True) and no stress was given")
        parts = [matrix(ds, k) for k in ("Kg0", "Kg1", "Kg2")]
    else:
        conn, _ = _coords(ds)
        row, col, index = sparsity(conn)
        size = 3 * ds.sizes["node"]
        parts = [sp.csr_matrix((v, (row, col)), shape=(size, size))
                 for v in geometric_stiffness_parts(ds, stress, index)]
    K = parts[0] + 1j * n * parts[1] + n**2 * parts[2]
    if form == "tilde":
        K = _tilde(K).real
    return _reduce(K, ds, n if constrained else None, form)
