"""Figures of the total-noise stage (``total_swl.nc``, :mod:`rollnoise.total`).

One function per figure, taking the dataset and returning a matplotlib Figure; speeds or
wheels missing from the study leave a panel with a note (as :mod:`rollnoise.plots.swl`).
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from rollnoise import bands
from rollnoise.plots.swl import MODEL_LABELS, SPEED_STYLES, _band_axis, _legend, _note

SOURCE_STYLES = {"wheel": ("C0", "-"), "rail": ("C1", "-"), "sleeper": ("C2", "-"),
                 "total": ("k", "--")}
#: the speeds of the classic TWINS source breakdown (km/h)
SPECTRA_SPEEDS = (80.0, 160.0, 350.0)


def _in_overall(ds):
    return ds["band"][ds["band_in_overall"] > 0].values


def plot_total_spectra(total: xr.Dataset, wheel: str, model: str = "eulerian",
                       speeds: Sequence[float] = SPECTRA_SPEEDS,
                       a_weighted: bool = True) -> plt.Figure:
    """A-weighted (``a_weighted``) band SWL of wheel, rail, sleepers and their total for one
    wheel and wheel model, one panel per speed of ``speeds`` the study has (the TWINS source
    breakdown; without any of them its lowest, middle and highest speed); the legend gives
    each source's LWA."""
    ds = total.sel(wheel=wheel, band=_in_overall(total))
    have = sorted(float(v) for v in ds["speed_kmh"].values)
    # a study without the TWINS speeds shows its lowest, middle and highest speed instead
    speeds = [float(v) for v in speeds if float(v) in have] or \
        sorted({have[0], have[len(have) // 2], have[-1]})
    fig, axes = plt.subplots(1, len(speeds), figsize=(4.2 * len(speeds), 4.0), sharey=True,
                             squeeze=False)
    weight = xr.DataArray(bands.a_weighting(ds["band_centre"].values) if a_weighted
                          else np.zeros(ds.sizes["band"]), dims="band",
                          coords={"band": ds["band"].values})
    top = float((ds["swl"] + weight).sel(source="total").max()) \
        if model in ds["model"].values else 100.0
    for ax, v in zip(axes[0], speeds, strict=True):
        ax.set_title(f"{float(v):g} km/h", fontsize=9)
        _band_axis(ax, ds)
        if model not in ds["model"].values:
            _note(ax, f"{model} not in this study")
            continue
        sel = ds.sel(speed_kmh=float(v), model=model)
        for source in sel["source"].values:
            colour, style = SOURCE_STYLES.get(str(source), ("0.5", "-"))
            ax.plot(ds["band"], sel["swl"].sel(source=source) + weight, style, color=colour,
                    marker="o" if source != "total" else None, ms=2.5,
                    label=f"{source} ({float(sel['lwa'].sel(source=source)):.1f} dB(A))")
        ax.set_ylim(top - 75.0, top + 5.0)      # room for the legend below the spectra
        _legend(ax, loc="lower center", ncol=2)
    axes[0, 0].set_ylabel("band SWL (dB(A) re 1e-12 W)" if a_weighted
                          else "band SWL (dB re 1e-12 W)")
    fig.suptitle(f"Rolling noise per source: {wheel}, {MODEL_LABELS.get(model, model)} "
                 "wheel model", fontsize=10)
    fig.tight_layout()
    return fig


def plot_total_difference_vs_speed(total: xr.Dataset,
                                   models: Sequence[str] = ("nonrotating", "moving_load",
                                                            "eulerian_stress_stiffening")
                                   ) -> plt.Figure:
    """ΔLWA(model − Eulerian) versus speed of the total (solid) beside that of the wheel alone
    (dashed, the study's Fig. 8), one panel per wheel: how much of the rotation effect
    survives when the track radiates too."""
    wheels = [str(w) for w in total["wheel"].values]
    fig, axes = plt.subplots(1, len(wheels), figsize=(5 * len(wheels), 3.8), sharey=True,
                             squeeze=False)
    for ax, wheel, letter in zip(axes[0], wheels, "abcdefgh", strict=False):
        ax.set_title(f"({letter}) {wheel}", fontsize=9)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel("train speed (km/h)")
        ax.grid(True, alpha=0.3)
        if "lwa_difference" not in total:
            _note(ax, "no eulerian model in this study")
            continue
        ds = total.sel(wheel=wheel)
        shown = [m for m in models if m in ds["model"].values]
        for k, model in enumerate(shown):
            label = MODEL_LABELS.get(model, model)
            ax.plot(ds["speed_kmh"], ds["lwa_difference"].sel(model=model, source="total"),
                    SPEED_STYLES[0], color=f"C{k}", marker=".", label=f"{label}, total")
            ax.plot(ds["speed_kmh"], ds["lwa_difference"].sel(model=model, source="wheel"),
                    SPEED_STYLES[2], color=f"C{k}", marker=".", label=f"{label}, wheel only")
        if not shown:
            _note(ax, "none of the models in this study")
        _legend(ax)
    axes[0, 0].set_ylabel("ΔLWA to Eulerian (dB)")
    fig.tight_layout()
    return fig

