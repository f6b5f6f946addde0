"""Test utility: structured 8-node-quad mesh of a rectangle in (r, z), in the mesh contract.

The annular plate and the ring of the validation tests are rectangles of the cross-section;
this mesher lets the FE tests run without gmsh. Sides: 0 bottom (z = z0), 1 outer (r = r1),
2 top (z = z1), 3 inner (r = r0); ``tags`` names each side's surface code and ``clamped``
lists the sides whose nodes are clamped.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

EDGE_FLAGS = ("tread", "flange", "rim_face", "web_face", "hub", "bore", "axle", "axis", "other")


def rectangle_mesh(r0: float, r1: float, z0: float, z1: float, nr: int, nz: int,
                   clamped: tuple[int, ...] = (), tags=("web_face", "tread", "web_face", "bore"),
                   name: str = "rectangle", contact: tuple[float, float] | None = None
                   ) -> xr.Dataset:
    """Quad8 mesh of [r0, r1] × [z0, z1], nr × nz elements (mesh contract, architecture.md)."""
    gr = np.linspace(r0, r1, 2 * nr + 1)
    gz = np.linspace(z0, z1, 2 * nz + 1)
    I, K = np.meshgrid(np.arange(2 * nr + 1), np.arange(2 * nz + 1), indexing="ij")
    keep = ~((I % 2 == 1) & (K % 2 == 1))
    number = -np.ones(I.shape, dtype=np.int64)
    number[keep] = np.arange(keep.sum())
    r = gr[I[keep]]
    z = gz[K[keep]]
    ie, ke = np.meshgrid(2 * np.arange(nr), 2 * np.arange(nz), indexing="ij")
    ie, ke = ie.ravel(), ke.ravel()
    offsets = [(0, 0), (2, 0), (2, 2), (0, 2), (1, 0), (2, 1), (1, 2), (0, 1)]
    conn = np.stack([number[ie + di, ke + dk] for di, dk in offsets], axis=1)

    edges, tag = [], []
    def side(points, code):  # points along the side in counter-clockwise order (grid indices)
        for s in range(0, len(points) - 2, 2):
            edges.append([number[points[s]], number[points[s + 2]], number[points[s + 1]]])
            tag.append(EDGE_FLAGS.index(code))
    ni, nk = 2 * nr, 2 * nz
    side([(i, 0) for i in range(ni + 1)], tags[0])
    side([(ni, k) for k in range(nk + 1)], tags[1])
    side([(i, nk) for i in range(ni, -1, -1)], tags[2])
    side([(0, k) for k in range(nk, -1, -1)], tags[3])
    edges = np.array(edges)
    tag = np.array(tag)

    n_nodes = r.size
    masks = {}
    for name_ in ("tread", "rim_face", "web_face"):
        m = np.zeros(n_nodes, np.int8)
        m[edges[tag == EDGE_FLAGS.index(name_)].ravel()] = 1
        masks[name_] = m
    clamp = np.zeros(n_nodes, np.int8)
    sides = [(I == I) & (K == 0), I == ni, K == nk, I == 0]
    for s in clamped:
        clamp[number[sides[s] & keep]] = 1
    masks["clamped"] = clamp
    masks["axis"] = (np.abs(r) < 1e-12).astype(np.int8)
    if contact is None:
        contact = (r1, 0.5 * (z0 + z1))
    contact_node = int(np.argmin((r - contact[0]) ** 2 + (z - contact[1]) ** 2))
    web_centre = int(np.argmin((r - 0.5 * (r0 + r1)) ** 2 + (z - z1) ** 2))
    ds = xr.Dataset(
        {
            "r": ("node", r, {"units": "m", "long_name": "radial coordinate"}),
            "z": ("node", z, {"units": "m", "long_name": "axial coordinate"}),
            "connectivity": (("element", "local_node"), conn,
                             {"units": "1", "long_name": "element node indices"}),
            "boundary_edges": (("edge", "edge_node"), edges,
                               {"units": "1", "long_name": "boundary edges (start, end, mid)"}),
            "edge_tag": ("edge", tag, {"units": "1", "long_name": "surface code",
                                       "flag_values": np.arange(len(EDGE_FLAGS)),
                                       "flag_meanings": " ".join(EDGE_FLAGS)}),
            **{k: ("node", v, {"units": "1", "long_name": f"{k} node mask"})
               for k, v in masks.items()},
        },
        attrs={"name": name, "r0": float(r[contact_node]), "contact_node": contact_node,
               "web_centre_node": web_centre, "max_size": max((r1 - r0) / nr, (z1 - z0) / nz),
               "element_type": "quad8"},
    )
    return ds
