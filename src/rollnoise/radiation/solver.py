"""The axi-harmonic BEM solver: element quadrature with singular and near-singular rules, the
integral operators, CHIEF rings, far-field operators and :class:`RadiationProblem`
(pressure, power and radiation efficiency of given normal velocities; docs/bem.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.special

from rollnoise.gauss import gauss_legendre
from rollnoise.radiation.elements import (
    Boundary,
    _gauss01,
    as_boundary,
    element_lengths,
    element_points,
)
from rollnoise.radiation.kernels import (
    _ring_kernels_nt,
    bessel_j_orders,
    phi_points,
    planes_to_complex,
    static_ring_kernels,
)

AIR_DENSITY = 1.2
SOUND_SPEED = 343.0
_ROW_CHUNK = 4_000_000  # (rows × elements × Gauss × φ) per assembly chunk


# ----------------------------------------------------------------------------- assembly
def _nearest_xi(X, px, pz, n_samples=41):
    """Parameter ξ* of the point of each element nearest each row point, and the distance.

    X (E, 3, 2); px, pz (M,). Returns ξ* (M, E) and distance (M, E) from 41 samples per element.
    """
    xs = np.linspace(-1.0, 1.0, n_samples)
    yr, yz, _, _, _, _ = element_points(X, xs)  # (E, S)
    xi = np.empty((px.size, X.shape[0]))
    dist = np.empty_like(xi)
    block = max(1, 20_000 // yr.size)  # rows per block: (block × E × S) stays in cache
    for a in range(0, px.size, block):
        s = slice(a, a + block)
        d2 = (px[s, None, None] - yr[None]) ** 2 + (pz[s, None, None] - yz[None]) ** 2
        j = np.argmin(d2, axis=-1)
        xi[s] = xs[j]
        dist[s] = np.sqrt(np.take_along_axis(d2, j[..., None], -1)[..., 0])
    return xi, dist


def _special_rule(xi_star, n_side):
    """Split-at-ξ* rule with the cubic map ξ = ξ* + (±1 − ξ*)u³ (docs/bem.md, singular integrals).

    xi_star (P,) → ξ (P, 2 n_side), weights (P, 2 n_side) on [−1, 1]. The Jacobian 3u²
    cancels a logarithmic singularity at ξ*.
    """
    u, wu = _gauss01(n_side)
    lo = (-1.0 - xi_star)[:, None]
    hi = (1.0 - xi_star)[:, None]
    x0 = xi_star[:, None]
    xi = np.concatenate([x0 + lo * u ** 3, x0 + hi * u ** 3], axis=1)
    w = np.concatenate([-lo * 3 * u ** 2 * wu, hi * 3 * u ** 2 * wu], axis=1)
    # ξ* at an end: one side of length 2 with all 2 n_side points
    u2, wu2 = _gauss01(2 * n_side)
    end = np.abs(xi_star) > 1.0 - 1e-12
    side = np.where(xi_star > 0, -2.0, 2.0)[:, None]
    xi_end = np.clip(x0, -1, 1) + side * u2 ** 3
    w_end = 2.0 * 3 * u2 ** 2 * wu2 + 0 * side
    return np.where(end[:, None], xi_end, xi), np.where(end[:, None], w_end, w)


@dataclass
class _Operators:
    H: np.ndarray  # (N+1, rows, E, 3) ∫ H_n N_a r′ ds′
    G: np.ndarray  # (N+1, rows, E, 3) ∫ G_n N_a r′ ds′
    c_static: np.ndarray  # (rows,) 1 + ∫ H_0^s r′ ds′


@dataclass
class _Rule:
    """The Gauss rule of the regular pairs on a dense rows × elements grid: ``g`` points per
    element (``gr``… (E, g), weights ``wreg`` (E, g, 3) = w |dy/dξ| r′ N_a), their static
    kernels ``g0``, ``h0`` (rows, E, g; 0 where unused), ``nodal_weights`` (E·g, node):
    Σ_a wreg[e, g, a] at the node of (e, a), and the pairs (rows, elements) that do not use it,
    ``skip`` (their kernels are set to 0)."""

    g: int
    gr: np.ndarray
    gz: np.ndarray
    gnr: np.ndarray
    gnz: np.ndarray
    wreg: np.ndarray
    g0: np.ndarray
    h0: np.ndarray
    nodal_weights: scipy.sparse.csr_matrix
    skip: tuple


@dataclass
class _Pairs:
    """A list of element pairs (``im``, ``ie``) (P,) with their own points ``sr``… (P, q),
    weights ``wsp`` (P, q, 3) = w |dy/dξ| r′ N_a and static kernels ``g0``, ``h0`` (P, q)."""

    im: np.ndarray
    ie: np.ndarray
    sr: np.ndarray
    sz: np.ndarray
    snr: np.ndarray
    snz: np.ndarray
    wsp: np.ndarray
    g0: np.ndarray
    h0: np.ndarray


@dataclass
class _Quadrature:
    """Frequency-independent quadrature of collocation rows × elements (:func:`element_quadrature`).

    ``dense``: the :class:`_Rule` of the far pairs (all regular pairs if there is no far rule);
    ``pairs``: the :class:`_Pairs` of the other regular pairs (``n_gauss`` points) and of the
    special pairs (split rule at ξ*). ``c_static`` (rows,) = 1 + ∫H_0^s r′ds′.
    """

    row_r: np.ndarray
    row_z: np.ndarray
    dense: _Rule
    pairs: tuple
    c_static: np.ndarray


def _gauss_rule(boundary: Boundary, row_r, row_z, n_gauss: int, use) -> _Rule:
    """The :class:`_Rule` of ``n_gauss`` points per element for the pairs ``use`` (rows, E)."""
    X = boundary.coordinates()
    E = boundary.n_elements
    xg, wg = gauss_legendre(n_gauss)
    gr, gz, gj, gnr, gnz, gN = element_points(X, xg)  # (E, g)
    wreg = (wg * gj * gr)[..., None] * gN  # (E, g, 3)
    g0, h0 = (np.zeros((row_r.size, E, n_gauss)) for _ in range(2))
    i, e = np.nonzero(use)  # only there: a pair left out may have a point on its row (ρ = 0)
    g0[i, e], h0[i, e] = static_ring_kernels(row_r[i, None], row_z[i, None], gr[e], gz[e],
                                             gnr[e], gnz[e])
    cols = boundary.elements[:, None, :].repeat(n_gauss, 1)  # (E, g, 3)
    nodal = scipy.sparse.csr_matrix(
        (wreg.ravel(), (np.repeat(np.arange(E * n_gauss), 3), cols.ravel())),
        shape=(E * n_gauss, boundary.n_nodes))  # duplicates (none here) would be summed
    return _Rule(n_gauss, gr, gz, gnr, gnz, wreg, g0, h0, nodal, np.nonzero(~use))


def _pair_points(boundary: Boundary, row_r, row_z, im, ie, xi, w) -> _Pairs:
    """:class:`_Pairs` of rows ``im`` × elements ``ie`` with the points ξ (P, q), weights w."""
    sr, sz, sj, snr, snz, sN = element_points(boundary.coordinates()[ie], xi)
    wsp = (w * sj * sr)[..., None] * sN  # (P, q, 3)
    g0, h0 = static_ring_kernels(row_r[im, None], row_z[im, None], sr, sz, snr, snz)
    return _Pairs(im, ie, sr, sz, snr, snz, wsp, g0, h0)


def element_quadrature(boundary: Boundary, row_r, row_z, row_node, *, n_gauss: int = 4,
                       n_side: int = 16, near_factor: float = 1.5, n_far: int | None = 3,
                       far_factor: float = 4.0) -> _Quadrature:
    """Quadrature points, weights, static kernels and C_static of rows × elements (no k).

    Rows on an element use the split rule at their local node (log singularity), rows closer than
    ``near_factor`` element lengths at the nearest point; the other pairs ``n_gauss`` Gauss
    points, or ``n_far`` where the row is farther than ``far_factor`` element lengths from the
    element (docs/bem.md; ``n_far`` None: ``n_gauss`` for all).
    """
    if n_far and far_factor <= near_factor:
        raise ValueError("element_quadrature: far_factor must exceed near_factor")
    X = boundary.coordinates()
    lengths = element_lengths(boundary)
    xi_star, dist = _nearest_xi(X, row_r, row_z)
    on_elem = (row_node[:, None, None] >= 0) & (boundary.elements[None] == row_node[:, None, None])
    singular = on_elem.any(-1)
    local = np.argmax(on_elem, axis=-1)
    xi_star = np.where(singular, np.array([-1.0, 0.0, 1.0])[local], xi_star)
    special = singular | (dist < near_factor * lengths[None])
    far = (dist > far_factor * lengths[None]) if n_far else ~special
    dense = _gauss_rule(boundary, row_r, row_z, n_far or n_gauss, far)
    im, ie = np.nonzero(~far & ~special)
    xg, wg = gauss_legendre(n_gauss)
    near = _pair_points(boundary, row_r, row_z, im, ie, np.broadcast_to(xg, (im.size, n_gauss)),
                        np.broadcast_to(wg, (im.size, n_gauss)))
    im, ie = np.nonzero(special)
    xi, w = _special_rule(xi_star[im, ie], n_side)  # (P, q)
    pairs = (near, _pair_points(boundary, row_r, row_z, im, ie, xi, w))
    cstat = 1.0 + np.einsum("meq,eq->m", dense.h0, dense.wreg.sum(-1))
    for pr in pairs:
        cstat += np.bincount(pr.im, np.einsum("pq,pq->p", pr.h0, pr.wsp.sum(-1)), row_r.size)
    return _Quadrature(row_r, row_z, dense, pairs, cstat)


def integral_operators(boundary: Boundary, row_r, row_z, row_node, k: float, n_max: int, *,
                       n_gauss: int = 4, n_side: int = 16, near_factor: float = 1.5,
                       n_far: int | None = 3, far_factor: float = 4.0,
                       n_phi: int | None = None, contract=None,
                       quadrature: _Quadrature | None = None) -> _Operators:
    """Element integrals ∫_e H_n N_a r′ds′, ∫_e G_n N_a r′ds′ for rows (ring points) × elements.

    ``row_node`` (rows,) is the boundary node index of each row (−1 for interior CHIEF rings):
    rows on an element use the split rule at their local node (log singularity); rows closer than
    ``near_factor`` element lengths use it at the nearest point; the other pairs ``n_gauss``
    Gauss points, ``n_far`` beyond ``far_factor`` element lengths. Also returns
    C_static = 1 + ∫_Γ H_0^s r′ds′ with the same quadrature. ``quadrature`` (from
    :func:`element_quadrature` for the same rows and options) skips the frequency-independent
    part.

    ``contract = (orders (K,), q (K, element·3, rhs))`` saves memory and time: H is then
    assembled to nodes, H (N+1, rows, node), and G is returned applied to q, G (K, rows, rhs)
    with G[k] = ∫G_{orders[k]} q_k; neither element-local array is stored.
    """
    quad = quadrature or element_quadrature(boundary, row_r, row_z, row_node, n_gauss=n_gauss,
                                            n_side=n_side, near_factor=near_factor,
                                            n_far=n_far, far_factor=far_factor)
    dense = quad.dense
    g = dense.g
    E = boundary.n_elements
    M = row_r.size
    N1 = n_max + 1
    # φ points per row chunk: the phase k(R* − ρ) ≤ 2k min(r, r′) ≤ 2kr of the row
    n_phi_max = n_phi or phi_points(k, 2 * row_r.max(), n_max)
    if contract is None:
        Hloc = np.empty((N1, M, E, 3), complex)
        Gloc = np.empty((N1, M, E, 3), complex)
    else:
        orders, qv = contract
        orders = np.asarray(orders)
        K, rhs = len(orders), qv.shape[-1]
        all_orders = np.array_equal(orders, np.arange(N1))
        Wq = _weighted_velocity(dense.wreg, qv)
        Hloc = np.zeros((N1, M, boundary.n_nodes), complex)  # nodal H
        Gloc = np.zeros((K, M, rhs), complex)  # G applied to q
    skip_m, skip_e = dense.skip
    order = np.argsort(row_r)
    rank = np.empty(M, int)
    rank[order] = np.arange(M)
    rows_per_chunk = max(1, _ROW_CHUNK // (E * g * n_phi_max))
    # kernels of one row chunk, reused (fresh arrays would page-fault on every chunk): G as
    # planes (Re G; Im G) for the real products with q, H interleaved (a complex array) for
    # the sparse product with the nodal weights
    buf_G = np.empty((N1, 2, min(rows_per_chunk, M) * E * g))
    buf_H = np.empty((N1, min(rows_per_chunk, M) * E * g, 2))
    for a in range(0, M, rows_per_chunk):
        s = order[a:a + rows_per_chunk]
        m = s.size
        shape = (m, E, g)
        with np.errstate(divide="ignore", invalid="ignore"):  # skipped pairs may have ρ = 0
            G, H = _ring_kernels_nt(
                np.broadcast_to(row_r[s, None, None], shape).ravel(),
                np.broadcast_to(row_z[s, None, None], shape).ravel(),
                np.broadcast_to(dense.gr, shape).ravel(), np.broadcast_to(dense.gz, shape).ravel(),
                np.broadcast_to(dense.gnr, shape).ravel(),
                np.broadcast_to(dense.gnz, shape).ravel(),
                k, n_max, n_phi or phi_points(k, 2 * row_r[s].max(), n_max),
                dense.g0[s].ravel(), dense.h0[s].ravel(),
                out=(buf_G[:, :, :m * E * g], buf_H[:, :m * E * g].transpose(0, 2, 1)))
        G, H = G.reshape(N1, 2, m, E, g), H.reshape(N1, 2, m, E, g)
        here = np.flatnonzero((rank[skip_m] >= a) & (rank[skip_m] < a + m))
        G[:, :, rank[skip_m[here]] - a, skip_e[here]] = 0.0  # pairs of the other rules
        H[:, :, rank[skip_m[here]] - a, skip_e[here]] = 0.0
        if contract is None:
            Hloc[:, s] = np.einsum("nmeg,ega->nmea", planes_to_complex(H), dense.wreg)
            Gloc[:, s] = np.einsum("nmeg,ega->nmea", planes_to_complex(G), dense.wreg)
        else:
            Hc = buf_H[:, :m * E * g].view(complex).reshape(N1 * m, E * g)
            Hloc[:, s] = (Hc @ dense.nodal_weights).reshape(N1, m, -1)
            Gk = G.reshape(N1, 2 * m, E * g)  # rows of Re G, then of Im G
            Gloc[:, s] = _apply_planes(Gk if all_orders else Gk[orders], Wq, rhs)

    for pairs in quad.pairs:  # near regular pairs, then singular and near-singular ones
        im, ie = pairs.im, pairs.ie
        P, q = pairs.sr.shape
        if P == 0:
            continue
        G, H = _ring_kernels_nt(
            np.repeat(row_r[im], q), np.repeat(row_z[im], q), pairs.sr.ravel(),
            pairs.sz.ravel(), pairs.snr.ravel(), pairs.snz.ravel(), k, n_max, n_phi_max,
            pairs.g0.ravel(), pairs.h0.ravel())
        H_sp = _weight_points(H.reshape(N1, 2, P, q), pairs.wsp)
        G_sp = _weight_points(G.reshape(N1, 2, P, q), pairs.wsp)
        if contract is None:
            Hloc[:, im, ie], Gloc[:, im, ie] = H_sp, G_sp
        else:  # H onto the nodes; G as a (rows × element·3) matrix applied to q
            _add_to_nodes(Hloc, im, boundary.elements[ie], H_sp)
            pattern = _csr_pattern(im, ie, (M, 3 * E))
            for i, n in enumerate(orders):
                Gloc[i] += pattern(G_sp[n]) @ qv[i]
    return _Operators(Hloc, Gloc, quad.c_static.copy())


def _add_to_nodes(out, rows, nodes, values):
    """out[n, rows[p], nodes[p, a]] += values[n, p, a] for pairs p (unique (row, element)) and
    local nodes a: for one a no (row, node) repeats when each node is the a-th node of one
    element (a chain of elements), so that each a is one indexed addition; otherwise the
    unbuffered ``np.add.at``."""
    for a in range(nodes.shape[1]):
        cols = nodes[:, a]
        key = rows * out.shape[-1] + cols
        if np.unique(key).size == key.size:
            out[:, rows, cols] += values[:, :, a]
        else:
            np.add.at(out, (slice(None), rows, cols), values[:, :, a])


def _csr_pattern(im, ie, shape):
    """A function of element-local values (P, 3) of the pairs (``im``, ``ie``) returning the
    sparse (rows × element·3) matrix with them at (im, 3ie + a): the index structure (sorting
    of the entries) is built once for all harmonics."""
    rows = np.repeat(im, 3)
    local = (3 * ie[:, None] + np.arange(3)).ravel()
    order = np.lexsort((local, rows))
    indptr = np.concatenate([[0], np.cumsum(np.bincount(rows, minlength=shape[0]))])
    indices = local[order]

    def matrix(values):
        return scipy.sparse.csr_matrix((values.reshape(-1)[order], indices, indptr), shape=shape)
    return matrix


def incidence(boundary: Boundary) -> scipy.sparse.csr_matrix:
    """Sparse map (element·3, node) from element-local node values to global nodes."""
    E = boundary.n_elements
    return scipy.sparse.csr_matrix(
        (np.ones(3 * E), (np.arange(3 * E), boundary.elements.ravel())),
        shape=(3 * E, boundary.n_nodes))


# ----------------------------------------------------------------------------- CHIEF rings
def _outline_segments(boundary: Boundary, per_element: int = 4):
    """Chords approximating Γ: start (S, 2) and end (S, 2) points."""
    xs = np.linspace(-1.0, 1.0, per_element + 1)
    yr, yz, _, _, _, _ = element_points(boundary.coordinates(), xs)
    pts = np.stack([yr, yz], -1)
    return pts[:, :-1].reshape(-1, 2), pts[:, 1:].reshape(-1, 2)


def section_area(boundary: Boundary) -> float:
    """Area of the (r, z) cross-section enclosed by Γ (and the axis where Γ ends on it), m²."""
    a, b = _outline_segments(boundary, 8)
    return 0.5 * float(np.sum(a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1]))


def _inside(points, a, b):
    """Even–odd test with a ray towards +r (the axis closure is never crossed): the crossing
    radius is computed for the segments that straddle the point's z only."""
    i, s = np.nonzero((a[None, :, 1] > points[:, 1:]) != (b[None, :, 1] > points[:, 1:]))
    rc = a[s, 0] + (points[i, 1] - a[s, 1]) * (b[s, 0] - a[s, 0]) / (b[s, 1] - a[s, 1])
    return np.bincount(i[rc > points[i, 0]], minlength=len(points)) % 2 == 1


def _depth_and_thickness(points, a, b):
    """Distance d to Γ ∪ axis and local thickness d + (ray distance to the opposite side).

    Points (P, 2) × segments a → b (S, 2) as (P, S) arrays of the r and z components."""
    abr, abz = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    pr, pz = points[:, :1], points[:, 1:]
    apr, apz = pr - a[:, 0], pz - a[:, 1]
    s = np.clip((apr * abr + apz * abz) / (abr * abr + abz * abz), 0.0, 1.0)
    dr, dz = pr - (a[:, 0] + s * abr), pz - (a[:, 1] + s * abz)  # point − foot
    dist = np.sqrt(dr * dr + dz * dz)
    rows = np.arange(len(points))
    j = np.argmin(dist, axis=1)
    d = dist[rows, j]
    u = np.stack([dr[rows, j], dz[rows, j]], axis=1) / d[:, None]
    on_axis = points[:, 0] < d
    d = np.where(on_axis, points[:, 0], d)
    u = np.where(on_axis[:, None], np.array([1.0, 0.0]), u)
    ur, uz = u[:, :1], u[:, 1:]
    cross = ur * abz - uz * abr
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (apz * abr - apr * abz) / cross
        sp = (apz * ur - apr * uz) / cross
    hit = (t > 1e-12 * (1 + d[:, None])) & (sp >= 0) & (sp <= 1)
    t_hit = np.where(hit, t, np.inf).min(axis=1)
    with np.errstate(divide="ignore"):
        t_axis = np.where(u[:, 0] < 0, points[:, 0] / -u[:, 0], np.inf)
    return d, d + np.minimum(t_hit, t_axis)


def chief_points(boundary: Boundary, count: int, *, seed: int = 0, min_depth: float = 0.25,
                 candidates: int = 4000):
    """Interior CHIEF rings (r, z): random points at least ``min_depth`` × local thickness from Γ
    and from the axis, spread over the section by farthest-point sampling (docs/bem.md, CHIEF).
    """
    rng = np.random.default_rng(seed)
    a, b = _outline_segments(boundary)
    lo = np.array([boundary.r.min(), boundary.z.min()])
    hi = np.array([boundary.r.max(), boundary.z.max()])
    pts = lo + (hi - lo) * rng.random((candidates, 2))
    block = 128  # candidates per block: (block × segments) work arrays stay in cache
    inside = np.concatenate([_inside(pts[i:i + block], a, b) for i in range(0, len(pts), block)])
    pts = pts[inside]
    if len(pts):
        d, thick = (np.concatenate(v) for v in zip(*(
            _depth_and_thickness(pts[i:i + block], a, b) for i in range(0, len(pts), block)),
            strict=True))
        pts = pts[d >= min_depth * thick]
    if len(pts) == 0:
        raise ValueError(
            "chief_points: found no interior point; is Γ closed and counter-clockwise?")
    chosen = [int(rng.integers(len(pts)))]
    dmin = np.linalg.norm(pts - pts[chosen[0]], axis=1)
    for _ in range(min(count, len(pts)) - 1):
        chosen.append(int(np.argmax(dmin)))
        dmin = np.minimum(dmin, np.linalg.norm(pts - pts[chosen[-1]], axis=1))
    return pts[chosen, 0], pts[chosen, 1]


def default_chief_count(boundary: Boundary, frequency_max: float, c0: float = SOUND_SPEED) -> int:
    """8 + 2 rings per λ² of section area at the highest frequency, at most 64."""
    lam = c0 / frequency_max
    return int(min(64, 8 + np.ceil(2 * section_area(boundary) / lam ** 2)))


def far_field(boundary: Boundary, k: float, n_values, p, q, *, n_gauss: int = 4,
              n_theta: int | None = None):
    """Far-field amplitude F_n(ϑ) of nodal pressures p (n, node, rhs) and element-wise
    q = ∂p/∂n (n, element·3, rhs), and the weights w (θ,) of GL in cos ϑ: W = (π/ρ0c0) Σ_θ w |F|².

    F_n(ϑ) = ½ ∫_Γ [p ∂E/∂n′ − E q] r′ds′ with E = iⁿ J_n(kr′sinϑ) e^{ikz′cosϑ} and
    ∂E/∂n′ = iⁿ [k sinϑ n_r′ J_n′ + ik cosϑ n_z′ J_n] e^{ikz′cosϑ} (docs/bem.md). p and q are
    interpolated to the Gauss points first, so that each n is a few matrix products
    (θ × Gauss points) · (Gauss points × rhs) and no operator to the nodes is formed. The GL
    nodes μ = cos ϑ are symmetric: at ±μ the Bessel factors agree and e^{±ikz′μ} = c ± is, so the
    products are real ones, (cJ)X and (sJ)X, at the μ ≤ 0 half and give both halves.
    """
    n_values = np.asarray(n_values)
    extent = 2 * boundary.r.max() + np.ptp(boundary.z)
    n_theta = n_theta or int(np.ceil(k * extent) + 20 + np.abs(n_values).max())
    mu, wt = gauss_legendre(n_theta)
    half = (n_theta + 1) // 2  # μ ≤ 0; the node μ = 0 of an odd rule is its own mirror
    mu_h = mu[:half]
    sin_t = np.sqrt(1.0 - mu_h * mu_h)
    xg, wg = gauss_legendre(n_gauss)
    yr, yz, jac, nr, nz, N = element_points(boundary.coordinates(), xg)
    E, rhs = boundary.n_elements, p.shape[-1]
    weight = 0.5 * wg * jac * yr  # (E, g): ½ r′ds′
    p_g = (N @ p[:, boundary.elements]) * weight[..., None]  # (n, E, g, rhs)
    q_g = (N @ q.reshape(-1, E, 3, rhs)) * weight[..., None]
    P_r = (p_g * nr[..., None]).reshape(n_values.size, -1, rhs)  # (n, E·g, rhs)
    PQ = np.concatenate([p_g * (nz[..., None] * 1j * k), -q_g], -1).reshape(
        n_values.size, -1, 2 * rhs)
    orders = np.abs(n_values)
    J = bessel_j_orders(int(orders.max()) + 1, k * yr.reshape(1, -1) * sin_t[:, None])
    arg = k * yz.reshape(1, -1) * mu_h[:, None]  # (θ/2, E·g)
    cos_p, sin_p = np.cos(arg), np.sin(arg)
    F = np.empty((n_values.size, n_theta, rhs), complex)
    mirror = np.arange(n_theta - 1, n_theta - 1 - half, -1)  # index of −μ
    for i, order in enumerate(orders):  # one n at a time: bounded memory
        # E_{−n} = E_n: i^{−n} J_{−n} = i^{−n} (−1)^n J_n = iⁿ J_n
        dJ = 0.5 * ((J[order - 1] if order > 0 else -J[1]) - J[order + 1])  # J_n′
        both_c, both_s = _real_product(J[order], cos_p, sin_p, PQ[i])  # (θ/2, 2 rhs) each
        dj_c, dj_s = _real_product(dJ, cos_p, sin_p, P_r[i])
        ks = (k * sin_t)[:, None]
        for sign, index in ((1.0, slice(0, half)), (-1.0, mirror)):
            both = both_c + sign * 1j * both_s  # (phase J) PQ at ±μ
            F[i, index] = (1j ** order) * (ks * (dj_c + sign * 1j * dj_s)
                                           + sign * mu_h[:, None] * both[:, :rhs]
                                           + both[:, rhs:])
    return F, wt


def _real_product(bessel, cos_p, sin_p, X):
    """(c·J) X and (s·J) X (θ, cols) complex, by real matrix products with the real and
    imaginary parts of X (points, cols) side by side."""
    cols = X.shape[-1]
    Xr = np.concatenate([X.real, X.imag], axis=-1)
    out_c, out_s = ((bessel * trig) @ Xr for trig in (cos_p, sin_p))
    return (out_c[:, :cols] + 1j * out_c[:, cols:], out_s[:, :cols] + 1j * out_s[:, cols:])


def _weight_points(planes, weights):
    """Σ_g values[t, e, g] weights[e, g, a] → complex (t, e, a) for the real and imaginary
    planes (t, 2, e, g) of the values and real weights, as one batched real matrix product
    over e (``einsum`` would promote the weights to complex and loop without BLAS)."""
    T, _, E, g = planes.shape
    out = np.matmul(planes.transpose(2, 0, 1, 3).reshape(E, 2 * T, g), weights)
    return planes_to_complex(out.reshape(E, T, 2, -1).transpose(1, 2, 0, 3))


def _weighted_velocity(wreg, qv):
    """q at the Gauss points with the regular weights, Wq[k, (e, g), r] = Σ_a wreg[e, g, a]
    q_k[e, a, r], as its real and imaginary parts (None where a part is zero: the wheel's
    q = −ikρ0c0 ψ with real ψ is purely imaginary)."""
    K, E3, rhs = qv.shape
    return tuple(
        np.einsum("ega,kear->kegr", wreg, part.reshape(K, E3 // 3, 3, rhs)).reshape(K, -1, rhs)
        if np.any(part) else None for part in (qv.real, qv.imag))


def _apply_planes(Gk, Wq, rhs):
    """Complex G·q (K, m, rhs) from the planes Gk (K, 2m, points) = (Re G; Im G) and the parts
    (Re, Im) of Wq (K, points, rhs) of :func:`_weighted_velocity`, by real matrix products:
    Re = Re G Re W − Im G Im W, Im = Im G Re W + Re G Im W."""
    m = Gk.shape[1] // 2
    out = np.zeros((Gk.shape[0], m, rhs), complex)
    if Wq[0] is not None:
        prod = np.matmul(Gk, Wq[0])
        out.real += prod[:, :m]
        out.imag += prod[:, m:]
    if Wq[1] is not None:
        prod = np.matmul(Gk, Wq[1])
        out.real -= prod[:, m:]
        out.imag += prod[:, :m]
    return out


# ----------------------------------------------------------------------------- solver
def nodal_to_elementwise(boundary: Boundary, nodal) -> np.ndarray:
    """Element-wise values (element, 3, …) of a nodal field (node, …)."""
    return np.asarray(nodal)[boundary.elements]


@dataclass
class RadiationResult:
    """BEM solution at one frequency: pressure p (n, node, rhs), far field F (n, θ, rhs),
    far-field weights (θ,), radiation resistance R (n, rhs, rhs) and power W (n, rhs)."""

    pressure: np.ndarray
    far_field: np.ndarray
    theta_weights: np.ndarray
    resistance: np.ndarray
    power: np.ndarray


class RadiationProblem:
    """Exterior radiation problem of one boundary for many frequencies, harmonics and velocities.

    CHIEF rings are chosen once (for ``frequency_max``) and checked by C_static ≈ 0; the check
    rejects rings outside the body. ``solve`` assembles the integral operators for all n at once,
    solves the (collocation + CHIEF) system by least squares per n for all right-hand sides and
    returns far-field power and modal radiation resistance.
    """

    def __init__(self, boundary: Boundary, frequency_max: float, *, rho0: float = AIR_DENSITY,
                 c0: float = SOUND_SPEED, chief_count: int | None = None, chief_seed: int = 0,
                 n_gauss: int = 4, n_side: int = 16, near_factor: float = 1.5,
                 n_far: int | None = 3, far_factor: float = 4.0):
        self.boundary = boundary
        self.rho0, self.c0 = rho0, c0
        self.opts = dict(n_gauss=n_gauss, n_side=n_side, near_factor=near_factor, n_far=n_far,
                         far_factor=far_factor)
        if chief_count is None:
            chief_count = default_chief_count(boundary, frequency_max, c0)
        cr, cz = chief_points(boundary, chief_count, seed=chief_seed) if chief_count else (
            np.empty(0), np.empty(0))
        good = np.zeros(0, bool)
        if cr.size:  # a ring outside the body has C = 1 + ∫H_0^s ≠ 0 (docs/bem.md)
            quad = element_quadrature(boundary, cr, cz, np.full(cr.size, -1), **self.opts)
            good = np.abs(quad.c_static) < 1e-4
        self.chief_r, self.chief_z = cr[good], cz[good]
        self.chief_rejected = int(np.count_nonzero(~good))
        n = boundary.n_nodes
        self.row_r = np.concatenate([boundary.r, self.chief_r])
        self.row_z = np.concatenate([boundary.z, self.chief_z])
        self.row_node = np.concatenate([np.arange(n), np.full(self.chief_r.size, -1)])
        self.incidence = incidence(boundary)
        self._quadrature = None

    @property
    def quadrature(self) -> _Quadrature:
        """Frequency-independent quadrature of all rows (computed once, reused per frequency)."""
        if self._quadrature is None:
            self._quadrature = element_quadrature(self.boundary, self.row_r, self.row_z,
                                                  self.row_node, **self.opts)
        return self._quadrature

    def system(self, frequency: float, n_max: int, contract=None):
        """Matrices A (N+1, rows, node), B (N+1, rows, element·3) with A p = B q, q = −ikρ0c0 v,
        and C_static (rows,). With ``contract = (orders, q)`` (see :func:`integral_operators`)
        returns A and B q (K, rows, rhs) instead, without storing B."""
        k = 2 * np.pi * frequency / self.c0
        ops = integral_operators(self.boundary, self.row_r, self.row_z, self.row_node, k, n_max,
                                 contract=contract, quadrature=self.quadrature, **self.opts)
        n = self.boundary.n_nodes
        c = ops.c_static[:n]
        if np.any(c > 1 + 1e-6) or np.any(c < -1e-6):
            raise ValueError(
                f"boundary: solid-angle factor C outside [0, 1] (range {c.min():.3g}.."
                f"{c.max():.3g}); the generator curve must run counter-clockwise in (r, z) "
                "(outward normal (dz/ds, -dr/ds)) and be closed (or end on the axis)")
        rows = self.row_r.size
        E3 = 3 * self.boundary.n_elements
        if contract is None:
            A = -(self.incidence.T @ ops.H.reshape(-1, E3).T).T.reshape(n_max + 1, rows, n)
        else:
            A = ops.H
            A *= -1.0
        A[:, np.arange(n), np.arange(n)] += c
        if contract is not None:
            return A, ops.G
        ops.H = None  # free the element-local H before the solve (memory)
        B = ops.G.reshape(n_max + 1, rows, E3)
        B *= -1.0
        return A, B, ops.c_static

    def solve(self, frequency: float, n_values, velocity) -> RadiationResult:
        """Solve for harmonics ``n_values`` with element-wise normal velocities.

        velocity: (element, 3, rhs) shared by all n, or (n, element, 3, rhs), complex amplitude of
        the outward normal velocity of the harmonic e^{inθ} (m/s).
        """
        n_values = np.atleast_1d(np.asarray(n_values, int))
        v = np.asarray(velocity)
        E = self.boundary.n_elements
        if v.ndim == 3:
            v = np.broadcast_to(v, (n_values.size, *v.shape))
        if v.ndim != 4 or v.shape[1:3] != (E, 3) or v.shape[0] != n_values.size:
            raise ValueError(f"velocity: expected shape (n, {E}, 3, rhs) or ({E}, 3, rhs), "
                             f"got {np.shape(velocity)}")
        k = 2 * np.pi * frequency / self.c0
        orders = np.abs(n_values)
        q = (-1j * k * self.rho0 * self.c0) * v.reshape(n_values.size, 3 * E, -1)
        A, Gq = self.system(frequency, int(orders.max()), contract=(orders, q))
        p = np.empty((n_values.size, self.boundary.n_nodes, q.shape[-1]), complex)
        n = self.boundary.n_nodes
        for i, order in enumerate(orders):  # one factorisation per harmonic, all rhs at once
            p[i] = least_squares(A[order], -Gq[i], n)
        F, wt = far_field(self.boundary, k, n_values, p, q)
        scale = np.pi / (self.rho0 * self.c0)
        R = scale * np.einsum("t,nti,ntj->nij", wt, F.conj(), F)
        return RadiationResult(p, F, wt, R, np.real(np.einsum("nii->ni", R)))


_RCOND_MIN = 1e-4  # below it (near an irregular frequency) the LU route gives way to QR


def least_squares(A, b, n: int) -> np.ndarray:
    """Least-squares solution x of the collocation rows A₁ (n, n) and CHIEF rows A₂ (c, n),
    A = [A₁; A₂], against b (n + c, rhs), by the LU factors of the square block A₁.

    With C = A₂A₁⁻¹ and y = A₁x the problem is min ‖y − b₁‖² + ‖Cy − b₂‖², solved by
    y = b₁ + Cᴴ(I + CCᴴ)⁻¹(b₂ − Cb₁) (docs/bem.md, CHIEF): with W = A₁⁻ᴴA₂ᴴ (= Cᴴ),
    (I + WᴴW) z = b₂ − Wᴴb₁ (a c × c positive definite system) and x = A₁⁻¹(b₁ + W z), so the
    factors are applied to the c columns of A₂ᴴ and to the rhs columns only. The LU factors
    cost half the Householder QR of [A | b]; where A₁ is close to singular (estimated
    reciprocal condition below ``_RCOND_MIN``: near an irregular frequency, where the CHIEF
    rows carry the solution) the QR route is taken instead (:func:`_least_squares_qr`).
    """
    A1, A2 = A[:n], A[n:]
    lu = scipy.linalg.lu_factor(A1, check_finite=False)
    norm = np.abs(A1).sum(axis=0).max()
    rcond, _ = scipy.linalg.lapack.zgecon(lu[0], norm, norm="1")
    if rcond < _RCOND_MIN:
        return _least_squares_qr(A, b, n)
    if A2.shape[0] == 0:
        return scipy.linalg.lu_solve(lu, b, check_finite=False)
    W = scipy.linalg.lu_solve(lu, A2.conj().T, trans=2, check_finite=False)
    Wh = W.conj().T
    S = np.eye(A2.shape[0]) + Wh @ W
    z = scipy.linalg.solve(S, b[n:] - Wh @ b[:n], assume_a="pos", check_finite=False)
    return scipy.linalg.lu_solve(lu, b[:n] + W @ z, check_finite=False)


def _least_squares_qr(A, b, n: int) -> np.ndarray:
    """:func:`least_squares` by the Householder QR of [A | b]: its top rows hold R and Qᴴb, so
    Q is never formed (half the work of QR + Qᴴb)."""
    aug = np.empty((A.shape[0], n + b.shape[-1]), complex, order="F")
    aug[:, :n], aug[:, n:] = A, b
    (Rm,) = scipy.linalg.qr(aug, mode="r", overwrite_a=True, check_finite=False)
    return scipy.linalg.solve_triangular(Rm[:n, :n], Rm[:n, n:], check_finite=False)


def surface_mean_square(boundary: Boundary, velocity) -> np.ndarray:
    """∫_Γ |v_n|² r ds (m³/s²) of element-wise velocities (element, 3, …); S⟨v²⟩ = π × this."""
    xg, wg = gauss_legendre(6)
    yr, _, jac, _, _, N = element_points(boundary.coordinates(), xg)
    vq = np.einsum("eqa,ea...->eq...", N, np.asarray(velocity))
    w = wg * jac * yr
    return np.einsum("eq,eq...->...", w, np.abs(vq) ** 2)


def radiation_efficiency(boundary: Boundary, power, velocity, rho0=AIR_DENSITY, c0=SOUND_SPEED):
    """σ = W / (ρ0c0 S⟨v²⟩) with S⟨v²⟩ = π∫|v_n|² r ds for a harmonic e^{inθ} (docs/bem.md)."""
    return np.asarray(power) / (rho0 * c0 * np.pi * surface_mean_square(boundary, velocity))


def radiated_power(boundary, n: int, frequency: float, normal_velocity, **options) -> float:
    """Sound power (W) radiated by the harmonic e^{inθ} of outward normal velocity.

    ``normal_velocity``: complex amplitude at the boundary nodes (node,) or element-wise
    (element, 3). ``boundary`` is a :class:`Boundary` or the dataset of
    :func:`boundary_from_mesh`. Options go to :class:`RadiationProblem`.
    """
    b = as_boundary(boundary)
    v = np.asarray(normal_velocity)
    if v.shape == (b.n_nodes,):
        v = nodal_to_elementwise(b, v)
    if v.shape != (b.n_elements, 3):
        raise ValueError(f"normal_velocity: expected shape ({b.n_nodes},) or ({b.n_elements}, 3),"
                         f" got {v.shape}")
    problem = RadiationProblem(b, frequency, **options)
    return float(problem.solve(frequency, [n], v[..., None]).power[0, 0])
