"""The contact filter on the CNOSSOS-EU contact (920 mm wheel, 50 kN) against the CNOSSOS-EU
curve, per band, with its sensitivities and convergence; the numbers of docs/validation.md.

    PYTHONPATH=src python benchmarks/contact_filter_comparison.py

Prints per band (2-100 mm): the two-dimensional nonlinear DPRS of the default configuration,
its small-roughness limit, the same with full lateral correlation (alpha = 0) and alpha = 1,
with the roughness raised by 10 dB, at 25 kN, the linear DPRS (method dprs_linear: Hertz
pressure, fully correlated), and the CNOSSOS-EU values; then rms and maximum differences,
convergence (realisations, grid, record length) and the runtime of the default.
"""

import copy
import time
from pathlib import Path

import numpy as np
import yaml

from rollnoise import contact, dprs, roughness
from rollnoise import contact_filter as cf

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
ROUGH = roughness.roughness_spectrum(CONFIG["roughness"])
CASE = dict(CONFIG["contact"], wheel_rolling_radius=cf.CNOSSOS_WHEEL_RADIUS, load=cf.CNOSSOS_LOAD)


def dataset(params, rough=ROUGH, timings=None, **dprs_changes):
    params = copy.deepcopy(params)
    params["filter"]["dprs_2d"].update(dprs_changes)
    return cf.contact_filter_dataset(params, CONFIG["material"], rough, timings=timings)


def main():
    start = time.perf_counter()
    base_seconds = {}
    base = dataset(CASE, timings=base_seconds)
    elapsed = time.perf_counter() - start
    louder = ROUGH.copy()
    louder["mean_square"] = ROUGH["mean_square"] * 10.0
    variants = {
        "2-D DPRS": base.dprs2d_db,
        "small-rough.": base.dprs2d_linear_db,
        "alpha=0": dataset(CASE, coherence_decay=0.0).dprs2d_db,
        "alpha=1": dataset(CASE, coherence_decay=1.0).dprs2d_db,
        "rough.+10dB": dataset(CASE, louder).dprs2d_db,
        "25 kN": dataset(dict(CASE, load=2.5e4)).dprs2d_db,
        "linear DPRS": base.dprs_linear_db,
    }
    ref = base.cnossos_db
    band = (base.wavelength_band >= 2e-3) & (base.wavelength_band <= 0.1) & np.isfinite(ref)
    names = list(variants)
    print("lambda_mm " + " ".join(f"{n:>12s}" for n in names) + "      CNOSSOS")
    for lam in base.wavelength_band.where(band, drop=True).values:
        row = [float(variants[n].sel(wavelength_band=lam)) for n in names]
        print(f"{lam * 1e3:9.3g} " + " ".join(f"{v:12.1f}" for v in row)
              + f" {float(ref.sel(wavelength_band=lam)):12.1f}")
    for n in names:
        diff = (variants[n] - ref).where(band, drop=True)
        worst = diff.wavelength_band.values[int(np.argmax(np.abs(diff.values)))]
        print(f"{n:>12s} - CNOSSOS: rms {float(np.sqrt((diff**2).mean())):.1f} dB, max "
              f"{float(np.abs(diff).max()):.1f} dB at {worst * 1e3:g} mm")
    print(f"contact: a = {base.attrs['a'] * 1e3:.3f} mm, b = {base.attrs['b'] * 1e3:.3f} mm, "
          f"approach {base.attrs['approach'] * 1e6:.2f} um; share of nominal springs in "
          f"contact per grid {base.attrs['dprs2d_contact_fraction']}")
    print(f"default dataset (all methods, {base.attrs['realisations']} realisations): "
          f"{elapsed:.1f} s, 2-D DPRS {base_seconds['dprs_2d']:.1f} s")
    # convergence on the coarse grid (bands 2-100 mm), 16 realisations each
    h = contact.wheel_rail_hertz(CASE, CONFIG["material"])
    wl = ROUGH

    def run(levels, realisations=16):
        return dprs.dprs_2d_filter(h.a, h.b, h.approach, h.load, wl.wavelength_lower.values,
                                   wl.wavelength_upper.values, wl.mean_square.values, levels,
                                   realisations, CASE["filter"]["dprs_2d"]["coherence_decay"],
                                   CASE["filter"]["dprs_2d"]["seed"])

    mid = (wl.wavelength_band.values >= 2e-3) & (wl.wavelength_band.values <= 0.1)
    coarse = run([dprs.Level(2.5e-4, 1.0)])
    r = 10 * np.log10(coarse.running[0][:, mid])
    print(f"standard error per band: max {np.nanmax(coarse.standard_error_db[0][mid]):.2f} dB")
    print(f"realisations 4 -> 16: max change {np.max(np.abs(r[3] - r[15])):.2f} dB; "
          f"8 -> 16: {np.max(np.abs(r[7] - r[15])):.2f} dB")
    for label, levels, sel in (("spacing 0.25 -> 0.125 mm", [dprs.Level(1.25e-4, 0.5)],
                                mid & (wl.wavelength_band.values <= 0.02)),
                               ("spacing 0.25 -> 0.5 mm", [dprs.Level(5e-4, 1.0)],
                                mid & (wl.wavelength_band.values >= 2.5e-3)),
                               ("length 1 -> 2 m", [dprs.Level(2.5e-4, 2.0)], mid)):
        other = run(levels)
        change = 10 * np.log10(other.filter[sel] / coarse.filter[sel])
        print(f"{label}: max change {np.max(np.abs(change)):.2f} dB")
    fine = base.dprs2d_level_db
    overlap = np.isfinite(fine.isel(dprs_level=0)) & np.isfinite(fine.isel(dprs_level=1))
    gap = (fine.isel(dprs_level=0) - fine.isel(dprs_level=1)).where(overlap, drop=True)
    print("fine (0.04 mm) - coarse (0.25 mm) grid, overlapping bands "
          + ", ".join(f"{w * 1e3:g} mm: {g:+.2f} dB" for w, g in
                      zip(gap.wavelength_band.values, gap.values, strict=True)))


if __name__ == "__main__":
    main()
