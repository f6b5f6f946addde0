"""Quadratic 2-D meshes of a :class:`~rollnoise.geometry.Profile` with gmsh, as a Dataset.

:func:`build_mesh` meshes the polygon with 8-node serendipity quadrilaterals (gmsh
Frontal-Delaunay for quads + Blossom recombination on an even number of uniform boundary
segments, incomplete second order); if gmsh cannot make an all-quad mesh it falls back to
6-node triangles. ``max_size`` bounds every corner-to-corner element edge (gmsh's size is only a
target, so it is shrunk until the bound holds). Every edge is straight, so mid-side
nodes are placed at edge midpoints and the isoparametric map is exact: 2π∫ρ r dA of the FE mass
matrix equals the polygon's exact value. The contact and web-centre points are mesh nodes.

The Dataset follows the mesh contract of ``docs/architecture.md``:

- ``r``, ``z`` (node); ``connectivity`` (element, local_node): corners counter-clockwise in
  (r, z), then mid-side nodes (side i joins corner i and i+1);
- ``boundary_edges`` (edge, edge_node): quadratic boundary segments (start, end, middle),
  traversed counter-clockwise (outward normal (dz/ds, -dr/ds)), starting at profile vertex 0;
  ``boundary_profile_edge`` (edge): index of the profile edge each segment lies on;
- ``edge_tag`` (edge): surface code (CF flags, :data:`~rollnoise.geometry.EDGE_TAGS`);
- node masks ``clamped``, ``tread``, ``rim_face`` (rim_face and flange edges), ``web_face``,
  ``axis`` (nodes at r = 0), int8;
- attrs ``name``, ``r0``, ``contact_node``, ``web_centre_node``, ``max_size``,
  ``element_type`` (``quad8`` or ``tri6``).

Node numbering is deterministic: the same profile and size give the identical mesh.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from rollnoise.geometry import EDGE_TAGS, GeometryError, Profile, point_edge_distance

MASK_TAGS = {
    "tread": ("tread",),
    "rim_face": ("rim_face", "flange"),
    "web_face": ("web_face",),
}
"""Node masks of the dataset and the edge tags whose nodes they hold (besides clamped, axis)."""

_GMSH_QUAD8, _GMSH_TRI6, _GMSH_LINE3, _GMSH_QUAD4, _GMSH_TRI3 = 16, 9, 8, 3, 2
_MAX_ELEMENTS = 2_000_000
_MAX_PASSES = 24


def build_mesh(profile: Profile, max_size: float = 0.01) -> xr.Dataset:
    """Mesh ``profile`` with second-order elements whose edges are all <= ``max_size`` (m).

    Raises :class:`~rollnoise.geometry.GeometryError` (a ``ValueError``) for a size that is not
    positive, larger than the part, or so small that the mesh would exceed 2e6 elements.
    """
    _check_size(profile, max_size)
    splits = _split_points(profile)
    import gmsh  # deferred: importing gmsh is slow and only meshing needs it

    gmsh.initialize(readConfigFiles=False, interruptible=False)  # no user gmshrc: reproducible
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.Verbosity", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        for quad in (True, False):
            found = _size_search(gmsh, profile, splits, max_size, quad)
            if found is not None:
                break
        else:
            raise RuntimeError(f"gmsh could not mesh '{profile.name}' with element edges "
                               f"below {max_size:g} m")
        target, longest, curve_edges = found
        mesh = _extract(gmsh, profile, curve_edges, _GMSH_QUAD8 if quad else _GMSH_TRI6)
    finally:
        gmsh.finalize()
    mesh.attrs["max_size"] = float(max_size)
    mesh.attrs["target_size"] = target
    mesh.attrs["max_edge_length"] = longest
    return mesh


def _size_search(gmsh, profile: Profile, splits, max_size: float, quad: bool):
    """Largest gmsh target size (found by shrinking) whose element edges all are <= max_size.

    gmsh's size is a target, not a bound: thin parts (a 28 mm web at 1 cm) get recombined
    quadrilaterals with edges up to ~1.4x the target, so the target is shrunk until the bound
    holds. Returns (target, longest edge, curve -> profile edge) or None if no pass gave an
    all-quad (or all-triangle) mesh within the bound.
    """
    target = float(max_size)
    for _ in range(_MAX_PASSES):
        gmsh.clear()
        curve_edges = _geometry(gmsh, profile, splits, target)
        _options(gmsh, target, quad)
        gmsh.model.mesh.generate(2)
        types, _, _ = gmsh.model.mesh.getElements(2)
        if list(types) != [_GMSH_QUAD4 if quad else _GMSH_TRI3]:
            target *= 0.99                           # Blossom left triangles: perturb
            continue
        gmsh.model.mesh.setOrder(2)
        longest = _longest_element_edge(gmsh, _GMSH_QUAD8 if quad else _GMSH_TRI6)
        if longest <= max_size * (1 + 1e-9):
            return target, longest, curve_edges
        target *= float(np.clip(0.98 * max_size / longest, 0.9, 0.99))
    return None


def _longest_element_edge(gmsh, elem_type: int) -> float:
    """Longest corner-to-corner element edge of the current mesh, m."""
    node_tags, coords, _ = gmsh.model.mesh.getNodes()
    xy = np.zeros((int(node_tags.max()) + 1, 2))
    xy[node_tags.astype(np.int64)] = coords.reshape(-1, 3)[:, :2]
    _, _, nodes = gmsh.model.mesh.getElements(2)
    per, corners = (8, 4) if elem_type == _GMSH_QUAD8 else (6, 3)
    c = xy[np.asarray(nodes[0], dtype=np.int64).reshape(-1, per)[:, :corners]]
    return float(np.hypot(*(np.roll(c, -1, axis=1) - c).transpose(2, 0, 1)).max())


def _check_size(profile: Profile, max_size: float) -> None:
    extent = np.ptp(profile.vertices, axis=0)
    if not (isinstance(max_size, int | float) and np.isfinite(max_size) and max_size > 0):
        raise GeometryError(f"mesh.max_size: must be a positive length in m, got {max_size!r}")
    if max_size > extent.max():
        raise GeometryError(f"mesh.max_size: {max_size:g} m is larger than the part "
                            f"'{profile.name}' ({extent[0]:g} m x {extent[1]:g} m); choose a "
                            "size below its dimensions")
    estimate = abs(profile.signed_area()) / max_size**2
    if estimate > _MAX_ELEMENTS:
        raise GeometryError(f"mesh.max_size: {max_size:g} m would give ~{estimate:.2g} "
                            f"elements for '{profile.name}' (limit {_MAX_ELEMENTS:.0e}); "
                            "choose a larger size")


def _split_points(profile: Profile) -> dict[int, list[float]]:
    """Edge parameters t in (0, 1) where the contact / web-centre points split an edge."""
    tol = 1e-9 * profile.size
    splits: dict[int, list[float]] = {}
    for point in (profile.contact_point, profile.web_centre_point):
        dist, t = point_edge_distance(profile.vertices, point)
        i = int(np.argmin(dist))
        length = float(np.hypot(*(np.roll(profile.vertices, -1, 0)[i] - profile.vertices[i])))
        if tol < t[i] * length < length - tol:
            splits.setdefault(i, [])
            if all(abs(t[i] - s) * length > tol for s in splits[i]):
                splits[i].append(float(t[i]))
    return {i: sorted(ts) for i, ts in splits.items()}


def _geometry(gmsh, profile: Profile, splits, size: float) -> list[int]:
    """Points, lines and the plane surface in gmsh's built-in kernel.

    Returns, for each gmsh curve tag (1-based, in creation order), the profile edge index.
    """
    geo = gmsh.model.geo
    verts = profile.vertices
    k = len(verts)
    chain: list[tuple[np.ndarray, int]] = []       # (point, profile edge starting there)
    for i in range(k):
        chain.append((verts[i], i))
        a, b = verts[i], verts[(i + 1) % k]
        for t in splits.get(i, ()):
            chain.append((a + t * (b - a), i))
    tags = [geo.addPoint(float(p[0]), float(p[1]), 0.0, size) for p, _ in chain]
    curve_edges = []
    lines = []
    for j, (_, edge) in enumerate(chain):
        lines.append(geo.addLine(tags[j], tags[(j + 1) % len(chain)]))
        curve_edges.append(edge)
    loop = geo.addCurveLoop(lines)
    geo.addPlaneSurface([loop])
    # uniform boundary segments no longer than size; an even total lets Blossom recombine
    # every triangle pair into quadrilaterals
    pts = np.array([p for p, _ in chain])
    length = np.hypot(*(np.roll(pts, -1, axis=0) - pts).T)
    segments = np.maximum(1, np.ceil(length / size - 1e-9).astype(int))
    if segments.sum() % 2:
        segments[int(np.argmax(length / segments))] += 1
    for line, n in zip(lines, segments, strict=True):
        geo.mesh.setTransfiniteCurve(line, int(n) + 1)
    geo.synchronize()
    return curve_edges


def _options(gmsh, size: float, quad: bool) -> None:
    opt = gmsh.option.setNumber
    opt("Mesh.MeshSizeMax", size)
    opt("Mesh.MeshSizeFromCurvature", 0)
    opt("Mesh.SecondOrderIncomplete", 1)       # serendipity quad8 (and tri6)
    opt("Mesh.SecondOrderLinear", 1)           # mid-side nodes at straight-edge midpoints
    opt("Mesh.ElementOrder", 1)
    if quad:
        opt("Mesh.Algorithm", 8)               # Frontal-Delaunay for quads
        opt("Mesh.RecombineAll", 1)
        opt("Mesh.RecombinationAlgorithm", 1)  # Blossom
    else:
        opt("Mesh.Algorithm", 6)               # Frontal-Delaunay
        opt("Mesh.RecombineAll", 0)


def _extract(gmsh, profile: Profile, curve_edges: list[int], elem_type: int) -> xr.Dataset:
    node_tags, coords, _ = gmsh.model.mesh.getNodes()
    coords = coords.reshape(-1, 3)[:, :2]
    _, _, elem_nodes = gmsh.model.mesh.getElements(2)
    per = 8 if elem_type == _GMSH_QUAD8 else 6
    conn_tags = np.asarray(elem_nodes[0], dtype=np.int64).reshape(-1, per)
    # compact numbering: nodes in order of gmsh tag, only those used by elements
    used = np.unique(conn_tags)
    lookup = np.full(int(node_tags.max()) + 1, -1, dtype=np.int64)
    lookup[node_tags.astype(np.int64)] = np.arange(len(node_tags))
    rz = coords[lookup[used]]
    index = np.full(int(used.max()) + 1, -1, dtype=np.int64)
    index[used] = np.arange(len(used))
    conn = index[conn_tags]
    conn = _counter_clockwise(conn, rz, per // 2)

    # boundary: line3 (start, end, middle) per gmsh curve, chained along each curve
    segments, seg_edge = [], []
    for curve, edge in enumerate(curve_edges, start=1):
        types, _, nodes = gmsh.model.mesh.getElements(1, curve)
        if list(types) != [_GMSH_LINE3]:
            raise RuntimeError(f"gmsh gave boundary element types {list(types)}")
        seg = index[np.asarray(nodes[0], dtype=np.int64).reshape(-1, 3)]
        segments.append(_chain_segments(seg))
        seg_edge.append(np.full(len(seg), edge))
    bnd = np.concatenate(segments)
    bnd_edge = np.concatenate(seg_edge)
    if np.any(bnd < 0) or np.any(bnd[:, 1] != np.roll(bnd[:, 0], -1)):
        raise RuntimeError("boundary segments do not form one closed chain")

    size = profile.size
    on_axis = np.zeros(len(rz), dtype=bool)
    on_axis[np.unique(bnd)] = np.abs(rz[np.unique(bnd), 0]) <= 1e-12 * size
    rz[on_axis, 0] = 0.0
    tag_names = np.array(profile.edge_tags)[bnd_edge]
    tag_code = np.array([EDGE_TAGS.index(t) for t in tag_names], dtype=np.int8)

    def nodes_of(segment_mask) -> np.ndarray:
        mask = np.zeros(len(rz), dtype=np.int8)
        mask[bnd[segment_mask].ravel()] = 1
        return mask

    masks = {"clamped": nodes_of(np.isin(bnd_edge, profile.clamped_edges))}
    for mask_name, tags in MASK_TAGS.items():
        masks[mask_name] = nodes_of(np.isin(tag_names, tags))
    masks["axis"] = on_axis.astype(np.int8)

    def node_at(point) -> int:
        dist = np.hypot(*(rz - np.asarray(point)).T)
        i = int(np.argmin(dist))
        if dist[i] > 1e-8 * size:
            raise RuntimeError(f"no mesh node at {point} (nearest {dist[i]:.3g} m away)")
        return i

    etype = "quad8" if elem_type == _GMSH_QUAD8 else "tri6"
    node_long = {"clamped": "node is clamped (all displacement components zero)",
                 "tread": "node on the tread (radial radiating surface)",
                 "rim_face": "node on a rim face or the flange (axial radiating surface)",
                 "web_face": "node on a web face (axial radiating surface)",
                 "axis": "node on the axis of revolution r = 0"}
    data = {
        "r": ("node", rz[:, 0], {"units": "m", "long_name": "radial coordinate of node"}),
        "z": ("node", rz[:, 1], {"units": "m", "long_name": "axial coordinate of node"}),
        "connectivity": (("element", "local_node"), conn.astype(np.int32), {
            "units": "1", "long_name": "element node indices: corners counter-clockwise in "
            "(r, z), then mid-side nodes (side i joins corners i and i+1)"}),
        "boundary_edges": (("edge", "edge_node"), bnd.astype(np.int32), {
            "units": "1", "long_name": "boundary segment node indices (start, end, middle), "
            "counter-clockwise: outward normal (dz/ds, -dr/ds)"}),
        "edge_tag": ("edge", tag_code, {
            "units": "1", "long_name": "surface tag of boundary segment",
            "flag_values": np.arange(len(EDGE_TAGS), dtype=np.int8),
            "flag_meanings": " ".join(EDGE_TAGS)}),
        "boundary_profile_edge": ("edge", bnd_edge.astype(np.int32), {
            "units": "1", "long_name": "index of the profile edge the segment lies on"}),
    }
    for mask_name, mask in masks.items():
        data[mask_name] = ("node", mask, {"units": "1", "long_name": node_long[mask_name],
                                          "flag_values": np.array([0, 1], dtype=np.int8),
                                          "flag_meanings": "no yes"})
    ds = xr.Dataset(
        {name: xr.Variable(dims, values, attrs) for name, (dims, values, attrs) in data.items()},
        coords={"edge_node": ["start", "end", "middle"]},
        attrs={"name": profile.name, "r0": profile.r0,
               "contact_node": node_at(profile.contact_point),
               "web_centre_node": node_at(profile.web_centre_point),
               "element_type": etype},
    )
    ds.attrs["contact_point"] = np.asarray(profile.contact_point)
    ds.attrs["web_centre_point"] = np.asarray(profile.web_centre_point)
    return ds


def _counter_clockwise(conn: np.ndarray, rz: np.ndarray, corners: int) -> np.ndarray:
    """Reorder elements whose corners run clockwise (signed corner area < 0)."""
    c = rz[conn[:, :corners]]
    area = 0.5 * np.sum(c[:, :, 0] * np.roll(c[:, :, 1], -1, axis=1)
                        - np.roll(c[:, :, 0], -1, axis=1) * c[:, :, 1], axis=1)
    if corners == 4:
        flipped = [0, 3, 2, 1, 7, 6, 5, 4]
    else:
        flipped = [0, 2, 1, 5, 4, 3]
    out = conn.copy()
    out[area < 0] = conn[area < 0][:, flipped]
    return out


def _chain_segments(seg: np.ndarray) -> np.ndarray:
    """Order line3 segments of one open curve so that each ends where the next starts."""
    if len(seg) == 1:
        return seg
    nxt = {int(s): i for i, s in enumerate(seg[:, 0])}
    first = set(seg[:, 0].tolist()) - set(seg[:, 1].tolist())
    if len(first) != 1:
        raise RuntimeError("boundary curve segments are not a single open chain")
    order = [nxt[first.pop()]]
    for _ in range(len(seg) - 1):
        order.append(nxt[int(seg[order[-1], 1])])
    return seg[order]
