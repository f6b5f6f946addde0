"""Figures of the response and sound-power stages (paper Figs 6–12, contact forces, per-n SWL).

One function per figure, taking Datasets (the study ``swl.nc`` and response datasets) and
returning a matplotlib Figure. Speeds or wheels missing from the study leave a panel with a note
instead of failing, so small configs still produce every figure.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from rollnoise import soundpower

SPEED_STYLES = ("-", ":", "--", "-.")
MODEL_LABELS = {"nonrotating": "non-rotating", "moving_load": "moving load",
                "eulerian": "Eulerian", "eulerian_stress_stiffening": "Eulerian + stress stiff.",
                "moving_load_rotating_frame": "moving load, rotating frame"}
VELOCITY_REFERENCE = 1e-9     # m/s, velocity levels (TWINS convention)


def _note(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, fontsize=9,
            color="0.4")


def _legend(ax, **kw):
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, **kw)


def _band_axis(ax, ds):
    nominal = ds["band"].values
    ax.set_xscale("log")
    ticks = [t for t in (16, 31.5, 63, 125, 250, 500, 1000, 2000, 4000, 8000)
             if nominal.min() <= t <= nominal.max()]
    ax.set_xticks(ticks)
    ax.set_xticklabels([f"{t:g}" for t in ticks], fontsize=8)
    ax.minorticks_off()
    ax.set_xlabel("one-third-octave band (Hz)")
    ax.grid(True, alpha=0.3)


def _speeds_present(ds, speeds):
    have = set(float(v) for v in ds["speed_kmh"].values)
    return [float(v) for v in speeds if float(v) in have]


def _wheel(study, wheel):
    names = [str(w) for w in study["wheel"].values]
    return wheel if wheel in names else names[0]


def _in_overall(ds):
    return ds["band"][ds["band_in_overall"] > 0].values


def plot_swl_spectra(study: xr.Dataset, wheel: str = "straight_web",
                     speeds: Sequence[float] = (80, 160, 350),
                     models: Sequence[str] = ("nonrotating", "eulerian")) -> plt.Figure:
    """Fig 6: SWL per band of the wheel at several speeds, two wheel models."""
    wheel = _wheel(study, wheel)
    ds = study.sel(wheel=wheel, band=_in_overall(study))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    speeds = _speeds_present(ds, speeds)
    for k, v in enumerate(speeds):
        for j, model in enumerate(m for m in models if m in ds["model"].values):
            ax.plot(ds["band"], ds["swl_band"].sel(model=model, speed_kmh=v),
                    SPEED_STYLES[j % 4], color=f"C{k}", marker="o" if j == 0 else "s", ms=3,
                    label=f"{v:g} km/h, {MODEL_LABELS.get(model, model)}")
    if not speeds:
        _note(ax, "none of the speeds in this study")
    _band_axis(ax, ds)
    ax.set_ylabel("SWL (dB re 1e-12 W)")
    _legend(ax, ncol=2)
    ax.set_title(f"Wheel sound power ({wheel})")
    fig.tight_layout()
    return fig


def plot_swl_difference_bands(study: xr.Dataset, wheel: str = "straight_web",
                              models: Sequence[str] = ("nonrotating", "moving_load"),
                              speeds: Sequence[float] = (80, 160, 350, 500)) -> plt.Figure:
    """Fig 7: band SWL of (a) non-rotating, (b) moving load minus Eulerian."""
    wheel = _wheel(study, wheel)
    ds = study.sel(wheel=wheel, band=_in_overall(study))
    fig, axes = plt.subplots(len(models), 1, figsize=(7, 3 * len(models)), sharex=True,
                             squeeze=False)
    speeds = _speeds_present(ds, speeds)
    for ax, model, letter in zip(axes[:, 0], models, "abcdef", strict=False):
        if model not in ds["model"].values or not speeds:
            _note(ax, f"{model} or the speeds are not in this study")
        for k, v in enumerate(speeds if model in ds["model"].values else []):
            ax.plot(ds["band"], ds["swl_band_difference"].sel(model=model, speed_kmh=v),
                    SPEED_STYLES[k % 4], color=f"C{k}", label=f"{v:g} km/h")
        ax.axhline(0, color="k", lw=0.5)
        ax.set_ylabel("ΔSWL (dB)")
        ax.set_title(f"({letter}) {MODEL_LABELS.get(model, model)} − Eulerian ({wheel})",
                     fontsize=9)
        _band_axis(ax, ds)
        _legend(ax)
    fig.tight_layout()
    return fig


def plot_overall_difference_vs_speed(study: xr.Dataset,
                                     wheels: Sequence[str] = ("straight_web", "curved_web"),
                                     models: Sequence[str] = ("nonrotating", "moving_load",
                                                              "eulerian_stress_stiffening")
                                     ) -> plt.Figure:
    """Fig 8: overall LWA minus Eulerian versus speed, (a) straight web, (b) curved web."""
    fig, axes = plt.subplots(1, len(wheels), figsize=(5 * len(wheels), 3.8), sharey=True,
                             squeeze=False)
    names = [str(w) for w in study["wheel"].values]
    for ax, wheel, letter in zip(axes[0], wheels, "abcdef", strict=False):
        ax.set_title(f"({letter}) {wheel}", fontsize=9)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel("train speed (km/h)")
        ax.grid(True, alpha=0.3)
        if wheel not in names:
            _note(ax, f"{wheel} not in this study")
            continue
        ds = study.sel(wheel=wheel)
        for k, model in enumerate(m for m in models if m in ds["model"].values):
            ax.plot(ds["speed_kmh"], ds["lwa_difference"].sel(model=model),
                    SPEED_STYLES[k % 4], marker=".", label=MODEL_LABELS.get(model, model))
        _legend(ax)
    axes[0, 0].set_ylabel("ΔLWA to Eulerian (dB)")
    fig.tight_layout()
    return fig


def plot_wheel_vs_wheelset(study: xr.Dataset, wheel: str = "straight_web",
                           wheelset: str = "wheelset", model: str = "eulerian",
                           speeds: Sequence[float] = (80, 160, 350)) -> plt.Figure:
    """Fig 9: band SWL of the hub-clamped wheel (+ rigid body) and the full wheelset."""
    fig, ax = plt.subplots(figsize=(7, 4.5))
    names = [str(w) for w in study["wheel"].values]
    ds = study.sel(band=_in_overall(study))
    speeds = _speeds_present(ds, speeds)
    if wheel not in names or wheelset not in names or not speeds:
        _note(ax, f"needs {wheel} and {wheelset} and the speeds in the study")
    else:
        for k, v in enumerate(speeds):
            for j, w in enumerate((wheel, wheelset)):
                ax.plot(ds["band"], ds["swl_band"].sel(wheel=w, model=model, speed_kmh=v),
                        ("-", "--")[j], color=f"C{k}", label=f"{v:g} km/h, {w}")
    _band_axis(ax, ds)
    ax.set_ylabel("SWL (dB re 1e-12 W)")
    _legend(ax, ncol=2)
    ax.set_title(f"Wheel only vs full wheelset ({MODEL_LABELS.get(model, model)})")
    fig.tight_layout()
    return fig


def plot_wheel_vs_wheelset_overall(study: xr.Dataset, wheel: str = "straight_web",
                                   wheelset: str = "wheelset", model: str = "eulerian"
                                   ) -> plt.Figure:
    """Fig 10: LWA(wheelset) − LWA(wheel) versus speed."""
    fig, ax = plt.subplots(figsize=(6, 3.8))
    names = [str(w) for w in study["wheel"].values]
    if wheel in names and wheelset in names:
        d = study["lwa"].sel(model=model, wheel=wheelset) - study["lwa"].sel(model=model,
                                                                             wheel=wheel)
        ax.plot(study["speed_kmh"], d, "o-", ms=3)
    else:
        _note(ax, f"needs {wheel} and {wheelset} in the study")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("train speed (km/h)")
    ax.set_ylabel(f"LWA {wheelset} − {wheel} (dB)")
    ax.grid(True, alpha=0.3)
    ax.set_title(f"Full wheelset vs wheel ({MODEL_LABELS.get(model, model)})")
    fig.tight_layout()
    return fig


def _point_level(resp, model, point):
    ms = resp["point_mean_square_velocity"].sel(model=model, point=point).sum("n")
    with np.errstate(divide="ignore"):
        return 10 * np.log10(ms / VELOCITY_REFERENCE**2)


def plot_frames_velocity(responses: Mapping[float, xr.Dataset],
                         inertial: str = "moving_load",
                         rotating: str = "moving_load_rotating_frame") -> plt.Figure:
    """Fig 11: velocity levels at the contact (radial) and web centre (axial), inertial and
    rotating frame (moving load), one panel per speed."""
    speeds = sorted(responses)
    fig, axes = plt.subplots(1, max(1, len(speeds)), figsize=(5.5 * max(1, len(speeds)), 4),
                             sharey=True, squeeze=False)
    for ax, v, letter in zip(axes[0], speeds, "abcdef", strict=False):
        resp = responses[v]
        keep = (resp["band_in_grid"].values > 0 if "band_in_grid" in resp
                else np.ones(resp.sizes["band"], bool))
        bands_nominal = resp["band"].values[keep]
        for model, style, frame in ((inertial, "-", "inertial"), (rotating, "--", "rotating")):
            if model not in resp["model"].values:
                continue
            for point, comp, colour in (("web_centre", "axial", "C0"), ("contact", "radial",
                                                                          "C3")):
                ax.plot(bands_nominal, _point_level(resp, model, point).values[keep], style,
                        color=colour, label=f"{comp}, {frame} frame")
        ax.set_title(f"({letter}) {v:g} km/h", fontsize=9)
        _band_axis(ax, resp)
        _legend(ax)
    if not speeds:
        _note(axes[0, 0], "no response datasets")
    axes[0, 0].set_ylabel("velocity level (dB re 1e-9 m/s)")
    fig.tight_layout()
    return fig


def plot_frames_overall(study: xr.Dataset, inertial: str = "moving_load",
                        rotating: str = "moving_load_rotating_frame") -> plt.Figure:
    """Fig 12: LWA(rotating frame) − LWA(inertial frame) versus speed, per wheel."""
    fig, ax = plt.subplots(figsize=(6, 3.8))
    models = study["model"].values
    if inertial in models and rotating in models:
        for w in study["wheel"].values:
            d = study["lwa"].sel(model=rotating, wheel=w) - study["lwa"].sel(model=inertial,
                                                                             wheel=w)
            ax.plot(study["speed_kmh"], d, "o-", ms=3, label=str(w))
        _legend(ax)
    else:
        _note(ax, f"needs {inertial} and {rotating}")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("train speed (km/h)")
    ax.set_ylabel("ΔLWA rotating − inertial frame (dB)")
    ax.grid(True, alpha=0.3)
    ax.set_title("Wheel response in the rotating vs the inertial frame (moving load)")
    fig.tight_layout()
    return fig


def plot_contact_forces(resp: xr.Dataset) -> plt.Figure:
    """Band contact-force levels (dB re 1 N), vertical and lateral, per model."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, direction in zip(axes, ("vertical", "lateral"), strict=True):
        for k, model in enumerate(resp["model"].values):
            with np.errstate(divide="ignore"):
                lv = 10 * np.log10(resp["contact_force"].sel(model=model, direction=direction))
            ax.plot(resp["band"], lv, SPEED_STYLES[k % 4], color=f"C{k}",
                    label=MODEL_LABELS.get(str(model), str(model)))
        ax.set_title(f"{direction} contact force, {resp.attrs.get('speed_kmh', '?'):g} km/h",
                     fontsize=9)
        _band_axis(ax, resp)
        _legend(ax)
    axes[0].set_ylabel("force level (dB re 1 N)")
    fig.tight_layout()
    return fig


def plot_swl_per_harmonic(study: xr.Dataset, speed_kmh: float = 350.0,
                          wheel: str = "straight_web", model: str = "eulerian") -> plt.Figure:
    """Per-n contributions: band SWL per n (one model) and A-weighted overall per n (all)."""
    wheel = _wheel(study, wheel)
    ds = study.sel(wheel=wheel, band=_in_overall(study))
    speeds = [float(v) for v in ds["speed_kmh"].values]
    speed = min(speeds, key=lambda v: abs(v - speed_kmh))
    ds = ds.sel(speed_kmh=speed)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
    power = ds["sound_power"].sum("component")
    for n in ds["n"].values:
        ax.plot(ds["band"], soundpower.level_db(power.sel(model=model, n=n)), lw=1,
                color=plt.cm.viridis(n / max(1, ds["n"].values.max())), label=f"n = {n}")
    _band_axis(ax, ds)
    ax.set_ylim(bottom=float(ds["swl_band"].sel(model=model).max()) - 60)
    ax.set_ylabel("SWL (dB re 1e-12 W)")
    ax.legend(fontsize=6, ncol=2)
    ax.set_title(f"{wheel}, {MODEL_LABELS.get(model, model)}, {speed:g} km/h", fontsize=9)
    for k, m in enumerate(ds["model"].values):
        lwa_n = soundpower.a_weighted_overall(power.sel(model=m), ds["band_centre"].values,
                                              np.ones(ds.sizes["band"], bool))
        bx.plot(ds["n"], lwa_n, SPEED_STYLES[k % 4], marker="o", ms=3,
                label=MODEL_LABELS.get(str(m), str(m)))
    bx.set_xlabel("nodal diameters |n|")
    bx.set_ylabel("LWA per n (dB(A))")
    bx.grid(True, alpha=0.3)
    _legend(bx)
    fig.tight_layout()
    return fig
