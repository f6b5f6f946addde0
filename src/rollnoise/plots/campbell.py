"""Figures of the rotation stage (paper Figs 2–4, Campbell diagrams) from a campbell Dataset."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

LABELS = ("radial", "circumferential", "axial")


def _example_modes(campbell: xr.Dataset, label: str, harmonics: Sequence[int],
                  per_harmonic: int, fmax_hz: float) -> list[tuple[int, int]]:
    """(|n|, mode) of the lowest ``per_harmonic`` modes of ``label`` below fmax for each |n|.

    Axial modes with ``nodal_circles`` are taken one per nodal-circle count 0..per_harmonic−1.
    """
    picked = []
    for n in sorted({abs(int(v)) for v in harmonics}):
        f0 = campbell["f0"].sel(n=n).values
        lab = campbell["label"].sel(n=n).values.astype(str)
        ok = (lab == label) & (f0 < fmax_hz)
        idx = np.flatnonzero(ok)[np.argsort(f0[ok])]
        if label == "axial" and "nodal_circles" in campbell:
            circles = campbell["nodal_circles"].sel(n=n).values[idx]
            idx = [idx[circles == c][0] for c in range(per_harmonic) if np.any(circles == c)]
        picked += [(n, int(k)) for k in list(idx)[:per_harmonic]]
    return picked


def _omega_lines(ax, campbell: xr.Dataset):
    v = campbell["speed_kmh"].values
    rot_hz = campbell["omega"].values / (2 * np.pi)
    ax.plot(v, rot_hz, "k-", lw=1.2, label=r"$\pm\Omega/2\pi$")
    ax.plot(v, -rot_hz, "k-", lw=1.2)


def _colour(n: int, nmax: int = 5):
    return plt.cm.viridis((abs(n) - 1) / max(nmax - 1, 1))


def plot_frequency_shift_gyroscopic(campbell: xr.Dataset, case: str = "gyroscopic_centrifugal",
                               frame: str = "lagrangian", harmonics=range(1, 6),
                               per_label: dict | None = None, fmax_hz: float = 6000.0):
    """Paper Fig. 2: shift f − f0 of radial, circumferential and axial modes versus speed,
    forward waves (n < 0) dashed, backward (n > 0) dotted, ±Ω/2π solid."""
    per_label = per_label or {"radial": 1, "circumferential": 1, "axial": 3}
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), sharey=True)
    data = campbell.sel(case=case, frame=frame)
    v = campbell["speed_kmh"].values
    nmax = max(abs(int(n)) for n in harmonics)
    for ax, label, letter in zip(axes, LABELS, "abc", strict=True):
        for n, k in _example_modes(campbell, label, harmonics, per_label[label], fmax_hz):
            for sign, style in ((-1, "--"), (1, ":")):
                shift = data["f"].sel(n=sign * n, mode=k).values - float(
                    campbell["f0"].sel(n=n, mode=k))
                ax.plot(v, shift, style, color=_colour(n, nmax), lw=1.4,
                        label=f"|n|={n}" if sign == 1 else None)
        _omega_lines(ax, campbell)
        ax.set_title(f"({letter}) {label} modes")
        ax.set_xlabel("train speed (km/h)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(f"frequency shift, {frame} frame (Hz)")
    handles, names = axes[0].get_legend_handles_labels()
    uniq = dict(zip(names, handles, strict=True))
    axes[2].legend(uniq.values(), uniq.keys(), fontsize=8, loc="upper left")
    fig.suptitle("Frequency shift: gyroscopic and centrifugal effects "
                 "(-- forward n<0, ··· backward n>0)")
    fig.tight_layout()
    return fig


def plot_frequency_shift_stress_stiffening(campbell: xr.Dataset,
                                      case: str = "centrifugal_stress_stiffening",
                                      frame: str = "lagrangian", harmonics=range(1, 6),
                                      per_label: dict | None = None, fmax_hz: float = 6000.0):
    """Paper Fig. 3: shift due to stress stiffening and spin softening (G = 0); radial solid,
    circumferential dashed, axial dotted; both waves ±n drawn; ±Ω/2π for scale."""
    per_label = per_label or {"radial": 1, "circumferential": 1, "axial": 3}
    styles = {"radial": "-", "circumferential": "--", "axial": ":"}
    fig, ax = plt.subplots(figsize=(7, 4.5))
    data = campbell.sel(case=case, frame=frame)
    v = campbell["speed_kmh"].values
    for label in LABELS:
        first = True
        for n, k in _example_modes(campbell, label, harmonics, per_label[label], fmax_hz):
            for sign in (-1, 1):
                shift = data["f"].sel(n=sign * n, mode=k).values - float(
                    campbell["f0"].sel(n=n, mode=k))
                ax.plot(v, shift, styles[label], color=_colour(n), lw=1.3,
                        label=label if first else None)
                first = False
    _omega_lines(ax, campbell)
    ax.set_xlabel("train speed (km/h)")
    ax.set_ylabel(f"frequency shift, {frame} frame (Hz)")
    ax.set_title("Stress stiffening and spin softening (G = 0)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_wheelset_modes_n0_n1(campbell: xr.Dataset, case: str = "gyroscopic_centrifugal",
                         frame: str = "lagrangian", fmax_hz: float = 5000.0,
                         rigid_below_hz: float = 1.0):
    """Paper Fig. 4: wheelset frequency shifts for (a) n = 0 and (b) n = ±1 (forward dashed,
    backward dotted), elastic modes below fmax."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    data = campbell.sel(case=case, frame=frame)
    v = campbell["speed_kmh"].values
    for ax, n, letter in ((axes[0], 0, "a"), (axes[1], 1, "b")):
        f0 = campbell["f0"].sel(n=n).values
        modes = np.flatnonzero((f0 >= rigid_below_hz) & (f0 < fmax_hz))
        colours = plt.cm.tab20(np.linspace(0, 1, max(len(modes), 1)))
        for c, k in zip(colours, modes, strict=False):
            signs = ((0, "-"),) if n == 0 else ((-1, "--"), (1, ":"))
            for sign, style in signs:
                shift = data["f"].sel(n=sign * n, mode=k).values - f0[k]
                ax.plot(v, shift, style, color=c, lw=1.2,
                        label=f"{f0[k]:.0f} Hz" if sign >= 0 else None)
        _omega_lines(ax, campbell)
        ax.set_title(f"({letter}) n = {'0' if n == 0 else '±1'}")
        ax.set_xlabel("train speed (km/h)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    axes[0].set_ylabel(f"frequency shift, {frame} frame (Hz)")
    fig.suptitle("Wheelset modes, gyroscopic and centrifugal effects")
    fig.tight_layout()
    return fig


def plot_campbell_diagram(campbell: xr.Dataset, case: str = "gyroscopic_centrifugal",
                     frame: str = "eulerian", fmax_hz: float = 3000.0, title: str = ""):
    """Campbell diagram: frequencies in the (inertial) frame versus speed for every n, colour
    by |n|; forward waves dashed, backward dotted, n = 0 solid."""
    fig, ax = plt.subplots(figsize=(8, 6))
    data = campbell.sel(case=case, frame=frame)
    v = campbell["speed_kmh"].values
    nmax = int(np.abs(campbell["n"]).max())
    for n in campbell["n"].values:
        style = "-" if n == 0 else ("--" if n < 0 else ":")
        colour = plt.cm.turbo(abs(int(n)) / max(nmax, 1))
        f0 = campbell["f0"].sel(n=n).values
        for k in np.flatnonzero(f0 < fmax_hz):
            ax.plot(v, data["f"].sel(n=n, mode=k).values, style, color=colour, lw=0.9)
    for n in range(1, nmax + 1):
        ax.plot([], [], "-", color=plt.cm.turbo(n / nmax), label=f"|n|={n}")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlim(v.min(), v.max())
    ax.set_ylim(min(0, ax.get_ylim()[0]), fmax_hz)
    ax.set_xlabel("train speed (km/h)")
    ax.set_ylabel(f"natural frequency, {frame} frame (Hz)")
    ax.set_title(title or f"Campbell diagram ({case.replace('_', ' ')})")
    ax.legend(fontsize=7, ncol=2, loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig
