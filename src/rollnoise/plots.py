"""Figures: one function per figure, taking Datasets, returning a matplotlib Figure."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure


def _outline(mesh: xr.Dataset) -> np.ndarray:
    """Boundary edges as node triples (start, middle, end) for drawing quadratic segments."""
    edges = mesh["boundary_edges"].values
    return edges[:, [0, 2, 1]]


def plot_mode_shapes(mesh: xr.Dataset, modes: xr.Dataset, harmonics=(0, 1, 2, 3, 5),
                     per_harmonic: int = 4, scale: float = 0.08) -> Figure:
    """Deformed cross-sections (boundary outline) of the lowest elastic modes per harmonic.

    Rows: harmonics n (those present), columns: the first ``per_harmonic`` modes above 1 Hz.
    The deformation is ũ_r, ũ_z scaled to ``scale`` × the cross-section size.
    """
    ns = [n for n in harmonics if n in modes["n"].values] or list(modes["n"].values[:5])
    fig = Figure(figsize=(2.6 * per_harmonic, 2.8 * len(ns)), layout="constrained")
    axes = fig.subplots(len(ns), per_harmonic, squeeze=False)
    r, z = mesh["r"].values, mesh["z"].values
    size = max(np.ptp(r), np.ptp(z))
    edges = _outline(mesh)
    position = np.full(r.size, -1)
    position[modes["bnode"].values] = np.arange(modes.sizes["bnode"])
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
            shape = sel["boundary_shape"].values[:, :, m]
            u = shape[position[edges]]  # (edge, 3, component)
            amp = np.abs(u).max() or 1.0  # circumferential modes stay nearly flat
            k = scale * size / amp
            rest = np.stack([r[edges], z[edges]], axis=-1)
            moved = rest + k * u[..., [0, 2]]
            ax.add_collection(LineCollection(rest, colors="0.75", linewidths=0.6))
            ax.add_collection(LineCollection(moved, colors="C0", linewidths=1.0))
            ax.autoscale_view()
            label = str(sel["label"].values[m])
            circles = int(sel["nodal_circles"].values[m])
            extra = f", {circles} c" if label == "axial" and circles >= 0 else ""
            ax.set_title(f"n={n}, {sel['f0'].values[m]:.0f} Hz\n{label}{extra}", fontsize=8)
    fig.suptitle(f"Mode shapes: {modes.attrs.get('name', '')}")
    return fig
