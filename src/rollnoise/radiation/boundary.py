"""The wheel's radiating boundary from its FE mesh: surface elements by tag (tread, web and
rim faces; rigid bore and axle runs merged) and the modal normal velocities on them.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from rollnoise.gauss import gauss_legendre
from rollnoise.radiation.elements import (
    Boundary,
    as_boundary,
    element_lengths,
    element_points,
    shape_functions,
)
from rollnoise.radiation.solver import SOUND_SPEED

# ----------------------------------------------------------------------------- wheel boundary
RADIAL_TAGS = ("tread",)
AXIAL_TAGS = ("web_face", "rim_face")
RIGID_TAGS = ("bore", "axle")


def _tag_names(mesh: xr.Dataset) -> list[str]:
    meanings = mesh["edge_tag"].attrs.get("flag_meanings")
    if meanings is None:
        raise ValueError("mesh: edge_tag lacks the CF attribute 'flag_meanings' (mesh contract)")
    return str(meanings).split()


def _merge_rigid_runs(fe_nodes, tags, X, lengths, rigid, target):
    """Boundary segments: every FE edge, except that consecutive straight collinear edges of
    one rigid surface (v = 0: bore, axle) are merged into straight segments up to ``target`` long
    (the BEM need not resolve an FE mesh finer than the wavelength where nothing vibrates).

    Returns a list of (FE nodes (start, middle, end), X (3, 2), tag, first edge, composite).
    """
    chord = X[:, 2] - X[:, 0]
    straight = np.linalg.norm(X[:, 1] - 0.5 * (X[:, 0] + X[:, 2]), axis=1) < 1e-9 * lengths
    direction = chord / np.linalg.norm(chord, axis=1, keepdims=True)
    by_start = {int(a): e for e, a in enumerate(fe_nodes[:, 0])}
    successor = np.array([by_start.get(int(b), -1) for b in fe_nodes[:, 2]])

    def joins(e):  # edge e continues into its successor as one straight rigid line
        f = successor[e]
        return (f >= 0 and rigid[e] and rigid[f] and straight[e] and straight[f]
                and tags[e] == tags[f] and direction[e] @ direction[f] > 1 - 1e-12)

    has_pred = np.zeros(len(fe_nodes), bool)
    for e in range(len(fe_nodes)):
        if joins(e):
            has_pred[successor[e]] = True
    segments, seen = [], np.zeros(len(fe_nodes), bool)
    for e0 in [*np.flatnonzero(~has_pred), *range(len(fe_nodes))]:
        if seen[e0]:
            continue
        run = [e0]
        seen[e0] = True
        while joins(run[-1]) and not seen[successor[run[-1]]]:
            run.append(successor[run[-1]])
            seen[run[-1]] = True
        if len(run) == 1:
            segments.append((fe_nodes[e0], X[e0], tags[e0], e0, False))
            continue
        chunk = [run[0]]
        for e in [*run[1:], None]:
            if e is not None and lengths[chunk + [e]].sum() <= target * (1 + 1e-9):
                chunk.append(e)
                continue
            a, b = fe_nodes[chunk[0], 0], fe_nodes[chunk[-1], 2]
            Xa, Xb = X[chunk[0], 0], X[chunk[-1], 2]
            if len(chunk) == 1:
                segments.append((fe_nodes[chunk[0]], X[chunk[0]], tags[chunk[0]], chunk[0], False))
            else:
                segments.append((np.array([a, a, b]), np.stack([Xa, 0.5 * (Xa + Xb), Xb]),
                                 tags[chunk[0]], chunk[0], True))
            chunk = [e] if e is not None else []
    return segments


def boundary_from_mesh(mesh: xr.Dataset, frequency_max: float = 10000.0,
                       elements_per_wavelength: float = 6.0, c0: float = SOUND_SPEED,
                       subdivide: int = 1, rigid_max_length: float = 0.05) -> xr.Dataset:
    """BEM boundary of a mesh dataset (``boundary_edges``, ``edge_tag``; mesh contract).

    Every quadratic FE boundary edge becomes m BEM elements, m = ``subdivide``·max(1,
    ⌈L·epw·f_max/c0⌉) (``subdivide`` = 2 doubles the density for convergence checks), placed
    along the FE edge by its own quadratic map, so FE boundary displacements interpolate exactly
    (``source_node``/``source_weight``: the FE nodes and shape-function weights of each BEM
    node). Edges on the axis r = 0 (tag ``axis`` or all nodes at r = 0) are left out. The hub
    bore is kept as a rigid surface (v = 0; tags in :data:`RIGID_TAGS`, also the axle of a
    wheelset, whose radiation the paper excludes) so that Γ stays closed; straight runs of a
    rigid surface are merged into elements up to min(λ/epw, ``rigid_max_length``) long
    (0 disables merging).
    """
    for key in ("r", "z", "boundary_edges", "edge_tag"):
        if key not in mesh:
            raise ValueError(
                f"mesh: missing variable '{key}' (mesh contract, docs/architecture.md)")
    if not (frequency_max > 0 and elements_per_wavelength > 0):
        raise ValueError("boundary_from_mesh: frequency_max and elements_per_wavelength "
                         "(config radiation.elements_per_wavelength) must be positive")
    names = _tag_names(mesh)
    r, z = mesh["r"].values, mesh["z"].values
    edges = mesh["boundary_edges"].values.astype(int)  # start, end, middle
    tags = mesh["edge_tag"].values.astype(int)
    fe_nodes = edges[:, [0, 2, 1]]  # FE order (start, middle, end) at ξ = −1, 0, 1
    on_axis = np.all(np.abs(r[fe_nodes]) < 1e-12, axis=1)
    if "axis" in names:
        on_axis |= tags == names.index("axis")
    fe_nodes, tags = fe_nodes[~on_axis], tags[~on_axis]
    X = np.stack([r[fe_nodes], z[fe_nodes]], -1)
    lengths = element_lengths(Boundary(r, z, fe_nodes, tags))
    h = c0 / (frequency_max * elements_per_wavelength)
    m = int(subdivide) * np.maximum(1, np.ceil(lengths / h - 1e-9).astype(int))
    rigid = np.isin(tags, [names.index(t) for t in RIGID_TAGS if t in names])
    segments = _merge_rigid_runs(fe_nodes, tags, X, lengths, rigid,
                                 min(h, rigid_max_length) / int(subdivide))

    corner_ids = np.unique([[seg[0][0], seg[0][2]] for seg in segments])
    bem_of_corner = {int(c): i for i, c in enumerate(corner_ids)}
    node_r, node_z = list(r[corner_ids]), list(z[corner_ids])
    src_node = [[int(c), int(c), int(c)] for c in corner_ids]
    src_w = [[1.0, 0.0, 0.0] for _ in corner_ids]
    elements, el_tag, el_edge = [], [], []
    inner_points = {}  # m → the 2m − 1 inner node parameters ξ and their shape functions
    for nodes, Xe, tag, edge, composite in segments:  # a few hundred: build the index lists
        me = 1 if composite else int(m[edge])
        if me not in inner_points:
            xi = np.linspace(-1.0, 1.0, 2 * me + 1)[1:-1]
            inner_points[me] = xi, shape_functions(xi)[0]
        xi, N = inner_points[me]
        inner = N @ Xe
        first = len(node_r)
        node_r += list(inner[:, 0])
        node_z += list(inner[:, 1])
        if composite:  # rigid straight run (v = 0): linear weights between its end nodes
            t = 0.5 * (xi + 1.0)
            src_node += [[nodes[0], nodes[0], nodes[2]]] * len(inner)
            src_w += np.stack([1.0 - t, 0.0 * t, t], -1).tolist()
        else:
            src_node += [list(nodes)] * len(inner)
            src_w += N.tolist()
        ids = np.concatenate([[bem_of_corner[int(nodes[0])]], first + np.arange(len(inner)),
                              [bem_of_corner[int(nodes[2])]]])
        elements += [ids[2 * j:2 * j + 3] for j in range(me)]
        el_tag += [tag] * me
        el_edge += [edge] * me
    b = Boundary(np.clip(node_r, 0.0, None), np.asarray(node_z), np.asarray(elements),
                 np.asarray(el_tag))
    nr = np.empty((b.n_elements, 3))
    nz = np.empty((b.n_elements, 3))
    for a, xi in enumerate((-1.0, 0.0, 1.0)):
        _, _, _, nra, nza, _ = element_points(b.coordinates(), np.array([xi]))
        nr[:, a], nz[:, a] = nra[:, 0], nza[:, 0]
    flags = {"flag_values": np.arange(len(names), dtype=np.int8), "flag_meanings": " ".join(names)}
    ds = xr.Dataset(
        {
            "r": ("bem_node", b.r, {"units": "m", "long_name": "radial coordinate of BEM node"}),
            "z": ("bem_node", b.z, {"units": "m", "long_name": "axial coordinate of BEM node"}),
            "source_node": (("bem_node", "fe_node"), np.asarray(src_node, np.int32),
                            {"units": "1", "long_name": "mesh nodes interpolated to the BEM node"}),
            "source_weight": (("bem_node", "fe_node"), np.asarray(src_w),
                              {"units": "1", "long_name": "quadratic shape-function weights"}),
            "element_nodes": (("bem_element", "element_node"), b.elements.astype(np.int32),
                              {"units": "1", "long_name": "BEM nodes (start, middle, end)"}),
            "element_tag": ("bem_element", b.tag.astype(np.int8),
                            {"units": "1", "long_name": "surface tag", **flags}),
            "element_edge": ("bem_element", np.asarray(el_edge, np.int32),
                             {"units": "1", "long_name": "index of the non-axis mesh edge"}),
            "normal_r": (("bem_element", "element_node"), nr,
                         {"units": "1", "long_name": "outward normal, radial component"}),
            "normal_z": (("bem_element", "element_node"), nz,
                         {"units": "1", "long_name": "outward normal, axial component"}),
        },
        coords={"element_node": ["start", "middle", "end"]},
        attrs={"frequency_max": float(frequency_max),
               "elements_per_wavelength": float(elements_per_wavelength),
               "hub_bore": "kept as a rigid surface (v = 0) so that the boundary is closed",
               "rigid_tags": " ".join(RIGID_TAGS)},
    )
    return ds


def surface_mask(boundary_ds: xr.Dataset, tags) -> np.ndarray:
    """Element mask (element,) of the surfaces named ``tags``."""
    names = boundary_ds["element_tag"].attrs["flag_meanings"].split()
    codes = [names.index(t) for t in tags if t in names]
    return np.isin(boundary_ds["element_tag"].values, codes)


def surface_area(boundary, mask) -> float:
    """Area 2π∫ r ds (m²) of the masked elements."""
    b = as_boundary(boundary)
    xg, wg = gauss_legendre(6)
    yr, _, jac, _, _, _ = element_points(b.coordinates(), xg)
    return float(2 * np.pi * ((jac * yr) @ wg)[np.asarray(mask)].sum())


def modal_normal_shapes(boundary_ds: xr.Dataset, modes: xr.Dataset) -> np.ndarray:
    """Element-wise normal displacement ψ = ũ_r n_r + ũ_z n_z (n, element, 3, mode) of the modes.

    ``modes.boundary_shape`` (n, bnode, component, mode) holds ũ on the mesh boundary nodes
    (coordinate ``bnode`` = mesh node index); the r and z components of the tilde form are
    physical. Rigid surfaces (bore, axle) get ψ = 0.
    """
    shape = modes["boundary_shape"].transpose("n", "bnode", "component", "mode").values
    bnode = modes["bnode"].values
    lookup = np.full(int(max(bnode.max(), boundary_ds["source_node"].values.max())) + 1, -1)
    lookup[bnode] = np.arange(bnode.size)
    src = lookup[boundary_ds["source_node"].values]
    if np.any(src < 0):
        raise ValueError("modes: boundary_shape lacks nodes of the mesh boundary; modes.nc and "
                         "mesh.nc must come from the same mesh")
    w = boundary_ds["source_weight"].values
    u = np.einsum("bk,nbkcm->nbcm", w, shape[:, src])  # (n, bem_node, component, mode)
    el = boundary_ds["element_nodes"].values
    psi = (u[:, el, 0] * boundary_ds["normal_r"].values[None, ..., None]
           + u[:, el, 2] * boundary_ds["normal_z"].values[None, ..., None])
    psi[:, surface_mask(boundary_ds, RIGID_TAGS)] = 0.0
    return psi
