"""Figures of the radiation stage: per-n radiation efficiencies of a wheel (BEM).

One function per figure, taking Datasets and returning a matplotlib Figure.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr


def plot_radiation_efficiency(ds: xr.Dataset, n_max: int = 6, floor: float = 1e-6) -> plt.Figure:
    """σ_r,n (radial motion of the tread) and σ_z,n (axial motion of web and rim faces) versus
    frequency for n = 0..n_max on log axes (values below ``floor`` are not drawn)."""
    f = ds["frequency"].values
    ns = [int(n) for n in ds["n"].values if n <= n_max]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(ns), 1)))
    panels = ((axes[0], "sigma_radial", f"radial, S_r = {float(ds['S_radial']):.3f} m²"),
              (axes[1], "sigma_axial", f"axial, S_z = {float(ds['S_axial']):.3f} m²"))
    for ax, name, title in panels:
        for n, colour in zip(ns, colours, strict=True):
            y = ds[name].sel(n=n).values
            ax.loglog(f, np.where(y > floor, y, np.nan), "o-", ms=3, color=colour, label=f"n = {n}")
        ax.set_title(f"{ds.attrs.get('wheel', '')} {title}".strip())
        ax.set_xlabel("frequency (Hz)")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_ylim(floor, 3.0)
    axes[0].set_ylabel("radiation efficiency σ")
    axes[1].legend(fontsize=8, ncol=2, loc="lower right")
    fig.tight_layout()
    return fig
