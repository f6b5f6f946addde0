"""Figures: one function per figure, taking Datasets and returning a matplotlib Figure.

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
    ax.legend(loc="best", fontsize="small", ncols=2)
    return fig


def _tag_colours() -> dict[str, str]:
    return {"tread": "tab:red", "flange": "tab:orange", "rim_face": "tab:green",
            "web_face": "tab:blue", "hub": "tab:purple", "bore": "tab:brown",
            "axle": "tab:pink", "axis": "tab:gray", "other": "tab:olive"}


def plot_mode_shapes(mesh: xr.Dataset, modes: xr.Dataset, harmonics=(0, 1, 2, 3, 5),
                     per_harmonic: int = 4, scale: float = 0.08) -> Figure:
    """Deformed cross-sections (boundary outline) of the lowest elastic modes per harmonic.

    Rows: harmonics n (those present), columns: the first ``per_harmonic`` modes above 1 Hz;
    grey: undeformed boundary. The deformation (ũ_r, ũ_z) is scaled so that the largest
    component (ũ_θ included, so circumferential modes stay nearly flat) is ``scale`` × the
    cross-section size. Axial coordinate z horizontal, radius r vertical, in mm.
    """
    ns = [n for n in harmonics if n in modes["n"].values] or list(modes["n"].values[:5])
    r, z = mesh["r"].values * 1e3, mesh["z"].values * 1e3
    aspect = np.ptp(r) / max(np.ptp(z), 1e-12)
    width = 2.4
    fig = Figure(figsize=(width * per_harmonic, (min(max(width * aspect, 1.2), 4.0) + 0.5)
                          * len(ns)), layout="constrained")
    axes = fig.subplots(len(ns), per_harmonic, squeeze=False)
    size = max(np.ptp(r), np.ptp(z))
    seg = mesh["boundary_edges"].values[:, [0, 2, 1]]  # start, middle, end
    position = np.full(r.size, -1)
    position[modes["bnode"].values] = np.arange(modes.sizes["bnode"])
    rest = np.stack([z[seg], r[seg]], axis=-1)
    for row, n in enumerate(ns):
        sel = modes.sel(n=n)
        elastic = np.flatnonzero(sel["f0"].values > 1.0)[:per_harmonic]
        for col in range(per_harmonic):
            ax = axes[row, col]
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            if col >= elastic.size:
                ax.set_axis_off()
                continue
            m = int(elastic[col])
            u = sel["boundary_shape"].values[:, :, m][position[seg]]  # (edge, 3, component)
            k = scale * size / (np.abs(u).max() or 1.0)
            moved = rest + k * u[..., [2, 0]]
            ax.add_collection(LineCollection(rest, colors="0.75", linewidths=0.6))
            ax.add_collection(LineCollection(moved, colors="C0", linewidths=1.0))
            ax.autoscale_view()
            label = str(sel["label"].values[m])
            circles = int(sel["nodal_circles"].values[m])
            extra = f", {circles} circles" if label == "axial" and circles >= 0 else ""
            ax.set_title(f"n={n}: {sel['f0'].values[m]:.0f} Hz\n{label}{extra}", fontsize=8)
    fig.suptitle(f"Mode shapes: {modes.attrs.get('name', '')}")
    return fig
