"""Figures of parameter studies: differences of each variant to the reference variant."""

from __future__ import annotations

import pandas as pd
from matplotlib.figure import Figure

MODEL_STYLES = {"nonrotating": "-", "eulerian": "--", "eulerian_stress_stiffening": "-.",
                "moving_load": ":", "moving_load_rotating_frame": (0, (5, 1, 1, 1, 1, 1))}


def plot_sound_power_study(table: pd.DataFrame, bands: pd.DataFrame, title: str) -> Figure:
    """A study of sound power against its reference variant, one row per wheel: the overall
    level difference ΔLWA versus speed (left, as the paper's Figs 7-8 show model differences),
    with a ``source`` column in ``table`` also that of the total rolling noise (middle), and
    the wheel's band level difference ΔSWL at three speeds (right); one line style per model,
    one colour per variant (overall) or speed (bands)."""
    wheels = list(dict.fromkeys(table["wheel"]))
    others = [v for v in dict.fromkeys(table["variant"])
              if table.loc[table["variant"] == v, "difference_db"].abs().max() > 0]
    with_total = "source" in table
    fig = Figure(figsize=(15 if with_total else 10, 2.8 * len(wheels) + 0.8),
                 layout="constrained")
    axes = fig.subplots(len(wheels), 3 if with_total else 2, squeeze=False)
    speeds = sorted(bands["speed_kmh"].unique())
    for row, wheel in zip(axes, wheels, strict=True):
        left, right = row[0], row[-1]
        overall = [(left, "wheel")] + ([(row[1], "total")] if with_total else [])
        for i, variant in enumerate(others):
            for ax, source in overall:
                sel = table[(table.wheel == wheel) & (table.variant == variant)]
                if with_total:
                    sel = sel[sel.source == source]
                for model, df in sel.groupby("model", sort=False):
                    ax.plot(df["speed_kmh"], df["difference_db"], color=f"C{i}",
                            linestyle=MODEL_STYLES.get(model, "-"), label=f"{variant}, {model}")
            for j, speed in enumerate(speeds):
                sel = bands[(bands.wheel == wheel) & (bands.variant == variant)
                            & (bands.speed_kmh == speed)]
                for model, df in sel.groupby("model", sort=False):
                    right.semilogx(df["band_hz"], df["difference_db"], color=f"C{j + 3 * i}",
                                   linestyle=MODEL_STYLES.get(model, "-"), linewidth=1.0,
                                   label=f"{variant}, {speed:g} km/h" if model == sel[
                                       "model"].iloc[0] else None)
        for ax in row:
            ax.axhline(0.0, color="0.6", linewidth=0.6)
            ax.grid(True, which="both", alpha=0.3)
        left.set_title(f"{wheel}: ΔLWA of the wheel", fontsize="medium")
        if with_total:
            row[1].set_title(f"{wheel}: ΔLWA of the total (wheel + rail + sleepers)",
                             fontsize="medium")
            row[1].legend(fontsize="x-small", ncols=2)
        right.set_title(f"{wheel}: ΔSWL per band (line style: model)", fontsize="medium")
        left.set_ylabel("difference (dB)")
        left.legend(fontsize="x-small", ncols=2)
        right.legend(fontsize="x-small")
    for ax in axes[-1, :-1]:
        ax.set_xlabel("train speed (km/h)")
    axes[-1, -1].set_xlabel("one-third-octave band (Hz)")
    reference = table.loc[table["difference_db"] == 0, "variant"]
    fig.suptitle(f"{title}: difference to variant "
                 f"{reference.iloc[0] if len(reference) else 'reference'}")
    return fig


def plot_study(table: pd.DataFrame, bands: pd.DataFrame, title: str) -> Figure:
    """Comparison figure of a study's tables from :mod:`rollnoise.studies`
    (:func:`plot_sound_power_study`)."""
    return plot_sound_power_study(table, bands, title)
