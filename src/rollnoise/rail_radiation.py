"""Radiation efficiency of the rail from a 2.5-D boundary-element model of its cross-section.

Formulation (``docs/bem.md``, "The 2.5-D model of the rail"). Time factor e^{+iωt}, k = ω/c0.
The rail is a prismatic body along x whose section (a closed polygon in the (y, z) plane,
z upward) vibrates as a rigid section with a travelling wave e^{−i k_x x}. The pressure
P(y, z) e^{−i k_x x} obeys the 2-D Helmholtz equation with κ² = k² − k_x²; with the normal n
out of the steel into the air and q = ∂P/∂n = −ikρ0c0 v_n, a collocation point x of Γ gives

    C(x) P(x) − ∮_Γ ∂G/∂n_y P ds_y = −∮_Γ G q ds_y,                          (bem.md, BIE)

    G = −(i/4) H0^(2)(κ r)        for k_x < k (radiating),
    G = K0(γ r) / (2π), γ² = −κ²   for k_x > k (no propagating wave: W' = 0),

both → −ln(r)/(2π) as r → 0, the Green's function of −δ; H0^(2) (not H0^(1)) is the outgoing
wave of e^{+iωt}, matching G = e^{−ikR}/(4πR) of the wheel's 3-D model. The free term C comes
from the static identity C = 1 + ∮ ∂G_s/∂n ds with G_s = −ln(r)/(2π) and the same quadrature
(½ on smooth parts, 1 − α/2π at a corner of interior angle α, 0 inside the body). Irregular
frequencies are removed by CHIEF rows (C = 0 at interior points) and a least-squares solve. A
rigid ground plane z = z_g adds the image term G(x, y′), y′ = (y, 2z_g − z), to G (the
half-space Green's function with ∂G/∂n = 0 on the plane).

Discretisation: quadratic 3-node elements (``rollnoise.radiation.shape_functions``),
collocation at the nodes, pressure nodal, normal velocity element-wise (it jumps at corners).
The log singularity of G on the element through the collocation point, and near-singular
element–row pairs, use a split rule at the nearest point with the cubic map
ξ = ξ* + (±1 − ξ*)u³, whose Jacobian 3u² removes the logarithm.

Power per unit length from the far field (positive by construction, free of the cancellation
of ½ Re ∮ P v_n* ds when σ ≪ 1), radiation efficiency σ = W′/(ρ0c0 ∮⟨v_n²⟩ ds) with
⟨v_n²⟩ = ½|v_n|², for the vertical (v_n = n_z) and lateral (v_n = n_y) rigid-section motions.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.special as sp
import xarray as xr

from rollnoise.radiation import AIR_DENSITY, SOUND_SPEED, element_points, gauss_legendre
from rollnoise.rail_profile import (
    DEFAULT_PROFILE,
    DEFAULT_WAVENUMBER_RATIOS,
    PROFILE_TAGS,
    SONIC_GAP,
    ProfileError,
    read_profile,
    signed_area,
)

DIRECTIONS = ("vertical", "lateral")


# ----------------------------------------------------------------------------- geometry
@dataclass(frozen=True)
class Section:
    """Quadratic line elements on the closed section outline Γ in the (y, z) plane.

    ``elements`` (element, 3) holds node indices (start, middle, end) traversed counter-clockwise
    in (y, z), so that the outward normal is (dz/ds, −dy/ds) (``radiation.element_points``).
    ``tag`` (element,) indexes ``tag_names``.
    """

    y: np.ndarray
    z: np.ndarray
    elements: np.ndarray
    tag: np.ndarray
    tag_names: tuple[str, ...]

    @property
    def n_nodes(self) -> int:
        return self.y.size

    @property
    def n_elements(self) -> int:
        return self.elements.shape[0]

    def coordinates(self) -> np.ndarray:
        """Element node coordinates (element, 3, 2), last axis (y, z)."""
        return np.stack([self.y[self.elements], self.z[self.elements]], axis=-1)

    def mask(self, tags) -> np.ndarray:
        """Elements whose tag name is in ``tags`` (element,) bool."""
        wanted = [i for i, name in enumerate(self.tag_names) if name in set(tags)]
        return np.isin(self.tag, wanted)


def section_from_polygon(vertices, edge_tags, max_length: float) -> Section:
    """Γ from a counter-clockwise polygon: each edge (vertex i → i+1, closing) split into equal
    straight quadratic elements no longer than ``max_length`` (m); element tags from the edge."""
    v = np.asarray(vertices, float)
    if signed_area(v) <= 0:
        raise ProfileError("section_from_polygon: the polygon must be counter-clockwise")
    names = tuple(dict.fromkeys(edge_tags))
    ends = np.roll(v, -1, axis=0)
    pts, el_tag = [], []
    for a, b, t in zip(v, ends, edge_tags, strict=True):
        m = max(1, int(np.ceil(np.linalg.norm(b - a) / max_length - 1e-9)))
        s = np.linspace(0.0, 1.0, 2 * m + 1)[:-1]
        pts.append(a + s[:, None] * (b - a))
        el_tag += [names.index(t)] * m
    pts = np.concatenate(pts)
    n_el = len(el_tag)
    idx = np.stack([2 * np.arange(n_el), 2 * np.arange(n_el) + 1, 2 * np.arange(n_el) + 2], 1)
    idx %= len(pts)
    return Section(pts[:, 0], pts[:, 1], idx, np.asarray(el_tag), names)


def circle_section(radius: float, n_elements: int, centre=(0.0, 0.0),
                   tag: str = "surface") -> Section:
    """A circle of ``radius`` as ``n_elements`` curved quadratic elements (nodes on the circle),
    counter-clockwise: the validation body of the cylinder checks."""
    theta = np.linspace(0.0, 2 * np.pi, 2 * n_elements + 1)[:-1]
    y = centre[0] + radius * np.cos(theta)
    z = centre[1] + radius * np.sin(theta)
    idx = np.stack([2 * np.arange(n_elements), 2 * np.arange(n_elements) + 1,
                    2 * np.arange(n_elements) + 2], 1) % (2 * n_elements)
    return Section(y, z, idx, np.zeros(n_elements, int), (tag,))


def element_length(frequency_max: float, c0: float = SOUND_SPEED,
                   elements_per_wavelength: float = 6.0, max_length: float = 0.01) -> float:
    """Largest element length (m): λ/epw at the highest frequency, at most ``max_length`` (the
    geometric resolution). The 2-D wavelength 2π/κ ≥ λ, so λ/epw holds for every k_x."""
    return min(c0 / frequency_max / elements_per_wavelength, max_length)


def element_lengths(section: Section, n_gauss: int = 6) -> np.ndarray:
    """Arc length of every element (m)."""
    x, w = gauss_legendre(n_gauss)
    return element_points(section.coordinates(), x)[2] @ w


def node_normals(section: Section) -> np.ndarray:
    """Outward unit normal at the three nodes of every element (element, 3, 2) = (n_y, n_z)."""
    _, _, _, ny, nz, _ = element_points(section.coordinates(), np.array([-1.0, 0.0, 1.0]))
    return np.stack([ny, nz], axis=-1)


def radiating_width(section: Section, radiating, direction: str) -> float:
    """b = ∮ (n·e)² ds over the radiating elements (m), e the unit vector of the motion: with it
    the rail's power is W = ρ0c0 σ b ∫⟨v²⟩dx for the rail's mean-square velocity ⟨v²⟩ (a rigid
    section: v_n = v n·e, so ∮⟨v_n²⟩ds = b ⟨v²⟩)."""
    x, w = gauss_legendre(6)
    _, _, jac, ny, nz, _ = element_points(section.coordinates(), x)
    comp = nz if direction == "vertical" else ny
    return float(np.sum((comp ** 2 * jac * w)[np.asarray(radiating, bool)]))


def rigid_velocity(section: Section, radiating, directions=DIRECTIONS) -> np.ndarray:
    """Element-wise normal velocity (element, 3, direction) of the rigid-section motions with
    unit velocity: v_n = n_z (vertical, z upward) and v_n = n_y (lateral); zero on elements not
    radiating (held still)."""
    n = node_normals(section)
    comps = {"vertical": n[..., 1], "lateral": n[..., 0]}
    v = np.stack([comps[d] for d in directions], axis=-1)
    return v * np.asarray(radiating, bool)[:, None, None]


# ----------------------------------------------------------------------------- kernels
def green_2d(r, k: float, kx: float):
    """The 2.5-D Green's function G(r) and dG/dr for the wavenumber k_x along the axis:

    κ² = k² − k_x² > 0:  G = −(i/4) H0^(2)(κr),  dG/dr = (i/4) κ H1^(2)(κr)  (H0′ = −H1);
    κ² < 0 (γ = √(k_x² − k²)):  G = K0(γr)/(2π),  dG/dr = −γ K1(γr)/(2π).

    Both solve (∇² + κ²)G = −δ (e^{+iωt}: H^(2) is outgoing, K0 decays), as the 3-D
    e^{−ikR}/(4πR) integrated along x with e^{−ik_x x} (the 2.5-D Green's function, e.g.
    Duhamel, J. Sound Vib. 197, 1996, 547–571; docs/bem.md, "Formulation"). H^(2) = J − iY
    from the cephes J0, Y0, J1, Y1."""
    kappa2 = k * k - kx * kx
    if kappa2 > 0:
        kappa = np.sqrt(kappa2)
        x = kappa * r
        g = np.empty(x.shape, complex)
        dg = np.empty(x.shape, complex)
        g.real, g.imag = -0.25 * sp.y0(x), -0.25 * sp.j0(x)       # −(i/4)(J0 − iY0)
        dg.real, dg.imag = 0.25 * kappa * sp.y1(x), 0.25 * kappa * sp.j1(x)
        return g, dg
    if kappa2 < 0:
        gamma = np.sqrt(-kappa2)
        x = gamma * r
        return sp.k0(x) / (2 * np.pi) + 0j, -gamma * sp.k1(x) / (2 * np.pi) + 0j
    raise ValueError("green_2d: k_x = k (κ = 0) has no 2-D Green's function; avoid β = 1")


def static_green_2d(r):
    """The static (Laplace) Green's function G_s = −ln(r)/(2π) and dG_s/dr = −1/(2πr)."""
    return -np.log(r) / (2 * np.pi), -1.0 / (2 * np.pi * r)


# ----------------------------------------------------------------------------- quadrature
def _nearest_xi(X, points, n_samples=41):
    """ξ* of the point of each element nearest each row point and the distance, (M, E) each,
    from ``n_samples`` samples per element (the nodes ξ = −1, 0, 1 among them)."""
    xs = np.linspace(-1.0, 1.0, n_samples)
    yy, yz, _, _, _, _ = element_points(X, xs)                     # (E, S)
    d2 = (points[:, 0, None, None] - yy) ** 2 + (points[:, 1, None, None] - yz) ** 2
    j = np.argmin(d2, axis=-1)
    return xs[j], np.sqrt(np.take_along_axis(d2, j[..., None], -1)[..., 0])


def split_rule(xi_star, n_side: int):
    """Rule on [−1, 1] split at ξ* with ξ = ξ* + (±1 − ξ*)u³ on each side, u ∈ [0, 1] by
    Gauss–Legendre (``n_side`` points): the Jacobian 3u² cancels a logarithmic singularity at
    ξ* (and clusters points there for a near-singular pair). ξ* at an end: one side of length 2
    with 2 ``n_side`` points. Returns ξ (P, 2 n_side) and weights (P, 2 n_side)."""
    x, w = gauss_legendre(n_side)
    u, wu = 0.5 * (x + 1.0), 0.5 * w
    x2, w2 = gauss_legendre(2 * n_side)
    u2, wu2 = 0.5 * (x2 + 1.0), 0.5 * w2
    x0 = np.asarray(xi_star, float)[:, None]
    lo, hi = -1.0 - x0, 1.0 - x0
    xi = np.concatenate([x0 + lo * u ** 3, x0 + hi * u ** 3], axis=1)
    wt = np.concatenate([-lo * 3 * u ** 2 * wu, hi * 3 * u ** 2 * wu], axis=1)
    end = np.abs(x0[:, 0]) > 1.0 - 1e-12
    side = np.where(x0 > 0, -2.0, 2.0)
    xi_end = np.clip(x0, -1, 1) + side * u2 ** 3
    w_end = np.broadcast_to(2.0 * 3 * u2 ** 2 * wu2, xi_end.shape)
    return np.where(end[:, None], xi_end, xi), np.where(end[:, None], w_end, wt)


@dataclass
class PairRule:
    """Frequency-independent quadrature of rows × elements for one geometry (direct or image).

    Regular pairs: distances ``R`` (M, E, Q), ``D`` = (y − x)·n_y (M, E, Q) and the weights
    ``W`` (E, Q, 3) = w |dy/dξ| N_a. Special pairs (``im``, ``ie``) (P,): the split rule at the
    nearest point, ``Rs``, ``Ds`` (P, S) and ``Ws`` (P, S, 3)."""

    R: np.ndarray
    D: np.ndarray
    W: np.ndarray
    im: np.ndarray
    ie: np.ndarray
    Rs: np.ndarray
    Ds: np.ndarray
    Ws: np.ndarray

    def integrate(self, kernel):
        """∫ K N_a ds (M, E, 3) for every kernel of ``kernel(R, D)`` (a tuple of arrays), regular
        pairs with their special ones replaced."""
        out = []
        for reg, spec in zip(kernel(self.R, self.D), kernel(self.Rs, self.Ds), strict=True):
            full = np.einsum("meq,eqa->mea", reg, self.W)
            full[self.im, self.ie] = np.einsum("ps,psa->pa", spec, self.Ws)
            out.append(full)
        return out

    def operators(self, kernel, elements, n_nodes, q):
        """The double-layer matrix ∫ H P ds onto the nodal pressure (M, node) and the
        single-layer product ∫ G q ds (M, c) for ``kernel(R, D)`` = (G, H), without forming
        the (M, E, 3) element integrals: the regular rule is one matrix product with the
        weights scattered onto the nodes (regular values of special pairs zeroed), the special
        pairs are added by index."""
        reg_g, reg_h = kernel(self.R, self.D)
        spec_g, spec_h = kernel(self.Rs, self.Ds)
        reg_g[self.im, self.ie] = 0.0
        reg_h[self.im, self.ie] = 0.0
        m = reg_g.shape[0]
        wn = self._node_weights(elements, n_nodes)                   # (E·Q, node)
        H = (reg_h.reshape(m, -1).real @ wn) + 1j * (reg_h.reshape(m, -1).imag @ wn)
        np.add.at(H, (self.im[:, None], elements[self.ie]),
                  np.einsum("ps,psa->pa", spec_h, self.Ws))
        qw = np.einsum("eqa,eac->eqc", self.W, q).reshape(-1, q.shape[-1])
        Gq = reg_g.reshape(m, -1) @ qw
        np.add.at(Gq, self.im, np.einsum("ps,psa,pac->pc", spec_g, self.Ws, q[self.ie]))
        return H, Gq

    def _node_weights(self, elements, n_nodes):
        cached = getattr(self, "_wn", None)
        if cached is None:
            e, nq, _ = self.W.shape
            wn = np.zeros((e, nq, n_nodes))
            for a in range(3):
                np.add.at(wn, (np.arange(e)[:, None], np.arange(nq)[None], elements[:, a, None]),
                          self.W[..., a])
            cached = self._wn = wn.reshape(e * nq, n_nodes)
        return cached


def pair_rule(section: Section, rows, *, mirror_z: float | None = None, n_gauss: int = 3,
              n_side: int = 12, near_factor: float = 1.5) -> PairRule:
    """The quadrature of row points ``rows`` (M, 2) over the elements of ``section``, or of its
    mirror image in the plane z = ``mirror_z`` (image points y′ = (y, 2z_g − z), normals
    (n_y, −n_z)). Pairs nearer than ``near_factor`` element lengths (and the element through
    the row point) use :func:`split_rule`; all others ``n_gauss`` Gauss points."""
    rows = np.asarray(rows, float)
    X = section.coordinates()
    sign = 1.0
    if mirror_z is not None:
        X = X.copy()
        X[..., 1] = 2 * mirror_z - X[..., 1]
        sign = -1.0                  # the mirrored outline runs clockwise: flip its normal
    x, w = gauss_legendre(n_gauss)
    yy, yz, jac, ny, nz, N = element_points(X, x)                 # (E, Q)
    dy = yy[None] - rows[:, 0, None, None]
    dz = yz[None] - rows[:, 1, None, None]
    R = np.hypot(dy, dz)
    D = sign * (dy * ny[None] + dz * nz[None])
    W = (w * jac)[..., None] * N
    xi_star, dist = _nearest_xi(X, rows)
    lengths = element_lengths(section)
    im, ie = np.nonzero(dist < near_factor * lengths[None])
    # the regular values of special pairs are replaced: keep them finite (a Gauss point may
    # sit on the row point, e.g. ξ = 0 of an odd rule on the element's middle node)
    R[im, ie] = 1.0
    D[im, ie] = 0.0
    xs, ws = split_rule(xi_star[im, ie], n_side)
    sy, sz, sjac, sny, snz, sN = element_points(X[ie], xs)        # (P, S)
    dys, dzs = sy - rows[im, 0, None], sz - rows[im, 1, None]
    Rs = np.hypot(dys, dzs)
    Ds = sign * (dys * sny + dzs * snz)
    Ws = (ws * sjac)[..., None] * sN
    return PairRule(R, D, W, im, ie, Rs, Ds, Ws)


def free_term(rule: PairRule) -> np.ndarray:
    """C(x) = 1 + ∮ ∂G_s/∂n_y ds_y, G_s = −ln r/(2π), with the quadrature of ``rule`` (rows,):
    ½ on smooth parts of Γ, 1 − α/(2π) at a corner of interior angle α, 0 inside the body."""
    (h,) = rule.integrate(lambda R, D: (static_green_2d(R)[1] * D / R,))
    return 1.0 + h.sum(axis=(1, 2))


# ----------------------------------------------------------------------------- CHIEF points
def _outline(section: Section) -> np.ndarray:
    """The section outline as a closed polyline through the nodes in order (K, 2)."""
    order = section.elements[:, :2].ravel()
    return np.stack([section.y[order], section.z[order]], axis=-1)


def inside(section: Section, points) -> np.ndarray:
    """Points strictly inside the outline (ray casting on the node polyline) (P,) bool."""
    a = _outline(section)
    b = np.roll(a, -1, axis=0)
    p = np.asarray(points, float)
    py, pz = p[:, 0, None], p[:, 1, None]
    straddle = (a[:, 1] > pz) != (b[:, 1] > pz)
    with np.errstate(divide="ignore", invalid="ignore"):
        y_cross = a[:, 0] + (pz - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return (np.count_nonzero(straddle & (py < y_cross), axis=1) % 2) == 1


def depth(section: Section, points) -> np.ndarray:
    """Distance of each point from the outline polyline (P,)."""
    a = _outline(section)
    b = np.roll(a, -1, axis=0)
    p = np.asarray(points, float)[:, None, :]
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, -1) / np.sum(ab * ab, -1), 0.0, 1.0)
    return np.min(np.linalg.norm(p - (a + t[..., None] * ab), axis=-1), axis=1)


def default_chief_count(section: Section, frequency_max: float, c0: float = SOUND_SPEED) -> int:
    """8 + ⌈2A/λ²⌉ CHIEF points for the section area A (the interior modes below the highest
    frequency are about A/(λ/2)² / (π/4); two points per such area), at most 64."""
    area = abs(signed_area(_outline(section)))
    return int(min(64, 8 + np.ceil(2 * area * (frequency_max / c0) ** 2)))


def chief_points(section: Section, count: int, *, seed: int = 0, min_depth: float = 0.25,
                 candidates: int = 4000) -> np.ndarray:
    """``count`` CHIEF points (count, 2) inside the section: random candidates (fixed seed)
    at least ``min_depth`` × the deepest candidate's depth from Γ, spread by farthest-point
    sampling (random placement avoids the nodal lines on symmetry planes)."""
    rng = np.random.default_rng(seed)
    lo = np.array([section.y.min(), section.z.min()])
    hi = np.array([section.y.max(), section.z.max()])
    cand = lo + (hi - lo) * rng.random((candidates, 2))
    cand = cand[inside(section, cand)]
    d = depth(section, cand)
    cand = cand[d >= min_depth * d.max()]
    chosen = [int(np.argmax(depth(section, cand)))]
    dist = np.linalg.norm(cand - cand[chosen[0]], axis=1)
    for _ in range(min(count, len(cand)) - 1):
        chosen.append(int(np.argmax(dist)))
        dist = np.minimum(dist, np.linalg.norm(cand - cand[chosen[-1]], axis=1))
    return cand[chosen]


# ----------------------------------------------------------------------------- solver
@dataclass
class BoundaryPoints:
    """Gauss points on the elements for surface and far-field integrals: positions ``y``
    (E, Q, 2), normals ``n`` (E, Q, 2), weights ``w`` (E, Q) = w |dy/dξ|, shape ``N`` (Q, 3)."""

    y: np.ndarray
    n: np.ndarray
    w: np.ndarray
    N: np.ndarray


def boundary_points(section: Section, n_gauss: int = 6) -> BoundaryPoints:
    x, w = gauss_legendre(n_gauss)
    yy, yz, jac, ny, nz, N = element_points(section.coordinates(), x)
    return BoundaryPoints(np.stack([yy, yz], -1), np.stack([ny, nz], -1), w * jac, N[0])


def surface_power(points: BoundaryPoints, pressure_e, velocity) -> np.ndarray:
    """W′ = ½ Re ∮ P v_n* ds per right-hand side (the power per unit length through Γ; the
    definition, used where no wave propagates: k_x > k)."""
    p = np.einsum("qa,eac->eqc", points.N, pressure_e)
    v = np.einsum("qa,eac->eqc", points.N, velocity)
    return 0.5 * np.real(np.einsum("eq,eqc->c", points.w, p * np.conj(v)))


def surface_mean_square(points: BoundaryPoints, velocity) -> np.ndarray:
    """∮ ⟨v_n²⟩ ds = ½ ∮ |v_n|² ds per right-hand side (velocity element-wise (E, 3, c))."""
    v = np.einsum("qa,eac->eqc", points.N, velocity)
    return 0.5 * np.einsum("eq,eqc->c", points.w, np.abs(v) ** 2)


def far_field_power(points: BoundaryPoints, pressure_e, q, k: float, kx: float, *,
                    rho0: float = AIR_DENSITY, c0: float = SOUND_SPEED,
                    ground_z: float | None = None) -> np.ndarray:
    """Power per unit length from the 2-D far field (docs/bem.md, "2.5-D power"):

        F(θ) = ∮ [P ∂E/∂n − E q] ds,  E = e^{iκ r̂·y},  ∂E/∂n = iκ (r̂·n) E,
        W′ = (1/(16π k ρ0 c0)) ∫ |F(θ)|² dθ,

    from G ~ −(i/4)√(2/(πκρ)) e^{−i(κρ − π/4)} e^{iκ r̂·y} and the radial intensity
    (κ/k)|p|²/(2ρ0c0) of the oblique wave. With a ground plane the image adds
    E′ = e^{iκ r̂·y′} (normal (n_y, −n_z)) and θ runs over the upper half-space; the angle's
    origin lies on the plane, so |F|² is even in θ and the full-circle trapezoidal rule (exact
    for the band-limited |F|², 2⌈κρ_max⌉ + 40 points) gives twice the half-space integral."""
    kappa = np.sqrt(k * k - kx * kx)
    y = points.y.reshape(-1, 2)
    n = points.n.reshape(-1, 2)
    w = points.w.ravel()
    p = np.einsum("qa,eac->eqc", points.N, pressure_e).reshape(len(w), -1)
    qq = np.einsum("qa,eac->eqc", points.N, q).reshape(len(w), -1)
    if ground_z is None:
        origin = np.array([np.mean(y[:, 0]), np.mean(y[:, 1])])
        images = [(y - origin, n)]
    else:
        origin = np.array([np.mean(y[:, 0]), ground_z])
        yr = y - origin
        images = [(yr, n), (yr * [1.0, -1.0], n * [1.0, -1.0])]
    rho_max = max(float(np.max(np.hypot(*yi.T))) for yi, _ in images)
    n_theta = 2 * int(np.ceil(kappa * rho_max)) + 40
    theta = 2 * np.pi * np.arange(n_theta) / n_theta
    rhat = np.stack([np.cos(theta), np.sin(theta)], -1)              # (T, 2)
    F = 0.0
    for yi, ni in images:
        E = np.exp(1j * kappa * (rhat @ yi.T))                       # (T, P)
        dE = 1j * kappa * (rhat @ ni.T) * E
        F = F + (dE * w) @ p - (E * w) @ qq                          # (T, c)
    integral = 2 * np.pi / n_theta * np.sum(np.abs(F) ** 2, axis=0)
    if ground_z is not None:
        integral = 0.5 * integral
    return integral / (16 * np.pi * k * rho0 * c0)


@dataclass
class Problem:
    """A section with its frequency-independent quadrature: rows (nodes, then CHIEF points),
    the direct pair rule, one image pair rule per ground plane of ``grounds`` (z of the plane,
    None: free field, no image), free terms. The direct kernels are shared by all grounds."""

    section: Section
    rows: np.ndarray
    direct: PairRule
    images: tuple
    c: np.ndarray
    points: BoundaryPoints
    grounds: tuple

    @property
    def n_chief(self) -> int:
        return len(self.rows) - self.section.n_nodes


def build_problem(section: Section, *, ground_z=None, chief=0, seed: int = 0) -> Problem:
    """Rows and quadrature for ``section``; ``chief`` CHIEF points (a count, or an array of
    points (P, 2)); a candidate whose static free term |C| exceeds 1e-4 is not inside the body
    and is dropped. ``ground_z``: a rigid plane z = ground_z below the section, None for the
    free field, or a sequence of such values (solved together, sharing the direct kernels). The
    CHIEF rows serve the half-space too: the image of an interior point lies below the plane."""
    grounds = tuple(ground_z) if isinstance(ground_z, list | tuple) else (ground_z,)
    for z in grounds:
        if z is not None and z >= section.z.min():
            raise ValueError(f"build_problem: the ground plane z = {z} must lie below the "
                             f"section (lowest point z = {section.z.min()})")
    nodes = np.stack([section.y, section.z], -1)
    extra = chief if np.ndim(chief) == 2 else (
        chief_points(section, int(chief), seed=seed) if chief else np.empty((0, 2)))
    rows = np.concatenate([nodes, extra])
    direct = pair_rule(section, rows)
    c = free_term(direct)
    keep = np.ones(len(rows), bool)
    keep[section.n_nodes:] = np.abs(c[section.n_nodes:]) < 1e-4
    if not keep.all():
        rows = rows[keep]
        direct = pair_rule(section, rows)
        c = free_term(direct)
    edge = c[:section.n_nodes]
    if np.any(edge < -1e-6) or np.any(edge > 1 + 1e-6):
        raise ValueError("build_problem: free term outside [0, 1]: the outline is not a "
                         "closed counter-clockwise curve")
    c[section.n_nodes:] = 0.0
    images = tuple(None if z is None else pair_rule(section, rows, mirror_z=z) for z in grounds)
    return Problem(section, rows, direct, images, c, boundary_points(section), grounds)


def system(problem: Problem, k: float, kx: float, velocity, *, rho0: float = AIR_DENSITY,
           c0: float = SOUND_SPEED) -> list:
    """The collocation system A P = b per ground of the problem at wavenumbers k, k_x: the rows
    C P − ∮ ∂G/∂n P ds = −∮ G q ds, q = −ikρ0c0 v_n, for element-wise normal velocities
    ``velocity`` (E, 3, c). Returns [(A (rows, node), b (rows, c))], and q (E, 3, c)."""
    def kernels(R, D):
        g, dg = green_2d(R, k, kx)
        return g, dg * (D / R)

    s = problem.section
    q = -1j * k * rho0 * c0 * np.asarray(velocity, complex)
    H0, Gq0 = problem.direct.operators(kernels, s.elements, s.n_nodes, q)
    out = []
    for image in problem.images:
        H, Gq = (H0, Gq0) if image is None else (
            a + b for a, b in zip((H0, Gq0), image.operators(kernels, s.elements, s.n_nodes, q),
                                  strict=True))
        A = -H
        A[np.arange(s.n_nodes), np.arange(s.n_nodes)] += problem.c[:s.n_nodes]
        out.append((A, -Gq))
    return out, q


def solve(problem: Problem, k: float, kx: float, velocity, *, rho0: float = AIR_DENSITY,
          c0: float = SOUND_SPEED) -> list:
    """Boundary pressure of :func:`system`, in the least-squares sense (Householder QR) when
    CHIEF rows are present. Returns per ground of the problem (nodal pressure (node, c),
    element-wise pressure (E, 3, c), q (E, 3, c))."""
    systems, q = system(problem, k, kx, velocity, rho0=rho0, c0=c0)
    s = problem.section
    out = []
    for A, rhs in systems:
        if A.shape[0] > s.n_nodes:
            Q, Rq = scipy.linalg.qr(A, mode="economic", check_finite=False)
            p = scipy.linalg.solve_triangular(Rq, Q.conj().T @ rhs, check_finite=False)
        else:
            p = scipy.linalg.solve(A, rhs, check_finite=False)
        out.append((p, p[s.elements], q))
    return out


def radiated_power(problem: Problem, k: float, kx: float, velocity, **air) -> np.ndarray:
    """W′ (ground, c): the far field (:func:`far_field_power`) for k_x < k, the surface
    integral ½ Re ∮ P v_n* ds (zero: no wave propagates) for k_x > k."""
    out = []
    for z, (_, pe, q) in zip(problem.grounds, solve(problem, k, kx, velocity, **air),
                             strict=True):
        if k * k - kx * kx > 0:
            out.append(far_field_power(problem.points, pe, q, k, kx, ground_z=z, **air))
        else:
            out.append(surface_power(problem.points, pe, np.asarray(velocity, complex)))
    return np.array(out)


def radiation_efficiency(problem: Problem, k: float, kx: float, velocity, *,
                         rho0: float = AIR_DENSITY, c0: float = SOUND_SPEED) -> np.ndarray:
    """σ = W′ / (ρ0 c0 ∮⟨v_n²⟩ ds) with ⟨v_n²⟩ = ½|v_n|² (ground, c)."""
    power = radiated_power(problem, k, kx, velocity, rho0=rho0, c0=c0)
    return power / (rho0 * c0 * surface_mean_square(problem.points, velocity))


# ----------------------------------------------------------------------------- references
def cylinder_efficiency(n: int, ka) -> np.ndarray:
    """Exact 2-D radiation efficiency of an infinite cylinder of radius a with normal velocity
    V cos(nθ): σ_n = 2/(π ka |H_n^(2)′(ka)|²) (P = A H_n^(2)(kr) cos nθ and the Wronskian
    J_n Y_n′ − J_n′ Y_n = 2/(πx); derived in docs/bem.md, "The wavenumber along the rail";
    cf. Junger & Feit, Sound, Structures and Their Interaction, 1986)."""
    x = np.asarray(ka, float)
    return 2.0 / (np.pi * x * (sp.jvp(n, x) ** 2 + sp.yvp(n, x) ** 2))


def cylinder_efficiency_25d(n: int, ka, beta) -> np.ndarray:
    """2.5-D cylinder, velocity V cos(nθ) e^{−ik_x x}, β = k_x/k: σ = σ_n(κa)/√(1 − β²) with
    κa = ka√(1 − β²) for β < 1 and 0 for β > 1 (docs/bem.md, "The wavenumber along the
    rail"). The factor k/κ = 1/√(1 − β²): P = A H_n(κr) with κ A H_n′(κa) = −ikρ0c0V, so the
    surface power carries (k/κ) × the 2-D one at κa."""
    beta = np.asarray(beta, float)
    root = np.sqrt(np.clip(1 - beta ** 2, 0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        out = cylinder_efficiency(n, np.asarray(ka) * root) / root
    return np.where(beta < 1, out, 0.0)


def line_monopole_ground_ratio(kappa_h) -> np.ndarray:
    """W/W_free = 1 + J0(2κh) of a line monopole at height h over a rigid plane (the source
    and its in-phase image 2h apart; the mutual radiation resistance of two line sources is
    J0(κd) times the self one)."""
    return 1.0 + sp.j0(2 * np.asarray(kappa_h, float))


def line_dipole_ground_ratio(kappa_h, direction: str) -> np.ndarray:
    """W/W_free of a line dipole at height h over a rigid plane: 1 + J0(x) + J2(x) for a
    dipole parallel to the plane (lateral; its image has the same moment) and 1 − J0(x) + J2(x)
    for one normal to it (vertical; the image's moment is reversed), x = 2κh. From the far
    field cos(θ − θ_e)(1 ± e^{iκ 2h sinθ}) integrated over θ with
    ∫ cos(x sinθ) cos(2mθ) dθ = 2π J_2m(x)."""
    x = 2 * np.asarray(kappa_h, float)
    if direction == "lateral":
        return 1.0 + sp.j0(x) + sp.jv(2, x)
    return 1.0 - sp.j0(x) + sp.jv(2, x)


# ----------------------------------------------------------------------------- the rail
def efficiency_table(section: Section, frequencies, ratios, *, radiating=None,
                     ground_z=None, rho0: float = AIR_DENSITY, c0: float = SOUND_SPEED,
                     chief: int | None = None, directions=DIRECTIONS) -> tuple[np.ndarray, int]:
    """σ (ground, direction, frequency, ratio) of the rigid-section motions at k_x = β k for
    each β of ``ratios`` on one boundary mesh, for each ground of ``ground_z`` (as in
    :func:`build_problem`), and the number of CHIEF points used (default count
    :func:`default_chief_count` at the highest frequency)."""
    frequencies = np.atleast_1d(np.asarray(frequencies, float))
    ratios = np.atleast_1d(np.asarray(ratios, float))
    if np.any(np.abs(ratios - 1.0) < SONIC_GAP):
        raise ValueError(f"efficiency_table: wavenumber ratios within {SONIC_GAP} of 1 are not "
                         f"allowed (κ → 0)")
    radiating = np.ones(section.n_elements, bool) if radiating is None else radiating
    if chief is None:
        chief = default_chief_count(section, frequencies.max(), c0)
    problem = build_problem(section, ground_z=ground_z, chief=chief)
    v = rigid_velocity(section, radiating, directions)
    out = np.empty((len(problem.grounds), len(directions), frequencies.size, ratios.size))
    for i, f in enumerate(frequencies):
        k = 2 * np.pi * f / c0
        for j, beta in enumerate(ratios):
            out[:, :, i, j] = radiation_efficiency(problem, k, beta * k, v, rho0=rho0, c0=c0)
    return out, problem.n_chief


def _table_task(args):
    """One worker task: the σ tables of one mesh for some frequencies, for each ground gap."""
    vertices, tags, rad_tags, h, freqs, ratios, gaps, rho0, c0, chief = args
    section = section_from_polygon(vertices, tags, h)
    foot = float(np.min(vertices[:, 1]))
    sigma, chief = efficiency_table(
        section, freqs, ratios, radiating=section.mask(rad_tags), rho0=rho0, c0=c0,
        chief=chief, ground_z=[None if gap is None else foot - gap for gap in gaps])
    return sigma, section.n_elements, chief


def efficiency_tables(vertices, tags, frequencies, ratios, *, radiating_tags=PROFILE_TAGS,
                      gaps=(None,), elements_per_wavelength: float = 6.0,
                      max_length: float = 0.01, rho0: float = AIR_DENSITY,
                      c0: float = SOUND_SPEED, workers: int = 1):
    """σ (gap, direction, frequency, ratio) of the section polygon for each ground gap of
    ``gaps`` (m below the lowest vertex; None: free field). Each frequency uses elements no
    longer than :func:`element_length` at that frequency (frequencies with the same length
    share a mesh and its quadrature); ``workers`` > 1 solves frequency chunks in that many
    processes (set OPENBLAS_NUM_THREADS=1). Returns σ, the element count and the CHIEF count
    per frequency."""
    vertices = np.asarray(vertices, float)
    frequencies = np.asarray(frequencies, float)
    lengths = np.array([element_length(f, c0, elements_per_wavelength, max_length)
                        for f in frequencies])
    tasks, index = [], []
    for h in np.unique(lengths):
        members = np.flatnonzero(lengths == h)
        # one CHIEF set per mesh (its highest frequency), whatever the chunks: the table does
        # not depend on the number of workers
        chief = default_chief_count(section_from_polygon(vertices, tags, h),
                                    frequencies[members].max(), c0)
        for chunk in np.array_split(members, min(max(1, workers), members.size)):
            tasks.append((vertices, list(tags), list(radiating_tags), float(h),
                          frequencies[chunk], np.asarray(ratios, float), list(gaps), rho0, c0,
                          chief))
            index.append(chunk)
    if workers > 1 and len(tasks) > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=workers) as pool:
            results = list(pool.map(_table_task, tasks))
    else:
        results = [_table_task(t) for t in tasks]
    sigma = np.empty((len(gaps), len(DIRECTIONS), frequencies.size, len(ratios)))
    elements = np.empty(frequencies.size, int)
    chief = np.empty(frequencies.size, int)
    for chunk, (sig, n_el, n_chief) in zip(index, results, strict=True):
        sigma[:, :, chunk] = sig
        elements[chunk] = n_el
        chief[chunk] = n_chief
    return sigma, elements, chief


def interpolate_efficiency(sigma, ratios, beta) -> np.ndarray:
    """σ at wavenumber ratios ``beta`` from a table σ(…, ratio) on ``ratios`` (last axis): linear
    in β up to the largest tabulated β < 1, held there up to β = 1, and 0 for β ≥ 1 (no
    propagating wave). ``beta`` broadcasts against σ's leading axes (e.g. (direction,
    frequency)); the total stage passes β = Re k_x/k of the track's least-decaying wave."""
    sigma = np.asarray(sigma, float)
    ratios = np.asarray(ratios, float)
    sub = ratios < 1.0
    r, s = ratios[sub], sigma[..., sub].reshape(-1, int(np.count_nonzero(sub)))
    b = np.broadcast_to(np.asarray(beta, float), sigma.shape[:-1]).reshape(-1)
    if r.size == 1:
        out = s[:, 0]
    else:
        x = np.clip(b, r[0], r[-1])
        i = np.clip(np.searchsorted(r, x, side="right") - 1, 0, r.size - 2)
        t = (x - r[i]) / (r[i + 1] - r[i])
        rows = np.arange(s.shape[0])
        out = (1 - t) * s[rows, i] + t * s[rows, i + 1]
    return np.where(b < 1.0, out, 0.0).reshape(sigma.shape[:-1])


def rail_radiation_dataset(params: dict, frequencies, *, band_nominal=None, rho0=AIR_DENSITY,
                           c0=SOUND_SPEED, workers: int = 1, log=None) -> xr.Dataset:
    """The dataset of rule rail_radiation (``results/rail_radiation.nc``) for the config section
    ``rail_radiation`` ``params`` at the band centres ``frequencies`` (Hz): σ in free field and
    over the rigid ground plane, the configured one as ``radiation_efficiency``."""
    start = time.perf_counter()
    profile = params.get("profile", DEFAULT_PROFILE)
    vertices, tags = read_profile(profile)
    rad_tags = list(params.get("radiating_tags", PROFILE_TAGS))
    unknown = sorted(set(rad_tags) - set(tags))
    if unknown:
        raise ProfileError(f"rail_radiation.radiating_tags: {', '.join(unknown)} not a tag of "
                           f"{profile}; allowed: {', '.join(dict.fromkeys(tags))}")
    frequencies = np.asarray(frequencies, float)
    epw = float(params.get("elements_per_wavelength", 6.0))
    max_length = float(params.get("max_element_length", 0.01))
    ratios = np.array(sorted({0.0, *map(float, params.get("wavenumber_ratios",
                                                            DEFAULT_WAVENUMBER_RATIOS))}))
    gap = params.get("ground_distance")
    ground_gap = float(params.get("comparison_ground_distance", 0.05) if gap is None else gap)
    sigma, elements, chief = efficiency_tables(
        vertices, tags, frequencies, ratios, radiating_tags=rad_tags, gaps=(None, ground_gap),
        elements_per_wavelength=epw, max_length=max_length, rho0=rho0, c0=c0, workers=workers)
    free, ground = sigma
    main = free if gap is None else ground
    dims = ("direction", "frequency", "wavenumber_ratio")
    beta0 = int(np.flatnonzero(ratios == 0.0)[0])
    coords = {
        "direction": ("direction", list(DIRECTIONS), {"long_name": "rigid-section motion"}),
        "frequency": ("frequency", frequencies, {"units": "Hz",
                                                 "long_name": "one-third-octave band centre"}),
        "wavenumber_ratio": ("wavenumber_ratio", ratios, {
            "units": "1", "long_name": "beta = k_x/k, structural wavenumber along the rail "
                                       "over the acoustic wavenumber"}),
    }
    if band_nominal is not None:
        coords["band"] = ("frequency", np.asarray(band_nominal, float),
                          {"units": "Hz", "long_name": "nominal band centre"})
    ground_text = ("free field" if gap is None
                   else f"rigid ground plane {gap:g} m below the rail foot")
    ds = xr.Dataset(coords=coords)
    ds["radiation_efficiency"] = (dims, main, {
        "units": "1", "long_name": f"rail radiation efficiency, {ground_text}",
        "description": "sigma = W'/(rho0 c0 int <v_n^2> ds) of the rigid section moving with "
                       "exp(-i k_x x); W_rail = rho0 c0 sigma b int<v^2>dx with b = "
                       "radiating_width; interpolate in beta with "
                       "rollnoise.rail_radiation.interpolate_efficiency (0 for beta >= 1)"})
    ds["radiation_efficiency_2d"] = (dims[:2], main[..., beta0], {
        "units": "1", "long_name": f"2-D rail radiation efficiency (beta = 0), {ground_text}"})
    ds["radiation_efficiency_free_field"] = (dims, free, {
        "units": "1", "long_name": "rail radiation efficiency in free field"})
    ds["radiation_efficiency_ground_plane"] = (dims, ground, {
        "units": "1", "long_name": f"rail radiation efficiency over a rigid ground plane "
                                   f"{ground_gap:g} m below the rail foot"})
    section = section_from_polygon(vertices, tags, max_length)
    radiating = section.mask(rad_tags)
    ds["radiating_width"] = ("direction", [radiating_width(section, radiating, d)
                                           for d in DIRECTIONS], {
        "units": "m", "long_name": "b = int (n . e_direction)^2 ds over the radiating surface"})
    ds["element_count"] = ("frequency", elements, {
        "units": "1", "long_name": "boundary elements of the mesh of this frequency"})
    ds["chief_point_count"] = ("frequency", chief, {
        "units": "1", "long_name": "CHIEF points of the mesh of this frequency"})
    ds["profile_y"] = ("vertex", vertices[:, 0], {"units": "m",
                                                  "long_name": "section vertex y (lateral)"})
    ds["profile_z"] = ("vertex", vertices[:, 1], {"units": "m",
                                                  "long_name": "section vertex z (upward)"})
    ds["profile_tag"] = ("vertex", np.array(tags, dtype=str), {
        "units": "1", "long_name": "tag of the edge from this vertex to the next"})
    ds.attrs.update({
        "profile_source": str(profile),
        "radiating_tags": ", ".join(rad_tags),
        "ground": ground_text,
        "ground_plane_distance_m": ground_gap,
        "element_count": int(elements.max()),
        "element_count_min": int(elements.min()),
        "elements_per_wavelength": epw,
        "max_element_length_m": max_length,
        "section_area_m2": float(signed_area(vertices)),
        "air_density": float(rho0),
        "sound_speed": float(c0),
    })
    if log is not None:
        log(f"rail radiation: {frequencies.size} frequencies x {ratios.size} ratios x 2 ground "
            f"options, {elements.min()}-{elements.max()} elements, {chief.max()} CHIEF points, "
            f"{time.perf_counter() - start:.1f} s on {workers} processes")
    return ds
