"""Figures of parameter studies: one curve (or marker set) per variant."""

from __future__ import annotations

import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator


def plot_study(table: pd.DataFrame, title: str) -> Figure:
    """Comparison figure of a study table from :mod:`rollnoise.studies` (its columns decide the
    kind): overall LWA versus speed, rail mobility versus frequency, or natural frequencies
    versus harmonic n."""
    fig = Figure(figsize=(7, 4.5), layout="constrained")
    ax = fig.add_subplot()
    if "lwa_db" in table:
        for (variant, wheel, model), df in table.groupby(["variant", "wheel", "model"],
                                                        sort=False):
            ax.plot(df["speed_kmh"], df["lwa_db"], marker="o", label=f"{variant}, {wheel}, "
                    f"{model}")
        ax.set_xlabel("train speed (km/h)")
        ax.set_ylabel("overall sound power level (dB(A) re 1 pW)")
    elif "vertical_mobility_abs" in table:
        for i, (variant, df) in enumerate(table.groupby("variant", sort=False)):
            ax.loglog(df["frequency_hz"], df["vertical_mobility_abs"], color=f"C{i}",
                      label=f"{variant}, vertical")
            ax.loglog(df["frequency_hz"], df["lateral_mobility_abs"], ":", color=f"C{i}",
                      label=f"{variant}, lateral")
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel("rail point mobility |Y| (m/(N s))")
        ax.grid(True, which="both", alpha=0.3)
    else:
        markers = "osd^v<>"
        for i, ((variant, wheel), df) in enumerate(table.groupby(["variant", "wheel"],
                                                                 sort=False)):
            ax.plot(df["n"] + 0.08 * i, df["f0_hz"], markers[i % len(markers)],
                    color=f"C{i}", linestyle="none", label=f"{variant}, {wheel}")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_xlabel("harmonic n (nodal diameters)")
        ax.set_ylabel("natural frequency (Hz)")
        ax.set_yscale("log")
    ax.set_title(title)
    ax.legend(fontsize="small")
    return fig
