"""Wheel cross-section profiles in the (r, z) half-plane: parametric wheels or tagged polygons.

A :class:`Profile` is a closed polygon in (r, z) (r radial, z axial, both in m) with one
surface tag per edge (edge i joins vertex i to vertex i+1, the last edge closes the outline),
the clamped edges, the nominal contact point and a web-centre output point. Vertices are
stored counter-clockwise in the (r, z) plane drawn with r horizontal and z vertical, so the
outward normal of an edge with tangent (dr, dz) is (dz, -dr) / |.|.

Profiles come from YAML files (:func:`load_profile`) of ``kind``

- ``straight_web`` / ``curved_web``: one wheel built from named dimensions
  (:class:`WheelDimensions`), hub bore clamped;
- ``wheelset``: two straight-web wheels on a solid axle (:class:`WheelsetDimensions`),
  the axis r = 0 on the boundary, nothing clamped;
- ``polygon``: any closed tagged polygon (``vertices``, ``edge_tags``, ``clamped_edges``,
  ``contact_point``, ``web_centre_point``).

Wheel coordinates: z = 0 at the flange back of a single wheel, the tread towards +z (field
side). The wheelset is symmetric about z = 0, its flange backs at z = ±back_to_back/2; its
contact and web-centre points are those of the +z wheel. The dimensions are model
assumptions (docs/architecture.md, config/wheels/), not a published wheel.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

EDGE_TAGS = ("tread", "flange", "rim_face", "web_face", "hub", "bore", "axle", "axis", "other")
"""Surface tags; their index is the ``edge_tag`` code of the mesh dataset."""

KINDS = ("straight_web", "curved_web", "wheelset", "polygon")

_REL_TOL = 1e-9  # geometric tolerance relative to the profile size (bounding-box diagonal)
_PAIR_CHUNK = 1 << 18  # edge pairs per vectorised self-intersection block (bounded memory)


class GeometryError(ValueError):
    """An invalid profile; the message names the source (file or profile) and the key."""


# ---------------------------------------------------------------------------------------------
# Profile
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Profile:
    """A closed, tagged, counter-clockwise cross-section polygon in (r, z), metres.

    Build it with :meth:`from_polygon` (which validates and normalises orientation) or
    :func:`load_profile`; the constructor does not validate.
    """

    name: str
    vertices: np.ndarray                    # (k, 2): r, z of each vertex, m
    edge_tags: tuple[str, ...]              # (k,): tag of edge i (vertex i -> i+1)
    clamped_edges: tuple[int, ...]          # indices of clamped edges
    contact_point: tuple[float, float]      # (r, z) nominal wheel/rail contact, on the boundary
    web_centre_point: tuple[float, float]   # (r, z) output point for axial web velocity
    r0: float = field(default=np.nan)       # nominal rolling radius = contact_point r, m

    @property
    def n_edges(self) -> int:
        return len(self.vertices)

    @property
    def size(self) -> float:
        """Diagonal of the bounding box, m (the length scale of tolerances)."""
        return float(np.hypot(*np.ptp(self.vertices, axis=0)))

    def edges(self) -> tuple[np.ndarray, np.ndarray]:
        """Start and end points (k, 2) of every edge."""
        return self.vertices, np.roll(self.vertices, -1, axis=0)

    def signed_area(self) -> float:
        """Shoelace area in the (r, z) plane; positive for counter-clockwise vertices."""
        return _signed_area(self.vertices)

    @classmethod
    def from_polygon(cls, points, clamped_edges: Sequence[int] = (),
                     contact_point: Sequence[float] | None = None, name: str = "polygon",
                     edge_tags: Sequence[str] | None = None,
                     web_centre_point: Sequence[float] | None = None,
                     source: str | None = None) -> Profile:
        """Validated profile from polygon vertices (r, z); edge i joins vertex i to i+1.

        A clockwise polygon is reversed (keeping vertex 0 first) and its edge tags and clamped
        edge indices are carried along. ``edge_tags`` defaults to ``"other"`` for every edge;
        ``contact_point`` defaults to the first vertex of largest r and ``web_centre_point`` to
        the contact point. ``source`` (file name) prefixes error messages.
        """
        where = source or f"profile '{name}'"
        try:
            pts = np.array(points, dtype=float)
        except (TypeError, ValueError):
            pts = np.zeros(0)
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3:
            raise GeometryError(f"{where}: vertices: need a list of at least 3 [r, z] pairs, "
                                f"got shape {pts.shape}")
        if not np.all(np.isfinite(pts)):
            raise GeometryError(f"{where}: vertices: all coordinates must be finite numbers")
        k = len(pts)
        tags = tuple(edge_tags) if edge_tags is not None else ("other",) * k
        if len(tags) != k:
            raise GeometryError(f"{where}: edge_tags: {len(tags)} tags for {k} edges "
                                "(edge i joins vertex i to i+1; give one tag per vertex)")
        for i, tag in enumerate(tags):
            if tag not in EDGE_TAGS:
                raise GeometryError(f"{where}: edge_tags[{i}]: unknown tag '{tag}'; "
                                    f"allowed: {', '.join(EDGE_TAGS)}")
        clamped = []
        for i in clamped_edges:
            if isinstance(i, bool) or int(i) != i or not 0 <= int(i) < k:
                raise GeometryError(f"{where}: clamped_edges: no edge {i!r}; edges are "
                                    f"numbered 0..{k - 1} (edge i joins vertex i to i+1)")
            clamped.append(int(i))
        if len(set(clamped)) != len(clamped):
            raise GeometryError(f"{where}: clamped_edges: duplicate index in {clamped}")
        if np.any(pts[:, 0] < 0):
            i = int(np.argmin(pts[:, 0]))
            raise GeometryError(f"{where}: vertices[{i}]: r = {pts[i, 0]:.6g} m < 0; the "
                                "cross-section must lie in the half-plane r >= 0")
        _check_simple(pts, where)
        if _signed_area(pts) < 0:                      # clockwise: reverse, keep vertex 0
            order = (-np.arange(k)) % k
            pts = pts[order]
            old_of_new = (k - 1 - np.arange(k)) % k    # new edge j is old edge k-1-j
            tags = tuple(tags[i] for i in old_of_new)
            clamped = [int((k - 1 - i) % k) for i in clamped]
        size = float(np.hypot(*np.ptp(pts, axis=0)))
        if contact_point is None:
            contact = pts[int(np.argmax(pts[:, 0]))]
        else:
            contact = _point_on_boundary(pts, contact_point, size, where, "contact_point")
        if web_centre_point is None:
            web = contact
        else:
            web = _point_on_boundary(pts, web_centre_point, size, where, "web_centre_point")
        pts.setflags(write=False)
        return cls(name=name, vertices=pts, edge_tags=tags, clamped_edges=tuple(sorted(clamped)),
                   contact_point=(float(contact[0]), float(contact[1])),
                   web_centre_point=(float(web[0]), float(web[1])), r0=float(contact[0]))


def _signed_area(pts: np.ndarray) -> float:
    r, z = pts[:, 0], pts[:, 1]
    return 0.5 * float(np.sum(r * np.roll(z, -1) - np.roll(r, -1) * z))


def _cross(o, a, b):
    """z-component of (a - o) x (b - o), broadcast over leading axes."""
    return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - \
        (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0])


def _within_box(p, a, b, tol):
    """p lies in the bounding box of segment a-b (tolerance tol)."""
    lo, hi = np.minimum(a, b) - tol, np.maximum(a, b) + tol
    return np.all((p >= lo) & (p <= hi), axis=-1)


def _check_simple(pts: np.ndarray, where: str) -> None:
    """Raise unless the closed polygon is simple: no zero-length, folded or crossing edges."""
    k = len(pts)
    size = float(np.hypot(*np.ptp(pts, axis=0)))
    tol = _REL_TOL * size
    a, b = pts, np.roll(pts, -1, axis=0)
    length = np.hypot(*(b - a).T)
    if np.any(length <= tol):
        i = int(np.argmin(length))
        raise GeometryError(f"{where}: vertices[{i}]: edge {i} has zero length (vertices {i} "
                            f"and {(i + 1) % k} coincide at {pts[i].tolist()}); remove one")
    # adjacent edges must not fold back onto each other
    t_in, t_out = (b - a), np.roll(b - a, -1, axis=0)     # edge i and edge i+1
    cross = t_in[:, 0] * t_out[:, 1] - t_in[:, 1] * t_out[:, 0]
    dot = np.sum(t_in * t_out, axis=1)
    folded = (np.abs(cross) <= tol * (length + np.roll(length, -1))) & (dot < 0)
    if np.any(folded):
        i = int(np.argmax(folded))
        raise GeometryError(f"{where}: vertices: the outline self-intersects: edges {i} and "
                            f"{(i + 1) % k} fold back onto each other at vertex {(i + 1) % k} "
                            f"{pts[(i + 1) % k].tolist()}")
    # every pair of non-adjacent edges: no common point (vectorised over pairs, in chunks)
    i_all, j_all = np.triu_indices(k, 2)
    keep = ~((i_all == 0) & (j_all == k - 1))
    i_all, j_all = i_all[keep], j_all[keep]
    eps = tol * size
    for start in range(0, len(i_all), _PAIR_CHUNK):
        i, j = i_all[start:start + _PAIR_CHUNK], j_all[start:start + _PAIR_CHUNK]
        p1, p2, q1, q2 = a[i], b[i], a[j], b[j]
        d1, d2 = _cross(q1, q2, p1), _cross(q1, q2, p2)
        d3, d4 = _cross(p1, p2, q1), _cross(p1, p2, q2)
        proper = (((d1 > eps) & (d2 < -eps)) | ((d1 < -eps) & (d2 > eps))) & \
                 (((d3 > eps) & (d4 < -eps)) | ((d3 < -eps) & (d4 > eps)))
        touch = ((np.abs(d1) <= eps) & _within_box(p1, q1, q2, tol)) | \
                ((np.abs(d2) <= eps) & _within_box(p2, q1, q2, tol)) | \
                ((np.abs(d3) <= eps) & _within_box(q1, p1, p2, tol)) | \
                ((np.abs(d4) <= eps) & _within_box(q2, p1, p2, tol))
        bad = proper | touch
        if np.any(bad):
            m = int(np.argmax(bad))
            raise GeometryError(f"{where}: vertices: the outline self-intersects: edge {i[m]} "
                                f"({p1[m].tolist()} -> {p2[m].tolist()}) meets edge {j[m]} "
                                f"({q1[m].tolist()} -> {q2[m].tolist()})")
    if np.abs(_signed_area(pts)) <= tol * size:
        raise GeometryError(f"{where}: vertices: the polygon has zero area")


def point_edge_distance(pts: np.ndarray, point) -> tuple[np.ndarray, np.ndarray]:
    """Distance from ``point`` to every edge of the closed polygon and the edge parameter t."""
    a, b = pts, np.roll(pts, -1, axis=0)
    d = b - a
    t = np.clip(np.sum((np.asarray(point) - a) * d, axis=1) / np.sum(d * d, axis=1), 0.0, 1.0)
    foot = a + t[:, None] * d
    return np.hypot(*(np.asarray(point) - foot).T), t


def _point_on_boundary(pts, point, size, where, key) -> np.ndarray:
    p = np.asarray(point, dtype=float)
    if p.shape != (2,) or not np.all(np.isfinite(p)):
        raise GeometryError(f"{where}: {key}: expected [r, z] in m, got {point!r}")
    dist, _ = point_edge_distance(pts, p)
    if dist.min() > _REL_TOL * size:
        i = int(np.argmin(dist))
        raise GeometryError(f"{where}: {key}: point {p.tolist()} is not on the boundary "
                            f"(nearest edge {i} is {dist[i]:.3g} m away); move it onto an edge")
    return p


# ---------------------------------------------------------------------------------------------
# Parametric wheels
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class WheelDimensions:
    """Named dimensions of one wheel, m (defaults: our representative high-speed wheel).

    Single-wheel coordinates: z = 0 at the flange back, tread towards +z. The tread is a cone
    of slope ``tread_conicity`` through (rolling_radius, taping_line).
    """

    rolling_radius: float = 0.435        # r0 at the taping line
    taping_line: float = 0.070           # axial distance of the taping line from the flange back
    rim_width: float = 0.135             # axial width of the rim including the flange
    rim_thickness: float = 0.065         # radial rim thickness below the tread at the taping line
    tread_conicity: float = 0.025        # 1:40 tread cone, radius falls towards the field side
    field_chamfer_radius: float = 0.005  # rounding of the tread / field-face corner
    flange_height: float = 0.028         # flange top above r0
    flange_thickness: float = 0.0325     # from the flange back, 10 mm above r0
    flange_angle_deg: float = 70.0       # flank angle to the axis
    flange_tip_radius: float = 0.012     # rounding of both flange-top corners
    flange_root_radius: float = 0.015    # fillet between flank and tread
    web_thickness: float = 0.028
    web_rim_z: float = 0.070             # web mid-plane where it meets the rim
    web_offset: float = 0.0              # axial offset of the web's hub end from its rim end
    web_fillet_radius: float = 0.020
    hub_bore_radius: float = 0.100
    hub_outer_radius: float = 0.130
    hub_length: float = 0.175
    hub_centre_z: float | None = None    # axial hub centre; None: at the web's hub end
    arc_segments: int = 4                # straight segments per fillet / rounding
    web_segments: int = 16               # segments of each face of a curved web


@dataclass(frozen=True)
class WheelsetDimensions(WheelDimensions):
    """Two straight-web wheels back to back on a solid axle, m (symmetric about z = 0)."""

    back_to_back: float = 1.360          # distance between the flange backs
    axle_body_radius: float = 0.085      # between the wheels
    dust_guard_radius: float = 0.090     # between wheel hub and journal
    journal_radius: float = 0.065
    journal_centre: float = 1.000        # |z| of the journal centres
    journal_length: float = 0.180


def _fillet(p_prev, p, p_next, radius: float, segments: int) -> np.ndarray:
    """Points of a circular arc of ``radius`` tangent to segments p_prev-p and p-p_next.

    Returns ``segments + 1`` points from the tangent point on p_prev-p to that on p-p_next
    (the corner p itself is replaced). Raises if the arc does not fit on both segments.
    """
    p_prev, p, p_next = (np.asarray(x, float) for x in (p_prev, p, p_next))
    u = (p_prev - p) / np.linalg.norm(p_prev - p)
    v = (p_next - p) / np.linalg.norm(p_next - p)
    half = 0.5 * np.arccos(np.clip(u @ v, -1.0, 1.0))      # half the interior angle
    tangent = radius / np.tan(half)
    if tangent > min(np.linalg.norm(p_prev - p), np.linalg.norm(p_next - p)) + 1e-12:
        raise ValueError(f"fillet of radius {radius} does not fit at corner {p.tolist()}")
    t1, t2 = p + tangent * u, p + tangent * v
    bis = (u + v) / np.linalg.norm(u + v)
    centre = p + radius / np.sin(half) * bis
    a1 = np.arctan2(*(t1 - centre)[::-1])
    a2 = np.arctan2(*(t2 - centre)[::-1])
    da = (a2 - a1 + np.pi) % (2 * np.pi) - np.pi              # the short way round
    ang = a1 + da * np.linspace(0.0, 1.0, segments + 1)
    return centre + radius * np.column_stack([np.cos(ang), np.sin(ang)])


class _Chain:
    """A polyline under construction with one tag per segment."""

    def __init__(self, start):
        self.points = [np.asarray(start, float)]
        self.tags: list[str] = []

    def to(self, point, tag: str):
        self.points.append(np.asarray(point, float))
        self.tags.append(tag)

    def extend(self, points, tag: str):
        for q in points:
            self.to(q, tag)

    def array(self) -> np.ndarray:
        return np.array(self.points)


def _round(corners: list, radii: list, segments: int, tags: list[str]):
    """Round selected corners of an open polyline; returns (points, segment tags).

    ``corners`` are the polyline points, ``radii[i]`` the rounding radius at point i (0 for a
    sharp corner; the end points must be 0), ``tags[i]`` the tag of segment i -> i+1; the arc at
    corner i takes ``tags[i - 1]`` (tag of the incoming segment) for its first half and
    ``tags[i]`` for the second.
    """
    chain = _Chain(corners[0])
    for i in range(1, len(corners)):
        if i < len(corners) - 1 and radii[i] > 0:
            arc = _fillet(corners[i - 1], corners[i], corners[i + 1], radii[i], segments)
            chain.to(arc[0], tags[i - 1])
            half = segments // 2
            chain.extend(arc[1:half + 1], tags[i - 1])
            chain.extend(arc[half + 1:], tags[i])
        else:
            chain.to(corners[i], tags[i - 1])
    return chain


def _web_centreline(d: WheelDimensions, r_start: float, r_end: float):
    """Web mid-surface from the hub (r_start) to the rim (r_end): points (m, 2) and dz/dr (m,).

    Radial straight runs of one fillet radius + 10 mm at each end (so the fillets are exact
    arcs) and between them z = z_hub + (z_rim - z_hub) s(x), s = 3x^2 - 2x^3 (smoothstep: zero
    slope at both ends, an S-shaped web). A straight web (web_offset 0) is one radial line
    through its mid-radius point.
    """
    z_hub, z_rim = d.web_rim_z + d.web_offset, d.web_rim_z
    if d.web_offset == 0.0:
        r = np.array([r_start, 0.5 * (r_start + r_end), r_end])
        return np.column_stack([r, np.full(3, z_rim)]), np.zeros(3)
    straight = d.web_fillet_radius + 0.010
    r_a, r_b = r_start + straight, r_end - straight
    x = np.linspace(0.0, 1.0, d.web_segments + 1)
    r = r_a + (r_b - r_a) * x
    z = z_hub + (z_rim - z_hub) * (3 * x**2 - 2 * x**3)
    slope = (z_rim - z_hub) * (6 * x - 6 * x**2) / (r_b - r_a)
    points = np.column_stack([np.r_[r_start, r, r_end], np.r_[z_hub, z, z_rim]])
    return points, np.r_[0.0, slope, 0.0]


def _wheel_chain(d: WheelDimensions, where: str):
    """Outline of one wheel without its bore, counter-clockwise in (r, z).

    From (bore, hub flange-side end) round the wheel to (bore, hub field-side end); returns
    (points, segment tags, contact index, web-centre index).
    """
    _check_wheel_dimensions(d, where)
    r0, zt = d.rolling_radius, d.taping_line
    w, c = d.rim_width, d.tread_conicity
    r_rim = r0 - d.rim_thickness
    r_top = r0 + d.flange_height
    cot = 1.0 / np.tan(np.radians(d.flange_angle_deg))
    r_ref = r0 + 0.010                       # flange thickness is measured 10 mm above r0

    def flank_z(r):
        return d.flange_thickness + (r_ref - r) * cot

    def tread_r(z):
        return r0 - c * (z - zt)

    # flank meets the tread cone: r = r0 - c (flank_z(r) - zt)
    r_root = (r0 - c * (d.flange_thickness + r_ref * cot - zt)) / (1.0 - c * cot)
    hub_c = d.web_rim_z + d.web_offset if d.hub_centre_z is None else d.hub_centre_z
    z_h0, z_h1 = hub_c - 0.5 * d.hub_length, hub_c + 0.5 * d.hub_length
    centre, slope = _web_centreline(d, d.hub_outer_radius, r_rim)
    normal = np.column_stack([-slope, np.ones_like(slope)]) / np.hypot(slope, 1.0)[:, None]
    face_field = centre + 0.5 * d.web_thickness * normal   # hub -> rim, +z side
    face_flange = centre - 0.5 * d.web_thickness * normal
    R = d.web_fillet_radius
    # (corner, rounding radius, tag of the segment leaving it), flange side first
    spec = [((d.hub_bore_radius, z_h0), 0.0, "hub"),              # hub end face
            ((d.hub_outer_radius, z_h0), 0.0, "hub"),             # hub outer surface
            (face_flange[0], R, "web_face"),
            *[(p, 0.0, "web_face") for p in face_flange[1:-1]],
            (face_flange[-1], R, "other"),                        # rim underside
            ((r_rim, 0.0), 0.0, "rim_face"),                      # flange back below r0
            ((r0, 0.0), 0.0, "flange"),                           # flange back above r0
            ((r_top, 0.0), d.flange_tip_radius, "tread"),         # flange top
            ((r_top, flank_z(r_top)), d.flange_tip_radius, "flange"),   # flank
            ((r_root, flank_z(r_root)), d.flange_root_radius, "tread"),  # running surface
            ((r0, zt), 0.0, "tread"),                             # taping line: contact
            ((tread_r(w), w), d.field_chamfer_radius, "rim_face"),  # field face
            ((r_rim, w), 0.0, "other"),                           # rim underside
            (face_field[-1], R, "web_face"),
            *[(p, 0.0, "web_face") for p in face_field[-2:0:-1]],
            (face_field[0], R, "hub"),                            # hub outer surface
            ((d.hub_outer_radius, z_h1), 0.0, "hub"),             # hub end face
            ((d.hub_bore_radius, z_h1), 0.0, None)]
    corners = [np.asarray(p, float) for p, _, _ in spec]
    try:
        chain = _round(corners, [s[1] for s in spec], d.arc_segments, [s[2] for s in spec])
    except ValueError as exc:
        raise GeometryError(f"{where}: dimensions: {exc}; reduce the fillet radii or enlarge "
                            "the part they round") from None
    pts = chain.array()
    contact = int(np.argmin(np.hypot(*(pts - [r0, zt]).T)))
    web = int(np.argmin(np.hypot(*(pts - face_field[len(face_field) // 2]).T)))
    return pts, chain.tags, contact, web


def _check_wheel_dimensions(d: WheelDimensions, where: str) -> None:
    for f in dataclasses.fields(d):
        value = getattr(d, f.name)
        if f.name in ("web_offset", "hub_centre_z", "web_rim_z"):
            continue
        if not (isinstance(value, int | float) and np.isfinite(value) and value > 0):
            raise GeometryError(f"{where}: dimensions.{f.name}: must be a positive number, "
                                f"got {value!r}")
    order = [("hub_bore_radius", d.hub_bore_radius), ("hub_outer_radius", d.hub_outer_radius),
             ("rolling_radius - rim_thickness", d.rolling_radius - d.rim_thickness),
             ("rolling_radius", d.rolling_radius)]
    for (n1, v1), (n2, v2) in zip(order, order[1:], strict=False):
        if not v1 < v2:
            raise GeometryError(f"{where}: dimensions: need {n1} ({v1:g}) < {n2} ({v2:g})")
    if not 0 < d.taping_line < d.rim_width:
        raise GeometryError(f"{where}: dimensions.taping_line: must lie within the rim width "
                            f"(0, {d.rim_width:g})")
    if not d.flange_thickness < d.taping_line:
        raise GeometryError(f"{where}: dimensions.flange_thickness: must be below taping_line")
    half = 0.5 * d.web_thickness
    for z in (d.web_rim_z,):
        if not half + d.web_fillet_radius < z < d.rim_width - half - d.web_fillet_radius:
            raise GeometryError(f"{where}: dimensions.web_rim_z: the web and its fillets must "
                                f"fit inside the rim width (0, {d.rim_width:g})")
    if isinstance(d.arc_segments, bool) or not isinstance(d.arc_segments, int):
        raise GeometryError(f"{where}: dimensions.arc_segments: must be an integer")
    if not isinstance(d.web_segments, int) or d.web_segments % 2:
        raise GeometryError(f"{where}: dimensions.web_segments: must be an even integer")


def straight_web_wheel(dims: WheelDimensions | None = None, name: str = "straight_web",
                       source: str | None = None) -> Profile:
    """Single wheel with a planar web; hub bore clamped."""
    d = dims or WheelDimensions()
    if d.web_offset != 0.0:
        raise GeometryError(f"{source or name}: dimensions.web_offset: a straight web has no "
                            "offset (use kind: curved_web)")
    return _single_wheel(d, name, source)


def curved_web_wheel(dims: WheelDimensions | None = None, name: str = "curved_web",
                     source: str | None = None) -> Profile:
    """Single wheel with an S-shaped web (hub end offset axially by ``web_offset``)."""
    d = dims or dataclasses.replace(WheelDimensions(), web_offset=0.050)
    if d.web_offset == 0.0:
        raise GeometryError(f"{source or name}: dimensions.web_offset: a curved web needs a "
                            "non-zero offset (or use kind: straight_web)")
    return _single_wheel(d, name, source)


def _single_wheel(d: WheelDimensions, name: str, source: str | None) -> Profile:
    where = source or f"profile '{name}'"
    pts, tags, contact, web = _wheel_chain(d, where)
    tags = [*tags, "bore"]                                    # closing edge: the bore
    return Profile.from_polygon(pts, clamped_edges=[len(pts) - 1], contact_point=pts[contact],
                                name=name, edge_tags=tags, web_centre_point=pts[web],
                                source=where)


def wheelset(dims: WheelsetDimensions | None = None, name: str = "wheelset",
             source: str | None = None) -> Profile:
    """Two straight-web wheels back to back on a solid axle; axis on the boundary, free."""
    d = dims or WheelsetDimensions()
    where = source or f"profile '{name}'"
    if d.web_offset != 0.0:
        raise GeometryError(f"{where}: dimensions.web_offset: the wheelset has straight-web "
                            "wheels (web_offset 0)")
    pts, tags, contact, web = _wheel_chain(d, where)
    shift = 0.5 * d.back_to_back
    right = pts + [0.0, shift]                                # +z wheel
    z_in, z_out = right[0, 1], right[-1, 1]                   # hub ends
    j0, j1 = d.journal_centre - 0.5 * d.journal_length, d.journal_centre + 0.5 * d.journal_length
    if not d.journal_radius < d.dust_guard_radius < d.hub_bore_radius:
        raise GeometryError(f"{where}: dimensions: need journal_radius < dust_guard_radius < "
                            "hub_bore_radius")
    if not d.axle_body_radius < d.hub_bore_radius:
        raise GeometryError(f"{where}: dimensions.axle_body_radius: must be below "
                            "hub_bore_radius")
    if not (0 < z_in and z_out < j0):
        raise GeometryError(f"{where}: dimensions: the hubs must lie between the axle centre "
                            f"and the journals (hub from {z_in:g} to {z_out:g} m, journal from "
                            f"{j0:g} m); check back_to_back, journal_centre, journal_length")
    right[0, 0] = d.axle_body_radius                          # hub inner face meets the body
    right[-1, 0] = d.dust_guard_radius                        # hub outer face meets the guard
    left = (right * [1.0, -1.0])[::-1]                        # mirror, reversed: still CCW
    left_tags = tags[::-1]
    # CCW: up the outside (growing z), then down the axis
    chain = [(0.0, -j1), (d.journal_radius, -j1), (d.journal_radius, -j0),
             (d.dust_guard_radius, -j0)]
    chain_tags = ["axle", "axle", "axle", "axle"]             # end, journal, step, guard
    all_pts = [*chain, *map(tuple, left)]
    all_tags = [*chain_tags, *left_tags, "axle"]              # ... body between the hubs
    all_pts += [*map(tuple, right)]
    all_tags += [*tags, "axle"]                               # right wheel, then guard
    all_pts += [(d.dust_guard_radius, j0), (d.journal_radius, j0), (d.journal_radius, j1),
                (0.0, j1)]
    all_tags += ["axle", "axle", "axle", "axis"]              # step, journal, end, axis
    pts_all = np.array(all_pts)
    offset = len(chain) + len(left)
    return Profile.from_polygon(pts_all, clamped_edges=(), name=name, edge_tags=all_tags,
                                contact_point=pts_all[offset + contact],
                                web_centre_point=pts_all[offset + web], source=where)


# ---------------------------------------------------------------------------------------------
# YAML files
# ---------------------------------------------------------------------------------------------

_COMMON_KEYS = {"kind", "name", "description"}
_POLYGON_KEYS = {"vertices", "edge_tags", "clamped_edges", "contact_point", "web_centre_point"}


def load_profile(path: str | os.PathLike) -> Profile:
    """Profile from a YAML file with ``kind: straight_web | curved_web | wheelset | polygon``."""
    path = Path(path)
    where = str(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise GeometryError(f"{where}: file not found") from None
    except yaml.YAMLError as exc:
        raise GeometryError(f"{where}: not valid YAML ({exc})") from None
    if not isinstance(data, dict):
        raise GeometryError(f"{where}: expected a mapping with at least the key 'kind'")
    return profile_from_mapping(data, where, default_name=path.stem)


def profile_from_mapping(data: Mapping, where: str, default_name: str = "profile") -> Profile:
    """Profile from the (already parsed) contents of a profile file; see :func:`load_profile`."""
    kind = data.get("kind")
    if kind not in KINDS:
        raise GeometryError(f"{where}: kind: unknown kind {kind!r}; allowed: {', '.join(KINDS)}")
    name = str(data.get("name", default_name))
    allowed = _COMMON_KEYS | (_POLYGON_KEYS if kind == "polygon" else {"dimensions"})
    for key in data:
        if key not in allowed:
            raise GeometryError(f"{where}: {key}: unknown key for kind '{kind}'; allowed: "
                                f"{', '.join(sorted(allowed))}")
    if kind == "polygon":
        if "vertices" not in data:
            raise GeometryError(f"{where}: vertices: missing (list of [r, z] pairs in m)")
        return Profile.from_polygon(
            data["vertices"], clamped_edges=data.get("clamped_edges") or (),
            contact_point=data.get("contact_point"), name=name,
            edge_tags=data.get("edge_tags"), web_centre_point=data.get("web_centre_point"),
            source=where)
    cls = WheelsetDimensions if kind == "wheelset" else WheelDimensions
    dims_in = data.get("dimensions") or {}
    if not isinstance(dims_in, Mapping):
        raise GeometryError(f"{where}: dimensions: expected a mapping of name: value")
    names = {f.name for f in dataclasses.fields(cls)}
    for key, value in dims_in.items():
        if key not in names:
            raise GeometryError(f"{where}: dimensions.{key}: unknown dimension for kind "
                                f"'{kind}'; allowed: {', '.join(sorted(names))}")
        if key != "hub_centre_z" or value is not None:
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise GeometryError(f"{where}: dimensions.{key}: expected a number, got "
                                    f"{value!r} (write floats as 1.0e+3, not 1e3)")
    base = cls() if kind != "curved_web" else dataclasses.replace(cls(), web_offset=0.050)
    dims = dataclasses.replace(base, **dims_in)
    builder = {"straight_web": straight_web_wheel, "curved_web": curved_web_wheel,
               "wheelset": wheelset}[kind]
    return builder(dims, name=name, source=where)
