"""Figures of the track stage: rail and contact mobilities, decay rates, contact filter,
roughness.

One function per figure, taking Datasets and returning a matplotlib Figure.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from rollnoise.contact import creep_mobility


def plot_track_mobility(ds: xr.Dataset, speed_kmh: float = 350.0) -> plt.Figure:
    """Magnitude and phase of rail vertical, lateral, cross and contact mobilities (the lateral
    contact mobility includes the creep damper at ``speed_kmh``)."""
    f = ds["frequency_plot"].values
    fig, (mag, phase) = plt.subplots(2, 1, figsize=(7, 7), sharex=True,
                                     gridspec_kw={"height_ratios": [2, 1]})
    curves = [("vertical_plot", "rail, vertical", "C0", "-"),
              ("lateral_plot", "rail, lateral", "C1", "-"),
              ("cross_plot", f"rail, cross (c = {ds.attrs.get('cross_factor', '?')})", "C2", "-"),
              ("contact_vertical_plot", "contact, vertical", "C0", ":")]
    for name, label, colour, style in curves:
        y = ds[name].values
        mag.loglog(f, np.abs(y), style, color=colour, label=label)
        phase.semilogx(f, np.angle(y, deg=True), style, color=colour)
    lateral_contact = ds["contact_lateral_plot"].values + creep_mobility(ds, speed_kmh)
    mag.loglog(f, np.abs(lateral_contact), ":", color="C1",
               label=f"contact, lateral ({speed_kmh:g} km/h)")
    phase.semilogx(f, np.angle(lateral_contact, deg=True), ":", color="C1")
    mag.set_ylabel("|Y| (m/(N s))")
    mag.legend(fontsize=8)
    mag.grid(True, which="both", alpha=0.3)
    phase.set_ylabel("phase (°)")
    phase.set_xlabel("frequency (Hz)")
    phase.set_ylim(-95, 95)
    phase.grid(True, which="both", alpha=0.3)
    mag.set_title("Track point mobilities (Timoshenko rail, two-layer support) and contact")
    fig.tight_layout()
    return fig


def plot_decay_rate(ds: xr.Dataset) -> plt.Figure:
    """Track decay rates (dB/m) per one-third-octave band, vertical and lateral."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    bands = ds["decay_band"].values
    for colour, direction in zip(("C0", "C1"), ("vertical", "lateral"), strict=True):
        ax.semilogy(bands, ds[f"decay_rate_{direction}"].values, "o-", color=colour,
                    markersize=3.5, label=direction)
    ax.set_xscale("log")
    ax.set_xlabel("one-third-octave band (Hz)")
    ax.set_ylabel("track decay rate (dB/m)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title("Track decay rates (model, EN 15461 definition)")
    fig.tight_layout()
    return fig


def plot_contact_filter(ds: xr.Dataset) -> plt.Figure:
    """Band-averaged contact filters of every method in ``contact_filter.nc``: the 2-D nonlinear
    DPRS, its small-roughness limit, the Hertz-pressure linear DPRS, the analytic filter, a
    user table if any, and the CNOSSOS-EU comparison curve (920 mm wheel, 50 kN)."""
    wavelength_mm = ds["wavelength_band"].values * 1e3
    method = ds.attrs.get("method", "")
    fig, ax = plt.subplots(figsize=(7.5, 5))
    alpha = ds.attrs.get("coherence_decay", float("nan"))
    curves = [
        ("dprs2d_db", "dprs_2d", f"2-D DPRS, nonlinear (α = {alpha:g}, "
                                 f"{ds.attrs.get('realisations', '?')} realisations)", "C3", "o-"),
        ("dprs2d_linear_db", None, "2-D DPRS bed, small-roughness limit", "C1", "--"),
        ("dprs_linear_db", "dprs_linear",
         f"linear DPRS, Hertz pressure ({ds.attrs.get('lateral_correlation', '?')})", "C0", "s-"),
        ("analytic_db", "analytic", "analytic 3(sin q − q cos q)/q³", "C2", ":"),
        ("table_db", "table", "table", "C4", "d-"),
    ]
    for name, key, label, colour, style in curves:
        if name not in ds:
            continue
        applied = key == method
        ax.semilogx(wavelength_mm, ds[name], style, ms=3, color=colour,
                    lw=2.2 if applied else 1.2,
                    label=label + (" — applied" if applied else ""))
    if "cnossos_db" in ds:
        ax.semilogx(wavelength_mm, ds["cnossos_db"], "k^", ms=5,
                    label="CNOSSOS-EU A3 (920 mm wheel, 50 kN)")
    ax.set_xlim(wavelength_mm.min(), min(wavelength_mm.max(), 1000))
    lowest = float(np.nanmin(ds["dprs2d_db"])) if "dprs2d_db" in ds else -60.0
    ax.set_ylim(max(-80, lowest - 5), 3)
    ax.invert_xaxis()
    ax.set_xlabel("wavelength (mm)")
    ax.set_ylabel("contact filter 10 log10 |H|² (dB)")
    ax.set_title(f"Contact filter, a = {ds.attrs['a'] * 1e3:.2f} mm, b = "
                 f"{ds.attrs['b'] * 1e3:.2f} mm, P = {ds.attrs['load'] / 1e3:g} kN")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    return fig


def plot_roughness(ds: xr.Dataset, filter_ds: xr.Dataset | None = None) -> plt.Figure:
    """Roughness spectrum per wavelength band (combined, components, and filtered)."""
    wavelength_cm = ds["wavelength_band"].values * 1e2
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.semilogx(wavelength_cm, ds["level_db"], "o-", ms=3, label="combined roughness")
    for name in ds.data_vars:
        if name.startswith("level_") and name != "level_db":
            ax.semilogx(wavelength_cm, ds[name], "--", label=ds[name].attrs["long_name"])
    if filter_ds is not None:
        eq = ds["level_db"] + filter_ds["filter_db"].reindex_like(ds["level_db"], method=None)
        ax.semilogx(wavelength_cm, eq, "s:", ms=3, label="with contact filter")
    ax.invert_xaxis()
    ax.set_xlabel("wavelength (cm)")
    ax.set_ylabel("roughness level (dB re 1 µm)")
    ax.set_title(f"Roughness ({ds.attrs['spectrum']}, extrapolation {ds.attrs['extrapolation']})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_rail_radiation_efficiency(ds: xr.Dataset, ratios=(0.5, 0.8, 0.95)) -> plt.Figure:
    """Rail radiation efficiency (``rail_radiation.nc``), vertical and lateral: free field and
    over the rigid ground plane at β = k_x/k = 0 (the 2-D result) and at a few ``ratios`` of
    the table (nearest tabulated values); an inset shows the section and the ground plane."""
    f = ds["frequency"].values
    table = ds["wavenumber_ratio"].values
    chosen = sorted({float(table[np.argmin(np.abs(table - r))]) for r in (0.0, *ratios)})
    gap = ds.attrs.get("ground_plane_distance_m", float("nan"))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True)
    for ax, direction in zip(axes, ds["direction"].values, strict=True):
        for i, beta in enumerate(chosen):
            colour = "k" if beta == 0.0 else f"C{i}"
            label = "2-D (β = 0)" if beta == 0.0 else f"β = {beta:g}"
            for name, style, where in (("radiation_efficiency_free_field", "-", "free field"),
                                       ("radiation_efficiency_ground_plane", "--",
                                        f"ground {gap * 1e3:g} mm")):
                y = ds[name].sel(direction=direction, wavenumber_ratio=beta).values
                ax.loglog(f, np.where(y > 0, y, np.nan), style, color=colour,
                          lw=1.8 if beta == 0.0 else 1.1, label=f"{label}, {where}")
        width = float(ds["radiating_width"].sel(direction=direction))
        ax.set_title(f"{direction} motion (b = {width:.3f} m)")
        ax.set_xlabel("frequency (Hz)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("radiation efficiency σ")
    axes[0].set_ylim(1e-5, 10)
    axes[1].legend(fontsize=7, loc="lower right", ncol=2)
    inset = axes[0].inset_axes([0.62, 0.08, 0.34, 0.42])
    y, z = ds["profile_y"].values, ds["profile_z"].values
    inset.fill(np.append(y, y[0]) * 1e3, np.append(z, z[0]) * 1e3, color="0.6", ec="k", lw=0.8)
    inset.axhline(-gap * 1e3, color="C3", lw=1.0, ls="--")
    inset.set_aspect("equal")
    inset.tick_params(labelsize=6)
    inset.set_title("section (mm), ground", fontsize=7)
    fig.suptitle(f"Rail radiation efficiency, 2.5-D BEM ({ds.attrs.get('profile_source', '')}, "
                 f"{ds.attrs.get('element_count', '?')} elements at the highest band)")
    fig.tight_layout()
    return fig
