"""Figure of the mobility stage (paper Fig. 5): vertical point mobility of the wheel models."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402


def plot_vertical_mobility(mob: xr.Dataset, frequency,
                           models=("eulerian", "nonrotating", "moving_load"),
                           track=None, contact=None):
    """Paper Fig. 5: |vertical (radial) driving-point mobility| of the wheel models at one speed;
    optional ``track`` and ``contact`` mobilities (DataArrays over frequency) drawn if given."""
    from rollnoise import mobility

    models = [m for m in models if m in mob["model"].values]
    y = mobility.sample(mob.sel(model=models), frequency).sel(direction="radial",
                                                             force_direction="radial")
    fig, ax = plt.subplots(figsize=(8, 5))
    styles = {"eulerian": ("k-", 1.0), "nonrotating": ("C0-", 0.6), "moving_load": ("C1-", 0.6)}
    for m in models:
        style, lw = styles.get(m, ("C2-", 0.6))
        ax.loglog(frequency, np.abs(y.sel(model=m).values), style, lw=lw,
                  label=f"wheel, {m.replace('_', ' ')}")
    for data, label, style in ((track, "track", "C3--"), (contact, "contact spring", "C2-")):
        if data is not None:
            ax.loglog(data["frequency"], np.abs(data.values), style, label=label)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("vertical point mobility (m s$^{-1}$ N$^{-1}$)")
    ax.set_title(f"Vertical contact mobility at {mob.attrs['speed_kmh']:g} km/h")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig
