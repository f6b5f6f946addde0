"""Figure of the mesh stage: the cross-section mesh of a wheel, boundary edges by tag.

Cross-sections are drawn as wheels usually are: axial coordinate z horizontal, radius r
vertical, both in mm, equal aspect.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.figure import Figure

_OUTLINE_ORDER = {8: [0, 4, 1, 5, 2, 6, 3, 7], 6: [0, 3, 1, 4, 2, 5]}


def plot_mesh(mesh: xr.Dataset) -> Figure:
    """Mesh of a cross-section: elements, boundary coloured by surface tag, output points."""
    r, z = mesh["r"].values * 1e3, mesh["z"].values * 1e3
    conn = mesh["connectivity"].values
    outline = conn[:, _OUTLINE_ORDER[conn.shape[1]]]
    width, height = np.ptp(z), np.ptp(r)
    aspect = height / max(width, 1e-12)
    fig_w = 10.0 if aspect < 1 else 6.0
    fig = Figure(figsize=(fig_w, min(max(fig_w * aspect, 3.0), 9.0) + 1.2), layout="constrained")
    ax = fig.add_subplot()
    ax.add_collection(PolyCollection(np.stack([z[outline], r[outline]], axis=-1),
                                     facecolor="0.93", edgecolor="0.55", linewidth=0.3))
    meanings = mesh["edge_tag"].attrs["flag_meanings"].split()
    tags = mesh["edge_tag"].values
    seg = mesh["boundary_edges"].values[:, [0, 2, 1]]          # start, middle, end
    cmap = _tag_colours()
    for code in np.unique(tags):
        sel = seg[tags == code]
        ax.add_collection(LineCollection(np.stack([z[sel], r[sel]], axis=-1),
                                         color=cmap[meanings[code]], linewidth=2.0,
                                         label=meanings[code]))
    for attr, marker, label in (("contact_node", "o", "contact point"),
                                ("web_centre_node", "^", "web centre")):
        i = int(mesh.attrs[attr])
        ax.plot(z[i], r[i], marker, color="k", markersize=7, label=label, linestyle="none")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("axial coordinate z (mm)")
    ax.set_ylabel("radius r (mm)")
    ax.set_title(f"{mesh.attrs['name']}\n{conn.shape[0]} {mesh.attrs['element_type']} "
                 f"elements, {len(r)} nodes, edges <= {1e3 * float(mesh.attrs['max_size']):g} mm",
                 fontsize="medium")
    # below the axes: placing it at "best" inside them tests every element path (13 s of the
    # wheelset's 5909 elements)
    fig.legend(loc="outside lower center", fontsize="small", ncols=4)
    return fig


def _tag_colours() -> dict[str, str]:
    return {"tread": "tab:red", "flange": "tab:orange", "rim_face": "tab:green",
            "web_face": "tab:blue", "hub": "tab:purple", "bore": "tab:brown",
            "axle": "tab:pink", "axis": "tab:gray", "other": "tab:olive"}
