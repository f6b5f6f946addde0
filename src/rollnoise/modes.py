"""Non-rotating modal basis per harmonic n ≥ 0 and its modal projections (paper §2.3).

For each n the real "tilde" eigenproblem S^H K(n) S φ̃ = ω² M φ̃ (u_θ = i ũ_θ, see
docs/architecture.md) is solved by sparse shift-invert Lanczos on the constrained system.
Stored shapes are real tilde vectors, mass-normalised (φ̃ᵀ M φ̃ = 1), with a deterministic sign
(largest-magnitude component positive). The physical harmonic-n shape is
φ_n = (φ̃_r, i φ̃_θ, φ̃_z); the −n basis is its complex conjugate with the same frequencies,
and every modal matrix of −n is the complex conjugate of the stored +n one.
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import xarray as xr

from rollnoise import datasets, fe
from rollnoise.gauss import gauss_legendre
from rollnoise.workers import fork_map

LABELS = np.array(fe.COMPONENTS)
RADIAL_TAGS = ("tread",)
AXIAL_TAGS = ("web_face", "rim_face")
SHIFT_HZ = 1.0  # shift-invert at σ = −(2π·1 Hz)²: K − σM is definite even with rigid modes


class ModalBasisError(RuntimeError):
    """The modal basis is incomplete (eigen-solver failure); the message names wheel, n, fix."""


def frequencies_hz(eigenvalues: np.ndarray) -> np.ndarray:
    """f = sign(λ)·√|λ| / 2π; negative only for rounding-level rigid-body eigenvalues."""
    return np.sign(eigenvalues) * np.sqrt(np.abs(eigenvalues)) / (2 * np.pi)


def _shift_invert(A):
    """Sparse LU of a symmetric matrix with a symmetric fill-reducing ordering."""
    return spla.splu(A.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                     options={"SymmetricMode": True})


class StoredMatrices:
    """The n-independent parts of every harmonic: the stored matrices as CSR on their shared
    pattern, its :class:`CouplingSplit` and, with a mesh (for the projections), the node mass
    matrix m (M = m ⊗ I, G = m ⊗ J, B = m ⊗ E when assembled so: ``kronecker``), the surface
    operators and the nodal-circle path.

    Built once per modal basis (before the workers fork), so a harmonic only combines values:
    the real tilde stiffness S^H K(n) S with K(n) = K0 + in K1 − n² K2 is, entry by entry,
    K0 − n² K2 where rows and columns are both u_θ or both not (``same``) and −n·(±K1) on the
    u_θ coupling (``cross``, the split's sign): the real part of S^H (i n K1) S there.
    """

    def __init__(self, mesh: xr.Dataset | None, mats: xr.Dataset):
        names = ["K0", "K1", "K2", "M", "G", "B"] + (["Kg0", "Kg1", "Kg2"] if "Kg0" in mats
                                                      else [])
        self.csr = {name: fe.matrix(mats, name) for name in names}
        self.split = coupling_split(self.csr["K0"])
        if not all(self.split.matches(A) for A in self.csr.values()):
            raise ValueError("StoredMatrices: the stored matrices do not share one pattern")
        if mesh is not None:             # the projections' parts (reduced_system needs none)
            self.node_mass = self.csr["M"][0::3, 0::3].tocsr()
            self.blocks = {"M": np.eye(3), "G": fe.J_ROTATION, "B": fe.E_PROJECTION}
            self.kronecker = all(_equal(sp.kron(self.node_mass, block, format="csr"),
                                        self.csr[name]) for name, block in self.blocks.items())
            n_dof = int(mats.attrs["n_dof"])
            self.surfaces = {name: surface_operator(mesh, tags, n_dof) for name, tags in
                             (("surface_gram_radial", RADIAL_TAGS),
                              ("surface_gram_axial", AXIAL_TAGS))}
            self.path = face_path(mesh)

    def on_pattern(self, data: np.ndarray) -> sp.csr_matrix:
        return sp.csr_matrix((data, self.split.indices, self.split.indptr),
                             shape=self.split.shape)

    def tilde_stiffness(self, n: int) -> sp.csr_matrix:
        """Real tilde stiffness S^H K(n) S (unconstrained) on the shared pattern."""
        K0, K1, K2 = (self.csr[name].data for name in ("K0", "K1", "K2"))
        same, cross = self.split.same, self.split.cross
        data = np.empty_like(K0)
        data[same] = K0[same] - n**2 * K2[same]
        data[cross] = -n * (K1[cross] * self.split.sign)
        return self.on_pattern(data)

    def geometric_stiffness_parts(self, n: int) -> list[np.ndarray]:
        """Real and imaginary values of K_g(n) = Kg0 + in Kg1 + n² Kg2 on the pattern."""
        Kg0, Kg1, Kg2 = (self.csr[name].data for name in ("Kg0", "Kg1", "Kg2"))
        return [Kg0 + n**2 * Kg2, n * Kg1]


def _equal(A: sp.csr_matrix, B: sp.csr_matrix) -> bool:
    """Same shape and exactly the same values (stored zeros aside)."""
    return A.shape == B.shape and (A != B).nnz == 0


def node_products(node_mass: sp.csr_matrix, phi: np.ndarray) -> list[np.ndarray]:
    """m φ_c (node, mode) of each displacement component c of the shapes φ (dof, mode)."""
    nodal = phi.reshape(node_mass.shape[0], 3, phi.shape[1])
    return [node_mass @ np.ascontiguousarray(nodal[:, c]) for c in range(3)]


def kronecker_product(products: list[np.ndarray], block: np.ndarray) -> np.ndarray:
    """(m ⊗ C) φ (dof, mode) from the :func:`node_products` m φ_c: row c of node i is
    Σ_d C_cd (m φ_d)_i. With one entry ±1 per row of C (I, J, E) this is the CSR product of
    the assembled m ⊗ C to the last bit (the same sums; the zeros of the pattern add 0)."""
    nodes, modes = products[0].shape
    out = np.zeros((nodes, 3, modes))
    for c, d in zip(*np.nonzero(block), strict=True):
        out[:, c] += block[c, d] * products[d]
    return out.reshape(3 * nodes, modes)                 # explicit: a harmonic may hold no mode


def kronecker_projection(products: list[np.ndarray], block: np.ndarray,
                         phi: np.ndarray) -> np.ndarray:
    """:func:`hermitian_projection` of A = m ⊗ C (the mass-like matrices M, G, B): the split
    by u_θ dofs acts on the 3 × 3 block C (``same``: both or neither index u_θ; ``cross``:
    signed + in the u_θ column, − in the u_θ row), so three products m φ_c serve M, G and B
    where the CSR products pass over the nine-fold pattern of each. A part without entries
    (J's same part, I's and E's cross part) is exact zeros without a product."""
    theta = np.arange(3) == 1
    same = theta[:, None] == theta[None, :]
    parts = (np.where(same, block, 0.0), np.where(same, 0.0, block * np.where(theta, 1.0, -1.0)))
    real, imag = (phi.T @ kronecker_product(products, part) if part.any()
                  else np.zeros((phi.shape[1],) * 2) for part in parts)
    return real + 1j * imag


def reduced_system(mats, n: int, stored: StoredMatrices | None = None):
    """Constrained real tilde stiffness and mass of harmonic n, and the basis T (u = T q)."""
    stored = StoredMatrices(None, mats) if stored is None else stored
    T = fe.constraint_basis(mats, n, "tilde")
    K = (T.T @ stored.tilde_stiffness(n) @ T).tocsc()
    M = (T.T @ stored.csr["M"] @ T).tocsc()
    return K, M, T


def count_below(K, M, fmax: float) -> int:
    """Number of eigenvalues below (2π fmax)² by Sylvester's inertia of K − (2π fmax)² M.

    The symmetric-mode LU (diagonal pivots) of the symmetric matrix is LDLᵀ up to scaling, so
    the count of negative pivots (diagonal of U) is the number of eigenvalues below the shift.
    """
    lu = _shift_invert(K - (2 * np.pi * fmax) ** 2 * M)
    return int(np.count_nonzero(lu.U.diagonal() < 0))


def _eigen(K, M, k: int, wheel: str, n: int):
    """k lowest eigenpairs of K φ = λ M φ (sparse shift-invert, dense for tiny systems)."""
    size = K.shape[0]
    if k == 0:
        return np.zeros(0), np.zeros((size, 0))
    if size <= max(2 * k + 2, 200):
        vals, vecs = sla.eigh(K.toarray(), M.toarray())
        return vals[:k], vecs[:, :k]
    sigma = -(2 * np.pi * SHIFT_HZ) ** 2
    lu = _shift_invert(K - sigma * M)
    opinv = spla.LinearOperator(K.shape, matvec=lu.solve, dtype=float)
    v0 = np.random.default_rng(12345).standard_normal(size)
    try:
        # tol 1e-10: eigenvalues agree with tol=0 (machine precision) to ~1e-14, ~40 % faster
        # M in CSR: ARPACK takes three M products per Lanczos step; the row sums of CSR add
        # the same terms in the same order as CSC's column sweep, at ~60 % of its cost
        vals, vecs = spla.eigsh(K, k=k, M=M.tocsr(), sigma=sigma, which="LM", v0=v0,
                                OPinv=opinv, ncv=min(size, max(2 * k + 1, k + 32)), tol=1e-10)
    except spla.ArpackNoConvergence as exc:
        raise ModalBasisError(
            f"{wheel}, n = {n}: the eigen-solver (ARPACK shift-invert) did not converge: only "
            f"{exc.eigenvalues.size} of {k} modes; lower modes.fmax_hz or coarsen the mesh "
            f"(mesh.max_size), and report the case if it persists") from None
    order = np.argsort(vals)
    return vals[order], vecs[:, order]


def _mass_normalise(vecs: np.ndarray, M) -> np.ndarray:
    """Shapes scaled to φᵀMφ = 1, largest component positive; ``M``: the mass matrix or
    the product M @ vecs."""
    mass_vecs = M if isinstance(M, np.ndarray) else M @ vecs
    vecs = vecs / np.sqrt(np.einsum("ij,ij->j", vecs, mass_vecs))
    big = np.argmax(np.abs(vecs), axis=0)
    return vecs * np.sign(vecs[big, np.arange(vecs.shape[1])])


def solve_harmonic(mats, n: int, k: int, wheel: str = "?"):
    """The k lowest modes of harmonic n: frequencies (Hz) and full tilde shapes (dof, k)."""
    K, M, T = reduced_system(mats, n)
    vals, vecs = _eigen(K, M, min(k, K.shape[0]), wheel, n)
    return frequencies_hz(vals), T @ vecs


class CouplingSplit:
    """A sparsity pattern split by the u_θ dofs (every third dof from 1): the entries coupling
    two u_θ dofs or two others (``same``) and those coupling a u_θ dof with another (cross,
    signed + in u_θ columns, − in u_θ rows). The two blocks partition the nonzeros."""

    def __init__(self, A: sp.csr_matrix):
        self.indptr, self.indices = A.indptr, A.indices
        rows = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
        theta_column = A.indices % 3 == 1
        self.same = np.flatnonzero((rows % 3 == 1) == theta_column)
        self.cross = np.flatnonzero((rows % 3 == 1) != theta_column)
        self.sign = np.where(theta_column[self.cross], 1.0, -1.0)
        self.shape = A.shape
        self.patterns = [(np.concatenate([[0], np.cumsum(np.bincount(rows[k],
                                                                     minlength=A.shape[0]))]),
                          A.indices[k]) for k in (self.same, self.cross)]

    def matches(self, A: sp.csr_matrix) -> bool:
        return (A.shape == self.shape and A.nnz == self.indices.size
                and np.array_equal(A.indptr, self.indptr)
                and np.array_equal(A.indices, self.indices))

    def blocks(self, data: np.ndarray) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """(A_same, A_cross) of the matrix with values ``data`` on this pattern."""
        return tuple(sp.csr_matrix((values, indices, indptr), shape=self.shape)
                     for values, (indptr, indices) in zip(
                         (data[self.same], data[self.cross] * self.sign), self.patterns,
                         strict=True))


#: Splits of the patterns seen in this process (the stored matrices share one, K_g(n) one
#: for every n ≥ 1), newest first; building one costs about three products with the modes.
_SPLITS: list[CouplingSplit] = []


def coupling_split(A: sp.csr_matrix) -> CouplingSplit:
    """The :class:`CouplingSplit` of A's pattern (cached: a few patterns per process)."""
    for split in _SPLITS:
        if split.matches(A):
            return split
    _SPLITS.insert(0, CouplingSplit(A))
    del _SPLITS[4:]
    return _SPLITS[0]


def hermitian_projection(A, phi: np.ndarray) -> np.ndarray:
    """φ_n^H A φ_n (mode, mode2) of the physical shapes φ_n = S φ̃, S = diag(1, i, 1) per node.

    Real arithmetic: with φ̃ = a + t (t the u_θ rows, a the others), S φ̃ = a + i t and, for
    A = A_re + i A_im, φ^H A φ = (a − i t)ᵀ A (a + i t) = (aᵀAa + tᵀAt) + i (aᵀAt − tᵀAa)
    = φ̃ᵀ A_same φ̃ + i φ̃ᵀ A_cross φ̃ per real part (:class:`CouplingSplit`): one pass over
    the nonzeros of A where A a and A t take two.
    """
    A = sp.csr_matrix(A)
    parts = [A.data] if not np.iscomplexobj(A.data) else [A.data.real, A.data.imag]
    return split_projection(coupling_split(A), parts, phi)


def split_projection(split: CouplingSplit, parts, phi: np.ndarray) -> np.ndarray:
    """:func:`hermitian_projection` of the matrix with values ``parts`` = [real] or
    [real, imaginary] on the pattern of ``split``."""
    out = []
    for data in parts:
        same, cross = (quadratic_form(block, phi) for block in split.blocks(data))
        out.append(same + 1j * cross)
    return out[0] if len(out) == 1 else out[0] + 1j * out[1]


def quadratic_form(A: sp.csr_matrix, phi: np.ndarray) -> np.ndarray:
    """φᵀ A φ (mode, mode2); exact zeros without a product where A holds only zeros (the
    stored matrices put K0, K2, Kg0, Kg2 on the ``same`` entries only and K1, Kg1 on the
    ``cross`` ones, so half the blocks of a split are zero)."""
    if not A.data.any():
        return np.zeros((phi.shape[1],) * 2)
    return phi.T @ (A @ phi)


def surface_operator(mesh: xr.Dataset, tags, n_dof: int, order: int = 4):
    """Normal-displacement operator on tagged boundary edges: P (qp × dof), weights 2π r ds.

    Outward normal (dz/ds, −dr/ds) of counter-clockwise edges (mesh contract); nodes
    (start, end, middle) at s = −1, 1, 0 of a quadratic edge.
    """
    meanings = mesh["edge_tag"].attrs["flag_meanings"].split()
    values = np.asarray(mesh["edge_tag"].attrs["flag_values"]).tolist()
    codes = [values[meanings.index(t)] for t in tags if t in meanings]
    edges = mesh["boundary_edges"].values[np.isin(mesh["edge_tag"].values, codes)]
    s, w = gauss_legendre(order)
    N = np.stack([s * (s - 1) / 2, s * (s + 1) / 2, 1 - s**2], axis=1)  # (q, 3)
    dN = np.stack([s - 0.5, s + 0.5, -2 * s], axis=1)
    r, z = mesh["r"].values[edges], mesh["z"].values[edges]  # (edge, 3)
    rq, drds, dzds = r @ N.T, r @ dN.T, z @ dN.T  # (edge, q)
    ds = np.hypot(drds, dzds)
    nr, nz = dzds / ds, -drds / ds
    weight = (2 * np.pi * rq * ds * w).ravel()
    rows = np.repeat(np.arange(weight.size), 3).reshape(-1, 3)  # (qp, 3 nodes)
    Nq = np.broadcast_to(N[None], (edges.shape[0], *N.shape)).reshape(-1, 3)
    nodes = np.repeat(edges[:, None, :], order, axis=1).reshape(-1, 3)
    P = sp.csr_matrix((np.concatenate([(Nq * nr.ravel()[:, None]).ravel(),
                                       (Nq * nz.ravel()[:, None]).ravel()]),
                       (np.concatenate([rows.ravel()] * 2),
                        np.concatenate([(3 * nodes).ravel(), (3 * nodes + 2).ravel()]))),
                      shape=(weight.size, n_dof))
    return P, weight


def face_path(mesh: xr.Dataset) -> np.ndarray:
    """Nodes of a radial path over one web/rim face, sorted by r (for nodal circles).

    The path is the set of nodes of web_face and rim_face boundary edges whose outward normal
    points to +z (n_z > 0.7), restricted to ±0.2 m in z around the web-centre node so that a
    wheelset contributes one wheel only.
    """
    meanings = mesh["edge_tag"].attrs["flag_meanings"].split()
    values = np.asarray(mesh["edge_tag"].attrs["flag_values"]).tolist()
    codes = [values[meanings.index(t)] for t in AXIAL_TAGS if t in meanings]
    edges = mesh["boundary_edges"].values[np.isin(mesh["edge_tag"].values, codes)]
    r, z = mesh["r"].values, mesh["z"].values
    dr = r[edges[:, 1]] - r[edges[:, 0]]
    dz = z[edges[:, 1]] - z[edges[:, 0]]
    facing = -dr / np.hypot(dr, dz) > 0.7
    nodes = np.unique(edges[facing])
    if "web_centre_node" in mesh.attrs and nodes.size:
        zc = z[int(mesh.attrs["web_centre_node"])]
        nodes = nodes[np.abs(z[nodes] - zc) < 0.2]
    return nodes[np.argsort(r[nodes], kind="stable")]


def nodal_circles(uz_path: np.ndarray, threshold: float = 0.1) -> np.ndarray:
    """Sign changes of u_z along the path (path, mode), ignoring |u_z| < threshold·max."""
    amp = np.abs(uz_path).max(axis=0, keepdims=True)
    sig = np.where(np.abs(uz_path) >= threshold * np.where(amp > 0, amp, 1), np.sign(uz_path), 0)
    counts = np.zeros(uz_path.shape[1], dtype=np.int64)
    for j in range(uz_path.shape[1]):
        s = sig[:, j][sig[:, j] != 0]
        counts[j] = int(np.count_nonzero(np.diff(s)))
    return counts


#: Axes of the mode dimension in each array of :func:`project_harmonic`.
MODE_AXES = {"gyroscopic": (0, 1), "centrifugal": (0, 1), "geometric_stiffness": (0, 1),
             "surface_gram_radial": (0, 1), "surface_gram_axial": (0, 1),
             "contact_shape": (0,), "point_shape": (0,), "boundary_shape": (2,),
             "kinetic_fraction": (0,), "nodal_circles": (0,)}
#: Values of the padding modes (finite: datasets refuse NaN); below_fmax = 0 marks them.
PADDING = {name: 0 for name in MODE_AXES} | {"nodal_circles": -1}
PADDING_LABEL = "none"


def padded(values: np.ndarray, count: int, axes, fill) -> np.ndarray:
    """``values`` extended along its mode ``axes`` to ``count`` entries with ``fill``.

    Each n holds only its modes below fmax; padding makes the arrays of modes.nc rectangular
    over n without NaN (``below_fmax`` = 0 marks the padding, which enters no model).
    """
    width = [(0, 0)] * values.ndim
    for axis in axes:
        width[axis] = (0, count - values.shape[axis])
    return np.pad(values, width, constant_values=fill)


#: (mesh, matrices, their :class:`StoredMatrices`) seen by the worker processes of
#: :func:`_map_harmonics` (set before fork).
_WORKER_DATA: tuple[xr.Dataset, xr.Dataset, StoredMatrices] | None = None


def _harmonic_task(n: int, fmax: float, wheel: str, data=None):
    """Count, solve and project harmonic n (in a worker): (Sylvester count, f, projections
    (see :func:`project_harmonic`), warning messages raised there).

    Only the modes below fmax are solved: modes above it enter no model, and solving the
    largest count of all n for every n cost three times the eigen-solutions of the wheelset.
    One reduced system serves the count and the solve.
    """
    mesh, mats, stored = _WORKER_DATA if data is None else data
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        K, M, T = reduced_system(mats, n, stored)
        count = count_below(K, M, fmax)
        vals, vecs = _eigen(K, M, count, wheel, n)
        f = frequencies_hz(vals)
        parts = project_harmonic(mesh, mats, n, T @ vecs, stored)
    return count, f, parts, [str(w.message) for w in caught]


def _map_harmonics(task, harmonics, data, workers: int, *args) -> dict:
    """{n: task(n, *args)} over the harmonics, in ``workers`` forked processes if > 1
    (:func:`rollnoise.workers.fork_map`, one BLAS thread each: on the wheelset two BLAS threads
    per worker cost 236 s CPU and 189 s wall, one 101 s and 121 s).

    Each harmonic is independent (its own factorisation, eigensolve and projections), so the
    parallel results are those of the serial loop. Workers inherit ``data`` = (mesh, mats) by
    fork (no copy) and return only the small modal arrays; ``data`` = (mesh, mats, stored)
    holds the n-independent :class:`StoredMatrices` built once.
    """
    global _WORKER_DATA
    _WORKER_DATA = data
    try:
        return dict(zip(harmonics, fork_map(task, [(n, *args) for n in harmonics], workers),
                        strict=True))
    finally:
        _WORKER_DATA = None


def project_harmonic(mesh: xr.Dataset, mats: xr.Dataset, n: int, vecs: np.ndarray,
                     stored: StoredMatrices | None = None) -> dict:
    """Mass-normalised shapes of harmonic n (dof, mode) reduced to the arrays of modes.nc.

    Returns per-n arrays: gyroscopic, centrifugal, geometric_stiffness (mode, mode2),
    surface_gram_radial / _axial (mode, mode2), contact_shape (mode, 2), point_shape
    (mode, point, 3), boundary_shape (bnode, 3, mode), kinetic_fraction (mode, 3),
    nodal_circles (mode; before the axial-label mask).
    """
    stored = StoredMatrices(mesh, mats) if stored is None else stored
    n_dof = int(mats.attrs["n_dof"])
    count = vecs.shape[1]
    if stored.kronecker:
        phi = _mass_normalise(vecs, kronecker_product(node_products(stored.node_mass, vecs),
                                                      stored.blocks["M"]))
        products = node_products(stored.node_mass, phi)
        out = {"gyroscopic": kronecker_projection(products, stored.blocks["G"], phi),
               "centrifugal": kronecker_projection(products, stored.blocks["B"], phi)}
        mass_phi = kronecker_product(products, stored.blocks["M"])
    else:
        phi = _mass_normalise(vecs, stored.csr["M"] @ vecs)
        out = {name: split_projection(stored.split, [stored.csr[key].data], phi)
               for name, key in (("gyroscopic", "G"), ("centrifugal", "B"))}
        mass_phi = stored.csr["M"] @ phi
    out |= {"geometric_stiffness": (split_projection(stored.split,
                                                    stored.geometric_stiffness_parts(n), phi)
                                   if "Kg0" in mats else np.zeros((count, count), complex))}
    for name in ("surface_gram_radial", "surface_gram_axial"):
        P, w = stored.surfaces[name]
        area = float(w.sum())
        un = P @ phi
        out[name] = (un.T * w) @ un / area if area > 0 else np.zeros((count, count))
    contact = int(mesh.attrs["contact_node"])
    web_centre = int(mesh.attrs.get("web_centre_node", contact))
    nodal = phi.reshape(n_dof // 3, 3, count)      # explicit: count may be 0
    out["contact_shape"] = nodal[contact][[0, 2]].T
    out["point_shape"] = np.stack([(nodal[node] * np.array([1, 1j, 1])[:, None]).T
                                   for node in (contact, web_centre)], axis=1)
    out["boundary_shape"] = nodal[np.unique(mesh["boundary_edges"].values)]
    out["kinetic_fraction"] = np.einsum("ncm,ncm->mc", nodal,
                                        mass_phi.reshape(n_dof // 3, 3, count))
    path = stored.path
    out["nodal_circles"] = (nodal_circles(nodal[path, 2]) if path.size
                            else np.full(count, -1, dtype=np.int64))
    return out


def modal_basis(mesh: xr.Dataset, mats: xr.Dataset, harmonics=range(0, 11),
                fmax: float = 15000.0, workers: int = 1) -> xr.Dataset:
    """Non-rotating modes for each n ≥ 0 with their modal projections (modes contract).

    Every mode below ``fmax`` (Hz) of every n is found (counted exactly by Sylvester's inertia,
    :func:`count_below`) and only those are solved; every n holds the same number of modes
    (the largest count), its own modes first, then padding (:data:`PADDING`, ``f0`` = fmax,
    ``label`` "none") flagged by ``below_fmax`` = 0. Raises :class:`ModalBasisError` (naming
    wheel and n) when the eigen-solver does not converge or the basis would miss a mode below
    fmax. ``workers`` > 1 solves the harmonics in that many forked processes (same results).
    """
    harmonics = [int(n) for n in harmonics]
    if not harmonics or min(harmonics) < 0:
        raise ValueError(f"modal_basis: harmonics must be a non-empty list of n >= 0 "
                         f"(config key 'harmonics.max'), got {harmonics}")
    if not fmax > 0:
        raise ValueError(f"modal_basis: fmax must be positive (config key 'modes.fmax_hz'), "
                         f"got {fmax}")
    wheel = str(mesh.attrs.get("name", mats.attrs.get("name", "?")))
    n_dof = int(mats.attrs["n_dof"])
    solved = {}
    data = (mesh, mats, StoredMatrices(mesh, mats))
    for n, (count, f, parts, messages) in _map_harmonics(_harmonic_task, harmonics, data,
                                                         workers, fmax, wheel).items():
        for message in messages:
            warnings.warn(message, stacklevel=2)
        if np.count_nonzero(f < fmax) < count:
            raise ModalBasisError(
                f"{wheel}, n = {n}: the basis does not reach fmax = {fmax:g} Hz: "
                f"{np.count_nonzero(f < fmax)} modes below it converged, {count} exist "
                f"(Sylvester count); lower modes.fmax_hz or change the mesh (mesh.max_size)")
        solved[n] = (f, parts)
    count = max(1, *(f.size for f, _ in solved.values()))

    _, wr = surface_operator(mesh, RADIAL_TAGS, n_dof)
    _, wa = surface_operator(mesh, AXIAL_TAGS, n_dof)
    S_radial, S_axial = float(wr.sum()), float(wa.sum())
    bnodes = np.unique(mesh["boundary_edges"].values)
    contact = int(mesh.attrs["contact_node"])
    web_centre = int(mesh.attrs.get("web_centre_node", contact))
    out = {"f0": np.stack([padded(solved[n][0], count, (0,), fmax) for n in harmonics])}

    def stacked(name):
        return np.stack([padded(solved[n][1][name], count, MODE_AXES[name], PADDING[name])
                         for n in harmonics])

    gyro, cent, geom = (stacked(k) for k in ("gyroscopic", "centrifugal", "geometric_stiffness"))
    gram_r, gram_a = stacked("surface_gram_radial"), stacked("surface_gram_axial")
    contact_shape, point_shape = stacked("contact_shape"), stacked("point_shape")
    boundary, kinetic = stacked("boundary_shape"), stacked("kinetic_fraction")
    circles = stacked("nodal_circles").astype(np.int64)
    below = out["f0"] < fmax
    label = np.where(below, LABELS[np.argmax(kinetic, axis=-1)], PADDING_LABEL)
    circles[label != "axial"] = -1

    var = datasets.variable

    nm, nmm = ("n", "mode"), ("n", "mode", "mode2")
    ds = xr.Dataset(
        {
            "f0": var(nm, out["f0"], "non-rotating natural frequency", "Hz"),
            "below_fmax": var(nm, below.astype(np.int8), "mode lies below fmax (0: padding beyond "
                              "the modes of this n)", "1"),
            "gyroscopic": var(nmm, gyro, "modal gyroscopic matrix phi^H G phi (skew-Hermitian)",
                              "1"),
            "centrifugal": var(nmm, cent, "modal centrifugal matrix phi^H B phi", "1"),
            "geometric_stiffness": var(
                nmm, geom, "modal geometric stiffness phi^H K_g(n) phi for unit spin "
                "(K_Omega = Omega^2 K_g)", "1"),
            "contact_shape": var(("n", "mode", "direction"), contact_shape,
                                 "mode shape at the contact node", "kg-1/2"),
            "point_shape": var(("n", "mode", "point", "component"), point_shape,
                               "physical mode shape (u_r, u_theta, u_z) at output points",
                               "kg-1/2"),
            "surface_gram_radial": var(
                nmm, gram_r, "(1/S) integral of normal displacement products over the tread "
                "(per unit e^{in theta} amplitude)", "kg-1"),
            "surface_gram_axial": var(
                nmm, gram_a, "(1/S) integral of normal displacement products over web and rim "
                "faces (per unit e^{in theta} amplitude)", "kg-1"),
            "boundary_shape": var(("n", "bnode", "component", "mode"), boundary,
                                  "tilde mode shape (u_r, u_theta/i, u_z) on boundary nodes",
                                  "kg-1/2"),
            "kinetic_fraction": var(("n", "mode", "component"), kinetic,
                                    "kinetic-energy fraction per direction", "1"),
            "label": var(nm, label.astype(str), "dominant direction (kinetic energy)", "1"),
            "nodal_circles": var(nm, circles, "nodal circles of axial modes (-1: not axial)",
                                 "1"),
        },
        coords={
            "n": ("n", np.array(harmonics), {"long_name": "harmonic (nodal diameters)",
                                             "units": "1"}),
            "mode": np.arange(count), "mode2": np.arange(count),
            "direction": ["radial", "axial"], "point": ["contact", "web_centre"],
            "component": list(fe.COMPONENTS),
            "bnode": ("bnode", bnodes, {"long_name": "mesh node index", "units": "1"}),
            "bnode_r": ("bnode", mesh["r"].values[bnodes], {"long_name": "radial coordinate",
                                                            "units": "m"}),
            "bnode_z": ("bnode", mesh["z"].values[bnodes], {"long_name": "axial coordinate",
                                                            "units": "m"}),
        },
        attrs={"name": wheel, "r0": float(mesh.attrs.get("r0", np.nan)), "fmax_hz": fmax,
               "S_radial": S_radial, "S_axial": S_axial, "contact_node": contact,
               "web_centre_node": web_centre,
               "normalisation": "phi^T M phi = 1 (tilde form); physical phi_n = (u_r, i u_theta, "
                                "u_z); the -n basis is the complex conjugate",
               "shape_form": "tilde: u_theta stored divided by i"},
    )
    return ds


def frequency_table(basis: xr.Dataset):
    """Natural frequencies below fmax as a table: n, mode, f0_hz, label, nodal_circles."""
    import pandas as pd

    n, mode = np.meshgrid(basis["n"].values, basis["mode"].values, indexing="ij")
    keep = basis["below_fmax"].values.astype(bool)
    return pd.DataFrame({"n": n[keep], "mode": mode[keep], "f0_hz": basis["f0"].values[keep],
                         "label": basis["label"].values[keep],
                         "nodal_circles": basis["nodal_circles"].values[keep]})
