"""Figure of the modes stage: deformed cross-sections of the lowest modes per harmonic.

Cross-sections are drawn as wheels usually are: axial coordinate z horizontal, radius r
vertical, both in mm, equal aspect.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure


def _polyline(segments: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x, y of polylines (segment, point, 2) joined into one line broken by NaN: one path
    to draw instead of a path per segment (thousands of boundary edges per axes)."""
    gap = np.full((segments.shape[0], 1, 2), np.nan)
    joined = np.concatenate([segments, gap], axis=1).reshape(-1, 2)
    return joined[:, 0], joined[:, 1]


def plot_mode_shapes(mesh: xr.Dataset, modes: xr.Dataset, harmonics=(0, 1, 2, 3, 5),
                     per_harmonic: int = 4, scale: float = 0.08) -> Figure:
    """Deformed cross-sections (boundary outline) of the lowest elastic modes per harmonic.

    Rows: harmonics n (those present), columns: the first ``per_harmonic`` modes above 1 Hz
    (padding modes, ``below_fmax`` = 0, left out);
    grey: undeformed boundary. The deformation (ũ_r, ũ_z) is scaled so that the largest
    component (ũ_θ included, so circumferential modes stay nearly flat) is ``scale`` × the
    cross-section size. Axial coordinate z horizontal, radius r vertical, in mm.
    """
    ns = [n for n in harmonics if n in modes["n"].values] or list(modes["n"].values[:5])
    r, z = mesh["r"].values * 1e3, mesh["z"].values * 1e3
    aspect = np.ptp(r) / max(np.ptp(z), 1e-12)
    width = 2.4
    # a row: the equal-aspect axes (at least 0.5 in tall) and their two-line title
    fig = Figure(figsize=(width * per_harmonic, (min(max(width * aspect, 0.5), 4.0) + 0.6)
                          * len(ns) + 0.4), layout="constrained")
    axes = fig.subplots(len(ns), per_harmonic, squeeze=False)
    size = max(np.ptp(r), np.ptp(z))
    seg = mesh["boundary_edges"].values[:, [0, 2, 1]]  # start, middle, end
    position = np.full(r.size, -1)
    position[modes["bnode"].values] = np.arange(modes.sizes["bnode"])
    rest = np.stack([z[seg], r[seg]], axis=-1)
    for row, n in enumerate(ns):
        sel = modes.sel(n=n)
        real = sel["below_fmax"].values.astype(bool) if "below_fmax" in sel else True
        elastic = np.flatnonzero((sel["f0"].values > 1.0) & real)[:per_harmonic]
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
            ax.plot(*_polyline(rest), color="0.75", linewidth=0.6)
            ax.plot(*_polyline(moved), color="C0", linewidth=1.0)
            label = str(sel["label"].values[m])
            circles = int(sel["nodal_circles"].values[m])
            extra = f", {circles} circles" if label == "axial" and circles >= 0 else ""
            ax.set_title(f"n={n}: {sel['f0'].values[m]:.0f} Hz\n{label}{extra}", fontsize=8)
    fig.suptitle(f"Mode shapes: {modes.attrs.get('name', '')}")
    return fig
