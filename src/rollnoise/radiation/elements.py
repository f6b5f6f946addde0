"""Boundary elements of the generator curve: quadratic 3-node line elements, their shape
functions, points and lengths, and Gauss–Legendre rules (rollnoise.gauss).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from rollnoise.gauss import gauss_legendre


# ----------------------------------------------------------------------------- elements
@dataclass(frozen=True)
class Boundary:
    """Quadratic line elements on the generator curve Γ in the (r, z) half-plane.

    ``elements`` (element, 3) holds node indices (start, middle, end) traversed counter-clockwise
    in (r, z), so that the outward normal is (dz/ds, −dr/ds). ``tag`` (element,) holds a surface
    code (meaning given by the producer, e.g. the mesh ``edge_tag`` flags).
    """

    r: np.ndarray
    z: np.ndarray
    elements: np.ndarray
    tag: np.ndarray

    def __post_init__(self):
        if np.any(self.r < -1e-12):
            raise ValueError("Boundary: node radii must be >= 0 (generator curve in r >= 0)")
        if self.elements.ndim != 2 or self.elements.shape[1] != 3:
            raise ValueError("Boundary: elements must have shape (element, 3)")

    @property
    def n_nodes(self) -> int:
        return self.r.size

    @property
    def n_elements(self) -> int:
        return self.elements.shape[0]

    def coordinates(self) -> np.ndarray:
        """Element node coordinates, shape (element, 3, 2) with last axis (r, z)."""
        return np.stack([self.r[self.elements], self.z[self.elements]], axis=-1)


def shape_functions(xi):
    """Quadratic shape functions N_a(ξ) and dN_a/dξ for local nodes ξ = −1, 0, 1 (…, 3)."""
    xi = np.asarray(xi, dtype=float)
    N = np.stack([0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)], axis=-1)
    dN = np.stack([xi - 0.5, -2.0 * xi, xi + 0.5], axis=-1)
    return N, dN


def element_points(X, xi):
    """Points on elements: X (E, 3, 2) node coordinates, ξ (E, Q) or (Q,).

    Returns r, z, jacobian |dy/dξ|, normal_r, normal_z and the shape functions N (E, Q, 3).
    The normal (dz/ds, −dr/ds) points out of the body for counter-clockwise traversal.
    """
    xi = np.broadcast_to(xi, (X.shape[0], np.shape(xi)[-1]))
    N, dN = shape_functions(xi)
    y = np.einsum("eqa,eac->eqc", N, X)
    dy = np.einsum("eqa,eac->eqc", dN, X)
    jac = np.hypot(dy[..., 0], dy[..., 1])
    return y[..., 0], y[..., 1], jac, dy[..., 1] / jac, -dy[..., 0] / jac, N


def _gauss01(n):
    x, w = gauss_legendre(n)
    return 0.5 * (x + 1.0), 0.5 * w


def element_lengths(boundary: Boundary, n_gauss: int = 6) -> np.ndarray:
    """Arc length of every element (m)."""
    x, w = gauss_legendre(n_gauss)
    _, _, jac, _, _, _ = element_points(boundary.coordinates(), x)
    return jac @ w


def as_boundary(boundary) -> Boundary:
    """A :class:`Boundary` from itself or from the dataset of :func:`boundary_from_mesh`."""
    if isinstance(boundary, Boundary):
        return boundary
    if isinstance(boundary, xr.Dataset):
        return Boundary(boundary["r"].values, boundary["z"].values,
                        boundary["element_nodes"].values.astype(int),
                        boundary["element_tag"].values.astype(int))
    raise ValueError(f"boundary: expected a Boundary or a boundary Dataset, got {type(boundary)}")


def boundary_from_polyline(vertices, max_length: float, tags=None) -> Boundary:
    """Γ from straight segments through ``vertices`` (V, 2) = (r, z), counter-clockwise.

    The outline is closed (last vertex joined to the first) unless both ends lie on the axis
    r = 0, in which case the axis closes it and no element is placed there. Each segment is
    split into equal quadratic elements no longer than ``max_length``; ``tags`` (per segment)
    become element tags (default: the segment index).
    """
    v = np.asarray(vertices, float)
    closed = not (abs(v[0, 0]) < 1e-12 and abs(v[-1, 0]) < 1e-12)
    starts, ends = (v, np.roll(v, -1, axis=0)) if closed else (v[:-1], v[1:])
    tags = np.arange(len(starts)) if tags is None else np.asarray(tags)
    pts, el_tag = [], []
    for a, b, t in zip(starts, ends, tags, strict=True):
        m = max(1, int(np.ceil(np.linalg.norm(b - a) / max_length)))
        s = np.linspace(0.0, 1.0, 2 * m + 1)[:-1]
        pts.append(a + s[:, None] * (b - a))
        el_tag += [t] * m
    pts = np.concatenate(pts + ([] if closed else [v[-1:]]))
    n_el = len(el_tag)
    idx = np.stack([2 * np.arange(n_el), 2 * np.arange(n_el) + 1, 2 * np.arange(n_el) + 2], 1)
    if closed:
        idx %= len(pts)
    return Boundary(pts[:, 0].clip(min=0.0), pts[:, 1], idx, np.asarray(el_tag))
